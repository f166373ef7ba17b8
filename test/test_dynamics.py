"""Physics checks of the launch dynamics (MODEL.md §10) and the integrator's contracts.

Each test sets up a situation with a known answer (a textbook solution or a conservation
law) and would fail if the equations of motion or the force laws were wrong.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import eigh

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.dynamics.integrator import evaluate
from rescue_craft_sim.vessel.fpso_motion import FpsoResponse, body_point_kinematics
from rescue_craft_sim.craft.dynamics.statics import (parameter_vector, static_floating_draft_m,
                                                     static_hang_tension_n, static_wire_elongation_m)
from rescue_craft_sim.craft.simulation import (LaunchSession, initial_state, load_launch_config, mechanical_energy_j,
                                               simulate_ensemble, simulate_launch)
from rescue_craft_sim.vessel.rao import load_rao_table
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import realise_waves
from session_feed import feed_in_pieces
from still_kernel import (CALM, HOLD, NO_DISSIPATION, StillRun, drop_on_slack_wire, linear_spring_snap,
                          merge)


@pytest.mark.parametrize('design', ['conventional', 'concept'])
@pytest.mark.parametrize('absorber', [True, False])
def test_static_hang_tension_equals_weight_and_craft_stays_at_rest(design, absorber):
    run = StillRun(design, merge(HOLD, {'wire': {'shock_absorber': absorber}}))
    out = run.run(20.0, rate_hz=10.0)
    tension = run.column(out, 'wire_tension_n')
    expected = static_hang_tension_n(run.config)
    assert expected == pytest.approx((3700 + 40) * 9.81)
    np.testing.assert_allclose(tension, expected, rtol=1e-9)
    assert np.max(np.abs(run.column(out, 'craft_az_m_s2'))) < 1e-8
    assert np.max(np.abs(run.column(out, 'craft_ay_m_s2'))) < 1e-8
    assert np.ptp(run.column(out, 'craft_z_m')) < 1e-9


def linearised_double_pendulum(config, length_m: float) -> tuple:
    """Frequencies (rad/s) and mode shapes of the hook (point mass at L) and craft (rigid
    body, CoG l_rc below the hook) swinging in the plane, small angles, rigid wire."""
    m_l, m_c = config.wire.hook_mass_kg, config.craft.mass_kg
    l_rc, inertia, g = config.wire.hook_to_cog_m, config.craft.roll_inertia_kg_m2, 9.81
    mass = np.array([[(m_l + m_c) * length_m**2, m_c * length_m * l_rc],
                     [m_c * length_m * l_rc, m_c * l_rc**2 + inertia]])
    stiffness = np.diag([(m_l + m_c) * g * length_m, m_c * g * l_rc])
    omega2, shapes = eigh(stiffness, mass)
    return np.sqrt(omega2), shapes


@pytest.mark.parametrize('paid_out_m', [0.0, 14.0])
@pytest.mark.parametrize('mode', [0, 1])
def test_small_swings_have_the_linearised_double_pendulum_frequency(paid_out_m, mode):
    run = StillRun('conventional', merge(HOLD, NO_DISSIPATION))
    run.x[L.X_S] = paid_out_m                        # a longer wire, no winch motion
    run.x[L.X_U] = static_wire_elongation_m(run.p, static_hang_tension_n(run.config),
                                            run.config.wire.initial_length_m + paid_out_m)
    length = run.config.wire.initial_length_m + paid_out_m + run.x[L.X_U]
    omega, shapes = linearised_double_pendulum(run.config, length)
    amplitude = 0.01 / np.max(np.abs(shapes[:, mode]))
    run.x[L.X_PHI], run.x[L.X_THETA] = amplitude * shapes[:, mode]
    period = 2 * math.pi / omega[mode]
    out = run.run(12 * period, rate_hz=400.0)
    phi = out[:, 2 + L.DIAG_NAMES.index('theta_rad')]   # θ carries both modes
    t = out[:, 0]
    crossings = t[1:][np.diff(np.sign(phi - phi.mean())) != 0]
    measured_period = 2 * np.mean(np.diff(crossings))
    assert measured_period == pytest.approx(period, rel=0.01)


@pytest.mark.parametrize('stride', [1, 4], ids=['single_steps', 'dry_strides'])
@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_energy_is_conserved_in_large_swings_without_dissipation(design, stride):
    """MODEL.md §10 at single steps (the equations and the integrator), and with the dry
    strides, whose RK4 steps of 10-20 ms dissipate a little of an undamped swing: measured
    over 60 s, 0.30 / 0.62 % of the swing energy at single steps (conventional / concept),
    0.55 / 2.3 % with strides (docs/dynamics.md; the wire's own 5 % damping takes far more)."""
    run = StillRun(design, merge(HOLD, NO_DISSIPATION, {'numerics': {'dry_stride': stride}}))
    rest_energy = mechanical_energy_j(run.config, run.p, run.x)
    run.x[L.X_PHI], run.x[L.X_THETA] = 0.5, -0.3          # large swings: ~29° and ~17°
    if design == 'concept':
        run.x[L.X_BETA_DOT] = 0.05                         # and the boom bouncing on its wire
    start = mechanical_energy_j(run.config, run.p, run.x)
    energies = []
    for t_end in np.arange(5.0, 60.01, 5.0):
        run.run(float(t_end))
        assert run.ctl[L.C_STATUS] == 0
        energies.append(mechanical_energy_j(run.config, run.p, run.x))
    drift = np.max(np.abs(np.array(energies) - start))
    assert drift / abs(start) < 1e-3                      # MODEL.md §10: 0.1 % of the total
    # and small against the swing energy
    assert drift / (start - rest_energy) < (1e-2 if stride == 1 else 3e-2)


def test_slack_drop_free_falls_and_snaps_with_the_linear_wire_load():
    drop_m = 0.5
    run = StillRun('conventional', merge(HOLD, NO_DISSIPATION, {'wire': {'shock_absorber': False}}))
    out = drop_on_slack_wire(run, drop_m)
    tension = run.column(out, 'wire_tension_n')
    vz = run.column(out, 'craft_vz_m_s')
    az = run.column(out, 'craft_az_m_s2')
    slack = tension == 0.0
    first_taut = int(np.argmax(~slack))
    assert np.allclose(az[:first_taut - 1], -9.81, atol=1e-9)    # free fall reads exactly 1 g down
    fallen = run.column(out, 'craft_z_m')[0] - run.column(out, 'craft_z_m')[first_taut - 1]
    assert 0.45 < fallen <= drop_m
    assert vz[first_taut - 1] == pytest.approx(-math.sqrt(2 * 9.81 * fallen), rel=1e-6)
    v_impact = math.sqrt(2 * 9.81 * drop_m)
    # a mass falling onto a linear spring: T_max = W + sqrt(W² + K M v²) ≈ v √(K M) + W
    exact, stiffness, mass = linear_spring_snap(run, drop_m)
    weight = mass * 9.81
    assert tension.max() == pytest.approx(exact, rel=0.02)
    assert v_impact * math.sqrt(stiffness * mass) == pytest.approx(tension.max() - weight, rel=0.12)


def spring_damper_impact(mass_kg, stiffness_n_m, damping_n_s_m, velocity_m_s, preload_n=0.0):
    """Single-DoF impact on a fender spring with damping on loading only, a constant force
    ``preload_n`` pushing the mass off the fender (the pendulum's restoring force): peak
    contact force, contact duration and peak indentation, integrated to 1e-10."""
    from scipy.integrate import solve_ivp

    def rhs(_t, state):
        x, v = state
        force = stiffness_n_m * x + (damping_n_s_m * v if v > 0 else 0.0)
        return [v, (-max(force, 0.0) - preload_n) / mass_kg]

    leaves = lambda _t, state: state[0] + 1e-12  # noqa: E731
    leaves.terminal, leaves.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 1.0), [0.0, velocity_m_s], rtol=1e-10, atol=1e-12,
                    events=leaves, max_step=1e-4, dense_output=True)
    x, v = sol.y
    force = np.maximum(stiffness_n_m * x + np.where(v > 0, damping_n_s_m * v, 0.0), 0.0)
    return force.max(), sol.t_events[0][0], x.max()


