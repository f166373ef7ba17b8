"""Offline replay harness: the scenario library replays exactly; the node schedule; re-runs; errors.

The scheduling tests use a stand-in ensemble (test/launch_fakes.py) so they take
milliseconds; the library test runs the real model on every checked-in bag.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from launch_fakes import benign
from test_recovery import assert_one_step_apart
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.bags.compare import first_difference
from rescue_craft_sim.bags.reader import BagTopicError, BagWriter, open_bag
from rescue_craft_sim.ros.conversions import harness_output_message
from rescue_craft_sim.live.message_fields import bag_conventions, fpso_motion, status_fields
from rescue_craft_sim.bags.replay_harness import (HarnessOptions, StreamMessage, bag_lee_advice, bag_stream,
                                                  bag_windows, compare_advisories, replay_bag, rerun_bag, run_harness)

REPO = Path(__file__).resolve().parents[1]
BAGS = REPO / 'bags'
sys.path.insert(0, str(REPO / 'scripts'))
import record_scenarios  # noqa: E402

INDEX = yaml.safe_load((BAGS / 'index.yaml').read_text()) if (BAGS / 'index.yaml').exists() else {}
ENTRIES = INDEX.get('scenarios', [])
needs_library = pytest.mark.skipif(not ENTRIES, reason='bags/index.yaml not made yet (scripts/record_scenarios.py)')


MODEL_CHANGED = ('differs from the bag: if the model, limits, advisor or RAO changed on purpose, '
                 're-make the library (scripts/record_scenarios.py --force) and review bags/index.yaml')
DYNAMICS_TOPICS = ('craft/accel', 'craft/imu', 'wire/tension', 'launch/phase', 'launch/events', 'limit_status')


def fake_ensemble(config, sea, seeds, **_kwargs):
    """Benign launches whose splash acceleration grows with Hs: the decision follows the sea."""
    return [benign(seed, splash_accel_z_up_max_g=0.05 + 0.3 * sea.hs_m, design=config.design) for seed in seeds]


def tiny_scenario(**changes) -> record_scenarios.Scenario:
    fields = dict(sea_state='4', design='conventional', seed=7, duration_s=12.0, rate_hz=10.0)
    fields.update(changes)
    return record_scenarios.Scenario(**fields)


def stream_of(scenario, drop_after_s=None):
    messages = [StreamMessage(t, ns, m) for t, ns, m in record_scenarios.motion_messages(scenario)]
    if drop_after_s is not None:
        messages = [m for m in messages if m.topic == 'sea_state' or m.stamp_ns * 1e-9 <= drop_after_s]
    return messages


# ----------------------------------------------------------------------------- the library

@needs_library
def test_the_library_covers_sea_states_2_to_8_for_both_designs_and_stays_small():
    assert {(e['sea_state'], e['design']) for e in ENTRIES} == {
        (str(ss), d) for ss in range(2, 9) for d in ('conventional', 'concept')}
    total = sum(p.stat().st_size for p in BAGS.rglob('*') if p.is_file())
    assert total < 12e6   # the whole library in git: 10.5 MB with 23 bags (docs/bags.md)
    for entry in ENTRIES:
        with open_bag(BAGS / entry['path']) as reader:
            custom = reader.custom_data
            assert custom['seed'] == str(entry['seed']) and custom['design'] == entry['design']
            assert reader.topics['/advisory'].latched
            assert reader.message_count == entry['messages']
        assert entry['advisory']['level'] in ('GO', 'CAUTION', 'NO-GO')


@pytest.mark.parametrize('entry', ENTRIES, ids=[e['name'] for e in ENTRIES])
def test_each_scenario_bag_replays_to_its_recorded_advisories_exactly(entry):
    result = replay_bag(BAGS / entry['path'])
    assert result.schedule == 'recorded'
    decisions = [a for a in result.recorded_advisories if a.heartbeat_s is None]   # not the 1 Hz heartbeats
    assert len(decisions) == len(entry['advisories']) >= 2
    assert len(result.recorded_advisories) > len(decisions)      # the heartbeats are recorded too
    assert compare_advisories(result.recorded_advisories, result.advisory_records) == [], MODEL_CHANGED
    assert [a.level for a in result.advisories] == [a['level'] for a in entry['advisories']]
    # and what launch_dynamics and limit_monitor published, message for message (numbers to
    # 1e-6 relative: on another CPU the last digits differ, see rescue_craft_sim/bags/compare.py)
    with open_bag(BAGS / entry['path']) as reader:
        for topic in DYNAMICS_TOPICS:
            present = '/' + topic in reader.topics
            recorded = [m.raw for m in reader.messages(['/' + topic], decode=False)] if present else []
            replayed = [record_scenarios.canonical_cdr(harness_output_message(o))
                        for o in result.outputs if o.topic == topic]
            if present:
                found = first_difference(recorded, replayed, reader.topics['/' + topic].msgtype)
                assert found is None, f'{topic}: {found}: {MODEL_CHANGED}'
            else:
                assert replayed == [], topic
            assert len(recorded) > 0 or entry['launch'] is None, topic
        scans = reader.topics['/wave_radar/scan'].count if '/wave_radar/scan' in reader.topics else 0
    # and the launch windows (window scenarios) and the lift window: every message, its level,
    # text and values
    for window, key in (('launch_window', 'windows'), ('lift_window', 'lift_windows')):
        recorded_windows = [(r.stamp_ns, r.level, r.reason, r.values)
                            for r in bag_windows(BAGS / entry['path'], window=window)]
        replayed_windows = [(o.stamp_ns, *status_fields(harness_output_message(o)))
                            for o in result.outputs if o.topic == window]
        assert replayed_windows == recorded_windows, f'{window}: {MODEL_CHANGED}'
        assert bool(recorded_windows) == (key in entry)
    assert result.radar_scans == scans
    # and the lee advice (the lee-advice scenario): message for message, stamp, level, reason, values
    recorded_lee = bag_lee_advice(BAGS / entry['path'])
    assert compare_advisories(recorded_lee, result.lee_records) == [], f'lee_advice: {MODEL_CHANGED}'
    assert [r.stamp_ns for r in result.lee_records] == [r.stamp_ns for r in recorded_lee]
    assert bool(recorded_lee) == ('lee_advice' in entry)


WINDOW_ENTRIES = [e for e in ENTRIES if 'windows' in e]


@needs_library
def test_the_window_scenarios_hold_the_radar_warm_up_then_windows():
    assert {(e['sea_state'], e['design']) for e in WINDOW_ENTRIES} == {('3', 'conventional'), ('6', 'concept')}
    for entry in WINDOW_ENTRIES:
        windows = bag_windows(BAGS / entry['path'])
        # STALE while the radar history fills (the reason names the scans), never a window before
        warm = [w for w in windows if w.reason.startswith('STALE: not enough radar scans')]
        assert len(warm) == entry['windows']['radar_warm_up']['messages'] >= 40
        assert warm[0].reason.startswith('STALE: not enough radar scans: have 1, need 49 for a 120 s history')
        first = next(i for i, w in enumerate(windows) if w.level != 'STALE')
        assert all(w.level == 'STALE' for w in windows[:first])
        assert windows[first].stamp_ns * 1e-9 >= 122.5            # the 49th scan after the clock start
        good = [w for w in windows if w.level != 'STALE']
        assert good and all(w.reason.startswith(('launch now', 'wait', 'no window')) for w in good)
        assert all(w.values['source'] == 'radar' and float(w.values['predictable_s']) > 0 for w in good)


LIFT_WINDOW_ENTRIES = [e for e in ENTRIES if 'lift_windows' in e]


@needs_library
def test_the_lift_window_scenario_judges_haul_ins_on_the_radar_as_the_node_does():
    """The lift window (MODEL.md §13.3) replayed from the bag's radar scans: the node's own
    core with operation recovery, its messages on lift_window, its words a haul-in's."""
    assert [(e['sea_state'], e['design']) for e in LIFT_WINDOW_ENTRIES] == [('3', 'concept')]
    entry = LIFT_WINDOW_ENTRIES[0]
    with open_bag(BAGS / entry['path']) as reader:
        settings = json.loads(reader.custom_data['lift_window_settings'])
        assert 'window_settings' not in reader.custom_data and '/launch_window' not in reader.topics
        names = {m.message.name for m in reader.messages(['/lift_window'])}
    assert names == {'lift_window'} and settings['source'] == 'radar'
    windows = bag_windows(BAGS / entry['path'], window='lift_window')
    warm = [w for w in windows if w.reason.startswith('STALE: not enough radar scans')]
    assert len(warm) == entry['lift_windows']['radar_warm_up']['messages'] >= 40
    good = [w for w in windows if w.level != 'STALE']
    assert good and all(w.values['operation'] == 'recovery' for w in good)
    assert all(w.reason.startswith(('haul in', 'no lift window')) for w in good), {w.reason for w in good}
    assert windows[0].reason == 'STALE: no lift window computed yet'
    # the same bag without its lift-window stage publishes nothing on lift_window
    plain = replay_bag(BAGS / entry['path'], HarnessOptions(lift_windows=False))
    assert not any(o.topic == 'lift_window' for o in plain.outputs)


