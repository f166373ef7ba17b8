"""The crash-safe rosbag2 writer: MCAP through the ``mcap`` library's own writer, or sqlite3.

Pure core: no rclpy. One bag folder (format version 9) with ``metadata.yaml`` and one or
more storage files ``<bag>_<k>.mcap`` / ``<bag>_<k>.db3`` (split by size or duration, as
rosbag2 does). Messages are CDR bytes (what an rclpy ``raw=True`` subscription delivers).

MCAP (the default)
    Written by :class:`mcap.writer.Writer` (public API only) with the rosbag2 profile: a
    ``ros2msg`` schema per type (from the Jazzy typestore), a ``cdr`` channel per topic whose
    metadata holds ``offered_qos_profiles`` and ``topic_type_hash`` (RIHS01), and the
    ``rosbag2`` metadata record. **CRCs**: every chunk carries the CRC-32 of its
    uncompressed records, the data-end record the CRC of the whole data section, the footer
    the CRC of the summary.

    The Writer writes into :class:`_PendingBytes`, not into the file. Each
    :meth:`BagWriter.checkpoint` (the recorder calls it twice a second) finishes the
    current chunk (``Writer.flush``), appends a complete tail to the new bytes — rosbag2
    metadata record, data end (with the data-section CRC so far), summary (schemas,
    channels, statistics, chunk indexes, metadata index, summary offsets) and footer (with
    the summary CRC) — and writes all of it with one ``pwrite`` at the end of the data
    section, over the previous tail, then truncates the file there. So between checkpoints
    the file on disk is always a complete, valid MCAP holding every message up to the last
    checkpoint, and a writer killed with SIGKILL leaves a bag that every reader opens. The
    Writer's own ``finish()`` writes the final tail at :meth:`BagWriter.close`.

sqlite3
    rosbag2's schema version 4 (the tables ``ros2 bag`` Jazzy writes), committed at each
    checkpoint. SQLite has no per-message checksum.

Versions: the writer uses only public APIs of ``mcap`` (``Writer``, ``records``,
``RecordBuilder``) and of ``rosbags`` (typestore, QoS types), and refuses to run with
versions other than :data:`SUPPORTED_VERSIONS` (the ones the tests ran with; the exact
pins are in requirements.txt). docs/bags.md says why this replaced subclassing rosbags'
private storage writers.
"""
from __future__ import annotations

import os
import sqlite3
import struct
import zlib
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import IO, Any, Dict, List, Mapping, Optional, Sequence, Tuple, Type, Union, cast

from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (Channel, ChunkIndex, DataEnd, Footer, Metadata, MetadataIndex, Schema,
                          Statistics, SummaryOffset)
from mcap.writer import CompressionType, IndexType
from mcap.writer import Writer as McapLibraryWriter
from rosbags.interfaces import Qos
import yaml

from rescue_craft_sim.bags.common import (BAG_FORMAT_VERSION, MCAP_MAGIC, STORAGE_EXTENSIONS, BagDependencyError,
                         BagError, BagExistsError, BagStorageError, BagTopicError, BagTypeError,
                         jazzy_typestore, qos_to_dicts)

# The versions this writer was tested with (test/test_bag_io.py, test/test_bag_recorder.py).
SUPPORTED_VERSIONS: Dict[str, Tuple[str, ...]] = {'mcap': ('1.6.0',), 'rosbags': ('0.11.9',)}
CHUNK_SIZE_BYTES = 1024 * 1024  # rosbag2's default MCAP chunk size
# Pending bytes (finished chunks) above which write() checkpoints by itself.
COMMIT_THRESHOLD_BYTES = 4 * CHUNK_SIZE_BYTES
ROSBAG2_METADATA = 'rosbag2'
SQLITE_SCHEMA = """
CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);
CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
  serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL,
  type_description_hash TEXT NOT NULL);
CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL,
  encoding TEXT NOT NULL, encoded_message_definition TEXT NOT NULL, type_description_hash TEXT NOT NULL);
CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL,
  data BLOB NOT NULL);
CREATE INDEX timestamp_idx ON messages (timestamp ASC);
INSERT INTO schema(schema_version, ros_distro) VALUES (4, 'jazzy');
"""


