"""bag_io without ROS: round trip, crash safety, splitting, and the BagErrors that name the bag."""
from __future__ import annotations

import os
import subprocess
import sys

import pytest
from mcap.reader import make_reader

from rescue_craft_sim.bags.reader import (BagError, BagExistsError, BagStorageError, BagTopicError,
                                     BagTruncatedError, BagTypeError, BagWriter, EmptyBagError,
                                     jazzy_typestore, open_bag, qos_from_dict, read_messages)

TOPIC = '/t/accel'
TYPE = 'geometry_msgs/msg/AccelStamped'
LATCHED = qos_from_dict({'history': 1, 'depth': 1, 'reliability': 1, 'durability': 1})


def accel(i: int):
    ts = jazzy_typestore()
    t = ts.types
    return t[TYPE](header=t['std_msgs/msg/Header'](stamp=t['builtin_interfaces/msg/Time'](sec=i, nanosec=5),
                                                   frame_id='world'),
                   accel=t['geometry_msgs/msg/Accel'](linear=t['geometry_msgs/msg/Vector3'](x=0.0, y=float(i), z=0.0),
                                                      angular=t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)))


def write_bag(path, n: int = 50, storage: str = 'mcap', **kwargs) -> None:
    with BagWriter(path, storage, **kwargs) as writer:
        writer.add_topic(TOPIC, TYPE, [LATCHED])
        for i in range(n):
            writer.write_message(TOPIC, (i + 1) * 100_000_000, accel(i))


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_round_trip_keeps_messages_order_and_qos(tmp_path, storage):
    write_bag(tmp_path / 'b', 50, storage)
    messages = read_messages(tmp_path / 'b')
    assert [m.message.accel.linear.y for m in messages] == [float(i) for i in range(50)]
    assert [m.timestamp_ns for m in messages] == [(i + 1) * 100_000_000 for i in range(50)]
    with open_bag(tmp_path / 'b') as reader:
        info = reader.topics[TOPIC]
        assert (info.msgtype, info.count, info.latched) == (TYPE, 50, True)
        assert info.qos[0].depth == 1


def test_custom_data_round_trip(tmp_path):
    write_bag(tmp_path / 'b', 3, custom_data={'seed': '7', 'design': 'concept'})
    with open_bag(tmp_path / 'b') as reader:
        assert reader.custom_data == {'seed': '7', 'design': 'concept'}


def test_splitting_by_duration_makes_several_files_of_one_bag(tmp_path):
    write_bag(tmp_path / 'b', 50, max_file_duration_s=1.0)  # 10 messages per second of stamps
    files = sorted(p.name for p in (tmp_path / 'b').glob('*.mcap'))
    assert files == [f'b_{k}.mcap' for k in range(5)]
    assert [m.message.accel.linear.y for m in read_messages(tmp_path / 'b')] == [float(i) for i in range(50)]
    for name in files:  # each split is a complete MCAP file of its own
        with open(tmp_path / 'b' / name, 'rb') as stream:
            assert sum(1 for _ in make_reader(stream).iter_messages()) == 10


def test_splitting_by_size(tmp_path):
    write_bag(tmp_path / 'b', 400, max_file_size_bytes=8_000)
    assert len(list((tmp_path / 'b').glob('*.mcap'))) >= 3
    assert len(read_messages(tmp_path / 'b')) == 400


# argv: bag, this folder, storage[, messages, "torn"]. Checkpoints after 80 messages, writes the
# rest (120 unless given) and dies like a SIGKILL (no close, no atexit, no flush); "torn": dies
# inside a last checkpoint, after the storage file and before metadata.yaml.
KILLED_WRITER = r'''
import os, sys
sys.path.insert(0, sys.argv[2])
from test_bag_io import write_bag, accel, TOPIC, TYPE, LATCHED
from rescue_craft_sim.bags.reader import BagWriter
writer = BagWriter(sys.argv[1], sys.argv[3])
writer.add_topic(TOPIC, TYPE, [LATCHED])
for i in range(int(sys.argv[4]) if len(sys.argv) > 4 else 120):
    writer.write_message(TOPIC, (i + 1) * 100_000_000, accel(i))
    if i == 79:
        writer.checkpoint()
if sys.argv[5:] == ['torn']:
    writer._write_metadata = lambda: os._exit(9)
    writer.checkpoint()
os._exit(9)
'''


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_a_writer_that_dies_leaves_every_message_up_to_its_last_checkpoint(tmp_path, storage):
    subprocess.run([sys.executable, '-c', KILLED_WRITER, str(tmp_path / 'b'), os.path.dirname(__file__),
                    storage], check=False)
    messages = read_messages(tmp_path / 'b')
    assert [m.message.accel.linear.y for m in messages] == [float(i) for i in range(80)]