@needs_library
def test_the_timer_schedule_reproduces_a_scenario_bag_too():
    """Scheduling as the node does, from the bag's inputs alone, gives the recorded advisories."""
    entry = ENTRIES[0]
    result = replay_bag(BAGS / entry['path'], HarnessOptions(schedule='timer'))
    replayed = result.advisory_records
    if not any(r.heartbeat_s is not None for r in result.recorded_advisories):
        # a bag made before the 1 Hz heartbeat: compare what it has
        beats = [r for r in replayed if r.heartbeat_s is not None]
        assert beats and all(r.values['age_s'] for r in beats)
        replayed = [r for r in replayed if r.heartbeat_s is None]
    assert compare_advisories(result.recorded_advisories, replayed) == []


LEE_ENTRIES = [e for e in ENTRIES if 'lee_advice' in e]


@needs_library
def test_the_lee_advice_scenario_takes_the_directions_from_the_topics():
    """The lee-advice session (its exact replay is the library test's): fpso_motion's heading and
    true wave direction in the bag, once a second; the advisor set as `graph --davits
    port,starboard --heading-control 30` sets it; after the advisory a lee advice on both davits
    and four headings, its levels those the index holds (what `predict --sides both
    --heading-offsets -30,-15,15,30 --runs 25` gives for the sea)."""
    assert [(e['sea_state'], e['design']) for e in LEE_ENTRIES] == [('3', 'conventional')]
    entry = LEE_ENTRIES[0]
    with open_bag(BAGS / entry['path']) as reader:
        node = json.loads(reader.custom_data['advisor_node_settings'])
        headings = [m.message for m in reader.messages(['/fpso/heading'])]
        directions = [m.message for m in reader.messages(['/wave_direction'])]
        assert reader.topics['/lee_advice'].latched and reader.topics['/wave_direction'].latched
    assert node == {'davits': 'port,starboard', 'heading_control': '30', 'heading_input': 'topic',
                    'wave_direction_input': 'topic'}
    assert len(headings) == len(directions) >= entry['duration_s'] / 1.1
    # true wave direction = heading - relative (the port side is counter-clockwise from the bow)
    assert {d.vector.x for d in directions} == {(entry['heading_deg'] - entry['waves']['direction_deg']) % 360.0}
    lee = bag_lee_advice(BAGS / entry['path'])
    advisories = bag_stream(BAGS / entry['path'])[1]
    assert len(lee) == len(advisories) == entry['lee_advice']['published']   # one after each advisory
    judged = [r for r in lee if 'held_level' in r.values]
    assert judged and judged[0].stamp_ns == next(a.stamp_ns for a in advisories if a.level != 'STALE')
    levels = {k[:-len('.level')]: v for k, v in judged[-1].values.items() if k.endswith('.level')}
    assert levels == entry['lee_advice']['levels'] and len(levels) == 2 + 4 * 2
    assert judged[-1].values['held_level'] == entry['advisory']['level'] == levels['side.port']
    assert judged[-1].values['heading_deg'] == '30' and judged[-1].values['lee_wall_s'] == 'nan'
    assert all(r.level == 'STALE' for r in lee[:lee.index(judged[0])])


