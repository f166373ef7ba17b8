"""Spectral estimate of a measured FPSO-motion window and coherent re-synthesis.

The FPSO's own motion sensor gives sway, heave and roll at the CoG. From a window of it
we estimate the one-sided auto and cross spectral densities of the three channels
(Welch, Hann segments, 50 % overlap; ``scipy.signal.welch`` / ``csd``) and synthesise new
random-phase realisations that keep the full 3×3 cross-spectral matrix, so the coherence
and phase between sway, heave and roll survive: at each frequency bin the Hermitian
matrix ``S(f) = V Λ V^H`` gives component amplitudes ``c = Σ_k sqrt(2 λ_k Δf) V_k e^{iε_k}``
with independent uniform phases ``ε_k``; then ``E[c c^H] / 2 = S Δf``. (For a long-crested
sea the three motions are responses to one elevation and ``S`` is rank one: one term then
carries everything, which is the "reference channel plus transfer functions" method.)

Bin frequencies are moved to a random place inside their bin, as in :mod:`rescue_craft_sim.sea.waves`, so a
realisation does not repeat. Velocities and accelerations are exact derivatives of the
harmonic sums. The window's mean (e.g. a static heel) is added back to the displacement.

Limitations (docs/decision.md): the estimate needs a stationary window (checked by
:func:`stationarity_ratio`); frequency resolution is 1/segment length; a realisation
carries no information about the wave *at the craft*, which the prediction takes from
the sea-state parameters, so wave and FPSO motion are not phase-consistent with each other.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, List, Optional, Sequence, cast

import numpy as np

from rescue_craft_sim.vessel.fpso_motion import RigidMotion
from rescue_craft_sim.settings.seeding import rng_streams
from rescue_craft_sim.sea.waves import harmonic_sum

CHANNELS = ('sway', 'heave', 'roll')
DEFAULT_STATIONARITY_FLOOR_STD = (0.02, 0.02, math.radians(0.05))
"""Standard deviations (sway m, heave m, roll rad) below which motion is too small to matter
for a launch: :func:`stationarity_ratio` raises each half's variance to at least these."""


@dataclass(frozen=True)
class MotionSpectrum:
    """One-sided cross-spectral densities of (sway m, heave m, roll rad).

    ``csd``: (3, 3, m) complex, ``csd[j, k] = S_jk`` with ``S_jk = E[X_j X_k*]``-type
    convention (units²/Hz); ``frequency_hz``: (m,) bin centres inside the band;
    ``mean``: (3,) window means.
    """

    frequency_hz: np.ndarray
    csd: np.ndarray
    bin_width_hz: float
    mean: np.ndarray
    duration_s: float
    sample_rate_hz: float
    n_segments: int

    def variance(self) -> np.ndarray:
        """m0 of each channel (units²): the integral of its auto-spectrum over the band."""
        return cast(np.ndarray, np.real(np.einsum('jjm->jm', self.csd)).sum(axis=1) * self.bin_width_hz)

    def significant_amplitude(self) -> np.ndarray:
        """``2 sqrt(m0)`` per channel (half the significant double amplitude ``4 sqrt(m0)``)."""
        return cast(np.ndarray, 2.0 * np.sqrt(self.variance()))

    def coherence(self, j: int, k: int) -> np.ndarray:
        """Magnitude-squared coherence of channels j and k per bin (NaN where no power)."""
        sjj, skk = np.real(self.csd[j, j]), np.real(self.csd[k, k])
        with np.errstate(invalid='ignore', divide='ignore'):
            return cast(np.ndarray, np.abs(self.csd[j, k]) ** 2 / (sjj * skk))


def uniform_window(time_s: np.ndarray, values: np.ndarray, sample_rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """``values`` (c, n) at increasing ``time_s`` linearly resampled to a uniform grid."""
    t = np.asarray(time_s, dtype=float)
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0):
        raise ValueError('motion window: time_s must hold at least 2 strictly increasing stamps')
    grid = np.arange(t[0], t[-1] + 0.5 / sample_rate_hz, 1.0 / sample_rate_hz)
    grid = grid[grid <= t[-1]]
    resampled = np.stack([np.interp(grid, t, row) for row in np.atleast_2d(values)])
    return grid, resampled


def stationarity_ratio(displacement: np.ndarray,
                       floor_std: Sequence[float] = DEFAULT_STATIONARITY_FLOOR_STD) -> np.ndarray:
    """Per channel, the larger over the smaller variance of the window's two halves.

    Each half's variance is first raised to ``floor_std**2`` (sway m, heave m, roll rad),
    so motions too small to matter for a launch (a calm sea) cannot look non-stationary.
    """
    x = np.atleast_2d(np.asarray(displacement, dtype=float))
    half = x.shape[1] // 2
    if half < 2:
        raise ValueError('motion window: too short for a stationarity check')
    floor = np.asarray(floor_std, dtype=float) ** 2
    v1 = np.maximum(np.var(x[:, :half], axis=1), floor)
    v2 = np.maximum(np.var(x[:, half:2 * half], axis=1), floor)
    return cast(np.ndarray, np.maximum(v1, v2) / np.minimum(v1, v2))


