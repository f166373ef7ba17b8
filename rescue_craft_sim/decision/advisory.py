"""The launch advisory: GO / CAUTION / NO-GO / STALE, its decision logic and the live advisor.

Decision rule (docs/decision.md has the truth table):

1. No fresh valid motion data (none yet, or the newest valid sample older than
   ``stale_after_s``), or a forced measured prediction whose window is still too short
   → **STALE**.
2. Non-stationary measured window, an ensemble that raised, any failed run (diverged,
   no water contact, non-finite peaks) or no valid run → **NO-GO**, the reason says which.
3. Otherwise each criterion of the policy is judged on the ensemble: NO-GO when the Wilson
   upper bound of P(reaching its NO-GO level) is >= ``nogo_probability``; CAUTION when
   that of P(reaching its CAUTION level) is >= ``caution_probability``; the advisory is the
   worst over criteria. Ties (bound equal to the trigger, peak equal to a level) go to the
   worse outcome.
4. The limiting criterion is the one with the worst outcome whose bound is largest relative
   to its trigger (first in the policy's order on a tie); for GO it is the criterion
   closest to its CAUTION (or NO-GO) trigger.
5. Fewer valid runs than a GO needs at the policy's trigger and confidence (25 at 10 % /
   95 %): never GO, and the reason says "ensemble too small" instead of naming a criterion
   that no run reached.

Every value in :attr:`Advisory.values` is a string (they go into diagnostic_msgs/KeyValue).
The advisory never contains wall-clock figures, so the same inputs give the same advisory
(bag replays compare them exactly); the computing time is kept in ``wall_time_s`` apart.
"""
from __future__ import annotations

import math
import copy
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Dict, Optional, Sequence, Tuple

import numpy as np

from rescue_craft_sim import MODEL_VERSION
from rescue_craft_sim.settings.config_io import choice, config_dir, flag, from_mapping, integer, load_yaml, num
from rescue_craft_sim.settings.freshness import FUTURE_TOLERANCE_S, MAX_FUTURE_TOLERANCE_S, SteadyClock
from rescue_craft_sim.decision.motion_window import MotionWindow
from rescue_craft_sim.vessel.plausibility import MotionBounds
from rescue_craft_sim.decision.levels import LEVELS, Level, worst  # noqa: F401 - LEVELS re-exported
from rescue_craft_sim.decision.limits import LimitPolicy, format_value, load_limit_policy
from rescue_craft_sim.decision.prediction import (CriterionProbability, EnsemblePrediction, ensemble_seeds,
                                                  policy_minimum_runs_for_go, predict_launch, wilson_upper)
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.vessel.spectral_estimate import (CHANNELS, DEFAULT_STATIONARITY_FLOOR_STD,
                                                       estimate_motion_spectrum, spectrum_summary, stationarity_ratio,
                                                       synthesise_motions)

if TYPE_CHECKING:   # annotations only: no import at run time
    from rescue_craft_sim.craft.parameters import LaunchConfig

FAIL_SAFE_S = 2.0   # ARCHITECTURE.md: STALE within 2 s of the last valid sample
SOURCE_CHOICES = ('auto', 'sea_state', 'measured')


@dataclass(frozen=True)
class Advisory:
    """One advisory. ``level`` GO / CAUTION / NO-GO / STALE; ``reason`` one human line;
    ``values`` machine-readable strings; ``stamp_s`` the (ROS or simulated) time it is for."""

    level: str
    reason: str
    values: Dict[str, str]
    stamp_s: float
    wall_time_s: float = field(default=0.0, compare=False)
    prediction: Any = field(default=None, compare=False, repr=False)
    """The ensemble it was decided from, without the per-run peaks (None: no ensemble, e.g.
    STALE or a failed prediction): what its decision record is written from."""

    def __post_init__(self) -> None:
        if self.level not in LEVELS:
            raise ValueError(f'advisory level must be one of {", ".join(LEVELS)}, got {self.level!r}')
        bad = [k for k, v in self.values.items() if not isinstance(k, str) or not isinstance(v, str)]
        if bad:
            raise TypeError(f'advisory values must be str -> str; offending key {bad[0]!r}')

    @property
    def is_go(self) -> bool:
        return self.level == Level.GO

    def status_values(self) -> Dict[str, str]:
        """The key/values a published advisory carries: :attr:`values` plus ``level`` and
        ``stamp_s`` (:func:`stamp_text`), so a consumer that reads only key/values has
        everything (the node's DiagnosticStatus, the replay's record of it)."""
        values = dict(self.values)
        values.setdefault('level', str(self.level))
        values.setdefault('stamp_s', stamp_text(self.stamp_s))
        return values