def lee_session(**changes) -> record_scenarios.Scenario:
    """A small lee-advice session: the directions on the topics, both davits, ±30° of heading."""
    fields = dict(waves=(('direction_deg', 60.0),), heading_deg=30.0, label='lee_advice',
                  advisor_node=tuple(sorted(record_scenarios.LEE_ADVICE_NODE_SETTINGS.items())))
    fields.update(changes)
    return tiny_scenario(**fields)


@pytest.mark.parametrize('cut, named', [('fpso/heading', 'no FPSO heading on fpso/heading'),
                                        ('wave_direction', 'no wave direction on wave_direction')])
def test_a_session_whose_direction_topic_is_cut_replays_stale_naming_it_never_a_go(cut, named):
    """The advisor takes the relative wave direction from fpso/heading and wave_direction: a bag
    (here a stream) without one of them replays STALE with a reason naming it, on the recorded
    schedule (a recorded GO made again) and on the node's timers alike, and so does its lee
    advice; with both topics the same session gives its GO and lee advice."""
    scenario = lee_session()
    custom = record_scenarios.custom_data(scenario)
    options = HarnessOptions(schedule='timer', simulate=fake_ensemble, advisor_overrides={'n_runs': 25})
    whole = run_harness(stream_of(scenario), options, custom, end_s=13.0)
    assert [a.level for a in whole.advisories] == ['STALE', 'STALE', 'GO']
    assert whole.lee_records and whole.lee_records[-1].level == 'GO'
    recorded = whole.advisory_records
    cut_stream = [m for m in stream_of(scenario) if m.topic != cut]
    for schedule in ('recorded', 'timer'):
        result = run_harness(cut_stream, HarnessOptions(schedule=schedule, simulate=fake_ensemble,
                                                        advisor_overrides={'n_runs': 25}),
                             custom, recorded if schedule == 'recorded' else (), end_s=13.0)
        levels = {r.level for r in result.advisory_records} | {r.level for r in result.lee_records}
        assert levels == {'STALE'}, schedule
        fresh = [r for r in result.advisory_records if r.stamp_s >= 1.1]
        assert fresh and all(named in r.reason and 'relative wave direction is not known' in r.reason
                             for r in fresh), (schedule, {r.reason for r in fresh})
        assert result.lee_records, schedule


