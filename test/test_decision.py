"""Decision logic: truth table, Wilson bound, fail-safe (STALE / NaN / failed never GO)."""
import math
from dataclasses import dataclass, replace

import numpy as np
import pytest

from launch_fakes import benign, ensemble
from rescue_craft_sim import MODEL_VERSION
from rescue_craft_sim.decision.advisory import (Advisory, LaunchAdvisor, decide, advisory_from_prediction,
                                       load_advisor_settings)
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.decision.prediction import (minimum_runs_for_go, policy_minimum_runs_for_go, summarise_ensemble,
                                         wilson_upper)
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number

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
    if criterion.quantity in ('capsized', 'hook_above_davit'):   # status outcomes
        return {'status': criterion.quantity}
    if criterion.quantity == 'collision_count':
        return {criterion.quantity: int(level)}           # one contact: the count is an integer
    if criterion.judges_excess_over_free_fall:
        return {criterion.quantity: 1.0 + level}           # free fall plus the level: a tie
    return {criterion.quantity: level}                    # a tie reaches the level


def _cases():
    for policy_name in ('v4', 'v3'):
        policy = load_limit_policy(policy_name)
        for design in ('conventional', 'concept'):
            for c in policy.for_design(design):
                for outcome in ('CAUTION', 'NO-GO'):
                    level = c.nogo_threshold if outcome == 'NO-GO' else c.caution_threshold
                    if level is not None:
                        yield policy_name, design, c.name, outcome


@pytest.mark.parametrize('policy_name, design, name, outcome', list(_cases()))
def test_each_criterion_alone_drives_the_outcome(policy_name, design, name, outcome):
    policy = load_limit_policy(policy_name)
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
    if criterion.quantity not in ('capsized', 'hook_above_davit', 'collision_count'):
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
    assert decision.ensemble_too_small and decision.limiting is None
    # 25 clean runs bring the bound (9.8 %) under the trigger
    assert _decide(ensemble(25), policy)[0].level == 'GO'
    assert _decide(ensemble(24), policy)[0].level == 'NO-GO'


def test_minimum_ensemble_for_a_go_follows_from_the_wilson_bound():
    """0 exceedances in n runs bound P at z²/(n + z²): a GO needs that below the trigger."""
    assert minimum_runs_for_go(0.10, 0.95) == 25
    assert wilson_upper(0, 24, 0.95) >= 0.10 > wilson_upper(0, 25, 0.95)
    assert wilson_upper(0, 50, 0.95) == pytest.approx(0.0513, abs=5e-5)   # docs/decision.md quotes it
    for trigger in (0.01, 0.05, 0.10, 0.2, 0.5):
        for confidence in (0.8, 0.9, 0.95, 0.99):
            n = minimum_runs_for_go(trigger, confidence)
            assert wilson_upper(0, n, confidence) < trigger, (trigger, confidence)
            assert n == 1 or wilson_upper(0, n - 1, confidence) >= trigger, (trigger, confidence)
    with pytest.raises(ValueError, match='trigger'):
        minimum_runs_for_go(0.0, 0.95)


def test_policy_minimum_uses_the_strictest_trigger_in_use(policy):
    assert policy_minimum_runs_for_go(policy, 'conventional') == 25
    strict = replace(policy, nogo_probability=0.05)
    assert policy_minimum_runs_for_go(strict, 'conventional') == minimum_runs_for_go(0.05, 0.95) == 52


@pytest.mark.parametrize('policy_name', ['v4', 'v3'])
def test_too_small_an_ensemble_says_so_instead_of_naming_a_criterion(policy_name):
    policy = load_limit_policy(policy_name)
    decision, prediction = _decide(ensemble(20), policy)
    assert prediction.n_valid == 20 and all(c.n_exceed == 0 and c.n_caution == 0
                                            for c in prediction.criteria.values())
    assert decision.level == 'NO-GO' and decision.ensemble_too_small and decision.limiting is None
    reason = decision.reason
    assert reason.startswith('NO-GO: ensemble too small: 20 valid runs, a GO needs at least 25')
    assert '11.9 %' in reason and '10.0 % trigger' in reason      # the bound of 0 / 20 at 95 %
    assert not any(name in reason for name in policy.names)       # no criterion with 0 exceedances
    values = advisory_from_prediction(prediction, policy, 0.0).values
    assert values['ensemble_too_small'] == 'true' and values['min_runs_for_go'] == '25'
    assert values['limiting_criterion'] == 'none' and values['limit_policy'] == policy_name
    # runs that DID reach a level are named, and the size is still said
    decision, _ = _decide(ensemble(20, 4, launch_accel_y_max_g=0.40), policy)
    assert (decision.level, decision.limiting) == ('NO-GO', 'accel_y_launch')
    assert 'in 4 of 20 runs' in decision.reason and 'ensemble too small' in decision.reason
    # 25 and 50 clean runs can give a GO
    for n in (25, 50):
        decision, prediction = _decide(ensemble(n), policy)
        assert decision.level == 'GO' and not decision.ensemble_too_small, n
        assert decision.reason.startswith('GO: highest risk') and 'too small' not in decision.reason
        assert advisory_from_prediction(prediction, policy, 0.0).values['ensemble_too_small'] == 'false'


