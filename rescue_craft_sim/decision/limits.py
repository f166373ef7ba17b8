"""Operational limits (MODEL.md §8): the policy, judging one launch, and a live monitor.

A :class:`LimitPolicy` (config/limits.yaml) is a list of :class:`Criterion` objects. Each
judges one *quantity* of a launch (a peak of :class:`~rescue_craft_sim.craft.simulation.LaunchPeaks`,
or a live signal) against ordered *levels*. The level reached is the number of levels the
value has reached (a value AT a level reaches it: ties go to the worse side);
``caution_above_level`` / ``nogo_above_level`` say which level reached makes CAUTION /
NO-GO. The defaults are engineering choices, not regulation (docs/decision.md).

Accelerations are the craft CoG's kinematic accelerations in g (no gravity: hanging still
reads 0, free fall reads 1 g down). Upward and downward vertical peaks are judged
separately; by default the downward peak is judged by its excess over free fall
(``vertical_downward: excess_over_free_fall``), so a slack-wire fall is not an impact.

Shipped policies (:data:`SHIPPED_POLICIES`): ``v4`` (config/limits.yaml, the default, MODEL.md
§8 spec v4) and ``v3`` (config/limits_v3.yaml, the earlier reading). Every command and node
names a policy through :func:`resolve_limit_policy_path` (a shipped name or a file).
"""
from __future__ import annotations

import math
from dataclasses import MISSING, dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, cast

import numpy as np

from rescue_craft_sim.settings.choices import (DEFAULT_POLICY, POLICY_HELP,  # noqa: F401 - re-exported from their home
                                               SHIPPED_POLICIES)
from rescue_craft_sim.settings.choices import DESIGNS
from rescue_craft_sim.settings.config_io import (ParameterError, check_setting, choice, config_dir, from_mapping,
                                                 load_yaml, mapping, names, num, numbers_or_name,
                                                 optional_integer, text)
from rescue_craft_sim.decision.levels import OUTCOMES, Level, worst  # noqa: F401 - OUTCOMES re-exported
from rescue_craft_sim.sea.waves import GRAVITY_M_S2

PHASES = ('launch', 'splash', 'released', 'before_release', 'whole')
"""Phases a quantity belongs to: launch (nock to first water contact), splash (first contact to
hook release), released (release to the end of the run), before_release (launch + splash),
whole (the whole run)."""
DOWNWARD_MODES = ('excess_over_free_fall', 'magnitude')
LAUNCH_PHASE_NAMES = ('stowed', 'lowering', 'launch')
SPLASH_PHASE_NAMES = ('splash_zone', 'splash')


@dataclass(frozen=True)
class Quantity:
    """What a criterion judges: its phase, its live signal (if any), unit and extractor."""

    phase: str
    signal: str
    unit: str
    description: str
    extract: Callable[[Any], float]


def _field(name: str) -> Callable[[Any], float]:
    def extract(peaks: Any) -> float:
        try:
            value = getattr(peaks, name)
        except AttributeError:
            # peaks from an older model version: judging them without the field would be a silent GO
            raise AttributeError(f'{type(peaks).__name__} has no field {name!r}, which the limit policy '
                                 f'judges (peaks from an older model version?)') from None
        return float(value)
    return extract


