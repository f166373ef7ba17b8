"""The recovery run (MODEL.md §13.4) on the launch's kernel: calm water, the static tension
while hoisting, the concept's stowing (its boom luffed in: stowed, the craft at rest, the
tackle's tension the static moment balance), lift-off in a regular wave below and above the
water's relative speed, the snap load of a craft dropped on its slack wire while hoisting,
and a launch followed by a recovery in one sea.

Why a calm recovery has neither snap load nor re-contact: the water does not move, so once
the hauling wire has lifted the keel clear nothing can bring the surface back to it, and the
wire, carrying the craft's weight plus the winch's bounded acceleration, never goes slack.
"""
from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.craft.recovery import (LiftOffSwing, liftoff_swing, recontact_speed_ratio, regular_wave_liftoff,
                                             relative_motion_sigmas)
from rescue_craft_sim.craft.simulation import simulate_launch, simulate_launch_recovery, simulate_recovery
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.limits import judge_launch_summary, load_limit_policy
from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.dynamics.equations import luff_geometry
from rescue_craft_sim.craft.dynamics.statics import parameter_vector
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number
from still_kernel import HOLD, NO_DISSIPATION, StillRun, drop_on_slack_wire, linear_spring_snap, merge

CALM = SeaState(hs_m=0.0, tp_s=8.0)
HOOKED, HOISTING, STOWING = 5, 7, 8   # layout.PHASES indices of 'hooked', 'hoisting', 'stowing'
RELEASED = 3
STOWED = 0


@pytest.fixture(scope='module', params=['conventional', 'concept'])
def calm_recovery(request):
    config = load_launch_config(request.param)
    return config, simulate_recovery(config, CALM, 1, output_rate_hz=20.0)


def _weight_n(config) -> float:
    return (config.craft.mass_kg + config.wire.hook_mass_kg) * config.environment.gravity_m_s2


def test_calm_recovery_is_go_without_snap_or_recontact(calm_recovery):
    config, result = calm_recovery
    peaks, rec = result.peaks, result.recovery
    assert peaks.status == 'recovered', peaks.failure_reason
    assert rec is not None
    assert rec.recontact_count == 0
    assert rec.liftoff_snap_count == 0
    # at most the touch at hook-on: the concept's boom tip, still settling on its luffing
    # tackle, pulls the just-attached wire to ~0.1 kN for 0.1 s, then the controller takes up
    assert peaks.slack_events <= (1 if config.design == 'concept' else 0)
    assert peaks.collision_count == 0 and peaks.released_collision_count == 0
    assert math.isfinite(rec.liftoff_s) and rec.liftoff_s == rec.first_liftoff_s
    assert rec.lift_start_s == pytest.approx(config.recovery.hooked_s, abs=config.numerics.time_step_s)
    judged = judge_launch_summary(peaks, load_limit_policy(None))
    assert judged['outcome'] == Level.GO, judged


def test_calm_hoisting_tension_is_the_weight(calm_recovery):
    """At constant hoisting speed and at rest once stowed, the wire carries (M_rc + M_lock) g."""
    config, result = calm_recovery
    s = result.series
    assert s is not None
    weight = _weight_n(config)
    steady = (s['phase'] == HOISTING) & (np.abs(s['winch_speed_m_s'] + config.recovery.hoist_speed_m_s) < 1e-9)
    times = s['time_s'][steady]
    if config.design == 'conventional':   # the concept's short hoist below its tip never runs at steady speed
        assert times.size > 0
        later = steady & (s['time_s'] > times[0] + 5.0)     # the speed change's bounce damped out
        assert later.sum() > 20
        assert np.mean(s['wire_tension_n'][later]) == pytest.approx(weight, rel=2e-3)
    end = (s['phase'] == STOWED) & (s['time_s'] > s['time_s'][-1] - 1.0)
    assert end.sum() > 5
    assert np.mean(s['wire_tension_n'][end]) == pytest.approx(weight, rel=2e-3)
    # and the craft ends at the stowed wire length
    assert s['winch_payout_m'][-1] + config.wire.initial_length_m == pytest.approx(
        config.recovery.stowed_wire_length_m, abs=0.05)


