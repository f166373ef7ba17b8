"""The bridge display's rules, on the pure core (no ROS, no browser): rescue_craft_sim.display.bridge_view."""
from __future__ import annotations

import json
import math

import pytest

from rescue_craft_sim.display.bridge_view import BridgeView, acceleration_limit_lines, limiting_probability
from rescue_craft_sim.decision.limits import load_limit_policy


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


def test_the_heartbeat_timeout_is_bounded_by_the_heartbeat_period_and_the_deadline(policy):
    """Longer than the advisor's 1 s heartbeat, at most its 2 s deadline; no 0 = off."""
    for bad in (0.0, 0.5, 1.0, 2.01, 60.0, math.inf, math.nan):
        with pytest.raises(ValueError, match='heartbeat_timeout_s'):
            BridgeView(policy, heartbeat_timeout_s=bad)
    for good in (1.01, 1.5, 2.0):
        assert BridgeView(policy, heartbeat_timeout_s=good).heartbeat_timeout_s == good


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
    assert view.shown_level()[0] == 'STALE'
    assert view.snapshot(0.0)['reason'] == "STALE: unknown advisory level 'MAYBE'"


def test_a_malformed_advisory_is_stale_with_its_reason_and_counted(policy):
    """What the node passes for a level byte 4 (message_fields.read_status): STALE, counted."""
    view = BridgeView(policy, steady=Clock())
    view.on_advisory('GO', 'GO: fine', values('GO'))
    view.on_advisory('STALE', 'STALE: unknown advisory level 4', {}, malformed=True)
    state = view.snapshot(0.0)
    assert (state['level'], state['reason']) == ('STALE', 'STALE: unknown advisory level 4')
    assert state['malformed'] == {'advisory': 1, 'launch_window': 0}
    view.on_launch_window('STALE', 'STALE: unknown launch_window level 9', {}, malformed=True)
    assert view.snapshot(0.0)['malformed'] == {'advisory': 1, 'launch_window': 1}