QUANTITIES: Dict[str, Quantity] = {
    'launch_accel_y_max_g': Quantity('launch', 'accel_y', 'g', 'horizontal acceleration, launch phase',
                                     _field('launch_accel_y_max_g')),
    'launch_accel_z_up_max_g': Quantity('launch', 'accel_z_up', 'g', 'upward vertical acceleration, '
                                        'launch phase', _field('launch_accel_z_up_max_g')),
    'launch_accel_z_down_max_g': Quantity('launch', 'accel_z_down', 'g', 'downward vertical '
                                          'acceleration, launch phase', _field('launch_accel_z_down_max_g')),
    'splash_accel_y_max_g': Quantity('splash', 'accel_y', 'g', 'horizontal acceleration, splash zone',
                                     _field('splash_accel_y_max_g')),
    'splash_accel_z_up_max_g': Quantity('splash', 'accel_z_up', 'g', 'upward vertical acceleration, '
                                        'splash zone', _field('splash_accel_z_up_max_g')),
    'splash_accel_z_down_max_g': Quantity('splash', 'accel_z_down', 'g', 'downward vertical '
                                          'acceleration, splash zone', _field('splash_accel_z_down_max_g')),
    'released_accel_y_max_g': Quantity('released', 'accel_y', 'g', 'horizontal acceleration, released '
                                       '(hook release to the end of the run)',
                                       _field('released_accel_y_max_g')),
    'wire_tension_max_n': Quantity('whole', 'wire_tension', 'N', 'peak fall-wire tension',
                                   _field('wire_tension_max_n')),
    'wire_tension_mbl_ratio': Quantity('whole', 'wire_tension_ratio', '-', 'peak fall-wire tension / '
                                       'wire MBL', _field('wire_tension_mbl_ratio')),
    'luff_tension_max_n': Quantity('whole', 'luff_tension', 'N', 'peak luffing-tackle tension (concept)',
                                   _field('luff_tension_max_n')),
    'luff_tension_mbl_ratio': Quantity('whole', 'luff_tension_ratio', '-', 'peak luffing-tackle tension '
                                       '/ tackle MBL (concept)', _field('luff_tension_mbl_ratio')),
    # Hull contact: the peaks split it at hook release (MODEL.md §8 v4 judges both parts alike).
    'collision_count': Quantity('before_release', 'collision_count', '-', 'hull contacts before release',
                                _field('collision_count')),
    'collision_force_max_n': Quantity('before_release', 'collision_force', 'N', 'peak hull contact '
                                      'force before release', _field('collision_force_max_n')),
    'collision_indentation_max_m': Quantity('before_release', 'collision_indentation', 'm', 'peak fender '
                                            'compression before release',
                                            _field('collision_indentation_max_m')),
    'released_collision_count': Quantity('released', 'collision_count', '-', 'hull contacts after release',
                                         _field('released_collision_count')),
    'released_collision_force_max_n': Quantity('released', 'collision_force', 'N', 'peak hull contact '
                                               'force after release',
                                               _field('released_collision_force_max_n')),
    'released_indentation_max_m': Quantity('released', 'collision_indentation', 'm', 'peak fender '
                                           'compression after release',
                                           _field('released_indentation_max_m')),
    'hull_clearance_min_m': Quantity('whole', 'hull_clearance', 'm', 'minimum clearance to the hull',
                                     _field('hull_clearance_min_m')),
    'release_keel_height_m': Quantity('splash', 'release_drop', 'm', 'keel height above the water at '
                                      'hook release', _field('release_keel_height_m')),
    'capsized': Quantity('splash', 'capsized', '-', 'craft capsized (1) or not (0)',
                         lambda peaks: 1.0 if peaks.status == 'capsized' else 0.0),
    'hook_above_davit': Quantity('splash', 'hook_above_davit', '-',
                                 'a wave threw the craft up to its davit head / boom tip (1) or not (0)',
                                 lambda peaks: 1.0 if peaks.status == 'hook_above_davit' else 0.0),
}


@dataclass(frozen=True)
class Judgement:
    """A value judged against one criterion.

    ``limit_level``: levels reached (0 = none). ``outcome``: GO / CAUTION / NO-GO.
    ``threshold``: the level value of the next worse outcome not yet reached (the NO-GO
    level once NO-GO is reached; None when the criterion can never reach another outcome).
    ``margin``: distance from the value to ``threshold`` in the criterion's unit, positive
    on the safe side. A NaN value ("never happened", e.g. no splash zone) reaches nothing.
    """

    value: float
    limit_level: int
    outcome: str
    threshold: Optional[float]
    margin: Optional[float]


