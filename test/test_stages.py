"""The pure-core stages the nodes and the harness share (no middleware, milliseconds).

The publication policy's fail-safe rules: heartbeat, STALE after an outage
until a fresh prediction, no stale prediction published, STALE on shutdown; the motion
window's plausibility bounds, far-future stamps and input faults; the settings' bounds
on every override path of the core (YAML, --advisor / HarnessOptions overrides).
"""
from __future__ import annotations

import math

import pytest

from rescue_craft_sim.decision.advisory import Advisory, AdvisorSettings, LaunchAdvisor, load_advisor_settings
from rescue_craft_sim.settings.config_io import ParameterError, from_mapping, schema
from rescue_craft_sim.decision.motion_window import MotionWindow
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.live.stages import FRESH_REASON, AdvisoryPublication, MotionPairer

ZERO = (0.0, 0.0, 0.0)


def go(t_s: float) -> Advisory:
    return Advisory('GO', 'GO: fine', {'level': 'GO'}, t_s)


def stale(t_s: float) -> Advisory:
    return Advisory('STALE', f'STALE: old at {t_s}', {'level': 'STALE'}, t_s)


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def test_fresh_data_give_a_placeholder_then_only_a_fresh_prediction_counts():
    clock = Clock()
    policy = AdvisoryPublication(clock)
    result = policy.check(None, lambda: Advisory('STALE', FRESH_REASON, {}, 0.0))
    assert [a.reason for a in result.publish] == [FRESH_REASON] and result.predict
    generation = policy.generation
    assert policy.prediction_done(go(1.0), generation, None).level == 'GO'
    # an outage: STALE, and the prediction started before it no longer counts
    clock.t = 5.0
    started_before = policy.generation
    assert policy.check(stale(5.0), lambda: go(0.0)).publish[0].level == 'STALE'
    assert policy.prediction_done(go(5.5), started_before, None) is None
    # motion restarts within period_s: a placeholder and a new prediction, never the old GO
    clock.t = 6.0
    result = policy.check(None, lambda: Advisory('STALE', FRESH_REASON, {}, 6.0))
    assert [a.level for a in result.publish] == ['STALE'] and result.predict
    assert policy.current.level == 'STALE'


def test_a_prediction_finishing_on_stale_data_publishes_stale():
    policy = AdvisoryPublication(Clock())
    policy.check(None, lambda: Advisory('STALE', FRESH_REASON, {}, 0.0))
    chosen = policy.prediction_done(go(1.0), policy.generation, stale(1.0))
    assert chosen is not None and chosen.level == 'STALE'


def test_heartbeat_repeats_the_advisory_with_its_age_once_a_second():
    clock = Clock()
    policy = AdvisoryPublication(clock)
    assert policy.heartbeat(0.0) is None
    policy.offer(go(10.0), new_prediction=True)
    clock.t = 0.5
    assert policy.heartbeat(10.5) is None
    clock.t = 1.0
    beat = policy.heartbeat(11.0)
    assert beat is not None and beat.level == 'GO' and beat.values['age_s'] == '1.000'
    assert beat.values['heartbeat_s'] == '11.000000' and beat.stamp_s == 10.0
    assert policy.heartbeat(11.0) is None
    assert policy.heartbeats == 1


def test_shutdown_publishes_stale():
    policy = AdvisoryPublication(Clock())
    policy.offer(go(1.0), new_prediction=True)
    last = policy.shutdown({'level': 'STALE'}, 2.0)
    assert last.level == 'STALE' and 'shutting down' in last.reason and policy.current is last


def test_pairer_pairs_by_stamp_and_counts_orphans():
    pairer = MotionPairer(max_pending=2)
    assert pairer.add('fpso/odom', 1, 'o1') is None
    assert pairer.add('fpso/accel', 1, 'a1') == ('o1', 'a1')
    for k in range(2, 6):
        pairer.add('fpso/odom', k, f'o{k}')
    assert pairer.unpaired == 2 and pairer.paired == 1