def test_calm_water_ensemble_is_go_under_v4_and_caution_under_v3():
    """50 flat-calm launches (water entry ~0.3 g up, MODEL.md §6; no hull contact, no wind):
    every entry reaches Nordforsk level 1 (0.275 g), which v3 reads as CAUTION and v4, for an
    RMS seakeeping level, does not. 0 of 50 reaching 0.65 g bounds P at 5.1 % < 10 %: GO."""
    runs = ensemble(50, 50, splash_accel_z_up_max_g=0.30)
    v4_decision, _ = _decide(runs, load_limit_policy('v4'))
    v3_decision, _ = _decide(runs, load_limit_policy('v3'))
    assert v4_decision.level == 'GO'
    assert (v3_decision.level, v3_decision.limiting) == ('CAUTION', 'accel_z_up_splash')


def test_fender_limit_runs_are_valid_and_judged_no_go(policy):
    stopped = {'status': 'fender_limit', 'failure_reason': 'fender compressed beyond 0.5 m',
               'collision_count': 1, 'collision_indentation_max_m': 0.5, 'collision_force_max_n': 1.25e6,
               'splash_accel_y_max_g': math.nan, 'splash_accel_z_up_max_g': math.nan,
               'splash_accel_z_down_max_g': math.nan, 'released_accel_y_max_g': math.nan}
    decision, prediction = _decide(ensemble(N, 20, **stopped), policy)
    assert prediction.ok and prediction.n_valid == N and not prediction.failures
    assert (decision.level, decision.limiting) == ('NO-GO', 'fender_compression')
    assert prediction.criteria['fender_compression'].n_exceed == 20


def test_a_kernel_fender_limit_run_is_valid_and_no_go_through_the_compression_rule():
    """The real dynamics with a 5 mm abort limit (sea state 5 then reaches it): the run stops as
    'fender_limit' with its compression past the limit, so a policy whose rated compression is
    half the limit judges it NO-GO; the shipped 0.25 m would not, and is refused for that fender."""
    from rescue_craft_sim.settings.config_io import ParameterError, config_dir, load_yaml
    from rescue_craft_sim.craft.simulation import simulate_launch
    from rescue_craft_sim.decision.limits import check_policy_against_fender, evaluate_launch, limit_policy_from_mapping
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.decision.prediction import predict_launch, run_failure
    config = load_launch_config('conventional', overrides={'fender': {'max_compression_m': 0.005}})
    peaks = simulate_launch(config, sea_state_by_number(5), 1).peaks
    assert peaks.status == 'fender_limit' and run_failure(peaks) is None
    raw = load_yaml(config_dir() / 'limits.yaml')
    raw['fender_rated_compression_m'] = 0.0025
    small_fender = limit_policy_from_mapping(raw, 'limits.yaml')
    check_policy_against_fender(small_fender, 0.005)
    results = {r.name: r for r in evaluate_launch(peaks, small_fender)}
    assert 'NO-GO' in (results['fender_compression'].outcome, results['fender_compression_released'].outcome)
    with pytest.raises(ParameterError, match='beyond the fender abort limit'):
        predict_launch(config, sea_state_by_number(5), [1], load_limit_policy())


def test_hull_contact_ensembles(policy):
    # light contacts before release in 10 % of the runs: CAUTION (v3 made them NO-GO)
    light = {'collision_count': 1, 'collision_force_max_n': 5000.0, 'collision_indentation_max_m': 0.002}
    decision, _ = _decide(ensemble(N, 20, **light), policy)
    assert (decision.level, decision.limiting) == ('CAUTION', 'hull_contact')
    assert _decide(ensemble(N, 20, **light), load_limit_policy('v3'))[0].level == 'NO-GO'
    # after release, the same
    after = {'released_collision_count': 2, 'released_collision_force_max_n': 5000.0,
             'released_indentation_max_m': 0.002}
    assert _decide(ensemble(N, 20, **after), policy)[0].limiting == 'hull_contact_released'
    # a contact that hits at the horizontal NO-GO level
    decision, _ = _decide(ensemble(N, 20, **light, splash_accel_y_max_g=0.35), policy)
    assert (decision.level, decision.limiting) == ('NO-GO', 'accel_y_splash')


