"""A curtailed ensemble (decision/prediction.predict_curtailed): it stops at 1/8, 1/4 or 1/2 of its
runs only when those runs settle a NO-GO, so its level is always the whole ensemble's.

Why the rule is sound: a criterion reached in ``k`` of the first ``n`` runs is reached in at
least ``k`` of all ``N``; the Wilson upper bound at a given ``N`` rises with ``k``; so once
``wilson_upper(k, N)`` reaches the NO-GO trigger, the whole ensemble is NO-GO (the worst level)
whatever its other runs give. The stand-in ensembles below (launch_fakes) test the logic on
many exceedance patterns; one real recovery ensemble shows that the runs made are the whole
ensemble's first runs bit for bit (each run depends on its seed only).
"""
from __future__ import annotations

import math
import numpy as np
import pytest

from launch_fakes import benign
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.decision.advisory import advisory_from_prediction, decide
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.decision.prediction import (CURTAIL_MIN_RUNS, curtail_stages, ensemble_seeds,
                                                  nogo_is_settled, policy_minimum_runs_for_go, predict_curtailed,
                                                  predict_launch, wilson_upper)
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number

SEA = SeaState(hs_m=3.25, tp_s=9.7, wind_mean_kn=24.5, name='sea state 5')
NOGO_Y = 0.5     # g: beyond the horizontal NO-GO level (0.35 g)
CAUTION_Y = 0.25  # g: between the CAUTION (0.20 g) and NO-GO levels


@pytest.fixture(scope='module')
def policy():
    return load_limit_policy()


class StandIn:
    """An ensemble runner whose run for seed ``s`` has the horizontal peak ``peak_of(s)``; it
    records the seeds it was asked for (every call)."""

    def __init__(self, peak_of) -> None:
        self.peak_of = peak_of
        self.calls: list = []

    def __call__(self, config, sea, seeds, **kwargs):
        self.calls.append(list(seeds))
        return [benign(s, splash_accel_y_max_g=self.peak_of(s)) for s in seeds]


def _both(peak_of, policy, n_runs=400):
    whole_runner, curtailed_runner = StandIn(peak_of), StandIn(peak_of)
    seeds = ensemble_seeds(1, n_runs)
    whole = predict_launch(None, SEA, seeds, policy, design='conventional', simulate=whole_runner)
    curtailed = predict_curtailed(None, SEA, seeds, policy, design='conventional', simulate=curtailed_runner)
    return whole, curtailed, curtailed_runner


def test_the_wilson_bound_rises_with_the_exceedances_at_a_given_size() -> None:
    for n in (25, 50, 100, 400, 1000):
        bounds = [wilson_upper(k, n, 0.95) for k in range(n + 1)]
        assert all(b2 > b1 for b1, b2 in zip(bounds, bounds[1:]) if b1 < 1.0), n


def test_the_stages_double_up_to_the_whole_ensemble(policy) -> None:
    n_min = policy_minimum_runs_for_go(policy, 'conventional')
    assert n_min == 25
    assert curtail_stages(400, n_min) == (50, 100, 200, 400)
    assert curtail_stages(100, n_min) == (25, 50, 100)        # 13 runs could never show a GO's worth
    assert curtail_stages(CURTAIL_MIN_RUNS - 1, n_min) == (CURTAIL_MIN_RUNS - 1,)


def test_a_clear_nogo_stops_after_an_eighth_with_the_whole_ensembles_level(policy) -> None:
    # three runs in four reach the NO-GO level: 38 of the first 50 already settle it
    whole, curtailed, runner = _both(lambda s: NOGO_Y if s % 4 else 0.05, policy)
    assert runner.calls == [list(range(1, 51))]
    assert curtailed.n_runs == 50 and curtailed.planned_runs == 400 and curtailed.curtailed
    k = curtailed.criteria['accel_y_splash'].n_exceed
    assert wilson_upper(k, 400, policy.confidence) >= policy.nogo_probability
    assert decide(curtailed, policy).level == decide(whole, policy).level == Level.NO_GO
    reason = decide(curtailed, policy).reason
    assert reason.endswith('; settled after 50 of 400 runs (the other 350 cannot make it better)'), reason
    assert curtailed.peaks == whole.peaks[:50]
    values = advisory_from_prediction(curtailed, policy, 0.0).values
    assert values['planned_runs'] == '400' and values['n_runs'] == '50'
    assert 'planned_runs' not in advisory_from_prediction(whole, policy, 0.0).values


def test_a_go_and_a_caution_run_whole_and_equal_the_whole_ensemble(policy) -> None:
    for peak_of, level in ((lambda s: 0.05, Level.GO), (lambda s: CAUTION_Y if s % 2 else 0.05, Level.CAUTION)):
        whole, curtailed, runner = _both(peak_of, policy)
        assert [len(c) for c in runner.calls] == [50, 50, 100, 200]
        assert not curtailed.curtailed and curtailed.n_runs == 400 and curtailed.planned_runs == 0
        assert curtailed.criteria == whole.criteria and curtailed.peaks == whole.peaks
        assert decide(curtailed, policy) == decide(whole, policy)
        assert decide(whole, policy).level == level


def test_a_nogo_that_only_the_last_runs_show_is_found(policy) -> None:
    # no exceedance in the first 200 runs, 40 in the last 200: only the whole ensemble sees them
    whole, curtailed, runner = _both(lambda s: NOGO_Y if s > 200 and s % 5 == 0 else 0.05, policy)
    assert sum(len(c) for c in runner.calls) == 400
    assert decide(curtailed, policy) == decide(whole, policy)
    assert decide(whole, policy).level == Level.NO_GO


