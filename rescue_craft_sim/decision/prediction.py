"""Monte-Carlo launch prediction: an ensemble of launches → exceedance probabilities.

For each criterion of the :class:`~rescue_craft_sim.decision.limits.LimitPolicy` the ensemble gives
the fraction of runs that reach its NO-GO level and its CAUTION level, each with a
one-sided Wilson score upper bound at the policy's confidence, so that a small ensemble
cannot give a false GO: with 0 exceedances in ``n`` runs the bound is ``z²/(n + z²)``
(0.213 for n = 10 at 95 %), and a 10 % trigger needs at least 25 clean runs
(:func:`minimum_runs_for_go`; fewer, and the advisory says "ensemble too small").

Runs whose status is not judged (limits.JUDGED_STATUSES; a diverged run, a
launch that never reached the water) or whose required peaks are not finite are *failed*:
they are counted and listed, never used, and the decision (:mod:`.advisory`) is then never
GO. A run stopped at the fender's abort limit ('fender_limit', MODEL.md §9) is a *valid*
run and a hazard outcome: its compression is at or beyond the limit, so the policy judges
it NO-GO (:func:`~rescue_craft_sim.decision.limits.check_policy_against_fender` makes sure).
"""
from __future__ import annotations

import inspect
import math
import time
from dataclasses import dataclass, field, replace
from statistics import NormalDist
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.limits import (JUDGED_STATUSES, QUANTITIES, Criterion, LimitPolicy,
                                              check_policy_against_fender)
from rescue_craft_sim.sea.sea_states import SeaState

if TYPE_CHECKING:   # annotations only: no import at run time
    from rescue_craft_sim.craft.parameters import LaunchConfig

VALID_STATUSES = JUDGED_STATUSES
"""Statuses whose peaks are judged (a capsize and a fender-limit stop are hazard outcomes)."""
REQUIRED_PEAKS = ('launch_accel_y_max_g', 'launch_accel_z_up_max_g', 'launch_accel_z_down_max_g',
                  'wire_tension_max_n')
REQUIRED_AFTER_SPLASH = ('splash_accel_y_max_g', 'splash_accel_z_up_max_g', 'splash_accel_z_down_max_g',
                         'released_accel_y_max_g')
"""Required of a 'released' run besides :data:`REQUIRED_PEAKS`."""
REQUIRED_BY_DESIGN = {'concept': ('luff_tension_mbl_ratio',)}
"""Required of every valid run of a design (a NaN luffing tension would read as 'never happened')."""
SOURCES = ('sea_state', 'measured_window')


def wilson_upper(k: int, n: int, confidence: float) -> float:
    """One-sided Wilson score upper bound of a binomial proportion ``k / n``.

    ``confidence`` in (0, 1), e.g. 0.95 (z = 1.645). ``n = 0`` gives 1 (nothing is known).
    """
    if n < 0 or k < 0 or k > n:
        raise ValueError(f'wilson_upper: need 0 <= k <= n, got k={k}, n={n}')
    if not 0.0 < confidence < 1.0:
        raise ValueError(f'wilson_upper: confidence must be in (0, 1), got {confidence}')
    if n == 0:
        return 1.0
    z = NormalDist().inv_cdf(confidence)
    p = k / n
    z2n = z * z / n
    centre = p + 0.5 * z2n
    spread = z * math.sqrt(p * (1.0 - p) / n + 0.25 * z2n / n)
    return min(1.0, (centre + spread) / (1.0 + z2n))


