"""The live recovery advisory in the advisor's core, in process (no DDS; MODEL.md §13.3).

The levels come from the offline command on the same inputs (seed 1):

    rescue-craft-sim predict --operation recovery --sea-state 5 --runs 6 --seed 1
    NO-GO (a 6-run ensemble never gives a GO: the Wilson bound needs 25 runs)

and a calm sea (Hs 0) with 25 runs is GO (test_recovery_prediction.py says why, from the
physics). The core, fed motion on a manual clock, publishes the advisory first, then the
recovery advisory, whose level and reason are the offline command's. It is STALE whenever the
advisory is STALE (stale or NaN motion never gives a recovery GO) and while the recovery for a
new sea runs; a crashed recovery job is NO-GO.
"""
from __future__ import annotations

from typing import Any, List, Optional, Tuple

import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.decision.advisory import advisory_from_prediction
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.prediction import ensemble_seeds, predict_launch
from rescue_craft_sim.live.advisor import (RECOVERY_OFF_REASON, PredictionJob, input_fault,
                                           load_advisor_node_settings)
from rescue_craft_sim.live.recovery_advisory import RUNNING_PREFIX
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number
from advisor_feed import AdvisorFeed

SEED = 1
CALM = SeaState(hs_m=0.0, tp_s=8.0)
ON = {'recovery_advisory': True}


class HeldJobs:
    """The node's worker stand-in: predictions run when submitted, follow-up jobs wait for
    :meth:`release` (or end in ``error``)."""

    def __init__(self) -> None:
        self.pending: List[Any] = []
        self.done: List[Tuple[int, Any]] = []

    def submit(self, job: Any) -> None:
        if isinstance(job, PredictionJob):
            self.done.append((job.job_id, job.advisor.predict(job.now_s)))
        else:
            self.pending.append(job)

    def release(self, error: Optional[BaseException] = None) -> None:
        self.done += [(job.job_id, error if error is not None else job.run()) for job in self.pending]
        self.pending = []

    def finished(self) -> List[Tuple[int, Any]]:
        done, self.done = self.done, []
        return done

    def progress(self, job_id: int) -> None:
        return None


class Fed(AdvisorFeed):
    """The recovery advisory's feed: heartbeats kept, the sea state from the topic rule."""

    def __init__(self, n_runs: int, node: dict, sea: SeaState, jobs: Any = None) -> None:
        super().__init__(n_runs, node, sea, seed=SEED, sea_state_input='topic', heartbeats=True, jobs=jobs)


def offline(capsys, *arguments: str) -> dict:
    import json
    status = cli.main(['predict', '--operation', 'recovery', '--json', '--seed', str(SEED), *arguments],
                      use_worker=False)
    out = capsys.readouterr().out
    assert status == 0
    return json.loads(out)


@pytest.fixture(scope='module')
def rough() -> Fed:
    fed = Fed(6, ON, sea_state_by_number('5'))
    fed.run(2.0)
    return fed


def test_the_recovery_follows_the_advisory_with_the_offline_level(rough: Fed, capsys) -> None:
    first_prediction = next(i for i, (k, a) in enumerate(rough.published)
                            if k == 'advisory' and a.level != Level.STALE)
    first_recovery = next(i for i, (k, a) in enumerate(rough.published) if k == 'recovery' and a.level != Level.STALE)
    assert first_prediction < first_recovery, rough.kinds()   # the advisory first, then the recovery
    recovery = rough.last('recovery')
    out = offline(capsys, '--sea-state', '5', '--runs', '6')
    assert recovery.level == out['level'] == Level.NO_GO
    assert recovery.reason == out['reason']
    assert recovery.values['limiting_criterion'] == out['limiting_criterion']
    assert recovery.values['operation'] == 'recovery'
    assert recovery.values['recovery.n_runs'] == '6'
    assert recovery.values['advisory_stamp_s'] == rough.published[first_prediction][1].status_values()['stamp_s']


