"""Wave radar measurement model and the least-squares fit of one regular wave (MODEL.md §11)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.windows.wave_prediction import PredictionSettings, fit_band_rad_s, fit_scans
from rescue_craft_sim.sea.wave_radar import (RadarScan, RadarSettings, WaveRadar, elevation_std_m,
                                         load_radar_settings)
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveField


def field_of(omega, amplitude, phase) -> WaveField:
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    return WaveField(w, w**2 / GRAVITY_M_S2, np.atleast_1d(np.asarray(amplitude, dtype=float)),
                     np.atleast_1d(np.asarray(phase, dtype=float)), 0.01)


def grid_omega(radar: RadarSettings, settings: PredictionSettings) -> np.ndarray:
    low, high = fit_band_rad_s(radar)
    n = max(int(round((high - low) / settings.omega_step_rad_s)), 1)
    return low + (np.arange(n) + 0.5) * (high - low) / n


def test_shipped_settings_and_grid():
    settings = load_radar_settings()
    assert settings == RadarSettings()
    r = settings.ranges_m
    assert r[0] == 200.0 and 1500.0 - 7.5 < r[-1] <= 1500.0 and np.allclose(np.diff(r), 7.5)
    assert settings.nyquist_omega_rad_s == pytest.approx(math.sqrt(GRAVITY_M_S2 * math.pi / 7.5))
    with pytest.raises(ParameterError):
        RadarSettings(range_m=100.0)


def test_scans_sample_the_field_in_model_time_with_seeded_noise():
    field = field_of([0.5, 0.9], [1.0, 0.4], [0.3, 2.0])
    clean = WaveRadar(field, RadarSettings(noise_fraction=0.0), seed=3)
    scan = clean.scan(40)
    assert scan.stamp_s == pytest.approx(100.0) and scan.valid
    # a scan is the elevation along +y (upwind) at one instant, the same function as the waves
    expected = np.array([field.elevation(y, np.array([100.0]))[0] for y in scan.range_m])
    np.testing.assert_allclose(scan.elevation_m, expected, atol=1e-9)
    noisy = WaveRadar(field, RadarSettings(), seed=3)
    errors = np.concatenate([noisy.scan(k).elevation_m - clean.scan(k).elevation_m for k in range(40)])
    assert np.std(errors) == pytest.approx(0.1 * elevation_std_m(field), rel=0.05)
    # reproducible, and a scan does not depend on which scans were taken before it
    np.testing.assert_array_equal(WaveRadar(field, RadarSettings(), seed=3).scan(7).elevation_m,
                                  noisy.scan(7).elevation_m)
    assert not np.array_equal(WaveRadar(field, RadarSettings(), seed=4).scan(7).elevation_m,
                              noisy.scan(7).elevation_m)
    stamps = [s.stamp_s for s in noisy.history(100.0, 60.0)]
    assert stamps[0] == pytest.approx(40.0) and stamps[-1] == pytest.approx(100.0)
    assert np.allclose(np.diff(stamps), 2.5)


@pytest.mark.parametrize('noise', [0.0, 0.1])
def test_a_regular_wave_is_recovered_in_amplitude_and_phase(noise):
    radar = RadarSettings(noise_fraction=noise)
    amplitude, phase = 0.8, 1.1
    # a grid at the window's resolution (2π/Δ ≈ 0.05 rad/s): the component is resolved alone
    coarse = PredictionSettings(omega_step_rad_s=0.05)
    omega = float(grid_omega(radar, coarse)[12])
    field = field_of(omega, amplitude, phase)
    scans = WaveRadar(field, radar, seed=11).history(400.0, coarse.history_s)
    fit = fit_scans(scans, radar, coarse)
    j = int(np.argmin(np.abs(fit.field.omega_rad_s - omega)))
    assert fit.field.omega_rad_s[j] == pytest.approx(omega)
    assert fit.field.amplitude_m[j] == pytest.approx(amplitude, rel=0.01)
    wrapped = (fit.field.phase_rad[j] - phase + math.pi) % (2 * math.pi) - math.pi
    assert abs(wrapped) < 0.01                     # rad, phase referred to absolute t = 0
    assert np.max(np.delete(fit.field.amplitude_m, j)) < 0.01 * amplitude
    # the default grid is 5x finer than the resolution: the wave is shared by neighbouring
    # bins, and what they predict at the FPSO is the wave's amplitude and phase
    fine = fit_scans(scans, radar, PredictionSettings())
    t = fine.fit_time_s + np.arange(-60.0, 60.0, 0.1)
    period = 2 * math.pi / omega
    t = t[:int((t.size * 0.1 // period) * period / 0.1)]          # whole periods
    projected = 2.0 * np.mean(fine.field.elevation(0.0, t) * np.exp(-1j * omega * t))
    assert abs(projected) == pytest.approx(amplitude, rel=0.02)
    assert abs((np.angle(projected) - phase + math.pi) % (2 * math.pi) - math.pi) < 0.02


def test_off_grid_regular_wave_is_predicted_at_the_fpso():
    field = field_of(0.7234, 1.0, 0.2)
    radar = RadarSettings()
    fit = fit_scans(WaveRadar(field, radar, seed=2).history(300.0, 120.0), radar)
    tau = np.arange(0.0, 90.0, 0.25)
    error = fit.field.elevation(0.0, 300.0 + tau) - field.elevation(0.0, 300.0 + tau)
    assert np.sqrt(np.mean(error**2)) / (1.0 / math.sqrt(2)) < 0.05


def test_nan_scans_are_not_fitted():
    field = field_of(0.8, 1.0, 0.0)
    radar = RadarSettings(noise_fraction=0.0)
    scans = WaveRadar(field, radar).history(200.0, 120.0)
    bad = RadarScan(scans[-1].stamp_s + 2.5, scans[-1].range_m, np.full(scans[-1].range_m.size, np.nan))
    assert not bad.valid
    fit = fit_scans(scans + [bad], radar)
    assert fit.fit_time_s == pytest.approx(scans[-1].stamp_s)   # the NaN scan is ignored
    with pytest.raises(ValueError, match='no valid radar scan'):
        fit_scans([bad], radar)