def test_calm_concept_recovery_ends_with_its_boom_stowed_and_the_craft_at_rest(calm_recovery):
    """MODEL.md §13.1 step 5: the concept's boom luffs in once the winch has stopped at the
    stowed wire length and the boom's settle time has passed, on the swing-out's tip profile
    reversed; the run ends at β0 with the craft still (calm water: nothing moves it once the
    profile's jerk-limited stop is over). The conventional davit's run ends at the winch's
    stop at the nock, without a luff-in."""
    config, result = calm_recovery
    s, rec = result.series, result.recovery
    assert s is not None and rec is not None
    phases = list(dict.fromkeys(int(c) for c in s['phase']))
    if config.design == 'conventional':
        assert STOWING not in phases and math.isnan(rec.luff_in_start_s)
        return
    assert phases[-2:] == [STOWING, STOWED]
    stowing = s['phase'] == STOWING
    start = s['time_s'][stowing][0]
    # the luff-in waits for the winch's stop plus the settle time, and takes the tip profile's duration
    assert rec.luff_in_start_s > start - config.recovery.hook_on_s + config.concept.boom_settle_s
    p = parameter_vector(config, 0.0)
    travel_m = config.concept.boom_length_m * (p[L.P_BOOM_MAX_RAD] - p[L.P_BETA0])
    assert rec.stowed_s - rec.luff_in_start_s > travel_m / config.concept.tip_speed_m_s
    # stowed: the boom at its start angle (on its rest), the craft at rest at the stowed length
    assert math.degrees(s['beta_rad'][-1]) == pytest.approx(config.concept.boom_start_deg, abs=0.05)
    assert math.hypot(s['craft_vy_m_s'][-1], s['craft_vz_m_s'][-1]) < 5e-3
    assert s['winch_payout_m'][-1] + config.wire.initial_length_m == pytest.approx(
        config.recovery.stowed_wire_length_m, abs=0.05)
    # judged as hoisting is: no hull contact, accelerations of the swing-out's few hundredths of g
    assert result.peaks.collision_count == 0 and s['hull_clearance_m'][stowing].min() > 0.5
    assert np.abs(s['craft_ay_m_s2'][stowing]).max() < 0.05 * config.environment.gravity_m_s2
    # the tackle's largest load while stowing is the static one at β_max, where the luff-in starts
    assert rec.stowing_luff_tension_max_n == pytest.approx(_static_luff_tension_n(config, p, p[L.P_BOOM_MAX_RAD]),
                                                            rel=0.01)


def _static_luff_tension_n(config, p: np.ndarray, beta_rad: float) -> float:
    """The luffing tackle's tension that holds the boom still at β with the craft hanging
    plumb from its tip (FPSO upright): the moment of boom, craft and hook about the hinge,
    ``(M_boom + M_rc + M_lock) g l_boom sin β``, over the tackle's lever arm dL/dβ."""
    total_kg = config.concept.boom_mass_kg + config.craft.mass_kg + config.wire.hook_mass_kg
    _, lever_m = luff_geometry(p, beta_rad)
    return total_kg * config.environment.gravity_m_s2 * config.concept.boom_length_m * math.sin(beta_rad) / lever_m


def test_slow_luff_in_tackle_tension_is_the_static_moment_balance():
    """A slow luff-in (tip at 0.2 m/s) in calm water: the luffing tackle holds the boom by the
    moment balance about the hinge at every angle of the profile's steady part. What is left
    is dynamic and small: at constant tip speed the boom's and craft's centripetal v²/l_boom
    (2.8 mm/s²) acts along the boom (no moment), and the craft's pendulum swing left by the
    0.1 m/s² start ramp tilts the wire by ~1°; the ramps themselves (1.5° of boom angle at
    each end at this speed) and the boom rest at β0 are left out. Measured: 0.18 % at most."""
    config = load_launch_config('concept')
    config = replace(config, concept=replace(config.concept, tip_speed_m_s=0.2))
    result = simulate_recovery(config, CALM, 1, output_rate_hz=20.0)
    assert result.peaks.status == 'recovered', result.peaks.failure_reason
    s = result.series
    p = parameter_vector(config, 0.0)
    beta = s['beta_rad']
    steady = (s['phase'] == STOWING) & (beta > math.radians(15.0)) & (beta < math.radians(90.0))
    assert steady.sum() > 1000
    static = np.array([_static_luff_tension_n(config, p, b) for b in beta[steady]])
    assert np.abs(s['luff_tension_n'][steady] / static - 1.0).max() < 5e-3