def estimate_motion_spectrum(time_s: np.ndarray, displacement: np.ndarray, *,
                             sample_rate_hz: float = 4.0, segment_s: float = 256.0,
                             band_hz: Sequence[float] = (0.02, 0.5)) -> MotionSpectrum:
    """Welch estimate of the cross spectra of a window of FPSO CoG displacement (3, n).

    The window is resampled to ``sample_rate_hz`` (it must resolve ``band_hz``), split in
    Hann segments of ``segment_s`` (shortened to the window if longer) with 50 % overlap;
    bins outside ``band_hz`` are dropped (the FPSO's first-order motions live inside it).
    """
    x_raw = np.asarray(displacement, dtype=float)
    if x_raw.ndim != 2 or x_raw.shape[0] != 3:
        raise ValueError(f'motion window: displacement must be (3, n), got shape {x_raw.shape}')
    if not (np.all(np.isfinite(x_raw)) and np.all(np.isfinite(time_s))):
        raise ValueError('motion window: holds NaN or inf')
    low_hz, high_hz = float(band_hz[0]), float(band_hz[1])
    if not 0 <= low_hz < high_hz <= 0.5 * sample_rate_hz:
        raise ValueError(f'motion window: band {band_hz} Hz must lie within (0, Nyquist = '
                         f'{0.5 * sample_rate_hz} Hz)')
    # imported here: scipy.signal takes ~1 s to load, and the commands that only predict from a
    # sea state (predict, workability, window) never estimate a measured window
    from scipy.signal import csd, welch
    t, x = uniform_window(time_s, x_raw, sample_rate_hz)
    nperseg = int(min(round(segment_s * sample_rate_hz), x.shape[1]))
    if nperseg < 16:
        raise ValueError(f'motion window: {t[-1] - t[0]:.1f} s is too short for a spectral estimate')
    mean = x.mean(axis=1)
    kwargs = dict(fs=sample_rate_hz, window='hann', nperseg=nperseg, noverlap=nperseg // 2,
                  detrend='constant', scaling='density')
    freq, _ = welch(x[0], **kwargs)
    matrix = np.empty((3, 3, freq.size), dtype=complex)
    for j in range(3):
        for k in range(j, 3):
            # scipy's csd(a, b) estimates E[conj(A) B]: S_jk = E[X_j conj(X_k)] is csd(x_k, x_j).
            _, s = csd(x[k], x[j], **kwargs)
            if j == k:
                s = np.real(s).astype(complex)
            matrix[j, k] = s
            matrix[k, j] = np.conj(s)
    keep = (freq > 0) & (freq >= low_hz) & (freq <= high_hz)
    if not np.any(keep):
        raise ValueError('motion window: no spectral bin inside the band')
    n_segments = 1 + max(0, (x.shape[1] - nperseg) // (nperseg - nperseg // 2))
    return MotionSpectrum(freq[keep], matrix[:, :, keep], float(freq[1] - freq[0]), mean,
                          float(t[-1] - t[0]), float(sample_rate_hz), int(n_segments))


def _component_coefficients(spectrum: MotionSpectrum, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """Random bin frequencies (rad/s) and complex coefficients (m, 3) of one realisation.

    Draw order (fixed): all bin offsets, then all phases (m × 3).
    """
    m = spectrum.frequency_hz.size
    offsets = rng.uniform(-0.5, 0.5, m)
    phases = rng.uniform(0.0, 2.0 * math.pi, (m, 3))
    omega = 2.0 * math.pi * (spectrum.frequency_hz + offsets * spectrum.bin_width_hz)
    omega = np.maximum(omega, 1e-6)
    matrices = np.transpose(spectrum.csd, (2, 0, 1))               # (m, 3, 3) Hermitian
    eigenvalues, vectors = np.linalg.eigh(matrices)                 # (m, 3), (m, 3, 3)
    weights = np.sqrt(2.0 * np.clip(eigenvalues, 0.0, None) * spectrum.bin_width_hz)  # (m, 3)
    coef = np.einsum('mjk,mk->mj', vectors, weights * np.exp(1j * phases))
    return omega, coef


def synthesise_motion(spectrum: MotionSpectrum, time_s: np.ndarray, seed: int,
                      keep_mean: bool = True) -> RigidMotion:
    """One realisation with the cross spectra of ``spectrum``, sampled at ``time_s``.

    Uses the 'resynthesis' stream of ``seed`` (:func:`~rescue_craft_sim.settings.seeding.rng_streams`),
    so a seed names the same realisation on every machine.
    """
    omega, coef = _component_coefficients(spectrum, rng_streams(seed)['resynthesis'])
    iw = (1j * omega)[:, None]
    columns = np.concatenate([coef, iw * coef, iw**2 * coef], axis=1)   # (m, 9)
    t = np.asarray(time_s, dtype=float)
    sums = harmonic_sum(t, omega, columns)
    displacement = sums[:, 0:3].T.copy()
    if keep_mean:
        displacement += spectrum.mean[:, None]
    return RigidMotion(t, displacement, sums[:, 3:6].T.copy(), sums[:, 6:9].T.copy())


def synthesise_motions(spectrum: MotionSpectrum, seeds: Sequence[int], duration_s: float,
                       interval_s: float, keep_mean: bool = True) -> List[RigidMotion]:
    """One realisation per seed on ``[0, duration_s]`` at ``interval_s``."""
    if not (duration_s > 0 and interval_s > 0):
        raise ValueError('synthesis: duration_s and interval_s must be > 0')
    t = np.arange(0.0, duration_s + 0.5 * interval_s, interval_s)
    return [synthesise_motion(spectrum, t, int(seed), keep_mean) for seed in seeds]


def spectrum_summary(spectrum: Optional[MotionSpectrum]) -> dict[str, Any]:
    """String values describing an estimate (for an advisory's values)."""
    if spectrum is None:
        return {}
    amp = spectrum.significant_amplitude()
    return {
        'window_duration_s': f'{spectrum.duration_s:.1f}',
        'window_segments': str(spectrum.n_segments),
        'window_sway_sig_amp_m': f'{amp[0]:.3f}',
        'window_heave_sig_amp_m': f'{amp[1]:.3f}',
        'window_roll_sig_amp_deg': f'{math.degrees(amp[2]):.3f}',
    }
