"""The lift window (MODEL.md §13.3): the launch window's search with the operation, its
candidates haul-in starts of a craft hooked on ``recovery.hooked_s`` before, judged by the
§8 policy as ``predict --operation recovery`` does. No DDS."""
from __future__ import annotations

import json
import math
import shlex

import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.cli.commands.window import _replay_start
from rescue_craft_sim.craft.recovery import relative_motion_sigmas
from rescue_craft_sim.craft.simulation import load_launch_config, simulate_recovery
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number
from rescue_craft_sim.sea.waves import realise_waves
from rescue_craft_sim.windows.launch_window import (MotionForecast, RadarForecast, WindowSettings, hook_on_s,
                                                    search_window, window_message)
from rescue_craft_sim.windows.wave_prediction import WaveForecast

PEAK_FIELDS = ('launch_accel_y_max_g', 'launch_accel_z_up_max_g', 'splash_accel_y_max_g',
               'splash_accel_z_up_max_g', 'wire_tension_max_n', 'collision_force_max_n', 'hull_clearance_min_m')
NOW_S = 100.0


def _perfect_window(config, sea, seed, settings, policy=None):
    """The lift window on a perfect prediction: the true sea as the radar's fit."""
    truth = realise_waves(sea, seed, config.waves)
    forecast = RadarForecast(WaveForecast.perfect_from(truth, NOW_S), config.rao, sea, config.waves, config.fpso)
    return search_window(config, sea, forecast, NOW_S, policy or load_limit_policy(), settings=settings,
                         nominal_seed=seed, operation='recovery')


def test_lift_window_messages():
    assert window_message(0.0, Level.GO, 90.0, operation='recovery') == 'haul in now'
    assert window_message(8.0, Level.GO, 90.0, operation='recovery') == 'haul in in 8 s'
    assert window_message(8.0, Level.CAUTION, 90.0, operation='recovery') == 'haul in in 8 s (CAUTION)'
    assert window_message(8.0, Level.NO_GO, 90.0, operation='recovery') == 'no lift window in the next 90 s'
    assert window_message(0.0, Level.GO, 90.0) == 'launch now'      # the launch's words unchanged


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_calm_water_lift_window_is_haul_in_now_go(design):
    """In calm water nothing moves the craft relative to its hook: no wave can catch the
    rising keel (no re-contact), none can drop it on a slack wire (no snap), the wire carries
    the weight and the ramp's dynamic part only (test_recovery's calm checks), so every haul-in
    is GO and the same: the earliest, now, is advised."""
    config = load_launch_config(design)
    settings = WindowSettings(horizon_s=5.0, candidate_step_s=5.0, ensemble_runs=25, ensemble_candidates=1)
    window = _perfect_window(config, SeaState(hs_m=0.0, tp_s=8.0), 1, settings)
    assert window.operation == 'recovery'
    assert [c.start_s for c in window.candidates] == [NOW_S, NOW_S + 5.0]
    assert window.level_now == Level.GO and window.level_best == Level.GO
    assert window.p_exceed_now == 0.0 and window.best_start_s == NOW_S
    assert window.message == 'haul in now'
    for c in window.candidates:
        assert c.nominal.status == 'recovered' and c.nominal_level == Level.GO
        assert c.recovery.recontact_count == 0 and c.recovery.liftoff_snap_count == 0
        # the haul-in starts at the candidate: hooked recovery.hooked_s after hook-on
        assert c.recovery.lift_start_s == pytest.approx(config.recovery.hooked_s, abs=config.numerics.time_step_s)
    out = window.to_dict()
    assert out['operation'] == 'recovery' and out['candidates'][0]['recovery']['recontact_count'] == 0