def test_the_conventional_recovery_is_unchanged_by_the_concept_stowing():
    """The concept's stowing touches nothing of the conventional davit's run: its peaks in sea
    state 5 (seed 1) are, bit for bit, those before the luff-in was built."""
    config = load_launch_config('conventional')
    result = simulate_recovery(config, sea_state_by_number(5), 1)
    peaks, rec = result.peaks, result.recovery
    assert rec is not None and math.isnan(rec.luff_in_start_s) and rec.stowing_luff_tension_max_n == 0.0
    assert (peaks.status, peaks.collision_count, peaks.slack_events, peaks.snap_events) == ('recovered', 12, 3, 4)
    assert peaks.wire_tension_max_n == 68613.97609299814
    assert peaks.collision_force_max_n == 135188.1534124275
    assert peaks.launch_accel_y_max_g == 3.6898278385857703
    assert peaks.splash_accel_z_up_max_g == 0.8698748778854322
    assert (rec.first_liftoff_s, rec.hoist_start_s, rec.stowed_s) == (15.625, 17.795, 66.045)
    assert rec.hooked_relative_speed_max_m_s == 1.2935678644651951


def test_regular_wave_recontact_below_the_relative_speed_and_none_above():
    """A regular wave (MODEL.md §6's option): lifting at a quarter of the relative velocity's
    amplitude between hook and water the crest catches the rising keel again (and lifts it off
    the wire: a snap); at twice it the hoist outruns the water, no re-contact. The DNV
    cross-check says the same of both. (Snap loads after lift-off at the fast lift are not
    excluded: a craft snatched from the water at ~1.9 m/s can bounce on the shock absorber
    until its wire goes slack; docs/recovery.md gives the measured sweep.)"""
    config = load_launch_config('conventional')
    sea = SeaState(hs_m=2.0, tp_s=7.0, spectrum='regular')
    _, sigma_v = relative_motion_sigmas(config, sea)
    amplitude_v = math.sqrt(2.0) * sigma_v
    outcomes = {}
    for factor in (0.25, 2.0):
        run = replace(config, recovery=replace(config.recovery, lift_speed_m_s=factor * amplitude_v))
        result = simulate_recovery(run, sea, 3)
        assert result.peaks.status == 'recovered', result.peaks.failure_reason
        outcomes[factor] = result.recovery
    slow, fast = outcomes[0.25], outcomes[2.0]
    assert slow.recontact_count >= 1
    assert slow.liftoff_snap_count >= 1
    assert not slow.dnv_hoist_outruns_water
    assert fast.recontact_count == 0
    assert fast.dnv_hoist_outruns_water


def test_a_launch_ignores_the_recovery_parameters():
    """The recovery's slots change nothing in a launch (the launch's own bit-for-bit checks are
    test_kernel_equivalence.py and test_dynamics_v4.py)."""
    config = load_launch_config('conventional')
    other = replace(config, recovery=replace(config.recovery, lift_speed_m_s=0.3, hooked_s=3.0))
    a = simulate_launch(config, CALM, 1).peaks
    b = simulate_launch(other, CALM, 1).peaks
    assert replace(a, simulated_s=0.0) == replace(b, simulated_s=0.0)
    assert a.status == 'released'


