"""Reading rosbag2 bags through ``rosbags``, with errors that name the bag; the bag API in one import.

Pure core: no rclpy. Messages cross this module as CDR bytes (what an rclpy ``raw=True``
subscription delivers) or as ``rosbags`` message objects.

- :mod:`.common`: the Jazzy typestore, the :class:`BagError` family, QoS helpers;
- :mod:`.writer`: :class:`BagWriter`, the crash-safe writer (MCAP with CRCs, or sqlite3);
- :mod:`.verify`: :func:`verify_bag`, CRCs and counts;
- here: :func:`open_bag` / :class:`BagReader`, ``rosbags.highlevel.AnyReader`` with the
  Jazzy typestore as fallback. Every failure becomes a :class:`BagError` subclass whose
  one-line message starts with the bag's path: missing bag, wrong storage, garbage
  metadata.yaml, truncated or corrupted file, empty bag, missing topic, unknown type.

Everything the other modules define is re-exported, so ``from rescue_craft_sim.bags.reader import
BagWriter`` keeps working.
"""
from __future__ import annotations

import importlib
import sqlite3
import struct
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterator, List, Optional, Sequence

from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.interfaces import ConnectionExtRosbag2, Qos
from rosbags.rosbag2 import ReaderError
from rosbags.serde import SerdeError
from rosbags.typesys.base import TypesysError
from ruamel.yaml import YAML
from ruamel.yaml.error import MarkedYAMLError, YAMLError

from rescue_craft_sim.bags.common import (BAG_FORMAT_VERSION, INFINITE_QOS_TIME, MCAP_MAGIC, SQLITE_MAGIC,  # noqa: F401
                         STORAGE_EXTENSIONS, BagDependencyError, BagError, BagExistsError,
                         BagMetadataError, BagStorageError, BagTopicError, BagTruncatedError,
                         BagTypeError, BagVerificationError, EmptyBagError, jazzy_typestore,
                         qos_from_dict, qos_is_latched, qos_to_dicts)
from rescue_craft_sim.bags.writer import SUPPORTED_VERSIONS, BagWriter  # noqa: F401


# ----------------------------------------------------------------------------- reader

@dataclass
class TopicInfo:
    """One topic of a bag: type, message count and the QoS its publishers offered."""
    name: str
    msgtype: str
    count: int
    qos: List[Qos] = field(default_factory=list)

    @property
    def latched(self) -> bool:
        return qos_is_latched(self.qos)


@dataclass
class BagMessage:
    """One message of a bag: receive time (bag timestamp, ns), raw CDR and the decoded object."""
    topic: str
    msgtype: str
    timestamp_ns: int
    raw: bytes
    message: Any


def _zstd_errors() -> tuple:
    """The error classes of the zstd decompressors rosbags may use (a corrupted chunk)."""
    errors = []
    for module in ('compression.zstd', 'backports.zstd', 'zstandard'):
        try:
            errors.append(getattr(importlib.import_module(module), 'ZstdError'))
        except (ImportError, AttributeError):
            continue
    return tuple(errors)


# What the libraries under rosbags raise on a damaged file (the bag name is added here).
_DAMAGE_ERRORS = (ReaderError, AnyReaderError, SerdeError, TypesysError, struct.error, zlib.error,
                  sqlite3.DatabaseError, UnicodeDecodeError, EOFError, IndexError, KeyError,
                  TypeError, AssertionError, RuntimeError, ValueError, OverflowError, OSError,
                  MemoryError, *_zstd_errors())  # a corrupted length field asks for exabytes


def _storage_files(path: Path) -> List[Path]:
    return sorted(p for p in path.iterdir() if p.suffix in ('.mcap', '.db3'))


def one_line(text: str) -> str:
    """An error text on one line (rosbags' and ruamel's messages span several)."""
    return ' '.join(part.strip() for part in str(text).splitlines() if part.strip())


def _yaml_problem(error: YAMLError) -> str:
    """``line L, column C: what`` of a YAML error, on one line."""
    if isinstance(error, MarkedYAMLError):
        mark = error.problem_mark or error.context_mark
        where = f'line {mark.line + 1}, column {mark.column + 1}: ' if mark is not None else ''
        return where + one_line(error.problem or error.context or type(error).__name__)
    return one_line(str(error)) or type(error).__name__


