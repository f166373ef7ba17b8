"""The checks spec v4 adds to MODEL.md §10, and the v4 features' contracts.

Added mass (heave frequency, turning-point energy, the calm-water entry peak), the concept's
prescribed swing-out, the constant-tension controller, convergence of both designs, a
launch at any time of a running sea, integer step counting with wall-clock stamps,
sail-away, and the fender's abort limit as a judged outcome.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.dynamics.equations import no_luff_table
from rescue_craft_sim.craft.dynamics.integrator import advance
from rescue_craft_sim.craft.dynamics.statics import parameter_vector, static_floating_draft_m
from rescue_craft_sim.craft.simulation import (LaunchSession, LaunchTiming, initial_state, last_step,
                                               load_launch_config, simulate_launch, wind_gusts_m_s)
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number

CALM = SeaState(hs_m=0.0, tp_s=8.0)
G = 9.81


def _layout_constants_match_the_name_tuples() -> None:
    for prefix, names in (('P_', L.PARAM_NAMES), ('C_', L.CONTROL_NAMES), ('K_', L.PEAK_NAMES)):
        for index, name in enumerate(names):
            assert getattr(L, prefix + name.upper()) == index, name


def test_layout_constants_are_explicit_and_match_the_name_tuples():
    _layout_constants_match_the_name_tuples()
    import re
    for index, name in enumerate(L.DIAG_NAMES):
        key = 'D_' + re.sub(r'_(m_s2|m_s|m|n|rad_s|rad|kg)$', '', name).upper()
        assert getattr(L, key) == index, name


# ---------------------------------------------------------------------------------------
# added mass: a floating craft's small heave oscillation (MODEL.md §10, v4)
# ---------------------------------------------------------------------------------------

def _floating_heave(mode: str, amplitude_fraction: float, duration_s: float):
    """A released craft floating in calm water, pushed down by a fraction of its draft and
    let go, damping off: time, draft and the configuration."""
    config = load_launch_config('conventional', overrides={
        'craft': {'added_mass': mode, 'linear_damping_z_n_s_m': 0.0, 'linear_damping_y_n_s_m': 0.0,
                  'roll_damping_ratio': 0.0, 'slamming_coefficient': 0.0},
        'sequence': {'run_after_release_s': 1e4, 'max_duration_s': 1e4, 'sail_thrust_n': 0.0,
                     'ramp_s': 0.0},
        'numerics': {'output_rate_hz': 400.0}})
    p = parameter_vector(config, 0.0)
    x, ctl, peaks = initial_state(config, p, LaunchTiming(0.0, 1e9, False))
    ctl[L.C_EQUILIBRATED] = 1.0
    ctl[L.C_RELEASED], ctl[L.C_PHASE], ctl[L.C_T_RELEASE] = 1.0, 3.0, 0.0
    draft0 = static_floating_draft_m(config)
    nock_z = config.fpso.nock_body_m[1] + config.fpso.cog_z_m
    keel_z = -draft0 * (1.0 + amplitude_fraction)
    x[L.X_U] = 0.0
    x[L.X_S] = nock_z - keel_z - config.craft.cog_above_keel_m - config.wire.hook_to_cog_m \
        - config.wire.initial_length_m
    times, still, none = np.array([-1.0, 1e5]), np.zeros((3, 2)), np.zeros(1)
    rows = int(duration_s * 400) + 2
    out = np.zeros((rows, 2 + L.N_DIAG))
    filled = advance(x, ctl, peaks, last_step(ctl, p, duration_s), p, times, still, still, still,
                     none, none, none, none, np.zeros(4), out, 0, no_luff_table())
    draft = out[:filled, 2 + L.DIAG_NAMES.index('draft_m')]
    return out[:filled, 0], draft, config, draft0


@pytest.mark.parametrize('mode', ['inertia', 'none'])
def test_floating_heave_has_the_added_mass_frequency_and_no_energy_growth(mode):
    t, draft, config, draft0 = _floating_heave(mode, 0.10, 60.0)
    c = config.craft
    rho = config.environment.water_density_kg_m3
    stiffness = rho * G * c.length_m * c.beam_m
    mass = c.mass_kg + config.wire.hook_mass_kg
    added = c.added_mass_coefficient_z * rho * c.length_m * c.beam_m * draft0 if mode == 'inertia' else 0.0
    omega = math.sqrt(stiffness / (mass + added))
    centred = draft - draft0
    crossings = t[1:][np.diff(np.sign(centred)) != 0]
    measured = math.pi / np.mean(np.diff(crossings))
    assert measured == pytest.approx(omega, rel=0.02)
    # at the turning points v = 0: only the potential energy -M g d + ½ k d² counts
    turning = np.flatnonzero((np.diff(np.sign(np.diff(draft))) != 0)) + 1
    potential = -mass * G * draft[turning] + 0.5 * stiffness * draft[turning] ** 2
    minimum = -mass * G * draft0 + 0.5 * stiffness * draft0 ** 2     # the energy at rest
    swing = potential - minimum
    assert swing[0] > 0
    # within a cycle the inertia form's energy swings (dE/dt = ½ ȧ v²: the top turning point
    # sits higher than a conservative one), so compare like turning points cycle to cycle
    for kind in (swing[0::2], swing[1::2]):
        drift = np.max(np.abs(kind - kind[0])) / kind[0]
        assert drift < 0.01, f'turning-point energy drifted {drift:.2%} over 60 s'
        assert kind[-1] <= kind[0] * 1.001     # it must not grow


def test_calm_water_entry_peaks_under_the_added_mass_forms():
    """MODEL.md §6: an independent implementation of the inertia form measured 0.276 g
    (0.389 g without added mass). Added mass slows the entry's deceleration."""
    peaks = {mode: simulate_launch(load_launch_config('conventional',
                                                      overrides={'craft': {'added_mass': mode}}),
                                   CALM, 1).peaks.splash_accel_z_up_max_g
             for mode in ('inertia', 'none', 'momentum', 'lagrangian')}
    assert peaks['inertia'] == pytest.approx(0.276, rel=0.02)
    assert peaks['none'] == pytest.approx(0.389, rel=0.02)
    # the rate term adds an upward (entry) force: between the inertia form and a flat-box slam
    assert peaks['inertia'] < peaks['lagrangian'] < peaks['momentum'] < 0.548


