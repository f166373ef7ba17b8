"""Deterministic wave prediction from radar scans (MODEL.md §11).

Fit: the scans of the last ``history_s`` seconds over ``[r_min, R]`` are fitted by
regularised (Tikhonov) least squares with linear deep-water components travelling towards
-y, on a fixed frequency grid over the band of MODEL.md §2 capped at the radar grid's
Nyquist (``k <= π / spacing``, so short waves cannot alias into long ones)::

    ζ(y, t) = Σ_j A_j cos(ω_j (t - t_fit) + k_j y) - B_j sin(ω_j (t - t_fit) + k_j y),  k_j = ω_j²/g

The fitted components are returned as a :class:`~rescue_craft_sim.sea.waves.WaveField` with
phases referred to absolute model time t = 0, exactly like a realisation: it can drive
:class:`~rescue_craft_sim.vessel.fpso_motion.FpsoResponse` (the FPSO motion predicted through
the RAOs) and the wave at the craft in :func:`~rescue_craft_sim.craft.simulation.simulate_ensemble`.

Predictable zone: information travels at the group velocity ``c_g = g / (2ω)``. A component
seen at ranges ``[r_min, R]`` over ``[t_fit - Δ, t_fit]`` is known at the FPSO (y = 0) for
``2 r_min ω / g - Δ <= τ <= 2 R ω / g`` (τ = t - t_fit). For a predicted quantity the zone is
``r_min / c_g,min - Δ <= τ <= R / c_g,max`` with ``c_g`` taken at the edges of the band
holding the central ``zone_variance_fraction`` (90 %) of *that quantity's* variance,
computed from the fitted components weighted by the quantity's transfer function:

- ``wave``: the elevation at the FPSO CoG (transfer 1; the craft, ~31 m outboard, has the
  same band);
- ``roll``, ``heave``, ``sway``: the FPSO RAOs;
- ``nock``: the davit nock's displacement linearised in roll, horizontal
  ``H_sway - b_z H_roll`` and vertical ``H_heave + b_y H_roll``, variances summed.

Outside the zone a prediction says so (``inside`` False) and falls back to statistics: the
predicted value is the mean (0) and its uncertainty the quantity's standard deviation
(estimated as the RMS of the prediction over its zone; the window search draws random
phases from the sea-state spectrum instead).
"""
from __future__ import annotations

import math
import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Optional, Protocol, Sequence, Tuple, TypedDict, cast

import numpy as np

from rescue_craft_sim.settings.config_io import choice, integer, load_settings, ParameterError, num
from rescue_craft_sim.settings.freshness import future_stamp_problem
from rescue_craft_sim.vessel.fpso_motion import AnyRao, FpsoGeometry, FpsoResponse, body_point_kinematics
from rescue_craft_sim.vessel.rao import RaoTable
from rescue_craft_sim.sea.wave_radar import PolarScan, RadarScan, RadarSettings
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveField, WaveSettings

QUANTITIES = ('wave', 'sway', 'heave', 'roll', 'nock')
FITS = ('directional', 'long-crested')
MAX_FIT_POINTS = 50_000
"""Bound on the points (cells over the scans) one fit uses: its design matrix holds points x 2
x components (~230) float64, 180 MB at the bound; the shipped radar's 120 s hold 8 526. A
planner holds at most twice as many (older scans are let go)."""


@dataclass(frozen=True)
class PredictionSettings:
    """Fit settings (config/wave_prediction.yaml)."""

    history_s: float = num(120.0, 's', 'MODEL.md §11 (Δ >= r_min / c_g,min)', lo=0.0)
    omega_step_rad_s: float = num(0.01, 'rad/s', 'assumption', lo=1e-4, hi=0.5)
    regularisation: float = num(1e-3, '-', 'assumption: λ / mean diag(AᵀA)', lo=0.0, hi=1.0)
    zone_variance_fraction: float = num(0.90, '-', 'MODEL.md §11', lo=0.5, hi=0.999)
    # the directional fit of polar scans (MODEL.md §12.6; directional_fit.py)
    fit: str = choice('directional', FITS, 'MODEL.md §12.6: of polar scans, the (frequency x direction) '
                      'fit, or v4\'s long-crested fit of the ray along the sector\'s centre')
    direction_step_deg: float = num(10.0, 'deg', 'MODEL.md §12.6 (directions every ~10 deg across the '
                                    'spreading)', lo=1.0, hi=90.0)
    directional_omega_step_rad_s: float = num(0.025, 'rad/s', 'assumption: the budget of MODEL.md §11 '
                                              '(docs/launch_windows.md §9)', lo=1e-3, hi=0.5)
    prior: str = choice('spectrum', ('spectrum', 'none'), 'the directional fit\'s regulariser: the forecast sea '
                        'state\'s spectrum and spreading as each unknown\'s prior variance, or a plain ridge '
                        '(docs/launch_windows.md §9)')
    directional_regularisation: float = num(0.1, '-', 'assumption: λ / mean diag(AᵀA) of the directional '
                                            'fit (docs/launch_windows.md §9)', lo=0.0, hi=1.0)
    fit_points: int = integer(6000, 'assumption: polar cells drawn per fit, the budget of MODEL.md §11 '
                              '(docs/launch_windows.md §9)', lo=100, hi=MAX_FIT_POINTS)