def test_two_advisory_publishers_make_it_stale_until_one_is_left(policy):
    view = BridgeView(policy, steady=Clock())
    view.on_advisory('GO', 'GO: fine', values('GO'))
    view.on_advisor_matched(1)
    assert view.shown_level() == ('GO', '')
    view.on_advisor_matched(2)
    assert view.shown_level() == ('STALE', 'two advisory publishers: cannot tell which is current')
    view.on_advisory('GO', 'GO: fine', values('GO'))      # each one's advisory changes nothing
    assert view.shown_level()[0] == 'STALE'
    view.on_advisor_matched(1)
    assert view.shown_level() == ('GO', '')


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
    y = sorted((round(line.value_g, 9), line.outcome) for line in launch if line.channel == 'y')
    assert y == sorted([(round(s * v, 9), o) for v, o in levels('accel_y_launch') for s in (1, -1)])
    z = sorted((round(line.value_g, 9), line.outcome) for line in launch if line.channel == 'z')
    # up: the level itself; down: beyond free fall (1 g + level), as the policy judges it
    expected = [(round(v, 9), o) for v, o in levels('accel_z_up_launch')]
    expected += [(round(-(1.0 + v), 9), o) for v, o in levels('accel_z_down_launch')]
    assert z == sorted(expected)
    assert ('CAUTION' in {o for _, o in y}) and ('NO-GO' in {o for _, o in z})
    assert {line.criterion for line in launch} == {'accel_y_launch', 'accel_z_up_launch', 'accel_z_down_launch'}
    splash = acceleration_limit_lines(policy, 'conventional', 'splash_zone')
    assert {line.criterion for line in splash} == {'accel_y_splash', 'accel_z_up_splash', 'accel_z_down_splash'}
    released = acceleration_limit_lines(policy, 'conventional', 'released')
    assert {line.criterion for line in released} == {c.name for c in policy.for_design('conventional')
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
    view.on_launch_window('GO', 'launch now', window_values(stamp_s=51.0, best_start_s=51.0, valid_until_s=56.0))
    view.on_craft_accel(1.0, 0.5, -0.5)
    state = view.snapshot(52.0)
    json.dumps(state, allow_nan=False)
    assert state['level'] == 'CAUTION' and state['phase'] == 'lowering' and state['runs'] == '200/200'
    assert state['launch_window']['message'] == 'launch now'
    assert (state['launch_window']['level'], state['launch_window']['stale_reason']) == ('GO', '')


def window_values(stamp_s=1000.0, best_start_s=1010.0, valid_until_s=1015.0, level='GO', **extra):
    """A launch_window's values as the window node writes them (times '%.6f', exact)."""
    out = {'level': level, 'source': 'radar', 'stamp_s': f'{stamp_s:.6f}', 'best_start_s': f'{best_start_s:.6f}',
           'best_start_in_s': f'{best_start_s - stamp_s:.6g}', 'valid_until_s': f'{valid_until_s:.6f}',
           'predictable_s': '60'}
    out.update(extra)
    return out


class Bridge:
    """A view with a live advisory (GO, 1 Hz beats) and one live window publisher."""

    def __init__(self, policy, advisory='GO'):
        self.clock = Clock()
        self.view = BridgeView(policy, heartbeat_timeout_s=2.0, window_start_grace_s=5.0, steady=self.clock)
        self.advisory = advisory
        self.view.on_advisor_matched(1)
        self.view.on_advisor_liveliness(True)
        self.view.on_window_matched(1)
        self.view.on_window_liveliness(True)
        self.beat()

    def beat(self):
        self.view.on_advisory(self.advisory, f'{self.advisory}: stand-in', values(self.advisory))

    def window(self, level='GO', message='wait 10 s', **times):
        self.view.on_launch_window(level, message, window_values(level=level, **times))

    def advance(self, seconds, advisory_beats=True):
        self.clock.t += seconds
        if advisory_beats:
            self.beat()

    def shown(self, ros_now_s):
        window = self.view.snapshot(ros_now_s)['launch_window']
        return None if window is None else (window['level'], window['stale_reason'])


def test_a_window_is_shown_while_its_publisher_is_matched_alive_and_beating(policy):
    bridge = Bridge(policy)
    assert bridge.shown(1000.0) is None                       # none published
    bridge.window()
    assert bridge.shown(1000.5) == ('GO', '')
    bridge.advance(1.0)
    bridge.window()                                           # its 1 Hz heartbeat
    bridge.advance(2.0)
    assert bridge.shown(1003.0) == ('GO', '')                 # exactly at the timeout: still fresh
    bridge.advance(0.01)
    level, why = bridge.shown(1003.0)
    assert level == 'STALE' and why.startswith('window heartbeat missing') and '(> 2 s)' in why
    bridge.window()
    assert bridge.shown(1003.0) == ('GO', '')
    bridge.view.on_window_liveliness(False)                   # SIGKILL: the writer's lease ran out
    assert bridge.shown(1003.0) == ('STALE', 'window publisher lost (QoS liveliness): the last window is not current')
    bridge.view.on_window_liveliness(True)
    bridge.view.on_window_matched(0)
    assert bridge.shown(1003.0) == ('STALE', 'window publisher gone (QoS matched count 0)')
    bridge.view.on_window_matched(2)
    assert bridge.shown(1003.0) == ('STALE', 'two launch_window publishers: cannot tell which is current')
    bridge.view.on_window_matched(1)
    assert bridge.shown(1003.0) == ('GO', '')


def test_the_lift_window_is_shown_by_the_launch_windows_rules_on_its_own_publisher(policy):
    """A lift window (operation: recovery) beside the launch window: its own QoS events and
    heartbeat, its best haul-in plus grace, the advisory; a stale one never reads "haul in now"."""
    bridge = Bridge(policy)

    def lift(ros_now_s):
        card = bridge.view.snapshot(ros_now_s)['lift_window']
        return None if card is None else (card['level'], card['stale_reason'])
    assert lift(1000.0) is None                                # none published
    bridge.view.on_window_matched(1, 'lift_window')
    bridge.view.on_window_liveliness(True, 'lift_window')
    haul_in = window_values(stamp_s=1000.0, best_start_s=1000.0, valid_until_s=1030.0, operation='recovery')
    bridge.view.on_lift_window('GO', 'haul in now', haul_in)
    bridge.window()
    assert lift(1000.5) == ('GO', '') and bridge.shown(1000.5) == ('GO', '')
    assert bridge.view.snapshot(1000.5)['lift_window']['message'] == 'haul in now'
    # the lift window's publisher lost: the lift window alone goes STALE
    bridge.view.on_window_liveliness(False, 'lift_window')
    assert lift(1000.5) == ('STALE', 'lift window publisher lost (QoS liveliness): the last lift window is not '
                                     'current')
    assert bridge.shown(1000.5) == ('GO', '')
    bridge.view.on_window_liveliness(True, 'lift_window')
    bridge.view.on_window_matched(2, 'lift_window')
    assert lift(1000.5) == ('STALE', 'two lift_window publishers: cannot tell which is current')
    bridge.view.on_window_matched(1, 'lift_window')
    # silent past the heartbeat timeout while the launch window beats on
    bridge.advance(2.5)
    bridge.window()
    level, why = lift(1002.5)
    assert level == 'STALE' and why.startswith('lift window heartbeat missing: nothing from lift_window')
    assert bridge.shown(1002.5) == ('GO', '')
    bridge.view.on_lift_window('GO', 'haul in now', haul_in)
    assert lift(1005.0) == ('GO', '')                          # best haul-in + 5 s grace: still shown
    assert lift(1005.5) == ('STALE', 'best haul-in 1000.0 s has passed (grace 5 s)')
    # never "haul in now" beside a STALE advisory
    bridge.view.on_advisory('STALE', 'STALE: no valid FPSO motion', values('STALE'))
    assert lift(1001.0) == ('STALE', 'advisory STALE')
    # the window node's own STALE, and a malformed lift window, counted apart from the launch window's
    bridge.beat()
    bridge.view.on_lift_window('STALE', 'STALE: no valid radar input for 8.0 s', {'operation': 'recovery'})
    assert lift(1001.0) == ('STALE', 'no valid radar input for 8.0 s')
    bridge.view.on_lift_window('STALE', 'STALE: unknown lift_window level 9', {}, malformed=True)
    assert bridge.view.snapshot(1001.0)['malformed'] == {'advisory': 0, 'launch_window': 0, 'lift_window': 1}


def test_a_window_past_its_best_start_plus_grace_or_its_validity_is_stale(policy):
    bridge = Bridge(policy)
    bridge.window(stamp_s=1000.0, best_start_s=1010.0, valid_until_s=1030.0)
    assert bridge.shown(1015.0) == ('GO', '')                 # best start + 5 s grace: still shown
    level, why = bridge.shown(1015.001)
    assert level == 'STALE' and why == 'best start 1010.0 s has passed (grace 5 s)'
    bridge.window(stamp_s=1000.0, best_start_s=1010.0, valid_until_s=1012.0)
    assert bridge.shown(1012.0) == ('GO', '')
    assert bridge.shown(1012.5) == ('STALE', 'window valid until 1012.0 s; now 1012.5 s')
    assert bridge.shown(math.nan)[1] == 'no clock to check the window against (ROS time nan)'


def test_a_timed_entry_window_holds_until_its_water_entry_passes(policy):
    """The winch starts now (best start = stamp); the entry after the hold is what must not pass."""
    bridge = Bridge(policy)
    bridge.window(message='launch now, hold, enter the water in 40 s', stamp_s=1000.0, best_start_s=1000.0,
                  valid_until_s=1045.0, timed_entry='true', best_entry_s='1040.000000')
    assert bridge.shown(1020.0) == ('GO', '')
    assert bridge.shown(1045.5)[1] == 'best water entry 1040.0 s has passed (grace 5 s)'


def test_a_window_without_exact_times_is_stale(policy):
    """Under wall time '%.6g' writes 1.79804e+09 (10^4 s resolution): nothing can be checked
    against that. Exact decimals ('%.6f') and short '%.6g' sim times are read."""
    bridge = Bridge(policy)
    bridge.view.on_launch_window('GO', 'launch now', {**window_values(), 'valid_until_s': '1.79804e+09'})
    assert bridge.shown(1000.0) == ('STALE', "window valid_until_s '1.79804e+09' is not exact to 1 s")
    bridge.view.on_launch_window('GO', 'launch now', {**window_values(), 'best_start_s': 'nan'})
    assert bridge.shown(1000.0) == ('STALE', "window best_start_s 'nan' is not a time")
    no_time = window_values()
    del no_time['valid_until_s']
    bridge.view.on_launch_window('GO', 'launch now', no_time)
    assert bridge.shown(1000.0) == ('STALE', 'window without valid_until_s')
    bridge.view.on_launch_window('GO', 'launch now', {**window_values(), 'best_start_s': '1010',
                                                      'valid_until_s': '1015.5'})
    assert bridge.shown(1000.0) == ('GO', '')


def test_the_windows_own_stale_and_a_malformed_window_are_stale_with_their_reason(policy):
    bridge = Bridge(policy)
    bridge.view.on_launch_window('STALE', 'STALE: no launch window computed yet', {'stamp_s': '1000.000000'})
    assert bridge.shown(1000.0) == ('STALE', 'no launch window computed yet')
    bridge.view.on_launch_window('STALE', 'STALE: unknown launch_window level 9', {}, malformed=True)
    assert bridge.shown(1000.0) == ('STALE', 'unknown launch_window level 9')
    bridge.view.on_launch_window('SOON', 'launch now', window_values())
    assert bridge.shown(1000.0) == ('STALE', "unknown launch_window level 'SOON'")


def timeline(bridge, ros_now_s):
    return bridge.view.snapshot(ros_now_s)['launch_window']['timeline']


def test_the_window_timeline_gives_the_window_in_seconds_from_now(policy):
    """Best start, validity and candidates as s from ROS now on the search horizon's axis;
    STALE (expired, or the advisory STALE) greys it with the window's reason."""
    bridge = Bridge(policy)
    candidates = [{'start_s': 1000.0 + 5.0 * k, 'p_exceed': 0.01, 'level': 'GO'} for k in range(19)]
    bridge.window(stamp_s=1000.0, best_start_s=1010.0, valid_until_s=1015.0, candidates=json.dumps(candidates))
    line = timeline(bridge, 1002.0)
    assert line['horizon_s'] == 90.0 and line['stale'] is False and line['level'] == 'GO'
    assert (line['best_start_in_s'], line['valid_from_in_s'], line['valid_until_in_s']) == (8.0, -2.0, 13.0)
    assert [c['in_s'] for c in line['candidates']][:3] == [-2.0, 3.0, 8.0] and len(line['candidates']) == 19
    assert line['timed_entry'] is False and line['best_entry_in_s'] is None
    json.dumps(line, allow_nan=False)
    line = timeline(bridge, 1015.5)                           # best start + grace passed: expired
    assert line['stale'] is True and line['stale_reason'] == 'best start 1010.0 s has passed (grace 5 s)'
    assert line['best_start_in_s'] == -5.5
    bridge.advisory = 'STALE'
    bridge.beat()
    line = timeline(bridge, 1002.0)
    assert (line['stale'], line['stale_reason']) == (True, 'advisory STALE')


def test_the_timeline_of_a_timed_entry_and_of_unreadable_candidates(policy):
    bridge = Bridge(policy)
    bridge.window(stamp_s=1000.0, best_start_s=1000.0, valid_until_s=1045.0, timed_entry='true',
                  best_entry_s='1040.000000', candidates=json.dumps([{'start_s': 1000.0, 'entry_s': 1030.0,
                                                                      'level': 'CAUTION'}]))
    line = timeline(bridge, 1001.0)
    assert line['timed_entry'] is True and line['best_entry_in_s'] == 39.0
    assert line['candidates'] == [{'in_s': 29.0, 'level': 'CAUTION'}]   # entries on a timed axis
    for bad in ('not json', '{"a": 1}', '[1, {"start_s": "x", "level": "GO"}, {"start_s": 1, "level": "SOON"}]'):
        bridge.window(candidates=bad)
        assert timeline(bridge, 1001.0)['candidates'] == []
    assert BridgeView(policy, window_horizon_s=120.0).window_horizon_s == 120.0
    with pytest.raises(ValueError, match='window_horizon_s'):
        BridgeView(policy, window_horizon_s=0.0)


def test_a_window_is_never_go_beside_a_stale_advisory(policy):
    bridge = Bridge(policy)
    bridge.window()
    assert bridge.shown(1000.0) == ('GO', '')
    bridge.advance(2.5, advisory_beats=False)                 # the advisory's heartbeat stops
    bridge.window()                                           # the window node still beats
    state = bridge.view.snapshot(1000.0)
    assert state['level'] == 'STALE'
    assert (state['launch_window']['level'], state['launch_window']['stale_reason']) == ('STALE', 'advisory STALE')
    assert state['launch_window']['published_level'] == 'GO'
    bridge.beat()
    assert bridge.shown(1000.0) == ('GO', '')
    bridge.advisory = 'STALE'                                 # the advisor's own STALE
    bridge.beat()
    assert bridge.shown(1000.0) == ('STALE', 'advisory STALE')
    bridge.advisory = 'NO-GO'                                 # a NO-GO advisory leaves the window as it is
    bridge.beat()
    assert bridge.shown(1000.0) == ('GO', '')


def test_bad_settings_are_refused(policy):
    for kwargs in ({'heartbeat_timeout_s': -1.0}, {'history_s': 0.0}, {'bin_s': math.nan},
                   {'window_start_grace_s': -1.0}, {'window_start_grace_s': math.inf}):
        with pytest.raises(ValueError):
            BridgeView(policy, **kwargs)


def test_page_and_assets_are_all_local(repo_root):
    """No CDN: nothing on the page refers to another host (a bridge has no internet)."""
    web = repo_root / 'rescue_craft_sim' / 'display' / 'web'
    names = sorted(p.name for p in web.iterdir())
    assert {'index.html', 'bridge.js', 'bridge.css'} <= set(names)
    for path in web.iterdir():
        text = path.read_text(encoding='utf-8')
        for token in ('http://', 'https://', '//cdn', 'src="//', "href='//", 'href="//', '@import', 'url('):
            assert token not in text, f'{path.name} refers to {token!r}'


# -- the side view (the scene node's geometry as 2-D points for the page) ---------------------
from pathlib import Path  # noqa: E402
from types import SimpleNamespace  # noqa: E402

from rescue_craft_sim.bags.reader import open_bag  # noqa: E402
from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.live.message_fields import roll_from_quaternion  # noqa: E402
from rescue_craft_sim.live.scene import DEFAULT_DECK_HEIGHT_M, scene_geometry  # noqa: E402

BAGS = Path(__file__).resolve().parents[1] / 'bags'
FEED = {'/fpso/odom': 'on_fpso_odom', '/nock/odom': 'on_nock_odom', '/craft/odom': 'on_craft_odom',
        '/wire/tension': 'on_wire_tension', '/sea_state': 'on_sea_state'}


def geometries(side='port'):
    return {d: scene_geometry(load_launch_config(d), side, DEFAULT_DECK_HEIGHT_M) for d in ('conventional', 'concept')}


def odom(y, z, roll, t_s=1.0):
    return SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=int(t_s), nanosec=0)), child_frame_id='c',
                           pose=SimpleNamespace(pose=SimpleNamespace(
                               position=SimpleNamespace(x=0.0, y=y, z=z),
                               orientation=SimpleNamespace(x=math.sin(roll / 2), y=0.0, z=0.0, w=math.cos(roll / 2)))))


