"""Random-phase realisation of a directional sea (MODEL.md §2, §12.2).

A sea is a list of wave systems (the wind sea of the sea state, optionally a swell), each
with its own spectrum, mean direction ``μ_m`` (where the waves come FROM, relative to the
bow, positive towards the launch side: 90° is a beam sea from the launch side) and
spreading ``D(θ) = C(n) cos^n(θ - μ_m)`` or none (long-crested). Single summation: each
system keeps its N components and component i travels from one direction ``θ_i``:
``ζ(x, y, t) = Σ a_i cos(ω_i t + k_i (x cos θ_i + y sin θ_i) + ε_i)``, deep water
``k_i = ω_i²/g``, phases referred to the FPSO CoG. A long-crested sea from 90° is v4's
``Σ a_i cos(ω_i t + k_i y + ε_i)``, bit for bit. Hull reflection and diffraction are
neglected here; the hull's near field at the craft is vessel/near_field.py's (MODEL.md §12.4).
All functions are vectorised over time; sums are evaluated in chunks so a one-hour record at
50 Hz does not need gigabytes.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, List, Optional, Tuple, cast

import numpy as np

from rescue_craft_sim.settings.config_io import (ParameterError, choice, config_dir, flag, from_mapping, integer,
                                                 load_yaml, num, text)
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.settings.seeding import rng_streams
from rescue_craft_sim.sea.spectra import _INTEGRATION_OMEGA, spectrum_of

GRAVITY_M_S2 = 9.81
_CHUNK = 4096  # time samples per chunk of a harmonic sum
_BASIS_ROWS = 256  # samples per chunk on a uniform grid (its cos/sin tables stay in cache)
_UNIFORM_ATOL_S = 1e-9  # a time grid this close to uniform takes the fast path of harmonic_sum


SPREADING_N_RANGE = (0.5, 1000.0)
"""Spreading exponents n a system may have (DNV-RP-C205: 2-4 wind sea, >= 6 swell)."""
NEAR_FIELD_MODES = ('incident', 'bem')


def _spreading_field(default: Optional[float], source: str) -> Any:
    return dataclasses.field(default=default, metadata={
        'kind': 'float_or_none', 'unit': '-', 'min': SPREADING_N_RANGE[0], 'max': SPREADING_N_RANGE[1],
        'source': source})


@dataclass(frozen=True)
class WaveSettings:
    """Discretisation of the spectrum (config/waves.yaml)."""

    n_components: int = integer(256, 'MODEL.md §2', lo=1, hi=100_000)
    omega_min_rad_s: float = num(0.2, 'rad/s', 'MODEL.md §2', lo=0.0, lo_exclusive=True)
    omega_max_rad_s: float = num(3.0, 'rad/s', 'MODEL.md §2', lo=0.0, lo_exclusive=True)
    max_tail_fraction: float = num(0.01, '-', 'MODEL.md §2', lo=0.0, hi=0.5)
    spectrum: str = choice('ittc', ('ittc', 'jonswap'), 'MODEL.md §2 (reference study: ITTC)')
    gamma: float = num(3.3, '-', 'MODEL.md §2 (JONSWAP default)', lo=1.0, hi=10.0)
    # directions (MODEL.md §12.1, §12.2): where the waves come FROM, relative to the bow,
    # positive towards the launch side (0 head, 90 beam from the launch side, 180 following)
    direction_deg: float = num(90.0, 'deg', 'wind sea mean direction, from the bow (90: beam, launch side)',
                               lo=-360.0, hi=360.0)
    spreading_n: Optional[float] = _spreading_field(
        None, 'wind sea spreading cos^n: n, or null for long-crested (MODEL.md §12.2 names n = 4 for a '
        'wind sea; long-crested, the v4 case, is the shipped default: docs/directional_seas.md)')
    swell_hs_m: float = num(0.0, 'm', 'swell significant wave height (0: no swell)', lo=0.0, hi=30.0)
    swell_tp_s: float = num(12.0, 's', 'swell peak period', lo=1.0, hi=30.0)
    swell_direction_deg: float = num(90.0, 'deg', 'swell mean direction, from the bow', lo=-360.0, hi=360.0)
    swell_spreading_n: Optional[float] = _spreading_field(
        10.0, 'swell spreading cos^n: n, or null for long-crested (MODEL.md §12.2)')
    swell_spectrum: str = choice('jonswap', ('ittc', 'jonswap'), 'swell spectrum (ASSUMPTION: JONSWAP)')
    swell_gamma: float = num(3.3, '-', 'swell JONSWAP peak enhancement', lo=1.0, hi=10.0)
    wind_direction_deg: Optional[float] = dataclasses.field(
        default=None, metadata={'kind': 'float_or_none', 'unit': 'deg', 'min': -360.0, 'max': 360.0,
                                'source': 'wind direction, from the bow (null: the wind sea\'s, MODEL.md §12.5)'})
    # The far-side davit's view of the same sea (MODEL.md §12.7): its frame is the mirror image
    # about the centreplane, so each spread component's offset from the mean changes sign
    # (the mean itself is mirrored in direction_deg by decision.lee.relative_directions).
    directions_mirrored: bool = flag(False, 'the spread components\' offsets from their mean direction '
                                     'mirrored: the same realisation seen from the other side\'s davit '
                                     '(MODEL.md §12.7; false: as drawn)')
    near_field: str = choice('incident', NEAR_FIELD_MODES,
                             'the wave at the craft: incident (undisturbed, v4) or bem (the hull\'s near '
                             'field from the BEM table near_field_file, MODEL.md §12.4)')
    near_field_file: str = text('rao/generic_fpso_near_field.tf', 'docs/rao.md §7.3')

    def __post_init__(self) -> None:
        if self.omega_max_rad_s <= self.omega_min_rad_s:
            raise ParameterError('waves: omega_max_rad_s must exceed omega_min_rad_s')

    @property
    def wind_from_deg(self) -> float:
        """The wind's direction, deg from the bow: its own, or the wind sea's (MODEL.md §12.5)."""
        return self.direction_deg if self.wind_direction_deg is None else self.wind_direction_deg


def load_wave_settings(path: Optional[Path | str] = None) -> WaveSettings:
    path = Path(path) if path is not None else config_dir() / 'waves.yaml'
    return from_mapping(WaveSettings, load_yaml(path), str(path))


def _uniform_step_s(t: np.ndarray) -> Optional[float]:
    """The step of ``t`` if it is a uniform grid (to 1 ns, or to the resolution of float64
    at the grid's magnitude, whichever is coarser), else None.

    At wall-clock times (~1.8e9 s) float64 resolves only ~0.24 µs, so a grid k·Δt never
    matches itself to 1 ns; without the second bound every live window search fell to the
    per-sample trigonometric path (4–5x slower, docs/benchmarks.md). Below ~4e6 s the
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


def _basis_tables(step_s: float, rows: int, omega_rad_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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


def cos_sin_deg(direction_deg: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """``cos`` and ``sin`` of directions in degrees, exact (0, ±1) at whole quadrants: a beam
    sea's sin(90°) is 1.0 and its cos(90°) 0.0 exactly, so its sums are v4's bit for bit."""
    d = np.mod(np.asarray(direction_deg, dtype=float), 360.0)
    rad = np.radians(d)
    c, s = np.cos(rad), np.sin(rad)
    for quadrant, (cq, sq) in zip((0.0, 90.0, 180.0, 270.0), ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))):
        at = d == quadrant
        c = np.where(at, cq, c)
        s = np.where(at, sq, s)
    return c, s


@dataclass(frozen=True)
class WaveField:
    """One realisation: components with frequency, wavenumber |k|, amplitude, phase and
    direction (deg from the bow, where the component comes from; None: all from 90°, the
    beam sea of v4 and of a wave prediction's long-crested fit)."""

    omega_rad_s: np.ndarray
    wavenumber_rad_m: np.ndarray
    amplitude_m: np.ndarray
    phase_rad: np.ndarray
    bin_width_rad_s: float
    direction_deg: Optional[np.ndarray] = None

    @property
    def complex_amplitude(self) -> np.ndarray:
        """``a_i exp(i ε_i)``: the elevation at y = 0 is ``Re Σ (.) exp(i ω_i t)``."""
        return self.amplitude_m * np.exp(1j * self.phase_rad)

    @property
    def is_beam(self) -> bool:
        """Every component from exactly 90° (a long-crested beam sea from the launch side)."""
        return self.direction_deg is None or bool(np.all(np.mod(self.direction_deg, 360.0) == 90.0))

    @property
    def y_projection(self) -> np.ndarray:
        """``sin θ_i``: the share of each component's propagation along -y (1 for a beam sea)."""
        if self.direction_deg is None:
            return np.ones_like(self.omega_rad_s)
        return cos_sin_deg(self.direction_deg)[1]

    @property
    def x_projection(self) -> np.ndarray:
        """``cos θ_i`` (0 for a beam sea)."""
        if self.direction_deg is None:
            return np.zeros_like(self.omega_rad_s)
        return cos_sin_deg(self.direction_deg)[0]

    @property
    def y_wavenumber_rad_m(self) -> np.ndarray:
        """``k_i sin θ_i``: the phase's rate along y (``k_i`` itself for a beam sea)."""
        return cast(np.ndarray, self.wavenumber_rad_m * self.y_projection)

    def kernel_wavenumbers(self, n: Optional[int] = None) -> np.ndarray:
        """The launch kernel's ``w_k`` (length 2n, zero-padded to ``n`` components): the
        y-wavenumbers ``k_i sin θ_i``, then the projections ``sin θ_i`` of the horizontal
        particle velocity on y (MODEL.md §12.4: zero for a head or following sea)."""
        size = self.omega_rad_s.size
        n = size if n is None else n
        out = np.zeros(2 * n)
        out[:size] = self.y_wavenumber_rad_m
        out[n:n + size] = self.y_projection
        return out

    @property
    def max_elevation_bound_m(self) -> float:
        """Height above which the dynamics need not evaluate the wave at the craft:
        min(Σ a_i, 3 Hs). Σ a_i is the hard bound; 3 Hs = 12 σ, which a sum of this many
        random-phase components exceeds with probability far below 1e-30 per sample."""
        hard = float(np.sum(self.amplitude_m))
        hs = 4.0 * math.sqrt(0.5 * float(np.sum(self.amplitude_m**2)))
        return min(hard, 3.0 * hs)

    def _spatial(self, y_m: float | np.ndarray, x_m: float | np.ndarray = 0.0) -> np.ndarray:
        y = np.asarray(y_m, dtype=float)
        ky = self.y_wavenumber_rad_m
        spatial = np.multiply.outer(y, ky) if y.ndim else ky * y
        if np.any(np.asarray(x_m) != 0.0):
            x = np.asarray(x_m, dtype=float)
            kx = self.wavenumber_rad_m * self.x_projection
            spatial = spatial + (np.multiply.outer(x, kx) if x.ndim else kx * x)
        return cast(np.ndarray, spatial)

    def surface(self, y_m: float | np.ndarray, t_s: np.ndarray) -> dict[str, np.ndarray]:
        """Elevation ``zeta_m``, its rate ``zeta_dot_m_s``, slope ``slope_rad`` (∂ζ/∂y, small)
        and the surface particle velocities ``v_y_m_s`` (the orbital velocity projected on
        y), ``v_z_m_s`` at (x = 0, y, t).

        ``y_m`` is a scalar or an array of the same length as ``t_s``.
        """
        c = self.complex_amplitude
        w, ky = self.omega_rad_s, self.y_wavenumber_rad_m
        columns = np.stack([c, 1j * w * c, 1j * ky * c, -(w * self.y_projection) * c], axis=1)
        sums = harmonic_sum(t_s, w, columns, self._spatial(y_m))
        return {'zeta_m': sums[:, 0], 'zeta_dot_m_s': sums[:, 1], 'slope_rad': sums[:, 2],
                'v_y_m_s': sums[:, 3], 'v_z_m_s': sums[:, 1]}

    def elevation(self, y_m: float | np.ndarray, t_s: np.ndarray, x_m: float | np.ndarray = 0.0) -> np.ndarray:
        """ζ at the horizontal point (x, y), m (x forward, y towards the launch side)."""
        return harmonic_sum(t_s, self.omega_rad_s, self.complex_amplitude, self._spatial(y_m, x_m))


@dataclass(frozen=True)
class WaveSystem:
    """One wave system of a sea (MODEL.md §12.2): spectrum, mean direction (deg from the bow,
    where the waves come from) and spreading exponent (None: long-crested). ``stream`` and
    ``direction_stream`` name its seeded random streams (settings.seeding)."""

    hs_m: float
    tp_s: float
    spectrum: str
    gamma: float
    direction_deg: float
    spreading_n: Optional[float]
    stream: str
    direction_stream: str
    mirrored: bool = False
    """The spread offsets from ``direction_deg`` taken with the opposite sign (the realisation's
    mirror image about the centreplane: the other side's davit, MODEL.md §12.7)."""

    @property
    def sea(self) -> SeaState:
        return SeaState(hs_m=self.hs_m, tp_s=self.tp_s, spectrum=self.spectrum, gamma=self.gamma)


def wind_projection(wind_from_deg: float, lee_wind_factor: float) -> Tuple[float, float]:
    """``(sign, factor)`` for the wind on the craft (MODEL.md §12.5): its velocity along y is
    ``sign · V`` with ``sign = -sin μ_w`` (towards the hull, -y, when it blows from the launch
    side), and its force is scaled by ``factor``: 1 from the launch side, ``lee_wind_factor``
    from the far side, where the hull shelters the craft and the wind pushes it off."""
    s = float(cos_sin_deg(np.array([wind_from_deg]))[1][0])
    return -s, (1.0 if s >= 0.0 else float(lee_wind_factor))


def sea_systems(sea: SeaState, settings: Optional[WaveSettings] = None) -> List[WaveSystem]:
    """The systems of the sea that is running: the sea state's wind sea (its draws from the
    seed's 'waves' stream, as in v4), then the swell when ``swell_hs_m`` > 0."""
    settings = settings or WaveSettings()
    systems = [WaveSystem(sea.hs_m, sea.tp_s, sea.spectrum, sea.gamma, settings.direction_deg,
                          settings.spreading_n, 'waves', 'wave_directions', settings.directions_mirrored)]
    if settings.swell_hs_m > 0.0:
        systems.append(WaveSystem(settings.swell_hs_m, settings.swell_tp_s, settings.swell_spectrum,
                                  settings.swell_gamma, settings.swell_direction_deg,
                                  settings.swell_spreading_n, 'swell', 'swell_directions',
                                  settings.directions_mirrored))
    return systems


def spreading_constant(n: float) -> float:
    """``C(n) = Γ(n/2 + 1) / (√π Γ(n/2 + 1/2))`` so that ∫ C cos^n θ dθ over ±90° is 1 (rad⁻¹)."""
    return math.exp(math.lgamma(0.5 * n + 1.0) - math.lgamma(0.5 * n + 0.5)) / math.sqrt(math.pi)


def spreading_density(theta_rad: np.ndarray, n: float) -> np.ndarray:
    """``D(θ) = C(n) cos^n θ`` for |θ| ≤ π/2, 0 outside (θ from the mean direction), rad⁻¹."""
    theta = np.asarray(theta_rad, dtype=float)
    inside = np.abs(theta) <= 0.5 * math.pi
    return np.where(inside, spreading_constant(n) * np.abs(np.cos(theta)) ** n, 0.0)


_SPREAD_GRID_POINTS = 4097


def spreading_quantile(q: np.ndarray, n: float) -> np.ndarray:
    """Inverse CDF of D: the offsets from the mean direction (rad) at quantiles ``q`` in [0, 1].

    The CDF is tabulated on a grid over the band holding the density (±π/2, or ±8/√n once
    cos^n is that narrow: cos^n(8/√n) ~ e^-32), trapezoid rule, normalised numerically."""
    half = min(0.5 * math.pi, 8.0 / math.sqrt(n))
    theta = np.linspace(-half, half, _SPREAD_GRID_POINTS)
    density = np.cos(theta) ** n
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(theta))])
    return cast(np.ndarray, np.interp(q, cdf / cdf[-1], theta))