# ---------------------------------------------------------------------------------------
# the concept: prescribed tip motion, secured until the swing-out (MODEL.md §7, §10)
# ---------------------------------------------------------------------------------------

def test_concept_swing_out_moves_the_craft_below_0_05_g_in_calm_water():
    config = load_launch_config('concept')
    result = simulate_launch(config, CALM, 1, output_rate_hz=100.0)
    s, peaks = result.series, result.peaks
    winch = peaks.winch_start_time_s + peaks.craft_winch_start_s
    swing = (s['time_s'] >= peaks.winch_start_time_s) & (s['time_s'] < winch)
    assert swing.sum() > 1000
    assert np.max(np.abs(s['craft_ay_m_s2'][swing])) / G < 0.05
    # the boom reaches β_max on the tip profile (0.8 m/s, 0.1 m/s² ramps): ~41.7 s
    assert peaks.boom_reached_time_s == pytest.approx(41.7, abs=0.2)
    assert np.degrees(s['beta_rad'][s['time_s'] > winch][0]) == pytest.approx(config.concept.boom_max_deg, abs=1.0)
    # the luffing tackle carries the static moment (and is judged against its MBL)
    assert 0.5 < peaks.luff_tension_mbl_ratio * 6.0 < 1.0


def test_concept_craft_is_secured_until_the_swing_out_starts():
    config = load_launch_config('concept', overrides={'sequence': {'winch_start_s': 300.0}})
    result = simulate_launch(config, sea_state_by_number(4), 2, output_rate_hz=20.0)
    assert result.peaks.winch_start_time_s == 300.0
    assert result.series['time_s'][0] == pytest.approx(300.0)   # nothing is integrated before