@dataclass(frozen=True)
class Criterion:
    """One operational criterion (see the module docstring)."""

    name: str
    quantity: str
    levels: Tuple[float, ...]
    caution_above_level: Optional[int]
    nogo_above_level: Optional[int]
    sense: str = 'above'
    designs: Optional[Tuple[str, ...]] = None
    downward_mode: str = 'excess_over_free_fall'

    @property
    def info(self) -> Quantity:
        return QUANTITIES[self.quantity]

    @property
    def phase(self) -> str:
        return self.info.phase

    @property
    def unit(self) -> str:
        return self.info.unit

    @property
    def description(self) -> str:
        text = self.info.description
        if self.judges_excess_over_free_fall:
            text += ' beyond free fall'
        return text

    @property
    def judges_excess_over_free_fall(self) -> bool:
        return self.info.signal == 'accel_z_down' and self.downward_mode == 'excess_over_free_fall'

    def applies_to(self, design: Optional[str]) -> bool:
        return self.designs is None or design is None or design in self.designs

    def _level_value(self, level: Optional[int]) -> Optional[float]:
        return None if level is None else self.levels[level - 1]

    @property
    def caution_threshold(self) -> Optional[float]:
        return self._level_value(self.caution_above_level)

    @property
    def nogo_threshold(self) -> Optional[float]:
        return self._level_value(self.nogo_above_level)

    def judged_value(self, raw: float) -> float:
        """The raw quantity as judged (downward accelerations: excess over free fall)."""
        if self.judges_excess_over_free_fall and math.isfinite(raw):
            # rounded so that a peak of exactly 1 g + level still ties with the level
            return max(0.0, round(raw - 1.0, 12))
        return raw

    def value_of(self, peaks: Any) -> float:
        """The judged value of this criterion for one launch's peaks."""
        return self.judged_value(self.info.extract(peaks))

    def reaches(self, value: float, level_value: Optional[float]) -> bool:
        """True when ``value`` reaches ``level_value`` (ties reach; NaN never does)."""
        if level_value is None or not math.isfinite(value):
            return False
        return value >= level_value if self.sense == 'above' else value <= level_value

    def reaches_array(self, values: np.ndarray, level_value: Optional[float]) -> np.ndarray:
        values = np.asarray(values, dtype=float)
        if level_value is None:
            return np.zeros(values.shape, dtype=bool)
        with np.errstate(invalid='ignore'):
            hit = values >= level_value if self.sense == 'above' else values <= level_value
        return cast(np.ndarray, hit & np.isfinite(values))

    def judge(self, value: float) -> Judgement:
        level = sum(1 for lv in self.levels if self.reaches(value, lv))
        outcome = Level.GO
        if self.caution_above_level is not None and level >= self.caution_above_level:
            outcome = Level.CAUTION
        if self.nogo_above_level is not None and level >= self.nogo_above_level:
            outcome = Level.NO_GO
        threshold = self.caution_threshold if outcome == Level.GO else None
        if threshold is None:
            threshold = self.nogo_threshold
        margin = None
        if threshold is not None and math.isfinite(value):
            margin = threshold - value if self.sense == 'above' else value - threshold
        return Judgement(value, level, outcome, threshold, margin)


@dataclass(frozen=True)
class LimitPolicy:
    """The criteria and the probability triggers (config/limits.yaml)."""

    criteria: Tuple[Criterion, ...]
    caution_probability: float = 0.10
    nogo_probability: float = 0.10
    confidence: float = 0.95
    wire_mbl_n: float = 298000.0
    wire_safety_factor: float = 6.0
    vertical_downward: str = 'excess_over_free_fall'
    source: str = ''
    name: str = ''
    """The policy's name as its file gives it (e.g. 'v4'), reported with every advisory."""
    reported: Tuple[str, ...] = ()
    """Quantities reported (P50, P90, max over the ensemble) but not judged, e.g. contact force."""
    fender_rated_compression_m: float = 0.25
    """The fender's rated compression (level set ``fender_rated``): must not exceed the
    dynamics' abort limit (config/fender.yaml max_compression_m), see
    :func:`check_policy_against_fender`."""

    def criterion(self, name: str) -> Criterion:
        for item in self.criteria:
            if item.name == name:
                return item
        raise KeyError(f'no criterion {name!r} in the limit policy (known: {", ".join(self.names)})')

    @property
    def names(self) -> Tuple[str, ...]:
        return tuple(c.name for c in self.criteria)

    def for_design(self, design: Optional[str]) -> Tuple[Criterion, ...]:
        return tuple(c for c in self.criteria if c.applies_to(design))

    def trigger(self, outcome: str) -> float:
        return self.nogo_probability if outcome == Level.NO_GO else self.caution_probability


