"""``rescue-craft-sim replay`` over real DDS (domain 64): original bytes, original QoS, latching, /clock."""
from __future__ import annotations

import signal

from bag_helpers import PYTHON, recorder_command, start, stop, wait_for_text
from rescue_craft_sim.bags.reader import BagWriter, jazzy_typestore, open_bag, qos_from_dict
from rescue_craft_sim.cli import main as cli_main
from rescue_craft_sim.cli.commands.replay import replay_qos

SENSOR = qos_from_dict({'history': 1, 'depth': 50, 'reliability': 1, 'durability': 2})
LATCHED = qos_from_dict({'history': 3, 'depth': 0, 'reliability': 1, 'durability': 1})  # as DDS reports it
N_ACCEL = 40


def _source_bag(path):
    t = jazzy_typestore().types
    with BagWriter(path) as writer:
        writer.add_topic('/r/status', 'diagnostic_msgs/msg/DiagnosticStatus', [LATCHED])
        writer.add_topic('/r/accel', 'geometry_msgs/msg/AccelStamped', [SENSOR])
        writer.write_message('/r/status', 5_000_000_000, t['diagnostic_msgs/msg/DiagnosticStatus'](
            level=2, name='r', message='latched in the bag', hardware_id='',
            values=[t['diagnostic_msgs/msg/KeyValue'](key='k', value='v')]))
        for i in range(N_ACCEL):
            stamp = t['builtin_interfaces/msg/Time'](sec=5 + i // 10, nanosec=(i % 10) * 100_000_000)
            writer.write_message('/r/accel', 5_000_000_000 + i * 100_000_000, t['geometry_msgs/msg/AccelStamped'](
                header=t['std_msgs/msg/Header'](stamp=stamp, frame_id='world'),
                accel=t['geometry_msgs/msg/Accel'](linear=t['geometry_msgs/msg/Vector3'](x=0.0, y=float(i), z=1.5),
                                                   angular=t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0))))


def test_replay_qos_from_recorded_profiles():
    assert replay_qos([LATCHED]) == replay_qos([LATCHED])
    latched, sensor = replay_qos([LATCHED]), replay_qos([SENSOR])
    assert (latched.latched, latched.reliable, latched.depth) == (True, True, 1)
    assert (sensor.latched, sensor.reliable, sensor.depth) == (False, True, 50)


def test_replay_rejects_bad_input(tmp_path, capsys):
    assert cli_main(['replay', str(tmp_path / 'none')]) == 2
    assert f'bag {tmp_path / "none"}: does not exist' in capsys.readouterr().err
    _source_bag(tmp_path / 'b')
    assert cli_main(['replay', str(tmp_path / 'b'), '--rate', '0']) == 2
    assert cli_main(['replay', str(tmp_path / 'b'), '--topics', '/nope']) == 2
    assert "topic '/nope' is not in the bag" in capsys.readouterr().err


def test_replay_publishes_original_bytes_qos_latching_and_clock(tmp_path):
    domain = 64
    source = tmp_path / 'source'
    _source_bag(source)
    early, late = tmp_path / 'early', tmp_path / 'late'
    # The early recorder runs on the replayed /clock; replay waits until it subscribed.
    rec_early = start(recorder_command(early, 'use_sim_time:=true', 'topics:=[/r/accel, /r/status]'),
                      domain, tmp_path / 'early.log')
    replay = start([PYTHON, '-m', 'rescue_craft_sim.cli', 'replay', str(source), '--rate', '4',
                    '--wait-for-topic', '/r/accel', '--clock-subscribers', '1', '--hold', '200'],
                   domain, tmp_path / 'replay.log')
    rec_late = None
    try:
        wait_for_text(tmp_path / 'replay.log', lambda t: 'all 41 messages published' in t, process=replay)
        # Started after everything was published: only transient-local can give it the status.
        rec_late = start(recorder_command(late, 'topics:=[/r/status]'), domain, tmp_path / 'late.log')
        wait_for_text(tmp_path / 'late.log', lambda t: 'checkpoint: 1 messages' in t, process=rec_late)
        wait_for_text(tmp_path / 'early.log', lambda t: f'checkpoint: {N_ACCEL + 1} messages' in t,
                      process=rec_early)
    finally:
        for process in (rec_late, rec_early, replay):
            if process is not None:
                stop(process, signal.SIGINT)
    with open_bag(source) as reader:
        original = {(m.topic, repr(m.message)) for m in reader.messages()}
        original_ts = {repr(m.message): m.timestamp_ns for m in reader.messages()}
    with open_bag(early) as reader:
        replayed = list(reader.messages())
        assert reader.topics['/r/status'].latched
        assert not reader.topics['/r/accel'].latched
    # the same messages (DDS pads the CDR to 4 bytes, so compare decoded, not raw)
    assert {(m.topic, repr(m.message)) for m in replayed} == original
    # received on the replayed /clock: the recorder's timestamps are bag time (5-9 s), not wall
    # time; the bound is loose (1 s of bag time) because a scheduling pause delays a delivery
    for m in replayed:
        assert abs(m.timestamp_ns - original_ts[repr(m.message)]) <= 1_000_000_000
    with open_bag(late) as reader:
        (status,) = list(reader.messages())
        assert status.message.message == 'latched in the bag'
        assert reader.topics['/r/status'].latched


def test_offline_replay_reports_reproduction_and_a_changed_setting(tmp_path, capsys, monkeypatch):
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'scripts'))
    import record_scenarios
    monkeypatch.setattr(record_scenarios, 'ADVISOR_OVERRIDES', {'n_runs': 2, 'period_s': 5.0, 'workers': 1})
    scenario = record_scenarios.Scenario('3', 'concept', 31, duration_s=8.0)
    record_scenarios.make_scenario(scenario, tmp_path)
    bag = str(tmp_path / scenario.name)
    from rescue_craft_sim.bags.replay_harness import bag_stream
    _inputs, recorded, _custom = bag_stream(bag)
    decided = [r for r in recorded if r.heartbeat_s is None]          # the rest: 1 Hz heartbeats
    assert [r.level == 'STALE' for r in decided] == [True, True, False, False]   # 2 STALE, 2 predictions
    assert cli_main(['replay', bag, '--offline']) == 0
    out = capsys.readouterr().out
    assert f'recorded advisories (heartbeats included): {len(recorded)}, reproduced exactly' in out
    assert cli_main(['replay', bag, '--offline', '--advisor', 'n_runs=3', '--json']) == 0
    import json
    report = json.loads(capsys.readouterr().out)
    predicted = [r for r in recorded if r.level != 'STALE']            # the predictions and their heartbeats
    assert report['recorded'] == len(recorded) and len(report['differences']) == len(predicted)
    assert all(d['values']['n_runs'] == ['2', '3'] for d in report['differences'])
    assert cli_main(['replay', bag, '--offline', '--set', 'winch']) == 2


def test_record_command_refuses_an_existing_bag(tmp_path, capsys):
    (tmp_path / 'b').mkdir()
    assert cli_main(['record', str(tmp_path / 'b')]) == 2
    assert 'refusing to overwrite' in capsys.readouterr().err
    from rescue_craft_sim.cli.commands.record import recorder_arguments
    from argparse import Namespace
    args = Namespace(output=str(tmp_path / 'new'), storage='sqlite3', topics=['/a', 'b'],
                     max_file_size_mb=5.0, max_file_duration_s=0.0, use_sim_time=True)
    ros_args = recorder_arguments(args)
    assert 'storage:=sqlite3' in ros_args and 'topics:=[/a, b]' in ros_args and 'use_sim_time:=true' in ros_args
