"""What the bag modules share: the Jazzy typestore, the ``BagError`` family, QoS helpers.

Pure core: no rclpy. :mod:`.writer` writes bags, :mod:`.reader` reads them,
:mod:`.verify` checks them; all three raise the errors defined here, whose message
starts with the bag's path.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Type

from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.store import Typestore

BAG_FORMAT_VERSION = 9
STORAGE_EXTENSIONS = {'mcap': '.mcap', 'sqlite3': '.db3'}
MCAP_MAGIC = b'\x89MCAP0\r\n'
SQLITE_MAGIC = b'SQLite format 3\x00'
# rosbag2's spelling of an infinite QoS duration (RMW_DURATION_INFINITE as sec/nsec).
INFINITE_QOS_TIME = QosTime(2147483647, 4294967295)

_TYPESTORE: Optional[Typestore] = None


def jazzy_typestore() -> Typestore:
    """The rosbags typestore of ROS 2 Jazzy (common_interfaces included), built once."""
    global _TYPESTORE
    if _TYPESTORE is None:
        _TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
    return _TYPESTORE


# ----------------------------------------------------------------------------- errors

class BagError(ValueError):
    """A bag cannot be written or read; the message starts with the bag's path."""

    def __init__(self, bag: Path | str, problem: str) -> None:
        self.bag = Path(bag)
        self.problem = problem
        super().__init__(f'bag {self.bag}: {problem}')


class BagExistsError(BagError):
    """The output bag exists already: bags are never overwritten."""


class BagStorageError(BagError):
    """Not a rosbag2 bag, or a storage format other than mcap / sqlite3."""


class BagTruncatedError(BagError):
    """A storage file ends early or is corrupted (e.g. a recorder killed mid-write, a bad copy)."""


class BagMetadataError(BagStorageError):
    """metadata.yaml is not valid YAML or not rosbag2 metadata."""


class EmptyBagError(BagError):
    """The bag holds no messages (or none on the topics asked for)."""


class BagTopicError(BagError):
    """A topic that was asked for is not in the bag."""


class BagTypeError(BagError):
    """A message type neither the bag nor the Jazzy typestore defines."""


class BagVerificationError(BagError):
    """The bag failed :func:`rescue_craft_sim.bags.verify.verify_bag` (a CRC, a count, a record)."""


class BagDependencyError(BagError):
    """An installed rosbags / mcap version that the writer is not known to work with."""


# ----------------------------------------------------------------------------- QoS

def qos_from_dict(profile: Mapping[str, Any]) -> Qos:
    """A rosbags ``Qos`` from plain values (enum ints as rclpy's policies have them, or names).

    Keys: history, depth, reliability, durability, liveliness, and durations deadline_ns,
    lifespan_ns, liveliness_lease_duration_ns (0 or >= 2**63-1 = infinite/unspecified).
    """
    def enum(cls: Type[Any], key: str, default: int) -> Any:
        value = profile.get(key, default)
        if isinstance(value, str):
            return cls.__members__[value.upper()]
        return cls(int(value))

    def duration(key: str) -> QosTime:
        ns = int(profile.get(key, 0))
        if ns >= 2**63 - 1:
            return INFINITE_QOS_TIME
        return QosTime(ns // 1_000_000_000, ns % 1_000_000_000)

    return Qos(history=enum(QosHistory, 'history', 1), depth=int(profile.get('depth', 0)),
               reliability=enum(QosReliability, 'reliability', 1),
               durability=enum(QosDurability, 'durability', 2),
               deadline=duration('deadline_ns'), lifespan=duration('lifespan_ns'),
               liveliness=enum(QosLiveliness, 'liveliness', 1),
               liveliness_lease_duration=duration('liveliness_lease_duration_ns'),
               avoid_ros_namespace_conventions=bool(profile.get('avoid_ros_namespace_conventions',
                                                                False)))


def qos_to_dicts(profiles: Sequence[Qos]) -> List[Dict[str, Any]]:
    """Offered QoS profiles as rosbag2 v9 metadata spells them (names, sec/nsec durations)."""
    def time(value: QosTime) -> Dict[str, int]:
        return {'sec': int(value.sec), 'nsec': int(value.nsec)}

    return [{'history': p.history.name.lower(), 'depth': int(p.depth),
             'reliability': p.reliability.name.lower(), 'durability': p.durability.name.lower(),
             'deadline': time(p.deadline), 'lifespan': time(p.lifespan),
             'liveliness': p.liveliness.name.lower(),
             'liveliness_lease_duration': time(p.liveliness_lease_duration),
             'avoid_ros_namespace_conventions': bool(p.avoid_ros_namespace_conventions)}
            for p in profiles]


def qos_is_latched(profiles: Sequence[Qos]) -> bool:
    """True when every offered profile is transient-local (a latched topic)."""
    return bool(profiles) and all(p.durability == QosDurability.TRANSIENT_LOCAL for p in profiles)