def test_old_peaks_without_the_v4_fields_are_never_go(policy):
    @dataclass(frozen=True)
    class OldPeaks:
        seed: int
        design: str = 'conventional'
        status: str = 'released'
        launch_accel_y_max_g: float = 0.05
        launch_accel_z_up_max_g: float = 0.05
        launch_accel_z_down_max_g: float = 0.05
        splash_accel_y_max_g: float = 0.05
        splash_accel_z_up_max_g: float = 0.1
        splash_accel_z_down_max_g: float = 0.1
        wire_tension_max_n: float = 40000.0
    decision, prediction = _decide([OldPeaks(i) for i in range(N)], policy)
    assert decision.level == 'NO-GO' and 'no field released_accel_y_max_g' in decision.reason
    with pytest.raises(AttributeError, match='has no field'):   # a run judged without them: loud
        summarise_ensemble([OldPeaks(0, status='capsized')], policy, 'conventional', SEA, [0])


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
    assert v['limit_policy'] == 'v4' and v['min_runs_for_go'] == '25' and v['ensemble_too_small'] == 'false'
    for name in (c.name for c in policy.for_design('conventional')):
        for key in ('p_exceed', 'p_upper', 'threshold', 'p50', 'p90'):
            assert f'{name}.{key}' in v
    assert 'luff_tension.p_exceed' not in v                     # the concept's tackle only
    # the contact force is reported, not judged (v3 made any contact above 1 kN a NO-GO)
    touching = summarise_ensemble(ensemble(N, 3, collision_count=1, collision_force_max_n=8000.0,
                                           collision_indentation_max_m=0.003), policy, 'conventional',
                                  SEA, range(N))
    reported = advisory_from_prediction(touching, policy, 0.0).values
    assert float(reported['reported.collision_force_max_n.max']) == 8000.0
    assert reported['reported.collision_force_max_n.unit'] == 'N'
    assert reported['level'] == 'GO' and not any(k.startswith('collision_force.') for k in reported)
    assert float(v['accel_z_up_splash.caution_p_exceed']) == pytest.approx(0.0)   # v4: 0.3 g < 0.65 g
    assert float(v['accel_z_up_splash.p_exceed']) == pytest.approx(0.0)
    assert float(v['accel_z_up_splash.p90']) == pytest.approx(0.10)
    with pytest.raises(TypeError):
        Advisory('GO', 'x', {'n': 1}, 0.0)


# --------------------------------------------------------------------------- --limits on the command line

@pytest.mark.parametrize('argv', [
    ['predict', '--sea-state', '3', '--runs', '30'],
    ['workability', '--sea-states', '2', '--runs', '30', '--no-plots'],
    ['simulate', '--sea-state', '3'],
])
def test_unknown_policy_name_is_a_one_line_error_with_exit_2(argv, capsys, tmp_path):
    from rescue_craft_sim import cli
    if argv[0] == 'workability':
        argv = argv + ['--out', str(tmp_path / 'study')]
    assert cli.main(argv + ['--limits', 'v9']) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and captured.out == '', captured.err
    assert lines[0].startswith(f'rescue-craft-sim {argv[0]}: error:')
    assert "'v9'" in lines[0] and 'v4 = config/limits.yaml' in lines[0] and 'v3 = config/limits_v3.yaml' in lines[0]


def test_predict_selects_the_v3_policy_by_name(monkeypatch, capsys):
    """`predict --limits v3` judges with config/limits_v3.yaml (the dynamics replaced by calm-water
    stand-ins: 50 entries at 0.3 g up, no contact): CAUTION under v3, GO under the v4 default."""
    import json
    from rescue_craft_sim import cli
    from rescue_craft_sim.decision import prediction   # the command imports it when it runs
    used = []

    def fake_predict(config, sea, seeds, policy, design=None, **_):
        used.append(policy.name)
        runs = ensemble(len(seeds), len(seeds), splash_accel_z_up_max_g=0.30)
        return summarise_ensemble(runs, policy, design, sea, seeds)
    monkeypatch.setattr(prediction, 'predict_launch', fake_predict)
    for name, level in (('v3', 'CAUTION'), (None, 'GO')):
        argv = ['predict', '--hs', '0', '--tp', '8', '--runs', '50', '--json']
        assert cli.main(argv + (['--limits', name] if name else [])) == 0
        out = json.loads(capsys.readouterr().out)
        assert out['level'] == level and out['values']['limit_policy'] == (name or 'v4'), out['reason']
    assert used == ['v3', 'v4']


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
