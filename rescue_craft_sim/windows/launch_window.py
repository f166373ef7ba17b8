"""Deterministic launch windows (MODEL.md §11): "launch now", "wait N s", or no window.

Search, for the sea seen at ``now_s``:

1. Candidates: winch-start times ``now_s + k · candidate_step_s`` over ``horizon_s``.
2. One **nominal run** per candidate on the predicted FPSO motion and wave at the craft
   (the conditional mean: the components known over that launch's whole interval; with
   the motion-only source one random realisation stands for the unknown splash zone).
3. An **ensemble** (``ensemble_runs``, >= 25 for a GO under the §8 policy) for "now" and
   the ``ensemble_candidates`` best nominal candidates: each member draws the fit error
   (radar: the line fit's least-squares covariance, the directional fit's fit of a random sea,
   directional_fit.FitEstimator; motion: the held-out error of the AR forecast)
   and random phases (the sea-state spectrum) for everything outside the predictable
   zone, and its own wind gusts, all from a seed of its own per candidate
   (:func:`member_seeds`). The §8 policy judges each ensemble.
4. Best start: the ensemble candidate with the lowest probability of exceedance (any
   criterion at its NO-GO level, failed runs included), then the better level, then the
   earlier start.

All runs of one stage go into one :func:`~rescue_craft_sim.craft.simulation.simulate_ensemble` call
(parallel over the cores), each with its own winch start (``winch_starts_s``) on one
absolute time grid: the FPSO motion record and the wave components are functions of
absolute model time, and so are the kernel's wind gusts. A candidate's nominal run is
therefore exactly the launch ``simulate --set sequence.winch_start_s=<start>`` makes of
the same inputs: with a perfect prediction (the true sea) and the scenario's seed, the
replay has the nominal peaks.

Times in the result are absolute model time, the time base of ``sequence.winch_start_s``.

The same search with ``operation='recovery'`` is the lift window (MODEL.md §13.3): the
candidates are haul-in starts, each run the recovery hooked on ``recovery.hooked_s`` before
(:func:`hook_on_s`), replayed by ``simulate --operation recovery --set recovery.hook_on_s=...``.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from rescue_craft_sim.decision.advisory import decide
from rescue_craft_sim.settings.config_io import ParameterError, flag, load_settings, integer, num
from rescue_craft_sim.vessel.fpso_motion import AnyRao, FpsoGeometry, FpsoResponse, RigidMotion, fpso_rao_for
from rescue_craft_sim.settings.freshness import (FUTURE_TOLERANCE_S, MAX_FUTURE_TOLERANCE_S, SteadyClock,
                                                 SteadyFreshness, future_stamp_problem)
from rescue_craft_sim.decision.limits import LimitPolicy, load_limit_policy
from rescue_craft_sim.windows.motion_prediction import (CHANNELS, MotionForecaster, MotionPredictionSettings,
                                                        blended_motion, fit_motion_forecaster)
from rescue_craft_sim.decision.levels import Level, worst
from rescue_craft_sim.decision.prediction import judged_criteria, run_failure, summarise_ensemble, wilson_upper
from rescue_craft_sim.vessel.rao import RaoTable
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.windows.directional_fit import polar_forecast
from rescue_craft_sim.windows.wave_prediction import (MAX_FIT_POINTS, MAX_POLAR_SCAN_CELLS, SCAN_REJECTIONS,
                                                      PredictionSettings, RadarHistoryError, ScanFault, WaveForecast,
                                                      check_radar_history, combine_fields, fit_scans,
                                                      load_prediction_settings, scan_fault, select_components,
                                                      shifted_field)
from rescue_craft_sim.sea.waves import WaveField, WaveSettings, realise_waves
from rescue_craft_sim.craft.timed_entry import earliest_entry_s, hold_height_m
from rescue_craft_sim.sea.wave_radar import PolarScan, RadarSettings
from rescue_craft_sim.windows.directional_fit import uncovered_components

if TYPE_CHECKING:   # annotations only: no import at run time
    from rescue_craft_sim.craft.parameters import LaunchConfig

SOURCES = ('radar', 'motion', 'perfect')
WINDOW_STREAM_KEY = 0x77696E646F77  # 'window': fit-error draws, apart from seeding.STREAMS


@dataclass(frozen=True)
class WindowSettings:
    """Window search settings (config/launch_window.yaml)."""

    horizon_s: float = num(90.0, 's', 'MODEL.md §11', lo=0.0, hi=600.0)
    candidate_step_s: float = num(5.0, 's', 'MODEL.md §11 (2-5 s)', lo=0.5, hi=60.0)
    ensemble_runs: int = integer(25, 'MODEL.md §8: minimum for a GO', lo=1, hi=10_000)
    ensemble_candidates: int = integer(3, 'best nominal candidates besides now', lo=0, hi=100)
    ensemble_seed: int = integer(1_000_000, 'first seed of the ensembles (gusts, random phases)', lo=0)
    launch_duration_s: float = num(60.0, 's', 'assumption: winch start to release + 5 s', lo=1.0)
    concept_launch_duration_s: float = num(100.0, 's', 'assumption: swing-out start to release + 5 s',
                                           lo=1.0)
    recovery_duration_s: float = num(70.0, 's', 'assumption: lift window, haul-in start to stowed + 5 s',
                                     lo=1.0)
    record_after_start_s: float = num(130.0, 's', 'motion record after the winch start', lo=10.0)
    blend_s: float = num(10.0, 's', 'assumption: motion forecast to statistics taper', lo=0.0)
    start_grace_s: float = num(5.0, 's', 'assumption: a best start passed by more is stale', lo=0.0)
    radar_stale_after_s: float = num(7.5, 's', 'assumption: three missed scans', lo=0.0,
                                     lo_exclusive=True)
    motion_stale_after_s: float = num(2.0, 's', 'ARCHITECTURE.md fail-safe', lo=0.0, lo_exclusive=True)
    future_tolerance_s: float = num(FUTURE_TOLERANCE_S, 's', 'a scan or sample stamped further ahead of '
                                    'the receiving clock is dropped (as the advisor\'s)', lo=0.0,
                                    hi=MAX_FUTURE_TOLERANCE_S)
    timed_entry: bool = flag(False, 'MODEL.md §11 (option): the winch starts now, the candidates are '
                             'water-entry times after a hold (rescue_craft_sim/craft/timed_entry.py)')
    entry_duration_s: float = num(20.0, 's', 'assumption: water entry to release + 5 s', lo=1.0)


def load_window_settings(path: Optional[Path | str] = None,
                         overrides: Optional[Dict[str, Any]] = None) -> WindowSettings:
    return load_settings(WindowSettings, 'launch_window.yaml', path, overrides)


# ----------------------------------------------------------------------------- forecasts

class RadarForecast:
    """Inputs of the launch runs from a :class:`WaveForecast` (radar fit or the truth)."""

    source = 'radar'

    def __init__(self, forecast: WaveForecast, rao: AnyRao, sea: SeaState,
                 wave_settings: Optional[WaveSettings] = None,
                 geometry: Optional[FpsoGeometry] = None) -> None:
        self.forecast = forecast
        self.rao = rao
        self.sea = sea
        self.wave_settings = wave_settings or WaveSettings()
        self.geometry = geometry or FpsoGeometry()
        if forecast.perfect:
            self.source = 'perfect'

    @property
    def time_s(self) -> float:
        return self.forecast.fit_time_s

    def zones(self) -> Dict[str, Any]:
        return {q: self.forecast.zone(q, self.rao, self.geometry) for q in ('wave', 'roll', 'nock')}

    def predictable_s(self, now_s: float) -> float:
        """How far beyond ``now_s`` the wave at the craft and the nock motion are both
        trusted (0 when "now" itself is outside either zone)."""
        zones = self.zones()
        tau_now = now_s - self.forecast.fit_time_s
        if any(not zones[q].contains(tau_now) for q in ('wave', 'nock')):
            return 0.0
        return float(max(0.0, min(zones['wave'].end_s, zones['nock'].end_s) - tau_now))

    def _known(self, from_s: float, to_s: float) -> Tuple[WaveField, Tuple[float, float]]:
        f = self.forecast
        mask = f.known_mask(from_s - f.fit_time_s, to_s - f.fit_time_s)
        known = select_components(f.field, mask)
        if not np.any(mask):
            return known, (math.inf, -math.inf)
        half = 0.5 * f.field.bin_width_rad_s
        return known, (float(np.min(known.omega_rad_s)) - half, float(np.max(known.omega_rad_s)) + half)

    def inputs(self, grid_s: np.ndarray, shift_s: float, from_s: float, to_s: float,
               seed: Optional[int]) -> Tuple[RigidMotion, WaveField, bool]:
        """(motion on ``grid_s``, waves, all-known) for a launch over absolute [from_s, to_s]
        seen shifted by ``shift_s``. ``seed`` None: the nominal (conditional mean)."""
        known, (low, high) = self._known(from_s, to_s)
        if seed is None and not known.omega_rad_s.size and not self.forecast.perfect:
            # the nominal would be a flat calm: say why instead (MODEL.md §11: Δ >= r_min / c_g,min)
            f = self.forecast
            raise RadarHistoryError(
                f'no fitted wave component is predictable over the whole launch from {from_s:.1f} s '
                f'to {to_s:.1f} s: a {f.history_s:g} s radar history over {f.r_min_m:g}-{f.range_m:g} m '
                f'is too short or too near')
        all_known = self.forecast.perfect or bool(
            known.omega_rad_s.size and low <= self.forecast.omega_band_rad_s[0] + 1e-9
            and high >= self.forecast.omega_band_rad_s[1] - 1e-9 and not self.forecast.unpredictable)
        if seed is None:
            field_abs = known
        else:
            rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(
                int(seed), spawn_key=(WINDOW_STREAM_KEY,))))
            mask = self.forecast.known_mask(from_s - self.forecast.fit_time_s,
                                            to_s - self.forecast.fit_time_s)
            error = self.forecast.member_error
            if self.forecast.perfect:
                field_abs = select_components(self.forecast.perturbed(rng), mask)
            elif error is not None:
                # the directional fit: a random sea, and the fit corrected by its fit of that sea
                # (directional_fit.FitEstimator): the sea's every component, the fit's known ones
                statistical = realise_waves(self.sea, int(seed), self.wave_settings)
                corrected = select_components(error.member_field(self.forecast.field, statistical, rng), mask)
                field_abs = combine_fields([corrected, statistical])
            else:
                perturbed = select_components(self.forecast.perturbed(rng), mask)
                statistical = realise_waves(self.sea, int(seed), self.wave_settings)
                outside = (statistical.omega_rad_s < low) | (statistical.omega_rad_s > high)
                if self.forecast.sector_deg is not None:   # a polar fit: by direction too (MODEL.md §12.6)
                    outside |= uncovered_components(self.forecast, statistical, self.sea, self.wave_settings)
                field_abs = combine_fields([perturbed, select_components(statistical, outside)])
        waves = shifted_field(field_abs, shift_s)
        return FpsoResponse(waves, self.rao, self.geometry).motion(grid_s), waves, all_known


class MotionForecast:
    """Inputs of the launch runs from AR forecasts of the measured FPSO motion.

    Each channel follows its forecast up to its own held-out horizon and tapers into a
    random-phase realisation of the sea state after it; the wave at the craft is that
    realisation throughout (motion cannot forecast it). A member adds the forecast's
    held-out RMS error per lead, as an independent stretch of the same random process.
    """

    source = 'motion'

    def __init__(self, forecaster: MotionForecaster, rao: RaoTable, sea: SeaState,
                 wave_settings: Optional[WaveSettings] = None, blend_s: float = 10.0) -> None:
        self.forecaster = forecaster
        self.rao = rao
        self.sea = sea
        self.wave_settings = wave_settings or WaveSettings()
        self.blend_s = blend_s
        self._mean_cache: Dict[int, np.ndarray] = {}

    @property
    def time_s(self) -> float:
        return self.forecaster.now_s

    def zones(self) -> Dict[str, Any]:
        return {f'{name}_horizon_s': h for name, h in self.forecaster.horizons_s.items()}

    def predictable_s(self, now_s: float) -> float:
        return max(0.0, self.forecaster.horizon_s - (now_s - self.forecaster.now_s))

    def _mean(self, n_steps: int) -> np.ndarray:
        if n_steps not in self._mean_cache:
            self._mean_cache[n_steps] = self.forecaster.forecast(n_steps)
        return self._mean_cache[n_steps]

    def inputs(self, grid_s: np.ndarray, shift_s: float, from_s: float, to_s: float,
               seed: Optional[int], statistical_seed: int = 0) -> Tuple[RigidMotion, WaveField, bool]:
        fc = self.forecaster
        step = fc.settings.step_s
        abs_t = grid_s + shift_s
        n_steps = max(int(math.ceil((abs_t[-1] - fc.now_s) / step)) + 2, 1)
        future_t = fc.now_s + step * np.arange(1, n_steps + 1)
        forecast = self._mean(n_steps).copy()
        statistical_seed = statistical_seed if seed is None else int(seed)
        statistical = realise_waves(self.sea, statistical_seed, self.wave_settings)
        response = FpsoResponse(statistical, self.rao)
        if seed is not None:   # the held-out error, as an independent stretch of the process
            other = response.motion(future_t + 1.0e4).displacement
            std = np.std(fc.history, axis=1)
            for j, name in enumerate(CHANNELS):
                skill = fc.skill[name]
                nrmse = np.interp(future_t - fc.now_s, skill['lead_s'], skill['nrmse']) \
                    if skill['lead_s'].size else np.ones(n_steps)
                scale = np.std(other[j]) or 1.0
                forecast[j] += nrmse * std[j] * other[j] / scale
        samples_t = np.concatenate([fc.time_s, future_t])
        samples = np.concatenate([fc.history, forecast], axis=1)
        stat_motion = response.motion(abs_t)
        parts = []
        for j, name in enumerate(CHANNELS):
            blended = blended_motion(abs_t, samples_t, samples, stat_motion, fc.now_s,
                                     fc.horizons_s[name], self.blend_s)
            parts.append((blended.displacement[j], blended.velocity[j], blended.acceleration[j]))
        motion = RigidMotion(np.asarray(grid_s, dtype=float), np.array([p[0] for p in parts]),
                             np.array([p[1] for p in parts]), np.array([p[2] for p in parts]))
        return motion, shifted_field(statistical, shift_s), False


# ----------------------------------------------------------------------------- judging

def run_exceeds(peaks: Any, policy: LimitPolicy, design: str, operation: str = 'launch') -> bool:
    """True when one run reaches any NO-GO level of the policy, or cannot be used."""
    if run_failure(peaks) is not None:
        return True
    for criterion in judged_criteria(policy, design, operation):
        if criterion.reaches(criterion.value_of(peaks), criterion.nogo_threshold):
            return True
    return False


def run_level(peaks: Any, policy: LimitPolicy, design: str, operation: str = 'launch') -> str:
    """GO / CAUTION / NO-GO of one run judged criterion by criterion (failed: NO-GO)."""
    if run_failure(peaks) is not None:
        return Level.NO_GO
    outcomes = [c.judge(c.value_of(peaks)).outcome for c in judged_criteria(policy, design, operation)]
    return worst(outcomes)


def run_severity(peaks: Any, policy: LimitPolicy, design: str, operation: str = 'launch') -> float:
    """The largest ratio of a judged value to its NO-GO level (>= 1: NO-GO); a continuous
    score to rank nominal candidates. Failed runs: infinity."""
    if run_failure(peaks) is not None:
        return math.inf
    worst = 0.0
    for c in judged_criteria(policy, design, operation):
        threshold = c.nogo_threshold
        value = c.value_of(peaks)
        if threshold is None or not math.isfinite(value):
            continue
        if c.sense == 'above':
            ratio = value / threshold if threshold > 0 else (math.inf if value > 0 else 0.0)
        else:
            ratio = threshold / value if value > 0 else math.inf
        worst = max(worst, ratio)
    return worst


# ----------------------------------------------------------------------------- result

@dataclass(frozen=True)
class Candidate:
    start_s: float
    nominal: Any                     # LaunchPeaks of the nominal run
    nominal_level: str
    nominal_severity: float
    inside_zone: bool                # the whole launch inside the predictable zone
    p_exceed: Optional[float] = None   # ensemble candidates only
    p_upper: Optional[float] = None
    level: Optional[str] = None        # the §8 policy's decision on the ensemble
    reason: str = ''
    n_runs: int = 0
    entry_s: Optional[float] = None    # timed entry: the water-entry time this candidate holds for
    recovery: Any = None               # lift window: the nominal run's RecoveryOutcome (craft/recovery.py)


@dataclass(frozen=True)
class LaunchWindow:
    """One window search. Times absolute (model time); ``valid_until_s`` is when it goes STALE."""

    stamp_s: float
    source: str
    design: str
    best_start_s: Optional[float]
    p_exceed_best: float
    p_exceed_now: float
    level_best: str
    level_now: str
    predictable_s: float
    candidates: Tuple[Candidate, ...]
    valid_until_s: float
    message: str
    zones: Dict[str, Any] = field(default_factory=dict)
    horizon_s: float = 90.0
    wall_time_s: float = field(default=0.0, compare=False)
    timings: Dict[str, float] = field(default_factory=dict, compare=False)
    best_entry_s: Optional[float] = None   # timed entry: when the keel is to reach the water
    hold_height_m: Optional[float] = None  # timed entry: the keel's hold above the still waterline
    operation: str = 'launch'              # 'recovery': a lift window, the starts are haul-in starts

    @property
    def best_start_in_s(self) -> Optional[float]:
        return None if self.best_start_s is None else self.best_start_s - self.stamp_s

    def to_dict(self) -> Dict[str, Any]:
        def number(v: Optional[float]) -> Optional[float]:
            return None if v is None or not math.isfinite(v) else round(float(v), 6)
        zones: Dict[str, Any] = {}
        for name, z in self.zones.items():
            zones[name] = ({'start_s': number(z.start_s), 'end_s': number(z.end_s),
                            'omega_low_rad_s': number(z.omega_low_rad_s),
                            'omega_high_rad_s': number(z.omega_high_rad_s)}
                           if hasattr(z, 'start_s') else number(z))
        out: Dict[str, Any] = {
            'stamp_s': self.stamp_s, 'source': self.source, 'design': self.design,
            'best_start_s': number(self.best_start_s), 'best_start_in_s': number(self.best_start_in_s),
            'p_exceed_best': number(self.p_exceed_best), 'p_exceed_now': number(self.p_exceed_now),
            'level_best': self.level_best, 'level_now': self.level_now,
            'predictable_s': number(self.predictable_s), 'valid_until_s': number(self.valid_until_s),
            'timed_entry': self.best_entry_s is not None, 'best_entry_s': number(self.best_entry_s),
            'hold_height_m': number(self.hold_height_m),
            'message': self.message, 'horizon_s': self.horizon_s, 'zones': zones,
            'candidates': [{
                'start_s': number(c.start_s), 'entry_s': number(c.entry_s), 'p_exceed': number(c.p_exceed),
                'p_upper': number(c.p_upper), 'level': c.level or c.nominal_level,
                'ensemble': c.p_exceed is not None, 'n_runs': c.n_runs,
                'inside_zone': c.inside_zone, 'nominal_level': c.nominal_level,
                'nominal_severity': number(c.nominal_severity),
                'nominal': nominal_peaks_dict(c.nominal)} for c in self.candidates],
            'wall_time_s': round(self.wall_time_s, 3),
        }
        if self.operation == 'recovery':   # a launch window's dict stays as it was (the window bags)
            out['operation'] = 'recovery'
            for item, c in zip(out['candidates'], self.candidates):
                item['recovery'] = recovery_nominal_dict(c.recovery)
        return out


NOMINAL_KEYS = ('status', 'time_to_water_s', 'launch_accel_y_max_g', 'launch_accel_z_up_max_g',
                'splash_accel_y_max_g', 'splash_accel_z_up_max_g', 'splash_accel_z_down_max_g',
                'wire_tension_max_n', 'collision_count', 'collision_force_max_n',
                'hull_clearance_min_m', 'slack_events', 'snap_events')


RECOVERY_NOMINAL_KEYS = ('liftoff_s', 'recontact_count', 'recontact_accel_z_up_max_g', 'liftoff_snap_count',
                         'liftoff_tension_mbl6_ratio')


def recovery_nominal_dict(outcome: Any) -> Optional[Dict[str, Any]]:
    """A nominal recovery's own outcome (times from hook-on), or None."""
    if outcome is None:
        return None
    out = {}
    for key in RECOVERY_NOMINAL_KEYS:
        v = getattr(outcome, key)
        out[key] = None if isinstance(v, float) and not math.isfinite(v) else v
    return out