def load_prediction_settings(path: Optional[Path | str] = None,
                             overrides: Optional[Dict[str, Any]] = None) -> PredictionSettings:
    return load_settings(PredictionSettings, 'wave_prediction.yaml', path, overrides)


@dataclass(frozen=True)
class PredictableZone:
    """Where a prediction of ``quantity`` is trusted: ``start_s <= τ <= end_s`` (τ from the
    fit time). ``omega_low/high_rad_s``: the band holding the central variance share."""

    quantity: str
    omega_low_rad_s: float
    omega_high_rad_s: float
    start_s: float
    end_s: float

    def contains(self, tau_s: Any) -> np.ndarray:
        tau = np.asarray(tau_s, dtype=float)
        return (tau >= self.start_s - 1e-9) & (tau <= self.end_s + 1e-9)


class ZonePrediction(TypedDict):
    """What :meth:`WaveForecast.predict` returns."""

    value: np.ndarray
    inside: np.ndarray
    std: np.ndarray
    zone: PredictableZone


def shifted_field(waves: WaveField, shift_s: float) -> WaveField:
    """The field seen ``shift_s`` later: evaluated at t it gives ``waves`` at t + shift_s."""
    return WaveField(waves.omega_rad_s, waves.wavenumber_rad_m, waves.amplitude_m,
                     np.mod(waves.phase_rad + waves.omega_rad_s * shift_s, 2.0 * math.pi),
                     waves.bin_width_rad_s, waves.direction_deg)


def combine_fields(parts: Sequence[WaveField]) -> WaveField:
    """One field holding every component of ``parts`` (bin width of the first; directions kept,
    a part without them is from 90°)."""
    parts = [p for p in parts if p.omega_rad_s.size]
    if not parts:
        return WaveField(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0), 0.0)
    directions = None if all(p.direction_deg is None for p in parts) else np.concatenate(
        [np.full(p.omega_rad_s.size, 90.0) if p.direction_deg is None else p.direction_deg for p in parts])
    return WaveField(np.concatenate([p.omega_rad_s for p in parts]),
                     np.concatenate([p.wavenumber_rad_m for p in parts]),
                     np.concatenate([p.amplitude_m for p in parts]),
                     np.concatenate([p.phase_rad for p in parts]),
                     parts[0].bin_width_rad_s, directions)


def select_components(waves: WaveField, mask: np.ndarray) -> WaveField:
    return WaveField(waves.omega_rad_s[mask], waves.wavenumber_rad_m[mask], waves.amplitude_m[mask],
                     waves.phase_rad[mask], waves.bin_width_rad_s,
                     None if waves.direction_deg is None else waves.direction_deg[mask])


def quantity_transfer(quantity: str, omega_rad_s: np.ndarray, rao: Optional[AnyRao] = None,
                      geometry: Optional[FpsoGeometry] = None,
                      direction_deg: Optional[np.ndarray] = None) -> np.ndarray:
    """Squared magnitude of the transfer from the wave at the CoG to ``quantity`` (see module doc),
    per component of frequency ``omega_rad_s`` from ``direction_deg`` (None: 90°)."""
    omega = np.asarray(omega_rad_s, dtype=float)
    if quantity == 'wave':
        return np.ones_like(omega)
    if quantity not in QUANTITIES:
        raise ValueError(f'quantity must be one of {QUANTITIES}, got {quantity!r}')
    if rao is None:
        raise ValueError(f'the {quantity} zone needs the RAO table')
    if isinstance(rao, RaoTable):   # v4's beam table, read as v4 reads it
        h = rao.transfer(omega)
    else:   # the planar model's inputs at the davit station, per unit wave (vessel.fpso_motion)
        unit = WaveField(omega, omega**2 / GRAVITY_M_S2, np.ones_like(omega), np.zeros_like(omega), 0.0,
                         None if direction_deg is None else np.asarray(direction_deg, dtype=float))
        h = FpsoResponse(unit, rao, geometry).planar_coefficients
    if quantity in ('sway', 'heave', 'roll'):
        return cast(np.ndarray, np.abs(h[('sway', 'heave', 'roll').index(quantity)]) ** 2)
    b_y, b_z = (geometry or FpsoGeometry()).nock_body_m
    return cast(np.ndarray, np.abs(h[0] - b_z * h[2]) ** 2 + np.abs(h[1] + b_y * h[2]) ** 2)