def test_the_window_stage_hears_the_heading_and_wave_direction_too():
    """A window stage with wave_direction_input: topic is fed the same two topics: with both it
    waits for the radar's history, without the heading it is STALE naming it."""
    scenario = lee_session(windows=True, duration_s=6.0)
    custom = record_scenarios.custom_data(scenario)
    messages = stream_of(scenario)
    reasons = {}
    for cut in (None, 'fpso/heading'):
        options = HarnessOptions(schedule='timer', advisor=False, window_settings={'wave_direction_input': 'topic'})
        result = run_harness([m for m in messages if m.topic != cut], options, custom, end_s=7.0)
        reasons[cut] = {o.payload.message for o in result.outputs if o.topic == 'launch_window'}
    assert any(r.startswith('STALE: not enough radar scans') for r in reasons[None])
    assert not any('fpso/heading' in r for r in reasons[None])
    assert 'STALE: no FPSO heading on fpso/heading (wave_direction_input: topic): the relative wave direction ' \
           'is not known' in reasons['fpso/heading']
    assert not any(r.startswith('STALE: not enough radar scans') for r in reasons['fpso/heading'])


RECOVERY_ENTRIES = [e for e in ENTRIES if e.get('operation') == 'recovery']
RECOVERY_STEPS = ('hook_on', 'haul_in', 'lift_off', 'hoist', 'stowed', 'finished')   # its events, in order


@needs_library
def test_the_recovery_scenario_is_a_recovery_started_from_the_bag_custom_data():
    """The bag names its operation; the harness starts that one (launch/start_recovery), and the
    same bag replayed as a launch is not what was recorded."""
    assert [(e['sea_state'], e['design']) for e in RECOVERY_ENTRIES] == [('3', 'conventional')]
    entry = RECOVERY_ENTRIES[0]
    with open_bag(BAGS / entry['path']) as reader:
        assert reader.custom_data['operation'] == 'recovery'
        kinds = [json.loads(m.message.data)['kind'] for m in reader.messages(['/launch/events'])]
        phases = [m.message.data for m in reader.messages(['/launch/phase'])]
    # the recovery's events in order, stowed within the bag, and its outcome in the index
    assert [k for k in kinds if k in RECOVERY_STEPS] == list(RECOVERY_STEPS)
    assert phases[:2] == ['stowed', 'alongside'] and phases[-1] == 'stowed'
    assert entry['launch']['status'] == 'recovered' and entry['launch']['recovery']['stowed_s'] > 0
    as_launch = replay_bag(BAGS / entry['path'], HarnessOptions(operation='launch', advisor=False))
    replayed = [o.payload.phase for o in as_launch.outputs if o.topic == 'launch/phase']
    assert 'alongside' not in replayed and replayed != phases
    with pytest.raises(ValueError, match='operation must be one of'):
        HarnessOptions(operation='rescue')