def nominal_peaks_dict(peaks: Any) -> Dict[str, Any]:
    out = {}
    for key in NOMINAL_KEYS:
        v = getattr(peaks, key)
        out[key] = (None if isinstance(v, float) and not math.isfinite(v)
                    else (round(v, 6) if isinstance(v, float) else v))
    return out


# ----------------------------------------------------------------------------- search

def supports_running_sea(config: LaunchConfig) -> bool:
    """True when the kernel can start a launch in a running sea (sequence.hang_s exists)."""
    return hasattr(config.sequence, 'hang_s')


def hook_on_s(config: LaunchConfig, haul_in_s: float) -> float:
    """Lift window: the hook-on of the recovery whose haul-in starts at ``haul_in_s`` (the
    crew hooks on and holds on the tension winch ``recovery.hooked_s`` before it)."""
    return haul_in_s - config.recovery.hooked_s


def launch_interval_s(config: LaunchConfig, start_s: float, settings: WindowSettings,
                      entry_s: Optional[float] = None, operation: str = 'launch') -> Tuple[float, float]:
    """Absolute [from, to] a launch with winch start ``start_s`` depends on the sea: from
    1 s before its run starts (the conventional craft hangs free ``hang_s`` before; the
    concept's run starts with the swing-out) to the end of its judged duration (timed
    entry: ``entry_duration_s`` after the water entry ``entry_s``). A recovery (lift window,
    ``start_s`` its haul-in): from 1 s before it comes alongside to ``recovery_duration_s``
    after the haul-in."""
    if operation == 'recovery':
        return (hook_on_s(config, start_s) - config.recovery.alongside_s - 1.0,
                start_s + settings.recovery_duration_s)
    first = start_s - 1.0 if config.design == 'concept' else start_s - config.sequence.hang_s - 1.0
    if entry_s is not None:
        return first, entry_s + settings.entry_duration_s
    if config.design == 'concept':
        return first, start_s + settings.concept_launch_duration_s
    return first, start_s + settings.launch_duration_s