def test_collision_matches_the_single_dof_spring_damper_impact():
    run = StillRun('conventional', merge(HOLD, {'wire': {'swing_damping_ratio': 0.0,
                                                        'hook_joint_damping_ratio': 0.0}}))
    run.x[L.X_PHI] = run.x[L.X_THETA] = 0.2      # swung outboard at rest: swings back onto the hull
    out = run.run(4.0, rate_hz=4000.0)
    force = run.column(out, 'collision_force_n')
    contact = np.flatnonzero(force > 0)
    assert contact.size > 0, 'the craft never reached the hull'
    first = contact[0]
    episode_end = first + int(np.argmax(force[first:] == 0.0))
    v_impact = -run.column(out, 'craft_vy_m_s')[first - 1]
    config = run.config
    damping = config.fender.damping_ratio * 2 * math.sqrt(config.fender.stiffness_n_m * config.craft.mass_kg)
    # just before contact the only horizontal force on the craft is the swing's restoring one
    preload = config.craft.mass_kg * run.column(out, 'craft_ay_m_s2')[first - 1]
    peak, duration, indentation = spring_damper_impact(
        config.craft.mass_kg, config.fender.stiffness_n_m, damping, v_impact, preload)
    assert force[first:episode_end].max() == pytest.approx(peak, rel=0.03)
    assert (out[episode_end, 0] - out[first, 0]) == pytest.approx(duration, rel=0.03)
    assert run.column(out, 'indentation_m')[first:episode_end].max() == pytest.approx(indentation, rel=0.03)