def test_simulate_operation_recovery_json_and_set_errors(capsys):
    """`simulate --operation recovery`: the launch's JSON plus the recovery object, judged; a bad
    `--set recovery.KEY=VALUE` is one line and exit status 2, nothing simulated."""
    status = cli.main(['simulate', '--operation', 'recovery', '--hs', '0', '--tp', '8', '--json'], use_worker=False)
    out = json.loads(capsys.readouterr().out)
    assert status == 0
    assert out['operation'] == 'recovery' and out['status'] == 'recovered'
    assert out['judgement']['outcome'] == Level.GO
    assert out['recovery']['recontact_count'] == 0 and out['recovery']['dnv_hoist_outruns_water'] is True
    assert out['release_time_s'] is None
    for bad in ('recovery.lift_speed_m_s=-1', 'recovery.nope=1'):
        try:
            status = cli.main(['simulate', '--operation', 'recovery', '--sea-state', '5', '--set', bad],
                              use_worker=False)
        except SystemExit as stop:   # argparse's own errors
            status = stop.code
        err = capsys.readouterr().err.strip()
        assert status == 2 and len(err.splitlines()) == 1 and 'recovery' in err


def test_hook_on_leaves_the_craft_state_continuous():
    """Sea state 5: at hook-on the wire is attached at its current length (u = 0, the winch at
    rest), so the craft's position and velocity go on without a jump: from the step before
    hook-on to the step of it they change by no more than their rates over one step allow."""
    config = load_launch_config('conventional')
    dt = config.numerics.time_step_s
    result = simulate_recovery(config, sea_state_by_number(5), 1, output_rate_hz=1.0 / dt)
    s = result.series
    assert s is not None
    i = int(np.flatnonzero(s['phase'] == HOOKED)[0])     # the first 'hooked' sample
    assert s['time_s'][i] == pytest.approx(config.recovery.hook_on_s, abs=1e-9)
    assert_one_step_apart(s, i - 1, s, i, dt)


def assert_one_step_apart(before: dict, i: int, after: dict, j: int, dt: float) -> None:
    """The craft's position and velocity from sample ``before[i]`` to ``after[j]`` (one step
    later) change by no more than their rates over one step allow: no jump."""
    for position, velocity, accel in (('craft_y_m', 'craft_vy_m_s', 'craft_ay_m_s2'),
                                      ('craft_z_m', 'craft_vz_m_s', 'craft_az_m_s2')):
        assert after['time_s'][j] - before['time_s'][i] == pytest.approx(dt, abs=1e-9)
        rates = np.concatenate([before[velocity][max(i - 1, 0):i + 1], after[velocity][j:j + 2]])
        accels = np.concatenate([before[accel][max(i - 1, 0):i + 1], after[accel][j:j + 2]])
        assert abs(after[position][j] - before[position][i]) <= 1.5 * np.max(np.abs(rates)) * dt + 1e-9
        assert abs(after[velocity][j] - before[velocity][i]) <= 1.5 * np.max(np.abs(accels)) * dt + 1e-9


def test_recontact_speed_ratio_of_a_regular_wave():
    """The steepest chord ahead of a lift-off (docs/recovery.md): none from the crest, the
    tangent from the trough (1 − cos φ = φ sin φ: φ = 2.331, sin φ = 0.7246), the water's own
    peak velocity from the mean level rising, and never more than that from any phase."""
    assert recontact_speed_ratio(0.5 * math.pi) == pytest.approx(0.0, abs=1e-6)
    assert recontact_speed_ratio(-0.5 * math.pi) == pytest.approx(0.7246, abs=2e-4)
    assert recontact_speed_ratio(0.0) == pytest.approx(1.0, abs=1e-6)
    phases = np.linspace(-math.pi, math.pi, 73)
    assert max(recontact_speed_ratio(float(t)) for t in phases) <= 1.0 + 1e-9
    # a head start lowers it: the keel begins above the surface
    assert recontact_speed_ratio(-0.5 * math.pi, 0.1) < recontact_speed_ratio(-0.5 * math.pi)


