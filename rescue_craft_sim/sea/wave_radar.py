"""Simulated X-band wave radar (MODEL.md §11, §12.6): upwind sea-surface scans from a WaveField.

The radar looks up the incoming-wave line (+y, the waves travel towards -y and the FPSO)
and returns, every ``scan_period_s``, the elevation ``ζ(r, t_k)`` at the ranges
``r_min_m, r_min_m + spacing_m, ... <= range_m`` (ranges measured from the FPSO CoG, so a
range is the inertial ``y``). Scans are stamped in model time at ``t_k = k · scan_period_s``
(k an integer), so one realisation gives the same scans whoever asks and when. A scan is
taken instantaneously (a real antenna sweeps the line in a fraction of its 2-3 s
revolution: neglected). Additive white noise of ``noise_fraction`` times the sea's
elevation std is drawn from a stream of its own, seeded by (scenario seed, scan index), so
a scan does not depend on which scans were taken before it.

Two scans (``scan`` setting): the v4 **line** (above) and, from v5, the **polar** scan of
MODEL.md §12.6: the same ranges on every azimuth of a sector (default ±60° about the
dominant system's mean direction, every 2°; ``sector_half_width_deg: 180`` the full circle),
azimuths measured like wave directions (deg from the bow, positive towards the launch side),
so the cell (r, α) lies at ``(x, y) = r (cos α, sin α)`` and a component from ``θ_i`` has
there the phase ``ω_i t + k_i r cos(α − θ_i) + ε_i``. ``auto`` (the default) takes the line
for a long-crested sea from one direction (so every v4 case scans, fits and replays as
before) and the polar scan otherwise. The line gives every component the phase ``k_i r`` (v4
exactly): right along a long-crested sea's own direction, not a physical line in a
short-crested sea (``scan: line`` forced there sees each component along its own direction;
the long-crested fit of such a sea uses the polar scan's central ray instead).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Iterator, List, NamedTuple, Optional, Sequence

import numpy as np

from rescue_craft_sim.settings.config_io import choice, load_settings, ParameterError, num
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveField, WaveSettings, cos_sin_deg, sea_systems

RADAR_STREAM_KEY = 0x7261646172  # 'radar': its own SeedSequence spawn key (seeding.STREAMS use 0..n)
POLAR_STREAM_KEY = 0x706F6C6172  # 'polar': the polar scans' noise, apart from the line's
SCAN_MODES = ('auto', 'line', 'polar')
SPATIAL_TABLE_ENTRIES = 6_000_000
"""Cells x components of the polar scan's spatial table kept between scans (96 MB complex): the
default sector (61 x 174 cells) with a swell (512 components) fits; the full circle is
tabulated again for each scan."""


@dataclass(frozen=True)
class RadarSettings:
    """Wave radar geometry and noise (config/wave_radar.yaml)."""

    scan_period_s: float = num(2.5, 's', 'MODEL.md §11', lo=0.0, lo_exclusive=True)
    range_m: float = num(1500.0, 'm', 'MODEL.md §11', lo=0.0, lo_exclusive=True, hi=20000.0)
    r_min_m: float = num(200.0, 'm', 'MODEL.md §11 (hull shadow)', lo=0.0)
    spacing_m: float = num(7.5, 'm', 'MODEL.md §11', lo=0.0, lo_exclusive=True)
    noise_fraction: float = num(0.10, '-', 'MODEL.md §11', lo=0.0, hi=10.0)
    scan: str = choice('auto', SCAN_MODES, 'MODEL.md §12.6: line (v4), polar, or auto (the line for a '
                       'long-crested sea from one direction, else polar)')
    sector_half_width_deg: float = num(60.0, 'deg', 'MODEL.md §12.6: polar sector ±this about its centre '
                                       '(180: the full circle)', lo=1.0, hi=180.0)
    azimuth_step_deg: float = num(2.0, 'deg', 'MODEL.md §12.6', lo=0.1, hi=30.0)
    sector_centre_deg: Optional[float] = dataclasses.field(
        default=None, metadata={'kind': 'float_or_none', 'unit': 'deg', 'min': -360.0, 'max': 360.0,
                                'source': 'polar sector centre, deg from the bow (null: the mean direction '
                                          'of the dominant wave system, MODEL.md §12.6)'})

    def __post_init__(self) -> None:
        if self.range_m <= self.r_min_m + self.spacing_m:
            raise ParameterError('wave_radar: range_m must exceed r_min_m + spacing_m')

    @property
    def ranges_m(self) -> np.ndarray:
        """The range cells, m (r_min, r_min + spacing, ... up to range_m)."""
        n = int(math.floor((self.range_m - self.r_min_m) / self.spacing_m + 1e-9)) + 1
        return self.r_min_m + self.spacing_m * np.arange(n)

    def azimuths_deg(self, centre_deg: float) -> np.ndarray:
        """The polar scan's azimuths, deg from the bow: ``centre ± sector_half_width`` every
        ``azimuth_step_deg`` (the full circle once, without the repeated end, at 180)."""
        half, step = self.sector_half_width_deg, self.azimuth_step_deg
        n = int(math.floor(half / step + 1e-9))
        offsets = step * np.arange(-n, n + 1)
        if half >= 180.0 - 1e-9:   # the full circle: -180 and +180 are one azimuth
            offsets = offsets[offsets < 180.0 - 1e-9]
        return centre_deg + offsets

    @property
    def nyquist_wavenumber_rad_m(self) -> float:
        """Shortest resolvable wave: k = π / spacing."""
        return math.pi / self.spacing_m

    @property
    def nyquist_omega_rad_s(self) -> float:
        """Deep-water frequency of the Nyquist wavenumber, ω = sqrt(g k)."""
        return math.sqrt(GRAVITY_M_S2 * self.nyquist_wavenumber_rad_m)


def load_radar_settings(path: Optional[Path | str] = None,
                        overrides: Optional[dict[str, Any]] = None) -> RadarSettings:
    return load_settings(RadarSettings, 'wave_radar.yaml', path, overrides)


@dataclass(frozen=True)
class RadarScan:
    """One scan: model-time stamp, ranges (m, = inertial y) and elevations (m).

    ``elevation_m`` may hold NaN (a cell without return); consumers must check.
    """

    stamp_s: float
    range_m: np.ndarray
    elevation_m: np.ndarray

    @property
    def valid(self) -> bool:
        """True when every cell is finite (a scan with NaN is not used by the fit)."""
        return bool(self.elevation_m.size) and bool(np.all(np.isfinite(self.elevation_m)))


@dataclass(frozen=True)
class PolarScan:
    """One polar scan (MODEL.md §12.6): stamp, ranges (m, from the CoG), azimuths (deg from the
    bow, positive towards the launch side) and elevations (m), ``elevation_m[i, j]`` at azimuth
    i and range j. ``centre_deg``: the sector's centre. May hold NaN (no return)."""

    stamp_s: float
    range_m: np.ndarray
    azimuth_deg: np.ndarray
    elevation_m: np.ndarray
    centre_deg: float

    @property
    def valid(self) -> bool:
        """True when every cell is finite (a scan with NaN is not used by the fit)."""
        return bool(self.elevation_m.size) and bool(np.all(np.isfinite(self.elevation_m)))

    def line(self, azimuth_deg: Optional[float] = None) -> RadarScan:
        """The ray nearest ``azimuth_deg`` (default the centre) as a line scan."""
        target = self.centre_deg if azimuth_deg is None else azimuth_deg
        i = int(np.argmin(np.abs(np.mod(self.azimuth_deg - target + 180.0, 360.0) - 180.0)))
        return RadarScan(self.stamp_s, self.range_m.copy(), self.elevation_m[i].copy())


