"""What the advisor judges after each advisory, in its own worker: the rules the lee advice
(:mod:`rescue_craft_sim.live.lee_advice`) and the recovery advisory
(:mod:`rescue_craft_sim.live.recovery_advisory`) share.

Pure core (no rclpy). A :class:`FollowUpState` hears each advisory the advisor sends
(:meth:`~FollowUpState.after_advisory`), says when a job is due for it, keeps the job's
outcome for the inputs it was judged on and says what its topic carries now:

- it follows an advisory that a prediction made (never before it: the advisory is published
  first, and the follow-up's job runs after it, in a worker of its own);
- it is STALE whenever the advisory is STALE (reason ``the advisory is STALE (...)``) and
  while the job for new inputs (a new sea, design, seeds) runs; an outcome judged for
  inputs that are no longer the current ones is never shown;
- the outcome for the same inputs holds for the next advisory too (it is judged from the
  sea state, not from the motion window), so no job runs again for them.

A subclass says what is missing (:meth:`~FollowUpState.missing_input`), what a failed job
shows (:meth:`~FollowUpState.failed`), what a running job says (:meth:`~FollowUpState.running_reason`)
and what an outcome shows (:meth:`~FollowUpState.judged`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Dict, Optional, Protocol, Tuple

from rescue_craft_sim.decision.advisory import Advisory, LaunchAdvisor, stamp_text
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.prediction import ensemble_seeds
from rescue_craft_sim.live.stages import FRESH_REASON, is_fresh_reason
from rescue_craft_sim.sea.sea_states import SeaState


@dataclass(frozen=True)
class AdvisorEnsemble:
    """What a follow-up's ensembles run on: the advisor's design, launch model, sea, seeds and
    policy (not its motion window: a follow-up is judged from the sea state)."""
    design: str
    launch_config: Any
    sea: SeaState
    seed: int
    n_runs: int
    policy: Any
    workers: int = 0
    simulate: Optional[Callable[..., Any]] = None

    @classmethod
    def of(cls, advisor: LaunchAdvisor) -> 'AdvisorEnsemble':
        settings = advisor.settings
        return cls(advisor.design, advisor.launch_config, advisor.sea, settings.seed, settings.n_runs,
                   advisor.policy, settings.workers, advisor.simulate)

    @property
    def seeds(self) -> Tuple[int, ...]:
        return ensemble_seeds(self.seed, self.n_runs)


class FollowUpJob(Protocol):
    """A follow-up's job (pickled to the node's follow-up worker): negative ``job_id``."""

    @property
    def job_id(self) -> int: ...

    def run(self) -> Any: ...


def run_follow_up_job(job: FollowUpJob) -> Any:
    """The follow-up worker's job (a module function: it pickles by name)."""
    return job.run()


class FollowUpState:
    """The shared rules (module doc) on the advisor's clocks: ``now_s`` stamps the status,
    ``now_s`` and ``steady_s`` age the inputs a subclass needs."""

    def __init__(self) -> None:
        self.advisory: Optional[Advisory] = None      # the advisory followed (None: no valid one)
        self.advisory_stale_reason = 'no advisory yet'
        self.inputs: Any = None                        # the current advisory's inputs
        self.outcome: Any = None                       # the latest job's outcome for outcome_inputs
        self.outcome_inputs: Any = None
        self.failure: Optional[str] = None             # the current inputs' job failed
        self.running: Dict[int, Any] = {}              # job id -> the inputs it judges
        self._published: Optional[Tuple[str, str, Tuple[Tuple[str, str], ...]]] = None
        self.last: Optional[Advisory] = None
        self.jobs_done = 0
        self.last_job_wall_s = float('nan')

    # ------------------------------------------------------------------ what a subclass says
    def base_values(self) -> Dict[str, str]:
        """The values every status carries."""
        return {}

    def missing_input(self, now_s: float, steady_s: float) -> Optional[str]:
        """The STALE reason naming an input that is missing or old, else None."""
        return None

    def failed(self, values: Dict[str, str], now_s: float) -> Advisory:
        """What a job that raised shows (``self.failure`` says why)."""
        raise NotImplementedError

    def running_reason(self) -> str:
        """The STALE reason while the job for the current inputs runs."""
        raise NotImplementedError

    def judged(self, now_s: float, steady_s: float) -> Advisory:
        """What the outcome for the current inputs shows."""
        raise NotImplementedError

    def job_wall_s(self, outcome: Any) -> float:
        """The wall time the outcome's own ensembles took."""
        return float('nan')

    # ------------------------------------------------------------------ inputs
    def after_advisory(self, advisory: Advisory, heartbeat: bool, inputs: Any = None) -> bool:
        """An advisory sent, predicted from ``inputs`` (what the follow-up depends on, compared
        with ==): True when a job is due, i.e. a new, valid advisory whose inputs neither the
        outcome held nor a running job has judged."""
        if advisory.level == Level.STALE:
            self.advisory = None
            # the placeholder's progress (every tenth of the ensemble) is the advisory's to show
            reason = FRESH_REASON if is_fresh_reason(advisory.reason) else advisory.reason
            self.advisory_stale_reason = reason.removeprefix('STALE: ')
            return False
        if heartbeat or (self.advisory is not None and advisory == self.advisory):
            return False
        self.advisory = advisory
        if inputs != self.inputs:
            self.inputs, self.failure = inputs, None
        return self.outcome_inputs != inputs and inputs not in self.running.values()

    def started(self, job_id: int, inputs: Any) -> None:
        self.running[job_id] = inputs

    def finished(self, job_id: int, outcome: Any) -> None:
        """A job's outcome (kept only while its inputs are still the current ones), or the
        exception it raised."""
        if job_id not in self.running:
            return
        inputs = self.running.pop(job_id)
        if inputs != self.inputs:
            return   # an older sea's, design's or plan's
        self.jobs_done += 1
        if isinstance(outcome, BaseException):
            self.failure = f'{type(outcome).__name__}: {outcome}'
            return
        self.outcome, self.outcome_inputs = outcome, inputs
        self.last_job_wall_s = self.job_wall_s(outcome)

    # ------------------------------------------------------------------ output
    def status(self, now_s: float, steady_s: float) -> Advisory:
        """What the topic carries now (ROS time ``now_s``)."""
        base = self.base_values()
        if self.advisory is None:
            return Advisory(Level.STALE, f'STALE: the advisory is STALE ({self.advisory_stale_reason})', base, now_s)
        missing = self.missing_input(now_s, steady_s)
        if missing is not None:
            return Advisory(Level.STALE, missing, base, now_s)
        base['advisory_stamp_s'] = stamp_text(self.advisory.stamp_s)
        if self.failure is not None:
            return self.failed({**base, 'error': self.failure}, now_s)
        if self.outcome is None or self.outcome_inputs != self.inputs:
            return Advisory(Level.STALE, self.running_reason(), base, now_s)
        return self.judged(now_s, steady_s)

    def changed(self, now_s: float, steady_s: float, force: bool = False) -> Optional[Advisory]:
        """The status when it differs from the last one published (or ``force``: a heartbeat)."""
        status = self.status(now_s, steady_s)
        key = (status.level, status.reason, tuple(sorted(status.values.items())))
        if not force and key == self._published:
            return None
        self._published = key
        self.last = status
        return status