def minimum_runs_for_go(trigger: float, confidence: float) -> int:
    """The fewest valid runs for which 0 exceedances can stay below ``trigger``.

    A GO needs every bound < its trigger (a tie triggers); with 0 exceedances in ``n`` runs
    the Wilson bound is ``z²/(n + z²)``, so ``n > z² (1 - p) / p``: 25 at 10 % and 95 %.
    The closed form is checked against :func:`wilson_upper` itself (rounding at a tie).
    """
    if not 0.0 < trigger < 1.0:
        raise ValueError(f'minimum_runs_for_go: trigger must be in (0, 1), got {trigger}')
    if not 0.0 < confidence < 1.0:
        raise ValueError(f'minimum_runs_for_go: confidence must be in (0, 1), got {confidence}')
    z = NormalDist().inv_cdf(confidence)
    n = max(1, int(math.floor(z * z * (1.0 - trigger) / trigger)) + 1)
    while wilson_upper(0, n, confidence) >= trigger:
        n += 1
    while n > 1 and wilson_upper(0, n - 1, confidence) < trigger:
        n -= 1
    return n


def policy_minimum_runs_for_go(policy: LimitPolicy, design: Optional[str] = None) -> int:
    """The fewest valid runs with which ``policy`` can give ``design`` a GO at all: the largest
    :func:`minimum_runs_for_go` over the triggers its criteria use (CAUTION and NO-GO)."""
    triggers = set()
    for criterion in policy.for_design(design):
        if criterion.caution_threshold is not None:
            triggers.add(policy.caution_probability)
        if criterion.nogo_threshold is not None:
            triggers.add(policy.nogo_probability)
    return max((minimum_runs_for_go(p, policy.confidence) for p in triggers), default=1)


@dataclass(frozen=True)
class CriterionProbability:
    """Exceedance statistics of one criterion over the valid runs of an ensemble.

    ``threshold`` is the NO-GO level (None if the criterion never gives NO-GO);
    ``n_exceed`` runs reached it, ``p_exceed = n_exceed / n_valid``, ``p_upper`` its Wilson
    upper bound. ``caution_*`` likewise for the CAUTION level. ``p50``/``p90`` are
    percentiles of the judged value (NaN when no run had one, e.g. no collision data).
    ``outcome`` is what this criterion alone makes of the ensemble.
    """

    name: str
    description: str
    unit: str
    phase: str
    threshold: Optional[float]
    n_exceed: int
    p_exceed: float
    p_upper: float
    caution_threshold: Optional[float]
    n_caution: int
    p_caution: float
    p_caution_upper: float
    p50: float
    p90: float
    outcome: str
    sense: str = 'above'
    """'above' (a value at or above a level reaches it) or 'below' (at or below)."""


@dataclass(frozen=True)
class ReportedPeak:
    """A reported, unjudged quantity over the valid runs (NaN when no run had a value)."""

    quantity: str
    unit: str
    p50: float
    p90: float
    max: float


@dataclass(frozen=True)
class RunFailure:
    seed: int
    status: str
    reason: str


@dataclass(frozen=True)
class EnsemblePrediction:
    """What an ensemble predicts for one design in the current conditions."""

    design: str
    sea: SeaState
    source: str
    seeds: Tuple[int, ...]
    n_valid: int
    failures: Tuple[RunFailure, ...]
    criteria: Dict[str, CriterionProbability]
    confidence: float
    peaks: Tuple[Any, ...] = field(repr=False, default=())
    wall_time_s: float = 0.0
    error: Optional[str] = None
    """Set when the ensemble could not be run at all (exception text)."""
    reported: Dict[str, ReportedPeak] = field(default_factory=dict)
    """The policy's reported quantities (:attr:`LimitPolicy.reported`) over the valid runs."""
    operation: str = 'launch'
    """'launch' or 'recovery' (MODEL.md §13: the same criteria, read for its phases)."""
    recovery: Tuple[Any, ...] = field(repr=False, default=())
    """A recovery's own outcome per run (craft.recovery.RecoveryOutcome), in seed order."""
    planned_runs: int = 0
    """The runs planned when the ensemble stopped early because its NO-GO was settled
    (:func:`predict_curtailed`); 0 when it ran whole."""

    @property
    def n_runs(self) -> int:
        return len(self.seeds)

    @property
    def curtailed(self) -> bool:
        """True when fewer runs were run than planned (the NO-GO was settled before the end)."""
        return self.planned_runs > len(self.seeds)

    @property
    def ok(self) -> bool:
        """True only for a complete ensemble with no failed run and at least one valid run."""
        return self.error is None and not self.failures and self.n_valid > 0 \
            and self.n_valid == self.n_runs