def pose_of(message):
    p, o = message.pose.pose.position, message.pose.pose.orientation
    return p.y, p.z, roll_from_quaternion(o.x, o.y, o.z, o.w)


def fresh_view(policy, clock, side='port', design='conventional'):
    view = BridgeView(policy, design=design, heartbeat_timeout_s=2.0, steady=clock, scene_geometries=geometries(side))
    view.on_advisor_matched(1)
    view.on_advisory('GO', 'GO: fine', values('GO', design=design))
    return view


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_the_drawn_craft_follows_the_published_pose_and_the_wire_joins_head_and_craft(policy, design):
    clock = Clock()
    view = fresh_view(policy, clock, design=design)
    config = load_launch_config(design)
    latest, count, checked = {}, 0, 0
    with open_bag(BAGS / f'ss5_{design}') as reader:
        for m in reader.messages():
            if m.topic == '/launch/phase':
                view.on_phase(m.message.data)
            elif m.topic in FEED:
                getattr(view, FEED[m.topic])(m.message)
                latest[m.topic] = m.message
            else:
                continue
            count += 1
            if count % 97 or '/craft/odom' not in latest or '/nock/odom' not in latest:
                continue
            side = view.snapshot(50.0)['side_view']
            json.dumps(side, allow_nan=False)
            y, z, theta = pose_of(latest['/craft/odom'])
            craft = side['craft']
            assert craft['cog'] == pytest.approx([y, z], abs=1e-9)    # port: u = y
            centre = [sum(c[0] for c in craft['corners']) / 4, sum(c[1] for c in craft['corners']) / 4]
            # the box's centre is the CoG (h_g = h/2), its size the craft's, within a mm
            assert centre == pytest.approx([y, z], abs=1e-3)
            assert math.dist(craft['corners'][0], craft['corners'][1]) == pytest.approx(config.craft.beam_m)
            assert math.dist(craft['corners'][1], craft['corners'][2]) == pytest.approx(config.craft.height_m)
            assert craft['angle_deg'] == pytest.approx(math.degrees(theta), abs=1e-9)
            if side['phase'] == 'released':
                assert side['wire'] is None
            else:
                top, bottom = side['wire']['points']
                assert top == side['head'] and bottom == side['hook']
                assert math.dist(bottom, [y, z]) == pytest.approx(config.wire.hook_to_cog_m, rel=1e-9)
                if design == 'conventional':
                    ny, nz, _ = pose_of(latest['/nock/odom'])
                    assert top == pytest.approx([ny, nz], abs=1e-9)
            checked += 1
    assert checked > 20


