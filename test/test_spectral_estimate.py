"""Welch estimate of a measured FPSO-motion window and its coherent re-synthesis."""
import math

import numpy as np
import pytest

from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.vessel.spectral_estimate import (estimate_motion_spectrum, stationarity_ratio,
                                                synthesise_motion, synthesise_motions)
from rescue_craft_sim.sea.waves import harmonic_sum, realise_waves

RATE_HZ = 4.0


def _transfer(omega):
    """Single-DoF oscillators standing in for an FPSO's sway, heave and roll RAOs."""
    def osc(wn, zeta, gain, lead=0.0):
        return gain * np.exp(1j * lead) / (1 - (omega / wn) ** 2 + 2j * zeta * omega / wn)
    return np.stack([osc(0.9, 0.5, 0.6), osc(0.6, 0.3, 0.9, 0.3), osc(0.48, 0.08, math.radians(1.5))])


@pytest.fixture(scope='module')
def measured():
    """A 3 h synthesised record of sea state 5 (the 'measured' motion) and its components."""
    waves = realise_waves(sea_state_by_number(5), 3)
    coef = (_transfer(waves.omega_rad_s) * waves.complex_amplitude).T      # (N, 3)
    t = np.arange(0.0, 3 * 3600.0, 1.0 / RATE_HZ)
    x = harmonic_sum(t, waves.omega_rad_s, coef).T
    return t, x, waves.omega_rad_s, coef


def test_estimate_recovers_significant_amplitude_within_sampling_error(measured, sample_variance_stats,
                                                                       sampling_sigmas):
    t, x, omega, coef = measured
    spectrum = estimate_motion_spectrum(t, x, sample_rate_hz=RATE_HZ, segment_s=256.0)
    for j in range(3):
        mean, std = sample_variance_stats(np.abs(coef[:, j]), omega, t)
        estimated = spectrum.variance()[j]
        # Welch (Hann, 50 % overlap) weights the record unevenly and leaks a little power
        # outside the band: 2 % on top of the sampling error of the record's variance.
        assert abs(estimated - mean) <= sampling_sigmas * std + 0.02 * mean, (j, estimated, mean, std)
        assert spectrum.significant_amplitude()[j] == pytest.approx(2 * math.sqrt(mean), rel=0.03)
    # the phase between channels survives: sway-roll cross spectrum at the roll peak
    peak = int(np.argmax(np.real(spectrum.csd[2, 2])))
    omega_peak = 2 * math.pi * spectrum.frequency_hz[peak]
    h = _transfer(np.array([omega_peak]))[:, 0]
    expected_phase = np.angle(h[0] * np.conj(h[2]))
    assert abs(np.angle(spectrum.csd[0, 2, peak] * np.exp(-1j * expected_phase))) < 0.3


def test_resynthesised_realisations_have_the_same_spectrum_and_coherence(measured):
    t, x, _, _ = measured
    window = t < 1800.0                       # a 30 min window, as the advisor keeps
    spectrum = estimate_motion_spectrum(t[window], x[:, window], sample_rate_hz=RATE_HZ, segment_s=256.0)
    motions = synthesise_motions(spectrum, range(24), 1800.0, 1.0 / RATE_HZ, keep_mean=False)
    again = [estimate_motion_spectrum(m.time_s, m.displacement, sample_rate_hz=RATE_HZ, segment_s=256.0)
             for m in motions]
    mean_csd = np.mean([s.csd for s in again], axis=0)
    f = spectrum.frequency_hz
    for j in range(3):
        s0, s1 = np.real(spectrum.csd[j, j]), np.real(mean_csd[j, j])
        assert s1.sum() == pytest.approx(s0.sum(), rel=0.05)                      # m0
        assert (f * s1).sum() / s1.sum() == pytest.approx((f * s0).sum() / s0.sum(), rel=0.03)  # mean f
        assert f[np.argmax(s1)] == pytest.approx(f[np.argmax(s0)], abs=2 * spectrum.bin_width_hz)
        # each realisation's variance scatters around m0
        variances = np.array([np.var(m.displacement[j]) for m in motions])
        assert variances.mean() == pytest.approx(spectrum.variance()[j], rel=0.05)
    # coherence (and the phase) between channels at the roll peak are kept
    peak = int(np.argmax(np.real(spectrum.csd[2, 2])))
    for j in (0, 1):
        coh0 = spectrum.coherence(j, 2)[peak]
        coh1 = np.abs(mean_csd[j, 2, peak]) ** 2 / np.real(mean_csd[j, j, peak] * mean_csd[2, 2, peak])
        assert coh0 > 0.6
        assert coh1 == pytest.approx(coh0, abs=0.15)
        assert abs(np.angle(mean_csd[j, 2, peak] / spectrum.csd[j, 2, peak])) < 0.25


