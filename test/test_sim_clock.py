"""The governed simulated clock (rescue_craft_sim/supervisor/sim_clock.py), on a stand-in graph.

What the governor must guarantee: no node lags the clock by more than ``max_lead_s``
(so no publisher batch limit or QoS depth is exceeded and the advisor never sees a
pace-made STALE), the clock never runs faster than the rate factor or backwards, and a
node that goes quiet (idle, stuck, dead) stops holding it after the report timeout.
"""
from __future__ import annotations

import math

import pytest

from rescue_craft_sim.supervisor.sim_clock import ClockGovernor

TICK_S = 0.005        # the driver's /clock period (200 Hz wall)
REPORT_S = 0.05       # nodes report 20 times per wall second


def run(governor: ClockGovernor, wall_s: float, node_speed: float, stop_node_at_s: float = math.inf):
    """A node that can process ``node_speed`` simulated seconds per wall second, but never
    past the clock; returns [(wall, clock, node progress)] every tick."""
    history = []
    progress = 0.0
    next_report = 0.0
    for i in range(int(round(wall_s / TICK_S)) + 1):
        wall = i * TICK_S
        clock = governor.step(wall)
        if wall < stop_node_at_s:
            progress = min(clock, progress + node_speed * TICK_S)
            if wall >= next_report:
                governor.report('slow_node', progress, wall)
                next_report += REPORT_S
        history.append((wall, clock, progress))
    return history


def test_no_reports_means_the_asked_rate():
    governor = ClockGovernor(rate_factor=10.0)
    history = run(governor, 5.0, node_speed=math.inf, stop_node_at_s=-1.0)
    assert history[-1][1] == pytest.approx(50.0, rel=1e-9)
    assert governor.holder is None and governor.held_wall_s == 0.0


def test_a_slow_node_sets_the_pace_and_never_lags_more_than_the_lead():
    governor = ClockGovernor(rate_factor=10.0, max_lead_s=1.0)
    history = run(governor, 20.0, node_speed=4.0)
    lags = [clock - progress for _, clock, progress in history]
    assert max(lags) <= 1.0 + 1e-9
    # the clock follows the node's 4 s per s, not the asked 10
    wall, clock, _ = history[-1]
    assert 3.5 * wall < clock < 4.5 * wall
    assert governor.holder == 'slow_node' and governor.held_by['slow_node'] > 0.5 * wall


def test_the_clock_never_runs_faster_than_asked_nor_backwards():
    governor = ClockGovernor(rate_factor=10.0, max_lead_s=1.0)
    history = run(governor, 10.0, node_speed=25.0)   # a node faster than the clock
    steps = [b[1] - a[1] for a, b in zip(history, history[1:])]
    assert min(steps) >= 0.0
    assert max(steps) <= 10.0 * TICK_S * (1 + 1e-9)


def test_a_node_that_goes_quiet_stops_holding_the_clock_without_a_catch_up_jump():
    governor = ClockGovernor(rate_factor=10.0, max_lead_s=1.0, report_timeout_s=1.0)
    history = run(governor, 10.0, node_speed=2.0, stop_node_at_s=4.0)
    at = {round(wall, 3): clock for wall, clock, _ in history}
    held_clock = at[4.0]
    # held within lead of the dead node's last progress until the timeout, then free at x10
    assert at[4.9] <= history[int(4.0 / TICK_S)][2] + 1.0 + 1e-9
    assert at[10.0] - at[6.0] == pytest.approx(40.0, rel=1e-6)
    assert at[6.0] - held_clock < 10.0 * 2.0   # no jump to where a free clock would be
    assert governor.holder is None


def test_a_restarted_node_reports_from_its_new_clock_and_nan_is_ignored():
    governor = ClockGovernor(rate_factor=10.0, max_lead_s=1.0)
    governor.step(0.0)
    governor.report('node', 5.0, 0.0)
    governor.report('node', float('nan'), 0.0)
    assert governor.active(0.0) == {'node': 5.0}
    governor.report('node', 2.0, 0.1)   # respawned: lower progress is taken as it is
    assert governor.active(0.1) == {'node': 2.0}


@pytest.mark.parametrize('name,value', [('rate_factor', 0.0), ('max_lead_s', -1.0),
                                        ('report_timeout_s', float('inf')), ('rate_factor', 'x')])
def test_bad_settings_are_named(name, value):
    with pytest.raises(ValueError, match=name):
        ClockGovernor(**{'rate_factor': 10.0, name: value})