def test_a_starboard_side_view_is_drawn_outboard_and_moves_with_the_craft(policy):
    clock = Clock()
    view = fresh_view(policy, clock, side='starboard')
    view.on_fpso_odom(odom(0.0, -5.0, 0.0))
    view.on_nock_odom(odom(-31.0, 26.0, 0.0))
    view.on_craft_odom(odom(-31.0, 15.0, 0.0))
    first = view.snapshot(1.0)['side_view']
    assert first['craft']['cog'] == pytest.approx([31.0, 15.0]) and first['head'] == pytest.approx([31.0, 26.0])
    view.on_craft_odom(odom(-31.4, 9.5, 0.05))
    moved = view.snapshot(1.0)['side_view']['craft']
    assert moved['cog'] == pytest.approx([31.4, 9.5])
    assert moved['angle_deg'] == pytest.approx(-math.degrees(0.05))   # model angle: mirrored for starboard
    assert moved['corners'] != first['craft']['corners']


def test_fender_contact_is_the_craft_against_the_side_shell(policy):
    clock = Clock()
    view = fresh_view(policy, clock)
    geometry = geometries()['conventional']
    shell_m, half_craft_m = 0.5 * geometry.beam_m, 0.5 * geometry.craft_beam_m
    view.on_fpso_odom(odom(0.0, geometry.cog_z_m, 0.0))
    view.on_nock_odom(odom(shell_m + geometry.davit_outreach_m, 26.0, 0.0))
    view.on_craft_odom(odom(shell_m + half_craft_m + 0.40, 15.0, 0.0))
    fender = view.snapshot(1.0)['side_view']['fender']
    assert fender['contact'] is False and fender['clearance_m'] == pytest.approx(0.40)
    view.on_craft_odom(odom(shell_m + half_craft_m - 0.12, 15.0, 0.0))
    fender = view.snapshot(1.0)['side_view']['fender']
    assert fender['contact'] is True and fender['indentation_m'] == pytest.approx(0.12)
    # the hull rolled towards the craft (launch side down): the shell above the waterline leans out
    roll = math.radians(-2.0)
    view.on_fpso_odom(odom(0.0, geometry.cog_z_m, roll))
    view.on_craft_odom(odom(shell_m + half_craft_m + 0.40, 15.0, 0.0))
    lean_m = shell_m / math.cos(roll) - math.tan(roll) * (15.0 - geometry.cog_z_m) - shell_m
    fender = view.snapshot(1.0)['side_view']['fender']
    assert fender['clearance_m'] == pytest.approx(0.40 - lean_m) and lean_m > 0.4 and fender['contact']


