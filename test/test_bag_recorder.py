"""bag_recorder over real DDS on loopback: independent MCAP readers, SIGKILL, no overwrite, sqlite3.

Domains 60-63. Each test starts a tiny publisher and the recorder as child processes.
"""
from __future__ import annotations

import re
import signal

import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from bag_helpers import recorder_command, start, start_publisher, stop, wait_for_text
from rescue_craft_sim.bags.reader import BagReader, open_bag
from rescue_craft_sim.bags.verify import verify_bag

ACCEL = '/bagtest/accel'
LATCHED = '/bagtest/latched'
CHECKPOINT = re.compile(r'checkpoint: (\d+) messages')


def _checkpoints(text: str) -> list:
    return [int(n) for n in CHECKPOINT.findall(text)]


def _record(tmp_path, domain_id: int, min_accel_messages: int, sig: int, *params: str):
    """Publisher + recorder; stop the recorder with ``sig`` once a checkpoint holds enough."""
    pub_log, rec_log = tmp_path / 'publisher.log', tmp_path / 'recorder.log'
    bag = tmp_path / 'bag'
    publisher = start_publisher(domain_id, pub_log)
    try:
        wait_for_text(pub_log, lambda t: 'publishing' in t, process=publisher)
        recorder = start(recorder_command(bag, *params), domain_id, rec_log)
        try:
            text = wait_for_text(rec_log, lambda t: any(n >= min_accel_messages for n in _checkpoints(t)),
                                 process=recorder)
        finally:
            status = stop(recorder, sig)
        log = rec_log.read_text()
    finally:
        stop(publisher)
    return bag, status, text, log


def test_mcap_bag_reads_with_the_independent_mcap_readers(tmp_path):
    bag, status, _text, log = _record(tmp_path, 60, 100, signal.SIGINT)
    assert status == 0, log
    assert 'closed' in log
    with open_bag(bag) as reader:
        ours = list(reader.messages())
        topics = reader.topics
    assert topics[ACCEL].msgtype == 'geometry_msgs/msg/AccelStamped'
    # the latched message was published before the recorder existed: transient-local caught it
    assert topics[LATCHED].count == 1
    assert topics[LATCHED].latched
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap'
    latched_meta = next(t['topic_metadata'] for t in meta['topics_with_message_count']
                        if t['topic_metadata']['name'] == LATCHED)
    assert latched_meta['offered_qos_profiles'][0]['durability'] == 'transient_local'
    assert latched_meta['offered_qos_profiles'][0]['reliability'] == 'reliable'

    files = sorted(bag.glob('*.mcap'))
    assert len(files) == 1
    counts, accel_y, types = {}, [], {}
    with open(files[0], 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for schema, channel, _message, decoded in reader.iter_decoded_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            types[channel.topic] = schema.name
            if channel.topic == ACCEL:
                accel_y.append(decoded.accel.linear.y)
            else:
                assert decoded.message == 'latched before recording'
                assert decoded.level == 1  # WARN
        summary = reader.get_summary()
    assert counts == {ACCEL: topics[ACCEL].count, LATCHED: 1}
    assert sum(counts.values()) == len(ours) == meta['message_count']
    assert types == {ACCEL: 'geometry_msgs/msg/AccelStamped', LATCHED: 'diagnostic_msgs/msg/DiagnosticStatus'}
    # the publisher numbers its messages: the recording is gap-free once it has started
    assert accel_y == [accel_y[0] + k for k in range(len(accel_y))]
    assert accel_y == [m.message.accel.linear.y for m in ours if m.topic == ACCEL]
    assert summary.statistics.message_count == len(ours)


def test_sigkill_keeps_every_message_up_to_the_last_checkpoint(tmp_path):
    bag, status, text, _log = _record(tmp_path, 61, 150, signal.SIGKILL)
    assert status == -signal.SIGKILL
    last_logged = _checkpoints(text)[-1]
    with BagReader(bag) as reader:  # opens as it is: no repair step
        messages = list(reader.messages())
    # the bag holds exactly a completed checkpoint: at least the last one logged before the kill
    assert len(messages) >= last_logged
    assert len(messages) in _checkpoints(_log_after(tmp_path))
    accel_y = [m.message.accel.linear.y for m in messages if m.topic == ACCEL]
    assert accel_y == [accel_y[0] + k for k in range(len(accel_y))]
    # and the independent reader agrees, CRCs checked
    with open(next(bag.glob('*.mcap')), 'rb') as stream:
        assert sum(1 for _ in make_reader(stream, validate_crcs=True).iter_messages()) == len(messages)
    # bag-verify: every CRC and count of the killed recording holds (or it says what is incomplete)
    report = verify_bag(bag)
    assert report.ok or all(d.file == 'metadata.yaml' for d in report.damage), [d.line() for d in report.damage]
    assert report.messages == len(messages)


def _log_after(tmp_path) -> str:
    return (tmp_path / 'recorder.log').read_text()


def test_recorder_refuses_to_overwrite_an_existing_bag(tmp_path):
    bag = tmp_path / 'bag'
    bag.mkdir()
    (bag / 'keep.txt').write_text('precious')
    log = tmp_path / 'recorder.log'
    recorder = start(recorder_command(bag), 62, log)
    recorder.wait(timeout=60)
    assert recorder.returncode == 2
    assert 'exists already; refusing to overwrite' in log.read_text()
    assert (bag / 'keep.txt').read_text() == 'precious'
    assert sorted(p.name for p in bag.iterdir()) == ['keep.txt']


def test_sqlite3_storage_with_topic_list_and_sigterm(tmp_path):
    bag, status, _text, log = _record(tmp_path, 63, 50, signal.SIGTERM, 'storage:=sqlite3',
                                      f'topics:=[{ACCEL}]')
    assert status == 0, log
    assert [p.suffix for p in bag.iterdir() if p.name != 'metadata.yaml'] == ['.db3']
    with open_bag(bag) as reader:
        assert set(reader.topics) == {ACCEL}
        assert reader.message_count >= 50


@pytest.mark.parametrize('value', ['flush_period_s:=2.0', 'storage:=rosbag1'])
def test_recorder_rejects_bad_parameters(tmp_path, value):
    log = tmp_path / 'recorder.log'
    recorder = start(recorder_command(tmp_path / 'bag', value), 62, log)
    recorder.wait(timeout=60)
    assert recorder.returncode == 2
    name = value.split(':=')[0]
    assert name.split('_')[0] in log.read_text()
    assert not (tmp_path / 'bag').exists()