class SeaDirection(NamedTuple):
    """What the radar is told of one wave system (a forecast or the crew): its name, Hs (m), mean
    direction (deg from the bow, where it comes from) and spreading n (None: long-crested)."""

    name: str
    hs_m: float
    direction_deg: float
    spreading_n: Optional[float]


def system_directions(sea: SeaState, waves: Optional[WaveSettings] = None) -> List[SeaDirection]:
    """The directions of each wave system of the sea running (wind sea first, then the swell)."""
    return [SeaDirection('wind sea' if s.stream == 'waves' else s.stream, s.hs_m, float(s.direction_deg),
                         s.spreading_n) for s in sea_systems(sea, waves or WaveSettings())]


def dominant_direction_deg(systems: Sequence[SeaDirection]) -> float:
    """The mean direction of the system with the largest Hs (the first of equals): the polar
    sector's default centre (MODEL.md §12.6)."""
    return float(max(systems, key=lambda s: s.hs_m).direction_deg)


def sector_centre_deg(settings: RadarSettings, systems: Sequence[SeaDirection]) -> float:
    """The polar sector's centre: the setting, or the dominant system's mean direction."""
    return dominant_direction_deg(systems) if settings.sector_centre_deg is None else settings.sector_centre_deg


def is_one_direction(systems: Sequence[SeaDirection]) -> bool:
    """Every system long-crested and from one direction: the v4 line sees all of it."""
    return all(s.spreading_n is None for s in systems) and \
        len({float(np.mod(s.direction_deg, 360.0)) for s in systems}) == 1


def uses_polar_scan(settings: RadarSettings, systems: Sequence[SeaDirection]) -> bool:
    """The ``scan`` setting resolved for the sea running (``auto``: polar unless one direction)."""
    if settings.scan == 'auto':
        return not is_one_direction(systems)
    return settings.scan == 'polar'


def elevation_std_m(field: WaveField) -> float:
    """Standard deviation of the elevation of ``field``: sqrt(Σ a_i² / 2)."""
    return math.sqrt(0.5 * float(np.sum(field.amplitude_m**2)))


