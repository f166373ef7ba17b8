"""Bag integrity: every MCAP CRC, every record, and metadata.yaml's counts against the files.

Pure core: no rclpy, no rosbags (an independent parse of the MCAP format, so a reader's
bug cannot hide damage). :func:`verify_bag` returns a :class:`VerifyReport`; each damage is
one :class:`Damage` (file, where, what) that prints as one line.

MCAP, per storage file:

- start and end magic, the footer, every record's length within the file;
- each chunk: decompresses (zstd, lz4 or none) to its stated size, its CRC-32 matches
  (a chunk written without CRC, as rosbags writes them, is counted in ``chunks_without_crc``
  and reported as a note: only its structure can be checked), its records parse, every
  message is on a channel the file defines;
- each message index: every entry points at a message record of its channel and log time
  in the chunk before it, and it lists all of them;
- the data-end CRC over the data section and the footer's summary CRC, where present;
- the summary: statistics and chunk indexes agree with what the data section holds.

metadata.yaml (bag folders): it parses; its storage files exist; its message counts (total,
per topic, per file) equal the messages actually in the files. Counts that are all *below* the
sound files' are a note, not damage, when each MCAP file's own embedded rosbag2 metadata (the
writer writes one with the data at every checkpoint) counts exactly what the file holds: a
writer stopped between its checkpoint's two writes (the storage file, then metadata.yaml)
leaves metadata.yaml one checkpoint behind, and no message is lost. Any other mismatch, and a
count above the files', is damage.

sqlite3: ``PRAGMA integrity_check`` and the counts. SQLite keeps no checksum of a message's
bytes, so a flipped bit inside a message is not detectable there; the report says so.
"""
from __future__ import annotations

import mmap
import sqlite3
import struct
import zlib
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, List, Optional, Tuple

from rescue_craft_sim.bags.common import (MCAP_MAGIC, SQLITE_MAGIC, STORAGE_EXTENSIONS, BagError, BagMetadataError,
                                          BagStorageError)
from rescue_craft_sim.bags.reader import read_metadata

OP_HEADER, OP_FOOTER, OP_SCHEMA, OP_CHANNEL, OP_MESSAGE = 0x01, 0x02, 0x03, 0x04, 0x05
OP_CHUNK, OP_MESSAGE_INDEX, OP_CHUNK_INDEX, OP_STATISTICS, OP_METADATA, OP_DATA_END = 0x06, 0x07, 0x08, 0x0B, 0x0C, 0x0F
# What a data section may hold (MCAP spec; opcodes >= 0x80 are user extensions).
DATA_SECTION_OPCODES = {0x01, 0x03, 0x04, 0x05, 0x06, 0x07, 0x09, 0x0C, 0x0F}
FOOTER_BYTES = 1 + 8 + 20  # opcode, length, summary_start, summary_offset_start, summary_crc
MAX_DAMAGE = 50  # per file: past this the file is plainly ruined, the rest is noise


@dataclass(frozen=True)
class Damage:
    """One thing wrong with a bag: the file, where in it, what."""
    file: str
    where: str
    what: str

    def line(self) -> str:
        return f'{self.file}: {self.where}: {self.what}' if self.where else f'{self.file}: {self.what}'


@dataclass
class FileReport:
    """What one storage file holds, as found by reading every byte of it."""
    name: str
    topic_counts: Counter = field(default_factory=Counter)
    chunks: int = 0
    chunks_without_crc: int = 0
    crcs_checked: int = 0
    complete: bool = True  # False: some messages could not be read, so they were not counted
    embedded_message_count: Optional[int] = None  # MCAP: the last rosbag2 metadata record's message_count

    @property
    def messages(self) -> int:
        return sum(self.topic_counts.values())