def run_failure(peaks: Any) -> Optional[RunFailure]:
    """Why one run's peaks cannot be used, or None when they can."""
    seed = int(getattr(peaks, 'seed', -1))
    status = str(getattr(peaks, 'status', 'unknown'))
    if status not in VALID_STATUSES:
        reason = getattr(peaks, 'failure_reason', '') or status
        return RunFailure(seed, status, str(reason))
    required = (REQUIRED_PEAKS + (REQUIRED_AFTER_SPLASH if status == 'released' else ())
                + REQUIRED_BY_DESIGN.get(str(getattr(peaks, 'design', '')), ()))
    for name in required:
        if not hasattr(peaks, name):
            return RunFailure(seed, 'invalid', f'the peaks have no field {name} (older model version?)')
        value = getattr(peaks, name)
        if not isinstance(value, (int, float, np.floating)) or not math.isfinite(float(value)):
            return RunFailure(seed, 'invalid', f'{name} is {value!r}')
    return None


def _percentile(values: np.ndarray, q: float) -> float:
    finite = values[np.isfinite(values)]
    return float(np.percentile(finite, q)) if finite.size else math.nan


def triggers_nogo(upper: float, policy: LimitPolicy) -> bool:
    """Whether an upper bound of P(reaching a NO-GO level) makes its criterion NO-GO (a tie
    triggers): the one rule :func:`criterion_probability` and :func:`nogo_is_settled` share."""
    return upper >= policy.nogo_probability


def criterion_probability(criterion: Criterion, values: np.ndarray, policy: LimitPolicy) -> CriterionProbability:
    """Exceedance statistics of ``criterion`` from the judged values of the valid runs."""
    n = int(values.size)
    k_nogo = int(np.count_nonzero(criterion.reaches_array(values, criterion.nogo_threshold)))
    k_caution = int(np.count_nonzero(criterion.reaches_array(values, criterion.caution_threshold)))
    upper = wilson_upper(k_nogo, n, policy.confidence)
    upper_caution = wilson_upper(k_caution, n, policy.confidence)
    outcome = Level.GO
    if criterion.caution_threshold is not None and upper_caution >= policy.caution_probability:
        outcome = Level.CAUTION
    if criterion.nogo_threshold is not None and triggers_nogo(upper, policy):
        outcome = Level.NO_GO
    return CriterionProbability(
        name=criterion.name, description=criterion.description, unit=criterion.unit,
        phase=criterion.phase, threshold=criterion.nogo_threshold, n_exceed=k_nogo,
        p_exceed=k_nogo / n if n else math.nan, p_upper=upper,
        caution_threshold=criterion.caution_threshold, n_caution=k_caution,
        p_caution=k_caution / n if n else math.nan, p_caution_upper=upper_caution,
        p50=_percentile(values, 50.0), p90=_percentile(values, 90.0), outcome=outcome,
        sense=criterion.sense)


RECOVERY_PHASE_WORDS = (('launch phase', 'hoisting beside the hull'),
                        ('splash zone', 'hooked afloat and lift-off: re-contact slams'),
                        ('before release', 'after hook-on'))
"""How a launch criterion's description reads in a recovery, whose phases fill the launch's
peak slots (integrator.judged_phase, docs/recovery.md)."""
RECOVERY_UNJUDGED_PHASES = ('released',)
RECOVERY_UNJUDGED_SIGNALS = ('release_drop',)
"""A recovery has no released phase (alongside is not judged) and no hook release."""


def judged_criteria(policy: LimitPolicy, design: str, operation: str = 'launch') -> List[Criterion]:
    """The policy's criteria for ``design`` that judge ``operation`` (a recovery has no
    released phase and no hook release: :data:`RECOVERY_UNJUDGED_PHASES`)."""
    criteria = list(policy.for_design(design))
    if operation != 'recovery':
        return criteria
    return [c for c in criteria if c.phase not in RECOVERY_UNJUDGED_PHASES
            and c.info.signal not in RECOVERY_UNJUDGED_SIGNALS]