def record_grid_s(config: LaunchConfig, starts_s: Sequence[float], settings: WindowSettings,
                  entries_s: Optional[Sequence[float]] = None, operation: str = 'launch') -> np.ndarray:
    """One absolute time grid (multiples of the motion sample interval, as the kernel's own
    record) covering every run of ``starts_s``: from 2 s before the earliest run start to
    ``record_after_start_s`` after the latest winch start (timed entry: after the latest
    water entry, if later)."""
    dt = config.numerics.motion_sample_interval_s
    first = min(launch_interval_s(config, s, settings, operation=operation)[0] for s in starts_s) - 1.0
    last = max(starts_s) + settings.record_after_start_s
    if entries_s:
        last = max(last, max(entries_s) + settings.record_after_start_s)
    return np.arange(math.floor(first / dt), math.ceil(last / dt) + 1) * dt


def _check_running_sea(config: LaunchConfig, now_s: float, operation: str = 'launch') -> None:
    if not supports_running_sea(config):
        raise ValueError('launch windows need a kernel that launches in a running sea (sequence.hang_s)')
    if operation == 'recovery':
        rec = config.recovery
        if not now_s - rec.hooked_s - rec.alongside_s > config.sequence.ramp_s:
            raise ValueError(f'a lift window needs a running sea: now = {now_s:g} s must exceed '
                             f'sequence.ramp_s + recovery.alongside_s + recovery.hooked_s = '
                             f'{config.sequence.ramp_s + rec.alongside_s + rec.hooked_s:g} s')
        return
    if not now_s > config.sequence.ramp_s + config.sequence.hang_s:
        raise ValueError(f'a launch window needs a running sea: now = {now_s:g} s must exceed '
                         f'sequence.ramp_s + sequence.hang_s = '
                         f'{config.sequence.ramp_s + config.sequence.hang_s:g} s')


