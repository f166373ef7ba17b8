"""Wave prediction from polar radar scans (MODEL.md §12.6): the directional fit.

A line cannot tell a component from one arriving from another direction; the polar scan
(sea/wave_radar.py) can. The fit takes linear deep-water components on a (frequency x
direction) grid and solves for their amplitudes by regularised least squares, as the
line fit of MODEL.md §11 does (windows/wave_prediction.py)::

    ζ(r, α, t) = Σ_jl A_jl cos(ω_j (t - t_fit) + k_j r cos(α - θ_l)) - B_jl sin(...)

- **Directions** ``θ_l``: a grid anchored at the sector's centre every ``direction_step_deg``
  (10°), over each system's central 99 % of directions (its cos^n spreading; a long-crested
  system adds its own direction), kept where the bin lies inside the sector (its centre at
  least half a step from the sector's edge): a component seen only from outside the sector
  never crossed it on its way to the FPSO.
- **Frequencies**: MODEL.md §2's band capped at the radar's Nyquist (as the line fit),
  every ``directional_omega_step_rad_s`` (0.025 rad/s, 2.5 times the line fit's step).
- **Data**: ``fit_points`` cells (6000) drawn without replacement, uniformly over every
  cell of every scan of the history, from a stream seeded by the fit time (so the same
  scans give the same fit). Random cells do not alias the way a regular sub-grid does.
- Both choices hold one fit within the time budget of MODEL.md §11 on this machine
  (``scripts/bench_window.py --spreading 4``; docs/launch_windows.md §9).
- **Solution** from one eigen-decomposition of the normal matrix ``N = V Λ Vᵀ``: the ridge
  estimate ``x = V (Λ + λ)⁻¹ Vᵀ Aᵀz`` and the factor ``σ V √Λ / (Λ + λ)`` of its covariance
  ``σ² R⁻¹ N R⁻¹`` (as the line fit's, without a second decomposition).

The result is a :class:`~rescue_craft_sim.windows.wave_prediction.WaveForecast` whose field
carries each component's direction, so the FPSO motion is predicted through the six-DoF
RAOs and the wave at the craft through the kernel's projections, like any realisation. Its
predictable zone is the intersection over the direction bins holding 90 % of the variance
(``WaveForecast.zone``). A system whose central 90 % of directions lies outside the sector
is not predictable (:func:`system_coverage`): the forecast says so in ``unpredictable``
and the window search takes that system from statistics.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, cast

import numpy as np

from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.sea.wave_radar import PolarScan, RadarSettings, SeaDirection, system_directions
from rescue_craft_sim.sea.waves import (GRAVITY_M_S2, WaveField, WaveSettings, cos_sin_deg, energetic_band_rad_s,
                                        sea_systems, spreading_density, spreading_quantile)
from rescue_craft_sim.sea.spectra import spectrum_of
from rescue_craft_sim.windows.wave_prediction import PredictionSettings, WaveForecast, fit_band_rad_s, fit_scans

BAND_TAIL_FRACTION = 1e-6
"""ASSUMPTION: the directional fit's band leaves out this share of the sea's variance at each end
(the radar is told the sea state as it is told the directions): no unknowns where the sea has
no waves, whose noise would widen a direction bin's band and shorten its zone."""
PRIOR_FLOOR = 1e-4
"""ASSUMPTION: a floor under the prior variance (of its largest), so a wave where the forecast
sea has none can still be fitted, only shrunk."""
FIT_STREAM_KEY = 0x646972666974   # 'dirfit': the cells drawn for a fit, apart from every other stream
SPREAD_QUANTILES = (0.005, 0.995)
"""The directions a system's bins span: its central 99 % (cos^4: ±61°, cos^10: ±43°)."""
COVERAGE_QUANTILES = (0.05, 0.95)
"""A system is predictable when its central 90 % of directions lies inside the sector (MODEL.md §12.6)."""


def wrapped_deg(angle_deg: np.ndarray | float) -> np.ndarray:
    """Angles folded into [-180, 180)."""
    return np.mod(np.asarray(angle_deg, dtype=float) + 180.0, 360.0) - 180.0


