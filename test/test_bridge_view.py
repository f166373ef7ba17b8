"""The bridge display's rules, on the pure core (no ROS, no browser): rescue_craft_sim.bridge_view."""
from __future__ import annotations

import json
import math

import pytest

from rescue_craft_sim.bridge_view import BridgeView, acceleration_limit_lines, limiting_probability
from rescue_craft_sim.limits import load_limit_policy


class Clock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture
def policy():
    return load_limit_policy()


def values(level='CAUTION', stamp_s=50.0, **extra):
    name = 'accel_z_up_splash'
    out = {'level': level, 'stamp_s': f'{stamp_s:.6f}', 'design': 'conventional', 'limiting_criterion': name,
           'caution_probability': '0.1', 'nogo_probability': '0.1', 'confidence': '0.95',
           f'{name}.p_exceed': '0.0100', f'{name}.p_upper': '0.0308', f'{name}.threshold': '0.65',
           f'{name}.caution_p_exceed': '0.0800', f'{name}.caution_p_upper': '0.1184',
           f'{name}.caution_threshold': '0.275', f'{name}.unit': 'g', 'n_runs': '200', 'n_valid': '200'}
    out.update(extra)
    return out


def test_stale_until_an_advisory_then_its_level_then_stale_when_the_heartbeat_stops(policy):
    clock = Clock()
    view = BridgeView(policy, heartbeat_timeout_s=2.0, steady=clock)
    assert view.shown_level() == ('STALE', 'no advisory received yet')
    view.on_advisory('GO', 'GO: fine', values('GO'))
    assert view.shown_level() == ('GO', '')
    clock.t += 2.0
    assert view.shown_level()[0] == 'GO'  # exactly at the timeout: still fresh
    clock.t += 0.01
    level, why = view.shown_level()
    assert level == 'STALE' and 'heartbeat missing' in why
    view.on_advisory('GO', 'GO: fine', values('GO'))  # the next beat
    assert view.shown_level() == ('GO', '')


def test_heartbeat_rule_off_keeps_an_advisor_that_publishes_only_on_change(policy):
    clock = Clock()
    view = BridgeView(policy, heartbeat_timeout_s=0.0, steady=clock)
    view.on_advisory('NO-GO', 'NO-GO: x', values('NO-GO'))
    clock.t += 3600.0
    assert view.shown_level() == ('NO-GO', '')


def test_qos_events_make_it_stale(policy):
    clock = Clock()
    view = BridgeView(policy, steady=clock)
    view.on_advisory('GO', 'GO', values('GO'))
    view.on_advisor_matched(1)
    view.on_advisor_liveliness(True)
    assert view.shown_level()[0] == 'GO'
    view.on_advisor_liveliness(False)
    assert view.shown_level() == ('STALE', 'advisor lost (QoS liveliness): the last advisory is not current')
    view.on_advisor_liveliness(True)
    view.on_advisor_matched(0)
    assert 'advisor gone' in view.shown_level()[1]


def test_the_advisors_own_stale_and_an_unknown_level_show_stale(policy):
    view = BridgeView(policy, steady=Clock())
    view.on_advisory('STALE', 'STALE: no motion', values('STALE'))
    assert view.shown_level() == ('STALE', '')
    view.on_advisory('MAYBE', 'odd', {})
    assert view.shown_level()[0] == 'STALE' and 'unknown level' in view.snapshot(0.0)['reason']


def test_age_from_the_stamp_or_the_advisors_age_value(policy):
    clock = Clock()
    view = BridgeView(policy, steady=clock)
    view.on_advisory('GO', 'GO', values('GO', stamp_s=50.0))
    assert view.snapshot(ros_now_s=53.5)['age_s'] == pytest.approx(3.5)
    no_stamp = values('GO')
    del no_stamp['stamp_s']
    no_stamp['age_s'] = '4.0'
    view.on_advisory('GO', 'GO', no_stamp)
    clock.t += 0.5
    assert view.snapshot(ros_now_s=0.0)['age_s'] == pytest.approx(4.5)


def test_limiting_probability_is_the_bound_the_decision_compares_with_the_trigger():
    caution = limiting_probability('CAUTION', values())
    assert caution['kind'] == 'CAUTION' and caution['p_upper'] == pytest.approx(0.1184)
    assert caution['trigger'] == pytest.approx(0.1) and caution['triggered'] is True
    assert caution['threshold'] == pytest.approx(0.275) and caution['unit'] == 'g'
    nogo = limiting_probability('NO-GO', values('NO-GO'))
    assert nogo['kind'] == 'NO-GO' and nogo['p_upper'] == pytest.approx(0.0308) and nogo['triggered'] is False
    wire = {'limiting_criterion': 'wire_tension', 'wire_tension.p_upper': '0.02', 'wire_tension.p_exceed': '0',
            'wire_tension.caution_threshold': 'none', 'wire_tension.threshold': '49666.7',
            'nogo_probability': '0.1', 'caution_probability': '0.1'}
    assert limiting_probability('GO', wire)['kind'] == 'NO-GO'  # no CAUTION level: the NO-GO bound
    assert limiting_probability('STALE', {'limiting_criterion': 'none'}) is None