def test_lift_window_candidates_replay_as_simulate_operation_recovery(capsys):
    """A candidate's nominal run is exactly the recovery ``simulate --operation recovery`` makes
    hooked on ``recovery.hooked_s`` before its haul-in (a perfect prediction and the scenario's
    seed: the same sea, wind gusts and FPSO motion); the printed replay line gives it."""
    sea, seed = sea_state_by_number(3), 4
    config = load_launch_config('conventional')
    settings = WindowSettings(horizon_s=10.0, candidate_step_s=5.0, ensemble_runs=3, ensemble_candidates=1)
    window = _perfect_window(config, sea, seed, settings)
    assert [c.start_s for c in window.candidates] == [NOW_S, NOW_S + 5.0, NOW_S + 10.0]
    for c in window.candidates:
        replay = simulate_recovery(config.with_overrides({'recovery': {'hook_on_s': hook_on_s(config, c.start_s)}}),
                                   sea, seed)
        assert replay.peaks.status == c.nominal.status
        assert replay.recovery.liftoff_s == pytest.approx(c.recovery.liftoff_s, abs=1e-9)
        assert replay.recovery.recontact_count == c.recovery.recontact_count
        for name in PEAK_FIELDS:
            assert getattr(replay.peaks, name) == pytest.approx(getattr(c.nominal, name), rel=1e-6, abs=1e-9), name
    # the command's replay line for the advised haul-in
    line = _replay_start(window, config)
    assert '--operation recovery' in line and 'recovery.hook_on_s=' in line
    assert cli.main(['simulate', '--sea-state', '3', '--seed', str(seed), '--json'] + shlex.split(line),
                    use_worker=False) == 0
    out = json.loads(capsys.readouterr().out)
    best = next(c for c in window.candidates if c.start_s == window.best_start_s)
    assert out['operation'] == 'recovery'
    assert out['wire_tension_max_kn'] == pytest.approx(best.nominal.wire_tension_max_n / 1000.0, abs=1e-3)
    assert out['hull_clearance_min_m'] == pytest.approx(best.nominal.hull_clearance_min_m, abs=1e-4)
    assert out['collisions'] == best.nominal.collision_count
    assert out['recovery']['recontact_count'] == best.recovery.recontact_count


def test_regular_wave_lift_window_follows_the_wave_phase():
    """In a regular wave (no wind) a recovery's outcome depends on the haul-in only through
    the wave's phase at lift-off: haul-ins one period apart give the same run, and within a
    period the timing matters (a slow lift, a third of the relative velocity's amplitude, is
    caught again by the crest at some phases, not at others). The window advises a haul-in
    whose judged outcome is the best of its ensemble candidates."""
    tp_s = 7.0
    sea = SeaState(hs_m=0.6, tp_s=tp_s, spectrum='regular')
    config = load_launch_config('conventional')
    _, sigma_v = relative_motion_sigmas(config, sea)
    config = config.with_overrides({'recovery': {'lift_speed_m_s': 0.35 * math.sqrt(2.0) * sigma_v}})
    settings = WindowSettings(horizon_s=tp_s, candidate_step_s=1.0, ensemble_runs=1, ensemble_candidates=7)
    window = _perfect_window(config, sea, 3, settings)
    first, last = window.candidates[0], window.candidates[-1]
    assert last.start_s - first.start_s == pytest.approx(tp_s)
    for name in PEAK_FIELDS:    # one period later: the same recovery
        assert getattr(last.nominal, name) == pytest.approx(getattr(first.nominal, name), rel=1e-3, abs=1e-6), name
    assert last.recovery.recontact_count == first.recovery.recontact_count
    severities = [c.nominal_severity for c in window.candidates]
    assert max(severities) > 1.5 * min(severities)          # the timing matters
    recontacts = [c.recovery.recontact_count for c in window.candidates]
    assert min(recontacts) == 0 and max(recontacts) >= 1    # a crest catches some lift-offs, not others
    def rank(c):
        return c.p_exceed, Level(c.level).severity, c.start_s

    best = next(c for c in window.candidates if c.start_s == window.best_start_s)
    assert all(rank(best) <= rank(c) for c in window.candidates if c.p_exceed is not None)


def test_lift_window_refuses_the_motion_source_and_a_timed_entry(capsys):
    """The lift-off is timed to the wave at the craft, which motion-only prediction cannot
    forecast (MODEL.md §11): refused, as a timed entry (a launch option) is."""
    config = load_launch_config('conventional')
    sea = sea_state_by_number(3)
    motion = MotionForecast.__new__(MotionForecast)   # refused before it is used
    with pytest.raises(ValueError, match='radar'):
        search_window(config, sea, motion, NOW_S, load_limit_policy(), operation='recovery')
    for extra in (['--source', 'motion'], ['--timed-entry']):
        assert cli.main(['window', '--operation', 'recovery', '--sea-state', '3', '--at', '150'] + extra,
                        use_worker=False) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and 'radar' in err