def test_the_side_view_is_stale_with_the_advisory_and_with_its_own_inputs(policy):
    clock = Clock()
    view = fresh_view(policy, clock)
    view.on_fpso_odom(odom(0.0, -5.0, 0.0))
    view.on_nock_odom(odom(31.0, 26.0, 0.0))
    side = view.snapshot(1.0)['side_view']
    assert side['stale'] is False and side['ready'] is True and side['craft'] is None
    view.on_phase('lowering')   # a launch under way without a craft pose
    assert 'craft/odom silent during lowering' in view.snapshot(1.0)['side_view']['stale_reason']
    view.on_craft_odom(odom(31.0, 15.0, 0.0))
    assert view.snapshot(1.0)['side_view']['stale'] is False
    clock.t += 2.5   # nothing for longer than the heartbeat timeout: the advisory is STALE too
    side = view.snapshot(1.0)['side_view']
    assert side['stale'] is True
    assert side['stale_reason'].startswith('advisory STALE')
    assert 'fpso/odom silent for 2.5 s (hull)' in side['stale_reason']
    assert side['craft'] is not None   # still drawn (greyed) with the last poses


def test_a_view_without_geometry_has_no_side_view_and_a_bad_pose_is_counted(policy):
    clock = Clock()
    assert BridgeView(policy, steady=clock).snapshot(1.0)['side_view'] is None
    view = fresh_view(policy, clock)
    view.on_fpso_odom(odom(float('nan'), -5.0, 0.0))
    side = view.snapshot(1.0)['side_view']
    assert side['rejected'] == 1 and side['ready'] is False and 'no fpso/odom received' in side['stale_reason']