def _spread_deg(system: SeaDirection, quantiles: Tuple[float, float]) -> Tuple[float, float]:
    """(low, high) offsets from the mean direction at ``quantiles`` of the system's spreading, deg."""
    if system.spreading_n is None:
        return 0.0, 0.0
    low, high = np.degrees(spreading_quantile(np.array(quantiles), system.spreading_n))
    return float(low), float(high)


def inside_sector(direction_deg: np.ndarray | float, centre_deg: float, half_width_deg: float,
                  margin_deg: float = 0.0) -> np.ndarray:
    """Directions within ``half_width - margin`` of the sector's centre (all, for the full circle)."""
    if half_width_deg >= 180.0 - 1e-9:
        return np.ones(np.shape(direction_deg), dtype=bool)
    return cast(np.ndarray, np.abs(wrapped_deg(np.asarray(direction_deg) - centre_deg))
                <= half_width_deg - margin_deg + 1e-9)


def system_coverage(systems: Sequence[SeaDirection], centre_deg: float,
                    half_width_deg: float) -> List[Optional[str]]:
    """Per system: None when it is predictable, else the reason it is not (its central 90 % of
    directions, or its direction, is not inside the sector). A system without waves is None."""
    out: List[Optional[str]] = []
    for system in systems:
        low, high = _spread_deg(system, COVERAGE_QUANTILES)
        edges = np.array([system.direction_deg + low, system.direction_deg + high])
        if system.hs_m <= 0.0 or bool(np.all(inside_sector(edges, centre_deg, half_width_deg))):
            out.append(None)
            continue
        what = (f'its direction {system.direction_deg:g} deg' if system.spreading_n is None else
                f'90 % of its directions, {system.direction_deg + low:.0f} to {system.direction_deg + high:.0f} deg,')
        out.append(f'{system.name} (Hs {system.hs_m:g} m from {system.direction_deg:g} deg) not predictable: '
                   f'{what} not inside the radar sector {centre_deg - half_width_deg:g} to '
                   f'{centre_deg + half_width_deg:g} deg; taken from statistics')
    return out


def direction_grid_deg(systems: Sequence[SeaDirection], centre_deg: float, half_width_deg: float,
                       step_deg: float) -> np.ndarray:
    """The fit's direction bins (module doc), sorted, deg from the bow."""
    bins: List[float] = []
    for system in systems:
        if system.hs_m <= 0.0:
            continue
        if system.spreading_n is None:
            candidates = np.array([system.direction_deg])
        else:
            low, high = _spread_deg(system, SPREAD_QUANTILES)
            offset = float(wrapped_deg(system.direction_deg - centre_deg))   # the mean from the centre
            first = math.ceil((offset + low) / step_deg - 1e-9)
            last = math.floor((offset + high) / step_deg + 1e-9)
            candidates = centre_deg + step_deg * np.arange(first, last + 1)
        keep = inside_sector(candidates, centre_deg, half_width_deg, 0.5 * step_deg)
        bins.extend(float(b) for b in wrapped_deg(candidates[keep]))
    unique: List[float] = []
    for b in sorted(bins):
        if not unique or b - unique[-1] > 1e-6:
            unique.append(b)
    return np.array(unique)


