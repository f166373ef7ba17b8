"""Bag integrity without ROS: CRCs written, bit flips detected by bag-verify and refused by replay.

A scenario bag re-written by BagWriter (chunk CRCs) is damaged in two places: a byte inside
a chunk's zstd-compressed data, and a byte inside a message record of an uncompressed
chunk. bag-verify reports each in one line and exits 1; ``replay --offline`` refuses the
bag unless ``--no-verify``. An intact bag verifies, exit 0.
"""
from __future__ import annotations

import os
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader

from rescue_craft_sim.bags.reader import BagWriter, open_bag, read_messages
from rescue_craft_sim.bags.verify import verify_bag
from rescue_craft_sim.cli import main as cli_main
from test_bag_io import KILLED_WRITER, write_bag

REPO = Path(__file__).resolve().parents[1]
SCENARIO = REPO / 'bags' / 'ss5_concept'
SCENARIO_MESSAGES = sum(1 for _ in read_messages(SCENARIO))   # what the rewritten bags must hold


def _rewrite(source: Path, target: Path, compress: bool) -> None:
    """The same messages, topics, QoS and custom data, written by this package's writer."""
    with open_bag(source) as reader:
        with BagWriter(target, compress=compress, custom_data=reader.custom_data) as writer:
            for info in reader.topics.values():
                writer.add_topic(info.name, info.msgtype, info.qos)
            for message in reader.messages(decode=False):
                writer.write(message.topic, message.timestamp_ns, message.raw)


@pytest.fixture(scope='module')
def crc_bags(tmp_path_factory):
    root = tmp_path_factory.mktemp('crc')
    _rewrite(SCENARIO, root / 'zstd', compress=True)
    _rewrite(SCENARIO, root / 'plain', compress=False)
    return root


def _mcap(bag: Path) -> Path:
    return next(bag.glob('*.mcap'))


def _chunk(path: Path, k: int = 0):
    with open(path, 'rb') as stream:
        return make_reader(stream).get_summary().chunk_indexes[k]


def _damaged_copy(bag: Path, tmp_path: Path, offset: int) -> Path:
    copy = tmp_path / f'{bag.name}_flipped'
    shutil.copytree(bag, copy)
    data = bytearray(_mcap(copy).read_bytes())
    data[offset] ^= 0x10  # one bit
    _mcap(copy).write_bytes(bytes(data))
    return copy


def _compressed_data_offset(path: Path) -> int:
    chunk = _chunk(path)
    # chunk record: opcode, length, start, end, size, crc, compression string, data length, data
    return chunk.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + len(chunk.compression) + 8 + chunk.compressed_size // 2


def _message_record_offset(path: Path) -> int:
    """A byte of the payload of a message record (an uncompressed chunk: file offset = record offset)."""
    chunk = _chunk(path)
    assert chunk.compression == ''
    records = chunk.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + 8
    data = path.read_bytes()
    channel, index_at = next(iter(chunk.message_index_offsets.items()))
    _log_time, message_at = struct.unpack_from('<QQ', data, index_at + 9 + 2 + 4)  # its first entry
    assert data[records + message_at] == 0x05  # a message record
    return records + message_at + 9 + 2 + 4 + 8 + 8 + 12  # inside its CDR payload


def test_the_writer_writes_chunk_data_and_summary_crcs(crc_bags):
    path = _mcap(crc_bags / 'zstd')
    data = path.read_bytes()
    with open(path, 'rb') as stream:
        reader = make_reader(stream, validate_crcs=True)  # the mcap library checks them too
        assert sum(1 for _ in reader.iter_messages()) == SCENARIO_MESSAGES
        chunks = reader.get_summary().chunk_indexes
    for chunk in chunks:
        (crc,) = struct.unpack_from('<I', data, chunk.chunk_start_offset + 9 + 24)
        assert crc != 0
    assert struct.unpack_from('<I', data, len(data) - 8 - 4)[0] != 0  # footer: summary CRC