def test_probabilities_reach_the_page_in_one_format(policy):
    lim = limiting_probability('CAUTION', values())
    assert (lim['p_text'], lim['p_upper_text'], lim['trigger_text'], lim['confidence_text']) == \
        ('8.0 %', '11.8 %', '10.0 %', '95 %')
    assert limiting_probability('NO-GO', values())['p_upper_text'] == '3.1 %'


def test_the_lee_advice_is_shown_with_each_side_and_heading_and_stale_with_the_advisory(policy):
    clock = Clock()
    view = BridgeView(policy, heartbeat_timeout_s=2.0, steady=clock)
    assert view.snapshot(60.0)['lee_advice'] is None   # none published: no card
    view.on_advisory('NO-GO', 'NO-GO: accel_y_splash ...', values('NO-GO'))
    advice = 'NO-GO now on the port davit; GO on the starboard davit'
    view.on_lee_advice('GO', advice, {'lee': 'starboard', 'held_side': 'port', 'heading_deg': '45',
                                      'side.port.level': 'NO-GO', 'side.port.lee': 'false',
                                      'side.starboard.level': 'GO', 'side.starboard.lee': 'true',
                                      'heading.+15.port.level': 'NO-GO', 'heading.+15.port.heading_deg': '60'})
    lee = view.snapshot(60.0)['lee_advice']
    assert (lee['level'], lee['advice'], lee['lee'], lee['stale_reason']) == ('GO', advice, 'starboard', '')
    assert {'key': 'side.starboard', 'level': 'GO', 'heading_deg': None, 'lee': True} in lee['judged']
    assert {'key': 'heading.+15.port', 'level': 'NO-GO', 'heading_deg': '60', 'lee': False} in lee['judged']
    json.dumps(view.snapshot(60.0))
    view.on_advisory('STALE', 'STALE: last valid FPSO motion sample is 2.0 s old', values('STALE'))
    lee = view.snapshot(60.0)['lee_advice']
    assert (lee['level'], lee['stale_reason'], lee['advice'], lee['judged']) == ('STALE', 'advisory STALE', '', [])
    view.on_advisory('NO-GO', 'NO-GO: accel_y_splash ...', values('NO-GO'))
    clock.t += 2.5   # the advice silent (the advisory beats on)
    view.on_advisory('NO-GO', 'NO-GO: accel_y_splash ...', values('NO-GO'))
    lee = view.snapshot(60.0)['lee_advice']
    assert lee['level'] == 'STALE' and lee['stale_reason'].startswith('lee advice silent for 2.5 s')