def read_metadata(bag: Path) -> Dict[str, Any]:
    """``rosbag2_bagfile_information`` of ``bag/metadata.yaml``; a :class:`BagMetadataError`
    of one line if it is not YAML or not rosbag2 metadata."""
    path = bag / 'metadata.yaml'
    try:
        data = YAML(typ='safe').load(path.read_bytes())
    except YAMLError as error:
        raise BagMetadataError(bag, f'metadata.yaml is not valid YAML ({_yaml_problem(error)})') from None
    except OSError as error:
        raise BagMetadataError(bag, f'cannot read metadata.yaml: {error.strerror}') from None
    info = data.get('rosbag2_bagfile_information') if isinstance(data, dict) else None
    if not isinstance(info, dict):
        raise BagMetadataError(bag, 'metadata.yaml is not rosbag2 metadata (no rosbag2_bagfile_information '
                               'mapping)')
    for key, kind in (('relative_file_paths', list), ('topics_with_message_count', list),
                      ('storage_identifier', str)):
        if not isinstance(info.get(key), kind):
            raise BagMetadataError(bag, f'metadata.yaml is not rosbag2 metadata ({key} is missing or '
                                   f'not a {kind.__name__})')
    for name in info['relative_file_paths']:   # every storage file inside the bag folder
        if not isinstance(name, str) or not name or Path(name).is_absolute() or '..' in Path(name).parts:
            raise BagMetadataError(bag, f'metadata.yaml lists storage file {name!r}: not a file name inside '
                                   'the bag folder')
    return info


def _classify(path: Path, error: BaseException) -> BagError:
    """The BagError for a rosbags/storage failure, from what is wrong with the files."""
    text = one_line(str(error)) or type(error).__name__
    if isinstance(error, BagError):
        return error
    lowered = text.lower()
    if 'storage plugin' in lowered or 'unrecognized storage' in lowered:
        return BagStorageError(path, f'unsupported storage: {text} (mcap and sqlite3 are supported)')
    for storage_file in (_storage_files(path) if path.is_dir() else [path]):
        head = storage_file.read_bytes()[:16] if storage_file.is_file() else b''
        expected = MCAP_MAGIC if storage_file.suffix == '.mcap' else SQLITE_MAGIC
        if not head:
            return BagTruncatedError(path, f'storage file {storage_file.name} is empty (0 bytes)')
        if not head.startswith(expected):
            other = 'sqlite3' if head.startswith(SQLITE_MAGIC) else (
                'MCAP' if head.startswith(MCAP_MAGIC) else 'not a bag storage file')
            return BagStorageError(path, f'storage file {storage_file.name} has the wrong format '
                                   f'for its {storage_file.suffix} name (its content is {other})')
        if storage_file.suffix == '.mcap' and storage_file.read_bytes()[-8:] != MCAP_MAGIC:
            return BagTruncatedError(path, f'storage file {storage_file.name} is truncated: it has no '
                                     'MCAP footer (cut short, or its writer was killed while '
                                     f'writing an index) ({text})')
    if 'missing' in lowered and 'database files' in lowered:
        return BagTruncatedError(path, f'a storage file listed in metadata.yaml is missing: {text}')
    if 'metadata' in lowered or 'yaml' in lowered:
        return BagMetadataError(path, f'metadata.yaml is not valid rosbag2 metadata: {text}')
    return BagTruncatedError(path, f'the bag is corrupted: {text}')


