"""What ``bag_recorder`` decides, without rclpy: which topics, with which QoS, when it is ready.

The node (``ros/nodes/bag_recorder.py``) only asks DDS (topic names and types, the QoS each
publisher offers, matched publisher counts), creates the subscriptions this core chooses and
hands it every raw message. Here:

- :meth:`RecordingCore.wants`: a discovered topic is recorded when it was asked for (or all
  are, and it is not excluded), it is not the recorder's own, and it was not refused before;
- :meth:`RecordingCore.add`: the topic is registered with the :class:`BagWriter` (its type
  and the offered QoS stored for replay) and the subscription's QoS chosen as rosbag2
  chooses it (:func:`subscription_choice`); a type the bag cannot hold is refused, once;
- :meth:`RecordingCore.record`: one raw CDR message into the bag, stamped with the receive
  time; for a message that begins with a ``std_msgs/Header``, its header stamp (what the
  recorder reports as its progress under sim time, ``ros/sim_progress.py``). Under sim time
  a message that arrives before the recorder's first ``/clock`` (its ROS time still reads 0)
  is held and written, in arrival order, stamped with the first clock reading that follows:
  the earliest time it can be given (a replay's first messages can be taken before the
  clock's, and a bag time of 0 would put them 1.7e9 s before the rest under wall-clock
  stamps, or seconds before the replay's start); :meth:`RecordingCore.close` writes what is
  still held, stamped 0, when no clock ever came;
- :class:`StartupSettle`: the start-up's fast discovery lasts until the recording has been
  ready (every recorded topic matched) for ``settle_s`` of wall time and, under sim time, the
  clock has moved since (``ros/recorder_ready.py`` says why the graph waits for it);
- :class:`PeriodicWork`: the checkpoint, the discovery and the reports on the steady clock,
  each at its own period; a late step runs each once, never a catch-up burst.

The same core records a bag offline from a message trace (``test/test_recorder_trace.py``
compares it with the node over DDS).
"""
from __future__ import annotations

import struct
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Set, Tuple

from rosbags.interfaces import Qos

from rescue_craft_sim.bags.common import BagError, qos_is_latched
from rescue_craft_sim.bags.writer import BagWriter
from rescue_craft_sim.settings import topics

DEFAULT_EXCLUDE = ('/rosout', '/parameter_events', topics.CLOCK, topics.SIM_PROGRESS)
"""Topics not recorded when recording all: ROS's own, and the clock (a replay makes its own)."""


@dataclass(frozen=True)
class TopicChoice:
    """A topic to subscribe: its type and the subscription's reliability and durability."""
    topic: str
    msgtype: str
    reliable: bool
    latched: bool


def subscription_choice(offered: Sequence[Qos]) -> Tuple[bool, bool]:
    """(reliable, transient-local) of the recorder's subscription: rosbag2's adaptation, each
    only when every publisher offers it (a best-effort publisher never matches a reliable
    reader; a latched topic is recorded even when published before the recorder started)."""
    reliable = bool(offered) and all(p.reliability.name == 'RELIABLE' for p in offered)
    return reliable, qos_is_latched(offered)


def header_stamp_ns(cdr: bytes) -> Optional[int]:
    """The header stamp of a raw CDR message that begins with a std_msgs/Header, in ns.

    After the 4-byte encapsulation header come ``stamp.sec`` (int32) and ``stamp.nanosec``
    (uint32), in the byte order the encapsulation names (0x0001: little endian)."""
    if len(cdr) < 12:
        return None
    order = '<' if cdr[1] & 1 else '>'
    sec, nanosec = struct.unpack_from(order + 'iI', cdr, 4)
    return sec * 1_000_000_000 + nanosec