def recovery_criterion(item: CriterionProbability) -> CriterionProbability:
    """``item`` as a recovery judges it (MODEL.md §13.2): the same levels, its phase's words."""
    description = item.description
    for launch_words, recovery_words in RECOVERY_PHASE_WORDS:
        description = description.replace(launch_words, recovery_words)
    if description == 'peak fall-wire tension':
        description = 'peak fall-wire tension: hook-on take-up, snap loads after lift-off'
    return replace(item, description=f'recovery: {description}')


def summarise_ensemble(peaks: Sequence[Any], policy: LimitPolicy, design: str, sea: SeaState,
                       seeds: Sequence[int], source: str = 'sea_state',
                       wall_time_s: float = 0.0, operation: str = 'launch') -> EnsemblePrediction:
    """Exceedance probabilities of every criterion for ``design`` from one run's peaks each.

    ``peaks`` must hold one entry per seed; missing entries count as failed runs. A
    ``'recovery'`` skips the criteria of phases a recovery does not have and words the
    others for its phases (:func:`recovery_criterion`).
    """
    recovery = operation == 'recovery'
    if source not in SOURCES:
        raise ValueError(f'prediction source must be one of {SOURCES}, got {source!r}')
    seeds = tuple(int(s) for s in seeds)
    failures: List[RunFailure] = []
    valid = []
    for item in peaks:
        failure = run_failure(item)
        if failure is None:
            valid.append(item)
        else:
            failures.append(failure)
    missing = len(seeds) - len(peaks)
    if missing > 0:
        failures.append(RunFailure(-1, 'missing', f'{missing} of {len(seeds)} runs returned no result'))
    criteria: Dict[str, CriterionProbability] = {}
    for criterion in judged_criteria(policy, design, operation):
        values = np.array([criterion.value_of(item) for item in valid], dtype=float)
        item = criterion_probability(criterion, values, policy)
        criteria[criterion.name] = recovery_criterion(item) if recovery else item
    reported: Dict[str, ReportedPeak] = {}
    for quantity in policy.reported:
        values = np.array([QUANTITIES[quantity].extract(item) for item in valid], dtype=float)
        finite = values[np.isfinite(values)]
        reported[quantity] = ReportedPeak(quantity, QUANTITIES[quantity].unit, _percentile(values, 50.0),
                                          _percentile(values, 90.0),
                                          float(finite.max()) if finite.size else math.nan)
    return EnsemblePrediction(design, sea, source, seeds, len(valid), tuple(failures), criteria,
                              policy.confidence, tuple(peaks), wall_time_s, reported=reported,
                              operation=operation)


def failed_prediction(design: str, sea: SeaState, seeds: Sequence[int], source: str,
                      policy: LimitPolicy, error: str, wall_time_s: float = 0.0) -> EnsemblePrediction:
    """The prediction of an ensemble that raised: no valid run, the error kept."""
    return EnsemblePrediction(design, sea, source, tuple(int(s) for s in seeds), 0, (), {},
                              policy.confidence, (), wall_time_s, error)


def _design_of(config: Any, design: Optional[str]) -> str:
    """The design asked, else the launch model's (conventional when it says none)."""
    return str(design or getattr(config, 'design', 'conventional'))


def ensemble_seeds(base_seed: int, n_runs: int) -> Tuple[int, ...]:
    """The seeds of an ensemble: ``base_seed .. base_seed + n_runs - 1``.

    The same seeds every cycle keep a live advisory from flickering on Monte-Carlo noise
    and make it reproducible from a bag.
    """
    if n_runs < 1:
        raise ValueError(f'n_runs must be >= 1, got {n_runs}')
    if base_seed < 0:
        raise ValueError(f'seed must be >= 0, got {base_seed}')
    return tuple(range(int(base_seed), int(base_seed) + int(n_runs)))