def test_the_recovery_advisory_is_shown_and_stale_with_the_advisory(policy):
    clock = Clock()
    view = BridgeView(policy, heartbeat_timeout_s=2.0, steady=clock)
    assert view.snapshot(60.0)['recovery_advisory'] is None   # none published: no card
    view.on_advisory('GO', 'GO: every criterion below its trigger', values('GO'))
    reason = 'NO-GO: accel_y_launch (recovery: horizontal acceleration, hoisting beside the hull) ...'
    view.on_recovery_advisory('NO-GO', reason, {**values('NO-GO'), 'operation': 'recovery',
                                                 'recovery.runs_with_recontact': '3',
                                                 'recovery.runs_with_liftoff_snap': '1',
                                                 'recovery.dnv_hoist_outruns_water': 'false'})
    shown = view.snapshot(60.0)['recovery_advisory']
    assert (shown['level'], shown['reason'], shown['stale_reason']) == ('NO-GO', reason, '')
    assert (shown['runs_with_recontact'], shown['runs_with_liftoff_snap']) == ('3', '1')
    assert shown['limiting']['criterion'] == limiting_probability('NO-GO', values('NO-GO'))['criterion']
    json.dumps(view.snapshot(60.0))
    # a recovery GO is never shown beside a STALE advisory
    view.on_recovery_advisory('GO', 'GO: every criterion below its trigger', values('GO'))
    view.on_advisory('STALE', 'STALE: last valid FPSO motion sample is 2.0 s old', values('STALE'))
    shown = view.snapshot(60.0)['recovery_advisory']
    assert (shown['level'], shown['stale_reason'], shown['reason'], shown['limiting']) == \
        ('STALE', 'advisory STALE', '', None)
    view.on_advisory('GO', 'GO: every criterion below its trigger', values('GO'))
    assert view.snapshot(60.0)['recovery_advisory']['level'] == 'GO'
    clock.t += 2.5   # the recovery silent (the advisory beats on)
    view.on_advisory('GO', 'GO: every criterion below its trigger', values('GO'))
    shown = view.snapshot(60.0)['recovery_advisory']
    assert shown['level'] == 'STALE' and shown['stale_reason'].startswith('recovery advisory silent for 2.5 s')
    view.on_recovery_advisory('STALE', 'STALE: recovery advisory running: an ensemble of recoveries after the '
                              'GO advisory', {})
    assert view.snapshot(60.0)['recovery_advisory']['stale_reason'].startswith('recovery advisory running')
    view.on_recovery_advisory('GO', 'GO', values('GO'), malformed=True)   # unreadable: STALE, counted
    assert view.snapshot(60.0)['recovery_advisory']['level'] == 'STALE'
    assert view.snapshot(60.0)['malformed']['recovery_advisory'] == 1