def installed_version(package: str) -> str:
    try:
        return version(package)
    except PackageNotFoundError:
        return 'not installed'


def check_versions(bag: Path | str) -> None:
    """Raise :class:`BagDependencyError` unless mcap and rosbags are versions the writer supports."""
    for package, supported in SUPPORTED_VERSIONS.items():
        found = installed_version(package)
        if found not in supported:
            raise BagDependencyError(bag, f'the bag writer supports {package} {" or ".join(supported)}, '
                                     f'found {found} (install the pins of requirements.txt)')


# libyaml's emitter when PyYAML was built with it (the wheels are), else PyYAML's own. ruamel's
# pure-Python emitter took 0.1-0.2 s per metadata text, twice per checkpoint: on a loaded
# machine the recorder spent nearly all its time in checkpoints, stopped reporting its
# progress and lost almost every sample of a x10 recording (docs/bags.md, "Checkpoint cost").
_YAML_DUMPER = getattr(yaml, 'CSafeDumper', yaml.SafeDumper)


def _yaml_text(data: Any) -> str:
    """Block-style YAML of plain data, keys in the order given (as rosbag2 writes metadata.yaml)."""
    return str(yaml.dump(data, Dumper=_YAML_DUMPER, default_flow_style=False, sort_keys=False))


@dataclass
class TopicSpec:
    """A topic of the bag being written."""
    name: str
    msgtype: str
    qos: List[Qos]
    type_hash: str
    msgdef: str
    count: int = 0


# ----------------------------------------------------------------------------- MCAP

class _PendingBytes:
    """The stream mcap's Writer writes to: bytes held in memory until the next commit.

    ``tell()`` is the file offset the next byte will have, so the Writer's indexes are right.
    """

    def __init__(self) -> None:
        self.committed = 0       # bytes of data section on disk (the tail after them is replaced)
        self.buffer = bytearray()

    def write(self, data: bytes) -> int:
        self.buffer += data
        return len(data)

    def tell(self) -> int:
        return self.committed + len(self.buffer)

    def flush(self) -> None:
        """Nothing: bytes reach the file only at a commit."""


def _chunk_indexes(data: bytes, start: int) -> List[ChunkIndex]:
    """Chunk indexes of the chunk + message index records in ``data`` (at file offset ``start``)."""
    indexes: List[ChunkIndex] = []
    pos = 0
    while pos < len(data):
        if data[pos:pos + 8] == MCAP_MAGIC:
            pos += 8
            continue
        opcode = data[pos]
        (length,) = struct.unpack_from('<Q', data, pos + 1)
        body = pos + 9
        if opcode == Opcode.CHUNK:
            t0, t1, usize = struct.unpack_from('<QQQ', data, body)
            (clen,) = struct.unpack_from('<I', data, body + 28)
            compression = data[body + 32:body + 32 + clen].decode()
            (csize,) = struct.unpack_from('<Q', data, body + 32 + clen)
            indexes.append(ChunkIndex(message_start_time=t0, message_end_time=t1,
                                      chunk_start_offset=start + pos, chunk_length=9 + length,
                                      message_index_offsets={}, message_index_length=0,
                                      compression=compression, compressed_size=csize,
                                      uncompressed_size=usize))
        elif opcode == Opcode.MESSAGE_INDEX and indexes:
            (channel_id,) = struct.unpack_from('<H', data, body)
            indexes[-1].message_index_offsets[channel_id] = start + pos
            indexes[-1].message_index_length += 9 + length
        pos = body + length
    return indexes