def component_directions_deg(system: WaveSystem, rng: np.random.Generator, count: int) -> np.ndarray:
    """One direction per component (deg from the bow): the mean for a long-crested system, else
    the inverse CDF of D at stratified quantiles (one per stratum of width 1/N, uniformly inside
    it) given to the components in a random permutation. Draw order: permutation, offsets.
    A mirrored system takes each offset with the opposite sign (the same draws)."""
    if system.spreading_n is None:
        return np.full(count, float(system.direction_deg))
    order = rng.permutation(count)
    offsets = rng.uniform(0.0, 1.0, count)
    quantile = (order + offsets) / count
    spread_deg = np.degrees(spreading_quantile(quantile, system.spreading_n))
    return cast(np.ndarray, system.direction_deg - spread_deg if system.mirrored else system.direction_deg + spread_deg)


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


def _band(sea: SeaState, settings: WaveSettings, cumulative: Optional[np.ndarray] = None) -> tuple[float, float]:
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


def energetic_band_rad_s(sea: SeaState, settings: Optional[WaveSettings] = None,
                        tail_fraction: float = 1e-3) -> Tuple[float, float]:
    """The band of the sea running (every system's spectrum summed) outside which lies
    ``tail_fraction`` of its variance at each end, rad/s (a regular wave: its frequency)."""
    systems = [s for s in sea_systems(sea, settings or WaveSettings()) if s.hs_m > 0.0]
    if not systems:
        return math.nan, math.nan
    if any(s.sea.spectrum == 'regular' for s in systems):
        omegas = [s.sea.omega_peak_rad_s for s in systems]
        return min(omegas), max(omegas)
    cumulative = np.sum([_cumulative_m0(s.sea) for s in systems], axis=0)
    share = cumulative / cumulative[-1]
    return (float(np.interp(tail_fraction, share, _INTEGRATION_OMEGA)),
            float(np.interp(1.0 - tail_fraction, share, _INTEGRATION_OMEGA)))


