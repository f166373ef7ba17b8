"""Random-phase realisation of a long-crested sea travelling towards -y (MODEL.md §2).

``ζ(y, t) = Σ a_i cos(ω_i t + k_i y + ε_i)``, deep water ``k_i = ω_i²/g``, phases referred
to the FPSO CoG (y = 0). Hull reflection and diffraction are neglected (a known
limitation). All functions are vectorised over time; sums are evaluated in chunks so a
one-hour record at 50 Hz does not need gigabytes.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from .config_io import (ParameterError, choice, config_dir, from_mapping, integer, load_yaml,
                        num)
from .sea_states import SeaState
from .seeding import rng_streams
from .spectra import _INTEGRATION_OMEGA, spectrum_of

GRAVITY_M_S2 = 9.81
_CHUNK = 4096  # time samples per chunk of a harmonic sum
_BASIS_ROWS = 256  # samples per chunk on a uniform grid (its cos/sin tables stay in cache)
_UNIFORM_ATOL_S = 1e-9  # a time grid this close to uniform takes the fast path of harmonic_sum


@dataclass(frozen=True)
class WaveSettings:
    """Discretisation of the spectrum (config/waves.yaml)."""

    n_components: int = integer(256, 'MODEL.md §2', lo=1, hi=100_000)
    omega_min_rad_s: float = num(0.2, 'rad/s', 'MODEL.md §2', lo=0.0, lo_exclusive=True)
    omega_max_rad_s: float = num(3.0, 'rad/s', 'MODEL.md §2', lo=0.0, lo_exclusive=True)
    max_tail_fraction: float = num(0.01, '-', 'MODEL.md §2', lo=0.0, hi=0.5)
    spectrum: str = choice('ittc', ('ittc', 'jonswap'), 'MODEL.md §2 (reference study: ITTC)')
    gamma: float = num(3.3, '-', 'MODEL.md §2 (JONSWAP default)', lo=1.0, hi=10.0)

    def __post_init__(self) -> None:
        if self.omega_max_rad_s <= self.omega_min_rad_s:
            raise ParameterError('waves: omega_max_rad_s must exceed omega_min_rad_s')


def load_wave_settings(path: Optional[Path | str] = None) -> WaveSettings:
    path = Path(path) if path is not None else config_dir() / 'waves.yaml'
    return from_mapping(WaveSettings, load_yaml(path), str(path))


def _uniform_step_s(t: np.ndarray) -> Optional[float]:
    """The step of ``t`` if it is a uniform grid (to 1 ns, or to the resolution of float64
    at the grid's magnitude, whichever is coarser), else None.

    At wall-clock times (~1.8e9 s) float64 resolves only ~0.24 µs, so a grid k·Δt never
    matches itself to 1 ns; without the second bound every live window search fell to the
    per-sample trigonometric path (4–5x slower, README "Benchmarks"). Below ~4e6 s the
    tolerance is the 1 ns it always was (results there are unchanged, bit for bit)."""
    if t.size < 2:
        return None
    step = (t[-1] - t[0]) / (t.size - 1)
    if step <= 0:
        return None
    grid = t[0] + step * np.arange(t.size)
    tolerance = max(_UNIFORM_ATOL_S, 4.0 * float(np.spacing(max(abs(t[0]), abs(t[-1])))))
    return float(step) if np.max(np.abs(t - grid)) <= tolerance else None


_BASIS_BLOCK = 16   # basis rows per block: cos/sin are evaluated for 2·16 rows, not 256


def _basis_tables(step_s: float, rows: int, omega_rad_s: np.ndarray) -> tuple:
    """``cos`` and ``sin(ω_i k Δt)`` for k < rows, (rows, N) each. Row k = 16a + b is the
    product of exp(iω·16aΔt) and exp(iωbΔt), each evaluated directly (no recurrence), so
    every entry is within a few ulp of the direct value at an eighth of the cos/sin calls
    (the tables were 60 % of an ensemble's FPSO-motion synthesis, docs/dynamics.md)."""
    block, n = _BASIS_BLOCK, omega_rad_s.size
    n_blocks = -(-rows // block)
    fine = np.multiply.outer(step_s * np.arange(block), omega_rad_s)              # (16, N)
    coarse = np.multiply.outer(step_s * block * np.arange(n_blocks), omega_rad_s)  # (rows/16, N)
    c1, s1, c16, s16 = np.cos(fine), np.sin(fine), np.cos(coarse), np.sin(coarse)
    cos_table, sin_table = np.empty((n_blocks, block, n)), np.empty((n_blocks, block, n))
    product = np.empty((block, n))
    for a in range(n_blocks):      # in place, block by block: no large temporaries
        np.multiply(c16[a], c1, out=cos_table[a])
        np.multiply(s16[a], s1, out=product)
        cos_table[a] -= product
        np.multiply(s16[a], c1, out=sin_table[a])
        np.multiply(c16[a], s1, out=product)
        sin_table[a] += product
    return cos_table.reshape(-1, n)[:rows], sin_table.reshape(-1, n)[:rows]


def harmonic_sum(t_s: np.ndarray, omega_rad_s: np.ndarray, coefficients: np.ndarray,
                 spatial_phase_rad: Optional[np.ndarray] = None) -> np.ndarray:
    """``Re Σ_i c_im exp(i(ω_i t + ψ_i))`` for every column m of ``coefficients``.

    ``t_s``: (nt,) times; ``coefficients``: (N,) or (N, m) complex; ``spatial_phase_rad``:
    optional (N,) or (nt, N) extra phase (e.g. ``k_i y``). Returns (nt,) or (nt, m).

    Memory stays bounded: the sum is evaluated in chunks of samples. On a uniform time
    grid (the usual case) the tables ``cos``/``sin(ω_i k Δt)`` of one short chunk
    (``_BASIS_ROWS`` samples, small enough to stay in cache) are computed once, and each chunk
    is two real matrix products with the coefficients rotated to the chunk's start time, so
    no trigonometric function is evaluated per sample. This is exact (no recurrence), only
    faster: about 20x for a 1 h, 50 Hz, 256-component record (scripts/bench_motion.py).
    """
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    omega = np.asarray(omega_rad_s, dtype=float)
    coef = np.asarray(coefficients, dtype=complex)
    vector = coef.ndim == 1
    coef = coef.reshape(coef.shape[0], -1)
    spatial = None if spatial_phase_rad is None else np.asarray(spatial_phase_rad, dtype=float)
    if spatial is not None and spatial.ndim == 1:
        coef = coef * np.exp(1j * spatial)[:, None]  # a fixed position: fold ψ_i into c_i
        spatial = None
    out = np.empty((t.size, coef.shape[1]))
    step = _uniform_step_s(t) if spatial is None else None
    if step is not None:
        rows = min(_BASIS_ROWS, t.size)
        cos_table, sin_table = _basis_tables(step, rows, omega)
        for start in range(0, t.size, rows):
            stop = min(start + rows, t.size)
            rotated = coef * np.exp(1j * omega * t[start])[:, None]
            out[start:stop] = cos_table[:stop - start] @ rotated.real \
                - sin_table[:stop - start] @ rotated.imag
        return out[:, 0] if vector else out
    for start in range(0, t.size, _CHUNK):
        stop = min(start + _CHUNK, t.size)
        phase = np.multiply.outer(t[start:stop], omega)
        if spatial is not None:
            phase += spatial[start:stop]
        out[start:stop] = np.cos(phase) @ coef.real - np.sin(phase) @ coef.imag
    return out[:, 0] if vector else out


@dataclass(frozen=True)
class WaveField:
    """One realisation: components with frequency, wavenumber, amplitude and phase."""

    omega_rad_s: np.ndarray
    wavenumber_rad_m: np.ndarray
    amplitude_m: np.ndarray
    phase_rad: np.ndarray
    bin_width_rad_s: float

    @property
    def complex_amplitude(self) -> np.ndarray:
        """``a_i exp(i ε_i)``: the elevation at y = 0 is ``Re Σ (.) exp(i ω_i t)``."""
        return self.amplitude_m * np.exp(1j * self.phase_rad)

    @property
    def max_elevation_bound_m(self) -> float:
        """Height above which the dynamics need not evaluate the wave at the craft:
        min(Σ a_i, 3 Hs). Σ a_i is the hard bound; 3 Hs = 12 σ, which a sum of this many
        random-phase components exceeds with probability far below 1e-30 per sample."""
        hard = float(np.sum(self.amplitude_m))
        hs = 4.0 * math.sqrt(0.5 * float(np.sum(self.amplitude_m**2)))
        return min(hard, 3.0 * hs)

    def _spatial(self, y_m) -> np.ndarray:
        y = np.asarray(y_m, dtype=float)
        return np.multiply.outer(y, self.wavenumber_rad_m) if y.ndim else self.wavenumber_rad_m * y

    def surface(self, y_m, t_s: np.ndarray) -> dict:
        """Elevation ``zeta_m``, its rate ``zeta_dot_m_s``, slope ``slope_rad`` (∂ζ/∂y, small)
        and the surface particle velocities ``v_y_m_s``, ``v_z_m_s`` at (y, t).

        ``y_m`` is a scalar or an array of the same length as ``t_s``.
        """
        c = self.complex_amplitude
        w, k = self.omega_rad_s, self.wavenumber_rad_m
        columns = np.stack([c, 1j * w * c, 1j * k * c, -w * c], axis=1)
        sums = harmonic_sum(t_s, w, columns, self._spatial(y_m))
        return {'zeta_m': sums[:, 0], 'zeta_dot_m_s': sums[:, 1], 'slope_rad': sums[:, 2],
                'v_y_m_s': sums[:, 3], 'v_z_m_s': sums[:, 1]}

    def elevation(self, y_m, t_s: np.ndarray) -> np.ndarray:
        return harmonic_sum(t_s, self.omega_rad_s, self.complex_amplitude, self._spatial(y_m))


def _cumulative_m0(sea: SeaState) -> np.ndarray:
    """∫ S dω from the start of the fine integration grid up to each of its points, m² (read-only)."""
    return _cumulative_m0_of(sea.spectrum, sea.hs_m, sea.tp_s, sea.gamma)


@functools.lru_cache(maxsize=64)
def _cumulative_m0_of(spectrum: str, hs_m: float, tp_s: float, gamma: float) -> np.ndarray:
    # Cached: an ensemble realises many seeds of one sea, and this fine-grid integral is
    # most of the cost of a realisation (~25 ms ITTC, ~50 ms JONSWAP).
    sea = SeaState(hs_m=hs_m, tp_s=tp_s, spectrum=spectrum, gamma=gamma)
    s = spectrum_of(sea, _INTEGRATION_OMEGA)
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1])
                                                  * np.diff(_INTEGRATION_OMEGA))])
    cumulative.setflags(write=False)
    return cumulative