def stamp_text(t_s: float) -> str:
    """An absolute time (s, ROS time) as a KeyValue carries it: to the microsecond. A
    wall-clock time (~1.8e9 s) in the 6 significant digits of the other figures would lose
    whole hours."""
    return f'{float(t_s):.6f}'


@dataclass(frozen=True)
class AdvisorSettings:
    """Prediction settings of the live advisor (config/advisor.yaml)."""

    n_runs: int = integer(400, 'ensemble size (docs/decision.md §4: sized to the freshness budget)', lo=1, hi=100_000)
    seed: int = integer(1, 'first seed of the ensemble', lo=0)
    period_s: float = num(30.0, 's', 'node timer', lo=0.0, lo_exclusive=True, hi=3600.0)
    source: str = choice('auto', SOURCE_CHOICES, 'which input the prediction uses')
    min_window_s: float = num(1200.0, 's', '20 min for a sound spectral estimate', lo=0.0,
                              lo_exclusive=True)
    max_window_s: float = num(1800.0, 's', 'rolling window kept', lo=0.0, lo_exclusive=True)
    stale_after_s: float = num(1.8, 's', 'STALE when the newest valid sample is older (fail-safe: '
                               'stale_after_s + check_period_s <= 2 s)', lo=0.0, lo_exclusive=True,
                               hi=FAIL_SAFE_S, read_only=True)
    check_period_s: float = num(0.1, 's', 'staleness check period', lo=0.01, hi=1.0, read_only=True)
    future_tolerance_s: float = num(FUTURE_TOLERANCE_S, 's', 'a sample stamped further ahead of the clock '
                                    'is rejected', lo=0.0, hi=MAX_FUTURE_TOLERANCE_S, read_only=True)
    max_gap_s: float = num(1.0, 's', 'a longer gap restarts the window', lo=0.0, lo_exclusive=True)
    stationarity_factor: float = num(2.0, '-', 'variance ratio of the halves', lo=1.0,
                                     lo_exclusive=True)
    welch_segment_s: float = num(256.0, 's', 'Welch segment', lo=1.0)
    resample_rate_hz: float = num(4.0, 'Hz', 'estimate sample rate', lo=0.1)
    band_min_hz: float = num(0.02, 'Hz', 'FPSO first-order band', lo=0.0)
    band_max_hz: float = num(0.5, 'Hz', 'FPSO first-order band', lo=0.0, lo_exclusive=True)
    keep_mean_offset: bool = flag(True, 'add the window mean (static heel) to the synthesis')
    workers: int = integer(0, '0 = all cores', lo=0, hi=1024)

    def __post_init__(self) -> None:
        from rescue_craft_sim.settings.config_io import ParameterError
        if self.stale_after_s + self.check_period_s > FAIL_SAFE_S + 1e-9:
            raise ParameterError(f'advisor: stale_after_s + check_period_s = '
                                 f'{self.stale_after_s + self.check_period_s:g} s must be <= {FAIL_SAFE_S:g} s '
                                 '(STALE within 2 s of the last valid sample)')
        if self.max_window_s < self.min_window_s:
            raise ParameterError('advisor: max_window_s must be >= min_window_s')
        if self.band_max_hz <= self.band_min_hz or self.band_max_hz > 0.5 * self.resample_rate_hz:
            raise ParameterError('advisor: need band_min_hz < band_max_hz <= resample_rate_hz / 2')


def load_advisor_settings(path: Optional[Path | str] = None,
                          overrides: Optional[Dict[str, Any]] = None) -> AdvisorSettings:
    """Settings from ``path`` (default config/advisor.yaml), then ``overrides`` (validated)."""
    path = Path(path) if path is not None else config_dir() / 'advisor.yaml'
    settings = from_mapping(AdvisorSettings, load_yaml(path), str(path))
    if overrides:
        settings = from_mapping(AdvisorSettings, overrides, 'advisor overrides', partial=True, base=settings)
    return settings