def variance_band(omega_rad_s: np.ndarray, variance: np.ndarray, fraction: float) -> Tuple[float, float]:
    """Frequencies bounding the central ``fraction`` of ``variance`` (per component)."""
    order = np.argsort(omega_rad_s)
    w, v = omega_rad_s[order], np.clip(variance[order], 0.0, None)
    total = float(np.sum(v))
    if total <= 0.0:
        return math.nan, math.nan
    cumulative = np.cumsum(v) / total
    tail = 0.5 * (1.0 - fraction)
    low = w[int(np.searchsorted(cumulative, tail))]
    high = w[min(int(np.searchsorted(cumulative, 1.0 - tail)), w.size - 1)]
    return float(low), float(high)


class MemberError(Protocol):
    """A fit's own model of its error (the directional fit's, windows/directional_fit.py):
    ``member_field(fitted, sea, rng)`` is the fitted components corrected by the fit of the
    random ``sea`` as the radar would see it; the member is that plus ``sea`` itself."""

    def member_field(self, fitted: WaveField, sea: WaveField, rng: np.random.Generator) -> WaveField:
        ...


@dataclass(frozen=True)
class WaveForecast:
    """Fitted components and what they are good for.

    ``field``: fitted (or, for a perfect forecast, the true) components, phases at t = 0.
    ``fit_time_s``: the newest scan's stamp (τ = 0). ``r_min_m``, ``range_m``, ``history_s``:
    the space-time window the fit saw; ``perfect`` marks a forecast that knows everything
    (for tests and the oracle: no zone, no error). ``covariance_factor`` (2M, m): a factor
    L of the covariance of (A, B) so that ``L z`` (z standard normal) samples the fit error.

    A directional fit of polar scans (MODEL.md §12.6, windows/directional_fit.py) also has
    ``direction_bins_deg`` (its direction grid; each component's direction is one of them),
    ``sector_deg`` (the scanned sector's centre and half width, deg) and ``unpredictable``
    (one reason per wave system whose directions lie outside the sector: the window search
    takes that system from statistics). ``fit`` names the fit: 'long-crested' or 'directional'.
    ``member_error``: the directional fit's model of its own error, drawn by the window's
    ensemble members in place of the covariance (:class:`MemberError`).
    """

    field: WaveField
    fit_time_s: float
    r_min_m: float
    range_m: float
    history_s: float
    zone_variance_fraction: float = 0.90
    perfect: bool = False
    covariance_factor: Optional[np.ndarray] = dataclasses.field(default=None, repr=False)
    residual_rms_m: float = 0.0
    n_scans: int = 0
    omega_band_rad_s: Tuple[float, float] = (0.0, math.inf)
    direction_bins_deg: Optional[np.ndarray] = dataclasses.field(default=None, repr=False)
    sector_deg: Optional[Tuple[float, float]] = None
    unpredictable: Tuple[str, ...] = ()
    fit: str = 'long-crested'
    direction_step_deg: float = 0.0
    member_error: Optional['MemberError'] = dataclasses.field(default=None, repr=False, compare=False)

    @classmethod
    def perfect_from(cls, waves: WaveField, fit_time_s: float) -> 'WaveForecast':
        """A forecast that is the truth (noise-free radar, every component resolved, forever)."""
        return cls(waves, float(fit_time_s), 0.0, math.inf, math.inf, perfect=True,
                   omega_band_rad_s=(0.0, math.inf))

    # -- zones --------------------------------------------------------------------------
    def component_zone(self, omega_rad_s: Any) -> Tuple[np.ndarray, np.ndarray]:
        """(start, end) τ of each component's own predictable interval at the FPSO."""
        omega = np.asarray(omega_rad_s, dtype=float)
        if self.perfect:
            return np.full(omega.shape, -math.inf), np.full(omega.shape, math.inf)
        return (2.0 * self.r_min_m * omega / GRAVITY_M_S2 - self.history_s,
                2.0 * self.range_m * omega / GRAVITY_M_S2)

    def zone(self, quantity: str = 'wave', rao: Optional[AnyRao] = None,
             geometry: Optional[FpsoGeometry] = None) -> PredictableZone:
        """The predictable zone of ``quantity`` (module doc)."""
        w = self.field.omega_rad_s
        if self.perfect:
            return PredictableZone(quantity, float(np.min(w)), float(np.max(w)), -math.inf, math.inf)
        variance = 0.5 * self.field.amplitude_m**2 * quantity_transfer(quantity, w, rao, geometry,
                                                                       self.field.direction_deg)
        if self.direction_bins_deg is not None:
            return self._directional_zone(quantity, variance)
        low, high = variance_band(w, variance, self.zone_variance_fraction)
        return self._band_zone(quantity, low, high)

    def _band_zone(self, quantity: str, low: float, high: float) -> PredictableZone:
        if not math.isfinite(low):
            return PredictableZone(quantity, low, high, math.inf, -math.inf)  # empty
        start = 2.0 * self.r_min_m * high / GRAVITY_M_S2 - self.history_s
        end = 2.0 * self.range_m * low / GRAVITY_M_S2
        return PredictableZone(quantity, low, high, start, end)

    def _directional_zone(self, quantity: str, variance: np.ndarray) -> PredictableZone:
        """MODEL.md §12.6: the intersection, over the direction bins holding the central share
        of the variance (largest bins first), of each bin's own zone (its band's, as in v4: a
        bin's waves crossed the sector along their own ray, seen over [r_min, R])."""
        assert self.direction_bins_deg is not None and self.field.direction_deg is not None
        bins = self.direction_bins_deg
        per_bin = np.array([float(np.sum(variance[self.field.direction_deg == b])) for b in bins])
        total = float(np.sum(per_bin))
        if total <= 0.0:
            return PredictableZone(quantity, math.nan, math.nan, math.inf, -math.inf)
        order = np.argsort(-per_bin, kind='stable')
        share = np.cumsum(per_bin[order]) / total
        chosen = order[:int(np.searchsorted(share, self.zone_variance_fraction - 1e-12)) + 1]
        zones = []
        for b in chosen:
            at = self.field.direction_deg == bins[b]
            zones.append(self._band_zone(quantity, *variance_band(self.field.omega_rad_s[at], variance[at],
                                                                  self.zone_variance_fraction)))
        return PredictableZone(quantity, min(z.omega_low_rad_s for z in zones),
                               max(z.omega_high_rad_s for z in zones),
                               max(z.start_s for z in zones), min(z.end_s for z in zones))

    def known_mask(self, tau_from_s: float, tau_to_s: float) -> np.ndarray:
        """Components whose own zone covers all of [tau_from_s, tau_to_s]."""
        start, end = self.component_zone(self.field.omega_rad_s)
        return cast(np.ndarray, (start <= tau_from_s + 1e-9) & (end >= tau_to_s - 1e-9))

    def known_band(self, tau_from_s: float, tau_to_s: float) -> Tuple[float, float]:
        """(ω_low, ω_high) of the components known over [tau_from_s, tau_to_s]; empty if low > high."""
        if self.perfect:
            return 0.0, math.inf
        low = max(self.omega_band_rad_s[0], GRAVITY_M_S2 * tau_to_s / (2.0 * self.range_m))
        high = self.omega_band_rad_s[1]
        if self.r_min_m > 0:
            high = min(high, GRAVITY_M_S2 * (tau_from_s + self.history_s) / (2.0 * self.r_min_m))
        return low, high

    # -- predictions --------------------------------------------------------------------
    def predict(self, quantity: str, t_s: np.ndarray, rao: Optional[AnyRao] = None,
                geometry: Optional[FpsoGeometry] = None, y_m: float = 0.0) -> ZonePrediction:
        """``value`` of ``quantity`` at absolute times ``t_s`` (elevation at ``y_m`` for 'wave';
        the nock's vertical displacement from rest for 'nock'), ``inside`` its zone, and the
        statistical ``std`` used outside (where ``value`` is the mean, 0)."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        zone = self.zone(quantity, rao, geometry)
        inside = zone.contains(t - self.fit_time_s)
        value = predicted_quantity(self.field, quantity, t, rao, geometry, y_m)
        std = self.statistical_std(quantity, rao, geometry, y_m)
        return {'value': np.where(inside, value, 0.0), 'inside': inside,
                'std': np.full(t.shape, std), 'zone': zone}

    def statistical_std(self, quantity: str, rao: Optional[AnyRao] = None,
                        geometry: Optional[FpsoGeometry] = None, y_m: float = 0.0) -> float:
        """The quantity's standard deviation for the fallback: the RMS of the prediction over
        its own zone (at most ±300 s). Not the variance of the fitted components: a wave
        that the fine frequency grid shares between neighbouring bins is right inside the
        observed window but its bins' powers sum to less than its own (coherent) power."""
        zone = self.zone(quantity, rao, geometry)
        low, high = max(zone.start_s, -300.0), min(zone.end_s, 300.0)
        if not high > low:
            return math.nan
        t = self.fit_time_s + np.arange(low, high, 0.5)
        return float(np.sqrt(np.mean(predicted_quantity(self.field, quantity, t, rao, geometry, y_m) ** 2)))

    # -- sampling the error -------------------------------------------------------------
    def perturbed(self, rng: np.random.Generator) -> WaveField:
        """The fitted field with one draw of its estimated error (the field itself if none)."""
        if self.covariance_factor is None:
            return self.field
        m = self.field.omega_rad_s.size
        delta = self.covariance_factor @ rng.standard_normal(self.covariance_factor.shape[1])
        # the error is estimated in the fit's frame (t - t_fit): rotate it to t = 0
        d_c = (delta[:m] + 1j * delta[m:]) * np.exp(-1j * self.field.omega_rad_s * self.fit_time_s)
        c = self.field.complex_amplitude + d_c
        return WaveField(self.field.omega_rad_s, self.field.wavenumber_rad_m, np.abs(c),
                         np.mod(np.angle(c), 2.0 * math.pi), self.field.bin_width_rad_s,
                         self.field.direction_deg)