SENSES = ('above', 'below')
"""A criterion's sense: its levels are reached from below (``above``: the value >= the level)
or from above (``below``: the value <= the level)."""
_DERIVED_LEVEL_SETS = ('wire', 'mbl_ratio', 'fender_rated')


@dataclass(frozen=True)
class CriterionRow:
    """One entry of a policy file's ``criteria`` (the schema; the file's comments explain it).
    ``levels`` names a level set or lists the levels; :func:`limit_policy_from_mapping`
    resolves it and checks the rules that tie fields together."""

    quantity: str = choice(MISSING, tuple(QUANTITIES), 'what is judged (QUANTITIES gives its phase and unit)')
    levels: Any = numbers_or_name("a level-set name or a list, in the quantity's unit")
    caution_above_level: Optional[int] = optional_integer(None, 'reaching this level (1-based) is CAUTION; '
                                                          'null: never', lo=1)
    nogo_above_level: Optional[int] = optional_integer(None, 'reaching this level (1-based) is NO-GO; '
                                                       'null: never', lo=1)
    sense: str = choice('above', SENSES, 'levels reached from below (above) or from above (below)')
    designs: Optional[Tuple[str, ...]] = names(None, DESIGNS, 'only these designs are judged on it; omit: all',
                                               optional=True)


@dataclass(frozen=True)
class PolicyFile:
    """The keys of a limit policy file (config/limits.yaml): the one schema its loader, its
    overrides and their errors come from (config_io.from_mapping names the file and the key)."""

    criteria: Dict[str, Any] = mapping('the criteria by name (each a CriterionRow)', required=True)
    name: str = text('', "the policy's name, reported with every advisory")
    reported: Optional[Tuple[str, ...]] = names((), tuple(QUANTITIES), 'quantities reported (P50, P90, max), '
                                                'not judged', optional=True)
    level_sets: Dict[str, Any] = mapping('named level lists the criteria refer to')
    wire_mbl_n: float = num(298000.0, 'N', 'wire datasheet minimum breaking load (level set wire)',
                            lo=0.0, lo_exclusive=True)
    wire_safety_factor: float = num(6.0, '-', 'LSA Code factor (level set wire: MBL / factor, MBL)', lo=1.0)
    fender_rated_compression_m: float = num(0.25, 'm', "the fender's rated compression (level set fender_rated)",
                                            lo=0.0, lo_exclusive=True)
    vertical_downward: str = choice('excess_over_free_fall', DOWNWARD_MODES, 'how a downward vertical peak is judged')
    caution_probability: float = num(0.10, '-', 'trigger of CAUTION on the upper bound of P(exceed)',
                                     lo=0.0, hi=1.0, hi_exclusive=True)
    nogo_probability: float = num(0.10, '-', 'trigger of NO-GO on the upper bound of P(exceed)',
                                  lo=0.0, hi=1.0, hi_exclusive=True)
    confidence: float = num(0.95, '-', 'one-sided confidence of the Wilson upper bound',
                            lo=0.0, hi=1.0, lo_exclusive=True, hi_exclusive=True)


def _level_sets(settings: PolicyFile, source: str) -> Dict[str, Tuple[float, ...]]:
    """The file's level sets (each checked like a criterion's list) and the derived ones."""
    clash = sorted(set(settings.level_sets) & set(_DERIVED_LEVEL_SETS))
    if clash:
        raise ParameterError(f'{source}: level_sets.{clash[0]} is derived from the wire and fender keys; '
                             f'do not set it')
    sets: Dict[str, Tuple[float, ...]] = {}
    for name, levels in settings.level_sets.items():
        value = check_setting(CriterionRow, 'levels', levels, f'{source}: level_sets.{name}')
        if isinstance(value, str):
            raise ParameterError(f'{source}: level_sets.{name} must be a list of numbers, got {value!r}')
        sets[str(name)] = value
    mbl, factor = settings.wire_mbl_n, settings.wire_safety_factor
    sets['wire'] = (mbl / factor, mbl)                               # N: MBL / safety factor, MBL
    sets['mbl_ratio'] = (1.0 / factor, 1.0)                          # the same levels as fractions of an MBL
    sets['fender_rated'] = (settings.fender_rated_compression_m,)    # m of fender compression
    return sets