# --------------------------------------------------------------------------- decision

@dataclass(frozen=True)
class Decision:
    level: str
    reason: str
    limiting: Optional[str]
    ensemble_too_small: bool = False
    """True when no GO was possible with this many valid runs (see :func:`decide`)."""


PROBABILITY_DECIMALS = 1
"""Decimals of a probability shown in per cent, everywhere (advisory reasons, bridge page, console)."""


def format_probability(p: Optional[float]) -> str:
    """A probability (0..1) as every display writes it: per cent, :data:`PROBABILITY_DECIMALS`
    decimals (``0.118`` -> ``'11.8 %'``); ``'n/a'`` when unknown."""
    return 'n/a' if p is None or not math.isfinite(p) else f'{100.0 * p:.{PROBABILITY_DECIMALS}f} %'


def format_confidence(confidence: Optional[float]) -> str:
    """The confidence level of the bounds (a setting, 0..1) in whole per cent (``'95 %'``)."""
    return 'n/a' if confidence is None or not math.isfinite(confidence) else f'{100.0 * confidence:.0f} %'


_pct = format_probability


def _risk(item: CriterionProbability, policy: LimitPolicy, outcome: str) -> float:
    """How close a criterion is to triggering ``outcome`` (bound / trigger; 0 if it cannot)."""
    if outcome == Level.NO_GO:
        return item.p_upper / policy.nogo_probability if item.threshold is not None else 0.0
    if item.caution_threshold is None:
        return _risk(item, policy, Level.NO_GO)
    return item.p_caution_upper / policy.caution_probability


def _uses_caution(item: CriterionProbability, outcome: str) -> bool:
    """Whether ``outcome`` of this criterion is about its CAUTION level (else its NO-GO level)."""
    return outcome == Level.CAUTION or (outcome == Level.GO and item.caution_threshold is not None)


def _exceedances(item: CriterionProbability, outcome: str) -> int:
    """Runs that reached the level ``outcome`` is about (the evidence behind it)."""
    return item.n_caution if _uses_caution(item, outcome) else item.n_exceed


def _criterion_sentence(item: CriterionProbability, policy: LimitPolicy, outcome: str,
                        n_valid: int) -> str:
    caution = _uses_caution(item, outcome)
    threshold = item.caution_threshold if caution else item.threshold
    # the limiting criterion of an outcome has that outcome's level (formatting None would raise)
    assert threshold is not None, f'{item.name} has no {Level.CAUTION if caution else Level.NO_GO} threshold'
    count, p, upper = ((item.n_caution, item.p_caution, item.p_caution_upper) if caution
                       else (item.n_exceed, item.p_exceed, item.p_upper))
    trigger = policy.caution_probability if caution else policy.nogo_probability
    relation = 'at or below' if item.sense == 'below' else 'reaching'
    return (f'{item.name} ({item.description}) {relation} {format_value(threshold, item.unit)} in '
            f'{count} of {n_valid} runs: P = {_pct(p)}, upper bound {_pct(upper)} at '
            f'{format_confidence(policy.confidence)} confidence '
            f'{">=" if upper >= trigger else "<"} {_pct(trigger)} trigger')


def _binding_trigger(policy: LimitPolicy, design: Optional[str]) -> float:
    """The trigger that sets :func:`policy_minimum_runs_for_go` (the smallest one in use)."""
    used = [policy.caution_probability for c in policy.for_design(design) if c.caution_threshold is not None]
    used += [policy.nogo_probability for c in policy.for_design(design) if c.nogo_threshold is not None]
    return min(used, default=policy.nogo_probability)


def _too_small_sentence(prediction: EnsemblePrediction, policy: LimitPolicy, n_min: int) -> str:
    n = prediction.n_valid
    trigger = _binding_trigger(policy, prediction.design)
    return (f'ensemble too small: {n} valid runs, a GO needs at least {n_min} (0 exceedances in {n} '
            f'runs still give an upper bound of {_pct(wilson_upper(0, n, policy.confidence))} at '
            f'{format_confidence(policy.confidence)} confidence >= {_pct(trigger)} trigger)')