def window() -> MotionWindow:
    return MotionWindow(1800.0, 1.0, 1.8, future_tolerance_s=1.0)


def test_far_future_stamp_is_rejected_counted_and_does_not_block_real_samples():
    w = window()
    assert w.add(10.0, ZERO, ZERO, ZERO, now_s=10.0)
    assert not w.add(70.0, ZERO, ZERO, ZERO, now_s=10.02)         # +60 s
    assert all(w.add(10.0 + 0.02 * k, ZERO, ZERO, ZERO, now_s=10.0 + 0.02 * k) for k in range(1, 100))
    assert w.rejected['future_stamp'] == 1 and w.accepted == 100
    assert w.input_values(12.0)['rejected_future_stamp'] == '1'


def test_only_far_future_samples_give_stale_naming_the_reason():
    w = window()
    w.add(10.0, ZERO, ZERO, ZERO, now_s=10.0)
    for k in range(1, 50):
        w.add(70.0 + k, ZERO, ZERO, ZERO, now_s=10.0 + 0.1 * k)
    reason = w.stale_reason(15.0)
    assert reason is not None and 'ahead of the clock' in reason


def test_implausible_motion_is_rejected_and_named():
    w = window()
    assert not w.add(1.0, (0.0, 1e6, 0.0), ZERO, ZERO, now_s=1.0)
    assert not w.add(1.1, (1e6, 0.0, 0.0), ZERO, ZERO, now_s=1.1)
    assert w.rejected['implausible'] == 2 and w.accepted == 0
    reason = w.stale_reason(1.2)
    assert reason is not None and 'implausible' in reason and 'sway' in reason
    assert w.add(1.2, (2.0, -3.0, 0.1), (1.0, 1.0, 0.05), (0.5, 0.5, 0.02), now_s=1.2)   # a real sea


def test_an_input_fault_makes_the_advisor_stale_with_its_reason():
    settings = load_advisor_settings(overrides={'n_runs': 5})
    advisor = LaunchAdvisor(settings, sea_state_by_number(3), 'conventional', simulate=lambda *a, **k: [])
    advisor.add_motion(1.0, ZERO, ZERO, ZERO)
    assert advisor.check_stale(1.1) is None
    advisor.motion.input_fault = '2 publishers on /fpso/odom: the FPSO motion source is ambiguous'
    stale_advisory = advisor.check_stale(1.1)
    assert stale_advisory is not None and '2 publishers on /fpso/odom' in stale_advisory.reason
    assert advisor.predict(1.1).level == 'STALE'
    assert stale_advisory.values['input_fault'].startswith('2 publishers')


@pytest.mark.parametrize('overrides, named', [
    ({'n_rnus': 30}, "'n_rnus'"), ({'n_runs': -5}, 'n_runs'), ({'n_runs': 2.5}, 'n_runs'),
    ({'stale_after_s': 3600.0}, 'stale_after_s'), ({'stale_after_s': 1.95}, 'stale_after_s + check_period_s'),
    ({'check_period_s': 5.0}, 'check_period_s')])
def test_every_core_override_is_checked_by_the_schema(overrides, named):
    with pytest.raises(ParameterError, match=named.replace('+', r'\+')) as error:
        load_advisor_settings(overrides=overrides)
    assert '\n' not in str(error.value)
    with pytest.raises(ParameterError, match=named.replace('+', r'\+')):
        from_mapping(AdvisorSettings, overrides, '--advisor', partial=True, base=load_advisor_settings())


def test_schema_marks_the_fail_safe_settings_read_only_and_bounded():
    items = {item.name: item for item in schema(AdvisorSettings)}
    assert items['stale_after_s'].read_only and items['stale_after_s'].maximum == 2.0
    assert items['check_period_s'].read_only and items['check_period_s'].maximum <= 1.0
    assert not items['n_runs'].read_only
    defaults = load_advisor_settings()
    assert defaults.stale_after_s + defaults.check_period_s <= 2.0
    assert math.isfinite(defaults.future_tolerance_s)