def predicted_quantity(waves: WaveField, quantity: str, t_s: np.ndarray,
                       rao: Optional[AnyRao] = None, geometry: Optional[FpsoGeometry] = None,
                       y_m: float = 0.0) -> np.ndarray:
    """``quantity`` of the sea ``waves`` at ``t_s``: the elevation at ``y_m``, an FPSO DoF,
    or the nock's vertical displacement from its rest position (exact kinematics)."""
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    if quantity == 'wave':
        return waves.elevation(y_m, t)
    if rao is None:
        raise ValueError(f'predicting {quantity} needs the RAO table')
    motion = FpsoResponse(waves, rao, geometry).motion(t)
    if quantity in ('sway', 'heave', 'roll'):
        return cast(np.ndarray, motion.displacement[('sway', 'heave', 'roll').index(quantity)])
    if quantity == 'nock':
        geometry = geometry or FpsoGeometry()
        nock = body_point_kinematics(motion, geometry.nock_body_m, geometry.cog_z_m)
        return cast(np.ndarray, nock.position_m[1] - (geometry.cog_z_m + geometry.nock_body_m[1]))
    raise ValueError(f'quantity must be one of {QUANTITIES}, got {quantity!r}')


class RadarHistoryError(ValueError):
    """Too little radar history for a window search (a plain reason, not a numpy error)."""