def _band(sea: SeaState, settings: WaveSettings, cumulative: Optional[np.ndarray] = None) -> tuple:
    """The band, widened where the default one would leave more than the allowed tail."""
    low, high = settings.omega_min_rad_s, settings.omega_max_rad_s
    if sea.hs_m == 0 or sea.spectrum == 'regular':
        return low, high
    cumulative = _cumulative_m0(sea) if cumulative is None else cumulative
    share = cumulative / cumulative[-1]
    half = 0.5 * settings.max_tail_fraction
    needed_low = float(np.interp(half, share, _INTEGRATION_OMEGA))
    needed_high = float(np.interp(1.0 - half, share, _INTEGRATION_OMEGA))
    return min(low, needed_low), max(high, needed_high)


def realise_waves(sea: SeaState, seed: int, settings: Optional[WaveSettings] = None) -> WaveField:
    """The seeded random-phase realisation of ``sea``.

    Frequencies: one per bin of width Δω over the band, at a uniformly random position
    inside its bin (so the record does not repeat with period 2π/Δω). Phases uniform on
    [0, 2π). Draw order (fixed, documented): all bin offsets, then all phases, from the
    seed's 'waves' stream.

    Amplitudes ``a_i = sqrt(2 E_i)`` with ``E_i = ∫_bin S dω`` the energy of the bin: to
    first order in Δω this is MODEL.md §2's ``sqrt(2 S(ω_i) Δω)``, but the realised
    variance ``Σ a_i²/2`` then equals the band's m0 exactly, whatever the random offsets.
    (With ``S(ω_i) Δω`` a narrow JONSWAP, γ = 7 at Tp = 20 s, missed Hs²/16 by up to 6 %.)
    """
    settings = settings or WaveSettings()
    rng = rng_streams(seed)['waves']
    if sea.spectrum == 'regular':
        omega = np.array([sea.omega_peak_rad_s])
        phase = rng.uniform(0.0, 2.0 * math.pi, 1)
        return WaveField(omega, omega**2 / GRAVITY_M_S2, np.array([0.5 * sea.hs_m]), phase, 0.0)
    cumulative = _cumulative_m0(sea)
    low, high = _band(sea, settings, cumulative)
    n = settings.n_components
    width = (high - low) / n
    offsets = rng.uniform(0.0, 1.0, n)
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    omega = low + (np.arange(n) + offsets) * width
    edges = low + np.arange(n + 1) * width
    bin_energy = np.clip(np.diff(np.interp(edges, _INTEGRATION_OMEGA, cumulative)), 0.0, None)
    amplitude = np.sqrt(2.0 * bin_energy)
    return WaveField(omega, omega**2 / GRAVITY_M_S2, amplitude, phase, width)