LAUNCH_RECOVERY_ENTRIES = [e for e in ENTRIES if e.get('operation') == 'launch_recovery']


@needs_library
def test_the_library_has_a_launch_then_recovery_for_each_design():
    assert sorted((e['sea_state'], e['design']) for e in LAUNCH_RECOVERY_ENTRIES) == [
        ('3', 'concept'), ('3', 'conventional')]


@needs_library
@pytest.mark.parametrize('entry', LAUNCH_RECOVERY_ENTRIES, ids=[e['name'] for e in LAUNCH_RECOVERY_ENTRIES])
def test_the_launch_recovery_scenario_recovers_the_launched_craft_where_it_lies(entry):
    """launch/start_launch_recovery, named by the bag (its exact replay is the library test's):
    the launch's phases, then the recovery's from where the launch ended (hand_over); the
    launch's `finished` says released, the last one recovered; and hook-on goes on from the
    launch's state (MODEL.md §13.4): the craft's position and velocity at the launch's last
    sample and one output step later differ by no more than their rates over the step allow
    (a craft placed afloat at rest would jump: it heaves at 0.5 m/s there)."""
    with open_bag(BAGS / entry['path']) as reader:
        custom = reader.custom_data
        events = [json.loads(m.message.data) for m in reader.messages(['/launch/events'])]
        phases = [m.message.data for m in reader.messages(['/launch/phase'])]
        odom = [m.message for m in reader.messages(['/craft/odom'])]
        accel = [m.message for m in reader.messages(['/craft/accel'])]
    assert custom['operation'] == 'launch_recovery' and custom['seed'] == str(entry['seed'])
    # the concept's short hoist below its boom tip reaches the stowed wire length before the keel
    # clears the hoisting height, so it has no `hoisting` phase; its boom then luffs in
    # (`stowing`, the `luff_in` event) before it is stowed (docs/recovery.md)
    conventional = entry['design'] == 'conventional'
    after_lift = ['hoisting'] if conventional else ['stowing']
    assert phases == ['stowed', 'lowering', 'splash_zone', 'released',
                      'alongside', 'hooked', 'lift_off', *after_lift, 'stowed']
    kinds = [e['kind'] for e in events]
    assert [e['detail']['status'] for e in events if e['kind'] == 'finished'] == ['released', 'recovered']
    handed = kinds.index('hand_over')
    assert kinds.index('release') < kinds.index('finished') < handed
    steps = list(RECOVERY_STEPS) if conventional else [
        'hook_on', 'haul_in', 'lift_off', 'luff_in', 'stowed', 'finished']
    assert [k for k in kinds[handed:] if k in steps] == steps and kinds[-1] == 'finished'
    assert entry['launch']['status'] == 'recovered' and entry['launch']['launch_run']['status'] == 'released'
    # the craft in the model plane (the Odometry + AccelStamped conversion the FPSO's uses, z as published)
    side, twist_frame = bag_conventions(custom)
    samples = [fpso_motion(o, a, 0.0, side, twist_frame) for o, a in zip(odom, accel)]
    series = {'time_s': np.array([t for t, _, _, _ in samples])}
    for k, axis in enumerate('yz'):
        series[f'craft_{axis}_m'] = np.array([d[k] for _, d, _, _ in samples])
        series[f'craft_v{axis}_m_s'] = np.array([v[k] for _, _, v, _ in samples])
        series[f'craft_a{axis}_m_s2'] = np.array([a[k] for _, _, _, a in samples])
    launch_end_s = next(e['t_s'] for e in events if e['kind'] == 'end' and e['detail'] == 'released')
    hook_on_s = next(e['t_s'] for e in events if e['kind'] == 'hook_on')
    i = int(np.argmin(np.abs(series['time_s'] - hook_on_s)))
    assert hook_on_s == launch_end_s and series['time_s'][i] == pytest.approx(hook_on_s, abs=1e-9)
    assert_one_step_apart(series, i, series, i + 1, 1.0 / load_launch_config(entry['design']).numerics.output_rate_hz)