def test_intact_bags_verify(crc_bags, tmp_path, capsys):
    for name in ('zstd', 'plain'):
        report = verify_bag(crc_bags / name)
        assert report.ok and report.messages == SCENARIO_MESSAGES and not report.notes, report.damage
        assert sum(f.crcs_checked for f in report.files) >= 3
    assert cli_main(['bag-verify', str(crc_bags / 'zstd')]) == 0
    assert f'sound: {SCENARIO_MESSAGES} messages' in capsys.readouterr().out
    write_bag(tmp_path / 'split', 50, max_file_duration_s=1.0)
    assert verify_bag(tmp_path / 'split').ok
    write_bag(tmp_path / 'db', 50, 'sqlite3')
    report = verify_bag(tmp_path / 'db')
    assert report.ok and report.messages == 50
    assert 'integrity_check and the message counts only' in report.notes[0]


def test_checked_in_scenario_bags_verify_with_their_crcs():
    for bag in sorted((REPO / 'bags').glob('ss*')):
        report = verify_bag(bag)
        assert report.ok, [d.line() for d in report.damage]
        assert not report.notes, report.notes                  # re-made with the CRC writer
        assert all(f.chunks_without_crc == 0 and f.crcs_checked >= 3 for f in report.files)


@pytest.mark.parametrize('where', ['compressed chunk data', 'message record'])
def test_a_flipped_bit_is_detected_and_replay_refuses_the_bag(crc_bags, tmp_path, capsys, where):
    if where == 'compressed chunk data':
        bag = crc_bags / 'zstd'
        damaged = _damaged_copy(bag, tmp_path, _compressed_data_offset(_mcap(bag)))
    else:
        bag = crc_bags / 'plain'
        damaged = _damaged_copy(bag, tmp_path, _message_record_offset(_mcap(bag)))
    capsys.readouterr()
    assert cli_main(['bag-verify', str(damaged)]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f'{damaged}: DAMAGED: {_mcap(damaged).name}: offset ')
    assert '(chunk 1)' in lines[0]
    assert ('CRC mismatch' in lines[0]) or ('does not decompress' in lines[0])

    assert cli_main(['replay', str(damaged), '--offline']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'fails verification' in err[0] and '--no-verify' in err[0], err


def test_offline_replay_of_an_intact_crc_bag_still_runs(crc_bags, capsys):
    assert cli_main(['replay', str(crc_bags / 'zstd'), '--offline']) == 0
    # verified, then replayed (matching the recorded advisories is test_replay_harness's
    # business: main's model change needs re-made bags)
    assert 'recorded advisories (heartbeats included): ' in capsys.readouterr().out


def test_no_verify_skips_the_check(crc_bags, tmp_path, capsys):
    bag = crc_bags / 'plain'
    damaged = _damaged_copy(bag, tmp_path, _message_record_offset(_mcap(bag)))
    status = cli_main(['replay', str(damaged), '--offline', '--no-verify'])
    err = capsys.readouterr().err
    assert 'fails verification' not in err
    assert status == 2 and 'checksum mismatch' in err  # rosbags' reader checks the CRC it reads too


def test_metadata_counts_are_checked(tmp_path, capsys):
    write_bag(tmp_path / 'b', 20)
    meta = tmp_path / 'b' / 'metadata.yaml'
    meta.write_text(meta.read_text().replace('message_count: 20', 'message_count: 21'))
    assert cli_main(['bag-verify', str(tmp_path / 'b')]) == 1
    out = capsys.readouterr().out
    assert 'metadata.yaml: message_count is 21, the files hold 20 messages' in out
    assert 'topic /t/accel has message_count 21, the files hold 20' in out


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_a_writer_killed_inside_its_checkpoint_leaves_a_sound_bag_with_a_note(tmp_path, storage, capsys):
    """The chaos run's torn checkpoint: metadata.yaml 2 messages behind a sound storage file."""
    subprocess.run([sys.executable, '-c', KILLED_WRITER, str(tmp_path / 'b'), os.path.dirname(__file__),
                    storage, '82', 'torn'], check=False)
    report = verify_bag(tmp_path / 'b')
    assert report.ok and report.messages == 82, [d.line() for d in report.damage]
    assert any('metadata.yaml is behind its storage file(s) by 2 message(s)' in note for note in report.notes)
    assert len(read_messages(tmp_path / 'b')) == 82
    assert cli_main(['bag-verify', str(tmp_path / 'b')]) == 0
    if storage == 'mcap':   # the file's own embedded metadata counts what it holds: the corroboration
        assert report.files[0].embedded_message_count == 82


def test_metadata_behind_without_the_files_own_count_or_mixed_is_damage(tmp_path):
    """Only a torn checkpoint is a note: counts below the files' that the MCAP's embedded metadata
    does not confirm (a metadata.yaml from another copy), or one count below and one above, are damage."""
    write_bag(tmp_path / 'b', 20)
    meta = tmp_path / 'b' / 'metadata.yaml'
    text = meta.read_text()
    meta.write_text(text.replace('message_count: 20', 'message_count: 19'))
    report = verify_bag(tmp_path / 'b')
    assert report.files[0].embedded_message_count == 20   # the close wrote the final count
    assert report.ok and any('behind its storage file(s) by 1 message(s)' in n for n in report.notes)
    # the same lag, but the file's own metadata says something else: not corroborated
    from rescue_craft_sim.bags import verify as bag_verify
    real = bag_verify._McapChecker._rosbag2_metadata
    try:
        bag_verify._McapChecker._rosbag2_metadata = lambda self, body, end: None   # no embedded count
        assert not verify_bag(tmp_path / 'b').ok
    finally:
        bag_verify._McapChecker._rosbag2_metadata = real
    total_below = text.replace('message_count: 20', 'message_count: 19', 1)   # the total only
    assert total_below != text
    meta.write_text(total_below.replace('message_count: 20', 'message_count: 21', 1))   # then one above
    assert not verify_bag(tmp_path / 'b').ok


def test_a_truncated_file_says_where_its_data_ends(tmp_path, capsys):
    write_bag(tmp_path / 'b', 200)
    path = _mcap(tmp_path / 'b')
    path.write_bytes(path.read_bytes()[:-100])
    assert cli_main(['bag-verify', str(tmp_path / 'b')]) == 1
    assert 'no MCAP footer' in capsys.readouterr().out


def test_garbage_metadata_is_one_line_everywhere(tmp_path, capsys):
    bag = tmp_path / 'g'
    write_bag(bag, 5)
    (bag / 'metadata.yaml').write_text('rosbag2_bagfile_information: [garbage\n  : : {')
    assert cli_main(['replay', str(bag), '--offline', '--no-verify']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"rescue-craft-sim replay: error: bag {bag}: metadata.yaml is not valid YAML "
                   "(line 2, column 3: expected ',' or ']', but got ':')"]
    assert cli_main(['bag-verify', str(bag)]) == 1
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1 and 'metadata.yaml: is not valid YAML' in out[0]
    (bag / 'metadata.yaml').write_text('just a string')
    assert cli_main(['replay', str(bag)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'not rosbag2 metadata' in err[0]


def test_nothing_to_verify_is_status_2(tmp_path, capsys):
    assert cli_main(['bag-verify', str(tmp_path / 'none')]) == 2
    (tmp_path / 'folder').mkdir()
    assert cli_main(['bag-verify', str(tmp_path / 'folder')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and 'does not exist' in err[0] and 'no metadata.yaml' in err[1]


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_a_killed_writer_leaves_a_bag_that_verifies(tmp_path, storage):
    subprocess.run([sys.executable, '-c', KILLED_WRITER, str(tmp_path / 'b'), os.path.dirname(__file__),
                    storage], check=False)
    report = verify_bag(tmp_path / 'b')
    assert report.ok and report.messages == 80, [d.line() for d in report.damage]


def test_re_made_scenario_bags_will_carry_crcs(tmp_path, monkeypatch):
    """scripts/record_scenarios.py writes with this writer: a re-made library verifies with CRCs."""
    sys.path.insert(0, str(REPO / 'scripts'))
    import record_scenarios
    from rescue_craft_sim.bags import writer as bag_writer
    assert record_scenarios.BagWriter is bag_writer.BagWriter
    monkeypatch.setattr(record_scenarios, 'ADVISOR_OVERRIDES', {'n_runs': 2, 'period_s': 600.0, 'workers': 1})
    scenario = record_scenarios.Scenario(sea_state='4', design='conventional', seed=7, duration_s=12.0,
                                         rate_hz=10.0)
    record_scenarios.make_scenario(scenario, tmp_path)
    report = verify_bag(tmp_path / scenario.name)
    assert report.ok and not report.notes and sum(f.crcs_checked for f in report.files) >= 3