@dataclass
class RecordingCore:
    """The recorder's choices and its bag. ``wanted``: the topics asked for (empty: all);
    ``exclude``: not recorded when recording all; ``own``: the recorder's own topics."""

    writer: BagWriter
    wanted: Set[str] = field(default_factory=set)
    exclude: Set[str] = field(default_factory=lambda: set(DEFAULT_EXCLUDE))
    own: Set[str] = field(default_factory=set)
    recording: Dict[str, TopicChoice] = field(default_factory=dict)
    skipped: Dict[str, str] = field(default_factory=dict)   # topic -> why it is not recorded
    stamped: Set[str] = field(default_factory=set)          # topics whose messages begin with a Header
    received: int = 0
    sim_time: bool = False                                   # the receive times are the node's /clock
    held: List[Tuple[str, bytes]] = field(default_factory=list)   # received before the first /clock

    def wants(self, topic: str) -> bool:
        """Whether a discovered ``topic`` is to be subscribed now."""
        if topic in self.recording or topic in self.skipped or topic in self.own:
            return False
        return topic in self.wanted if self.wanted else topic not in self.exclude

    def add(self, topic: str, msgtype: str, offered: Sequence[Qos], stamped: bool) -> Optional[TopicChoice]:
        """Register ``topic`` in the bag; the subscription to create, or None (refused: :attr:`skipped`)."""
        try:
            self.writer.add_topic(topic, msgtype, list(offered))
        except BagError as error:
            self.skip(topic, str(error))
            return None
        reliable, latched = subscription_choice(offered)
        choice = TopicChoice(topic, msgtype, reliable, latched)
        self.recording[topic] = choice
        if stamped:
            self.stamped.add(topic)
        return choice

    def skip(self, topic: str, why: str) -> None:
        """Never record ``topic`` (its type cannot be read or stored): asked once, not again."""
        self.skipped[topic] = why

    def missing(self) -> List[str]:
        """Topics asked for that are neither recorded nor refused yet."""
        return sorted(self.wanted - set(self.recording) - set(self.skipped))

    def record(self, topic: str, receive_ns: int, data: bytes) -> Optional[int]:
        """Write one raw message (or hold it: under sim time before the first /clock); its
        header stamp (ns) when its type begins with a Header."""
        self.received += 1
        if self.sim_time and receive_ns <= 0:
            self.held.append((topic, data))
        else:
            self._write_held(receive_ns)
            self.writer.write(topic, receive_ns, data)
        return header_stamp_ns(data) if topic in self.stamped else None

    def _write_held(self, receive_ns: int) -> None:
        held, self.held = self.held, []
        for topic, data in held:
            self.writer.write(topic, receive_ns, data)

    def clock_started(self, now_ns: int) -> None:
        """The clock reads ``now_ns``: what was held before it is written now (the node calls
        this between steps, so a held message does not wait for the next one)."""
        if self.held and now_ns > 0:
            self._write_held(now_ns)

    def close(self) -> None:
        """Write what is still held (stamped 0: no clock ever came) and close the bag."""
        self._write_held(0)
        self.writer.close()


@dataclass
class StartupSettle:
    """The start-up's fast discovery: on until the recording has been ready for ``settle_s``
    of wall time and, when ``clock_must_move`` (sim time), the node's clock has moved since."""

    settle_s: float
    clock_must_move: bool
    starting: bool = True
    first_ready_s: Optional[float] = None
    _ready_since_s: Optional[float] = None
    _ready_clock_ns: Optional[int] = None

    def update(self, ready: bool, now_s: float, clock_ns: int) -> bool:
        """One readiness report at wall time ``now_s``; True the first time it is ready."""
        first = False
        if ready and self._ready_since_s is None:
            first = self.first_ready_s is None
            if first:
                self.first_ready_s = now_s
            self._ready_since_s, self._ready_clock_ns = now_s, clock_ns
        elif not ready:
            self._ready_since_s = None
        if self.starting and self._ready_since_s is not None and now_s - self._ready_since_s >= self.settle_s \
                and (not self.clock_must_move or clock_ns != self._ready_clock_ns):
            self.starting = False
        return first


class PeriodicWork:
    """Named work on the steady clock, each every ``period_s`` from its first due time."""

    def __init__(self) -> None:
        self._entries: List[List] = []   # [name, period s, next due s]

    def add(self, name: str, period_s: float, first_due_s: float) -> None:
        if not period_s > 0.0:
            raise ValueError(f'{name}: period_s must be > 0, got {period_s}')
        self._entries.append([name, float(period_s), float(first_due_s)])

    def due(self, now_s: float) -> List[str]:
        """The work due at ``now_s``, in the order added; each is next due one period on (its
        grid), or one period after ``now_s`` when it ran more than a period late: a stalled
        process gets no catch-up burst."""
        names = []
        for entry in self._entries:
            name, period_s, due_s = entry
            if now_s >= due_s:
                entry[2] = due_s + period_s if due_s + period_s > now_s else now_s + period_s
                names.append(name)
        return names

    def ran(self, name: str, finish_s: float) -> None:
        """``name`` finished at ``finish_s``: work that ran into its next due time (a checkpoint
        longer than its period on a loaded machine) is next due one period after it finished,
        so it never runs back to back and the messages between get a period of their own."""
        for entry in self._entries:
            if entry[0] == name and finish_s >= entry[2]:
                entry[2] = finish_s + entry[1]


__all__ = ['DEFAULT_EXCLUDE', 'PeriodicWork', 'RecordingCore', 'StartupSettle', 'TopicChoice',
           'header_stamp_ns', 'subscription_choice']