def _regular_recovery(config, sea, seed, lift_speed_m_s, series=False):
    # re-contact is possible only before the keel clears the crests (the hoist starts there):
    # the run is cut 35 s after hook-on (not stowed then, which changes nothing before)
    run = replace(config, recovery=replace(config.recovery, lift_speed_m_s=lift_speed_m_s,
                                           max_duration_s=config.recovery.alongside_s + 35.0))
    return simulate_recovery(run, sea, seed, output_rate_hz=100.0 if series else None)


@pytest.mark.parametrize('design,seed', [
    ('conventional', 3), ('conventional', 7), ('concept', 3), ('concept', 6),
    # the one phase of eight the derivation does not meet (docs/recovery.md: 1.58 x): its keel
    # travels ~3.5 m across the wave as it swings, which the fitted surface at the lift-off point
    # cannot represent; strict, so that a model that meets it says so
    pytest.param('concept', 1, marks=pytest.mark.xfail(strict=True, raises=AssertionError,
                                                       reason='the concept at wave phase 1: simulated 1.58 x '
                                                              'the analytic threshold'))])
def test_recontact_threshold_is_where_the_keel_outruns_the_water(design, seed):
    """MODEL.md §13.4: re-contact disappears as the lifting speed rises, in a regular wave, and
    the threshold is the speed at which the hook outruns the water (docs/recovery.md derives
    it). The water below the keel rises again after lift-off not at its peak velocity a ω
    all the way but along the sinusoid, so the keel has outrun it once its speed is the
    steepest chord of the surface ahead of the lift-off point: a ω × recontact_speed_ratio
    of the lift-off phase, with the keel's head start above the surface (its height at
    lift-off plus the wire's stretch beyond the weight, (T0 − W)/K, that the craft rises by
    as it settles on the wire) and the craft's pendulum swing from its wire angle at lift-off
    (it sinks towards the plumb line below the point it hangs from by ℓ (cos φ − cos φ0)).
    The simulated threshold (bisected on the lift speed) lies within 10 % of that, for both
    designs. The conventional craft is lifted within 3° of plumb: at and above a ω (the worst
    phase's threshold without a swing) none of its runs re-contacts. The concept's, lifted at
    up to 24° from below its boom tip (it swings 2-5 m about it while hooked afloat on its
    short wire), sinks 0.4-0.9 m within a second or two of lift-off: at seed 3 it re-contacts
    above a ω, as the swing's threshold says (1.14 a ω)."""
    config = load_launch_config(design)
    tp_s = 7.0
    sea = SeaState(hs_m=2.0, tp_s=tp_s, spectrum='regular')
    omega = 2.0 * math.pi / tp_s
    _, sigma_v = relative_motion_sigmas(config, sea)
    amplitude_v = math.sqrt(2.0) * sigma_v

    def recontacts(factor: float) -> int:
        rec = _regular_recovery(config, sea, seed, factor * amplitude_v).recovery
        assert rec is not None and math.isfinite(rec.first_liftoff_s)
        return rec.recontact_count

    grid = np.round(np.arange(0.30, 1.51, 0.05), 2)
    wet = [float(f) for f in grid if recontacts(float(f)) > 0]
    assert wet, 'no re-contact even at the slowest lift: the sweep says nothing'
    if design == 'conventional':
        assert max(wet) < 1.0      # the hook outruns the water's peak velocity: none from there up
    low, high = max(wet), max(wet) + 0.05
    for _ in range(4):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if recontacts(middle) > 0 else (low, middle)
    result = _regular_recovery(config, sea, seed, high * amplitude_v, series=True)
    s, rec = result.series, result.recovery
    assert s is not None and rec is not None and rec.recontact_count == 0
    phase, head_start_m, amplitude_m = regular_wave_liftoff(config, s, omega, rec.first_liftoff_s)
    # the fit samples the water at the craft's own y, which the concept's swings 2-5 m about its
    # tip while hooked (k Δy up to 0.4 rad): its amplitude is the transfer's within 6 %, not 2 %
    assert amplitude_m == pytest.approx(amplitude_v / omega, rel=0.02 if design == 'conventional' else 0.06)
    swing = liftoff_swing(config, s, rec.first_liftoff_s)
    assert abs(math.degrees(swing.angle_rad)) < (3.0 if design == 'conventional' else 25.0)
    predicted = recontact_speed_ratio(phase, head_start_m / amplitude_m, swing, amplitude_m, omega)
    assert 0.0 < predicted < 1.5
    assert high == pytest.approx(predicted, rel=0.10), (low, high, predicted)


