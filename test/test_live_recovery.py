"""A live recovery (MODEL.md §13; docs/recovery.md "Live"): the launch_dynamics core without
middleware (the node over DDS: test/test_nodes_recovery_start.py).

- a LaunchSession with ``operation='recovery'`` on the same stepping as a launch, fed FPSO
  motion in pieces, is the offline recovery hooked on at the same time: same status,
  peaks, recovery outcome and craft samples (time kept relative to the session's start:
  equal to rounding, as the launch's test in test_live_timed_entry.py);
- DynamicsStage.start(..., operation='recovery') starts it at the newest motion stamp, refuses
  while a launch or a recovery runs and before any motion, and publishes the recovery's phases
  and events (hook-on, haul-in, lift-off, hoisting, the concept's luff-in, stowed, finished with
  the outcome);
- the live limit monitor judges the recovery's phases in the launch criteria's phases as the
  kernel fills their peaks (integrator.judged_phase, MODEL.md §13.2), the time alongside not at
  all (the kernel judges from hook-on), and a new operation clears the last one's peaks.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.craft.simulation import LaunchSession, load_launch_config, simulate_ensemble
from rescue_craft_sim.live.stages import DynamicsStage, EventOutput, PhaseOutput
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import realise_waves
from rescue_craft_sim.vessel.fpso_motion import FpsoResponse
from rescue_craft_sim.vessel.rao import load_rao_table
from session_feed import feed_in_pieces

SEA = sea_state_by_number(5)
SEED = 7
START_S = 40.0        # live: the craft floats alongside from here, hooked on alongside_s later


def motion_record(config, t_from_s=30.0, t_to_s=400.0):
    waves = realise_waves(SEA, SEED, config.waves)
    return FpsoResponse(waves, load_rao_table(config.fpso.rao_path())).motion(np.arange(t_from_s, t_to_s, 0.02))


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_a_live_recovery_fed_in_pieces_is_the_offline_recovery(design):
    config = load_launch_config(design)
    hook_on = START_S + config.recovery.alongside_s
    offline_config = load_launch_config(design, overrides={'recovery': {'hook_on_s': hook_on}})
    motion = motion_record(config)
    offline = simulate_ensemble(offline_config, SEA, [SEED], base_motions=[motion], output_rate_hz=20.0,
                                return_series=True, operation='recovery')[0]
    session = LaunchSession(config, SEA, SEED, START_S, operation='recovery')
    samples = feed_in_pieces(session, motion, advance_every=5)
    live, off = session.peaks(), offline.peaks
    assert live.status == off.status == 'recovered'
    for name in ('splash_accel_z_up_max_g', 'launch_accel_y_max_g', 'wire_tension_max_n',
                 'collision_count', 'hull_clearance_min_m', 'simulated_s'):
        assert getattr(live, name) == pytest.approx(getattr(off, name), rel=1e-9, abs=1e-12), name
    assert math.isnan(live.release_time_s) and math.isnan(off.release_time_s)   # nothing released
    live_rec, off_rec = session.recovery_outcome().to_dict(), offline.recovery.to_dict()
    for name, value in off_rec.items():
        assert live_rec[name] == pytest.approx(value, rel=1e-9, abs=1e-12, nan_ok=True), name
    assert math.isfinite(off_rec['liftoff_s']) and math.isfinite(off_rec['stowed_s'])
    # the craft samples: the same grid and the same values
    t_live = np.array([s['time_s'] for s in samples])
    np.testing.assert_allclose(t_live, offline.series['time_s'], rtol=0, atol=1e-9)
    np.testing.assert_allclose([s['wire_tension_n'] for s in samples], offline.series['wire_tension_n'],
                               rtol=1e-9, atol=1e-6)
    phases = [s['phase'] for s in samples]
    assert phases[0] == 'alongside' and phases[-1] == 'stowed'
    kinds = [kind for _, kind, _ in session.events]
    order = [kind for kind in kinds if kind in ('hook_on', 'haul_in', 'lift_off', 'hoist', 'luff_in', 'stowed', 'end')]
    # the concept's short hoist below its tip may reach the stowed length before it is clear to
    # hoist; its boom then luffs in before it is stowed
    hoisted = math.isfinite(off_rec['hoist_start_s'])
    luffed = ['luff_in'] if design == 'concept' else []
    assert order == ['hook_on', 'haul_in', 'lift_off'] + (['hoist'] if hoisted else []) + luffed + ['stowed', 'end']
    hook_t = next(t for t, kind, _ in session.events if kind == 'hook_on')
    assert hook_t == pytest.approx(hook_on, abs=1e-6)
    lift_t = next(t for t, kind, _ in session.events if kind == 'lift_off')
    assert lift_t == pytest.approx(hook_on + off_rec['first_liftoff_s'], abs=1e-6)
    assert ('snap' in kinds) == (off_rec['liftoff_snap_count'] > 0)
    assert ('recontact' in kinds) == (off_rec['recontact_count'] > 0)


def test_a_recovery_takes_no_timed_entry():
    config = load_launch_config('conventional', overrides={'sequence': {'timed_entry': True}})
    with pytest.raises(ValueError, match='timed entry'):
        LaunchSession(config, SEA, SEED, START_S, operation='recovery')
    with pytest.raises(ValueError, match='launch or recovery'):
        LaunchSession(load_launch_config('conventional'), SEA, SEED, START_S, operation='landing')


def _drive(stage, motion, until_s=math.inf):
    outputs = []
    for i in range(motion.time_s.size):
        if motion.time_s[i] > until_s:
            break
        outputs += stage.motion(float(motion.time_s[i]), motion.displacement[:, i], motion.velocity[:, i],
                                motion.acceleration[:, i])
    return outputs


def test_the_stage_starts_a_recovery_refuses_while_running_and_publishes_its_phases_and_events():
    config = load_launch_config('conventional')
    stage = DynamicsStage(config)
    started, why = stage.start(SEA, SEED, operation='recovery')
    assert not started and 'no FPSO motion' in why
    motion = motion_record(config)
    _drive(stage, motion, until_s=START_S)
    started, why = stage.start(SEA, SEED, operation='recovery')
    assert started and 'recovery 1 started' in why and stage.session.operation == 'recovery'
    assert stage.session.start_time_s == pytest.approx(START_S, abs=0.021)
    for operation in ('launch', 'recovery'):
        refused, why = stage.start(SEA, SEED, operation=operation)
        assert not refused and 'a recovery is running' in why
    outputs = _drive(stage, motion)
    phases = [o.phase for o in outputs if isinstance(o, PhaseOutput)]
    assert phases == ['alongside', 'hooked', 'lift_off', 'hoisting', 'stowed']
    events = [o for o in outputs if isinstance(o, EventOutput)]
    kinds = [e.kind for e in events]
    assert {'hook_on', 'haul_in', 'lift_off', 'hoist', 'stowed', 'end'} <= set(kinds)
    assert kinds[-1] == 'finished'
    detail = events[-1].detail
    assert detail['status'] == 'recovered' and detail['operation'] == 'recovery'
    assert math.isfinite(detail['recovery']['liftoff_s'])
    level, message, values = stage.status()
    assert values['status'] == 'recovered' and 'recovery 1' in message
    # finished: a launch may start now, and it publishes its first phase again
    started, why = stage.start(SEA, SEED)
    assert started and why.startswith('launch')
    outputs = stage.motion(float(motion.time_s[-1]) + 0.02, motion.displacement[:, -1], motion.velocity[:, -1],
                           motion.acceleration[:, -1])
    assert [o.phase for o in outputs if isinstance(o, PhaseOutput)] == ['stowed']


def test_the_limit_monitor_judges_recovery_phases_as_the_kernel_fills_their_peaks():
    from rescue_craft_sim.decision.limits import NOT_JUDGED, LimitMonitor, _phase_group
    assert _phase_group('alongside') == NOT_JUDGED      # judged from hook-on, as the kernel does
    assert _phase_group('hooked') == _phase_group('lift_off') == 'splash'   # re-contact: splash-zone levels
    assert _phase_group('hoisting') == 'launch'        # hanging beside the hull
    from rescue_craft_sim.live.stages import LimitReport
    from rescue_craft_sim.decision.limits import load_limit_policy
    report = LimitReport(LimitMonitor(load_limit_policy()), 'conventional')

    def judged():
        return {c.name for c in report.monitor.status() if math.isfinite(c.value)}
    report.set_phase('lowering')
    report.monitor.update_acceleration(1.0, 0.5 * 9.81, 0.0)
    assert 'accel_y_launch' in judged()
    report.set_phase('released')
    report.set_phase('alongside')      # a recovery after the launch: a new operation
    assert not judged()
    # alongside (a hull contact there reached 1 g sideways in sea state 5): not judged, as offline
    report.monitor.update_acceleration(2.0, 1.0 * 9.81, 0.5 * 9.81)
    assert not judged()
    report.set_phase('hooked')
    report.monitor.update_acceleration(3.0, 0.0, 0.5 * 9.81)   # a slam hooked afloat: splash levels
    assert 'accel_z_up_splash' in judged() and 'accel_z_up_launch' not in judged()
    for phase in ('lift_off', 'hoisting', 'stowed'):   # the recovery's end keeps its peaks ...
        report.set_phase(phase)
    assert 'accel_z_up_splash' in judged()
    report.set_phase('stowed')         # ... a launch after it (its first phase again) clears them
    assert not judged()


def test_a_live_launch_then_recovery_is_the_offline_one_hooked_on_where_the_launch_ended():
    from rescue_craft_sim.craft.simulation import simulate_launch_recovery
    config = load_launch_config('conventional')
    motion = motion_record(config, t_to_s=500.0)
    stage = DynamicsStage(config)
    _drive(stage, motion, until_s=START_S)
    started, why = stage.start(SEA, SEED, operation='launch_recovery')
    assert started and 'then its recovery' in why, why
    start = stage.session.start_time_s
    outputs = _drive(stage, motion)
    offline_config = load_launch_config('conventional', overrides={
        'sequence': {'winch_start_s': start + config.sequence.hang_s}})
    offline = simulate_launch_recovery(offline_config, SEA, SEED, base_motion=motion)
    assert offline.launch.peaks.status == 'released' and offline.recovery is not None
    finished = [o.detail for o in outputs if isinstance(o, EventOutput) and o.kind == 'finished']
    assert [f['status'] for f in finished] == ['released', 'recovered']
    for name in ('release_time_s', 'splash_accel_z_up_max_g', 'wire_tension_max_n'):
        assert finished[0][name] == pytest.approx(getattr(offline.launch.peaks, name), rel=1e-9), name
    hand = next(o for o in outputs if isinstance(o, EventOutput) and o.kind == 'hand_over')
    assert 'hooked on at' in hand.detail
    assert stage.session.start_time_s == pytest.approx(offline.hook_on_s, abs=1e-6)
    for name, value in offline.recovery.recovery.to_dict().items():
        assert finished[1]['recovery'][name] == pytest.approx(value, rel=1e-9, abs=1e-12, nan_ok=True), name
    phases = [o.phase for o in outputs if isinstance(o, PhaseOutput)]
    assert phases[phases.index('released'):][:3] == ['released', 'alongside', 'hooked']
    assert phases[-1] == 'stowed'
    # no jump in the craft's state at hook-on: the samples either side are a step apart
    craft = [o for o in outputs if hasattr(o, 'position_yz')]
    times = np.array([c.t_s for c in craft])
    i = int(np.searchsorted(times, offline.hook_on_s))
    gap = np.abs(np.array(craft[i + 1].position_yz) - np.array(craft[i - 1].position_yz))
    assert np.all(gap < 0.2), gap


def test_the_scene_takes_a_recovery_phases_and_draws_no_wire_alongside():
    from rescue_craft_sim.live.scene import OFF_THE_WIRE, PHASES
    for phase in ('alongside', 'hooked', 'lift_off', 'hoisting', 'stowed'):
        assert phase in PHASES
    assert 'alongside' in OFF_THE_WIRE and 'hooked' not in OFF_THE_WIRE
