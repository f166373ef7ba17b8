"""The launch advisor's live lee advice (MODEL.md §12.7): the other davit and the headings within
reach, judged after each advisory for the heading held, on the ``lee_advice`` topic.

Pure core (no rclpy): :class:`LeeAdviceState` is what :class:`~rescue_craft_sim.live.advisor.AdvisorCore`
keeps; :func:`judge_lee` is the job the node's follow-up worker runs
(:meth:`LeeJob.run`; the shared rules: :mod:`rescue_craft_sim.live.follow_up`). The judging is
:func:`rescue_craft_sim.decision.lee.lee_advice`'s, the offline ``predict --sides both
--heading-offsets`` one, on the advisor's own launch model, sea, seeds and policy: every
alternative an ensemble judged by the §8 policy, never a guess. The launch held is the advisory
as published (not run again).

The rules:

- the advice follows an advisory that a prediction made (never before it: the advisory is
  published first, and the alternatives run after it, in their own worker);
- it is STALE whenever the advisory is STALE (reason ``advisory STALE: ...``), while the
  alternatives for a new advisory run, when their job failed, and when an input it needs is
  missing or old (:class:`~rescue_craft_sim.live.direction_input.DirectionInput`): the wave
  direction (``wave_direction_input: none``: the direction parameters' defaults are v4's worst
  case, fine for the advisory, never a reason for a GO on the other side; ``topic``:
  ``wave_direction`` silent or older than ``wave_direction_stale_after_s``) and, with
  ``heading_control`` or a wave direction from the topic, the FPSO's heading
  (``heading_input: topic``: ``fpso/heading`` silent or older than ``heading_stale_after_s``);
- following a turn, it is judged again when the topics' heading or wave direction moved more
  than ``direction_change_deg``: the advisor derives the relative directions again, which are
  among the advice's inputs (STALE while the alternatives for them run);
- its level is the best level among the alternatives judged (the held launch included): what
  the crew can reach by choosing the davit or the heading. The advisory stays the verdict for
  the launch held.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Tuple, cast

from rescue_craft_sim.decision.advisory import Advisory, LaunchAdvisor, stamp_text
from rescue_craft_sim.decision.lee import Alternative, LeeAdvice, lee_advice, published_alternative
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.prediction import predict_curtailed
from rescue_craft_sim.live.follow_up import AdvisorEnsemble, FollowUpState
from rescue_craft_sim.settings.choices import MAX_HEADING_OFFSET_DEG
from rescue_craft_sim.live.direction_input import DirectionInput
from rescue_craft_sim.vessel.ship_frame import LAUNCH_SIDES, wrap_deg

HEADING_STEP_DEG = 15.0
"""The heading offsets judged within ``heading_control``'s reach: every 15° (MODEL.md §12.7)."""
LAUNCH_SIDE_ONLY = 'launch'
"""``davits`` default: the davit on the launch side only (no lee advice unless headings are asked)."""
NO_HEADING_CONTROL = 'none'
HEADING_INPUTS = ('fixed', 'topic')
WAVE_DIRECTION_INPUTS = ('none', 'parameters', 'topic')
RUNNING_PREFIX = 'STALE: lee advice running'


@dataclass(frozen=True)
class LeePlan:
    """What is judged after each advisory: ``sides`` (the launch side first), ``offsets_deg``."""

    sides: Tuple[str, ...]
    offsets_deg: Tuple[float, ...]

    @property
    def enabled(self) -> bool:
        return len(self.sides) > 1 or bool(self.offsets_deg)

    @property
    def ensembles(self) -> int:
        """Ensembles per advice (the held launch is not run again)."""
        return len(self.sides) - 1 + len(self.offsets_deg) * len(self.sides)


def _davit_names(text: str) -> List[str]:
    """The side names of a ``davits`` text ("launch" stays itself); a ValueError names a bad one."""
    items = [item.strip().strip('\'"') for item in str(text).strip().strip('[]').split(',')]
    items = [item for item in items if item]
    bad = [item for item in items if item not in LAUNCH_SIDES and items != [LAUNCH_SIDE_ONLY]]
    if bad:
        raise ValueError(f'davits: {bad[0]!r} is not a side (expected "{LAUNCH_SIDE_ONLY}" or sides out of '
                         f'{", ".join(LAUNCH_SIDES)}, e.g. port,starboard)')
    return items


def parse_davits(text: str, launch_side: str) -> Tuple[str, ...]:
    """``davits``: "launch" (the launch side only) or sides out of port/starboard, comma
    separated, that include the launch side; the launch side first."""
    items = _davit_names(text)
    if not items or items == [LAUNCH_SIDE_ONLY]:
        return (launch_side,)
    if launch_side not in items:
        raise ValueError(f'davits: {",".join(items)} lacks the launch side ({launch_side}), where the advisory '
                         'judges the launch')
    return (launch_side,) + tuple(side for side in LAUNCH_SIDES if side in items and side != launch_side)