def _criterion_from(name: str, row: Any, level_sets: Mapping[str, Tuple[float, ...]],
                    downward: str, source: str) -> Criterion:
    """One criterion: its row through the schema, then the rules between its fields."""
    where = f'{source}: criteria.{name}'
    fields = from_mapping(CriterionRow, row, where)
    levels = fields.levels
    if isinstance(levels, str):
        if levels not in level_sets:
            raise ParameterError(f'{where}: levels {levels!r} names no level set (known: {", ".join(level_sets)})')
        levels = level_sets[levels]
    ordered = list(levels) == sorted(levels, reverse=fields.sense == 'below')
    if not ordered or len(set(levels)) != len(levels):
        raise ParameterError(f'{where}: levels must be strictly '
                             f'{"increasing" if fields.sense == "above" else "decreasing"}')
    for key in ('caution_above_level', 'nogo_above_level'):
        index = getattr(fields, key)
        if index is not None and index > len(levels):
            raise ParameterError(f'{where}: {key} must be null or an integer 1..{len(levels)}, got {index!r}')
    caution, nogo = fields.caution_above_level, fields.nogo_above_level
    if caution is not None and nogo is not None and caution > nogo:
        raise ParameterError(f'{where}: caution_above_level must not exceed nogo_above_level')
    return Criterion(name, fields.quantity, tuple(levels), caution, nogo, fields.sense, fields.designs, downward)


def limit_policy_from_mapping(data: Mapping[str, Any], source: str = 'limit policy',
                              overrides: Optional[Mapping[str, Any]] = None) -> LimitPolicy:
    """Build and validate a policy from a mapping (the YAML's content), with ``overrides``
    (``{key: value}`` of the top-level keys, e.g. from ``--set limits.KEY=VALUE``) applied on
    top through the same schema."""
    settings = from_mapping(PolicyFile, data, source)
    if overrides:
        settings = from_mapping(PolicyFile, overrides, f'{source} overrides', partial=True, base=settings)
    if not settings.criteria:
        raise ParameterError(f'{source}: criteria must not be empty')
    level_sets = _level_sets(settings, source)
    criteria = tuple(_criterion_from(str(name), row, level_sets, settings.vertical_downward, source)
                     for name, row in settings.criteria.items())
    return LimitPolicy(
        criteria=criteria, caution_probability=settings.caution_probability,
        nogo_probability=settings.nogo_probability, confidence=settings.confidence,
        wire_mbl_n=settings.wire_mbl_n, wire_safety_factor=settings.wire_safety_factor,
        vertical_downward=settings.vertical_downward, source=source, name=settings.name,
        reported=settings.reported or (), fender_rated_compression_m=settings.fender_rated_compression_m)


def resolve_limit_policy_path(name_or_path: Optional[Path | str] = None) -> Path:
    """The file of a limit policy: a shipped name (``v4`` default, ``v3``), or a path.

    A relative path that does not exist as given is also looked up in config/ (so a node's
    ``limits.yaml`` keeps working). None or '' gives the default policy. Raises
    :class:`ParameterError` (one line, listing the shipped names) for anything else.
    """
    if name_or_path is None or str(name_or_path).strip() == '':
        name_or_path = DEFAULT_POLICY
    text = str(name_or_path).strip()
    if text in SHIPPED_POLICIES:
        return config_dir() / SHIPPED_POLICIES[text]
    path = Path(text).expanduser()
    if path.is_file():
        return path
    if not path.is_absolute() and (config_dir() / path).is_file():
        return config_dir() / path
    names = ', '.join(f'{n} = config/{f}' for n, f in SHIPPED_POLICIES.items())
    raise ParameterError(f'limit policy {text!r} is neither a shipped policy name nor a file '
                         f'(shipped: {names})')


def load_limit_policy(name_or_path: Optional[Path | str] = None,
                      overrides: Optional[Mapping[str, Any]] = None) -> LimitPolicy:
    """The limit policy named by ``name_or_path`` (see :func:`resolve_limit_policy_path`;
    default: the v4 policy, config/limits.yaml), with ``overrides`` of its top-level keys."""
    path = resolve_limit_policy_path(name_or_path)
    return limit_policy_from_mapping(load_yaml(path), str(path), overrides)


INDENTATION_QUANTITIES = ('collision_indentation_max_m', 'released_indentation_max_m')