# ---------------------------------------------------------------------------------------
# the constant-tension winch (MODEL.md §5, §10)
# ---------------------------------------------------------------------------------------

def test_constant_tension_controller_holds_the_set_tension_in_a_calm_sea():
    config = load_launch_config('conventional', overrides={
        'winch': {'mode': 'constant_tension'}, 'sequence': {'release_after_contact_s': 25.0}})
    result = simulate_launch(config, CALM, 1, output_rate_hz=100.0)
    s, peaks = result.series, result.peaks
    contact = peaks.winch_start_time_s + peaks.time_to_water_s
    release = peaks.winch_start_time_s + peaks.release_time_s
    # the hand-over from 0.8 m/s leaves the wire slack for a few seconds (the craft stops in
    # the water faster than the 2 m/s² winch can); 10 s after contact the controller holds
    taken_over = (s['time_s'] > contact + 10.0) & (s['time_s'] < release)
    assert taken_over.sum() > 500
    set_tension = config.winch.constant_tension_fraction * config.craft.mass_kg * G
    tension = s['wire_tension_n'][taken_over]
    assert np.all(np.abs(tension - set_tension) < 0.10 * set_tension)
    assert np.all(tension > 0.0)                           # no slack
    assert not peaks.release_timed_out                     # waterborne at the draft with the set tension


# ---------------------------------------------------------------------------------------
# convergence with added mass, both designs (MODEL.md §9)
# ---------------------------------------------------------------------------------------

def test_halving_the_step_changes_concept_sea_state_5_peaks_by_less_than_2_percent():
    config = load_launch_config('concept')
    sea = sea_state_by_number(5)
    coarse = simulate_launch(config, sea, 1).peaks
    fine = simulate_launch(config.with_overrides({'numerics': {'time_step_s': 0.0025}}), sea, 1).peaks
    assert coarse.status == fine.status == 'released'
    for name in ('launch_accel_y_max_g', 'splash_accel_z_up_max_g', 'splash_accel_z_down_max_g',
                 'splash_accel_y_max_g', 'wire_tension_max_n', 'luff_tension_max_n'):
        assert getattr(fine, name) == pytest.approx(getattr(coarse, name), rel=0.02), name


# ---------------------------------------------------------------------------------------
# launches at any time of a running sea (MODEL.md §5 step 2, v4)
# ---------------------------------------------------------------------------------------

def test_gusts_are_a_function_of_absolute_time():
    config = load_launch_config('conventional')
    sea = sea_state_by_number(5)
    first_a, a = wind_gusts_m_s(sea, 3, config, 0.0, 200.0)
    first_b, b = wind_gusts_m_s(sea, 3, config, 120.0, 300.0)
    overlap = np.arange(max(first_a, first_b), min(first_a + a.size, first_b + b.size))
    assert overlap.size > 50
    np.testing.assert_array_equal(a[overlap - first_a], b[overlap - first_b])
    # and they are the sea state's normal draws
    _, many = wind_gusts_m_s(sea, 3, config, 0.0, 2.0e5)
    assert np.mean(many) == pytest.approx(sea.wind_mean_m_s, rel=0.01)
    assert np.std(many) == pytest.approx(sea.wind_std_m_s, rel=0.02)


def test_a_launch_in_the_running_sea_sees_the_same_sea_whatever_its_start_and_starts_still():
    sea = sea_state_by_number(4)
    series = {}
    for start in (300.0, 330.0):
        config = load_launch_config('conventional', overrides={'sequence': {'winch_start_s': start}})
        result = simulate_launch(config, sea, 5, output_rate_hz=20.0)
        assert result.peaks.winch_start_time_s == start
        series[start] = result.series
        s = result.series
        assert s['time_s'][0] == pytest.approx(start - config.sequence.hang_s)
        # it starts hanging in equilibrium with the nock's motion: no jolt relative to it
        assert abs(s['craft_ay_m_s2'][0] - s['nock_ay_m_s2'][0]) < 0.01 * G
        assert abs(s['craft_az_m_s2'][0] - s['nock_az_m_s2'][0]) < 0.01 * G
    a, b = series[300.0], series[330.0]
    common = np.intersect1d(np.round(a['time_s'], 6), np.round(b['time_s'], 6))
    assert common.size > 100
    ia = np.searchsorted(np.round(a['time_s'], 6), common)
    ib = np.searchsorted(np.round(b['time_s'], 6), common)
    np.testing.assert_allclose(a['nock_y_m'][ia], b['nock_y_m'][ib], atol=1e-9)