def _inputs(config: LaunchConfig, forecast: Any, grid: np.ndarray, start_s: float, seed: Optional[int],
            settings: WindowSettings, entry_s: Optional[float] = None, operation: str = 'launch') -> Any:
    # the nominal's random splash zone and motion past the horizon (motion source): a seed
    # of its own per candidate, like the members' (member_seeds)
    key = start_s if entry_s is None else entry_s
    kwargs = ({'statistical_seed': _derived_seed(settings.ensemble_seed + settings.ensemble_runs, key)}
              if isinstance(forecast, MotionForecast) else {})
    low, high = launch_interval_s(config, start_s, settings, entry_s, operation)
    return forecast.inputs(grid, 0.0, low, high, seed, **kwargs)


def _simulator(simulate: Optional[Callable[..., Sequence[Any]]]) -> Callable[..., Sequence[Any]]:
    if simulate is None:
        # lazy: numba loads when a search runs, not when the window node or command imports this
        from rescue_craft_sim.craft.simulation import simulate_ensemble
        return simulate_ensemble
    return simulate


def _run_stage(simulate: Callable[..., Sequence[Any]], config: LaunchConfig, sea: SeaState, seeds: List[int],
               motions: List[RigidMotion], fields: List[WaveField], starts: Sequence[float],
               entries: Optional[Sequence[Optional[float]]], operation: str) -> Tuple[List[Any], List[Any]]:
    """(peaks, recovery outcomes) of one stage's runs in one ensemble call, each with its own
    winch start (a recovery: its haul-in ``starts[i]``, so its hook-on :func:`hook_on_s`);
    a launch's outcomes are None."""
    if not motions:
        return [], []
    if operation == 'recovery':
        results = simulate(config, sea, seeds, base_motions=motions, waves=fields, operation='recovery',
                           winch_starts_s=[hook_on_s(config, start) for start in starts])
        return [r.peaks for r in results], [r.recovery for r in results]
    extra: Dict[str, Any] = {} if entries is None else {'entry_times_s': list(entries)}
    peaks = list(simulate(config, sea, seeds, base_motions=motions, waves=fields,
                          winch_starts_s=list(starts), **extra))
    return peaks, [None] * len(peaks)


def _nominal_stage(config: LaunchConfig, sea: SeaState, forecast: Any, now_s: float, starts: Sequence[float],
                   seed: int, settings: WindowSettings, simulate: Optional[Callable[..., Sequence[Any]]],
                   entries: Optional[Sequence[float]], operation: str) -> Tuple[List[Any], List[Any]]:
    _check_running_sea(config, now_s, operation)
    grid = record_grid_s(config, starts, settings, entries, operation)
    motions, fields = [], []
    for i, start in enumerate(starts):
        m, w, _ = _inputs(config, forecast, grid, start, None, settings,
                          None if entries is None else entries[i], operation)
        motions.append(m)
        fields.append(w)
    return _run_stage(_simulator(simulate), config, sea, [int(seed)] * len(starts), motions, fields, starts,
                      entries, operation)


def nominal_runs(config: LaunchConfig, sea: SeaState, forecast: Any, now_s: float, starts: Sequence[float],
                 seed: int, settings: Optional[WindowSettings] = None,
                 simulate: Optional[Callable[..., Sequence[Any]]] = None,
                 entries: Optional[Sequence[float]] = None, operation: str = 'launch') -> List[Any]:
    """One run per winch start in ``starts`` on ``forecast``'s nominal inputs, gusts of
    ``seed``, all in one ensemble call (timed entry: ``entries``, one water-entry time per
    run, with ``sequence.timed_entry``; a recovery: ``starts`` are haul-in starts). With a
    perfect forecast these are the true outcomes. Returns each run's peaks."""
    return _nominal_stage(config, sea, forecast, now_s, starts, seed, settings or WindowSettings(), simulate,
                          entries, operation)[0]


def nominal_recoveries(config: LaunchConfig, sea: SeaState, forecast: Any, now_s: float,
                       haul_ins_s: Sequence[float], seed: int, settings: Optional[WindowSettings] = None,
                       simulate: Optional[Callable[..., Sequence[Any]]] = None) -> Tuple[List[Any], List[Any]]:
    """:func:`nominal_runs` of recoveries hauled in at ``haul_ins_s``: each run's peaks and its
    own recovery outcome (lift-off, re-contacts, snaps after lift-off; craft/recovery.py)."""
    return _nominal_stage(config, sea, forecast, now_s, haul_ins_s, seed, settings or WindowSettings(),
                          simulate, None, 'recovery')


def member_seeds(settings: WindowSettings, start_s: float) -> List[int]:
    """The ensemble members' seeds for the candidate starting at ``start_s`` (absolute).

    Each member's gusts, random phases and fit-error draw come from one seed, derived from
    (``ensemble_seed + m``, the start in ms): the same start gives the same members in every
    search (a window does not flicker on Monte-Carlo noise), but different candidates get
    independent draws of what is unknown. (Shared draws — one frozen random sea in absolute
    time for every candidate — made the search pick whichever start that fake sea happened
    to be calm at, the same start in every scenario.)"""
    return [_derived_seed(settings.ensemble_seed + m, start_s) for m in range(settings.ensemble_runs)]