def test_refuses_to_overwrite(tmp_path):
    write_bag(tmp_path / 'b', 3)
    before = sorted(p.name for p in (tmp_path / 'b').iterdir())
    with pytest.raises(BagExistsError, match=r'bag .*b: exists already; refusing to overwrite'):
        BagWriter(tmp_path / 'b')
    assert sorted(p.name for p in (tmp_path / 'b').iterdir()) == before


def test_unknown_storage_and_type_when_writing(tmp_path):
    with pytest.raises(BagStorageError, match="storage 'rosbag1' is not supported"):
        BagWriter(tmp_path / 'b', 'rosbag1')
    with BagWriter(tmp_path / 'c') as writer:
        with pytest.raises(BagTypeError, match="unknown message type 'my_msgs/msg/Thing' of topic '/x'"):
            writer.add_topic('/x', 'my_msgs/msg/Thing')


def _storage_file(bag):
    return next(p for p in bag.iterdir() if p.suffix in ('.mcap', '.db3'))


@pytest.mark.parametrize('keep_fraction', [0.5, 0.9, 0.999])
def test_truncated_mcap_is_a_clear_error_naming_the_bag(tmp_path, keep_fraction):
    bag = tmp_path / 'cut'
    write_bag(bag, 200)
    data = _storage_file(bag).read_bytes()
    _storage_file(bag).write_bytes(data[:int(len(data) * keep_fraction)])
    with pytest.raises(BagTruncatedError) as caught:
        read_messages(bag)
    assert str(caught.value).startswith(f'bag {bag}: ')
    assert 'truncated' in str(caught.value) and 'cut_0.mcap' in str(caught.value)
    assert caught.value.__traceback__ is not None and caught.value.__cause__ is None


def test_corrupted_chunk_is_a_clear_error(tmp_path):
    bag = tmp_path / 'bad'
    write_bag(bag, 200)
    path = _storage_file(bag)
    data = bytearray(path.read_bytes())
    middle = len(data) // 3
    data[middle:middle + 64] = b'\xff' * 64  # inside the chunk of messages
    path.write_bytes(bytes(data))
    with pytest.raises(BagError) as caught:
        read_messages(bag)
    assert str(caught.value).startswith(f'bag {bag}: ')
    assert isinstance(caught.value, (BagTruncatedError, BagStorageError))


def test_corrupted_sqlite_is_a_clear_error(tmp_path):
    bag = tmp_path / 'db'
    write_bag(bag, 100, 'sqlite3')
    path = _storage_file(bag)
    path.write_bytes(path.read_bytes()[:2000])
    with pytest.raises(BagError, match=rf'^bag {bag}: '):
        read_messages(bag)


def test_wrong_storage_is_named(tmp_path):
    bag = tmp_path / 'w'
    write_bag(bag, 5, 'sqlite3')
    db = _storage_file(bag)
    db.rename(bag / 'w_0.mcap')  # a sqlite file where metadata says mcap
    meta = bag / 'metadata.yaml'
    meta.write_text(meta.read_text().replace('sqlite3', 'mcap').replace('w_0.db3', 'w_0.mcap'))
    with pytest.raises(BagStorageError, match=r'w_0.mcap has the wrong format .*sqlite3'):
        read_messages(bag)
    meta.write_text(meta.read_text().replace('storage_identifier: mcap', 'storage_identifier: rosbag1'))
    with pytest.raises(BagStorageError, match='unsupported storage'):
        read_messages(bag)


def test_not_a_bag(tmp_path):
    with pytest.raises(BagError, match='does not exist'):
        open_bag(tmp_path / 'nothing')
    (tmp_path / 'folder').mkdir()
    with pytest.raises(BagStorageError, match='no metadata.yaml'):
        open_bag(tmp_path / 'folder')
    (tmp_path / 'notes.txt').write_text('hello')
    with pytest.raises(BagStorageError, match='not a bag'):
        open_bag(tmp_path / 'notes.txt')