class BagReader:
    """An open bag (use :func:`open_bag`). ``topics`` maps topic -> :class:`TopicInfo`."""

    def __init__(self, path: Path | str) -> None:
        self.path = Path(path)
        if not self.path.exists():
            raise BagError(self.path, 'does not exist')
        if self.path.is_dir() and not (self.path / 'metadata.yaml').exists():
            found = ', '.join(p.name for p in _storage_files(self.path)) or 'no storage files'
            raise BagStorageError(self.path, f'is not a rosbag2 bag: no metadata.yaml ({found})')
        if self.path.is_file() and self.path.suffix not in ('.mcap', '.db3'):
            raise BagStorageError(self.path, f'is not a bag: expected a rosbag2 folder or a .mcap/.db3 '
                                  f'file, got {self.path.suffix or "a file without extension"}')
        if self.path.is_dir():
            read_metadata(self.path)  # a garbage metadata.yaml: one line, not rosbags' traceback text
        try:
            self._reader: Optional[AnyReader] = AnyReader([self.path], default_typestore=jazzy_typestore())
            self._reader.open()
        except _DAMAGE_ERRORS as error:
            raise _classify(self.path, error) from None
        self.topics: Dict[str, TopicInfo] = {}
        for connection in self._reader.connections:
            # rosbag2 only: a folder with metadata.yaml, or a .mcap / .db3 file (checked above)
            assert isinstance(connection.ext, ConnectionExtRosbag2)
            if not isinstance(connection.topic, str) or not isinstance(connection.msgtype, str):
                self.close()
                raise BagMetadataError(self.path, f'a topic named {connection.topic!r} of type '
                                       f'{connection.msgtype!r}: names must be text (damaged metadata)')
            info = self.topics.setdefault(connection.topic, TopicInfo(
                connection.topic, connection.msgtype, 0, list(connection.ext.offered_qos_profiles)))
            info.count += connection.msgcount
        self._check_types()

    def _opened(self) -> AnyReader:
        assert self._reader is not None, 'the bag is closed'
        return self._reader

    def _check_types(self) -> None:
        for info in self.topics.values():
            if info.msgtype not in self._opened().typestore.fielddefs:
                raise BagTypeError(self.path, f'topic {info.name!r} has message type {info.msgtype!r}, '
                                   'which neither the bag nor the ROS 2 Jazzy typestore defines')

    @property
    def message_count(self) -> int:
        return int(self._opened().message_count)

    @property
    def custom_data(self) -> Dict[str, str]:
        """metadata.yaml's custom_data (strings); empty for a bare storage file."""
        storage = getattr(self._opened().readers[0], 'storage', None)
        metadata = getattr(storage, 'metadata', None)
        return dict(getattr(metadata, 'custom', None) or {})

    def require_topics(self, topics: Sequence[str]) -> None:
        missing = [t for t in topics if t not in self.topics]
        if missing:
            raise BagTopicError(self.path, f'topic {missing[0]!r} is not in the bag '
                                f'(it has: {", ".join(sorted(self.topics)) or "no topics"})')

    def messages(self, topics: Optional[Sequence[str]] = None, decode: bool = True
                 ) -> Iterator[BagMessage]:
        """Messages in bag-timestamp order (only ``topics`` if given; all must exist)."""
        if topics is not None:
            self.require_topics(topics)
        wanted = set(topics) if topics is not None else None
        connections = [c for c in self._opened().connections if wanted is None or c.topic in wanted]
        if not connections:
            return
        try:
            for connection, timestamp, raw in self._opened().messages(connections=connections):
                message = self._opened().deserialize(raw, connection.msgtype) if decode else None
                yield BagMessage(connection.topic, connection.msgtype, int(timestamp), bytes(raw), message)
        except _DAMAGE_ERRORS as error:
            raise _classify(self.path, error) from None

    def close(self) -> None:
        reader, self._reader = getattr(self, '_reader', None), None
        if reader is not None and reader.stack is not None:
            reader.close()

    def __enter__(self) -> 'BagReader':
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def open_bag(path: Path | str, *, require_topics: Sequence[str] = (),
             require_messages: bool = True) -> BagReader:
    """Open a bag for reading; a missing topic or (with ``require_messages``) no messages is a BagError."""
    reader = BagReader(path)
    try:
        reader.require_topics(require_topics)
        if require_messages and reader.message_count == 0:
            raise EmptyBagError(reader.path, 'holds no messages')
    except BagError:
        reader.close()
        raise
    return reader


def read_messages(path: Path | str, topics: Optional[Sequence[str]] = None) -> List[BagMessage]:
    """All messages (of ``topics``) of a bag, decoded, in bag-timestamp order."""
    with open_bag(path, require_topics=topics or ()) as reader:
        messages = list(reader.messages(topics))
    if not messages:
        raise EmptyBagError(path, f'holds no messages on {", ".join(topics)}' if topics else 'holds no messages')
    return messages