def test_lowered_into_calm_water_the_craft_floats_at_its_box_draft():
    # never "waterborne enough" to release early: watch it float on a slack wire
    config = load_launch_config('conventional', overrides={
        'sequence': {'release_draft_fraction': 2.0, 'release_timeout_s': 40.0}})
    result = simulate_launch(config, CALM, 1, output_rate_hz=10.0)
    s = result.series
    late = (s['time_s'] > config.sequence.winch_start_s + result.peaks.time_to_water_s + 25.0) \
        & (s['phase'] == 2)
    assert late.sum() > 50
    assert np.all(s['wire_tension_n'][late] == 0.0)             # slack: the craft floats
    expected = (3700 + 40) / (1025 * 7.7 * 2.9)
    assert static_floating_draft_m(config) == pytest.approx(expected)
    np.testing.assert_allclose(s['draft_m'][late], expected, rtol=0.01)


def test_calm_launch_reaches_the_water_about_30_s_after_winch_start_and_releases():
    peaks = simulate_launch(load_launch_config('conventional'), CALM, 1).peaks
    assert peaks.status == 'released' and peaks.valid
    # 26 m nock - (l0 + l_rc + h_g + static stretch) to the keel, at 0.8 m/s after a 4 s ramp
    assert peaks.time_to_water_s == pytest.approx(30.1, abs=0.5)
    assert peaks.collision_count == 0
    assert peaks.hull_clearance_min_m == pytest.approx(0.55, abs=1e-6)
    assert peaks.release_time_s >= peaks.time_to_water_s + 3.0