def test_a_calm_recovery_is_go_as_offline(capsys) -> None:
    fed = Fed(25, ON, CALM)
    fed.run(1.6)
    advisor = fed.core.advisor
    prediction = predict_launch(advisor.launch_config, advisor.sea, ensemble_seeds(SEED, 25), advisor.policy,
                                design=advisor.design, operation='recovery')
    direct = advisory_from_prediction(prediction, advisor.policy, 0.0)
    recovery = fed.last('recovery')
    assert recovery.level == direct.level == Level.GO, recovery.reason
    assert recovery.reason == direct.reason
    assert fed.last('advisory').level != Level.STALE


def test_the_recovery_is_republished_with_each_heartbeat_and_runs_no_job_again(rough: Fed) -> None:
    jobs, before = rough.core.recovery.jobs_done, len(rough.published)
    rough.run(rough.clock.now + 1.5)
    kinds = rough.kinds(before)
    beat = kinds.index('heartbeat')
    assert kinds[beat + 1] == 'recovery', kinds
    assert rough.last('recovery').level == Level.NO_GO
    rough.take(rough.core.on_predict_request()[0])   # a new advisory on the same inputs
    assert rough.last('recovery').level == Level.NO_GO
    assert rough.core.recovery.jobs_done == jobs


def test_the_recovery_goes_stale_with_the_advisory(rough: Fed) -> None:
    recovery = rough.follow_up_when_the_motion_stops('recovery')
    assert 'motion' in recovery.reason, recovery.reason


def test_nan_motion_never_gives_a_recovery_go() -> None:
    """Calm water, where a recovery is GO: NaN motion is rejected, the advisory goes STALE,
    and so does the recovery, before and after a GO."""
    fed = Fed(25, ON, CALM)
    fed.run(3.0, motion=float('nan'))
    assert fed.core.advisor.motion.rejected['non_finite'] > 0
    assert {a.level for k, a in fed.published if k == 'recovery'} == {Level.STALE}
    fed.run(4.6)
    assert fed.last('recovery').level == Level.GO
    before = len(fed.published)
    fed.run(8.0, motion=float('nan'))
    assert fed.last('advisory').level == Level.STALE
    assert fed.last('recovery').level == Level.STALE
    assert any(k == 'recovery' and a.level == Level.STALE for k, a in fed.published[before:])


def test_stale_while_the_recovery_for_a_new_sea_runs_and_no_go_when_it_crashes() -> None:
    jobs = HeldJobs()
    fed = Fed(2, ON, sea_state_by_number('5'), jobs=jobs)
    fed.run(1.6)
    assert fed.last('advisory').level != Level.STALE
    running = fed.last('recovery')
    assert running.level == Level.STALE and running.reason.startswith(RUNNING_PREFIX), running.reason
    jobs.release()
    fed.run(fed.clock.now + 0.2)
    judged = fed.last('recovery')
    assert judged.level == Level.NO_GO and judged.values['sea_state'] == fed.core.advisor.sea.name
    # a new sea: a new advisory, and the recovery STALE until judged for it (never the old sea's)
    fed.take(fed.core.on_sea_state(sea_state_by_number('2')))
    fed.run(fed.clock.now + 0.2)
    assert fed.last('advisory').values['sea_state'] == sea_state_by_number('2').name
    assert fed.last('recovery').reason.startswith(RUNNING_PREFIX), fed.last('recovery').reason
    jobs.release(RuntimeError('the worker died'))
    fed.run(fed.clock.now + 0.2)
    crashed = fed.last('recovery')
    assert crashed.level == Level.NO_GO and 'recovery prediction crashed' in crashed.reason
    assert 'the worker died' in crashed.values['error']


def test_off_by_default_and_a_last_stale_when_switched_off(rough: Fed) -> None:
    fed = Fed(2, {}, sea_state_by_number('5'))
    fed.run(1.6)
    assert fed.core.recovery is None and 'recovery' not in fed.kinds()
    core = rough.core
    node_settings = load_advisor_node_settings(overrides={'sea_state_input': 'topic', 'recovery_advisory': False})
    rough.take(core.on_parameters(core.settings, node_settings, core.advisor.sea, {'recovery_advisory'}))
    assert core.recovery is None
    assert rough.last('recovery').level == Level.STALE and rough.last('recovery').reason == RECOVERY_OFF_REASON