class _McapFile:
    """One MCAP storage file; see the module doc for the checkpoint tail."""

    def __init__(self, path: Path, compress: bool) -> None:
        self.path = path
        self._fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        self._stream = _PendingBytes()
        self._writer = McapLibraryWriter(
            # mcap types its output as a file, but calls only write(), tell() and flush()
            cast(IO[bytes], self._stream), chunk_size=CHUNK_SIZE_BYTES,
            compression=CompressionType.ZSTD if compress else CompressionType.NONE,
            index_types=IndexType.ALL, use_chunking=True, enable_crcs=True, enable_data_crcs=True)
        self._writer.start(profile='ros2', library=f'rescue_craft_sim bag_writer, mcap {installed_version("mcap")}')
        self._data_crc = 0
        self._schemas: Dict[str, Schema] = {}
        self._channels: Dict[str, Channel] = {}
        self._chunks: List[ChunkIndex] = []
        self._stats = Statistics(attachment_count=0, channel_count=0, channel_message_counts={},
                                 chunk_count=0, message_count=0, message_end_time=0,
                                 message_start_time=0, metadata_count=1, schema_count=0)
        self._unflushed_bytes = 0

    def add_topic(self, spec: TopicSpec) -> None:
        schema = self._schemas.get(spec.msgtype)
        if schema is None:
            data = spec.msgdef.encode()
            schema_id = self._writer.register_schema(spec.msgtype, 'ros2msg', data)
            schema = self._schemas[spec.msgtype] = Schema(id=schema_id, name=spec.msgtype,
                                                          encoding='ros2msg', data=data)
        metadata = {'offered_qos_profiles': _yaml_text(qos_to_dicts(spec.qos)).strip() if spec.qos else '',
                    'topic_type_hash': spec.type_hash}
        channel_id = self._writer.register_channel(spec.name, 'cdr', schema.id, metadata)
        self._channels[spec.name] = Channel(id=channel_id, topic=spec.name, message_encoding='cdr',
                                            schema_id=schema.id, metadata=metadata)
        self._stats.channel_message_counts[channel_id] = 0

    def write(self, topic: str, timestamp_ns: int, data: bytes) -> None:
        channel_id = self._channels[topic].id
        self._writer.add_message(channel_id, log_time=timestamp_ns, data=data, publish_time=timestamp_ns)
        stats = self._stats
        stats.message_start_time = timestamp_ns if not stats.message_count else min(
            stats.message_start_time, timestamp_ns)
        stats.message_end_time = max(stats.message_end_time, timestamp_ns)
        stats.message_count += 1
        stats.channel_message_counts[channel_id] += 1
        self._unflushed_bytes += len(data) + 31

    @property
    def size_bytes(self) -> int:
        """Bytes of this file so far (the chunk being filled estimated by its records)."""
        return self._stream.tell() + self._unflushed_bytes

    @property
    def needs_commit(self) -> bool:
        return len(self._stream.buffer) > COMMIT_THRESHOLD_BYTES

    def _commit(self, tail: bytes, data_section_bytes: int) -> None:
        """Write the pending bytes + ``tail`` at the end of the data section, in one pwrite, then
        truncate; the first ``data_section_bytes`` of the pending bytes join the data section."""
        stream = self._stream
        payload = bytes(stream.buffer) + tail
        offset, view = stream.committed, memoryview(payload)
        while view:
            written = os.pwrite(self._fd, view, offset)
            offset += written
            view = view[written:]
        os.ftruncate(self._fd, stream.committed + len(payload))
        self._data_crc = zlib.crc32(payload[:data_section_bytes], self._data_crc)
        self._chunks.extend(_chunk_indexes(payload[:data_section_bytes], stream.committed))
        stream.committed += data_section_bytes
        del stream.buffer[:]

    def checkpoint(self, metadata_text: str) -> None:
        self._writer.flush()           # the chunk in progress, with its message indexes
        self._unflushed_bytes = 0
        pending = bytes(self._stream.buffer)
        data_end = self._stream.tell()
        chunks = self._chunks + _chunk_indexes(pending, self._stream.committed)
        self._commit(self._tail(pending, data_end, chunks, metadata_text), len(pending))

    def _tail(self, pending: bytes, data_end: int, chunks: List[ChunkIndex], metadata_text: str) -> bytes:
        """rosbag2 metadata record, data end, summary and footer for a file whose data section
        (without them) ends at ``data_end``: what ``Writer.finish`` writes, for the data so far."""
        builder = RecordBuilder()
        Metadata(name=ROSBAG2_METADATA, metadata={'serialized_metadata': metadata_text}).write(builder)
        metadata_record = builder.end()
        data_crc = zlib.crc32(metadata_record, zlib.crc32(pending, self._data_crc))
        DataEnd(data_section_crc=data_crc).write(builder)
        data_end_record = builder.end()
        summary_start = data_end + len(metadata_record) + len(data_end_record)

        summary = RecordBuilder()
        offsets: List[SummaryOffset] = []

        def group(opcode: int, records: Sequence[Any]) -> None:
            begin = summary.count
            for record in records:
                record.write(summary)
            offsets.append(SummaryOffset(group_opcode=opcode, group_start=summary_start + begin,
                                         group_length=summary.count - begin))

        stats = self._stats
        stats.schema_count, stats.channel_count, stats.chunk_count = (
            len(self._schemas), len(self._channels), len(chunks))
        group(Opcode.SCHEMA, list(self._schemas.values()))
        group(Opcode.CHANNEL, list(self._channels.values()))
        group(Opcode.STATISTICS, [stats])
        group(Opcode.CHUNK_INDEX, chunks)
        group(Opcode.ATTACHMENT_INDEX, [])
        group(Opcode.METADATA_INDEX, [MetadataIndex(offset=data_end, length=len(metadata_record),
                                                    name=ROSBAG2_METADATA)])
        summary_offset_start = summary_start + summary.count
        for offset in offsets:
            offset.write(summary)
        summary_data = summary.end()
        summary_crc = zlib.crc32(struct.pack('<BQQQ', Opcode.FOOTER, 20, summary_start, summary_offset_start),
                                 zlib.crc32(summary_data))
        Footer(summary_start=summary_start, summary_offset_start=summary_offset_start,
               summary_crc=summary_crc).write(builder)
        return metadata_record + data_end_record + summary_data + builder.end() + MCAP_MAGIC

    def close(self, metadata_text: str) -> None:
        self._writer.add_metadata(ROSBAG2_METADATA, {'serialized_metadata': metadata_text})
        self._writer.finish()          # data end, summary and footer, with their CRCs
        self._commit(b'', len(self._stream.buffer))
        os.close(self._fd)


