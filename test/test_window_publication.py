"""What launch_window publishes, and when (pure core: ``stages.WindowPublication``, the node's
and the replay harness's one set of rules; injected clocks, milliseconds).

The window's fail-safe contract, as the advisory's: a 1 Hz heartbeat, STALE once its best
start or its validity has passed, STALE on an input outage and until a search on the fresh
inputs completes (a search started on stale inputs, or running when they went stale, is
discarded), staleness also judged on the steady clock, STALE on shutdown; absolute times
written exactly.
"""
from __future__ import annotations

import numpy as np
import pytest

from rescue_craft_sim.windows.launch_window import (LaunchWindow, WindowKeeper, WindowPlanner, WindowSettings,
                                                    window_message)
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.live.stages import WINDOW_SHUTDOWN_REASON, WindowOutput, WindowPublication
from rescue_craft_sim.windows.wave_prediction import PredictionSettings
from rescue_craft_sim.sea.wave_radar import RadarScan, RadarSettings

RANGES = RadarSettings().ranges_m
SCAN_PERIOD_S = 2.5
HISTORY_S = 10.0


class Clocks:
    """ROS time and the steady clock, set by the test."""

    def __init__(self, t_s: float) -> None:
        self.ros = t_s
        self.steady = 0.0

    def advance(self, dt_s: float) -> None:
        self.ros += dt_s
        self.steady += dt_s


def window(stamp_s: float, best_start_s: float, predictable_s: float = 60.0, level: str = 'GO') -> LaunchWindow:
    return LaunchWindow(stamp_s, 'radar', 'conventional', best_start_s, 0.0, 0.5, level, 'NO-GO',
                        predictable_s, (), min(best_start_s + 5.0, stamp_s + predictable_s),
                        window_message(best_start_s - stamp_s, level, 90.0))


def scan(stamp_s: float) -> RadarScan:
    return RadarScan(stamp_s, RANGES.copy(), 0.3 * np.cos(0.01 * RANGES + stamp_s))


def feed(planner: WindowPlanner, clocks: Clocks, until_s: float) -> None:
    """Scans every 2.5 s up to ``until_s``, each received at its stamp (or now, if later)."""
    newest = planner.scans[-1].stamp_s if planner.scans else clocks.ros - SCAN_PERIOD_S
    t = newest + SCAN_PERIOD_S
    while t <= until_s + 1e-9:
        clocks.advance(max(0.0, t - clocks.ros))   # a scan stamped before now arrives late
        assert planner.adopt_scan(scan(t), now_s=clocks.ros)
        t += SCAN_PERIOD_S


@pytest.fixture
def setup():
    clocks = Clocks(100.0)
    planner = WindowPlanner(load_launch_config('conventional'), sea_state_by_number(3), lambda: clocks.ros,
                            settings=WindowSettings(horizon_s=5.0, ensemble_runs=2, ensemble_candidates=0),
                            prediction_settings=PredictionSettings(history_s=HISTORY_S),
                            steady=lambda: clocks.steady)
    publication = WindowPublication(planner, clock=lambda: clocks.steady)
    feed(planner, clocks, 112.5)
    assert publication.wants_search()
    return clocks, planner, publication


def test_a_window_goes_stale_once_its_best_start_has_passed(setup):
    clocks, planner, publication = setup
    assert publication.search_done(window(112.5, 112.5), None, publication.start_search())
    out = publication.check(clocks.ros)
    assert out.level == 'GO' and out.message == 'launch now'
    for _ in range(12):                                       # the radar keeps scanning
        feed(planner, clocks, clocks.ros + 0.5)
        clocks.advance(0.5)
        out = publication.check(clocks.ros) or out
    assert clocks.ros > 112.5 + 5.0 and out.level == 'STALE' and 'best start 112.5 s has passed' in out.message


def test_a_window_goes_stale_once_its_validity_has_passed(setup):
    clocks, planner, publication = setup
    short = window(112.5, 120.0, predictable_s=10.0)          # valid until 122.5 s: its zone ends first
    publication.search_done(short, None, publication.start_search())
    assert publication.check(clocks.ros).level == 'GO'
    feed(planner, clocks, 122.5)
    publication.check(clocks.ros)
    assert publication.current.level == 'GO'
    feed(planner, clocks, 125.0)
    publication.check(clocks.ros)
    assert publication.current.level == 'STALE' and clocks.ros > short.valid_until_s