# ----------------------------------------------------------------------------- scan intake

MIN_SCAN_CELLS = 16
"""ASSUMPTION: fewer range cells than this is a fault, not a wave radar (the shipped radar has
174, the node tests' short one 51); a search on a few cells would rest on nothing."""
MAX_SCAN_CELLS = 4096
"""Bound on the cells of one scan (64 KiB of points), over 20 times the shipped radar's 174:
a bigger scan is refused before any array is made, so that the scans held (and a search's
design matrix, rows x 2 x components) stay small."""
MAX_POLAR_SCAN_CELLS = 32768
"""Bound on the cells (azimuths x ranges) of one polar scan (MODEL.md §12.6; 768 KiB of points):
the shipped sector (61 x 174 = 10 614) three times over, the full circle at the shipped ranges
(180 x 174 = 31 320) too. Refused above it before any array is made, as a line scan above
:data:`MAX_SCAN_CELLS`: the directional fit draws ``fit_points`` cells whatever a scan holds,
but the planner holds its scans, and a huge one must not reach the search worker."""
MIN_POLAR_AZIMUTHS = 2
"""ASSUMPTION: a polar scan has at least two azimuths (one is a line scan: send it as one)."""
MAX_ELEVATION_M = 30.0
"""ASSUMPTION: a sea-surface elevation beyond ±30 m is no sea (the highest waves measured are
about 30 m crest to trough): a radar fault."""
SCAN_REJECTIONS = ('malformed', 'stamp', 'cells', 'ranges', 'bearings', 'non_finite', 'implausible',
                   'too_old', 'future_stamp', 'out_of_order')
