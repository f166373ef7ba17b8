"""Fuzzing the bag reader and ``bag-verify`` on mutated bags (hypothesis): a small copy of a
shipped scenario bag (its first messages, rewritten by :class:`BagWriter` in tmp_path, so a
case costs milliseconds) is truncated, has bytes flipped, has the length field of one of its
MCAP records changed, or has its metadata.yaml mangled.

- ``verify_bag`` returns a report whose every damage line is one line, or raises a
  :class:`BagError` of one line; a truncated storage file is never reported sound;
- ``open_bag`` + reading every message decoded either works or raises a one-line
  :class:`BagError`: no other exception reaches the commands (their exit 2 / 1, never a traceback).

The inverted case runs the same property with a verifier that only checks the file's start
(magic), which a truncation gets past: it must be caught.
"""
from __future__ import annotations

import shutil
import struct
from pathlib import Path
from typing import Any, Callable, List, Tuple

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from fuzz_support import CaseCounter, fuzz_settings, one_line, property_fails, run_property
from rescue_craft_sim.bags.common import MCAP_MAGIC, BagError
from rescue_craft_sim.bags.reader import BagWriter, open_bag
from rescue_craft_sim.bags.verify import VerifyReport, verify_bag

SOURCE_BAG = 'ss3_conventional_window'   # every input topic, the radar scans and the latched outputs
MESSAGES_KEPT = 20
U64 = 2 ** 64 - 1


@pytest.fixture(scope='module')
def small_bag(tmp_path_factory, repo_root_module) -> Tuple[Path, bytes, List[int]]:
    """(bag folder, its MCAP bytes, the offsets of its top-level records' length fields)."""
    source = repo_root_module / 'bags' / SOURCE_BAG
    path = tmp_path_factory.mktemp('fuzz_bags') / 'small'
    with open_bag(source) as reader:
        writer = BagWriter(path, compress=True, custom_data=reader.custom_data)
        for info in reader.topics.values():
            writer.add_topic(info.name, info.msgtype, info.qos)
        for k, message in enumerate(reader.messages(decode=False)):
            if k >= MESSAGES_KEPT:
                break
            writer.write(message.topic, message.timestamp_ns, message.raw)
        writer.close()
    (mcap,) = sorted(path.glob('*.mcap'))
    data = mcap.read_bytes()
    assert data.startswith(MCAP_MAGIC) and data.endswith(MCAP_MAGIC)
    assert verify_bag(path).ok
    lengths, pos = [], len(MCAP_MAGIC)
    while pos + 9 <= len(data) - len(MCAP_MAGIC):   # opcode (1) + length (8, little-endian) + body
        lengths.append(pos + 1)
        pos += 9 + struct.unpack_from('<Q', data, pos + 1)[0]
    return path, data, lengths


@pytest.fixture(scope='module')
def repo_root_module() -> Path:
    return Path(__file__).resolve().parent.parent


@st.composite
def mutations(draw, size: int, lengths: List[int]) -> Tuple[str, Any]:
    kind = draw(st.sampled_from(['truncate', 'flip', 'length', 'metadata']))
    if kind == 'truncate':
        return kind, draw(st.one_of(st.integers(0, size - 1), st.integers(size - 40, size - 1)))
    if kind == 'flip':
        return kind, draw(st.lists(st.tuples(st.integers(0, size - 1), st.integers(1, 255)), min_size=1, max_size=4))
    if kind == 'length':
        at = draw(st.sampled_from(lengths))
        return kind, (at, draw(st.one_of(st.sampled_from([0, 1, U64, 2 ** 63, 2 ** 32, size]),
                                         st.integers(0, U64), st.integers(-8, 8))))
    edits = st.one_of(
        st.tuples(st.just('replace'), st.sampled_from(['message_count: ', 'nanoseconds: ', 'path: ', 'name: ',
                                                       'storage_identifier: ', '- ', 'relative_file_paths:']),
                  st.sampled_from(['-1', '1e999', '[]', '{}', '~', '"x"', '&a 1', '*a', '18446744073709551616',
                                   'sqlite3', '../../etc/passwd', ' ', '!!binary AA=='])),
        st.tuples(st.just('cut'), st.integers(0, 4000), st.integers(1, 400)),
        st.tuples(st.just('byte'), st.integers(0, 4000), st.integers(0, 255)))
    return kind, draw(st.lists(edits, min_size=1, max_size=3))