# ----------------------------------------------------------------------------- sqlite3

class _Sqlite3File:
    """One sqlite3 storage file (rosbag2 schema 4), committed at each checkpoint."""

    def __init__(self, path: Path, compress: bool) -> None:
        self.path = path
        self._conn = sqlite3.connect(f'file:{path}?mode=rwc', uri=True)
        self._conn.executescript(SQLITE_SCHEMA)
        self._ids: Dict[str, int] = {}
        self._types: set = set()

    def add_topic(self, spec: TopicSpec) -> None:
        if spec.msgtype not in self._types:
            self._types.add(spec.msgtype)
            self._conn.execute('INSERT INTO message_definitions (topic_type, encoding, encoded_message_definition,'
                               ' type_description_hash) VALUES (?, ?, ?, ?)',
                               (spec.msgtype, 'ros2msg', spec.msgdef, spec.type_hash))
        self._ids[spec.name] = len(self._ids) + 1
        self._conn.execute('INSERT INTO topics VALUES (?, ?, ?, ?, ?, ?)',
                           (self._ids[spec.name], spec.name, spec.msgtype, 'cdr',
                            _yaml_text(qos_to_dicts(spec.qos)).strip() if spec.qos else '', spec.type_hash))

    def write(self, topic: str, timestamp_ns: int, data: bytes) -> None:
        self._conn.execute('INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)',
                           (self._ids[topic], timestamp_ns, data))

    @property
    def size_bytes(self) -> int:
        return self.path.stat().st_size if self.path.exists() else 0

    needs_commit = False

    def checkpoint(self, metadata_text: str) -> None:
        self._conn.commit()

    def close(self, metadata_text: str) -> None:
        self._conn.execute('INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)',
                           (BAG_FORMAT_VERSION, metadata_text))
        self._conn.commit()
        self._conn.close()


_STORAGE_CLASSES: Dict[str, Union[Type[_McapFile], Type[_Sqlite3File]]] = {'mcap': _McapFile, 'sqlite3': _Sqlite3File}


# ----------------------------------------------------------------------------- the bag

@dataclass
class _FileStats:
    path: str
    count: int = 0
    start_ns: int = 2**63 - 1
    end_ns: int = 0