def check_policy_against_fender(policy: LimitPolicy, abort_compression_m: float) -> None:
    """Raise unless every fender-compression NO-GO level is at or below the dynamics' abort
    limit: a run stopped there (status ``fender_limit``) must be NO-GO, never pass."""
    for c in policy.criteria:
        level = c.nogo_threshold
        if c.quantity in INDENTATION_QUANTITIES and c.sense == 'above' and level is not None \
                and level > abort_compression_m:
            raise ParameterError(
                f'{policy.source}: criteria.{c.name} NO-GO at {level:g} m of fender compression is beyond '
                f'the fender abort limit {abort_compression_m:g} m (config/fender.yaml max_compression_m): '
                f'a run stopped at the limit would not be NO-GO')


# --------------------------------------------------------------------------- one launch

@dataclass(frozen=True)
class CriterionResult:
    """One criterion judged on one launch (see :class:`Judgement`)."""

    name: str
    phase: str
    quantity: str
    unit: str
    value: float
    limit_level: int
    outcome: str
    threshold: Optional[float]
    margin: Optional[float]


def evaluate_launch(peaks: Any, policy: LimitPolicy) -> List[CriterionResult]:
    """Every criterion that applies to ``peaks.design``, judged on one launch's peaks.

    A diverged run's numbers are not valid: asking to judge one is an error.
    """
    if getattr(peaks, 'status', None) == 'diverged':
        raise ValueError(f'run seed {getattr(peaks, "seed", "?")} diverged '
                         f'({getattr(peaks, "failure_reason", "")}): its peaks must not be judged')
    results = []
    for criterion in policy.for_design(getattr(peaks, 'design', None)):
        j = criterion.judge(criterion.value_of(peaks))
        results.append(CriterionResult(criterion.name, criterion.phase, criterion.quantity, criterion.unit,
                                       j.value, j.limit_level, j.outcome, j.threshold, j.margin))
    return results


def worst_outcome(outcomes: Sequence[str]) -> str:
    """The most severe of ``outcomes`` (GO for none)."""
    return worst(outcomes)


JUDGED_STATUSES = ('released', 'capsized', 'fender_limit', 'hook_above_davit', 'recovered')
"""Run statuses whose peaks are judged (prediction.VALID_STATUSES): a capsize and a stop at the
fender's abort limit are hazard outcomes, not failures. 'recovered': a recovery stowed at the
davit (MODEL.md §13), its phases' peaks in the launch's slots (integrator.judged_phase)."""


def judge_launch_summary(peaks: Any, policy: LimitPolicy) -> Dict[str, Any]:
    """One launch judged against ``policy``, as a JSON-ready mapping: ``policy``, ``outcome``
    (None when the run cannot be judged, with ``reason``) and per criterion its value,
    outcome, threshold and margin (None for NaN: "never happened")."""
    def finite(value: Optional[float]) -> Optional[float]:
        return None if value is None or not math.isfinite(value) else float(value)
    name = policy.name or policy.source
    status = getattr(peaks, 'status', None)
    if status not in JUDGED_STATUSES:
        return {'policy': name, 'outcome': None, 'reason': f'not judged: the run ended {status}'}
    results = evaluate_launch(peaks, policy)
    return {'policy': name, 'outcome': worst_outcome([r.outcome for r in results]),
            'criteria': {r.name: {'value': finite(r.value), 'unit': r.unit, 'outcome': r.outcome,
                                  'threshold': finite(r.threshold), 'margin': finite(r.margin)}
                         for r in results}}


# --------------------------------------------------------------------------- live monitor

@dataclass(frozen=True)
class CriterionStatus:
    """Live state of one criterion: ``level`` is GO / CAUTION / NO-GO, or STALE before any
    sample of its phase arrived; ``value`` the worst judged value so far; ``threshold`` and
    ``margin`` as in :class:`Judgement`; ``limit_level`` the number of levels reached."""

    name: str
    level: str
    value: float
    threshold: Optional[float]
    margin: Optional[float]
    message: str
    limit_level: int = 0
    phase: str = 'whole'
    unit: str = ''


NOT_JUDGED = 'not_judged'
RECOVERY_PHASE_GROUPS = {'alongside': NOT_JUDGED, 'hooked': 'splash', 'lift_off': 'splash', 'hoisting': 'launch',
                         'stowing': 'launch'}