def predict_launch(config: LaunchConfig, sea: SeaState, seeds: Sequence[int], policy: LimitPolicy, *,
                   design: Optional[str] = None, base_motions: Optional[Sequence[Any]] = None,
                   source: str = 'sea_state', workers: Optional[int] = None,
                   simulate: Optional[Callable[..., Sequence[Any]]] = None,
                   progress: Optional[Callable[[int, int], None]] = None,
                   operation: str = 'launch') -> EnsemblePrediction:
    """Run the ensemble and summarise it.

    ``operation='recovery'`` runs the recovery of MODEL.md §13 instead (the same §8 policy,
    worded for its phases: :func:`summarise_ensemble`); the prediction then also holds each
    run's :class:`~rescue_craft_sim.craft.recovery.RecoveryOutcome` (``recovery``).

    ``simulate`` has the signature of :func:`rescue_craft_sim.craft.simulation.simulate_ensemble`
    (the default); tests pass a stand-in. ``progress(runs_done, runs)`` is handed to it when
    it takes one (``simulate_ensemble`` does). Never raises for a failure of the simulation
    itself: an exception becomes a prediction with ``error`` set (the decision: NO-GO).
    Raises :class:`~rescue_craft_sim.settings.config_io.ParameterError` before running when the
    policy's fender-compression NO-GO is beyond ``config.fender.max_compression_m``.
    """
    design = _design_of(config, design)
    fender = getattr(config, 'fender', None)
    if fender is not None:  # a policy that could pass a run stopped at the fender limit is an input error
        check_policy_against_fender(policy, float(fender.max_compression_m))
    started = time.perf_counter()
    try:
        if simulate is None:
            from rescue_craft_sim.craft.simulation import simulate_ensemble
            run: Callable[..., Sequence[Any]] = simulate_ensemble
        else:
            run = simulate
        kwargs: Dict[str, Any] = {'base_motions': base_motions}
        accepted = inspect.signature(run).parameters
        if workers is not None and 'workers' in accepted:
            kwargs['workers'] = workers  # the numba ensemble kernel uses every core by itself
        if progress is not None and 'progress' in accepted:
            kwargs['progress'] = progress
        outcomes: Tuple[Any, ...] = ()
        if operation != 'launch':
            if 'operation' not in accepted:
                raise ValueError(f'this ensemble runner cannot run a {operation}')
            kwargs['operation'] = operation
            results = run(config, sea, list(seeds), **kwargs)
            peaks: Sequence[Any] = [result.peaks for result in results]
            outcomes = tuple(result.recovery for result in results)
        else:
            peaks = run(config, sea, list(seeds), **kwargs)
    except Exception as error:  # noqa: BLE001 - fail safe: any crash is a failed prediction
        return failed_prediction(design, sea, seeds, source, policy,
                                 f'{type(error).__name__}: {error}', time.perf_counter() - started)
    summary = summarise_ensemble(peaks, policy, design, sea, seeds, source, time.perf_counter() - started,
                                 operation)
    return replace(summary, recovery=outcomes) if outcomes else summary


CURTAIL_MIN_RUNS = 100
"""Ensembles smaller than this run whole under :func:`predict_curtailed` (stages of a few runs
save little and cost the set-up of each stage)."""
CURTAIL_FRACTIONS = (0.125, 0.25, 0.5)
"""Where a curtailed ensemble looks at its runs so far: after 1/8, 1/4 and 1/2 of them (a
doubling: a settled NO-GO costs at most twice the runs that settle it)."""


def curtail_stages(n_runs: int, minimum_stage: int) -> Tuple[int, ...]:
    """The run counts after which :func:`predict_curtailed` looks: ``n_runs`` times
    :data:`CURTAIL_FRACTIONS`, none below ``minimum_stage`` (the GO minimum, so that a stage's
    reason never reads "ensemble too small"), then ``n_runs``; ``(n_runs,)`` below
    :data:`CURTAIL_MIN_RUNS`."""
    if n_runs < CURTAIL_MIN_RUNS:
        return (n_runs,)
    looks = (math.ceil(n_runs * f) for f in CURTAIL_FRACTIONS)
    stages = sorted({n for n in looks if n >= minimum_stage})
    return tuple(stages) + (n_runs,)