def test_acceleration_limits_follow_the_policy_and_phase(policy):
    def levels(name):
        c = policy.criterion(name)
        return [(c.levels[i - 1], o) for o, i in (('CAUTION', c.caution_above_level),
                                                   ('NO-GO', c.nogo_above_level)) if i is not None]

    launch = acceleration_limit_lines(policy, 'conventional', 'lowering')
    y = sorted((round(l.value_g, 9), l.outcome) for l in launch if l.channel == 'y')
    assert y == sorted([(round(s * v, 9), o) for v, o in levels('accel_y_launch') for s in (1, -1)])
    z = sorted((round(l.value_g, 9), l.outcome) for l in launch if l.channel == 'z')
    # up: the level itself; down: beyond free fall (1 g + level), as the policy judges it
    expected = [(round(v, 9), o) for v, o in levels('accel_z_up_launch')]
    expected += [(round(-(1.0 + v), 9), o) for v, o in levels('accel_z_down_launch')]
    assert z == sorted(expected)
    assert ('CAUTION' in {o for _, o in y}) and ('NO-GO' in {o for _, o in z})
    assert {l.criterion for l in launch} == {'accel_y_launch', 'accel_z_up_launch', 'accel_z_down_launch'}
    splash = acceleration_limit_lines(policy, 'conventional', 'splash_zone')
    assert {l.criterion for l in splash} == {'accel_y_splash', 'accel_z_up_splash', 'accel_z_down_splash'}
    released = acceleration_limit_lines(policy, 'conventional', 'released')
    assert {l.criterion for l in released} == {c.name for c in policy.for_design('conventional')
                                               if c.phase == 'released' and c.info.signal.startswith('accel')}


def test_acceleration_envelope_keeps_every_peak_and_drops_old_and_bad_samples(policy):
    view = BridgeView(policy, history_s=10.0, bin_s=1.0, steady=Clock())
    for k in range(200):  # 20 s at 10 Hz, one spike
        t = 0.1 * k
        a_z = 9.81 * (2.0 if k == 155 else 0.1)
        view.on_craft_accel(t, 0.0, a_z)
    view.on_craft_accel(20.0, math.nan, 0.0)
    accel = view.snapshot(0.0)['accel']
    assert accel['rejected'] == 1
    assert accel['t_s'][0] >= 9.9 - 1e-9 and len(accel['t_s']) <= 11
    assert max(accel['z_max']) == pytest.approx(2.0)  # the spike survives decimation
    assert min(accel['z_min']) == pytest.approx(0.1)
    view.on_craft_accel(1.0, 0.0, 0.0)  # time went back: a new record
    assert view.snapshot(0.0)['accel']['t_s'] == [1.0]


def test_snapshot_is_plain_json(policy):
    view = BridgeView(policy, steady=Clock())
    json.dumps(view.snapshot(0.0), allow_nan=False)
    view.on_advisory('CAUTION', 'CAUTION: x', values())
    view.on_phase('lowering')
    view.on_launch_window('OK', 'launch now', {'wait_s': '0'})
    view.on_craft_accel(1.0, 0.5, -0.5)
    state = view.snapshot(52.0)
    json.dumps(state, allow_nan=False)
    assert state['level'] == 'CAUTION' and state['phase'] == 'lowering' and state['runs'] == '200/200'
    assert state['launch_window']['message'] == 'launch now'


def test_bad_settings_are_refused(policy):
    for kwargs in ({'heartbeat_timeout_s': -1.0}, {'history_s': 0.0}, {'bin_s': math.nan}):
        with pytest.raises(ValueError):
            BridgeView(policy, **kwargs)


def test_page_and_assets_are_all_local(repo_root):
    """No CDN: nothing on the page refers to another host (a bridge has no internet)."""
    web = repo_root / 'rescue_craft_sim' / 'web'
    names = sorted(p.name for p in web.iterdir())
    assert {'index.html', 'bridge.js', 'bridge.css'} <= set(names)
    for path in web.iterdir():
        text = path.read_text(encoding='utf-8')
        for token in ('http://', 'https://', '//cdn', 'src="//', "href='//", 'href="//', '@import', 'url('):
            assert token not in text, f'{path.name} refers to {token!r}'