def test_concept_boom_reaches_beta_max_before_the_craft_winch_starts():
    config = load_launch_config('concept')
    result = simulate_launch(config, CALM, 1, output_rate_hz=20.0)
    peaks, s = result.peaks, result.series
    assert peaks.status == 'released'
    assert peaks.craft_winch_start_s == pytest.approx(peaks.boom_reached_time_s
                                                      + config.concept.boom_settle_s, abs=0.01)
    before = s['time_s'] < config.sequence.winch_start_s + peaks.craft_winch_start_s - 1e-9
    assert np.all(s['winch_payout_m'][before] == 0.0)
    assert s['winch_payout_m'][-1] > 5.0
    at_rest = s['time_s'] > config.sequence.winch_start_s + peaks.boom_reached_time_s + 1.0
    beta_deg = np.degrees(s['beta_rad'][at_rest & (s['phase'] < 3)])
    assert np.mean(beta_deg) == pytest.approx(config.concept.boom_max_deg, abs=1.0)
    # reported, not trusted: 1.05 m beside the shell at the embarkation position, then far out
    assert peaks.hull_clearance_min_m == pytest.approx(config.concept.boom_length_m
                                                       * math.sin(math.radians(10)) - 1.45, abs=0.01)
    assert np.min(s['hull_clearance_m'][at_rest]) > 10.0
    assert peaks.collision_count == 0


def test_absurd_stiffness_diverges_with_a_reason_and_no_valid_numbers():
    run = StillRun('conventional', merge(HOLD, {'wire': {'shock_absorber': False,
                                                        'arm_stiffness_n_m': 1e13,
                                                        'youngs_modulus_pa': 1e16}}))
    run.x[L.X_U] = -0.5                                    # drop onto a rigid wire
    run.run(5.0)
    from rescue_craft_sim.craft.simulation import _peaks_from
    peaks = _peaks_from(run.config, 1, run.peaks, run.ctl)
    assert peaks.status == 'diverged'
    assert peaks.failure_reason
    assert not peaks.valid


def test_same_seed_is_bit_identical_and_a_live_session_fed_in_pieces_matches():
    config = load_launch_config('conventional')
    sea = sea_state_by_number(5)
    a = simulate_launch(config, sea, 7, output_rate_hz=20.0)
    b = simulate_launch(config, sea, 7, output_rate_hz=20.0)
    assert a.peaks == b.peaks
    for name in a.series:
        assert np.array_equal(a.series[name], b.series[name])
    # a live session started at t = 40 s in the running sea is the offline launch whose winch
    # starts hang_s later: the same model, fed the same samples in pieces
    start_s = 40.0
    running = config.with_overrides({'sequence': {'winch_start_s': start_s + config.sequence.hang_s}})
    waves = realise_waves(sea, 7, config.waves)
    motion = FpsoResponse(waves, load_rao_table(config.fpso.rao_path())).motion(
        np.arange(30.0, 200.0, 0.02))
    offline = simulate_launch(running, sea, 7, base_motion=motion, output_rate_hz=20.0)
    session = LaunchSession(config, sea, 7, start_s)
    samples = feed_in_pieces(session, motion, advance_every=5)
    live_peaks, offline_peaks = session.peaks(), offline.peaks
    assert live_peaks.status == offline_peaks.status == 'released'
    assert live_peaks.winch_start_time_s == offline_peaks.winch_start_time_s
    for name in ('splash_accel_z_up_max_g', 'launch_accel_y_max_g', 'wire_tension_max_n',
                 'time_to_water_s', 'release_time_s'):
        # time kept relative to the session's start: equal to rounding, not to the bit
        assert getattr(live_peaks, name) == pytest.approx(getattr(offline_peaks, name), rel=1e-9, abs=1e-12)
    live = np.array([s['craft_az_m_s2'] for s in samples])
    np.testing.assert_allclose(live, offline.series['craft_az_m_s2'][:live.size], rtol=1e-7, atol=1e-9)
    assert samples[0]['time_s'] == pytest.approx(start_s)
    kinds = [kind for _, kind, _ in session.events]
    assert 'water_contact' in kinds and 'release' in kinds and kinds[-1] == 'end'
    with pytest.raises(ValueError, match='not after'):
        session.push_motion(motion.time_s[0], np.zeros(3), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match='not finite'):
        session.push_motion(1e6, [np.nan, 0, 0], np.zeros(3), np.zeros(3))