def test_the_sensor_fault_rule_lives_in_the_core() -> None:
    one = {'fpso/odom': ['/mru_adapter'], 'fpso/accel': ['/mru_adapter']}
    simulated = {'fpso/odom': ['/fpso_motion'], 'fpso/accel': ['/fpso_motion']}
    two = {'fpso/odom': ['/fpso_motion', '/mru_adapter'], 'fpso/accel': ['/fpso_motion']}
    assert input_fault(one, None) is None
    assert input_fault(one, 'MRU says: heave sensor failed') == 'MRU says: heave sensor failed'
    assert input_fault(two, 'MRU says: heave sensor failed').startswith('2 publishers on fpso/odom')
    # the simulated FPSO is the input: the ship's MRU being silent is not a fault of it
    assert input_fault(simulated, 'MRU silent: no valid TSS1 within 0.5 s') is None
    # anything else (a renamed or vendor MRU bridge), or no publisher known yet: the fault stands
    renamed = {'fpso/odom': ['/ship/mru'], 'fpso/accel': ['/ship/mru']}
    assert input_fault(renamed, 'MRU says: heave sensor failed') == 'MRU says: heave sensor failed'
    assert input_fault({'fpso/odom': [], 'fpso/accel': []}, 'MRU silent') == 'MRU silent'
    fed = Fed(2, ON, sea_state_by_number('5'))
    fed.run(1.6)
    assert fed.last('advisory').level != Level.STALE
    assert fed.core.on_motion_sources(one, 'MRU says: heave sensor failed') == (True,
                                                                                'MRU says: heave sensor failed')
    assert fed.core.on_motion_sources(one, 'MRU says: heave sensor failed')[0] is False   # unchanged
    fed.run(fed.clock.now + 0.3)
    assert fed.last('advisory').level == Level.STALE and 'heave sensor failed' in fed.last('advisory').reason
    assert fed.last('recovery').level == Level.STALE
    assert fed.core.on_motion_sources(one, None) == (True, None)


def test_graph_recovery_advisory_passes_the_advisor_parameter() -> None:
    # lazy: the command line loads with this test only
    from rescue_craft_sim.cli.commands import graph as graph_command
    params = graph_command._node_params(cli.build_parser().parse_args(['graph', '--recovery-advisory']))
    assert params['launch_advisor']['recovery_advisory'] is True
    plain = graph_command._node_params(cli.build_parser().parse_args(['graph']))
    assert 'recovery_advisory' not in plain['launch_advisor']   # the default: off


def test_the_recovery_ensemble_is_the_advisors_at_most_recovery_max_runs() -> None:
    """400 launch runs but 100 recoveries (RECOVERY_MAX_RUNS: the same CPU, a recovery run costs
    ~4 launch runs), the advisor's first seeds; fewer runs than that stay the advisor's; a new cap
    is judged at once (STALE meanwhile: never the old cap's outcome shown as the new one's)."""
    from rescue_craft_sim.live.advisor import RECOVERY_MAX_RUNS
    jobs = HeldJobs()
    fed = Fed(400, ON, CALM, jobs=jobs)
    assert load_advisor_node_settings().recovery_max_runs == RECOVERY_MAX_RUNS == 100
    fed.run(2.0)
    assert len(jobs.pending) == 1
    ensemble = jobs.pending[0].ensemble
    assert (ensemble.n_runs, ensemble.seeds[0], ensemble.seeds[-1]) == (100, SEED, SEED + 99)
    small = HeldJobs()
    fed30 = Fed(30, ON, CALM, jobs=small)
    fed30.run(2.0)
    assert small.pending[0].ensemble.n_runs == 30
    small.release()
    fed30.run(2.5)
    assert fed30.last('recovery').level == Level.GO
    core = fed30.core
    capped = load_advisor_node_settings(overrides={'sea_state_input': 'topic', 'recovery_advisory': True,
                                                   'recovery_max_runs': 25})
    fed30.take(core.on_parameters(core.settings, capped, core.advisor.sea, {'recovery_max_runs'}))
    assert [job.ensemble.n_runs for job in small.pending] == [25]
    assert fed30.last('recovery').level == Level.STALE
    with pytest.raises(Exception, match='recovery_max_runs'):
        load_advisor_node_settings(overrides={'recovery_max_runs': 10})   # below a GO's 25