"""Why a scan (or a motion sample) is refused, as counted: ``malformed`` by the message decoder,
the rest by :func:`scan_fault` (``future_stamp``, ``out_of_order``, ``non_finite`` for motion too;
``bearings``: a polar scan's azimuths)."""


@dataclass(frozen=True)
class ScanFault:
    cause: str       # one of SCAN_REJECTIONS
    reason: str      # one line


def scan_fault(scan: 'RadarScan | PolarScan', now_s: Optional[float] = None, max_age_s: float = math.inf,
               future_tolerance_s: float = math.inf, newest_s: Optional[float] = None) -> Optional[ScanFault]:
    """Why ``scan`` must not be used (None: it may). Shape and size first (cheap, before any
    work on the values): ``MIN_SCAN_CELLS`` .. ``MAX_SCAN_CELLS`` cells, one elevation per
    range; ranges finite, >= 0 (on the launch side), increasing and evenly spaced (the radar
    geometry is read from them); elevations finite (NaN is a cell without return: such a scan
    is not fitted) and within ±``MAX_ELEVATION_M``; then the stamp against the receiving clock
    ``now_s`` (None: no clock yet, not judged): at most ``max_age_s`` old and at most
    ``future_tolerance_s`` ahead (a far-future stamp is dropped, so it cannot hold the input
    fresh nor push the real scans out), and after ``newest_s``, the newest scan held.
    A :class:`~rescue_craft_sim.sea.wave_radar.PolarScan` is judged the same way, its size
    against ``MAX_POLAR_SCAN_CELLS`` and its azimuths too (:func:`_polar_shape_fault`)."""
    stamp = float(scan.stamp_s)
    if not math.isfinite(stamp):
        return ScanFault('stamp', f'wave radar scan: stamp {stamp!r} is not a finite time')
    ranges, elevation = scan.range_m, scan.elevation_m
    n = int(np.size(ranges))
    if n < MIN_SCAN_CELLS:
        return ScanFault('cells', f'wave radar scan: {n} cells: fewer than {MIN_SCAN_CELLS}')
    if n > MAX_SCAN_CELLS:
        return ScanFault('cells', f'wave radar scan: {n} cells: more than {MAX_SCAN_CELLS}')
    if isinstance(scan, PolarScan):
        shape_fault = _polar_shape_fault(scan)
        if shape_fault is not None:
            return shape_fault
    elif np.ndim(ranges) != 1 or np.shape(elevation) != np.shape(ranges):
        return ScanFault('cells', f'wave radar scan: {int(np.size(elevation))} elevations for {n} ranges')
    fault = _ranges_fault(ranges) or _elevation_fault(elevation)
    if fault is not None:
        return fault
    future = future_stamp_problem(stamp, now_s, future_tolerance_s)
    if future is not None:
        return ScanFault('future_stamp', f'wave radar scan: {future}')
    if now_s is not None:
        if now_s - stamp > max_age_s:
            return ScanFault('too_old', f'wave radar scan: {now_s - stamp:.1f} s old '
                                        f'(limit {max_age_s:g} s)')
    if newest_s is not None and stamp <= newest_s:
        return ScanFault('out_of_order', f'wave radar scan: stamp {stamp:.6f} s not after the newest '
                                         f'scan held ({newest_s:.6f} s)')
    return None