class WaveRadar:
    """Scans of one wave realisation. ``noise_std_m`` defaults to ``noise_fraction`` times
    the realisation's elevation std (a calibrated radar's noise relative to the sea)."""

    def __init__(self, field: WaveField, settings: Optional[RadarSettings] = None, seed: int = 0,
                 noise_std_m: Optional[float] = None) -> None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f'seed must be a non-negative integer, got {seed!r}')
        self.field = field
        self.settings = settings or RadarSettings()
        self.seed = int(seed)
        self.noise_std_m = (self.settings.noise_fraction * elevation_std_m(field)
                            if noise_std_m is None else float(noise_std_m))
        self._ranges = self.settings.ranges_m
        # sector centre -> the polar scan's spatial factors (one sector held)
        self._tables: Dict[float, List[np.ndarray]] = {}

    def scan_index(self, t_s: float) -> int:
        """The index k of the last scan at or before ``t_s``."""
        return int(math.floor(t_s / self.settings.scan_period_s + 1e-9))

    def scan(self, k: int) -> RadarScan:
        """Scan number ``k`` (stamp ``k · scan_period_s``), noise drawn from (seed, k)."""
        stamp = k * self.settings.scan_period_s
        # the elevation at every range cell at one instant: ζ(r, t) = Re Σ c_i e^{i(ω_i t + k_i r)}
        phase = self.field.omega_rad_s * stamp + self.field.phase_rad
        clean = np.cos(phase[None, :] + np.multiply.outer(self._ranges, self.field.wavenumber_rad_m)) \
            @ self.field.amplitude_m
        if self.noise_std_m > 0.0:
            rng = np.random.Generator(np.random.PCG64(
                np.random.SeedSequence(self.seed, spawn_key=(RADAR_STREAM_KEY, int(k) & 0xFFFFFFFF))))
            clean = clean + rng.normal(0.0, self.noise_std_m, clean.size)
        return RadarScan(float(stamp), self._ranges.copy(), clean)

    def polar_scan(self, k: int, centre_deg: float) -> PolarScan:
        """Polar scan number ``k`` about ``centre_deg`` (module doc), noise drawn from (seed, k)."""
        stamp = k * self.settings.scan_period_s
        azimuths = self.settings.azimuths_deg(centre_deg)
        # ζ(r, α, t) = Re Σ_i [a_i e^{i(ω_i t + ε_i)}] e^{i k_i r cos(α - θ_i)}: the spatial factor is the
        # same for every scan, so it is tabulated once per sector (when it fits in SPATIAL_TABLE_ENTRIES)
        temporal = self.field.amplitude_m * np.exp(1j * (self.field.omega_rad_s * stamp + self.field.phase_rad))
        rows = [table @ temporal for table in self._spatial_tables(float(centre_deg), azimuths)]
        clean = np.concatenate(rows).real.reshape(azimuths.size, self._ranges.size)
        if self.noise_std_m > 0.0:
            rng = np.random.Generator(np.random.PCG64(
                np.random.SeedSequence(self.seed, spawn_key=(POLAR_STREAM_KEY, int(k) & 0xFFFFFFFF))))
            clean = clean + rng.normal(0.0, self.noise_std_m, clean.shape)
        return PolarScan(float(stamp), self._ranges.copy(), azimuths, clean, float(centre_deg))

    def _spatial_tables(self, centre_deg: float, azimuths: np.ndarray) -> Iterator[np.ndarray]:
        """``e^{i k_i r cos(α - θ_i)}`` for the cells (azimuth-major), a few azimuths at a time."""
        cached = self._tables.get(centre_deg)
        if cached is not None:
            yield from cached
            return
        directions = self.field.direction_deg if self.field.direction_deg is not None else \
            np.full(self.field.omega_rad_s.size, 90.0)
        ca, sa = cos_sin_deg(azimuths)
        ct, st = cos_sin_deg(directions)
        wavenumber = (np.multiply.outer(ca, ct) + np.multiply.outer(sa, st)) * self.field.wavenumber_rad_m
        per_block = max(1, 65536 // max(self._ranges.size, 1))
        tables = [np.exp(1j * (self._ranges[None, :, None] * wavenumber[a:a + per_block, None, :])
                         ).reshape(-1, wavenumber.shape[1]) for a in range(0, azimuths.size, per_block)]
        if azimuths.size * self._ranges.size * wavenumber.shape[1] <= SPATIAL_TABLE_ENTRIES:
            self._tables = {centre_deg: tables}
        yield from tables

    def polar_history(self, now_s: float, duration_s: float, centre_deg: float) -> List[PolarScan]:
        """The polar scans of the last ``duration_s`` seconds up to ``now_s`` (inclusive)."""
        first = int(math.ceil((now_s - duration_s) / self.settings.scan_period_s - 1e-9))
        return [self.polar_scan(k, centre_deg) for k in range(first, self.scan_index(now_s) + 1)]

    def scans_between(self, t_from_s: float, t_to_s: float) -> Iterator[RadarScan]:
        """Every scan stamped in [t_from_s, t_to_s], oldest first."""
        first = int(math.ceil(t_from_s / self.settings.scan_period_s - 1e-9))
        for k in range(first, self.scan_index(t_to_s) + 1):
            yield self.scan(k)

    def history(self, now_s: float, duration_s: float) -> List[RadarScan]:
        """The scans of the last ``duration_s`` seconds up to ``now_s`` (inclusive)."""
        return list(self.scans_between(now_s - duration_s, now_s))
