"""FPSO motion from RAOs and the exact kinematics of hull points (MODEL.md §1, §3, §10)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.vessel.fpso_motion import (FpsoGeometry, FpsoResponse, RigidMotion,
                                          body_point_kinematics, load_fpso_geometry, ramp_motion,
                                          smooth_ramp)
from rescue_craft_sim.vessel.rao import load_rao_table
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveField, WaveSettings, realise_waves

# A small RAO table: omega, sway amp/phase, heave amp/phase, roll amp (deg/m)/phase.
RAO_ROWS = [(0.3, 0.9, 95.0, 1.00, -5.0, 1.0, 80.0),
            (0.5, 0.7, 120.0, 0.80, -30.0, 4.0, 150.0),
            (0.7, 0.3, 175.0, 0.40, -70.0, 2.0, -150.0)]  # roll phase 150 -> -150 crosses ±180
# Expected |H_j| (m/m, m/m, rad/m) and α_j (deg), at a node and at a midpoint, by hand.
EXPECTED = {
    0.5: ((0.7, 0.80, math.radians(4.0)), (120.0, -30.0, 150.0)),
    0.6: ((0.5, 0.60, math.radians(3.0)), (147.5, -50.0, 180.0)),
}


def one_wave(omega_rad_s: float, amplitude_m: float, phase_rad: float) -> WaveField:
    omega = np.array([omega_rad_s])
    return WaveField(omega, omega**2 / GRAVITY_M_S2, np.array([amplitude_m]), np.array([phase_rad]), 0.0)


def fit_harmonic(t: np.ndarray, x: np.ndarray, omega: float) -> tuple:
    """Least-squares amplitude and phase (rad) of ``x ≈ A cos(ω t + φ)``."""
    basis = np.stack([np.cos(omega * t), np.sin(omega * t)], axis=1)
    (p, q), *_ = np.linalg.lstsq(basis, x, rcond=None)
    return math.hypot(p, q), math.atan2(-q, p)


def phase_difference_deg(a_rad: float, b_rad: float) -> float:
    """a - b wrapped to (-180, 180]."""
    return -((math.degrees(b_rad - a_rad) + 180.0) % 360.0 - 180.0)


@pytest.fixture
def rao(write_rao):
    return load_rao_table(write_rao(RAO_ROWS))


@pytest.mark.parametrize('omega', sorted(EXPECTED))
@pytest.mark.parametrize('wave_amplitude_m', [1.0, 2.5])
def test_monochromatic_wave_gives_rao_amplitude_and_phase(rao, omega, wave_amplitude_m):
    wave_phase = 0.7
    response = FpsoResponse(one_wave(omega, wave_amplitude_m, wave_phase), rao)
    t = np.arange(0.0, 20 * 2 * math.pi / omega, 0.05)
    motion = response.motion(t)
    zeta_amp, zeta_phase = fit_harmonic(t, response.elevation_at_cog(t), omega)
    assert zeta_amp == pytest.approx(wave_amplitude_m, rel=1e-9)
    assert zeta_phase == pytest.approx(wave_phase, abs=1e-9)
    amplitudes, phases_deg = EXPECTED[omega]
    for j in range(3):
        for order, series in enumerate((motion.displacement, motion.velocity, motion.acceleration)):
            amp, phase = fit_harmonic(t, series[j], omega)
            # derivative n multiplies the amplitude by ω^n and advances the phase by n·90°
            assert amp == pytest.approx(wave_amplitude_m * amplitudes[j] * omega**order, rel=1e-9)
            lead = phase_difference_deg(phase, zeta_phase)
            assert phase_difference_deg(math.radians(lead), math.radians(phases_deg[j] + 90 * order)) \
                == pytest.approx(0.0, abs=1e-7)


def test_motion_derivatives_are_exact(rao):
    field = realise_waves(sea_state_by_number(6), 5, WaveSettings(n_components=64))
    response = FpsoResponse(field, rao)
    t, h = np.linspace(0.0, 300.0, 301), 1e-3
    motion, ahead, behind = response.motion(t), response.motion(t + h), response.motion(t - h)
    scale = np.abs(motion.acceleration).max(axis=1, keepdims=True)
    np.testing.assert_allclose((ahead.displacement - behind.displacement) / (2 * h), motion.velocity,
                               atol=1e-6 * np.abs(motion.velocity).max())
    np.testing.assert_allclose((ahead.velocity - behind.velocity) / (2 * h), motion.acceleration,
                               atol=1e-6 * scale.max())


# --- hull-point kinematics --------------------------------------------------------------------

def analytic_motion(t: np.ndarray) -> RigidMotion:
    """Sway, heave and a LARGE roll (0.5 rad ≈ 29°) so that the rotation terms dominate."""
    motions = [(1.5, 0.50, 0.0), (2.0, 0.60, 0.2), (0.5, 0.45, 0.1)]  # amplitude, ω, phase
    x = np.array([a * np.sin(w * t + p) for a, w, p in motions])
    v = np.array([a * w * np.cos(w * t + p) for a, w, p in motions])
    acc = np.array([-a * w**2 * np.sin(w * t + p) for a, w, p in motions])
    return RigidMotion(t, x, v, acc)


@pytest.mark.parametrize('point', ['nock', 'hinge', 'hull_line_keel', 'off_axis'])
def test_body_point_velocity_and_acceleration_match_finite_differences(point):
    geometry = FpsoGeometry()
    body = {'nock': geometry.nock_body_m, 'hinge': geometry.hinge_body_m,
            'hull_line_keel': (0.5 * geometry.beam_m, -geometry.draft_m - geometry.cog_z_m),
            'off_axis': (-12.0, 40.0)}[point]
    t, h = np.linspace(0.0, 60.0, 601), 1e-3
    kin = body_point_kinematics(analytic_motion(t), body, geometry.cog_z_m)
    ahead = body_point_kinematics(analytic_motion(t + h), body, geometry.cog_z_m)
    behind = body_point_kinematics(analytic_motion(t - h), body, geometry.cog_z_m)
    velocity_fd = (ahead.position_m - behind.position_m) / (2 * h)
    accel_fd = (ahead.position_m - 2 * kin.position_m + behind.position_m) / h**2
    np.testing.assert_allclose(velocity_fd, kin.velocity_m_s, atol=1e-5)
    np.testing.assert_allclose(accel_fd, kin.acceleration_m_s2, atol=1e-4)
    # the check has teeth: the centripetal term -η4'² R b alone is far above the tolerance
    motion = analytic_motion(t)
    assert np.max(motion.velocity[2] ** 2) * math.hypot(*body) > 1e3 * 1e-4
    # and the position is the exact rotation (a consistent small-angle version would pass the
    # finite differences): independently, with complex numbers, r = O + (b_y + i b_z) e^{iη4}
    rotated = complex(*body) * np.exp(1j * motion.displacement[2])
    np.testing.assert_allclose(kin.position_m[0], motion.displacement[0] + rotated.real, atol=1e-12)
    np.testing.assert_allclose(kin.position_m[1], geometry.cog_z_m + motion.displacement[1] + rotated.imag,
                               atol=1e-12)


def test_frames_and_signs_of_the_nock():
    """y outboard, z up; roll positive lifts the launch side (b_y > 0) and swings a high
    point inboard; a still FPSO has its nock 2 m outboard of the shell and 26 m up."""
    geometry = FpsoGeometry()
    assert geometry.nock_body_m == (31.0, 31.0)
    t = np.zeros(1)
    still = RigidMotion(t, np.zeros((3, 1)), np.zeros((3, 1)), np.zeros((3, 1)))
    at_rest = body_point_kinematics(still, geometry.nock_body_m, geometry.cog_z_m).position_m[:, 0]
    assert at_rest == pytest.approx([31.0, 26.0])
    roll = 0.1
    rolled = RigidMotion(t, np.array([[0.0], [0.0], [roll]]), np.zeros((3, 1)), np.zeros((3, 1)))
    y, z = body_point_kinematics(rolled, geometry.nock_body_m, geometry.cog_z_m).position_m[:, 0]
    assert z == pytest.approx(-5.0 + 31.0 * math.sin(roll) + 31.0 * math.cos(roll))
    assert y == pytest.approx(31.0 * math.cos(roll) - 31.0 * math.sin(roll))
    assert z > 26.0 and y < 31.0


def test_shipped_geometry_and_unknown_key(tmp_path):
    geometry = load_fpso_geometry()
    assert (geometry.beam_m, geometry.draft_m, geometry.cog_z_m) == (58.0, 20.0, -5.0)
    assert geometry.rao_path().name == 'generic_fpso_beam_seas.rao'
    bad = tmp_path / 'fpso.yaml'
    bad.write_text('beam_m: 58.0\nbeam_width_m: 60.0\n')
    with pytest.raises(ParameterError, match=rf"{bad}: unknown key 'beam_width_m'"):
        load_fpso_geometry(bad)
    bad.write_text('beam_m: -3\n')
    with pytest.raises(ParameterError, match=rf'{bad}: beam_m'):
        load_fpso_geometry(bad)


# --- the start-up ramp --------------------------------------------------------------------------

def test_smooth_ramp_derivatives_and_ends():
    duration = 10.0
    t, h = np.linspace(-2.0, 12.0, 1401), 1e-4
    r, dr, ddr = smooth_ramp(t, duration)
    r_ahead, dr_ahead, _ = smooth_ramp(t + h, duration)
    r_behind, dr_behind, _ = smooth_ramp(t - h, duration)
    np.testing.assert_allclose((r_ahead - r_behind) / (2 * h), dr, atol=1e-6)
    np.testing.assert_allclose((dr_ahead - dr_behind) / (2 * h), ddr, atol=1e-5)
    ends = np.array([0.0, duration])
    r_end, dr_end, ddr_end = smooth_ramp(ends, duration)
    assert list(r_end) == [0.0, 1.0]
    assert list(dr_end) == [0.0, 0.0] and list(ddr_end) == [0.0, 0.0]
    assert np.all(r[t <= 0] == 0.0) and np.all(r[t >= duration] == 1.0)
    assert np.all(dr[(t < 0) | (t > duration)] == 0.0) and np.all(ddr[(t < 0) | (t > duration)] == 0.0)
    assert r[np.searchsorted(t, 5.0)] == pytest.approx(0.5)  # symmetric taper
    one, zero_rate, zero_acc = smooth_ramp(t, 0.0)
    assert np.all(one == 1.0) and np.all(zero_rate == 0.0) and np.all(zero_acc == 0.0)


def test_ramped_motion_starts_from_rest_with_exact_derivatives():
    def ramped(times):
        return ramp_motion(analytic_motion(times), duration_s=10.0, start_s=5.0)
    t, h = np.linspace(0.0, 30.0, 301), 1e-4
    motion, ahead, behind = ramped(t), ramped(t + h), ramped(t - h)
    np.testing.assert_allclose((ahead.displacement - behind.displacement) / (2 * h), motion.velocity, atol=1e-6)
    np.testing.assert_allclose((ahead.velocity - behind.velocity) / (2 * h), motion.acceleration, atol=1e-5)
    before = t <= 5.0
    assert np.all(motion.displacement[:, before] == 0.0) and np.all(motion.acceleration[:, before] == 0.0)
    after = t >= 15.0
    np.testing.assert_allclose(motion.displacement[:, after], analytic_motion(t).displacement[:, after])