def test_a_craft_lifted_at_an_angle_sinks_as_it_swings_to_plumb():
    """The swing term of the re-contact threshold: a pendulum released at rest at φ0 sinks by
    ℓ (1 − cos φ0) at a quarter of its period and is back at its start height at half of it;
    lifted plumb it does not sink; lifted at an angle from the mean level rising (θ0 = 0,
    where a plumb lift needs exactly a ω) it needs more than a ω."""
    g = load_launch_config('conventional').environment.gravity_m_s2
    swing = LiftOffSwing(length_m=10.0, angle_rad=math.radians(20.0), rate_rad_s=0.0, gravity_m_s2=g)
    quarter = 0.5 * math.pi * math.sqrt(10.0 / g)
    drop = swing.drop_m(np.array([quarter, 2.0 * quarter]))
    assert drop[0] == pytest.approx(10.0 * (1.0 - math.cos(math.radians(20.0))), rel=1e-9)
    assert drop[1] == pytest.approx(0.0, abs=1e-9)
    plumb = LiftOffSwing(length_m=10.0, angle_rad=0.0, rate_rad_s=0.0, gravity_m_s2=g)
    assert recontact_speed_ratio(0.0, 0.0, plumb, 1.0, 0.9) == pytest.approx(recontact_speed_ratio(0.0), abs=1e-12)
    assert recontact_speed_ratio(0.0, 0.0, swing, 1.0, 0.9) > 1.0 + 1e-3


def _hoisting_on_a_still_winch(payout_m: float) -> StillRun:
    """The recovery's kernel with the craft lifted off and hanging in the air ``payout_m``
    below the stowed wire length's start (the FPSO at rest, no waves, wind or dissipation,
    the absorber off), in the hoisting phase with the winch at rest."""
    run = StillRun('conventional', merge(HOLD, NO_DISSIPATION, {'wire': {'shock_absorber': False}}),
                   operation='recovery')
    run.x[:] = 0.0
    run.x[L.X_S] = payout_m
    for slot in (L.C_T_HOOK_ON, L.C_T_LIFT, L.C_T_FIRST_LIFTOFF, L.C_T_LIFTOFF, L.C_T_HOIST):
        run.ctl[slot] = 0.0
    run.ctl[L.C_PHASE] = HOISTING
    run.ctl[L.C_RELEASED] = 0.0       # on the wire
    run.ctl[L.C_FALL_SPEED_CMD] = 0.0
    run.ctl[L.C_WAS_TAUT] = 0.0       # it starts slack: the drop
    run.ctl[L.C_WET_PREV] = 0.0
    return run