def apply(mutation: Tuple[str, Any], bag: Path, data: bytes) -> bool:
    """Mutate the copy at ``bag`` (its MCAP file and metadata.yaml); True when the storage file
    was cut short (a bag that must never be reported sound)."""
    kind, arg = mutation
    (mcap,) = sorted(bag.glob('*.mcap'))
    raw = bytearray(data)
    truncated = False
    if kind == 'truncate':
        raw = raw[:arg]
        truncated = True
    elif kind == 'flip':
        for at, mask in arg:
            raw[at] ^= mask
    elif kind == 'length':
        at, value = arg
        old = struct.unpack_from('<Q', raw, at)[0]
        new = value if value >= 0 and not -8 <= value < 0 else max(old + value, 0)
        if -8 <= value <= 8 and value not in (0, 1):
            new = max(old + value, 0)
        struct.pack_into('<Q', raw, at, min(new, U64))
    else:
        text = bytearray((bag / 'metadata.yaml').read_bytes())
        for edit in arg:
            if edit[0] == 'replace':
                key, value = edit[1].encode(), edit[2].encode()
                at = text.find(key)
                if at >= 0:
                    end = text.find(b'\n', at)
                    text[at + len(key):end] = value
            elif edit[0] == 'cut' and text:
                start = edit[1] % len(text)
                del text[start:start + edit[2]]
            elif text:
                text[edit[1] % len(text)] = edit[2]
        (bag / 'metadata.yaml').write_bytes(bytes(text))
    mcap.write_bytes(bytes(raw))
    return truncated


def check_bag(verifier: Callable[[Path], VerifyReport], bag: Path, truncated: bool) -> None:
    try:
        report = verifier(bag)
    except BagError as error:
        one_line(str(error))
    except Exception as error:  # noqa: BLE001 - bag-verify would end with a traceback
        raise AssertionError(f'verify: {type(error).__name__}: {error}') from error
    else:
        for damage in report.damage:
            one_line(damage.line(), 'damage line')
        if truncated:
            assert not report.ok, 'a truncated bag was reported sound'
    try:
        with open_bag(bag, require_messages=False) as reader:
            for _message in reader.messages():
                pass
    except BagError as error:
        one_line(str(error))
    except Exception as error:  # noqa: BLE001 - every reader (replay, compare, harness) would crash
        raise AssertionError(f'read: {type(error).__name__}: {error}') from error


def bag_property(verifier: Callable[[Path], VerifyReport], counter: CaseCounter, small_bag: Any, work: Path,
                 examples: int, shrink: bool = True) -> Callable[[], None]:
    source, data, lengths = small_bag

    @fuzz_settings(examples, shrink)
    @given(mutations(len(data), lengths))
    @example(('truncate', len(data) - 1))
    @example(('length', (lengths[-1], U64)))
    @example(('metadata', [('replace', 'message_count: ', '[]')]))
    @example(('metadata', [('replace', '- ', '~')]))
    @example(('flip', [(8919, 1)]))   # a flipped bit inside a zstd chunk: the decompressor's own error
    @example(('metadata', [('replace', 'name: ', '[]')]))              # an unhashable topic name
    @example(('metadata', [('replace', 'path: ', '[]')]))              # an unhashable file name
    @example(('metadata', [('replace', '- ', '../../etc/passwd')]))    # a storage file outside the bag
    @counter
    def test(mutation) -> None:
        bag = work / 'case'
        if bag.exists():
            shutil.rmtree(bag)
        bag.mkdir()
        for original in source.iterdir():   # a fresh copy of the two files
            (bag / original.name).write_bytes(original.read_bytes())
        check_bag(verifier, bag, apply(mutation, bag, data))
    return test


def test_fuzz_mutated_bags(request, small_bag, tmp_path):
    counter = CaseCounter()
    run_property('mutated bags', bag_property(verify_bag, counter, small_bag, tmp_path, 50), counter, request)


def test_fuzz_mutated_bags_inverted_a_verifier_that_reads_only_the_magic_is_caught(request, small_bag, tmp_path):
    def magic_only(bag: Path) -> VerifyReport:
        (mcap,) = sorted(bag.glob('*.mcap'))
        report = VerifyReport(bag, 'mcap')
        if not mcap.read_bytes().startswith(MCAP_MAGIC):
            raise BagError(bag, 'not MCAP')
        return report
    failure = property_fails(bag_property(magic_only, CaseCounter(), small_bag, tmp_path, 40, shrink=False))
    assert 'truncated bag was reported sound' in repr(failure)