# ----------------------------------------------------------------------------- generation

def test_same_seed_gives_the_same_bag_bytes(tmp_path, monkeypatch):
    monkeypatch.setattr(record_scenarios, 'ADVISOR_OVERRIDES', {'n_runs': 2, 'period_s': 600.0, 'workers': 1})
    scenario = tiny_scenario()
    for folder in ('a', 'b'):
        (tmp_path / folder).mkdir()
        record_scenarios.make_scenario(scenario, tmp_path / folder)
    raw = []
    for folder in ('a', 'b'):
        with open_bag(tmp_path / folder / scenario.name) as reader:
            raw.append([(m.topic, m.timestamp_ns, m.raw) for m in reader.messages(decode=False)])
    assert raw[0] == raw[1]
    other = tiny_scenario(seed=8)
    (tmp_path / 'c').mkdir()
    record_scenarios.make_scenario(other, tmp_path / 'c')
    with open_bag(tmp_path / 'c' / other.name) as reader:
        odom_c = [m.raw for m in reader.messages(['/fpso/odom'], decode=False)]
    assert odom_c != [r for t, _, r in raw[0] if t == '/fpso/odom']


# ----------------------------------------------------------------------------- the node's schedule

def test_timer_schedule_mirrors_the_advisor_node():
    options = HarnessOptions(schedule='timer', simulate=fake_ensemble,
                             advisor_overrides={'n_runs': 5, 'period_s': 4.0})
    result = run_harness(stream_of(tiny_scenario()), options, end_s=13.0)
    stamps = [round(a.stamp_s, 6) for a in result.advisories]
    levels = [a.level for a in result.advisories]
    # start-up (ROS time 0, no motion yet: STALE), fresh data at the first check (the
    # "prediction running" STALE, then the prediction), then every period_s from the clock start
    assert levels[0] == 'STALE' and 'no valid FPSO motion' in result.advisories[0].reason
    assert stamps == [0.0, 1.1, 1.1, 5.0, 9.0, 13.0]
    assert levels[1] == 'STALE' and 'prediction running' in result.advisories[1].reason
    assert all(level != 'STALE' for level in levels[2:])
    assert result.advisories[2].values['samples_accepted'] == '2'   # t = 1.0 and 1.1 s


def test_motion_that_stops_turns_the_advisory_stale_within_the_limit():
    options = HarnessOptions(schedule='timer', simulate=fake_ensemble, advisor_overrides={'n_runs': 5})
    result = run_harness(stream_of(tiny_scenario(), drop_after_s=5.0), options, end_s=10.0)
    last_fresh = max(a.stamp_s for a in result.advisories if a.level != 'STALE')
    stale = [a for a in result.advisories if a.level == 'STALE' and a.stamp_s > last_fresh]
    assert stale, 'no STALE after the motion stopped'
    limit = result.settings.stale_after_s   # the node's 1.8 s: STALE within 2 s
    assert 5.0 + limit < stale[0].stamp_s <= 5.0 + limit + 0.1 + 1e-9 <= 5.0 + 2.0  # checked every 0.1 s


def test_recorded_schedule_uses_the_samples_each_advisory_had(tmp_path):
    """A 'live' bag whose advisories came at odd moments: re-made with exactly their inputs."""
    options = HarnessOptions(schedule='timer', simulate=fake_ensemble,
                             advisor_overrides={'n_runs': 5, 'period_s': 3.3})
    live = run_harness(stream_of(tiny_scenario()), options, end_s=13.0)
    recorded = live.advisory_records
    replay = run_harness(stream_of(tiny_scenario()), HarnessOptions(
        schedule='recorded', simulate=fake_ensemble, advisor_overrides={'n_runs': 5, 'period_s': 3.3}),
        recorded=recorded)
    assert compare_advisories(recorded, replay.advisory_records) == []
    # a changed ensemble size is reported, advisory by advisory
    changed = run_harness(stream_of(tiny_scenario()), HarnessOptions(
        schedule='recorded', simulate=fake_ensemble, advisor_overrides={'n_runs': 7}), recorded=recorded)
    differences = compare_advisories(recorded, changed.advisory_records)
    predicted = [r for r in recorded if r.level != 'STALE']
    assert len(differences) == len(predicted)
    assert all(d.values['n_runs'] == ('5', '7') for d in differences)