def test_the_level_is_the_whole_ensembles_on_many_patterns(policy) -> None:
    """Random exceedance patterns at rates either side of the trigger: never a different level."""
    rng = np.random.default_rng(7)
    stopped = 0
    for trial in range(150):
        rate_nogo, rate_caution = rng.uniform(0.0, 0.4), rng.uniform(0.0, 0.3)
        draws = rng.uniform(size=401)
        peaks = np.where(draws < rate_nogo, NOGO_Y, np.where(draws < rate_nogo + rate_caution, CAUTION_Y, 0.05))
        whole, curtailed, _ = _both(lambda s: float(peaks[s]), policy)
        assert decide(curtailed, policy).level == decide(whole, policy).level, (trial, rate_nogo)
        stopped += curtailed.curtailed
        if curtailed.curtailed:
            assert nogo_is_settled(curtailed, policy, 400)
    assert 20 < stopped < 150   # both kinds of ensemble were tried


def test_a_failed_run_settles_the_nogo_at_once(policy) -> None:
    runner = StandIn(lambda s: math.nan if s == 7 else 0.05)
    curtailed = predict_curtailed(None, SEA, ensemble_seeds(1, 400), policy, design='conventional', simulate=runner)
    assert len(runner.calls) == 1 and curtailed.failures and curtailed.n_runs == 50
    decision = decide(curtailed, policy)
    assert decision.level == Level.NO_GO and 'runs failed (seed 7' in decision.reason, decision.reason


def test_an_ensemble_that_raises_mid_way_is_the_whole_ensembles_failure(policy) -> None:
    calls = []

    def runner(config, sea, seeds, **kwargs):
        calls.append(len(seeds))
        if len(calls) == 3:
            raise RuntimeError('kernel fault')
        return [benign(s) for s in seeds]
    failed = predict_curtailed(None, SEA, ensemble_seeds(1, 400), policy, design='conventional', simulate=runner)
    decision = decide(failed, policy)
    assert calls == [50, 50, 100] and failed.n_runs == 400 and not failed.curtailed
    assert decision.level == Level.NO_GO and decision.reason.startswith('NO-GO: prediction failed (RuntimeError')
    assert 'settled' not in decision.reason


def test_the_progress_counts_over_the_whole_ensemble(policy) -> None:
    reports = []

    def runner(config, sea, seeds, *, progress=None, **kwargs):
        progress(len(seeds), len(seeds))
        return [benign(s) for s in seeds]
    predict_curtailed(None, SEA, ensemble_seeds(1, 400), policy, design='conventional', simulate=runner,
                      progress=lambda done, runs: reports.append((done, runs)))
    assert reports == [(50, 400), (100, 400), (200, 400), (400, 400)]


def test_a_real_recovery_ensemble_makes_the_whole_ensembles_first_runs(policy) -> None:
    """Sea state 3, conventional davit: recoveries reach the horizontal NO-GO level in most runs
    (docs/recovery.md), so 25 of 100 settle it; those 25 are the whole ensemble's first 25."""
    config = load_launch_config('conventional')
    sea = sea_state_by_number(3)
    seeds = ensemble_seeds(1, 100)
    curtailed = predict_curtailed(config, sea, seeds, policy, operation='recovery')
    assert curtailed.n_runs == 25 and curtailed.planned_runs == 100
    first = predict_launch(config, sea, seeds[:30], policy, operation='recovery')   # 30, not 25: other batches
    assert decide(curtailed, policy).level == Level.NO_GO
    for made, alone in zip(curtailed.peaks, first.peaks):
        _same(made.to_dict(), alone.to_dict())
    assert len(curtailed.recovery) == 25
    for made, alone in zip(curtailed.recovery, first.recovery):
        _same(made.to_dict(), alone.to_dict())


def _same(a: dict, b: dict) -> None:
    """Equal, NaN equal to NaN (a run that never released has NaN release times)."""
    assert a.keys() == b.keys()
    for key in a:
        assert a[key] == b[key] or (a[key] != a[key] and b[key] != b[key]), (key, a[key], b[key])


def test_the_live_recovery_job_is_the_offline_curtailed_command(policy, capsys) -> None:
    """The recovery advisory's job (live/recovery_advisory) and ``predict --operation recovery
    --curtail`` on the same inputs: the same level, reason and runs."""
    import json

    from rescue_craft_sim import cli
    from rescue_craft_sim.live.follow_up import AdvisorEnsemble
    from rescue_craft_sim.live.recovery_advisory import RecoveryJob
    config = load_launch_config('conventional')
    job = RecoveryJob(-1, AdvisorEnsemble('conventional', config, sea_state_by_number(3), 1, 100, policy))
    live = job.run()
    assert cli.main(['predict', '--operation', 'recovery', '--sea-state', '3', '--runs', '100', '--seed', '1',
                     '--curtail', '--json'], use_worker=False) == 0
    offline = json.loads(capsys.readouterr().out)
    assert live.level == offline['level'] == Level.NO_GO
    assert live.reason == offline['reason'] and 'settled after 25 of 100 runs' in live.reason
    assert live.values['planned_runs'] == '100' == str(offline['planned_runs'])
    assert live.values['recovery.n_runs'] == '25'