def test_a_synthesis_keeps_the_whole_cross_spectral_matrix_in_expectation(measured):
    """E[x x^T] of the re-synthesis equals the estimated covariance (zero lag), off-diagonals too."""
    t, x, _, _ = measured
    spectrum = estimate_motion_spectrum(t, x, sample_rate_hz=RATE_HZ, segment_s=256.0)
    expected = np.real(spectrum.csd.sum(axis=2)) * spectrum.bin_width_hz          # covariance
    samples = np.array([synthesise_motion(spectrum, np.array([0.0]), seed, keep_mean=False).displacement[:, 0]
                        for seed in range(3000)])
    covariance = samples.T @ samples / samples.shape[0]
    scale = np.sqrt(np.outer(np.diag(expected), np.diag(expected)))
    assert np.all(np.abs(covariance - expected) / scale < 0.08), covariance / scale


def test_synthesis_is_exactly_differentiated_seeded_and_keeps_the_mean(measured):
    t, x, _, _ = measured
    offset = np.array([[0.5], [-0.2], [math.radians(1.0)]])     # a static heel, say
    spectrum = estimate_motion_spectrum(t[:4800], x[:, :4800] + offset, sample_rate_hz=RATE_HZ)
    dt = 0.01
    grid = np.arange(0.0, 60.0, dt)
    a = synthesise_motion(spectrum, grid, 7)
    b = synthesise_motion(spectrum, grid, 7)
    c = synthesise_motion(spectrum, grid, 8)
    assert np.array_equal(a.displacement, b.displacement)
    assert not np.allclose(a.displacement, c.displacement)
    for j in range(3):
        v_fd = np.gradient(a.displacement[j], dt)
        acc_fd = np.gradient(a.velocity[j], dt)
        assert np.max(np.abs(v_fd - a.velocity[j])[5:-5]) < 1e-3 * np.max(np.abs(a.velocity[j]))
        assert np.max(np.abs(acc_fd - a.acceleration[j])[5:-5]) < 1e-3 * np.max(np.abs(a.acceleration[j]))
    long = synthesise_motion(spectrum, np.arange(0.0, 3600.0, 0.5), 9)
    assert long.displacement.mean(axis=1) == pytest.approx(offset[:, 0] + x[:, :4800].mean(axis=1), abs=0.05)


def test_stationarity_ratio_flags_a_growing_sea_but_not_a_steady_or_calm_one(measured):
    t, x, _, _ = measured
    window = x[:, :4800]                                 # 20 min
    assert np.all(stationarity_ratio(window) < 2.0)
    growing = window * np.linspace(0.7, 1.6, window.shape[1])
    assert np.max(stationarity_ratio(growing)) > 2.0
    calm = 1e-4 * window
    assert np.all(stationarity_ratio(calm * np.linspace(0.1, 3, window.shape[1])) == pytest.approx(1.0))


def test_bad_windows_are_rejected_with_a_reason(measured):
    t, x, _, _ = measured
    bad = x[:, :400].copy()
    bad[1, 10] = np.nan
    with pytest.raises(ValueError, match='NaN'):
        estimate_motion_spectrum(t[:400], bad)
    with pytest.raises(ValueError, match='too short'):
        estimate_motion_spectrum(t[:3], x[:, :3])
    with pytest.raises(ValueError, match=r'\(3, n\)'):
        estimate_motion_spectrum(t[:400], x[:2, :400])
    with pytest.raises(ValueError, match='increasing'):
        estimate_motion_spectrum(t[:400][::-1], x[:, :400])