def _fit_cells(scans: Sequence[PolarScan], r_max_m: float, r_min_m: float, t_fit: float, count: int
               ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(t - t_fit, range, azimuth, elevation) of ``count`` cells drawn from ``scans`` (module doc)."""
    ranges = scans[0].range_m
    keep = np.flatnonzero((ranges >= r_min_m - 1e-9) & (ranges <= r_max_m + 1e-9))
    n_az, n_r = scans[0].azimuth_deg.size, keep.size
    total = len(scans) * n_az * n_r
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(
        int(round(t_fit * 1000.0)) & 0xFFFFFFFFFFFF, spawn_key=(FIT_STREAM_KEY,))))
    pick = np.sort(rng.choice(total, size=min(count, total), replace=False))
    scan_i, rest = np.divmod(pick, n_az * n_r)
    az_i, r_i = np.divmod(rest, n_r)
    t = np.array([s.stamp_s - t_fit for s in scans])[scan_i]
    z = np.stack([s.elevation_m[:, keep] for s in scans])[scan_i, az_i, r_i]
    return t, ranges[keep][r_i], scans[0].azimuth_deg[az_i], z


def fit_polar_scans(scans: Sequence[PolarScan], radar: RadarSettings, systems: Sequence[SeaDirection],
                    settings: Optional[PredictionSettings] = None, waves: Optional[WaveSettings] = None,
                    range_m: Optional[float] = None, band_rad_s: Optional[Tuple[float, float]] = None,
                    prior: Optional[Callable[[np.ndarray, np.ndarray, float, float], np.ndarray]] = None
                    ) -> WaveForecast:
    """Fit the valid polar ``scans`` of the last ``history_s`` (module doc): the directional fit,
    or with ``settings.fit`` 'long-crested' v4's line fit of the ray along the sector's centre
    (its components from the centre's direction). ``systems``: the wave systems' directions
    (which bins to fit, which systems the sector covers). Raises ValueError with no valid scan."""
    settings = settings or PredictionSettings()
    used = [s for s in scans if s.valid]
    if not used:
        raise ValueError('wave prediction: no valid radar scan to fit')
    t_fit = max(s.stamp_s for s in used)
    used = [s for s in used if s.stamp_s >= t_fit - settings.history_s - 1e-9]
    centre, half = used[-1].centre_deg, radar.sector_half_width_deg
    if any(s.azimuth_deg.shape != used[-1].azimuth_deg.shape or s.centre_deg != centre for s in used):
        raise ValueError('wave prediction: the polar scans of one fit must share their azimuths')
    reasons = tuple(r for r in system_coverage(systems, centre, half) if r is not None)
    common: Dict[str, Any] = {'sector_deg': (float(centre), float(half)), 'unpredictable': reasons, 'fit': settings.fit,
              'direction_step_deg': settings.direction_step_deg}
    if settings.fit == 'long-crested':
        line = fit_scans([s.line() for s in used], radar, settings, waves, range_m)
        f = line.field
        field = f if float(np.mod(centre, 360.0)) == 90.0 else dataclasses.replace(
            f, direction_deg=np.full(f.omega_rad_s.size, float(centre)))
        return dataclasses.replace(line, field=field, **common)
    r_max = radar.range_m if range_m is None else float(range_m)
    bins = direction_grid_deg(systems, centre, half, settings.direction_step_deg)
    if not bins.size:
        raise ValueError(f'wave prediction: no wave system has directions inside the radar sector '
                         f'{centre - half:g} to {centre + half:g} deg')
    low, high = fit_band_rad_s(radar, waves)
    if band_rad_s is not None:
        low, high = max(low, band_rad_s[0]), min(high, band_rad_s[1])
    n_omega = max(int(round((high - low) / settings.directional_omega_step_rad_s)), 1)
    step = (high - low) / n_omega
    omega_1 = low + (np.arange(n_omega) + 0.5) * step
    omega = np.tile(omega_1, bins.size)                   # component (l, j): direction-major
    direction = np.repeat(bins, n_omega)
    k = omega**2 / GRAVITY_M_S2
    t, r, azimuth, z = _fit_cells(used, r_max, radar.r_min_m, t_fit, settings.fit_points)
    ca, sa = cos_sin_deg(azimuth)
    cb, sb = cos_sin_deg(bins)
    along = np.repeat(r[:, None] * (np.multiply.outer(ca, cb) + np.multiply.outer(sa, sb)), n_omega, axis=1)
    phase = np.multiply.outer(t, omega) + along * k        # ω t + k r cos(α - θ)
    del along
    design = np.concatenate([np.cos(phase), -np.sin(phase)], axis=1)   # unknowns (A, B)
    del phase
    # with a prior, unknowns in units of their prior std: x = s u, the ridge on u is the
    # posterior mean for a misfit variance of λ (each A, B ~ N(0, S(ω) Δω D(θ) Δθ))
    scale = np.ones(design.shape[1]) if prior is None else \
        np.sqrt(np.tile(prior(omega, direction, step, settings.direction_step_deg), 2))
    design *= scale
    normal = design.T @ design
    rhs = design.T @ z
    lam = settings.directional_regularisation * (float(np.mean(np.diag(normal))) if prior is None
                                                 else float(np.var(z)))
    eigval, eigvec = np.linalg.eigh(normal)
    eigval = np.clip(eigval, 0.0, None)
    solution = eigvec @ ((eigvec.T @ rhs) / (eigval + lam))
    residual = z - design @ solution
    sigma2 = float(residual @ residual) / max(z.size - normal.shape[0], 1)
    factor = scale[:, None] * eigvec * (math.sqrt(sigma2) * np.sqrt(eigval) / (eigval + lam))
    estimator = FitEstimator(design, scale, eigvec, 1.0 / (eigval + lam), t + t_fit, r, azimuth, omega, t_fit,
                             radar.noise_fraction)
    c_abs = estimator.complex_amplitude(solution * scale)
    fitted = WaveField(omega, k, np.abs(c_abs), np.mod(np.angle(c_abs), 2.0 * math.pi), step, direction)
    history = t_fit - min(s.stamp_s for s in used)
    return WaveForecast(fitted, t_fit, radar.r_min_m, r_max, history, settings.zone_variance_fraction, False,
                        factor, math.sqrt(float(np.mean(residual**2))), len(used), (low, high),
                        direction_bins_deg=bins, member_error=estimator, **common)


@dataclasses.dataclass(frozen=True, eq=False)
class FitEstimator:
    """The directional fit as the linear map it is, kept to draw its error (MODEL.md §12.6).

    The fit puts a spread sea onto 10° direction bins: over the radar's aperture a wave
    δθ off its bin has a phase error ``k r sin(α - θ) δθ`` (radians at k ~ 0.1 rad/m, r ~ 1 km),
    which the least-squares covariance (the misfit of a model that could hold the sea) does
    not contain. The fit is linear in the data, ``x̂ = E z``, so its error ``x - E(z(x) + n)``
    for a sea ``x`` drawn from the sea state the radar is told (the spectrum, the spreading,
    random phases: ``realise_waves``, the model of the truth itself) and the radar's noise
    ``n`` has the distribution of the forecast's own error over such seas: conditioning by
    the estimator's residual, as in geostatistics' conditional simulation (Journel and
    Huijbregts 1978, *Mining Geostatistics*). The draws have that error's spread over seas;
    given this sea's data they would be exact only if the fit were the Bayes estimator of the
    drawn sea (it is not: its prior is binned), so they are right on average, not conditioned
    on this sea. It holds everything the fit cannot know: the
    direction-bin error, the frequency grid, the band's tails, the systems outside the
    sector, the noise and the prior's shrinkage, with no parameter of its own.

    ``design`` (cells x 2M, in prior-std units), ``scale``, ``eigvec`` and ``inverse``
    (1 / (Λ + λ)) are the fit's; ``t_s`` (absolute), ``range_m``, ``azimuth_deg`` its cells.
    """

    design: np.ndarray
    scale: np.ndarray
    eigvec: np.ndarray
    inverse: np.ndarray
    t_s: np.ndarray
    range_m: np.ndarray
    azimuth_deg: np.ndarray
    omega_rad_s: np.ndarray
    fit_time_s: float
    noise_fraction: float

    @functools.cached_property
    def cell_terms(self) -> np.ndarray:
        """Per cell (t - t_fit, r cos α, r sin α, 1): its phase is this times (ω, k cos θ, k sin θ, ε')."""
        ca, sa = cos_sin_deg(self.azimuth_deg)
        return np.stack([self.t_s - self.fit_time_s, self.range_m * ca, self.range_m * sa,
                         np.ones(self.t_s.size)], axis=1)

    def solve(self, z: np.ndarray) -> np.ndarray:
        """The fit's (A, B) of the cell values ``z`` (its frame, t - t_fit), m."""
        return cast(np.ndarray, self.scale * (self.eigvec @ ((self.eigvec.T @ (self.design.T @ z)) * self.inverse)))

    def complex_amplitude(self, solution: np.ndarray) -> np.ndarray:
        """The complex amplitudes of the fit's (A, B) ``solution``, referred to t = 0."""
        m = self.omega_rad_s.size
        return cast(np.ndarray, (solution[:m] + 1j * solution[m:]) * np.exp(-1j * self.omega_rad_s * self.fit_time_s))

    def cells_of(self, sea: WaveField, rng: np.random.Generator) -> np.ndarray:
        """What the radar's fit cells see of ``sea``: its elevation there and the radar's noise
        (``noise_fraction`` of the sea's std, as ``WaveRadar``), m."""
        directions = sea.direction_deg if sea.direction_deg is not None else np.full(sea.omega_rad_s.size, 90.0)
        ct, st = cos_sin_deg(directions)
        # ω (t - t_fit) + [ε + ω t_fit] + k r cos(α - θ) as one product (small phases: float32 cos)
        rows = np.stack([sea.omega_rad_s, sea.wavenumber_rad_m * ct, sea.wavenumber_rad_m * st,
                         np.mod(sea.phase_rad + sea.omega_rad_s * self.fit_time_s, 2.0 * math.pi)])
        phase = self.cell_terms @ rows
        clean = (np.cos(phase.astype(np.float32)) @ sea.amplitude_m.astype(np.float32)).astype(float)
        noise = self.noise_fraction * math.sqrt(0.5 * float(np.sum(sea.amplitude_m**2)))
        return cast(np.ndarray, clean + rng.normal(0.0, noise, clean.size)) if noise > 0.0 else clean

    def member_field(self, fitted: WaveField, sea: WaveField, rng: np.random.Generator) -> WaveField:
        """The fitted components minus the fit of ``sea`` as the radar would see it: added to
        ``sea`` itself (its every component, by the caller) this is one draw of the truth given
        the fit, ``x̂ + (x - E(z(x) + n))`` (class doc)."""
        c = fitted.complex_amplitude - self.complex_amplitude(self.solve(self.cells_of(sea, rng)))
        return dataclasses.replace(fitted, amplitude_m=np.abs(c), phase_rad=np.mod(np.angle(c), 2.0 * math.pi))


def polar_forecast(scans: Sequence[PolarScan], radar: RadarSettings, sea: SeaState,
                   settings: Optional[PredictionSettings] = None, waves: Optional[WaveSettings] = None,
                   range_m: Optional[float] = None) -> WaveForecast:
    """:func:`fit_polar_scans` told the sea running: its systems' directions and its band."""
    waves = waves or WaveSettings()
    settings = settings or PredictionSettings()
    low, high = energetic_band_rad_s(sea, waves, BAND_TAIL_FRACTION)
    band = None if not math.isfinite(low) else (low, high)
    systems = [s for s in sea_systems(sea, waves) if s.hs_m > 0.0]

    def prior(omega: np.ndarray, direction: np.ndarray, d_omega: float, d_theta_deg: float) -> np.ndarray:
        """Each unknown's prior variance, m²: Σ over the systems of S(ω) Δω D(θ - μ) Δθ."""
        out = np.zeros(omega.size)
        for system in systems:
            offset = wrapped_deg(direction - system.direction_deg)
            share = (np.abs(offset) <= 0.5 * d_theta_deg + 1e-9).astype(float) if system.spreading_n is None else \
                spreading_density(np.radians(offset), system.spreading_n) * math.radians(d_theta_deg)
            out += spectrum_of(system.sea, omega) * d_omega * share
        return out + PRIOR_FLOOR * float(np.max(out))

    return fit_polar_scans(scans, radar, system_directions(sea, waves), settings, waves, range_m, band,
                           prior if settings.prior == 'spectrum' else None)


def uncovered_components(forecast: WaveForecast, field: WaveField, sea: SeaState,
                         waves: Optional[WaveSettings] = None) -> np.ndarray:
    """The components of ``field``, a realisation of ``sea`` (systems in order, as
    ``realise_waves`` draws them), that a polar ``forecast`` cannot know whatever their
    frequency: those of a system the sector does not cover, and (a directional fit) those
    farther than half a direction step from every fitted direction."""
    out = np.zeros(field.omega_rad_s.size, dtype=bool)
    if forecast.sector_deg is None:
        return out
    waves = waves or WaveSettings()
    centre, half = forecast.sector_deg
    reasons = system_coverage(system_directions(sea, waves), centre, half)
    start = 0
    for system, reason in zip(sea_systems(sea, waves), reasons):
        size = 1 if system.sea.spectrum == 'regular' else waves.n_components
        if reason is not None:
            out[start:start + size] = True
        start += size
    bins = forecast.direction_bins_deg
    if bins is not None and bins.size and field.direction_deg is not None:
        gap = np.min(np.abs(wrapped_deg(field.direction_deg[:, None] - bins[None, :])), axis=1)
        out |= gap > 0.5 * forecast.direction_step_deg + 1e-9
    return out