def _polar_shape_fault(scan: PolarScan) -> Optional[ScanFault]:
    """A polar scan's size and bearings: ``MIN_POLAR_AZIMUTHS`` azimuths or more, at most
    ``MAX_POLAR_SCAN_CELLS`` cells, one elevation per (azimuth, range); azimuths finite,
    increasing, evenly stepped, less than a full turn, with the sector's centre the middle one
    (the fit's direction bins and coverage are read from them)."""
    azimuths, n_r = scan.azimuth_deg, int(np.size(scan.range_m))
    n_az = int(np.size(azimuths))
    what = 'wave radar polar scan'
    if np.ndim(scan.range_m) != 1 or np.ndim(azimuths) != 1:
        return ScanFault('cells', f'{what}: ranges and azimuths must be 1-D')
    if n_az < MIN_POLAR_AZIMUTHS:
        return ScanFault('cells', f'{what}: {n_az} azimuths: fewer than {MIN_POLAR_AZIMUTHS}')
    if n_az * n_r > MAX_POLAR_SCAN_CELLS:
        return ScanFault('cells', f'{what}: {n_az} x {n_r} cells: more than {MAX_POLAR_SCAN_CELLS}')
    if np.shape(scan.elevation_m) != (n_az, n_r):
        return ScanFault('cells', f'{what}: elevations of shape {np.shape(scan.elevation_m)} for {n_az} azimuths '
                                  f'x {n_r} ranges')
    if not np.all(np.isfinite(azimuths)) or not math.isfinite(float(scan.centre_deg)):
        return ScanFault('bearings', f'{what}: non-finite azimuths or sector centre')
    steps = np.diff(azimuths)
    if not np.all(steps > 0.0):
        return ScanFault('bearings', f'{what}: azimuths not increasing')
    step = float(steps[0])
    if np.max(np.abs(steps - step)) > 1e-6 * step:
        return ScanFault('bearings', f'{what}: azimuths not evenly stepped (first step {step:g} deg)')
    if float(azimuths[-1] - azimuths[0]) + step > 360.0 + 1e-6:
        return ScanFault('bearings', f'{what}: azimuths {float(azimuths[0]):g} to {float(azimuths[-1]):g} deg '
                                     f'every {step:g} deg: more than a full turn')
    if abs(float(scan.centre_deg) - float(azimuths[n_az // 2])) > 1e-6:
        return ScanFault('bearings', f'{what}: sector centre {float(scan.centre_deg):g} deg is not the middle '
                                     f'azimuth {float(azimuths[n_az // 2]):g} deg')
    return None


def _ranges_fault(ranges: np.ndarray) -> Optional[ScanFault]:
    """Ranges finite, >= 0 (on the launch side), increasing and evenly spaced."""
    if not np.all(np.isfinite(ranges)):
        return ScanFault('ranges', f'wave radar scan: {int(np.count_nonzero(~np.isfinite(ranges)))} '
                                   'non-finite ranges')
    if ranges[0] < 0.0:
        return ScanFault('ranges', f'wave radar scan: negative range {float(ranges[0]):g} m '
                                   '(a scan of the other side?)')
    steps = np.diff(ranges)
    if not np.all(steps > 0.0):
        return ScanFault('ranges', 'wave radar scan: ranges not increasing')
    spacing = float(steps[0])
    if np.max(np.abs(steps - spacing)) > 1e-6 * spacing:
        return ScanFault('ranges', f'wave radar scan: ranges not evenly spaced (first step {spacing:g} m)')
    return None


def _elevation_fault(elevation: np.ndarray) -> Optional[ScanFault]:
    """Elevations finite (NaN: no return) and within ±``MAX_ELEVATION_M``."""
    finite = np.isfinite(elevation)
    if not np.all(finite):
        return ScanFault('non_finite', f'wave radar scan: {int(np.count_nonzero(~finite))} non-finite '
                                       'elevations (no return)')
    worst = float(np.max(np.abs(elevation)))
    if worst > MAX_ELEVATION_M:
        return ScanFault('implausible', f'wave radar scan: elevation {worst:g} m beyond '
                                        f'{MAX_ELEVATION_M:g} m')
    return None


def required_scans(scan_period_s: float, history_s: float) -> int:
    """Scans a full ``history_s`` holds at one every ``scan_period_s``: both ends included."""
    return int(math.floor(history_s / scan_period_s + 1e-9)) + 1


def check_radar_history(scans: Sequence[Any], scan_period_s: float, history_s: float) -> None:
    """Raise :class:`RadarHistoryError` unless the valid ``scans`` span the whole fit history,
    with at most :data:`MAX_FIT_POINTS` points (cells) in it. Polar scans (MODEL.md §12.6)
    count their ranges only: their fit draws ``fit_points`` cells whatever the scans hold.

    Why: with a shorter history the predictable zone starts after "now" (Δ < r_min / c_g,min,
    MODEL.md §11), and with a few scans no fitted component is known over a launch at all,
    so a search would have nothing to stand on. A missing (NaN) scan inside a full span is
    no reason to refuse: the fit only has fewer samples. More points would make the fit's
    design matrix (points x 2 x components, float64) grow without bound."""
    valid = [s for s in scans if s.valid]
    stamps = [s.stamp_s for s in valid]
    newest = max(stamps) if stamps else 0.0
    points = sum(int(s.range_m.size) for s in valid if s.stamp_s >= newest - history_s - 1e-9)
    if points > MAX_FIT_POINTS:   # first: a planner lets old scans go to stay bounded, so the span would mislead
        raise RadarHistoryError(f'too many radar points for a fit: {points} in the {history_s:g} s history '
                                f'(cells x scans), more than {MAX_FIT_POINTS}')
    need = required_scans(scan_period_s, history_s)
    span = (max(stamps) - min(stamps)) if stamps else 0.0
    if not stamps or span < history_s - 1e-6:
        raise RadarHistoryError(f'not enough radar scans: have {len(stamps)}, need {need} for a '
                                f'{history_s:g} s history (one every {scan_period_s:g} s)')


def fit_band_rad_s(radar: RadarSettings, waves: Optional[WaveSettings] = None) -> Tuple[float, float]:
    """The fitted band: MODEL.md §2's band capped at the radar's Nyquist frequency."""
    waves = waves or WaveSettings()
    high = min(waves.omega_max_rad_s, radar.nyquist_omega_rad_s)
    if high <= waves.omega_min_rad_s:
        raise ParameterError('wave prediction: the radar spacing leaves no band to fit')
    return waves.omega_min_rad_s, high


def fit_scans(scans: Sequence[RadarScan], radar: RadarSettings,
              settings: Optional[PredictionSettings] = None,
              waves: Optional[WaveSettings] = None, range_m: Optional[float] = None) -> WaveForecast:
    """Fit the valid scans of ``scans`` (the caller passes the last Δ s of them) over
    ``[r_min, range_m]`` (default the radar's range). Raises ValueError with no valid scan."""
    settings = settings or PredictionSettings()
    used = [s for s in scans if s.valid]
    if not used:
        raise ValueError('wave prediction: no valid radar scan to fit')
    r_max = radar.range_m if range_m is None else float(range_m)
    t_fit = max(s.stamp_s for s in used)
    used = [s for s in used if s.stamp_s >= t_fit - settings.history_s - 1e-9]
    low, high = fit_band_rad_s(radar, waves)
    n_omega = max(int(round((high - low) / settings.omega_step_rad_s)), 1)
    step = (high - low) / n_omega
    omega = low + (np.arange(n_omega) + 0.5) * step
    k = omega**2 / GRAVITY_M_S2
    rows_t, rows_y, rows_z = [], [], []
    for s in used:
        keep = (s.range_m >= radar.r_min_m - 1e-9) & (s.range_m <= r_max + 1e-9)
        rows_t.append(np.full(int(np.count_nonzero(keep)), s.stamp_s - t_fit))
        rows_y.append(s.range_m[keep])
        rows_z.append(s.elevation_m[keep])
    t, y, z = (np.concatenate(v) for v in (rows_t, rows_y, rows_z))
    phase = np.multiply.outer(t, omega) + np.multiply.outer(y, k)
    design = np.concatenate([np.cos(phase), -np.sin(phase)], axis=1)   # unknowns (A, B)
    del phase
    normal = design.T @ design
    rhs = design.T @ z
    lam = settings.regularisation * float(np.mean(np.diag(normal)))
    regularised = normal + lam * np.eye(normal.shape[0])
    solution = np.linalg.solve(regularised, rhs)
    residual = z - design @ solution
    dof = max(z.size - normal.shape[0], 1)
    sigma2 = float(residual @ residual) / dof
    # covariance of the ridge estimate for white residuals: σ² R⁻¹ N R⁻¹ (R = N + λI)
    inverse = np.linalg.inv(regularised)
    covariance = sigma2 * inverse @ normal @ inverse
    eigval, eigvec = np.linalg.eigh(0.5 * (covariance + covariance.T))
    factor = eigvec * np.sqrt(np.clip(eigval, 0.0, None))
    m = omega.size
    c_abs = (solution[:m] + 1j * solution[m:]) * np.exp(-1j * omega * t_fit)   # refer to t = 0
    fitted = WaveField(omega, k, np.abs(c_abs), np.mod(np.angle(c_abs), 2.0 * math.pi), step)
    history = t_fit - min(s.stamp_s for s in used)
    return WaveForecast(fitted, t_fit, radar.r_min_m, r_max, history,
                        settings.zone_variance_fraction, False, factor,
                        math.sqrt(float(np.mean(residual**2))), len(used), (low, high))