def test_rerun_with_a_rougher_sea_model_changes_the_advisory(tmp_path, monkeypatch):
    # 200 stand-in runs: enough for the Wilson bound to allow a GO
    monkeypatch.setattr(record_scenarios, 'ADVISOR_OVERRIDES', {'n_runs': 200, 'period_s': 600.0, 'workers': 1})
    scenario = tiny_scenario(sea_state='2')
    record_scenarios.make_scenario(scenario, tmp_path, simulate=fake_ensemble)
    bag = tmp_path / scenario.name
    same = rerun_bag(bag, HarnessOptions(simulate=fake_ensemble))
    assert same.differences == [] and len(same.recorded) >= 2

    def harsher(config, sea, seeds, **kwargs):   # a "changed model": 10x the splash response
        return [benign(seed, splash_accel_z_up_max_g=5.0) for seed in seeds]
    report = rerun_bag(bag, HarnessOptions(simulate=harsher))
    changed = [d for d in report.differences if d.level[0] != d.level[1]]
    decided = [r for r in same.recorded if r.heartbeat_s is None]     # the heartbeats repeat the GO
    assert [r.level for r in decided] == ['STALE', 'STALE', 'GO']
    beats = [r for r in same.recorded if r.heartbeat_s is not None]
    assert beats and {r.level for r in beats} == {'GO'}
    assert [d.level for d in changed] == [('GO', 'NO-GO')] * (1 + len(beats))
    assert 'change level' in report.summary()


def test_a_bag_without_fpso_motion_is_a_clear_error(tmp_path):
    with BagWriter(tmp_path / 'b') as writer:
        writer.add_topic('/other', 'std_msgs/msg/String')
        writer.write('/other', 1, b'\x00\x01\x00\x00\x01\x00\x00\x00\x00\x00\x00\x00')
    with pytest.raises(BagTopicError, match=r"topic '/fpso/odom' is not in the bag"):
        replay_bag(tmp_path / 'b')


def namespaced_copy(source: Path, target: Path, namespaces) -> None:
    """``source``'s messages and custom data under each of ``namespaces`` (a graph of
    ``graph --namespace NS`` names its topics ``/NS/...``)."""
    with open_bag(source) as reader:
        custom = reader.custom_data
        infos = dict(reader.topics)
        messages = list(reader.messages(decode=False))
    with BagWriter(target, custom_data=custom) as writer:
        for ns in namespaces:
            for name, info in infos.items():
                writer.add_topic(f'/{ns}{name}', info.msgtype, info.qos)
        for message in messages:
            for ns in namespaces:
                writer.write(f'/{ns}{message.topic}', message.timestamp_ns, message.raw)


@needs_library
def test_a_namespaced_bag_replays_like_the_plain_one(tmp_path):
    entry = ENTRIES[0]
    plain = replay_bag(BAGS / entry['path'])
    namespaced_copy(BAGS / entry['path'], tmp_path / 'one', ['port'])
    found = replay_bag(tmp_path / 'one')     # the bag's only graph, found by itself
    assert found.motion_samples == plain.motion_samples > 0
    assert compare_advisories(found.recorded_advisories, found.advisory_records) == []
    assert [a.level for a in found.advisories] == [a.level for a in plain.advisories]
    namespaced_copy(BAGS / entry['path'], tmp_path / 'two', ['port', 'starboard'])
    with pytest.raises(BagTopicError, match=r'several namespaces \(/port, /starboard\).*--namespace'):
        replay_bag(tmp_path / 'two')
    chosen = replay_bag(tmp_path / 'two', HarnessOptions(namespace='starboard'))
    assert compare_advisories(chosen.recorded_advisories, chosen.advisory_records) == []
    assert len(chosen.recorded_advisories) == len(plain.recorded_advisories)
    with pytest.raises(BagTopicError, match="'/aft/fpso/odom' is not in the bag"):
        replay_bag(tmp_path / 'two', HarnessOptions(namespace='/aft/'))
