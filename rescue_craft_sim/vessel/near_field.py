"""The wave the launch kernel evaluates at the craft (MODEL.md §12.2, §12.4).

The craft hangs beside the side shell at the davit station ``x_d`` (``fpso.davit_station_m``).
Its wave is either the undisturbed incident wave there (``waves.near_field: incident``, v4's
model; a beam sea's x-phase ``k x_d cos θ`` is exactly 0, so v4's numbers are unchanged), or
the hull's near field (``bem``): each component's incident phasor at the craft times the BEM's
local transfer function L(ω, θ, d) of the total elevation (and V of the water velocity along
y), linear in the distance d from the side shell between the tabulated points
(vessel/rao.NearFieldTable: 1, 3, 6, 12 m), held below the first, and tending linearly to the
incident wave (L = 1, V = −ω sin θ) over :data:`NEAR_FIELD_BLEND_M` beyond the last (an
ASSUMPTION: MODEL.md §12.4 says only that it tends to the incident wave).

The distance is the craft's y from the CoG less the table's half beam: the still position of
the shell, not the swaying one (the FPSO's sway at the station is a few metres at most in
the seas where a launch is judged; docs/directional_seas.md).
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any, List, Optional

import numpy as np

from rescue_craft_sim.sea.waves import WaveField, cos_sin_deg
from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.vessel.rao import NearFieldTable, load_near_field_table

NEAR_FIELD_BREAKS = 5
"""Breakpoints of the piecewise-linear profile in y the kernel takes: the table's 4 distances and
the end of the blend (craft/dynamics/equations.near_field_sums)."""
NEAR_FIELD_BLEND_M = 12.0
"""Beyond the last tabulated distance the near field goes linearly to the incident wave over this, m."""


@dataclass(frozen=True)
class CraftWave:
    """The launch kernel's wave arrays for one realisation (``w_omega``, ``w_k``, ``w_amp``,
    ``w_phase``; equations.wave_at) and the height above which it is never evaluated.

    ``k_table``: [k_y, sin θ] (N each) for the incident wave; with the near field then the
    breakpoints in y, per segment the local transfer functions (equations.near_field_sums), and
    per component the gain max|L| and max|L'|/max|L| the wave gate's bounds take."""

    omega_rad_s: np.ndarray
    k_table: np.ndarray
    amplitude_m: np.ndarray
    phase_rad: np.ndarray
    elevation_bound_m: float


@functools.lru_cache(maxsize=4)
def _near_field_table(path: str, mtime_ns: int) -> NearFieldTable:
    return load_near_field_table(path)


def near_field_table(path: Path | str) -> NearFieldTable:
    """The near-field table at ``path``, read once per file version."""
    path = Path(path)
    try:
        mtime = path.stat().st_mtime_ns
    except OSError as error:
        raise ParameterError(f'waves.near_field_file: cannot read {path}: {error.strerror}') from None
    return _near_field_table(str(path), mtime)


def _directions_deg(waves: WaveField) -> np.ndarray:
    return waves.direction_deg if waves.direction_deg is not None else np.full(waves.omega_rad_s.size, 90.0)


def craft_wave(waves: WaveField, station_x_m: float, near_field: Optional[NearFieldTable] = None,
               half_beam_m: Optional[float] = None, n: Optional[int] = None) -> CraftWave:
    """The kernel's arrays for ``waves`` at the station ``station_x_m``, zero-padded to ``n``
    components; the hull's near field from ``near_field`` if given (its station and half beam
    must be the FPSO's: ``half_beam_m``)."""
    size = waves.omega_rad_s.size
    n = size if n is None else n
    cos_t, sin_t = (cos_sin_deg(waves.direction_deg) if waves.direction_deg is not None
                    else (np.zeros(size), np.ones(size)))
    k = waves.wavenumber_rad_m

    def pad(values: np.ndarray) -> np.ndarray:
        out = np.zeros(n, dtype=values.dtype)
        out[:size] = values
        return out
    omega, amp = pad(waves.omega_rad_s), pad(waves.amplitude_m)
    # the incident wave at the station: a beam sea's k x_d cos θ is -0.0 or 0.0, so ε is unchanged
    phase = pad(waves.phase_rad + k * station_x_m * cos_t)
    head = np.concatenate([pad(k * sin_t), pad(sin_t)])
    if near_field is None:
        return CraftWave(omega, head, amp, phase, waves.max_elevation_bound_m)
    if abs(near_field.station_x_m - station_x_m) > 1e-6:
        raise ParameterError(f'waves.near_field: the table {near_field.source} is for the station x = '
                             f'{near_field.station_x_m:g} m, the davit stands at fpso.davit_station_m = '
                             f'{station_x_m:g} m')
    if half_beam_m is not None and abs(near_field.half_beam_m - half_beam_m) > 1e-6:
        raise ParameterError(f'waves.near_field: the table {near_field.source} is for a half beam of '
                             f'{near_field.half_beam_m:g} m, fpso.beam_m gives {half_beam_m:g} m')
    if near_field.distances_m.size != NEAR_FIELD_BREAKS - 1:
        raise ParameterError(f'waves.near_field: the table {near_field.source} has '
                             f'{near_field.distances_m.size} distances; the kernel takes {NEAR_FIELD_BREAKS - 1}')
    mu = _directions_deg(waves)
    distances = list(near_field.distances_m)
    elevation, velocity = near_field.transfer_local_tabulated(waves.omega_rad_s, mu, 'launch')
    local = list(zip(elevation, velocity))
    local.append((np.ones(size, dtype=complex), (-waves.omega_rad_s * sin_t).astype(complex)))
    breaks = near_field.half_beam_m + np.array(distances + [distances[-1] + NEAR_FIELD_BLEND_M])
    segments: List[Any] = []
    for j in range(NEAR_FIELD_BREAKS + 1):
        if j == 0 or j == NEAR_FIELD_BREAKS:
            e, v = local[0] if j == 0 else local[-1]
            de = dv = np.zeros(size, dtype=complex)
        else:
            (e, v), (e1, v1) = local[j - 1], local[j]
            width = breaks[j] - breaks[j - 1]
            de, dv = (e1 - e) / width, (v1 - v) / width
        segments.extend(pad(part) for c in (e, de, v, dv) for part in (c.real, c.imag))
    # the wave gate's bounds (equations.wave_bound_sums): |L| <= gain, |L'| <= gain * lipschitz
    gain = np.max(np.abs(np.stack([e for e, _ in local])), axis=0)
    slopes = np.stack([np.abs(segments[8 * j + 2] + 1j * segments[8 * j + 3])[:size]
                       for j in range(NEAR_FIELD_BREAKS + 1)])
    lipschitz = np.max(slopes, axis=0) / gain
    hard = float(np.sum(waves.amplitude_m * gain))
    sigma = float(np.sqrt(0.5 * np.sum((waves.amplitude_m * gain) ** 2)))
    table = np.concatenate([head, breaks] + segments + [pad(gain), pad(lipschitz)])
    return CraftWave(omega, table, amp, phase, min(hard, 12.0 * sigma))