def _derived_seed(base: int, start_s: float) -> int:
    start_ms = int(round(start_s * 1000.0)) & 0xFFFFFFFFFFFF
    state = np.random.SeedSequence([int(base), start_ms]).generate_state(1, dtype=np.uint64)[0]
    return int(state >> np.uint64(1))


OPERATIONS = ('launch', 'recovery')


def check_operation(operation: str, source: str, timed_entry: bool) -> None:
    """Raise ValueError unless a window of ``operation`` can be searched on ``source``: a lift
    window needs the radar and no timed entry (a launch option)."""
    if operation not in OPERATIONS:
        raise ValueError(f'operation {operation!r} is not launch or recovery')
    if operation == 'recovery' and (timed_entry or source == 'motion'):
        raise ValueError('a lift window needs the radar and no timed entry: the motion-only forecast '
                         'cannot predict the wave at the craft (MODEL.md §11)')


def search_window(config: LaunchConfig, sea: SeaState, forecast: Any, now_s: float, policy: LimitPolicy, *,
                  settings: Optional[WindowSettings] = None, nominal_seed: int = 1,
                  simulate: Optional[Callable[..., Sequence[Any]]] = None,
                  ensemble_starts: Optional[Sequence[float]] = None, operation: str = 'launch') -> LaunchWindow:
    """The launch window at ``now_s`` (module doc). ``nominal_seed`` seeds the nominal runs'
    gusts (and, motion source, the random splash zone); ``ensemble_starts`` forces which
    candidates get an ensemble (default: now and the best nominal ones).

    ``operation='recovery'``: the lift window (MODEL.md §13.3). The candidates are haul-in
    starts; each candidate's run is the recovery that hooks on ``recovery.hooked_s`` before
    it (:func:`hook_on_s`), judged by the §8 policy as ``predict --operation recovery`` does.
    It needs the radar: the motion-only forecast cannot predict the wave at the craft, which
    is what a lift-off is timed to."""
    started = time.perf_counter()
    settings = settings or WindowSettings()
    design = config.design
    check_operation(operation, 'motion' if isinstance(forecast, MotionForecast) else 'radar',
                    settings.timed_entry)
    n_cand = int(math.floor(settings.horizon_s / settings.candidate_step_s + 1e-9)) + 1
    entries: Optional[List[float]] = None
    hold_height: Optional[float] = None
    if settings.timed_entry:
        # the winch starts now; the candidates are the water-entry times from the earliest a
        # hold allows (no hold) on: what is timed is the splash zone (MODEL.md §11)
        config = config.with_overrides({'sequence': {'timed_entry': True}})
        rao = getattr(forecast, 'rao', None)
        first_entry = earliest_entry_s(config, sea, now_s, rao)
        hold_height = hold_height_m(config, sea, rao)
        entries = [first_entry + k * settings.candidate_step_s for k in range(n_cand)]
        starts = [now_s] * n_cand
    else:
        starts = [now_s + k * settings.candidate_step_s for k in range(n_cand)]
    keys = starts if entries is None else entries   # what tells candidates apart

    def entry_of(i: int) -> Optional[float]:
        return None if entries is None else entries[i]

    predictable = forecast.predictable_s(now_s)
    inside = [predictable > 0.0 and launch_interval_s(config, start, settings, entry_of(i), operation)[1] - now_s
              <= predictable + 1e-9 for i, start in enumerate(starts)]
    # stage 1: nominal runs, all candidates in one call
    nominal, nominal_recovery = _nominal_stage(config, sea, forecast, now_s, starts, nominal_seed, settings,
                                               simulate, entries, operation)
    t_nominal = time.perf_counter() - started
    severity = [run_severity(p, policy, design, operation) for p in nominal]
    grid = record_grid_s(config, starts, settings, entries, operation)
    simulate = _simulator(simulate)
    # stage 2: ensembles for now and the best nominal candidates
    if ensemble_starts is None:
        order = sorted(range(1, len(starts)), key=lambda i: (severity[i], i))
        chosen = [0] + order[:settings.ensemble_candidates]
    else:
        chosen = [int(np.argmin(np.abs(np.array(keys) - s))) for s in ensemble_starts]
        chosen = sorted(set(chosen) | {0})
    n = settings.ensemble_runs
    motions, fields, all_seeds, member_starts, member_entries = [], [], [], [], []
    for i in chosen:
        for s in member_seeds(settings, keys[i]):
            m, w, _ = _inputs(config, forecast, grid, starts[i], s, settings, entry_of(i), operation)
            motions.append(m)
            fields.append(w)
            all_seeds.append(s)
            member_starts.append(starts[i])
            member_entries.append(entry_of(i))
    members, _ = _run_stage(simulate, config, sea, all_seeds, motions, fields, member_starts,
                            None if entries is None else member_entries, operation)
    t_ensemble = time.perf_counter() - started - t_nominal
    results: Dict[int, Tuple[float, float, str, str]] = {}
    for slot, i in enumerate(chosen):
        peaks = members[slot * n:(slot + 1) * n]
        k = sum(run_exceeds(p, policy, design, operation) for p in peaks)
        summary = summarise_ensemble(peaks, policy, design, sea, all_seeds[slot * n:(slot + 1) * n],
                                     operation=operation)
        decision = decide(summary, policy)
        results[i] = (k / n, wilson_upper(k, n, policy.confidence), decision.level, decision.reason)
    candidates = []
    for i, start in enumerate(starts):
        p, upper, level, reason = results.get(i, (None, None, None, ''))
        candidates.append(Candidate(float(start), nominal[i], run_level(nominal[i], policy, design, operation),
                                    severity[i], inside[i], p, upper, level, reason,
                                    n if i in results else 0, entry_of(i), nominal_recovery[i]))
    ranked = sorted(results, key=lambda i: (results[i][0], Level(results[i][2]).severity, i))
    best = ranked[0]
    p_best, _, level_best, _ = results[best]
    p_now, _, level_now, _ = results[0]
    best_start = starts[best]
    best_entry = entry_of(best)
    # what must not pass: the best start, or with a timed entry (the winch starts now) the
    # best water entry, which a live launch holding at its hold height waits for
    passing = best_start if best_entry is None else best_entry
    valid_until = min(passing + settings.start_grace_s, now_s + predictable) \
        if predictable > 0 else now_s
    message = window_message(best_start - now_s, level_best, settings.horizon_s,
                             None if best_entry is None else best_entry - now_s, operation)
    return LaunchWindow(float(now_s), forecast.source, design, float(best_start), p_best, p_now,
                        level_best, level_now, predictable, tuple(candidates), float(valid_until),
                        message, forecast.zones(), settings.horizon_s, time.perf_counter() - started,
                        {'nominal_s': t_nominal, 'ensemble_s': t_ensemble,
                         'nominal_runs': len(starts), 'ensemble_runs': len(all_seeds)},
                        best_entry, hold_height, operation)


def window_message(wait_s: float, level: str, horizon_s: float, entry_in_s: Optional[float] = None,
                   operation: str = 'launch') -> str:
    """One line: 'launch now' / 'wait N s' / 'no window in the next N s' (timed entry:
    'launch now, hold, enter the water in N s'; a lift window: 'haul in now' / 'haul in in
    N s' / 'no lift window in the next N s')."""
    caution = ' (CAUTION)' if level == Level.CAUTION else ''
    if operation == 'recovery':
        if level == Level.NO_GO:
            return f'no lift window in the next {horizon_s:.0f} s'
        return ('haul in now' if wait_s < 0.5 else f'haul in in {wait_s:.0f} s') + caution
    if level == Level.NO_GO:
        return f'no window in the next {horizon_s:.0f} s'
    if entry_in_s is not None:
        return f'launch now, hold, enter the water in {entry_in_s:.0f} s' + caution
    if wait_s < 0.5:
        return 'launch now' + caution
    return f'wait {wait_s:.0f} s' + caution