def test_a_session_at_wall_clock_stamps_answers_every_sample_at_its_own_stamp():
    """With stamps near 1.8e9 s (float64 resolves ~0.24 µs) the integrator counts integer
    steps from the session start, so no sample is held back to the next one."""
    config = load_launch_config('conventional', overrides={'numerics': {'output_rate_hz': 50.0}})
    start = 1.8e9 + 0.123
    session = LaunchSession(config, CALM, 1, start)
    answered = 0
    for i in range(1, 500):
        stamp = start + i * 0.02
        session.push_motion(stamp, np.zeros(3), np.zeros(3), np.zeros(3))
        samples = session.advance()
        assert samples, f'sample {i} (t = {stamp:.6f}) was held back'
        assert samples[-1]['time_s'] == pytest.approx(stamp, abs=1e-5)
        answered += 1
    assert answered == 499


# ---------------------------------------------------------------------------------------
# after release, and the fender's abort limit
# ---------------------------------------------------------------------------------------

def test_released_craft_motors_clear_of_the_hull_against_the_wind():
    windy = SeaState(hs_m=0.0, tp_s=8.0, wind_mean_kn=24.5, wind_std_kn=0.0)
    outward = {}
    for thrust in (0.0, 3000.0):
        config = load_launch_config('conventional', overrides={
            'sequence': {'sail_thrust_n': thrust, 'run_after_release_s': 15.0}})
        result = simulate_launch(config, windy, 1, output_rate_hz=20.0)
        s = result.series
        after = s['phase'] == 3
        outward[thrust] = s['craft_y_m'][after][-1] - s['craft_y_m'][after][0]
    assert outward[0.0] < 0.0            # the wind sets a drifting craft back onto the hull
    assert outward[3000.0] > 0.5         # the coxswain motors clear


def test_a_run_stopped_at_the_fender_abort_limit_is_a_valid_judged_outcome():
    config = load_launch_config('conventional', overrides={'fender': {'max_compression_m': 0.005}})
    peaks = simulate_launch(config, sea_state_by_number(5), 1).peaks
    assert peaks.status == 'fender_limit'
    assert peaks.valid
    assert max(peaks.collision_indentation_max_m, peaks.released_indentation_max_m) > 0.005


def test_painter_line_option_pulls_with_its_pretension():
    config = load_launch_config('conventional', overrides={'restraints': {'painter_line': True}})
    peaks = simulate_launch(config, CALM, 1).peaks
    assert peaks.status == 'released'
    pretension = config.restraints.painter_pretension_n
    assert pretension <= peaks.painter_tension_max_n < 3.0 * pretension


def test_a_craft_thrown_up_to_the_boom_tip_is_a_judged_hazard_not_a_failure():
    """Sea state 6 near the FPSO's roll resonance swings the concept's boom tip (43 m from
    the CoG) by ±10 m: seed 15's craft, on a slack wire, is thrown level with the tip."""
    from rescue_craft_sim.decision.limits import evaluate_launch, load_limit_policy
    peaks = simulate_launch(load_launch_config('concept'), sea_state_by_number(6), 15).peaks
    assert peaks.status == 'hook_above_davit'
    assert peaks.valid
    outcomes = {r.name: r.outcome for r in evaluate_launch(peaks, load_limit_policy())}
    assert outcomes['hook_above_davit'] == 'NO-GO'