@dataclass
class VerifyReport:
    bag: Path
    storage: str
    files: List[FileReport] = field(default_factory=list)
    damage: List[Damage] = field(default_factory=list)
    notes: List[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.damage

    @property
    def messages(self) -> int:
        return sum(f.messages for f in self.files)

    def summary(self) -> str:
        """One line: sound (what was checked) or damaged (how many problems)."""
        chunks = sum(f.chunks for f in self.files)
        crcs = sum(f.crcs_checked for f in self.files)
        what = (f'{self.messages} messages in {len(self.files)} {self.storage} file(s)'
                + (f', {chunks} chunks, {crcs} CRCs checked' if self.storage == 'mcap' else ''))
        if self.ok:
            return f'{self.bag}: sound: {what}'
        return f'{self.bag}: DAMAGED ({len(self.damage)} problem{"s" if len(self.damage) > 1 else ""}): {what}'


class _Stop(Exception):
    """Too much damage in one file, or a record that makes the rest unreadable."""


# ----------------------------------------------------------------------------- MCAP

def _decompressor(name: str) -> Optional[Callable[[bytes, int], bytes]]:
    if name == '':
        return lambda data, size: bytes(data)
    if name == 'zstd':
        # lazy: each codec only for a bag compressed with it
        import zstandard
        return lambda data, size: zstandard.ZstdDecompressor().decompress(bytes(data), max_output_size=size)
    if name == 'lz4':
        # lazy: each codec only for a bag compressed with it
        import lz4.frame
        return lambda data, size: lz4.frame.decompress(bytes(data))
    return None


class _McapChecker:
    def __init__(self, name: str, data: bytes | mmap.mmap) -> None:
        self.name, self.data = name, data
        self.report = FileReport(name)
        self.damage: List[Damage] = []
        self.channels: Dict[int, str] = {}
        self.chunk_spans: Dict[int, Tuple[int, int, int, int]] = {}  # start -> (length, csize, usize, t0)
        self.channel_counts: Counter = Counter()

    def bad(self, where: str, what: str) -> None:
        self.damage.append(Damage(self.name, where, what))
        if len(self.damage) >= MAX_DAMAGE:
            raise _Stop

    def run(self) -> None:
        try:
            self._run()
        except _Stop:
            pass
        self.report.topic_counts = Counter({self.channels.get(cid, f'<channel {cid}>'): n
                                            for cid, n in self.channel_counts.items()})

    def _run(self) -> None:
        data, size = self.data, len(self.data)
        if size < 8 or data[:8] != MCAP_MAGIC:
            self.bad('offset 0', 'not an MCAP file (no MCAP magic at the start)')
            raise _Stop
        footer_at = size - 8 - FOOTER_BYTES
        has_footer = (size >= 8 + FOOTER_BYTES + 8 and data[size - 8:] == MCAP_MAGIC
                      and data[footer_at] == OP_FOOTER
                      and struct.unpack_from('<Q', data, footer_at + 1)[0] == 20)
        end = footer_at if has_footer else size
        summary_start = struct.unpack_from('<Q', data, footer_at + 9)[0] if has_footer else 0
        if summary_start:
            self._summary_channels(summary_start, footer_at)  # a damaged first chunk must not hide the rest
        data_end = self._scan_data(8, summary_start or end, has_footer)
        if not has_footer:
            self.bad(f'offset {data_end}', f'no MCAP footer: the file is cut short or its writer died while '
                     f'writing (readable data ends at offset {data_end} of {size})')
            return
        self._check_summary(summary_start, footer_at)

    def _record(self, pos: int, limit: int) -> Tuple[int, int, int]:
        """opcode, body start, body end of the record at ``pos``."""
        if pos + 9 > limit:
            self.bad(f'offset {pos}', f'a record header runs past offset {limit}')
            raise _Stop
        opcode = self.data[pos]
        (length,) = struct.unpack_from('<Q', self.data, pos + 1)
        if pos + 9 + length > limit:
            self.bad(f'offset {pos}', f'record (opcode 0x{opcode:02x}) of {length} bytes runs past offset {limit}')
            raise _Stop
        return opcode, pos + 9, pos + 9 + length

    def _scan_data(self, pos: int, limit: int, has_footer: bool) -> int:
        """Check the data section; returns where it ends."""
        data = self.data
        # (chunk-relative offset, channel) -> (channel, log time); None: the chunk is unreadable
        chunk_messages: Optional[Dict[Tuple[int, int], Tuple[int, int]]] = {}
        chunk_counts: Optional[Counter] = Counter()
        chunk_label, chunk_start = '', -1
        indexed: Counter = Counter()

        def close_indexes() -> None:
            if chunk_start >= 0 and chunk_counts is not None and indexed != chunk_counts:
                self.bad(chunk_label, f'message indexes list {sum(indexed.values())} messages, '
                         f'the chunk holds {sum(chunk_counts.values())}')

        while pos < limit:
            try:
                opcode, body, body_end = self._record(pos, limit)
            except _Stop:
                if has_footer:
                    raise
                self.damage.pop()  # a cut-off tail: reported once by the caller as "no footer"
                return pos
            if opcode == OP_CHUNK:
                close_indexes()
                self.report.chunks += 1
                chunk_label = f'offset {pos} (chunk {self.report.chunks})'
                chunk_start, indexed = pos, Counter()
                chunk_messages, chunk_counts = self._check_chunk(chunk_label, pos, body, body_end)
                if chunk_messages is None:
                    self.report.complete = False
            elif opcode == OP_MESSAGE_INDEX and chunk_messages is not None:
                self._check_message_index(pos, body, body_end, chunk_label, chunk_start, chunk_messages, indexed)
            elif opcode == OP_CHANNEL:
                self._channel(body)
            elif opcode == OP_MESSAGE:
                (cid,) = struct.unpack_from('<H', data, body)
                self.channel_counts[cid] += 1
            elif opcode == OP_METADATA:
                self._rosbag2_metadata(body, body_end)
            elif opcode == OP_DATA_END:
                close_indexes()
                chunk_start = -1
                (crc,) = struct.unpack_from('<I', data, body)
                if crc:
                    self.report.crcs_checked += 1
                    actual = zlib.crc32(data[:pos])
                    if actual != crc and not self.damage:  # else: the damage found explains it
                        self.bad(f'offset {pos} (data end)', f'data section CRC mismatch (stored 0x{crc:08x}, '
                                 f'computed 0x{actual:08x}): bytes outside the chunks changed')
                return body_end
            elif opcode < 0x80 and opcode not in DATA_SECTION_OPCODES:
                self.bad(f'offset {pos}', f'record opcode 0x{opcode:02x} does not belong in a data section')
            pos = body_end
        close_indexes()
        if has_footer:
            self.bad(f'offset {pos}', 'the data section has no data end record')
        return pos

    def _rosbag2_metadata(self, body: int, body_end: int) -> None:
        """The message count of a ``rosbag2`` metadata record (the writer embeds one with every
        checkpoint, written with the data it counts); anything unreadable is simply not taken."""
        try:
            fields: Dict[str, str] = {}
            (length,) = struct.unpack_from('<I', self.data, body)
            name = bytes(self.data[body + 4:body + 4 + length]).decode('utf8')
            pos = body + 4 + length
            (map_bytes,) = struct.unpack_from('<I', self.data, pos)
            pos, end = pos + 4, min(pos + 4 + map_bytes, body_end)
            while pos < end:
                pair = []
                for _ in range(2):
                    (size,) = struct.unpack_from('<I', self.data, pos)
                    pair.append(bytes(self.data[pos + 4:pos + 4 + size]).decode('utf8'))
                    pos += 4 + size
                fields[pair[0]] = pair[1]
            if name != 'rosbag2' or 'serialized_metadata' not in fields:
                return
            import yaml   # lazy: only a bag with an embedded record needs it
            count = yaml.safe_load(fields['serialized_metadata']).get('message_count')
            self.report.embedded_message_count = count if isinstance(count, int) else None
        except (struct.error, UnicodeDecodeError, AttributeError, ValueError):
            self.report.embedded_message_count = None   # a record we cannot read is no evidence

    def _summary_channels(self, pos: int, limit: int) -> None:
        while pos + 9 <= limit:
            opcode = self.data[pos]
            (length,) = struct.unpack_from('<Q', self.data, pos + 1)
            if pos + 9 + length > limit:
                return
            if opcode == OP_CHANNEL:
                self._channel(pos + 9)
            pos += 9 + length

    def _channel(self, body: int) -> None:
        data = self.data
        (cid,) = struct.unpack_from('<H', data, body)
        (tlen,) = struct.unpack_from('<I', data, body + 4)
        self.channels[cid] = bytes(data[body + 8:body + 8 + tlen]).decode('utf8', 'replace')

    def _check_chunk(self, label: str, pos: int, body: int, body_end: int
                     ) -> Tuple[Optional[Dict[Tuple[int, int], Tuple[int, int]]], Optional[Counter]]:
        data = self.data
        try:
            t0, t1, usize, crc, clen = struct.unpack_from('<QQQII', data, body)
            compression = bytes(data[body + 32:body + 32 + clen]).decode()
            (csize,) = struct.unpack_from('<Q', data, body + 32 + clen)
        except (struct.error, UnicodeDecodeError):
            self.bad(label, 'chunk header does not parse')
            return None, None
        records_at = body + 40 + clen
        if records_at + csize != body_end:
            self.bad(label, f'chunk data size {csize} does not fit the record')
            return None, None
        self.chunk_spans[pos] = (body_end - pos, csize, usize, t0)
        decompress = _decompressor(compression)
        if decompress is None:
            self.bad(label, f'unknown chunk compression {compression!r}')
            return None, None
        try:
            raw = decompress(data[records_at:body_end], usize)
        except Exception as error:  # zstd/lz4 raise their own types on corrupted input
            self.bad(label, f'{compression} data does not decompress ({type(error).__name__}: '
                     f'{str(error).splitlines()[0] if str(error) else "corrupted"})')
            return None, None
        if len(raw) != usize:
            self.bad(label, f'decompresses to {len(raw)} bytes, the chunk says {usize}')
            return None, None
        if crc:
            self.report.crcs_checked += 1
            actual = zlib.crc32(raw)
            if actual != crc:
                self.bad(label, f'chunk CRC mismatch (stored 0x{crc:08x}, computed 0x{actual:08x}): '
                         'its messages are corrupted')
                return None, None
        else:
            self.report.chunks_without_crc += 1
        return self._chunk_records(label, raw, t0, t1)

    def _chunk_records(self, label: str, raw: bytes, t0: int, t1: int
                       ) -> Tuple[Dict[Tuple[int, int], Tuple[int, int]], Counter]:
        messages: Dict[Tuple[int, int], Tuple[int, int]] = {}
        counts: Counter = Counter()
        unknown: Counter = Counter()
        pos = 0
        while pos < len(raw):
            if pos + 9 > len(raw):
                self.bad(label, f'records inside the chunk end mid-record at {pos}')
                break
            opcode = raw[pos]
            (length,) = struct.unpack_from('<Q', raw, pos + 1)
            body, end = pos + 9, pos + 9 + length
            if end > len(raw):
                self.bad(label, f'record at {pos} inside the chunk runs past its end')
                break
            if opcode == OP_CHANNEL:
                self._channel_from(raw, body)
            elif opcode == OP_MESSAGE:
                cid, _seq, log_time = struct.unpack_from('<HIQ', raw, body)
                if cid not in self.channels:
                    unknown[cid] += 1
                elif not t0 <= log_time <= t1:
                    self.bad(label, f'message at {pos} inside the chunk has log time {log_time} outside '
                             f'the chunk\'s [{t0}, {t1}]')
                messages[(pos, cid)] = (cid, log_time)
                counts[cid] += 1
                self.channel_counts[cid] += 1
            elif opcode not in (OP_SCHEMA,):
                self.bad(label, f'unexpected record opcode 0x{opcode:02x} at {pos} inside the chunk')
            pos = end
        for cid, n in sorted(unknown.items()):
            self.bad(label, f'{n} message(s) on channel {cid}, which the file does not define')
        return messages, counts

    def _channel_from(self, raw: bytes, body: int) -> None:
        (cid,) = struct.unpack_from('<H', raw, body)
        (tlen,) = struct.unpack_from('<I', raw, body + 4)
        self.channels[cid] = raw[body + 8:body + 8 + tlen].decode('utf8', 'replace')

    def _check_message_index(self, pos: int, body: int, body_end: int, chunk_label: str, chunk_start: int,
                             messages: Dict[Tuple[int, int], Tuple[int, int]], indexed: Counter) -> None:
        data = self.data
        where = f'offset {pos} (message index after {chunk_label or "no chunk"})'
        if chunk_start < 0:
            self.bad(where, 'a message index outside a chunk')
            return
        cid, nbytes = struct.unpack_from('<HI', data, body)
        if body + 6 + nbytes != body_end or nbytes % 16:
            self.bad(where, f'entry array of {nbytes} bytes does not fit the record')
            return
        for k in range(nbytes // 16):
            log_time, offset = struct.unpack_from('<QQ', data, body + 6 + 16 * k)
            if messages.get((offset, cid)) != (cid, log_time):
                self.bad(where, f'entry {k} of channel {cid} (log time {log_time}) points at offset {offset}, '
                         'where the chunk has no such message')
                return
        indexed[cid] += nbytes // 16

    def _check_summary(self, summary_start: int, footer_at: int) -> None:
        data = self.data
        label = f'offset {summary_start} (summary)'
        (summary_crc,) = struct.unpack_from('<I', data, footer_at + 25)
        if summary_crc:
            self.report.crcs_checked += 1
            actual = zlib.crc32(data[summary_start:footer_at + 25]) if summary_start else zlib.crc32(
                data[footer_at:footer_at + 25])
            if actual != summary_crc:
                self.bad(label, f'summary CRC mismatch (stored 0x{summary_crc:08x}, computed 0x{actual:08x}): '
                         'the index is corrupted')
                return
        if not summary_start:
            return
        pos, indexed_chunks = summary_start, set()
        while pos < footer_at:
            opcode, body, body_end = self._record(pos, footer_at)
            if opcode == OP_CHUNK_INDEX:
                t0, _t1, start, length = struct.unpack_from('<QQQQ', data, body)
                span = self.chunk_spans.get(start)
                if span is None or span[0] != length:
                    self.bad(f'offset {pos} (chunk index)', f'points at a chunk at offset {start} of {length} bytes, '
                             'which the data section does not hold')
                indexed_chunks.add(start)
            elif opcode == OP_STATISTICS and self.report.complete:
                (count,) = struct.unpack_from('<Q', data, body)
                if count != sum(self.channel_counts.values()):
                    self.bad(f'offset {pos} (statistics)', f'says {count} messages, the chunks hold '
                             f'{sum(self.channel_counts.values())}')
            elif opcode == OP_CHANNEL and not self.channels:
                self._channel(body)
            pos = body_end
        missing = sorted(set(self.chunk_spans) - indexed_chunks)
        if missing:
            self.bad(label, f'{len(missing)} chunk(s) not in the chunk index (first at offset {missing[0]})')


def verify_mcap_file(path: Path) -> Tuple[FileReport, List[Damage]]:
    """Check one MCAP file (see the module doc)."""
    with open(path, 'rb') as stream:
        if path.stat().st_size == 0:
            return FileReport(path.name), [Damage(path.name, '', 'is empty (0 bytes)')]
        with mmap.mmap(stream.fileno(), 0, access=mmap.ACCESS_READ) as data:
            checker = _McapChecker(path.name, data)
            checker.run()
            return checker.report, checker.damage


# ----------------------------------------------------------------------------- sqlite3

SQLITE_NOTE = ('sqlite3 storage keeps no checksum of the messages: checked PRAGMA integrity_check and '
               'the message counts only')


def verify_sqlite_file(path: Path) -> Tuple[FileReport, List[Damage]]:
    report = FileReport(path.name)
    if path.read_bytes()[:16] != SQLITE_MAGIC:
        return report, [Damage(path.name, 'offset 0', 'not an SQLite database')]
    try:
        conn = sqlite3.connect(f'file:{path}?mode=ro', uri=True)
        try:
            problems = [row[0] for row in conn.execute('PRAGMA integrity_check')]
            if problems != ['ok']:
                return report, [Damage(path.name, 'integrity_check', '; '.join(problems[:5]))]
            for topic, count in conn.execute('SELECT topics.name, COUNT(messages.id) FROM topics '
                                             'LEFT JOIN messages ON messages.topic_id = topics.id '
                                             'GROUP BY topics.id'):
                if count:
                    report.topic_counts[topic] += count
        finally:
            conn.close()
    except sqlite3.Error as error:
        return report, [Damage(path.name, '', f'SQLite cannot read it ({error})')]
    return report, []


# ----------------------------------------------------------------------------- the bag

_VERIFIERS = {'.mcap': verify_mcap_file, '.db3': verify_sqlite_file}
_STORAGE_OF = {ext: name for name, ext in STORAGE_EXTENSIONS.items()}


def verify_bag(path: Path | str) -> VerifyReport:
    """Check a bag folder (or one .mcap / .db3 file). Raises :class:`BagError` only when there is
    nothing to verify (no such path, not a bag, a storage this package does not write)."""
    bag = Path(path)
    if not bag.exists():
        raise BagError(bag, 'does not exist')
    if bag.is_file():
        if bag.suffix not in _VERIFIERS:
            raise BagStorageError(bag, f'is not a bag: expected a rosbag2 folder or a .mcap/.db3 file, '
                                  f'got {bag.suffix or "a file without extension"}')
        report = VerifyReport(bag, _STORAGE_OF[bag.suffix])
        file_report, damage = _VERIFIERS[bag.suffix](bag)
        report.files.append(file_report)
        report.damage.extend(damage)
        _notes(report)
        return report
    if not (bag / 'metadata.yaml').exists():
        raise BagStorageError(bag, 'is not a rosbag2 bag: no metadata.yaml')
    try:
        info = read_metadata(bag)
    except BagMetadataError as error:
        report = VerifyReport(bag, 'unknown')
        report.damage.append(Damage('metadata.yaml', '', error.problem.removeprefix('metadata.yaml ')))
        for storage_file in sorted(p for p in bag.iterdir() if p.suffix in _VERIFIERS):
            file_report, damage = _VERIFIERS[storage_file.suffix](storage_file)
            report.files.append(file_report)
            report.damage.extend(damage)
        return report
    storage = info['storage_identifier']
    if storage not in STORAGE_EXTENSIONS:
        raise BagStorageError(bag, f'storage {storage!r} cannot be verified (mcap and sqlite3 can)')
    report = VerifyReport(bag, storage)
    for name in info['relative_file_paths']:
        storage_file = bag / str(name)
        if not storage_file.is_file():
            report.damage.append(Damage(str(name), '', 'listed in metadata.yaml but missing'))
            continue
        verifier = _VERIFIERS.get(storage_file.suffix)
        if verifier is None:
            report.damage.append(Damage(str(name), '', f'is not a {storage} storage file'))
            continue
        file_report, damage = verifier(storage_file)
        report.files.append(file_report)
        report.damage.extend(damage)
    _check_counts(report, info)
    _notes(report)
    return report


def _as_int(value: object) -> Optional[int]:
    return value if isinstance(value, int) and not isinstance(value, bool) else None


def _check_counts(report: VerifyReport, info: dict) -> None:
    """metadata.yaml's counts against the files (only where the files could be read)."""
    if any(d.file != 'metadata.yaml' and 'missing' in d.what for d in report.damage):
        return
    if not all(f.complete for f in report.files):
        return  # a chunk that cannot be read is reported already; its messages cannot be counted
    actual: Counter = Counter()
    for file_report in report.files:
        actual.update(file_report.topic_counts)
    bad = lambda what: report.damage.append(Damage('metadata.yaml', '', what))  # noqa: E731
    mismatches: List[Tuple[int, int, str]] = []   # (metadata.yaml's count, the files', what)
    total = _as_int(info.get('message_count'))
    if total is not None and total != report.messages:
        mismatches.append((total, report.messages,
                           f'message_count is {total}, the files hold {report.messages} messages'))
    for entry in _entries(info, 'topics_with_message_count', bad):
        topic = _mapping(entry.get('topic_metadata')).get('name')
        count = _as_int(entry.get('message_count'))
        if isinstance(topic, str) and count is not None and count != actual.get(topic, 0):
            mismatches.append((count, actual.get(topic, 0),
                               f'topic {topic} has message_count {count}, the files hold {actual.get(topic, 0)}'))
    by_name = {f.name: f for f in report.files}
    for entry in _entries(info, 'files', bad):
        name, count = entry.get('path'), _as_int(entry.get('message_count'))
        if isinstance(name, str) and name in by_name and count is not None and count != by_name[name].messages:
            mismatches.append((count, by_name[name].messages,
                               f'file {name} has message_count {count}, it holds {by_name[name].messages}'))
    # An MCAP file carries its own rosbag2 metadata, written with the data at each checkpoint:
    # it must count exactly what the file holds for metadata.yaml to be merely behind.
    corroborated = report.storage != 'mcap' or all(f.embedded_message_count == f.messages for f in report.files)
    if mismatches and all(listed < held for listed, held, _ in mismatches) and corroborated and not report.damage:
        # The writer replaces metadata.yaml after the storage file at each checkpoint: stopped
        # between the two, the files are sound and hold a little more than it lists. Nothing
        # is lost (the files carry their own CRCs and summary), so this is a note, not damage.
        behind = max(held - listed for listed, held, _ in mismatches)
        report.notes.append(f'metadata.yaml is behind its storage file(s) by {behind} message(s) '
                            f'({"; ".join(what for _, _, what in mismatches)}): the writer stopped between '
                            'writing the file and metadata.yaml; every message in the files is readable, '
                            "metadata.yaml's counts and time span understate them")
        return
    for _, _, what in mismatches:
        bad(what)


def _mapping(value: object) -> dict:
    return value if isinstance(value, dict) else {}


def _entries(info: dict, key: str, bad: Callable[[str], None]) -> List[dict]:
    """The mappings listed under ``key`` of metadata.yaml (a damaged file may hold anything
    there: what is not a list of mappings is reported, not trusted)."""
    entries = info.get(key) or []
    if not isinstance(entries, list):
        bad(f'{key} is not a list')
        return []
    if not all(isinstance(entry, dict) for entry in entries):
        bad(f'{key} holds an entry that is not a mapping')
    return [entry for entry in entries if isinstance(entry, dict)]


def _notes(report: VerifyReport) -> None:
    without = sum(f.chunks_without_crc for f in report.files)
    if without:
        report.notes.append(f'{without} chunk(s) carry no CRC (written without, e.g. by rosbags\' writer): '
                            'their structure and counts were checked, a flipped bit inside them cannot be '
                            'detected')
    if report.storage == 'sqlite3':
        report.notes.append(SQLITE_NOTE)


__all__ = ['Damage', 'FileReport', 'VerifyReport', 'verify_bag', 'verify_mcap_file', 'verify_sqlite_file']
