"""One-sided wave spectra S(ω) in m²·s/rad (MODEL.md §2). ``omega`` in rad/s.

The JONSWAP normalisation ``A_γ = 1 - 0.287 ln γ`` is an approximation that drifts by
~2 % at γ = 7; :func:`jonswap_spectrum` therefore renormalises by default so that the
continuous spectrum's zeroth moment is exactly ``Hs²/16`` (``renormalise=False`` gives the
textbook formula).
"""
from __future__ import annotations

import math

import numpy as np

from rescue_craft_sim.sea.sea_states import SeaState

# Wide, fine band used to integrate spectra "exactly" (tails beyond hold < 1e-9 of m0).
_INTEGRATION_OMEGA = np.linspace(1e-3, 40.0, 400_001)


def ittc_spectrum(omega_rad_s: np.ndarray, hs_m: float, tp_s: float) -> np.ndarray:
    """ITTC / two-parameter Bretschneider: (5/16) Hs² ωp⁴ ω⁻⁵ exp(-5/4 (ωp/ω)⁴)."""
    omega = np.asarray(omega_rad_s, dtype=float)
    omega_p = 2.0 * math.pi / tp_s
    with np.errstate(divide='ignore', over='ignore', invalid='ignore'):
        s = (5.0 / 16.0) * hs_m**2 * omega_p**4 * omega**-5.0 \
            * np.exp(-1.25 * (omega_p / omega) ** 4)
    return np.where(omega > 0, np.nan_to_num(s, nan=0.0, posinf=0.0), 0.0)


def _jonswap_shape(omega: np.ndarray, hs_m: float, tp_s: float, gamma: float) -> np.ndarray:
    omega_p = 2.0 * math.pi / tp_s
    sigma = np.where(omega <= omega_p, 0.07, 0.09)
    peak = gamma ** np.exp(-((omega - omega_p) ** 2) / (2.0 * sigma**2 * omega_p**2))
    return (1.0 - 0.287 * math.log(gamma)) * ittc_spectrum(omega, hs_m, tp_s) * peak


def jonswap_spectrum(omega_rad_s: np.ndarray, hs_m: float, tp_s: float, gamma: float = 3.3,
                     renormalise: bool = True) -> np.ndarray:
    """JONSWAP: A_γ S_ITTC(ω) γ^exp(-(ω-ωp)²/(2σ²ωp²)), σ = 0.07 below ωp, 0.09 above."""
    omega = np.asarray(omega_rad_s, dtype=float)
    s = _jonswap_shape(omega, hs_m, tp_s, gamma)
    if renormalise and hs_m > 0:
        m0 = np.trapezoid(_jonswap_shape(_INTEGRATION_OMEGA, hs_m, tp_s, gamma),
                          _INTEGRATION_OMEGA)
        s = s * (hs_m**2 / 16.0) / m0
    return s


def spectrum_of(sea: SeaState, omega_rad_s: np.ndarray) -> np.ndarray:
    """The spectrum the sea state names, evaluated at ``omega_rad_s``."""
    if sea.spectrum == 'jonswap':
        return jonswap_spectrum(omega_rad_s, sea.hs_m, sea.tp_s, sea.gamma)
    if sea.spectrum == 'ittc':
        return ittc_spectrum(omega_rad_s, sea.hs_m, sea.tp_s)
    raise ValueError(f'sea state spectrum {sea.spectrum!r} has no continuous spectrum')


def spectral_moment(omega_rad_s: np.ndarray, s: np.ndarray, order: int = 0) -> float:
    """m_n = ∫ ω^n S(ω) dω by the trapezoidal rule over the given points."""
    omega = np.asarray(omega_rad_s, dtype=float)
    return float(np.trapezoid(omega**order * np.asarray(s), omega))


def tail_fraction(sea: SeaState, omega_min: float, omega_max: float) -> float:
    """Share of the continuous spectrum's m0 lying outside [omega_min, omega_max]."""
    if sea.hs_m == 0:
        return 0.0
    s = spectrum_of(sea, _INTEGRATION_OMEGA)
    total = np.trapezoid(s, _INTEGRATION_OMEGA)
    inside = (_INTEGRATION_OMEGA >= omega_min) & (_INTEGRATION_OMEGA <= omega_max)
    return float(1.0 - np.trapezoid(s[inside], _INTEGRATION_OMEGA[inside]) / total)