def nogo_is_settled(prediction: EnsemblePrediction, policy: LimitPolicy, planned_runs: int) -> bool:
    """True when these runs, the first of ``planned_runs``, make the whole ensemble NO-GO
    whatever the others give.

    A failed run or a raised ensemble makes any ensemble holding it NO-GO (:func:`decide`). A
    criterion reached in ``k`` of these runs is reached in at least ``k`` of all, and the Wilson
    bound rises with ``k`` at a given ``n``: so once ``wilson_upper(k, planned_runs)`` reaches
    the NO-GO trigger, the whole ensemble's bound does too (it is NO-GO, the worst level, so no
    other criterion can change the level).
    """
    if prediction.error is not None or prediction.failures:
        return True
    return any(item.threshold is not None
               and triggers_nogo(wilson_upper(item.n_exceed, planned_runs, policy.confidence), policy)
               for item in prediction.criteria.values())


def predict_curtailed(config: LaunchConfig, sea: SeaState, seeds: Sequence[int], policy: LimitPolicy, *,
                      progress: Optional[Callable[[int, int], None]] = None,
                      base_motions: Optional[Sequence[Any]] = None,
                      **predict_kwargs: Any) -> EnsemblePrediction:
    """:func:`predict_launch` run in stages (:func:`curtail_stages`), stopping at the first whose
    runs settle a NO-GO (:func:`nogo_is_settled`).

    The level is always the whole ensemble's: a stop happens only when the rest of the runs
    cannot make it better, and an ensemble that is not NO-GO runs to the end. Each run's result
    does not depend on the runs beside it, so the runs made are the whole ensemble's first ones
    bit for bit. A stopped ensemble's probabilities are those of the runs made
    (``planned_runs`` keeps the size asked; the reason says so). ``progress`` counts over the
    whole ensemble (a stopped one's last report is its runs made, of those planned). An ensemble
    that raised is the whole ensemble's failed prediction (its error, no "settled").
    """
    seeds = tuple(int(s) for s in seeds)
    n_planned = len(seeds)
    design = _design_of(config, predict_kwargs.get('design'))
    stages = curtail_stages(n_planned, policy_minimum_runs_for_go(policy, design))
    peaks: List[Any] = []
    outcomes: List[Any] = []
    wall_s, start = 0.0, 0
    summary: Optional[EnsemblePrediction] = None
    for stop in stages:
        stage_progress = None if progress is None else _offset_progress(progress, start, n_planned)
        motions = None if base_motions is None else base_motions[start:stop]
        part = predict_launch(config, sea, seeds[start:stop], policy, progress=stage_progress,
                              base_motions=motions, **predict_kwargs)
        wall_s += part.wall_time_s
        if part.error is not None:   # the whole ensemble would have raised too: NO-GO, its error said
            return replace(part, seeds=seeds, wall_time_s=wall_s)
        peaks.extend(part.peaks)
        outcomes.extend(part.recovery)
        start = stop
        summary = summarise_ensemble(peaks, policy, part.design, sea, seeds[:stop], part.source, wall_s,
                                     part.operation)
        if nogo_is_settled(summary, policy, n_planned):
            break
    assert summary is not None   # curtail_stages gives at least one stage
    summary = replace(summary, planned_runs=n_planned if summary.n_runs < n_planned else 0)
    return replace(summary, recovery=tuple(outcomes)) if outcomes else summary


def _offset_progress(progress: Callable[[int, int], None], done_before: int,
                     n_planned: int) -> Callable[[int, int], None]:
    """A stage's ``progress(done, runs)`` as the whole ensemble's."""
    def report(done: int, _stage_runs: int) -> None:
        progress(done_before + done, n_planned)
    return report