class BagWriter:
    """Writes a rosbag2 (v9) bag folder; see the module doc for crash safety and CRCs.

    ``max_file_size_bytes`` / ``max_file_duration_s`` (0 = no limit) start a new storage
    file once the current one reaches the size / spans the duration (message timestamps).
    ``custom_data`` goes into metadata.yaml (strings only). ``compress`` (MCAP only) writes
    zstd-compressed chunks, as the checked-in scenario bags are.
    """

    def __init__(self, path: Path | str, storage: str = 'mcap', *, max_file_size_bytes: int = 0,
                 max_file_duration_s: float = 0.0, compress: bool = False,
                 custom_data: Optional[Mapping[str, str]] = None) -> None:
        self.path = Path(path)
        check_versions(self.path)
        if storage not in STORAGE_EXTENSIONS:
            raise BagStorageError(self.path, f'storage {storage!r} is not supported '
                                  f'(choose {" or ".join(STORAGE_EXTENSIONS)})')
        if compress and storage != 'mcap':
            raise BagStorageError(self.path, 'chunk compression is an MCAP feature (storage mcap)')
        if max_file_size_bytes < 0 or max_file_duration_s < 0:
            raise BagError(self.path, 'max_file_size_bytes and max_file_duration_s must be >= 0')
        if self.path.exists():
            raise BagExistsError(self.path, 'exists already; refusing to overwrite a bag '
                                 '(choose a new output path or remove it yourself)')
        self.storage = storage
        self.compress = compress
        self.max_file_size_bytes = int(max_file_size_bytes)
        self.max_file_duration_ns = int(round(max_file_duration_s * 1e9))
        self.custom_data = {str(k): str(v) for k, v in (custom_data or {}).items()}
        self.typestore = jazzy_typestore()
        self.topics: Dict[str, TopicSpec] = {}
        self.files: List[_FileStats] = []
        self._file: Optional[Union[_McapFile, _Sqlite3File]] = None
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.path.mkdir()
        except FileExistsError:
            raise BagExistsError(self.path, 'exists already; refusing to overwrite a bag') from None
        except OSError as error:
            raise BagError(self.path, f'cannot create the bag folder: {error.strerror}') from None
        self._start_file()
        self._write_metadata()

    # -- topics and messages

    def add_topic(self, topic: str, msgtype: str, qos: Sequence[Qos] = ()) -> None:
        """Register a topic with its type (e.g. ``geometry_msgs/msg/AccelStamped``) and the
        QoS profiles its publishers offer (kept for replay: latching survives)."""
        if topic in self.topics:
            if self.topics[topic].msgtype != msgtype:
                raise BagTypeError(self.path, f'topic {topic!r} is already {self.topics[topic].msgtype}, '
                                   f'cannot add it as {msgtype}')
            return
        if msgtype not in self.typestore.fielddefs:
            raise BagTypeError(self.path, f'unknown message type {msgtype!r} of topic {topic!r} '
                               '(not in the ROS 2 Jazzy typestore)')
        msgdef, _ = self.typestore.generate_msgdef(msgtype, ros_version=2)
        spec = TopicSpec(topic, msgtype, list(qos), self.typestore.hash_rihs01(msgtype), msgdef)
        self.topics[topic] = spec
        assert self._file is not None
        self._file.add_topic(spec)
        self._write_metadata()

    def write(self, topic: str, timestamp_ns: int, data: Union[bytes, memoryview]) -> None:
        """Write one CDR-serialised message received at ``timestamp_ns`` (ns since epoch)."""
        spec = self.topics.get(topic)
        if spec is None:
            raise BagTopicError(self.path, f'topic {topic!r} was not added before writing')
        if self._file is None:
            raise BagError(self.path, 'is closed; cannot write to it')
        timestamp_ns = int(timestamp_ns)
        self._maybe_split(timestamp_ns)
        self._file.write(topic, timestamp_ns, bytes(data))
        spec.count += 1
        stats = self.files[-1]
        stats.count += 1
        stats.start_ns = min(stats.start_ns, timestamp_ns)
        stats.end_ns = max(stats.end_ns, timestamp_ns)
        if self._file.needs_commit:
            self.checkpoint()

    def write_message(self, topic: str, timestamp_ns: int, message: Any) -> None:
        """Write a ``rosbags`` message object (serialised to CDR here)."""
        self.write(topic, timestamp_ns, self.typestore.serialize_cdr(message, self.topics[topic].msgtype))

    # -- files

    def _start_file(self) -> None:
        name = f'{self.path.name}_{len(self.files)}{STORAGE_EXTENSIONS[self.storage]}'
        try:
            self._file = _STORAGE_CLASSES[self.storage](self.path / name, self.compress)
            for spec in self.topics.values():
                self._file.add_topic(spec)
        except (OSError, sqlite3.Error) as error:
            raise BagError(self.path, f'cannot create storage file {name}: {error}') from None
        self.files.append(_FileStats(name))
        self._file.checkpoint(self._metadata_text())  # a new file is a valid (empty) storage file at once

    def _maybe_split(self, timestamp_ns: int) -> None:
        stats = self.files[-1]
        if not stats.count:
            return
        assert self._file is not None
        too_long = self.max_file_duration_ns and timestamp_ns - stats.start_ns >= self.max_file_duration_ns
        too_big = self.max_file_size_bytes and self._file.size_bytes >= self.max_file_size_bytes
        if too_long or too_big:
            self._file.close(self._metadata_text())
            self._start_file()
            self._write_metadata()

    # -- metadata and closing

    def _metadata(self) -> Dict[str, Any]:
        counted = [f for f in self.files if f.count]
        start = min((f.start_ns for f in counted), default=0)
        end = max((f.end_ns for f in counted), default=0)
        return {
            'version': BAG_FORMAT_VERSION,
            'storage_identifier': self.storage,
            'relative_file_paths': [f.path for f in self.files],
            'duration': {'nanoseconds': max(0, end - start)},
            'starting_time': {'nanoseconds_since_epoch': start},
            'message_count': sum(f.count for f in self.files),
            'topics_with_message_count': [
                {'topic_metadata': {'name': spec.name, 'type': spec.msgtype,
                                    'serialization_format': 'cdr',
                                    'offered_qos_profiles': qos_to_dicts(spec.qos),
                                    'type_description_hash': spec.type_hash},
                 'message_count': spec.count}
                for spec in self.topics.values()],
            'compression_format': '',
            'compression_mode': '',
            'files': [{'path': f.path,
                       'starting_time': {'nanoseconds_since_epoch': f.start_ns if f.count else 0},
                       'duration': {'nanoseconds': max(0, f.end_ns - f.start_ns) if f.count else 0},
                       'message_count': f.count} for f in self.files],
            'custom_data': dict(self.custom_data) or None,
            'ros_distro': 'jazzy',
        }

    def _metadata_text(self, metadata: Optional[Dict[str, Any]] = None) -> str:
        return _yaml_text(self._metadata() if metadata is None else metadata).strip()

    def _write_metadata(self, metadata: Optional[Dict[str, Any]] = None) -> None:
        """Replace metadata.yaml atomically (a reader never sees half a file). ``metadata``: the
        bag's as :meth:`_metadata` just made it (made here when not given)."""
        text = _yaml_text({'rosbag2_bagfile_information': self._metadata() if metadata is None else metadata})
        target = self.path / 'metadata.yaml'
        tmp = target.with_suffix('.yaml.tmp')
        tmp.write_text(text, 'utf8')
        os.replace(tmp, target)

    def checkpoint(self) -> None:
        """Make everything written so far readable by any reader, even if this process dies next."""
        if self._file is None:
            return
        metadata = self._metadata()   # once: the storage file's copy and metadata.yaml say the same
        self._file.checkpoint(self._metadata_text(metadata))
        self._write_metadata(metadata)

    def close(self) -> None:
        """Write the final index and metadata.yaml; the bag is complete."""
        if self._file is None:
            return
        file, self._file = self._file, None
        metadata = self._metadata()
        file.close(self._metadata_text(metadata))
        self._write_metadata(metadata)

    @property
    def message_count(self) -> int:
        return sum(f.count for f in self.files)

    def __enter__(self) -> 'BagWriter':
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


__all__ = ['SUPPORTED_VERSIONS', 'BagWriter', 'TopicSpec', 'check_versions']