# ----------------------------------------------------------------------------- staleness

@dataclass(frozen=True)
class WindowStatus:
    stale: bool
    reason: str
    message: str
    input_stale: bool = False     # stale because of the input (an outage), not of the window itself


def input_fault(now_s: float, last_valid_input_s: Optional[float], input_stale_after_s: float,
                source: str = 'radar') -> Optional[str]:
    """The STALE reason when the input is stale at ``now_s`` (no valid radar scan / motion
    sample for more than ``input_stale_after_s``, or none yet), else None."""
    if last_valid_input_s is None or not math.isfinite(now_s):
        return 'STALE: no valid input received'
    age = now_s - last_valid_input_s
    if age > input_stale_after_s:
        return f'STALE: last valid {source} input is {age:.1f} s old (limit {input_stale_after_s:g} s)'
    return None


def window_status(window: Optional[LaunchWindow], now_s: float, last_valid_input_s: Optional[float],
                  input_stale_after_s: float, start_grace_s: float = 5.0,
                  source: Optional[str] = None, operation: str = 'launch') -> WindowStatus:
    """Is ``window`` still good at ``now_s``? STALE when there is none, when the inputs are
    stale (:func:`input_fault`; NaN scans are not valid), when its best start (timed entry:
    its best entry) has passed by more than ``start_grace_s``, when it has aged past its
    predictable zone, or past its ``valid_until_s``. Never a stale "launch now".
    ``operation`` names the window while there is none ('recovery': a lift window)."""
    source = window.source if window is not None else (source or 'input')
    stale_input = input_fault(now_s, last_valid_input_s, input_stale_after_s, source)
    if window is None:
        if stale_input is not None and last_valid_input_s is not None:   # an outage: say so
            return WindowStatus(True, stale_input, 'no window', True)
        what = 'lift' if operation == 'recovery' else 'launch'
        return WindowStatus(True, f'STALE: no {what} window computed yet', 'no window', stale_input is not None)
    if stale_input is not None:
        return WindowStatus(True, stale_input, 'no window', True)
    if window.predictable_s <= 0.0:
        return WindowStatus(True, 'STALE: "now" is outside the predictable zone (statistics only)',
                            'no window')
    if now_s > window.stamp_s + window.predictable_s:
        return WindowStatus(True, f'STALE: window of {window.stamp_s:.1f} s aged past its '
                            f'predictable zone ({window.predictable_s:.0f} s)', 'no window')
    if window.best_entry_s is not None:   # timed entry: the winch starts now, the entry must not pass
        if now_s > window.best_entry_s + start_grace_s:
            return WindowStatus(True, f'STALE: best water entry {window.best_entry_s:.1f} s has passed',
                                'no window')
    elif window.best_start_s is not None and now_s > window.best_start_s + start_grace_s:
        what = 'haul-in' if window.operation == 'recovery' else 'start'
        return WindowStatus(True, f'STALE: best {what} {window.best_start_s:.1f} s has passed',
                            'no window')
    if now_s > window.valid_until_s:
        return WindowStatus(True, f'STALE: window of {window.stamp_s:.1f} s valid until '
                            f'{window.valid_until_s:.1f} s', 'no window')
    return WindowStatus(False, '', current_message(window, now_s))


def current_message(window: LaunchWindow, now_s: float) -> str:
    """:func:`window_message` of ``window`` counted from ``now_s`` (timed entry: the entry too)."""
    entry_in = None if window.best_entry_s is None else window.best_entry_s - now_s
    return window_message((window.best_start_s if window.best_start_s is not None else now_s) - now_s,
                          window.level_best, window.horizon_s, entry_in, window.operation)


class WindowKeeper:
    """The current window and its inputs' freshness, with an injected clock (a node wraps
    this): :meth:`note_input` per scan / motion sample, :meth:`set_window` per search,
    :meth:`status` on a timer.

    ``steady`` (optional): a steady clock, so that a stopped or frozen ROS clock (``/clock``
    under simulated time) cannot hold the input fresh: the input is stale too when no valid
    input arrived for ``input_stale_after_s`` of steady time (the advisor's rule,
    :class:`rescue_craft_sim.settings.freshness.SteadyFreshness`)."""

    def __init__(self, clock: Callable[[], float], input_stale_after_s: float,
                 start_grace_s: float = 5.0, steady: Optional[SteadyClock] = None,
                 source: str = 'radar', operation: str = 'launch') -> None:
        self.clock = clock
        self.steady = SteadyFreshness(steady)
        self.source = source
        self.operation = operation   # 'recovery': a lift window (its STALE says so before its first)
        self.input_stale_after_s = float(input_stale_after_s)
        self.start_grace_s = float(start_grace_s)
        self.window: Optional[LaunchWindow] = None
        self.last_valid_input_s: Optional[float] = None
        self.rejected_inputs = 0

    def note_input(self, stamp_s: float, values: Optional[np.ndarray] = None) -> bool:
        """A scan or sample stamped ``stamp_s``; False (and not counted fresh) if non-finite."""
        ok = math.isfinite(stamp_s) and (values is None or bool(np.all(np.isfinite(values))))
        if not ok:
            self.rejected_inputs += 1
            return False
        if self.last_valid_input_s is None or stamp_s > self.last_valid_input_s:
            self.last_valid_input_s = float(stamp_s)
        self.steady.note()
        return True

    def _steady_fault(self) -> Optional[str]:
        reason = self.steady.stale_reason(self.input_stale_after_s, f'valid {self.source} input')
        return None if reason is None else f'STALE: {reason}'

    def input_fault(self) -> Optional[str]:
        """The STALE reason of stale input now (:func:`input_fault`, or by the steady
        clock), else None."""
        return (input_fault(self.clock(), self.last_valid_input_s, self.input_stale_after_s, self.source)
                or self._steady_fault())

    def set_window(self, window: Optional[LaunchWindow]) -> None:
        self.window = window

    def status(self) -> WindowStatus:
        status = window_status(self.window, self.clock(), self.last_valid_input_s,
                               self.input_stale_after_s, self.start_grace_s, self.source, self.operation)
        steady = None if status.input_stale else self._steady_fault()
        return status if steady is None else WindowStatus(True, steady, 'no window', True)


# ----------------------------------------------------------------------------- live planner