def realise_waves(sea: SeaState, seed: int, settings: Optional[WaveSettings] = None) -> WaveField:
    """The seeded random-phase realisation of ``sea`` and the settings' swell (MODEL.md §12.2):
    each system's components (:func:`realise_system`), concatenated, wind sea first."""
    settings = settings or WaveSettings()
    streams = rng_streams(seed)
    parts = [realise_system(system, streams[system.stream], streams[system.direction_stream], settings)
             for system in sea_systems(sea, settings)]
    if len(parts) == 1:
        return parts[0]
    widths = {p.bin_width_rad_s for p in parts}
    joined = {name: np.concatenate([getattr(p, name) for p in parts])
              for name in ('omega_rad_s', 'wavenumber_rad_m', 'amplitude_m', 'phase_rad')}
    return WaveField(joined['omega_rad_s'], joined['wavenumber_rad_m'], joined['amplitude_m'], joined['phase_rad'],
                     bin_width_rad_s=widths.pop() if len(widths) == 1 else float('nan'),
                     direction_deg=np.concatenate([p.direction_deg for p in parts]))


def realise_system(system: WaveSystem, rng: np.random.Generator, direction_rng: np.random.Generator,
                   settings: WaveSettings) -> WaveField:
    """The seeded random-phase realisation of one system.

    Frequencies: one per bin of width Δω over the band, at a uniformly random position
    inside its bin (so the record does not repeat with period 2π/Δω). Phases uniform on
    [0, 2π). Draw order (fixed, documented): all bin offsets, then all phases, from the
    system's stream (the wind sea's is the seed's 'waves' stream, as in v4); directions
    from its own direction stream, so spreading changes no frequency, amplitude or phase.

    Amplitudes ``a_i = sqrt(2 E_i)`` with ``E_i = ∫_bin S dω`` the energy of the bin: to
    first order in Δω this is MODEL.md §2's ``sqrt(2 S(ω_i) Δω)``, but the realised
    variance ``Σ a_i²/2`` then equals the band's m0 exactly, whatever the random offsets.
    (With ``S(ω_i) Δω`` a narrow JONSWAP, γ = 7 at Tp = 20 s, missed Hs²/16 by up to 6 %.)
    """
    sea = system.sea
    if sea.spectrum == 'regular':
        omega = np.array([sea.omega_peak_rad_s])
        phase = rng.uniform(0.0, 2.0 * math.pi, 1)
        return WaveField(omega, omega**2 / GRAVITY_M_S2, np.array([0.5 * sea.hs_m]), phase, 0.0,
                         component_directions_deg(system, direction_rng, 1))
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
    return WaveField(omega, omega**2 / GRAVITY_M_S2, amplitude, phase, width,
                     component_directions_deg(system, direction_rng, n))
