"""Simulated X-band wave radar (MODEL.md §11): upwind sea-surface scans from a WaveField.

The radar looks up the incoming-wave line (+y, the waves travel towards -y and the FPSO)
and returns, every ``scan_period_s``, the elevation ``ζ(r, t_k)`` at the ranges
``r_min_m, r_min_m + spacing_m, ... <= range_m`` (ranges measured from the FPSO CoG, so a
range is the inertial ``y``). Scans are stamped in model time at ``t_k = k · scan_period_s``
(k an integer), so one realisation gives the same scans whoever asks and when. A scan is
taken instantaneously (a real antenna sweeps the line in a fraction of its 2-3 s
revolution: neglected). Additive white noise of ``noise_fraction`` times the sea's
elevation std is drawn from a stream of its own, seeded by (scenario seed, scan index), so
a scan does not depend on which scans were taken before it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, List, Optional

import numpy as np

from rescue_craft_sim.settings.config_io import load_settings, ParameterError, num
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveField

RADAR_STREAM_KEY = 0x7261646172  # 'radar': its own SeedSequence spawn key (seeding.STREAMS use 0..n)


@dataclass(frozen=True)
class RadarSettings:
    """Wave radar geometry and noise (config/wave_radar.yaml)."""

    scan_period_s: float = num(2.5, 's', 'MODEL.md §11', lo=0.0, lo_exclusive=True)
    range_m: float = num(1500.0, 'm', 'MODEL.md §11', lo=0.0, lo_exclusive=True, hi=20000.0)
    r_min_m: float = num(200.0, 'm', 'MODEL.md §11 (hull shadow)', lo=0.0)
    spacing_m: float = num(7.5, 'm', 'MODEL.md §11', lo=0.0, lo_exclusive=True)
    noise_fraction: float = num(0.10, '-', 'MODEL.md §11', lo=0.0, hi=10.0)

    def __post_init__(self) -> None:
        if self.range_m <= self.r_min_m + self.spacing_m:
            raise ParameterError('wave_radar: range_m must exceed r_min_m + spacing_m')

    @property
    def ranges_m(self) -> np.ndarray:
        """The range cells, m (r_min, r_min + spacing, ... up to range_m)."""
        n = int(math.floor((self.range_m - self.r_min_m) / self.spacing_m + 1e-9)) + 1
        return self.r_min_m + self.spacing_m * np.arange(n)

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

    def scans_between(self, t_from_s: float, t_to_s: float) -> Iterator[RadarScan]:
        """Every scan stamped in [t_from_s, t_to_s], oldest first."""
        first = int(math.ceil(t_from_s / self.settings.scan_period_s - 1e-9))
        for k in range(first, self.scan_index(t_to_s) + 1):
            yield self.scan(k)

    def history(self, now_s: float, duration_s: float) -> List[RadarScan]:
        """The scans of the last ``duration_s`` seconds up to ``now_s`` (inclusive)."""
        return list(self.scans_between(now_s - duration_s, now_s))