def test_kernel_nock_kinematics_match_the_motion_core():
    """The kernel's quintic interpolation of FPSO samples and its body-point kinematics give
    the nock motion of fpso_motion.body_point_kinematics (exact harmonic sums)."""
    config = load_launch_config('conventional', overrides={'sequence': {'ramp_s': 0.0}})
    sea = sea_state_by_number(6)
    waves = realise_waves(sea, 3, config.waves)
    response = FpsoResponse(waves, load_rao_table(config.fpso.rao_path()))
    samples = response.motion(np.arange(0.0, 60.0, config.numerics.motion_sample_interval_s))
    p = parameter_vector(config, waves.max_elevation_bound_m)
    x, ctl, _ = initial_state(config, p)
    t_check = np.linspace(1.0, 55.0, 97)
    exact = body_point_kinematics(response.motion(t_check), config.fpso.nock_body_m, config.fpso.cog_z_m)
    for k, t in enumerate(t_check):
        _, diag = evaluate(t, x, ctl, p, samples.time_s, samples.displacement, samples.velocity,
                           samples.acceleration, waves.omega_rad_s, waves.wavenumber_rad_m,
                           waves.amplitude_m, waves.phase_rad, np.zeros(4))
        assert diag[L.D_NOCK_Y] == pytest.approx(exact.position_m[0, k], abs=1e-6)
        assert diag[L.D_NOCK_Z] == pytest.approx(exact.position_m[1, k], abs=1e-6)
        assert diag[L.D_NOCK_VZ] == pytest.approx(exact.velocity_m_s[1, k], abs=1e-5)
        assert diag[L.D_NOCK_AY] == pytest.approx(exact.acceleration_m_s2[0, k], abs=1e-4)
        assert diag[L.D_NOCK_AZ] == pytest.approx(exact.acceleration_m_s2[1, k], abs=1e-4)


def test_halving_the_step_changes_sea_state_5_peaks_by_less_than_2_percent():
    config = load_launch_config('conventional')
    sea = sea_state_by_number(5)
    seed = 1
    coarse = simulate_launch(config, sea, seed).peaks
    fine = simulate_launch(config.with_overrides({'numerics': {'time_step_s': 0.0025}}), sea, seed).peaks
    assert coarse.collision_count > 0, 'the convergence case must include a collision'
    for name in ('launch_accel_y_max_g', 'splash_accel_z_up_max_g', 'splash_accel_z_down_max_g',
                 'splash_accel_y_max_g', 'wire_tension_max_n', 'collision_force_max_n'):
        assert getattr(fine, name) == pytest.approx(getattr(coarse, name), rel=0.02), name


def test_ensemble_matches_single_runs():
    config = load_launch_config('conventional')
    sea = sea_state_by_number(4)
    together = simulate_ensemble(config, sea, [3, 4, 5])
    alone = [simulate_launch(config, sea, s).peaks for s in (3, 4, 5)]
    assert together == alone


def test_a_motion_record_shorter_than_the_launch_gives_an_incomplete_invalid_run():
    config = load_launch_config('conventional')
    sea = sea_state_by_number(5)
    waves = realise_waves(sea, 2, config.waves)
    short = FpsoResponse(waves, load_rao_table(config.fpso.rao_path())).motion(np.arange(0.0, 20.0, 0.05))
    peaks = simulate_launch(config, sea, 2, base_motion=short).peaks
    assert peaks.status == 'incomplete' and not peaks.valid
    assert 'ended' in peaks.failure_reason
    assert peaks.simulated_s == pytest.approx(19.95, abs=0.01)
