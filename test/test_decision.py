"""Decision logic: truth table, Wilson bound, fail-safe (STALE / NaN / failed never GO)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from launch_fakes import benign, ensemble
from rescue_craft_sim import MODEL_VERSION
from rescue_craft_sim.advisory import (Advisory, LaunchAdvisor, decide, advisory_from_prediction,
                                       load_advisor_settings)
from rescue_craft_sim.limits import load_limit_policy
from rescue_craft_sim.prediction import summarise_ensemble, wilson_upper
from rescue_craft_sim.sea_states import SeaState, sea_state_by_number

SEA = SeaState(hs_m=3.25, tp_s=9.7, wind_mean_kn=24.5, name='sea state 5')
N = 200


@pytest.fixture(scope='module')
def policy():
    return load_limit_policy()


def _decide(runs, policy, design='conventional'):
    prediction = summarise_ensemble(runs, policy, design, SEA, range(len(runs)))
    return decide(prediction, policy), prediction


def _change_for(criterion, outcome):
    """A FakePeaks change that puts ``criterion`` exactly AT the level of ``outcome``."""
    level = criterion.nogo_threshold if outcome == 'NO-GO' else criterion.caution_threshold
    if criterion.quantity == 'capsized':
        return {'status': 'capsized'}
    if criterion.judges_excess_over_free_fall:
        return {criterion.quantity: 1.0 + level}           # free fall plus the level: a tie
    return {criterion.quantity: level}                    # a tie reaches the level


def _cases(policy):
    for design in ('conventional', 'concept'):
        for c in policy.for_design(design):
            for outcome in ('CAUTION', 'NO-GO'):
                level = c.nogo_threshold if outcome == 'NO-GO' else c.caution_threshold
                if level is not None:
                    yield design, c.name, outcome


@pytest.mark.parametrize('design, name, outcome', list(_cases(load_limit_policy())))
def test_each_criterion_alone_drives_the_outcome(policy, design, name, outcome):
    criterion = policy.criterion(name)
    change = _change_for(criterion, outcome)
    n_bad = 20  # 10 % of 200: its upper bound is above the 10 % trigger
    runs = [replace(r, design=design) for r in ensemble(N, n_bad, **change)]
    decision, prediction = _decide(runs, policy, design)
    assert decision.level == outcome
    assert decision.limiting == name
    assert name in decision.reason and decision.reason.startswith(outcome)
    others = [c for c in prediction.criteria.values() if c.name != name]
    assert all(c.outcome == 'GO' for c in others)
    # just below the level, the same ensemble is GO (for the criterion that can be nudged)
    if criterion.quantity != 'capsized':
        value = change[criterion.quantity]
        below = value - 1e-6 if criterion.sense == 'above' else value + 1e-6
        runs = [replace(r, design=design) for r in ensemble(N, n_bad, **{criterion.quantity: below})]
        lower = _decide(runs, policy, design)[0].level
        assert lower == ('GO' if outcome == 'CAUTION' or criterion.caution_threshold is None
                         else 'CAUTION')


def test_all_benign_is_go_and_names_the_closest_criterion(policy):
    decision, prediction = _decide(ensemble(N), policy)
    assert decision.level == 'GO'
    assert decision.reason.startswith('GO: highest risk')
    assert prediction.criteria['accel_y_launch'].p_upper == pytest.approx(wilson_upper(0, N, 0.95))


def test_worst_criterion_wins_over_a_caution(policy):
    runs = ensemble(N, 30, launch_accel_y_max_g=0.25)                       # CAUTION
    runs = [replace(r, wire_tension_max_n=60000.0) if r.seed >= 150 else r for r in runs]  # 25 % NO-GO
    decision, _ = _decide(runs, policy)
    assert (decision.level, decision.limiting) == ('NO-GO', 'wire_tension')


def test_probability_bound_tie_goes_to_the_worse_outcome(policy):
    k, n = 5, 100
    at = replace(policy, nogo_probability=wilson_upper(k, n, policy.confidence))
    assert _decide(ensemble(n, k, wire_tension_max_n=60000.0), at)[0].level == 'NO-GO'
    assert _decide(ensemble(n, k - 1, wire_tension_max_n=60000.0), at)[0].level == 'GO'


def test_wilson_bound_values():
    z = 1.6448536269514722
    assert wilson_upper(0, 10, 0.95) == pytest.approx(z * z / (10 + z * z))
    assert wilson_upper(0, 10, 0.95) == pytest.approx(0.2130, abs=1e-4)
    assert wilson_upper(50, 100, 0.95) == pytest.approx(0.5815, abs=1e-3)
    assert wilson_upper(0, 0, 0.95) == 1.0
    assert wilson_upper(10, 10, 0.95) == 1.0


def test_ten_runs_without_exceedance_are_not_go(policy):
    decision, prediction = _decide(ensemble(10), policy)
    assert all(c.n_exceed == 0 for c in prediction.criteria.values())
    assert decision.level != 'GO'           # bound 21 % >= 10 % trigger
    assert decision.level == 'NO-GO'
    # 25 clean runs bring the bound (9.8 %) under the trigger
    assert _decide(ensemble(25), policy)[0].level == 'GO'
    assert _decide(ensemble(24), policy)[0].level == 'NO-GO'


@pytest.mark.parametrize('bad', [
    {'status': 'diverged', 'failure_reason': 'NaN in state'},
    {'status': 'no_water_contact'},
    {'status': 'incomplete', 'failure_reason': 'motion record ended'},
    {'splash_accel_z_up_max_g': math.nan},
    {'launch_accel_y_max_g': math.inf},
    {'wire_tension_max_n': math.nan},
])
def test_one_failed_run_is_never_go(policy, bad):
    decision, prediction = _decide(ensemble(N, 1, **bad), policy)
    assert decision.level == 'NO-GO'
    assert 'failed' in decision.reason and not prediction.ok


def test_missing_runs_and_crashed_ensemble_are_never_go(policy):
    prediction = summarise_ensemble(ensemble(10), policy, 'conventional', SEA, range(200))
    assert decide(prediction, policy).level == 'NO-GO'
    assert decide(summarise_ensemble([], policy, 'conventional', SEA, []), policy).level == 'NO-GO'


def test_advisory_values_are_strings_with_every_criterion(policy):
    prediction = summarise_ensemble(ensemble(N, 3, splash_accel_z_up_max_g=0.3), policy,
                                    'conventional', SEA, range(N))
    advisory = advisory_from_prediction(prediction, policy, 12.5)
    assert all(isinstance(k, str) and isinstance(v, str) for k, v in advisory.values.items())
    v = advisory.values
    assert v['n_runs'] == '200' and v['model_version'] == MODEL_VERSION and v['design'] == 'conventional'
    for name in policy.names:
        if name == 'hull_clearance':
            continue
        for key in ('p_exceed', 'p_upper', 'threshold', 'p50', 'p90'):
            assert f'{name}.{key}' in v
    assert float(v['accel_z_up_splash.caution_p_exceed']) == pytest.approx(3 / 200)
    assert float(v['accel_z_up_splash.p90']) == pytest.approx(0.10)
    with pytest.raises(TypeError):
        Advisory('GO', 'x', {'n': 1}, 0.0)


# --------------------------------------------------------------------------- live advisor

class FakeSimulate:
    """Stands in for simulate_ensemble: returns benign runs (or what it is told)."""

    def __init__(self, change=None, n_bad=0, error=None):
        self.change, self.n_bad, self.error, self.calls = change or {}, n_bad, error, []

    def __call__(self, config, sea, seeds, base_motions=None, waves=None, workers=None):
        self.calls.append({'sea': sea, 'seeds': list(seeds), 'base_motions': base_motions})
        if self.error:
            raise self.error
        return [benign(s, **(self.change if i < self.n_bad else {})) for i, s in enumerate(seeds)]


def _advisor(simulate, **overrides):
    settings = load_advisor_settings(overrides={'n_runs': 50, 'min_window_s': 300.0, 'max_window_s': 400.0,
                                                'welch_segment_s': 64.0, **overrides})
    return LaunchAdvisor(settings, sea_state_by_number(3), 'conventional', simulate=simulate)


def _feed(advisor, t0, t1, rate_hz=4.0, amplitude=(0.3, 0.2, 0.01), grow=False):
    t = np.arange(t0, t1, 1.0 / rate_hz)
    rng = np.random.default_rng(3)
    omega = rng.uniform(0.4, 0.9, 20)
    phase = rng.uniform(0, 2 * np.pi, 20)
    for ti in t:
        gain = (1.0 + 3.0 * (ti - t0) / (t1 - t0)) if grow else 1.0
        s = gain * np.sum(np.cos(omega * ti + phase)) / 5.0
        d = [amplitude[0] * s, amplitude[1] * s, amplitude[2] * s]
        advisor.add_motion(ti, d, [0, 0, 0], [0, 0, 0])
    return t[-1]


def test_advisor_is_stale_without_fresh_data():
    advisor = _advisor(FakeSimulate())
    assert advisor.check_stale(0.0).level == 'STALE'
    assert advisor.predict(0.0).level == 'STALE'
    last = _feed(advisor, 0.0, 10.0)
    assert advisor.check_stale(last + 1.7) is None    # stale_after_s 1.8 s (config/advisor.yaml)
    stale = advisor.check_stale(last + 1.9)
    assert stale.level == 'STALE' and 'old' in stale.reason
    assert advisor.predict(last + 5.0).level == 'STALE'


def test_advisor_rejects_and_counts_bad_samples():
    advisor = _advisor(FakeSimulate())
    assert advisor.add_motion(1.0, [0, 0, 0], [0, 0, 0], [0, 0, 0])
    assert not advisor.add_motion(2.0, [math.nan, 0, 0], [0, 0, 0], [0, 0, 0])
    assert not advisor.add_motion(3.0, [0, 0, 0], [0, math.inf, 0], [0, 0, 0])
    assert not advisor.add_motion(1.0, [0, 0, 0], [0, 0, 0], [0, 0, 0])      # duplicate
    assert not advisor.add_motion(0.5, [0, 0, 0], [0, 0, 0], [0, 0, 0])      # out of order
    assert not advisor.add_motion(4.0, [0, 0], [0, 0, 0], [0, 0, 0])         # wrong shape
    assert advisor.rejected == {'non_finite': 3, 'out_of_order': 2, 'future_stamp': 0, 'implausible': 0}
    # NaN samples do not keep the advisory fresh
    assert advisor.check_stale(5.0).level == 'STALE'
    advisory = advisor.predict(1.5)
    assert advisory.level == 'GO' and advisory.values['rejected_out_of_order'] == '2'


def test_advisor_uses_sea_state_then_measured_window():
    simulate = FakeSimulate()
    advisor = _advisor(simulate)
    last = _feed(advisor, 0.0, 100.0)
    early = advisor.predict(last)
    assert early.values['source'] == 'sea_state' and early.level == 'GO'
    assert simulate.calls[-1]['base_motions'] is None
    last = _feed(advisor, last + 0.25, 320.0)
    late = advisor.predict(last)
    assert late.values['source'] == 'measured_window', late.reason
    motions = simulate.calls[-1]['base_motions']
    assert len(motions) == 50 and motions[0].displacement.shape[0] == 3
    assert float(late.values['window_s']) >= 300.0
    # told to use the sea state, it does
    assert advisor.predict(last, source='sea_state').values['source'] == 'sea_state'
    # forced measured with a short window: not enough data -> STALE
    short = _advisor(FakeSimulate(), source='measured')
    last = _feed(short, 0.0, 50.0)
    assert short.predict(last).level == 'STALE'


def test_non_stationary_window_is_not_go():
    advisor = _advisor(FakeSimulate())
    last = _feed(advisor, 0.0, 320.0, grow=True)
    advisory = advisor.predict(last)
    assert advisory.level == 'NO-GO' and 'not stationary' in advisory.reason


def test_crashed_or_diverged_ensemble_is_never_go():
    crashed = _advisor(FakeSimulate(error=RuntimeError('numba exploded')))
    last = _feed(crashed, 0.0, 10.0)
    advisory = crashed.predict(last)
    assert advisory.level == 'NO-GO' and 'numba exploded' in advisory.reason
    diverged = _advisor(FakeSimulate({'status': 'diverged', 'failure_reason': 'wire angle > 90 deg'}, 1))
    last = _feed(diverged, 0.0, 10.0)
    advisory = diverged.predict(last)
    assert advisory.level == 'NO-GO' and 'diverged' in advisory.reason
    # after a GO, a later failure is not hidden by the earlier GO
    ok = _advisor(FakeSimulate())
    last = _feed(ok, 0.0, 10.0)
    assert ok.predict(last).level == 'GO'
    ok.simulate = FakeSimulate(error=ValueError('bad'))
    assert ok.predict(last + 0.1).level == 'NO-GO'
    assert ok.last_advisory.level == 'NO-GO'


def test_same_inputs_give_the_same_advisory():
    a, b = _advisor(FakeSimulate()), _advisor(FakeSimulate())
    for adv in (a, b):
        _feed(adv, 0.0, 320.0)
    assert a.predict(319.75) == b.predict(319.75)