def decide(prediction: EnsemblePrediction, policy: LimitPolicy) -> Decision:
    """GO / CAUTION / NO-GO for one completed (or failed) ensemble, with the reason.

    When the ensemble holds fewer valid runs than :func:`policy_minimum_runs_for_go`, no GO is
    possible whatever the runs show: the reason then says "ensemble too small" (with n and
    the minimum), and names a criterion only if runs actually reached its level. An ensemble
    stopped once its NO-GO was settled (:func:`~rescue_craft_sim.decision.prediction.predict_curtailed`)
    says after how many of its planned runs.
    """
    decision = _decide(prediction, policy)
    if not prediction.curtailed:
        return decision
    rest = prediction.planned_runs - prediction.n_runs
    return replace(decision, reason=f'{decision.reason}; settled after {prediction.n_runs} of '
                                    f'{prediction.planned_runs} runs (the other {rest} cannot make it better)')


def _decide(prediction: EnsemblePrediction, policy: LimitPolicy) -> Decision:
    if prediction.error is not None:
        return Decision(Level.NO_GO, f'NO-GO: prediction failed ({prediction.error}); no valid result', None)
    if prediction.failures:
        first = prediction.failures[0]
        n_failed = sum(1 for f in prediction.failures if f.seed >= 0) or len(prediction.failures)
        return Decision(Level.NO_GO, f'NO-GO: {n_failed} of {prediction.n_runs} runs failed '
                        f'(seed {first.seed}: {first.status}, {first.reason}); prediction not valid', None)
    if prediction.n_valid == 0 or not prediction.criteria:
        return Decision(Level.NO_GO, 'NO-GO: the ensemble produced no valid run', None)
    items = list(prediction.criteria.values())
    level = worst(item.outcome for item in items)
    ranked = [item for item in items if item.outcome == level]
    n_min = policy_minimum_runs_for_go(policy, prediction.design)
    if prediction.n_valid < n_min:
        small = _too_small_sentence(prediction, policy, n_min)
        level = Level.NO_GO if level == Level.GO else level  # fail safe; the bound makes it so anyway
        evidence = [item for item in ranked if _exceedances(item, level) > 0]
        if not evidence:  # 0 of n names nothing: the size of the ensemble drives the outcome
            return Decision(level, f'{level}: {small}', None, True)
        limiting = max(evidence, key=lambda item: _risk(item, policy, level))
        sentence = _criterion_sentence(limiting, policy, level, prediction.n_valid)
        return Decision(level, f'{level}: {sentence}; {small}', limiting.name, True)
    limiting = max(ranked, key=lambda item: _risk(item, policy, level))  # first wins ties
    sentence = _criterion_sentence(limiting, policy, level, prediction.n_valid)
    if level == Level.GO:
        return Decision(Level.GO, f'GO: highest risk {sentence}', limiting.name)
    return Decision(level, f'{level}: {sentence}', limiting.name)


def _number(value: Optional[float], fmt: str = '.6g') -> str:
    if value is None:
        return 'none'
    return 'nan' if not math.isfinite(value) else format(value, fmt)