def parse_heading_control(text: Any) -> Tuple[float, ...]:
    """``heading_control``: "none", or a reach N (deg, 15 to 180) meaning ±N: the offsets every
    15° within it, nearest first (e.g. 30 -> -15, 15, -30, 30)."""
    raw = str(text).strip().lstrip('±+')
    if raw.lower() == NO_HEADING_CONTROL:
        return ()
    try:
        reach_deg = float(raw)
    except ValueError:
        raise ValueError(f'heading_control: {text!r} is neither "none" nor a reach in degrees (e.g. 30)') from None
    if not math.isfinite(reach_deg) or not HEADING_STEP_DEG <= reach_deg <= MAX_HEADING_OFFSET_DEG:
        raise ValueError(f'heading_control: {text!r} must be "none" or a reach of {HEADING_STEP_DEG:g} to '
                         f'{MAX_HEADING_OFFSET_DEG:g} deg (offsets every {HEADING_STEP_DEG:g} deg within it)')
    steps = int(math.floor(reach_deg / HEADING_STEP_DEG + 1e-9))
    return tuple(sign * k * HEADING_STEP_DEG for k in range(1, steps + 1) for sign in (-1.0, 1.0))


def davits_text(value: Any) -> Any:
    """``davits`` as text: a list (``-p davits:='[port, starboard]'``) joined by commas."""
    if isinstance(value, (list, tuple)):
        return ','.join(str(item) for item in value)
    return value


def davits_problem(value: Any) -> Optional[str]:
    """What is wrong with a ``davits`` value on its own (None: nothing; whether it includes
    the launch side is checked with ``launch_side`` when the node takes it)."""
    try:
        _davit_names(str(davits_text(value)))
    except ValueError as error:
        return f'rejected: {error}'
    return None


def heading_control_problem(value: Any) -> Optional[str]:
    """What is wrong with a ``heading_control`` value (None: nothing)."""
    try:
        parse_heading_control(value)
    except ValueError as error:
        return f'rejected: {error}'
    return None


def lee_plan(davits: str, heading_control: Any, launch_side: str) -> LeePlan:
    """The plan the two parameters name (a ValueError names a bad one)."""
    return LeePlan(parse_davits(davits, launch_side), parse_heading_control(heading_control))


def judge_lee(job: 'LeeJob') -> LeeAdvice:
    """The alternatives for ``job.advisory`` (what the advisor published): the other davit and
    every heading offset, each an ensemble on the advisor's seeds, sea and policy, from the sea
    state (a window of measured FPSO motion says nothing about another side or heading). Each
    stops once its runs settle a NO-GO (:func:`~rescue_craft_sim.decision.prediction.predict_curtailed`:
    the level is the whole ensemble's; ``predict --sides both --curtail`` judges the same)."""
    ensemble = job.ensemble
    config = ensemble.launch_config   # on the launch side the node maps messages with
    if config.fpso.launch_side != job.launch_side:
        config = dataclasses.replace(config, fpso=dataclasses.replace(config.fpso, launch_side=job.launch_side))
    return lee_advice(config, ensemble.sea, ensemble.seeds, ensemble.policy,
                      published_alternative(config, job.advisory), both_sides=len(job.plan.sides) > 1,
                      heading_offsets_deg=job.plan.offsets_deg, predict=predict_curtailed,
                      simulate=ensemble.simulate, workers=ensemble.workers or None)


def _alternative_values(prefix: str, alternative: Alternative, lee: Optional[str],
                        heading_deg: Optional[float]) -> Dict[str, str]:
    values = {f'{prefix}.level': str(alternative.level), f'{prefix}.reason': alternative.advisory.reason,
              f'{prefix}.limiting_criterion': alternative.limiting_criterion,
              f'{prefix}.wave_dir_deg': f'{alternative.waves.direction_deg:g}',
              f'{prefix}.lee': 'true' if lee == alternative.side else 'false'}
    if heading_deg is not None:   # the true heading to steer for this alternative
        values[f'{prefix}.heading_deg'] = f'{wrap_deg(heading_deg + alternative.heading_offset_deg):g}'
    return values