def test_empty_bag_and_missing_topic(tmp_path):
    with BagWriter(tmp_path / 'empty') as writer:
        writer.add_topic(TOPIC, TYPE)
    with pytest.raises(EmptyBagError, match=rf'bag {tmp_path / "empty"}: holds no messages'):
        open_bag(tmp_path / 'empty')
    write_bag(tmp_path / 'b', 3)
    with pytest.raises(BagTopicError, match=r"topic '/advisory' is not in the bag \(it has: /t/accel\)"):
        open_bag(tmp_path / 'b', require_topics=['/advisory'])


def test_unknown_type_in_a_bag(tmp_path):
    """A bag without message definitions whose type the Jazzy typestore does not know."""
    import sqlite3
    bag = tmp_path / 'u'
    write_bag(bag, 3, 'sqlite3')
    db = sqlite3.connect(_storage_file(bag))
    db.execute('DELETE FROM message_definitions')
    db.execute("UPDATE topics SET type = 'my_msgs/msg/Thing'")
    db.commit()
    db.close()
    meta = bag / 'metadata.yaml'
    meta.write_text(meta.read_text().replace(TYPE, 'my_msgs/msg/Thing'))
    with pytest.raises(BagTypeError, match=rf"^bag {bag}: topic '/t/accel' has message type 'my_msgs/msg/Thing'"):
        open_bag(bag)


def test_compressed_mcap_reads_with_both_readers(tmp_path):
    write_bag(tmp_path / 'z', 300, compress=True)
    plain = tmp_path / 'p'
    write_bag(plain, 300)
    size = lambda bag: sum(p.stat().st_size for p in bag.glob('*.mcap'))  # noqa: E731
    assert size(tmp_path / 'z') < size(plain) / 2
    assert [m.message.accel.linear.y for m in read_messages(tmp_path / 'z')] == [float(i) for i in range(300)]
    with open(next((tmp_path / 'z').glob('*.mcap')), 'rb') as stream:
        assert sum(1 for _ in make_reader(stream).iter_messages()) == 300


def test_the_writer_refuses_untested_library_versions(tmp_path, monkeypatch):
    from rescue_craft_sim.bags import writer as bag_writer
    from rescue_craft_sim.bags.reader import BagDependencyError
    monkeypatch.setitem(bag_writer.SUPPORTED_VERSIONS, 'rosbags', ('0.10.0',))
    with pytest.raises(BagDependencyError, match=r'the bag writer supports rosbags 0.10.0, found 0.11.9 '
                                                 r'\(install the pins of requirements.txt\)'):
        BagWriter(tmp_path / 'b')
    assert not (tmp_path / 'b').exists()


def test_mcap_channels_carry_qos_and_jazzy_type_hashes(tmp_path):
    write_bag(tmp_path / 'b', 3)
    with open(next((tmp_path / 'b').glob('*.mcap')), 'rb') as stream:
        reader = make_reader(stream, validate_crcs=True)
        summary = reader.get_summary()
        assert reader.get_header().profile == 'ros2'
    channel = next(iter(summary.channels.values()))
    assert channel.message_encoding == 'cdr'
    # Jazzy's RIHS01 hash of geometry_msgs/msg/AccelStamped (rosidl type description)
    assert channel.metadata['topic_type_hash'] == jazzy_typestore().hash_rihs01(TYPE)
    assert channel.metadata['topic_type_hash'].startswith('RIHS01_')
    assert 'durability: transient_local' in channel.metadata['offered_qos_profiles']
    assert summary.schemas[channel.schema_id].encoding == 'ros2msg'


def test_the_metadata_text_is_emitted_by_libyaml_in_rosbag2_key_order(tmp_path):
    """The recorder checkpoints twice a second: ruamel's pure-Python emitter made that most of a
    loaded recorder's CPU (docs/bags.md, "Checkpoint cost"), so the writer uses libyaml when built."""
    import yaml

    from rescue_craft_sim.bags import writer as bag_writer
    if yaml.__with_libyaml__:
        assert bag_writer._YAML_DUMPER is yaml.CSafeDumper
    write_bag(tmp_path / 'b', 3)
    text = (tmp_path / 'b' / 'metadata.yaml').read_text()
    information = yaml.safe_load(text)['rosbag2_bagfile_information']
    assert list(information)[:3] == ['version', 'storage_identifier', 'relative_file_paths']
    assert information['message_count'] == 3
    assert information['topics_with_message_count'][0]['topic_metadata']['name'] == TOPIC