def prediction_values(prediction: EnsemblePrediction, policy: LimitPolicy) -> Dict[str, str]:
    """Machine-readable values of a prediction: every criterion's probabilities, bounds,
    thresholds and P50/P90, the ensemble and its inputs."""
    sea = prediction.sea
    n_min = policy_minimum_runs_for_go(policy, prediction.design)
    values = {
        'design': prediction.design, 'model_version': MODEL_VERSION, 'source': prediction.source,
        'n_runs': str(prediction.n_runs), 'n_valid': str(prediction.n_valid),
        'n_failed': str(prediction.n_runs - prediction.n_valid),
        'seeds': (f'{prediction.seeds[0]}..{prediction.seeds[-1]}' if prediction.seeds else ''),
        'sea_state': sea.name, 'hs_m': _number(sea.hs_m), 'tp_s': _number(sea.tp_s),
        'spectrum': sea.spectrum, 'wind_mean_kn': _number(sea.wind_mean_kn),
        'wind_std_kn': _number(sea.wind_std_kn), 'confidence': _number(policy.confidence),
        'caution_probability': _number(policy.caution_probability),
        'nogo_probability': _number(policy.nogo_probability),
        'limit_policy': policy.name or policy.source,
        'min_runs_for_go': str(n_min),
        'ensemble_too_small': 'true' if prediction.n_valid < n_min else 'false',
    }
    if prediction.error is not None:
        values['error'] = prediction.error
    if prediction.curtailed:
        values['planned_runs'] = str(prediction.planned_runs)
    if prediction.failures:
        values['failures'] = '; '.join(f'seed {f.seed}: {f.status} ({f.reason})'
                                       for f in prediction.failures[:5])
    for name, item in prediction.criteria.items():
        values[f'{name}.p_exceed'] = _number(item.p_exceed, '.4f')
        values[f'{name}.p_upper'] = _number(item.p_upper, '.4f')
        values[f'{name}.threshold'] = _number(item.threshold)
        values[f'{name}.caution_p_exceed'] = _number(item.p_caution, '.4f')
        values[f'{name}.caution_p_upper'] = _number(item.p_caution_upper, '.4f')
        values[f'{name}.caution_threshold'] = _number(item.caution_threshold)
        values[f'{name}.p50'] = _number(item.p50)
        values[f'{name}.p90'] = _number(item.p90)
        values[f'{name}.unit'] = item.unit
        values[f'{name}.outcome'] = item.outcome
    for quantity, peak in prediction.reported.items():  # reported, not judged
        values[f'reported.{quantity}.p50'] = _number(peak.p50)
        values[f'reported.{quantity}.p90'] = _number(peak.p90)
        values[f'reported.{quantity}.max'] = _number(peak.max)
        values[f'reported.{quantity}.unit'] = peak.unit
    return values


def advisory_from_prediction(prediction: EnsemblePrediction, policy: LimitPolicy, stamp_s: float,
                             extra_values: Optional[Dict[str, str]] = None) -> Advisory:
    decision = decide(prediction, policy)
    values = prediction_values(prediction, policy)
    values['level'] = decision.level
    values['limiting_criterion'] = decision.limiting or 'none'
    values.update(extra_values or {})
    return Advisory(decision.level, decision.reason, values, float(stamp_s), prediction.wall_time_s,
                    prediction=replace(prediction, peaks=()))   # the peaks: large, and no record shows them


# --------------------------------------------------------------------------- live advisor

def motion_window_for(settings: 'AdvisorSettings', bounds: Optional[MotionBounds] = None,
                      steady_clock: Optional[SteadyClock] = None) -> MotionWindow:
    """The window ``settings`` describe; ``bounds`` default to config/plausibility.yaml;
    ``steady_clock`` see :class:`MotionWindow`."""
    window = MotionWindow(settings.max_window_s, settings.max_gap_s, settings.stale_after_s, bounds=bounds,
                          steady_clock=steady_clock)
    configure_motion_window(window, settings)
    return window


def configure_motion_window(window: MotionWindow, settings: 'AdvisorSettings') -> None:
    if window.max_window_s != settings.max_window_s:
        window.resize(settings.max_window_s)
    window.max_gap_s = settings.max_gap_s
    window.stale_after_s = settings.stale_after_s
    window.future_tolerance_s = settings.future_tolerance_s