class WindowPlanner:
    """What a ``launch_window`` node wraps: the recent radar scans and FPSO motion, a window
    search on demand, and the fail-safe status with an injected clock (and steady clock).

    :meth:`adopt_scan` / :meth:`add_scan` per radar scan and :meth:`add_motion` per FPSO CoG
    sample validate before any work (``wave_prediction.scan_fault``: shape, size, ranges,
    finite and plausible values, age and future stamps against the receiving clock ``now_s``)
    and count what they refuse in :attr:`rejected` (:data:`SCAN_REJECTIONS`; the newest reason
    in :attr:`last_rejection`); :meth:`plan` (blocking; a node runs it in a worker process on
    :meth:`snapshot`, plain picklable data), :meth:`status` often.
    """

    def __init__(self, config: LaunchConfig, sea: SeaState, clock: Callable[[], float], source: str = 'radar',
                 settings: Optional[WindowSettings] = None, radar_settings: Any = None,
                 prediction_settings: Any = None, motion_settings: Any = None,
                 policy: Optional[LimitPolicy] = None, nominal_seed: int = 1,
                 steady: Optional[SteadyClock] = None, operation: str = 'launch') -> None:
        if source not in ('radar', 'motion'):
            raise ValueError(f'source must be radar or motion, got {source!r}')
        self.settings = settings or WindowSettings()
        check_operation(operation, source, self.settings.timed_entry)
        self.operation = operation   # 'recovery': a lift window (the starts are haul-ins)
        self.config = config
        self.sea = sea
        self.clock = clock
        self.source = source
        self.radar_settings = radar_settings or RadarSettings()
        self.prediction_settings = prediction_settings or PredictionSettings()
        self.motion_settings = motion_settings or MotionPredictionSettings()
        self.policy = policy
        self.nominal_seed = int(nominal_seed)
        self.scans: List[Any] = []
        self.motion: List[np.ndarray] = []           # rows (t, 3 disp, 3 vel, 3 acc)
        self.accepted = 0
        self.rejected: Dict[str, int] = {cause: 0 for cause in SCAN_REJECTIONS}
        self.last_rejection = ''
        stale = (self.settings.radar_stale_after_s if source == 'radar'
                 else self.settings.motion_stale_after_s)
        self.keeper = WindowKeeper(clock, stale, self.settings.start_grace_s, steady, source, operation)

    def take_inputs(self, other: 'WindowPlanner') -> None:
        """Keep what ``other`` (the planner this one replaces after a parameter change, same
        source) held: scans, motion, radar geometry, input freshness and counters."""
        self.scans, self.motion, self.radar_settings = other.scans, other.motion, other.radar_settings
        self.keeper.last_valid_input_s = other.keeper.last_valid_input_s
        self.keeper.steady.last_s = other.keeper.steady.last_s
        self.accepted, self.rejected, self.last_rejection = other.accepted, other.rejected, other.last_rejection

    # inputs -----------------------------------------------------------------------
    def reject(self, cause: str, reason: str) -> None:
        """Count a refused input (``cause`` of :data:`SCAN_REJECTIONS`; ``reason`` one line)."""
        self.rejected[cause] = self.rejected.get(cause, 0) + 1
        self.last_rejection = reason

    def _refused(self, fault: Optional[ScanFault]) -> bool:
        if fault is None:
            return False
        self.reject(fault.cause, fault.reason)
        return True

    def add_scan(self, scan: Any, now_s: Optional[float] = None) -> bool:
        """One radar scan (a :class:`~rescue_craft_sim.sea.wave_radar.RadarScan`) received at
        ``now_s`` (None: no clock to judge its stamp by); False when refused (class doc):
        a refused scan is not held and does not keep the input fresh."""
        newest = self.scans[-1].stamp_s if self.scans else None
        if self._refused(scan_fault(scan, now_s, self.settings.radar_stale_after_s,
                                    self.settings.future_tolerance_s, newest)):
            return False
        if self.source == 'radar':
            self.keeper.note_input(scan.stamp_s)
            self.accepted += 1
        if self.scans and not same_scan_geometry(self.scans[-1], scan):
            self.scans = []   # a polar scan after line scans (or a new sector): one fit takes one kind
        self.scans.append(scan)
        keep = scan.stamp_s - self.prediction_settings.history_s - 1e-9
        self.scans = [s for s in self.scans if s.stamp_s >= keep]
        held = sum(int(s.range_m.size) for s in self.scans)
        cells = sum(int(s.elevation_m.size) for s in self.scans if isinstance(s, PolarScan))
        # bounded memory: the fit itself refuses above MAX_FIT_POINTS (ranges x scans), and the
        # polar scans held stay within MAX_HELD_POLAR_CELLS
        while held > 2 * MAX_FIT_POINTS or cells > MAX_HELD_POLAR_CELLS:
            dropped = self.scans.pop(0)
            held -= int(dropped.range_m.size)
            cells -= int(dropped.elevation_m.size) if isinstance(dropped, PolarScan) else 0
        return True

    def adopt_scan(self, scan: Any, now_s: Optional[float] = None) -> bool:
        """:meth:`add_scan` for a receiver that knows the radar only by its scans (a node, the
        replay harness): the geometry (r_min, range, spacing) is read from the accepted scan,
        the scan period from the shortest interval between the scans held (a dropped scan
        only lengthens one interval), so "need N scans" counts what this radar sends."""
        if not self.add_scan(scan, now_s):
            return False
        ranges = scan.range_m
        settings = self.radar_settings
        if settings.ranges_m.size != ranges.size or settings.r_min_m != ranges[0]:
            settings = RadarSettings(settings.scan_period_s, float(ranges[-1]), float(ranges[0]),
                                     float(ranges[1] - ranges[0]), 0.0)
        if isinstance(scan, PolarScan):   # the sector as scanned: its step and half-width about the centre
            settings = dataclasses.replace(settings, scan='polar', **polar_sector_of(scan))
        steps = np.diff([s.stamp_s for s in self.scans])
        steps = steps[steps > 1e-6]
        if steps.size and abs(float(np.min(steps)) - settings.scan_period_s) > 1e-6:
            settings = dataclasses.replace(settings, scan_period_s=float(np.min(steps)))
        self.radar_settings = settings
        return True

    def add_motion(self, t_s: float, displacement: Any, velocity: Any, acceleration: Any,
                   now_s: Optional[float] = None) -> bool:
        """One FPSO CoG sample received at ``now_s`` (None: no clock yet); refused (False,
        counted) when not finite, stamped more than ``future_tolerance_s`` ahead of the clock,
        or not after the newest sample held."""
        row = np.concatenate([[t_s], np.ravel(displacement), np.ravel(velocity), np.ravel(acceleration)])
        fault = None
        future = future_stamp_problem(t_s, now_s, self.settings.future_tolerance_s)
        if row.size != 10 or not bool(np.all(np.isfinite(row))):
            fault = ScanFault('non_finite', 'fpso motion: a non-finite value or a wrong shape')
        elif future is not None:
            fault = ScanFault('future_stamp', f'fpso motion: {future}')
        elif self.motion and t_s <= self.motion[-1][0]:
            fault = ScanFault('out_of_order', f'fpso motion: stamp {t_s:.6f} s not after the newest held')
        if self._refused(fault):
            return False
        if self.source == 'motion':
            self.keeper.note_input(t_s)
            self.accepted += 1
        self.motion.append(row)
        while self.motion and t_s - self.motion[0][0] > self.motion_settings.history_s:
            self.motion.pop(0)
        return True

    # outputs ----------------------------------------------------------------------
    def snapshot(self) -> 'PlanInputs':
        """Everything a search needs, as plain picklable data (for a worker process)."""
        return PlanInputs(self.config, self.sea, self.source, self.settings, self.radar_settings,
                          self.prediction_settings, self.motion_settings, self.policy,
                          self.nominal_seed, list(self.scans), [row.copy() for row in self.motion],
                          self.operation)

    def plan(self, now_s: Optional[float] = None) -> LaunchWindow:
        """Search the window at ``now_s`` (default the clock) on the inputs held; raises
        ValueError when they cannot support one (no valid scan, too short a history)."""
        return plan_window(self.snapshot(), self.clock() if now_s is None else float(now_s))

    def set_window(self, window: Optional[LaunchWindow]) -> None:
        self.keeper.set_window(window)

    def history_shortfall(self) -> str:
        """'' when the inputs held can support a search, else why not (radar: too few scans
        for the fit's history, e.g. in the first 120 s after the radar starts)."""
        if self.source != 'radar':
            return ''
        try:
            check_radar_history(self.scans, self.radar_settings.scan_period_s,
                                self.prediction_settings.history_s)
        except RadarHistoryError as error:
            return str(error)
        return ''

    def input_fault(self) -> Optional[str]:
        """The STALE reason when the input is stale now (steady clock included), else None."""
        return self.keeper.input_fault()

    def status(self) -> WindowStatus:
        status = self.keeper.status()
        if self.keeper.window is None and status.stale and not status.input_stale:
            shortfall = self.history_shortfall()
            if shortfall and self.keeper.last_valid_input_s is not None:
                return WindowStatus(True, f'STALE: {shortfall}', 'no window')
        return status


