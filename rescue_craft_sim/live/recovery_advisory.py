"""The launch advisor's live recovery advisory (MODEL.md §13.3): may the craft be recovered
(hook-on, lift-off, hoisting) in the sea now, on the ``recovery_advisory`` topic.

Pure core (no rclpy): :class:`RecoveryAdvisoryState` is what
:class:`~rescue_craft_sim.live.advisor.AdvisorCore` keeps with ``recovery_advisory: true``;
:meth:`RecoveryJob.run` is the job the node's follow-up worker runs (the lee advice's worker,
at its niceness: it never queues the advisory's own prediction). The judging is the offline
``predict --operation recovery`` one (:func:`~rescue_craft_sim.decision.prediction.predict_launch`
with ``operation='recovery'``, decided by the §8 policy and trigger), on the advisor's own
launch model, sea, seeds and policy: the level is the one the offline command gives for the
same inputs. Its ensemble is the advisor's first ``min(n_runs, recovery_max_runs)`` seeds
(:func:`~rescue_craft_sim.live.advisor.recovery_runs`: 100 by default), and it stops at 1/8, 1/4
or 1/2 of them (from 100 runs: at 25 or 50) once they settle a NO-GO
(:func:`~rescue_craft_sim.decision.prediction.predict_curtailed`: the level is the whole
ensemble's; ``predict --operation recovery --runs <that> --curtail`` gives the same reason).

The rules (the shared ones: :mod:`rescue_craft_sim.live.follow_up`):

- it follows an advisory that a prediction made, after it, in the follow-up worker;
- it is STALE whenever the advisory is STALE (stale, NaN or implausible motion, an outage, a
  shutdown: never a recovery GO on motion the advisory would not trust) and while the
  recovery for new inputs (a new sea, design, directions, seeds) runs;
- a recovery job that crashed is NO-GO (as a crashed prediction is: never a silent GO);
- it is judged from the sea state (the advisory's own source may be the measured window):
  the recovery for the same inputs holds for the next advisory, and is republished with
  every advisory, heartbeats included, so a reader times it out like the advisory.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Dict

from rescue_craft_sim.decision.advisory import Advisory, LaunchAdvisor, advisory_from_prediction, stamp_text
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.prediction import predict_curtailed
from rescue_craft_sim.live.follow_up import AdvisorEnsemble, FollowUpState

OPERATION = 'recovery'
RUNNING_PREFIX = 'STALE: recovery advisory running'


@dataclass(frozen=True)
class RecoveryJob:
    """The recovery to judge (in the node's follow-up worker) on the advisor's ensemble;
    ``job_id`` negative (the predictions' ids are positive)."""
    job_id: int
    ensemble: AdvisorEnsemble

    @classmethod
    def of(cls, job_id: int, advisor: LaunchAdvisor, n_runs: int) -> 'RecoveryJob':
        """The advisor's ensemble, its first ``n_runs`` seeds (``live.advisor.recovery_runs``)."""
        ensemble = AdvisorEnsemble.of(advisor)
        return cls(job_id, replace(ensemble, n_runs=min(ensemble.n_runs, int(n_runs))))

    def run(self) -> Advisory:
        return judge_recovery(self)


def judge_recovery(job: RecoveryJob) -> Advisory:
    """The recovery ensemble decided by the §8 policy: ``predict --operation recovery``'s
    level and reason, with the recovery's own outcome (re-contacts, snaps after lift-off, the
    DNV lift-off cross-check) in ``recovery.*`` values."""
    # lazy: the recovery's module loads numpy and the kernel's helpers only in the worker
    from rescue_craft_sim.craft.recovery import recovery_ensemble_summary
    e = job.ensemble
    prediction = predict_curtailed(e.launch_config, e.sea, e.seeds, e.policy, design=e.design,
                                   workers=e.workers or None, simulate=e.simulate, operation=OPERATION)
    summary = recovery_ensemble_summary(prediction.recovery) if prediction.recovery else {'n_runs': 0}
    extra = {'operation': OPERATION, 'sea_state': e.sea.name}
    extra.update({f'recovery.{key}': _text(value) for key, value in summary.items()})
    return advisory_from_prediction(prediction, e.policy, 0.0, extra)


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return f'{value:.6g}'
    return 'none' if value is None else str(value)


class RecoveryAdvisoryState(FollowUpState):
    """The recovery advisory's rules (module doc)."""

    def base_values(self) -> Dict[str, str]:
        values = {'operation': OPERATION}
        if self.advisory is not None:
            values['advisory_level'] = str(self.advisory.level)
        return values

    def job_wall_s(self, outcome: Any) -> float:
        return float(outcome.wall_time_s)

    def failed(self, values: Dict[str, str], now_s: float) -> Advisory:
        """Fail safe: a crashed recovery says so, NO-GO, never a silent GO."""
        return Advisory(Level.NO_GO, f'{Level.NO_GO}: recovery prediction crashed ({self.failure})',
                        {**values, 'level': str(Level.NO_GO)}, now_s)

    def running_reason(self) -> str:
        assert self.advisory is not None
        return f'{RUNNING_PREFIX}: an ensemble of recoveries after the {self.advisory.level} advisory'

    def judged(self, now_s: float, steady_s: float) -> Advisory:
        outcome: Advisory = self.outcome
        assert self.advisory is not None
        values = {**outcome.values, **self.base_values(), 'advisory_stamp_s': stamp_text(self.advisory.stamp_s),
                  'recovery_wall_s': f'{self.last_job_wall_s:.3f}'}
        return Advisory(outcome.level, outcome.reason, values, now_s, outcome.wall_time_s,
                        prediction=outcome.prediction)