"""A recovery's phases (MODEL.md §13.2) in the criteria phases whose peaks the kernel fills with
them (integrator.judged_phase): hooked afloat and the lift-off as the splash zone (its vertical
levels judge a re-contact); hoisting and the concept's stowing (its boom luffing in) as the
launch phase (hanging beside the hull). It ends
'stowed', a launch phase name. Alongside, before hook-on, no criterion judges an acceleration
(not even a 'whole' one; the wire, free of the craft, carries nothing): the kernel judges a
recovery from hook-on (integrator.record_peaks)."""


def _phase_group(phase: Optional[str]) -> str:
    """Map a launch or recovery phase name to the criteria phase ('launch' / 'splash' / 'released')."""
    if phase in LAUNCH_PHASE_NAMES:
        return 'launch'
    if phase in SPLASH_PHASE_NAMES:
        return 'splash'
    if phase in ('released',):
        return 'released'
    if phase in RECOVERY_PHASE_GROUPS:
        return RECOVERY_PHASE_GROUPS[phase]
    raise ValueError(f'phase must be one of {LAUNCH_PHASE_NAMES + SPLASH_PHASE_NAMES + ("released",)} '
                     f'or a recovery phase {tuple(RECOVERY_PHASE_GROUPS)}, got {phase!r}')


def _phase_covers(criterion_phase: str, group: str) -> bool:
    """True when a criterion of ``criterion_phase`` judges samples of phase ``group``."""
    if group == NOT_JUDGED:
        return False
    if criterion_phase == 'whole':
        return True
    if criterion_phase == 'before_release':
        return group in ('launch', 'splash')
    return criterion_phase == group


def quaternion_rotate(orientation_xyzw: Sequence[float], vector_xyz: Sequence[float]) -> np.ndarray:
    """Rotate ``vector_xyz`` from the body frame to the world frame (unit quaternion x, y, z, w)."""
    x, y, z, w = (float(v) for v in orientation_xyzw)
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(norm) or norm < 1e-9:
        raise ValueError(f'orientation quaternion {tuple(orientation_xyzw)} is not a rotation')
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    v = np.asarray(vector_xyz, dtype=float)
    q = np.array([x, y, z])
    t = 2.0 * np.cross(q, v)
    return v + w * t + np.cross(q, t)