MAX_HELD_POLAR_CELLS = 64 * MAX_POLAR_SCAN_CELLS
"""Bound on the polar cells a planner holds (16 MiB of elevations): a 120 s history of the
largest polar scans (49 of them at 2.5 s) fits; older scans are let go beyond it."""


def same_scan_geometry(held: Any, scan: Any) -> bool:
    """Whether ``scan`` may join a history ending with ``held``: line scans always (as before
    the polar scan), polar scans when they share ranges, azimuths and centre (one fit)."""
    if isinstance(held, PolarScan) != isinstance(scan, PolarScan):
        return False
    if not isinstance(scan, PolarScan):
        return True
    return (held.centre_deg == scan.centre_deg and np.array_equal(held.azimuth_deg, scan.azimuth_deg)
            and np.array_equal(held.range_m, scan.range_m))


def polar_sector_of(scan: PolarScan) -> Dict[str, float]:
    """The radar settings of a (valid) polar scan's sector: ``azimuth_step_deg`` and
    ``sector_half_width_deg`` (180 for the full circle, else the narrower side of the centre)."""
    azimuths = scan.azimuth_deg
    step = float(azimuths[1] - azimuths[0])
    full = azimuths.size * step >= 360.0 - 1e-6
    half = 180.0 if full else min(scan.centre_deg - float(azimuths[0]), float(azimuths[-1]) - scan.centre_deg)
    return {'azimuth_step_deg': step, 'sector_half_width_deg': half}


NODE_WINDOW_KEYS = ('horizon_s', 'candidate_step_s', 'ensemble_runs', 'ensemble_candidates', 'timed_entry')


def node_planner(config: LaunchConfig, sea: SeaState, clock: Callable[[], float], source: str, seed: int,
                 values: Optional[Dict[str, Any]] = None, history_s: Optional[float] = None,
                 steady: Optional[SteadyClock] = None, operation: str = 'launch',
                 fit: Optional[str] = None) -> WindowPlanner:
    """The planner the ``launch_window`` node runs (and the replay harness, from a bag's
    ``window_settings``): config/launch_window.yaml with the node's window parameters
    (``values``, keys :data:`NODE_WINDOW_KEYS`) and fit history ``history_s``; ``steady``
    the node's steady clock (:class:`WindowKeeper`); ``operation`` 'recovery': the lift
    window; ``fit`` the fit of polar scans (``directional`` or ``long-crested``; None: the
    configured one)."""
    overrides = {k: v for k, v in (values or {}).items() if k in NODE_WINDOW_KEYS}
    settings = load_window_settings(overrides=overrides or None)
    prediction = load_prediction_settings()
    if history_s is not None:
        prediction = dataclasses.replace(prediction, history_s=float(history_s))
    if fit is not None:
        prediction = dataclasses.replace(prediction, fit=str(fit))
    return WindowPlanner(config, sea, clock, source, settings, prediction_settings=prediction,
                         nominal_seed=int(seed), steady=steady, operation=operation)


@dataclass(frozen=True)
class PlanInputs:
    """A planner's inputs as plain data (see :meth:`WindowPlanner.snapshot`)."""

    config: LaunchConfig
    sea: SeaState
    source: str
    settings: WindowSettings
    radar_settings: Any
    prediction_settings: Any
    motion_settings: Any
    policy: Optional[LimitPolicy]
    nominal_seed: int
    scans: List[Any]
    motion: List[np.ndarray]
    operation: str = 'launch'


def forecast_from(inputs: PlanInputs) -> Any:
    """The forecast of ``inputs.source`` from the inputs held. Line scans (and the motion
    source) forecast a long-crested beam sea, so they take the beam RAO table (a six-DoF
    ``rao_file`` is refused in one line); polar scans (MODEL.md §12.6) get the fit of
    ``prediction_settings.fit`` (:func:`~rescue_craft_sim.windows.directional_fit.polar_forecast`,
    told the sea's directions by ``config.waves``) and the FPSO's motion through the table
    that covers the fitted directions (:func:`~rescue_craft_sim.vessel.fpso_motion.fpso_rao_for`),
    as ``rescue-craft-sim window`` does."""
    rao = inputs.config.rao
    radar = inputs.source == 'radar'
    if radar:
        check_radar_history(inputs.scans, inputs.radar_settings.scan_period_s,
                            inputs.prediction_settings.history_s)
    if radar and isinstance(inputs.scans[-1], PolarScan):
        config = inputs.config
        fit = polar_forecast(inputs.scans, inputs.radar_settings, inputs.sea, inputs.prediction_settings,
                             config.waves)
        if not (fit.field.is_beam and isinstance(rao, RaoTable)):
            rao = fpso_rao_for(config.fpso, fit.field, config.folder)
        return RadarForecast(fit, rao, inputs.sea, config.waves, config.fpso)
    if not isinstance(rao, RaoTable):
        raise ParameterError(f'launch window: fpso.rao_file {inputs.config.fpso.rao_file} is a six-DoF table; '
                             'the window forecasts a beam sea from line scans and needs the beam table (rao_file '
                             'of config/fpso.yaml; polar scans take either)')
    if radar:
        fit = fit_scans(inputs.scans, inputs.radar_settings, inputs.prediction_settings,
                        inputs.config.waves)
        return RadarForecast(fit, rao, inputs.sea, inputs.config.waves, inputs.config.fpso)
    data = np.array(inputs.motion)
    if data.shape[0] < 2:
        raise ValueError('motion prediction: no motion history')
    motion = RigidMotion(data[:, 0], data[:, 1:4].T.copy(), data[:, 4:7].T.copy(), data[:, 7:10].T.copy())
    return MotionForecast(fit_motion_forecaster(motion, settings=inputs.motion_settings), rao,
                          inputs.sea, inputs.config.waves, inputs.settings.blend_s)


def plan_window(inputs: PlanInputs, now_s: float) -> LaunchWindow:
    """One window search at ``now_s`` on a planner's snapshot (runs in a worker process); its
    ``timings`` hold the wall time of the fit (``fit_s``) and of the search (``search_s``)."""
    started = time.perf_counter()
    forecast = forecast_from(inputs)
    fitted = time.perf_counter()
    window = search_window(inputs.config, inputs.sea, forecast, now_s,
                           inputs.policy or load_limit_policy(), settings=inputs.settings,
                           nominal_seed=inputs.nominal_seed, operation=inputs.operation)
    timings = {'fit_s': round(fitted - started, 3), 'search_s': round(time.perf_counter() - fitted, 3)}
    return dataclasses.replace(window, timings={**window.timings, **timings})