@pytest.mark.parametrize('drop_m', [0.2, 0.5, 1.0])
def test_snap_load_of_a_craft_dropped_on_its_slack_wire_while_hoisting(drop_m):
    """MODEL.md §13.4 (as §10 for the launch): on the recovery's kernel, the craft and hook
    (mass M) dropped by Δ onto the slack wire (EA/L in series with the davit arm, K, the
    absorber off) snap it taut at M g (1 + √(1 + 2 K Δ / (M g))) within 2 %; the recovery
    counts each slack-to-taut event after lift-off and takes the peak as its snap load.
    Undamped, the craft bounces off the wire and snaps it again, each time as high."""
    run = _hoisting_on_a_still_winch(6.0)
    out = drop_on_slack_wire(run, drop_m)
    tension = run.column(out, 'wire_tension_n')
    assert run.ctl[L.C_STATUS] == 0 and np.all(out[:, 1] == HOISTING)
    assert np.all(run.column(out, 'draft_m') == 0.0)            # in the air throughout
    assert tension[0] == 0.0
    exact, _stiffness, _mass = linear_spring_snap(run, drop_m)
    assert tension.max() == pytest.approx(exact, rel=0.02)
    taut = tension > 0.0
    snaps = int(np.count_nonzero(taut[1:] & ~taut[:-1]))
    assert snaps >= 1
    assert run.peaks[L.K_LIFTOFF_SNAP_COUNT] == snaps
    assert run.peaks[L.K_LIFTOFF_TENSION_MAX] == tension.max()


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_launch_then_recovery_in_one_sea_hands_the_craft_over_without_a_jump(design):
    """MODEL.md §13.4: a launch, then the recovery of the same craft in the same sea and seed
    (sea state 4). The recovery hooks on where the launch ended, from its state: the launch's
    last sample and the recovery's first are the same time and the same craft position and
    velocity, and the step after hook-on changes them by no more than their rates allow. The
    recovery leg rides the same sea: the FPSO's motion is the one a recovery of that seed on
    its own sees (and not another seed's)."""
    config = load_launch_config(design)
    dt = config.numerics.time_step_s
    sea = sea_state_by_number(4)
    both = simulate_launch_recovery(config, sea, 1, output_rate_hz=1.0 / dt)
    launch, recovery = both.launch, both.recovery
    assert launch.peaks.status == 'released' and recovery is not None
    a, b = launch.series, recovery.series
    assert a is not None and b is not None
    assert a['phase'][-1] == RELEASED and b['phase'][0] == HOOKED
    assert a['time_s'][-1] == b['time_s'][0] == both.hook_on_s == launch.end_time_s
    for name in ('craft_y_m', 'craft_z_m', 'craft_vy_m_s', 'craft_vz_m_s', 'theta_rad', 'nock_z_m'):
        assert b[name][0] == pytest.approx(a[name][-1], abs=1e-12), name
    assert_one_step_apart(a, a['time_s'].size - 1, b, 1, dt)
    assert recovery.recovery is not None and math.isfinite(recovery.recovery.liftoff_s)
    assert recovery.peaks.status == 'recovered', recovery.peaks.failure_reason
    if design == 'conventional':   # the same realisation: a recovery of this seed alone sees this FPSO
        alone_config = replace(config, recovery=replace(config.recovery, hook_on_s=both.hook_on_s,
                                                        max_duration_s=config.recovery.alongside_s + 20.0))
        for seed, same in ((1, True), (2, False)):
            alone = simulate_recovery(alone_config, sea, seed, output_rate_hz=1.0 / dt).series
            assert alone is not None
            k = int(np.argmin(np.abs(alone['time_s'] - both.hook_on_s)))
            n = min(alone['time_s'].size - k, 2000)
            np.testing.assert_allclose(alone['time_s'][k:k + n], b['time_s'][:n], rtol=0, atol=1e-9)
            matches = np.allclose(alone['nock_z_m'][k:k + n], b['nock_z_m'][:n], rtol=0, atol=1e-9)
            assert matches == same, seed


def test_simulate_operation_launch_recovery_json(capsys):
    """`simulate --operation launch-recovery`: the recovery judged, the launch under launch_run,
    hook-on where the launch ended (its winch start plus its simulated time)."""
    status = cli.main(['simulate', '--operation', 'launch-recovery', '--hs', '0', '--tp', '8', '--json'],
                      use_worker=False)
    out = json.loads(capsys.readouterr().out)
    assert status == 0
    assert out['operation'] == 'launch-recovery' and out['status'] == 'recovered'
    assert out['launch_run']['status'] == 'released' and out['launch_run']['judgement']['outcome'] == Level.GO
    assert out['judgement']['outcome'] == Level.GO and out['recovery']['recontact_count'] == 0
    config = load_launch_config('conventional')
    assert out['hook_on_s'] == pytest.approx(config.sequence.winch_start_s - config.sequence.hang_s
                                             + out['launch_run']['simulated_s'], abs=1e-3)