def test_the_window_is_republished_once_a_second_with_its_age(setup):
    clocks, planner, publication = setup
    publication.search_done(window(112.5, 112.5), None, publication.start_search())
    first = publication.check(clocks.ros)
    assert first is not None and not first.heartbeat
    clocks.advance(0.5)
    assert publication.check(clocks.ros) is None             # unchanged, not due
    clocks.advance(0.5)
    beat = publication.check(clocks.ros)
    assert beat is not None and beat.heartbeat and beat.level == 'GO' and beat.message == 'launch now'
    values = beat.values()
    assert values['heartbeat_s'] == f'{clocks.ros:.6f}' and values['age_s'] == '1.000'
    assert publication.check(clocks.ros) is None and publication.heartbeats == 1
    clocks.advance(1.0)                                       # a STALE window beats as well
    publication.search_done(None, ValueError('boom'), publication.start_search())
    stale = publication.check(clocks.ros)
    assert stale.level == 'STALE' and not stale.heartbeat
    clocks.advance(1.0)
    assert publication.check(clocks.ros).heartbeat and publication.heartbeats == 2


def test_no_search_starts_on_stale_input(setup):
    clocks, _planner, publication = setup
    clocks.advance(8.0)                                       # no scan for 8 s > 7.5 s, and no check ran
    assert not publication.wants_search()


def test_a_search_running_when_the_input_went_stale_is_discarded(setup):
    clocks, planner, publication = setup
    generation = publication.start_search()                   # on fresh scans
    clocks.advance(8.0)                                       # the radar stops
    out = publication.check(clocks.ros)
    assert out.level == 'STALE' and 'old' in out.message
    feed(planner, clocks, clocks.ros + 5.0)                   # it resumes: the input is fresh again
    assert not publication.search_done(window(112.5, 130.0), None, generation)
    assert publication.discarded == 1
    out = publication.check(clocks.ros)
    assert out is not None and out.level == 'STALE' and planner.keeper.window is None
    assert publication.search_wanted                          # a search on the fresh scans, at once


def test_an_outage_drops_the_window_until_a_search_on_fresh_input_completes(setup):
    clocks, planner, publication = setup
    publication.search_done(window(112.5, 140.0, predictable_s=80.0), None, publication.start_search())
    assert publication.check(clocks.ros).level == 'GO'
    clocks.advance(8.0)
    assert publication.check(clocks.ros).level == 'STALE'
    feed(planner, clocks, clocks.ros + 2.5)                  # fresh, the old window still within its zone
    out = publication.check(clocks.ros) or publication.current
    assert out.level == 'STALE' and 'outage' in out.message   # not the pre-outage window
    assert publication.wants_search()
    generation = publication.start_search()
    assert publication.search_done(window(clocks.ros, clocks.ros + 10.0), None, generation)
    assert publication.check(clocks.ros).level == 'GO'


def test_a_stopped_ros_clock_does_not_hold_the_window_fresh(setup):
    clocks, _planner, publication = setup
    publication.search_done(window(112.5, 140.0, predictable_s=80.0), None, publication.start_search())
    assert publication.check(clocks.ros).level == 'GO'
    clocks.steady += 8.0                                      # /clock stopped: ROS time stands still
    out = publication.check(clocks.ros)
    assert out is not None and out.level == 'STALE' and 'steady clock' in out.message
    assert not publication.wants_search()


def test_the_keeper_judges_input_age_on_the_steady_clock_too():
    ros, steady = {'t': 100.0}, {'t': 0.0}
    keeper = WindowKeeper(lambda: ros['t'], 7.5, steady=lambda: steady['t'])
    assert keeper.note_input(100.0)
    keeper.set_window(window(100.0, 140.0, predictable_s=80.0))
    steady['t'] = 7.0
    assert not keeper.status().stale
    steady['t'] = 8.0
    assert keeper.status().stale and 'no valid radar input for 8.0 s (steady clock' in keeper.status().reason
    assert keeper.input_fault() == keeper.status().reason


def test_shutdown_publishes_stale(setup):
    clocks, _planner, publication = setup
    publication.search_done(window(112.5, 112.5), None, publication.start_search())
    publication.check(clocks.ros)
    out = publication.shutdown(clocks.ros)
    assert out.level == 'STALE' and out.message == WINDOW_SHUTDOWN_REASON and 'window node stopped' in out.message
    assert publication.current is out


def test_absolute_times_are_written_exactly():
    wall = 1_798_040_000.123456                               # a wall-clock ROS time
    good = window(wall, wall + 20.0)
    values = WindowOutput(good, '', wall + 0.5, 'radar', heartbeat=True).values()
    for key, expected in (('stamp_s', wall), ('best_start_s', wall + 20.0), ('valid_until_s', wall + 25.0),
                          ('heartbeat_s', wall + 0.5)):
        text = values[key]
        assert isinstance(text, str) and len(text.split('.')[1]) == 6, (key, text)
        assert float(text) == pytest.approx(expected, abs=1e-6), key
    assert values['best_start_in_s'] == pytest.approx(19.5)   # relative figures stay numbers
    stale = WindowOutput(None, 'STALE: no window', wall, 'radar').values()
    assert stale['stamp_s'] == f'{wall:.6f}'
