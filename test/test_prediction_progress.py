"""How far a running prediction has got, from the ensemble to the advisory (pure core, and the
advisor's worker process; no middleware).

- ``simulate_ensemble(progress=...)`` reports ``(runs done, runs)`` while its kernel runs (a
  watching thread; the kernel runs without the GIL), non-decreasing, ending at all runs, with
  results bit-identical to a run without it;
- ``predict_launch`` and ``LaunchAdvisor.predict`` pass the callback down (a stand-in
  ``simulate`` without the keyword still works);
- the publication policy shows the progress (in tenths of the ensemble) in the STALE
  placeholder while the fresh data's prediction runs, and never once the data are stale or a
  prediction has completed;
- the replay harness remakes a recorded progress placeholder as it was recorded;
- the advisor's worker process writes the progress where the node reads it, without a call.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from launch_fakes import benign
from rescue_craft_sim.decision.advisory import Advisory, LaunchAdvisor, load_advisor_settings
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.decision.prediction import ensemble_seeds, predict_launch
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.craft import simulation
from rescue_craft_sim.craft.simulation import simulate_ensemble
from rescue_craft_sim.live.stages import (FRESH_REASON, AdvisoryPublication, is_fresh_reason, progress_placeholder,
                                     progress_reason, progress_shown)


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def _peaks_fields(peaks) -> list:
    return [dataclasses.astuple(p) for p in peaks]


def test_the_ensemble_reports_its_runs_done_while_the_kernel_runs_and_gives_the_same_results(monkeypatch):
    # looked at every millisecond, so that a small ensemble is seen part-way on any machine
    monkeypatch.setattr(simulation, 'PROGRESS_PERIOD_S', 0.001)
    config = load_launch_config('conventional')
    sea = sea_state_by_number(4)
    seeds = list(range(1, 41))
    reports = []
    with_progress = simulate_ensemble(config, sea, seeds, progress=lambda done, n: reports.append((done, n)))
    plain = simulate_ensemble(config, sea, seeds)
    assert _peaks_fields(with_progress) == _peaks_fields(plain)   # bit-identical peaks
    assert reports[0] == (0, 40) and reports[-1] == (40, 40)
    assert all(n == 40 for _, n in reports)
    done = [d for d, _ in reports]
    assert done == sorted(done)
    assert any(0 < d < 40 for d in done), reports   # seen while the kernel ran


def test_predict_launch_and_the_advisor_pass_the_progress_down():
    policy = load_limit_policy()
    sea = sea_state_by_number(3)
    seen = []

    def with_progress(config, sea, seeds, base_motions=None, progress=None):
        progress(len(seeds) // 2, len(seeds))
        return [benign(seed) for seed in seeds]

    def without_progress(config, sea, seeds, base_motions=None):
        return [benign(seed) for seed in seeds]

    prediction = predict_launch(None, sea, ensemble_seeds(1, 30), policy, design='conventional',
                                simulate=with_progress, progress=lambda d, n: seen.append((d, n)))
    assert prediction.error is None and seen == [(15, 30)]
    prediction = predict_launch(None, sea, ensemble_seeds(1, 30), policy, design='conventional',
                                simulate=without_progress, progress=lambda d, n: seen.append((d, n)))
    assert prediction.error is None and seen == [(15, 30)]   # a simulate without it still runs

    advisor = LaunchAdvisor(load_advisor_settings(overrides={'n_runs': 30}), sea, 'conventional',
                            launch_config=object(), simulate=with_progress)
    advisor.add_motion(9.9, np.zeros(3), np.zeros(3), np.zeros(3))
    seen.clear()
    advisory = advisor.predict(10.0, progress=lambda d, n: seen.append((d, n)))
    assert advisory.level == 'GO' and seen == [(15, 30)]


def test_the_reason_says_how_far_the_prediction_has_got():
    assert progress_reason(120, 200) == f'{FRESH_REASON}: 120/200 launches'
    assert progress_reason(120, 200) == 'STALE: FPSO motion is fresh; prediction running: 120/200 launches'
    assert is_fresh_reason(FRESH_REASON) and is_fresh_reason(progress_reason(0, 5))
    assert not is_fresh_reason('STALE: no valid FPSO motion received yet')
    # shown in tenths of the ensemble: about ten changes of the reason, not one a second
    assert [progress_shown(d, 200) for d in (0, 19, 20, 139, 199, 200)] == [0, 0, 20, 120, 180, 200]
    assert [progress_shown(d, 7) for d in (0, 3, 7)] == [0, 3, 7]
    assert progress_shown(25, 25) == 25 and progress_shown(23, 25) == 21   # tenths of 25: steps of 3
    placeholder = progress_placeholder({'level': 'STALE', 'design': 'conventional'}, 7.0, 120, 200)
    assert placeholder.level == 'STALE' and placeholder.reason == progress_reason(120, 200)
    assert placeholder.values['prediction_runs_done'] == '120' and placeholder.values['prediction_runs'] == '200'
    assert placeholder.values['design'] == 'conventional' and placeholder.stamp_s == 7.0


def _fresh(policy: AdvisoryPublication, t_s: float) -> None:
    result = policy.check(None, lambda: Advisory('STALE', FRESH_REASON, {'level': 'STALE'}, t_s))
    assert result.predict


def test_the_placeholder_shows_the_progress_while_the_prediction_runs():
    clock = Clock()
    policy = AdvisoryPublication(clock)
    _fresh(policy, 0.0)
    clock.t = 1.0
    first = progress_placeholder({'level': 'STALE'}, 1.0, 26, 200)
    assert policy.progress(first)
    assert policy.current is first
    clock.t = 1.5   # a changed reason of the same level: at most once per republish period
    assert not policy.progress(progress_placeholder({'level': 'STALE'}, 1.5, 52, 200))
    clock.t = 2.0
    assert policy.progress(progress_placeholder({'level': 'STALE'}, 2.0, 52, 200))
    # the prediction completes: its advisory stands, later progress reports are not published
    done = Advisory('NO-GO', 'NO-GO: too rough', {'level': 'NO-GO'}, 3.0)
    assert policy.prediction_done(done, policy.generation, None) is done
    clock.t = 9.0
    assert not policy.progress(progress_placeholder({'level': 'STALE'}, 9.0, 78, 200))
    assert policy.current is done


def test_no_progress_is_published_on_stale_data():
    clock = Clock()
    policy = AdvisoryPublication(clock)
    assert not policy.progress(progress_placeholder({'level': 'STALE'}, 0.0, 0, 200))   # nothing yet
    _fresh(policy, 0.0)
    clock.t = 2.0
    outage = Advisory('STALE', 'STALE: newest valid FPSO motion sample is 1.9 s old', {'level': 'STALE'}, 2.0)
    assert policy.check(outage, lambda: outage).publish == [outage]
    clock.t = 5.0
    assert not policy.progress(progress_placeholder({'level': 'STALE'}, 5.0, 52, 200))
    assert policy.current is outage


def test_the_harness_remakes_a_recorded_progress_placeholder():
    from rescue_craft_sim.bags.replay_harness import AdvisoryRecord, HarnessOptions, _AdvisorStage, _remake
    options = HarnessOptions(simulate=lambda *a, **k: pytest.fail('a placeholder is not a prediction'))
    stage = _AdvisorStage(load_advisor_settings(overrides={'n_runs': 30}), sea_state_by_number(3),
                          'conventional', options, launch_config=object())
    advisor = stage.advisor
    advisor.add_motion(9.9, np.zeros(3), np.zeros(3), np.zeros(3))
    live = progress_placeholder(advisor.placeholder_values(10.0), 10.0, 52, 200)
    record = AdvisoryRecord(10_000_000_000, live.level, live.reason, dict(live.values))
    _remake(stage, record)
    remade = stage.advisories[-1]
    assert (remade.level, remade.reason) == (live.level, live.reason)
    assert remade.values == live.values and remade.values['prediction_runs_done'] == '52'


def test_the_worker_writes_its_progress_where_the_node_reads_it():
    from rescue_craft_sim.ros.prediction_worker import PredictionWorker, predict_in_worker
    sea = sea_state_by_number(3)
    advisor = LaunchAdvisor(load_advisor_settings(overrides={'n_runs': 12}), sea, 'conventional')
    advisor.add_motion(9.9, np.zeros(3), np.zeros(3), np.zeros(3))
    worker = PredictionWorker()
    try:
        assert worker.progress(7) is None            # nothing for prediction 7 yet
        advisory = worker.submit(predict_in_worker, advisor.snapshot(), 10.0, 7).result(timeout=300)
        assert advisory.level in ('GO', 'CAUTION', 'NO-GO'), advisory.reason
        assert worker.progress(7) == (12, 12)
        assert worker.progress(8) is None             # another prediction's report is not this one's
    finally:
        worker.kill()


def test_the_progress_slot_is_one_word_and_a_worker_of_a_node_gone_reports_nothing(tmp_path):
    from rescue_craft_sim.ros import prediction_worker
    slot = prediction_worker.ProgressSlot.create()
    try:
        assert slot.read(1) is None
        other = prediction_worker.ProgressSlot.attach(slot.path)   # what the worker maps
        other.write(3, 120, 200)
        assert slot.read(3) == (120, 200) and slot.read(4) is None
        other.write(4, 100_000, 100_000)                      # the largest ensemble the settings allow
        assert slot.read(4) == (100_000, 100_000)
    finally:
        slot.unlink()
    # a worker that starts after its node has gone (a start-up refused): no slot, no traceback
    prediction_worker._attach_progress_slot(str(tmp_path / 'gone'))
    try:
        assert prediction_worker._progress_slot is None
    finally:
        prediction_worker._progress_slot = None