class LimitMonitor:
    """Live comparison of a launch with the operational limits.

    Feed it kinematic accelerations (:meth:`update_acceleration`, no gravity) or a real
    IMU's specific force (:meth:`update_imu`), and wire tension (:meth:`update_tension`).
    Each criterion keeps its worst value since :meth:`reset`. Non-finite samples and
    stamps that do not increase are rejected and counted (``rejected``), never judged.
    The phase of IMU samples is the last one given (:meth:`set_phase`, or the phase of the
    last :meth:`update_acceleration`); it starts as 'lowering' (the launch phase).
    Samples in the 'released' phase are judged only by the criteria of that phase (v4: the
    horizontal acceleration after release, MODEL.md §8); launch and splash peaks end at release.
    """

    LIVE_SIGNALS = ('accel_y', 'accel_z_up', 'accel_z_down', 'wire_tension')

    def __init__(self, policy: Optional[LimitPolicy] = None, design: Optional[str] = None) -> None:
        self.policy = policy or load_limit_policy()
        self.criteria = tuple(c for c in self.policy.for_design(design)
                              if c.info.signal in self.LIVE_SIGNALS)
        self.phase = 'lowering'
        # no_estimate: an IMU sample whose covariance flags a missing estimate (-1), counted by the node
        self.rejected: Dict[str, int] = {'non_finite': 0, 'out_of_order': 0, 'no_estimate': 0}
        self.accepted = 0
        self.reset()

    def reset(self) -> None:
        """Forget all peaks (a new launch)."""
        self._worst: Dict[str, float] = {c.name: math.nan for c in self.criteria}
        self._worst_t: Dict[str, float] = {c.name: math.nan for c in self.criteria}
        self._last_t: Dict[str, float] = {'accel': -math.inf, 'tension': -math.inf}

    def set_phase(self, phase: str) -> None:
        _phase_group(phase)  # validates
        self.phase = phase

    def _accept(self, stream: str, t_s: float, values: Sequence[float]) -> bool:
        if not all(math.isfinite(float(v)) for v in (t_s, *values)):
            self.rejected['non_finite'] += 1
            return False
        if t_s <= self._last_t[stream]:
            self.rejected['out_of_order'] += 1
            return False
        self._last_t[stream] = float(t_s)
        self.accepted += 1
        return True

    def _record(self, t_s: float, signal: str, group: str, raw: float) -> None:
        for c in self.criteria:
            if c.info.signal != signal or not _phase_covers(c.phase, group):
                continue
            value = c.judged_value(raw)
            old = self._worst[c.name]
            worse = value > old if c.sense == 'above' else value < old
            if math.isnan(old) or worse:
                self._worst[c.name] = value
                self._worst_t[c.name] = t_s

    def update_acceleration(self, t_s: float, accel_y_m_s2: float, accel_z_m_s2: float,
                            phase: Optional[str] = None) -> bool:
        """One sample of the craft CoG's kinematic acceleration (m/s², no gravity)."""
        if phase is not None:
            self.set_phase(phase)
        if not self._accept('accel', t_s, (accel_y_m_s2, accel_z_m_s2)):
            return False
        group = _phase_group(self.phase)
        ay_g, az_g = accel_y_m_s2 / GRAVITY_M_S2, accel_z_m_s2 / GRAVITY_M_S2
        self._record(t_s, 'accel_y', group, abs(ay_g))
        self._record(t_s, 'accel_z_up', group, max(az_g, 0.0))
        self._record(t_s, 'accel_z_down', group, max(-az_g, 0.0))
        return True

    def update_imu(self, t_s: float, orientation_xyzw: Sequence[float], specific_force_xyz: Sequence[float],
                   phase: Optional[str] = None) -> bool:
        """One IMU sample: specific force ``f = a - g`` in the body frame (a still IMU reads
        +9.81 m/s² on its up axis). Rotated to the world frame and with g added back, this
        gives the kinematic acceleration; world y and z are the model's y and z."""
        values = (*orientation_xyzw, *specific_force_xyz)
        if not all(math.isfinite(float(v)) for v in values):
            self.rejected['non_finite'] += 1
            return False
        try:
            world = quaternion_rotate(orientation_xyzw, specific_force_xyz)
        except ValueError:
            self.rejected['non_finite'] += 1
            return False
        return self.update_acceleration(t_s, world[1], world[2] - GRAVITY_M_S2, phase)

    def update_tension(self, t_s: float, tension_n: float) -> bool:
        """One sample of the fall-wire tension (N)."""
        if not self._accept('tension', t_s, (tension_n,)):
            return False
        self._record(t_s, 'wire_tension', 'whole', float(tension_n))
        return True

    def status(self) -> List[CriterionStatus]:
        """Every live criterion's state (worst value so far)."""
        out = []
        for c in self.criteria:
            value = self._worst[c.name]
            if math.isnan(value):
                where = {'launch': 'in the launch phase ', 'splash': 'in the splash zone ',
                         'released': 'after release '}.get(c.phase, '')
                out.append(CriterionStatus(c.name, Level.STALE, value, c.caution_threshold or c.nogo_threshold,
                                           None, f'{c.description}: no sample {where}yet', 0, c.phase, c.unit))
                continue
            j = c.judge(value)
            limit = '' if j.threshold is None else f' (threshold {format_value(j.threshold, c.unit)})'
            message = (f'{c.description}: worst {format_value(value, c.unit)} at t = '
                       f'{self._worst_t[c.name]:.2f} s, level {j.limit_level} of {len(c.levels)}'
                       f'{limit}: {j.outcome}')
            out.append(CriterionStatus(c.name, j.outcome, value, j.threshold, j.margin, message,
                                       j.limit_level, c.phase, c.unit))
        return out


def format_value(value: float, unit: str) -> str:
    """A value in its unit as a person reads it (tension in kN)."""
    if unit == 'N':
        return f'{value / 1000.0:.1f} kN'
    if unit == 'g':
        return f'{value:.3f} g'
    if unit == 'm':
        return f'{value:.2f} m'
    return f'{value:g}'
