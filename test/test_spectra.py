"""ITTC and JONSWAP spectra (MODEL.md §2, §10): normalisation, peak, shape and tails."""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.sea.spectra import (ittc_spectrum, jonswap_spectrum, spectral_moment,
                                      spectrum_of, tail_fraction)
from rescue_craft_sim.sea.waves import WaveSettings, _band

HS_M = 3.25
FINE_OMEGA = np.linspace(1e-3, 60.0, 600_001)  # wide and fine: the tails beyond hold < 1e-5 of m0


def sea(tp_s: float, spectrum: str = 'ittc', gamma: float = 3.3) -> SeaState:
    return SeaState(hs_m=HS_M, tp_s=tp_s, spectrum=spectrum, gamma=gamma)


def a_gamma(gamma: float) -> float:
    return 1.0 - 0.287 * math.log(gamma)


SPECTRA = [('ittc', 3.3), ('jonswap', 1.0), ('jonswap', 3.3), ('jonswap', 7.0)]


@pytest.mark.parametrize('spectrum, gamma', SPECTRA)
@pytest.mark.parametrize('tp_s', [5.0, 9.7, 15.0, 20.0])
def test_m0_over_the_discretised_band_is_hs2_over_16(spectrum, gamma, tp_s):
    """∫S dω over the band the realisation uses (widened where needed) is Hs²/16 within 1 %."""
    the_sea = sea(tp_s, spectrum, gamma)
    low, high = _band(the_sea, WaveSettings())
    omega = np.linspace(low, high, 20_001)
    m0 = spectral_moment(omega, spectrum_of(the_sea, omega))
    assert m0 == pytest.approx(HS_M**2 / 16.0, rel=0.01)


@pytest.mark.parametrize('gamma', [1.0, 3.3, 7.0])
def test_jonswap_renormalised_by_default_textbook_otherwise(gamma):
    exact = HS_M**2 / 16.0
    renormalised = spectral_moment(FINE_OMEGA, jonswap_spectrum(FINE_OMEGA, HS_M, 9.7, gamma))
    textbook = spectral_moment(FINE_OMEGA, jonswap_spectrum(FINE_OMEGA, HS_M, 9.7, gamma,
                                                            renormalise=False))
    assert renormalised == pytest.approx(exact, rel=1e-4)
    if gamma == 7.0:  # A_γ drifts ~2 % by γ = 7: that is why the default renormalises
        assert abs(textbook / exact - 1.0) > 0.015
    # renormalising only scales: the shape is the textbook one
    omega = np.linspace(0.2, 5.0, 97)
    ratio = jonswap_spectrum(omega, HS_M, 9.7, gamma) \
        / jonswap_spectrum(omega, HS_M, 9.7, gamma, renormalise=False)
    assert np.ptp(ratio) < 1e-12 * ratio.max()


@pytest.mark.parametrize('gamma', [1.0, 2.0, 3.3, 7.0])
def test_jonswap_at_peak_is_a_gamma_times_gamma_times_ittc(gamma):
    omega_p = np.array([2.0 * math.pi / 9.7])
    jonswap = jonswap_spectrum(omega_p, HS_M, 9.7, gamma, renormalise=False)
    assert jonswap == pytest.approx(a_gamma(gamma) * gamma * ittc_spectrum(omega_p, HS_M, 9.7),
                                    rel=1e-12)


def test_jonswap_peak_widths_below_and_above_the_peak():
    """γ^exp(-(ω-ωp)²/(2σ²ωp²)) reaches γ^exp(-1/2) one σ·ωp from the peak: σ = 0.07 / 0.09."""
    gamma, tp_s = 3.3, 9.7
    omega_p = 2.0 * math.pi / tp_s
    omega = np.array([omega_p * (1 - 0.07), omega_p * (1 + 0.09)])
    enhancement = jonswap_spectrum(omega, HS_M, tp_s, gamma, renormalise=False) \
        / (a_gamma(gamma) * ittc_spectrum(omega, HS_M, tp_s))
    assert enhancement == pytest.approx(gamma ** math.exp(-0.5), rel=1e-12)


def test_jonswap_gamma_1_equals_ittc():
    ittc = ittc_spectrum(FINE_OMEGA, HS_M, 9.7)
    np.testing.assert_allclose(jonswap_spectrum(FINE_OMEGA, HS_M, 9.7, 1.0, renormalise=False),
                               ittc, rtol=1e-14, atol=0)
    # renormalised, it differs only by the numerical integration of the fine grid
    np.testing.assert_allclose(jonswap_spectrum(FINE_OMEGA, HS_M, 9.7, 1.0), ittc,
                               rtol=1e-4, atol=0)


@pytest.mark.parametrize('tp_s', [5.0, 9.7, 16.4])
def test_ittc_peaks_at_omega_p_with_the_known_mean_periods(tp_s):
    s = ittc_spectrum(FINE_OMEGA, HS_M, tp_s)
    omega_p = 2.0 * math.pi / tp_s
    assert FINE_OMEGA[np.argmax(s)] == pytest.approx(omega_p, abs=2e-4)
    m0, m1, m2 = (spectral_moment(FINE_OMEGA, s, order) for order in (0, 1, 2))
    assert m0 == pytest.approx(HS_M**2 / 16.0, rel=1e-4)
    # closed form m_n = m0 ωp^n (5/4)^(n/4) Γ(1 - n/4): T1 = 0.772 Tp, Tz = 0.710 Tp
    assert 2 * math.pi * m0 / m1 == pytest.approx(tp_s / (1.25**0.25 * math.gamma(0.75)), rel=1e-4)
    assert 2 * math.pi * math.sqrt(m0 / m2) == pytest.approx(
        tp_s / math.sqrt(1.25**0.5 * math.gamma(0.5)), rel=2e-3)  # m2's ω⁻³ tail converges slowly


def test_tail_fraction_matches_the_closed_form_ittc_distribution():
    """For ITTC the share of m0 below ω is exp(-(5/4)(ωp/ω)⁴)."""
    tp_s, low, high = 5.0, 0.2, 3.0
    omega_p = 2.0 * math.pi / tp_s
    share_below = lambda w: math.exp(-1.25 * (omega_p / w) ** 4)  # noqa: E731
    expected = share_below(low) + 1.0 - share_below(high)
    assert tail_fraction(sea(tp_s), low, high) == pytest.approx(expected, rel=1e-3)
    assert expected > 0.01  # the default band is too narrow for Tp = 5 s (see test_waves)


def test_calm_and_zero_frequency_give_zero_not_nan():
    assert np.all(ittc_spectrum(FINE_OMEGA[:100], 0.0, 8.0) == 0.0)
    assert np.all(jonswap_spectrum(FINE_OMEGA[:100], 0.0, 8.0) == 0.0)
    at_zero = ittc_spectrum(np.array([0.0, 1e-6]), HS_M, 8.0)
    assert np.all(at_zero == 0.0)
    assert tail_fraction(SeaState(hs_m=0.0, tp_s=8.0), 0.2, 3.0) == 0.0