class LaunchAdvisor:
    """Orchestration: a :class:`MotionWindow` of FPSO CoG motion → Monte-Carlo prediction
    (measured-window spectrum or sea state) → advisory.

    The ROS node and the replay harness wrap exactly this (with
    :class:`rescue_craft_sim.live.stages.AdvisoryPublication` deciding what is published):
    :meth:`add_motion` per sample, :meth:`check_stale` often, :meth:`predict` on a timer.
    ``steady_clock``: the node's monotonic clock (staleness also by steady time, whatever
    /clock does); None in the harness.
    """

    def __init__(self, settings: Optional[AdvisorSettings], sea: SeaState, design: str,
                 launch_config: Optional[LaunchConfig] = None, policy: Optional[LimitPolicy] = None,
                 simulate: Optional[Callable[..., Sequence[Any]]] = None,
                 bounds: Optional[MotionBounds] = None, steady_clock: Optional[SteadyClock] = None) -> None:
        self.simulate = simulate  # None: rescue_craft_sim.craft.simulation.simulate_ensemble (tests pass a stand-in)
        self._settings = settings or load_advisor_settings()
        self.design = design
        self.policy = policy or load_limit_policy()
        self._launch_config = launch_config
        self.sea = sea
        self.motion = motion_window_for(self._settings, bounds, steady_clock)
        self.last_advisory: Optional[Advisory] = None

    # inputs -----------------------------------------------------------------
    @property
    def settings(self) -> AdvisorSettings:
        return self._settings

    @settings.setter
    def settings(self, settings: AdvisorSettings) -> None:
        """New settings; the window keeps its samples and counters."""
        self._settings = settings
        configure_motion_window(self.motion, settings)

    @property
    def launch_config(self) -> Any:
        if self._launch_config is None:
            from rescue_craft_sim.craft.parameters import load_launch_config
            self._launch_config = load_launch_config(self.design)
        return self._launch_config

    def set_launch_config(self, config: LaunchConfig) -> None:
        """A new launch model (the sea's directions after a turn) for the next prediction; the
        window keeps its samples (a changed motion in it is the stationarity check's to judge)."""
        self._launch_config = config

    def set_sea_state(self, sea: SeaState) -> None:
        """The sea state (as an operator or wave radar gives it) for the next prediction."""
        if not isinstance(sea, SeaState):
            raise TypeError(f'set_sea_state needs a SeaState, got {type(sea).__name__}')
        self.sea = sea

    # the window's counters, read by the nodes, the harness and the tests
    accepted = property(lambda self: self.motion.accepted)
    rejected_non_finite = property(lambda self: self.motion.rejected['non_finite'])
    rejected_out_of_order = property(lambda self: self.motion.rejected['out_of_order'])
    window_restarts = property(lambda self: self.motion.window_restarts)
    last_valid_stamp_s = property(lambda self: self.motion.last_valid_stamp_s)
    window_s = property(lambda self: self.motion.window_s)

    @property
    def rejected(self) -> Dict[str, int]:
        return dict(self.motion.rejected)

    def add_motion(self, t_s: float, displacement: 'Sequence[float] | np.ndarray',
                   velocity: 'Sequence[float] | np.ndarray', acceleration: 'Sequence[float] | np.ndarray',
                   now_s: Optional[float] = None) -> bool:
        """One FPSO CoG sample (sway m, heave m, roll rad and their rates); ``now_s`` the
        receiving clock. False (counted) when the window rejects it (:class:`MotionWindow`)."""
        return self.motion.add(t_s, displacement, velocity, acceleration, now_s)

    def window(self) -> Tuple[np.ndarray, np.ndarray]:
        """(time_s (n,), displacement (3, n)) of the window held."""
        return self.motion.arrays()

    def snapshot(self) -> 'LaunchAdvisor':
        """A copy whose window later samples cannot change (a prediction in another process)."""
        clone = copy.copy(self)
        clone.motion = self.motion.snapshot()
        return clone

    # outputs ----------------------------------------------------------------
    def input_values(self, now_s: float) -> Dict[str, str]:
        """The values of every advisory this advisor makes: the input counters and context."""
        values = self.motion.input_values(now_s, {'min_window_s': _number(self.settings.min_window_s)})
        values.update({'design': self.design, 'model_version': MODEL_VERSION, 'sea_state': self.sea.name})
        return values

    def placeholder_values(self, now_s: float) -> Dict[str, str]:
        """The values of an advisory the publication policy makes (placeholder, shutdown)."""
        values = {'level': Level.STALE.value}
        values.update(self.motion.input_values(now_s))
        values.update({'design': self.design, 'sea_state': self.sea.name})
        return values

    _input_values = input_values

    def _advisory(self, level: str, reason: str, now_s: float, extra: Optional[Dict[str, str]] = None) -> Advisory:
        values = self._input_values(now_s)
        values.update(extra or {})
        values['level'] = level
        advisory = Advisory(level, reason, values, float(now_s))
        self.last_advisory = advisory
        return advisory

    def check_stale(self, now_s: float) -> Optional[Advisory]:
        """A STALE advisory when there is no fresh valid motion sample at ``now_s``, else None."""
        reason = self.motion.stale_reason(now_s)
        return None if reason is None else self._advisory(Level.STALE, reason, now_s)

    def choose_source(self, source: Optional[str] = None) -> str:
        """'sea_state' or 'measured_window' for the next prediction (see the class doc)."""
        wanted = source or self.settings.source
        if wanted not in SOURCE_CHOICES:
            raise ValueError(f'source must be one of {SOURCE_CHOICES}, got {wanted!r}')
        if wanted == 'sea_state':
            return 'sea_state'
        if wanted == 'measured' or self.window_s >= self.settings.min_window_s:
            return 'measured_window'
        return 'sea_state'

    def _measured_motions(self, seeds: Sequence[int]) -> Tuple[Any, ...]:
        """(base motions, extra values) synthesised from the window, or raises
        :class:`NonStationaryWindow`."""
        t, x = self.window()
        ratio = stationarity_ratio(x, DEFAULT_STATIONARITY_FLOOR_STD)
        extra = {f'stationarity_{name}': f'{r:.3f}' for name, r in zip(CHANNELS, ratio)}
        extra['stationarity_factor'] = _number(self.settings.stationarity_factor)
        worst = int(np.argmax(ratio))
        if ratio[worst] > self.settings.stationarity_factor:
            raise NonStationaryWindow(
                f'NO-GO: measured FPSO motion is not stationary ({CHANNELS[worst]} variance differs '
                f'x{ratio[worst]:.2f} between the halves of the {self.window_s:.0f} s window, '
                f'limit x{self.settings.stationarity_factor:g})', extra)
        s = self.settings
        spectrum = estimate_motion_spectrum(t, x, sample_rate_hz=s.resample_rate_hz,
                                            segment_s=s.welch_segment_s,
                                            band_hz=(s.band_min_hz, s.band_max_hz))
        extra.update(spectrum_summary(spectrum))
        config = self.launch_config
        motions = synthesise_motions(spectrum, seeds, motion_duration_s(config),
                                     config.numerics.motion_sample_interval_s, s.keep_mean_offset)
        return motions, extra

    def predict(self, now_s: float, source: Optional[str] = None,
                progress: Optional[Callable[[int, int], None]] = None) -> Advisory:
        """Run the prediction now (blocking) and return the advisory (also ``last_advisory``).
        ``progress(runs_done, runs)`` hears how far the ensemble has got (the node's worker
        passes it on to the node; it never changes the advisory)."""
        stale = self.check_stale(now_s)
        if stale is not None:
            return stale
        try:
            chosen = self.choose_source(source)
            if chosen == 'measured_window' and self.window_s < self.settings.min_window_s:
                return self._advisory(Level.STALE, f'STALE: measured window holds {self.window_s:.0f} s of '
                                      f'the {self.settings.min_window_s:g} s needed', now_s,
                                      {'source': chosen})
            seeds = ensemble_seeds(self.settings.seed, self.settings.n_runs)
            extra = {'source': chosen}
            base_motions = None
            if chosen == 'measured_window':
                base_motions, more = self._measured_motions(seeds)
                extra.update(more)
            workers = self.settings.workers or None
            prediction = predict_launch(self.launch_config, self.sea, seeds, self.policy,
                                        design=self.design, base_motions=base_motions,
                                        source=chosen, workers=workers, simulate=self.simulate,
                                        progress=progress)
        except NonStationaryWindow as error:
            return self._advisory(Level.NO_GO, error.reason, now_s, {'source': 'measured_window', **error.values})
        except Exception as error:  # noqa: BLE001 - fail safe: never a silent last GO
            return self._advisory(Level.NO_GO, f'NO-GO: prediction failed ({type(error).__name__}: {error})',
                                  now_s, {'error': f'{type(error).__name__}: {error}'})
        values = self._input_values(now_s)
        values.update(extra)
        advisory = advisory_from_prediction(prediction, self.policy, now_s, values)
        self.last_advisory = advisory
        return advisory


class NonStationaryWindow(Exception):
    def __init__(self, reason: str, values: Dict[str, str]) -> None:
        super().__init__(reason)
        self.reason = reason
        self.values = values


def motion_duration_s(config: LaunchConfig) -> float:
    """How long a synthesised FPSO motion must be to drive a whole launch of ``config``."""
    return float(config.sequence.max_duration_s)