def advice_values(advice: LeeAdvice, heading_deg: Optional[float]) -> Dict[str, str]:
    """The advice as key/values: ``side.<side>.*`` per davit, ``heading.<±offset>.<side>.*`` per
    heading (``level``, ``reason``, ``limiting_criterion``, ``wave_dir_deg``, ``lee``,
    ``heading_deg``), the held launch, the lee and the sentence."""
    values = {'advice': advice.sentence(), 'lee': advice.lee or 'none', 'held_side': advice.held.side,
              'held_level': str(advice.held.level), 'advisory_stamp_s': stamp_text(advice.held.advisory.stamp_s),
              'heading_deg': 'unknown' if heading_deg is None else f'{wrap_deg(heading_deg):g}',
              'davits': ','.join(a.side for a in advice.sides),
              'heading_offsets_deg': ','.join(f'{a.heading_offset_deg:+g}'
                                              for a in advice.headings[::len(advice.sides)])}
    for alternative in advice.sides:
        values.update(_alternative_values(f'side.{alternative.side}', alternative, advice.lee, heading_deg))
    for alternative in advice.headings:
        values.update(_alternative_values(f'heading.{alternative.heading_offset_deg:+g}.{alternative.side}',
                                          alternative, advice.lee, heading_deg))
    return values


def with_held(advice: LeeAdvice, advisory: Advisory) -> LeeAdvice:
    """``advice`` with ``advisory`` as the launch held (a later advisory on the same inputs)."""
    if advisory is advice.held.advisory:
        return advice
    held = dataclasses.replace(advice.held, advisory=advisory, prediction=None)
    return dataclasses.replace(advice, held=held, sides=[held] + advice.sides[1:])


def best_level(advice: LeeAdvice) -> Level:
    """The best level among the alternatives judged (the held launch included)."""
    return min((a.level for a in advice.sides + advice.headings), key=lambda level: level.severity)


@dataclass(frozen=True)
class LeeJob:
    """The alternatives to judge for ``advisory`` (in the node's follow-up worker) on the
    advisor's ensemble; ``job_id`` negative (the predictions' ids are positive)."""
    job_id: int
    advisory: Advisory
    plan: LeePlan
    launch_side: str
    ensemble: AdvisorEnsemble

    @classmethod
    def of(cls, job_id: int, advisor: LaunchAdvisor, advisory: Advisory, plan: LeePlan,
           launch_side: str) -> 'LeeJob':
        return cls(job_id, advisory, plan, launch_side, AdvisorEnsemble.of(advisor))

    def run(self) -> LeeAdvice:
        return judge_lee(self)


class LeeAdviceState(FollowUpState):
    """The lee advice's rules (module doc; the shared ones are :class:`FollowUpState`'s) on the
    advisor's clocks: ``now_s`` and ``steady_s`` age the inputs. :meth:`after_advisory` hears
    each advisory sent and says whether a job is due; :meth:`status` is what the topic carries
    now; :meth:`changed` what to publish."""

    def __init__(self, plan: LeePlan, directions: DirectionInput) -> None:
        super().__init__()
        self.plan = plan
        self.directions = directions                   # the heading and wave direction heard (shared)

    @property
    def advice(self) -> Optional[LeeAdvice]:
        """The advice judged for ``outcome_inputs``."""
        return cast(Optional[LeeAdvice], self.outcome)

    def job_wall_s(self, outcome: Any) -> float:
        # the ensembles' own wall time (the held launch was not run again)
        return float(sum(a.prediction.wall_time_s for a in outcome.sides + outcome.headings
                         if a.prediction is not None))

    def heading_deg(self, steady_s: float) -> Optional[float]:
        """The true heading held, as configured (None: unknown or too old)."""
        return self.directions.heading_deg(steady_s)

    def missing_input(self, now_s: float, steady_s: float) -> Optional[str]:
        """The reason naming an input the advice needs that is missing or old, else None."""
        wave = self.directions.wave_missing(now_s, steady_s)
        if wave is not None:
            return wave
        if self.plan.offsets_deg or self.directions.wave_direction_input == 'topic':
            return self.directions.heading_missing(steady_s)
        return None

    # ------------------------------------------------------------------ output
    def base_values(self) -> Dict[str, str]:
        return {'davits': ','.join(self.plan.sides),
                'heading_offsets_deg': ','.join(f'{o:+g}' for o in self.plan.offsets_deg)}

    def failed(self, values: Dict[str, str], now_s: float) -> Advisory:
        return Advisory(Level.STALE, f'STALE: lee advice failed ({self.failure})', values, now_s)

    def running_reason(self) -> str:
        assert self.advisory is not None
        count = self.plan.ensembles
        return f'{RUNNING_PREFIX}: {count} ensemble{"" if count == 1 else "s"} after the {self.advisory.level} advisory'

    def judged(self, now_s: float, steady_s: float) -> Advisory:
        assert self.advice is not None and self.advisory is not None
        advice = with_held(self.advice, self.advisory)
        values = advice_values(advice, self.heading_deg(steady_s))
        values['lee_wall_s'] = f'{self.last_job_wall_s:.3f}'
        return Advisory(best_level(advice), advice.sentence(), values, now_s)
