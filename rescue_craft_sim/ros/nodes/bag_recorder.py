"""``bag_recorder`` node: records topics of the graph to a rosbag2 bag through :mod:`rescue_craft_sim.bags.reader`.

Parameters (read-only, config/nodes/bag_recorder.yaml):

- ``output`` (string, required): the bag folder to create; an existing one is never
  overwritten (the node exits with status 2 and says so).
- ``storage``: ``mcap`` (default) or ``sqlite3``.
- ``topics`` (string array): topics to record; empty = every topic the graph publishes,
  found by discovery every ``discovery_period_s`` (new topics are picked up while recording),
  except ``exclude_topics`` (default ``bags/recording.DEFAULT_EXCLUDE``: ``/rosout``,
  ``/parameter_events``, ``/clock`` (a replay publishes its own clock), ``/sim_progress``).
- ``max_file_size_mb``, ``max_file_duration_s`` (0 = off): split into further storage
  files of the same bag.
- ``flush_period_s`` (default 0.5, at most 1.0): checkpoint period on the wall clock, so a
  SIGKILL loses at most this much.

Start-up (ros/recorder_ready.py): every ``REPORT_PERIOD_S`` (0.05 s) of wall time the node
publishes on ``~/ready`` whether every topic it records (or was told to record) has matched
a publisher; ``graph --record`` holds its clock until it has. While the recording starts
(until it has been ready for ``STARTUP_SETTLE_S`` and, under sim time, the clock has moved)
each of these reports runs a discovery round too, so a new publisher is subscribed within
0.05 s rather than ``discovery_period_s``.

Each topic is subscribed with raw (CDR) messages, so nothing is decoded or re-encoded; the
bag timestamp is the receive time on the node's clock (``use_sim_time`` gives sim time, as
rosbag2 does). The QoS every publisher offers (``get_publishers_info_by_topic``) is stored
as the topic's ``offered_qos_profiles``; the subscription adapts to it (transient-local
when all publishers are, so a latched ``advisory`` published before the recorder started
is still recorded). SIGINT / SIGTERM close the bag cleanly, after recording what DDS had
already delivered (a recorder that lags under load no longer loses its backlog at the end).

Throughput: the node spins in :class:`RecorderExecutor`, rclpy's EventsExecutor stepped by
``spin_once``, with the checkpoint and the discovery run between steps on the steady
clock (no ROS timer: in rclpy 7.1.6 the EventsExecutor runs none, and a subscription
created from another thread while it spins dead-locks). rclpy's SingleThreadedExecutor
tops out near 2-3k messages/s here; ``graph --sim-time`` at x10 publishes about 5k/s, so
the recorder fell behind and the publishers' reliable keep-last queues (depth 50)
overwrote samples it had not received yet (docs/bags.md, "Recording at x10").
"""
from __future__ import annotations

import functools
import os
import signal
import time
from typing import Any, Callable, Dict, List, Optional, Sequence

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from rescue_craft_sim.bags.reader import BagError, BagWriter, Qos, qos_from_dict
from rescue_craft_sim.bags.recording import (DEFAULT_EXCLUDE, PeriodicWork, RecordingCore, StartupSettle,
                                             subscription_choice)
from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
from rescue_craft_sim.live.message_fields import LAUNCH_SIDE_KEY, TWIST_FRAME_KEY
from rescue_craft_sim.vessel.ship_frame import LAUNCH_SIDES
from rescue_craft_sim.ros import qos
from rescue_craft_sim.ros.recorder_ready import RecorderReadiness, readiness
from rescue_craft_sim.ros.runtime import StartupError, run_node
from rescue_craft_sim.ros.sim_progress import REPORT_PERIOD_S, SimProgressReporter
from rescue_craft_sim.ros.message_types import message_class

MAX_FLUSH_PERIOD_S = 1.0
SUBSCRIPTION_DEPTH = 1000  # 0.2 s of the whole x10 graph: a burst must not be dropped by the recorder
SPIN_STEP_S = 0.02  # longest wait of one executor step: the periodic work runs at least this often
DRAIN_STEP_S, DRAIN_QUIET_S, DRAIN_MAX_S = 0.01, 0.3, 3.0  # after SIGINT / SIGTERM (graph escalates after 5 s)
STARTUP_SETTLE_S = 1.0  # wall s of continuous readiness that end the start-up's fast discovery

__all__ = ['DEFAULT_EXCLUDE', 'BagRecorderNode', 'RecorderExecutor', 'main', 'offered_qos', 'starts_with_header',
           'subscription_qos']


def _duration_ns(duration: Any) -> int:
    return int(getattr(duration, 'nanoseconds', 0))


def offered_qos(profile: QoSProfile) -> Qos:
    """A publisher's offered rclpy QoS profile as the bag stores it."""
    return qos_from_dict({
        'history': int(profile.history), 'depth': int(profile.depth),
        'reliability': int(profile.reliability), 'durability': int(profile.durability),
        'liveliness': int(profile.liveliness),
        'deadline_ns': _duration_ns(profile.deadline), 'lifespan_ns': _duration_ns(profile.lifespan),
        'liveliness_lease_duration_ns': _duration_ns(profile.liveliness_lease_duration),
        'avoid_ros_namespace_conventions': bool(profile.avoid_ros_namespace_conventions)})


def _subscription_profile(reliable: bool, latched: bool) -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=SUBSCRIPTION_DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def subscription_qos(offered: Sequence[QoSProfile]) -> QoSProfile:
    """rosbag2's adaptation (``bags/recording.subscription_choice``) as an rclpy profile."""
    return _subscription_profile(*subscription_choice([offered_qos(p) for p in offered]))


class BagRecorderNode(Node):
    def __init__(self) -> None:
        super().__init__('bag_recorder')
        read_only = ParameterDescriptor(read_only=True)
        declare = lambda name, value: self.declare_parameter(name, value, read_only).value  # noqa: E731
        output = declare('output', '')
        storage = declare('storage', 'mcap')
        topics = list(declare('topics', ['']) or [])
        exclude = list(declare('exclude_topics', list(DEFAULT_EXCLUDE)) or [])
        size_mb = float(declare('max_file_size_mb', 0.0))
        duration_s = float(declare('max_file_duration_s', 0.0))
        flush_s = float(declare('flush_period_s', 0.5))
        discovery_s = float(declare('discovery_period_s', 0.5))
        # the graph's side, written into the bag so that a replay maps its messages back
        launch_side = str(declare('launch_side', load_fpso_geometry().launch_side))
        if launch_side not in LAUNCH_SIDES:
            raise StartupError(f'parameter launch_side = {launch_side!r} must be one of {", ".join(LAUNCH_SIDES)}')
        if not output:
            raise StartupError('parameter output must name the bag folder to create')
        if not 0.0 < flush_s <= MAX_FLUSH_PERIOD_S:
            raise StartupError(f'parameter flush_period_s = {flush_s} must be in (0, {MAX_FLUSH_PERIOD_S}] s')
        if not discovery_s > 0.0:
            raise StartupError(f'parameter discovery_period_s = {discovery_s} must be > 0 s')
        try:
            self._writer: Optional[BagWriter] = BagWriter(
                output, storage, max_file_size_bytes=int(size_mb * 1e6), max_file_duration_s=duration_s,
                custom_data={'recorder': 'rescue_craft_sim bag_recorder', LAUNCH_SIDE_KEY: launch_side,
                             TWIST_FRAME_KEY: 'child'})
        except BagError as error:
            raise StartupError(str(error)) from None
        # the start-up report (ros/recorder_ready.py); never recorded by this node itself
        self._ready_pub = self.create_publisher(String, '~/ready', qos.LATCHED)
        self.core = RecordingCore(self._writer, wanted={self._absolute(t) for t in topics if t},
                                  exclude={self._absolute(t) for t in exclude if t},
                                  own={self._ready_pub.topic_name},
                                  sim_time=bool(self.get_parameter('use_sim_time').value))
        self._topic_subscriptions: Dict[str, Any] = {}
        # Under sim time the recorder holds the graph's clock too (ros/sim_progress.py):
        # its progress is the newest header stamp it has written.
        self.progress = SimProgressReporter(self, own_timer=False)
        self.readiness = RecorderReadiness(False)
        self.settle = StartupSettle(STARTUP_SETTLE_S, clock_must_move=self.progress.enabled)
        self._created_s = time.monotonic()
        now = time.monotonic()
        # run by RecorderExecutor between steps, on the steady clock
        self._periodic = PeriodicWork()
        self._periodic.add('checkpoint', flush_s, now + flush_s)
        self._periodic.add('discover', discovery_s, now + discovery_s)
        self._periodic.add('report_readiness', REPORT_PERIOD_S, now)
        if self.progress.enabled:
            self._periodic.add('report_progress', REPORT_PERIOD_S, now + REPORT_PERIOD_S)
        self._work: Dict[str, Callable[[], None]] = {
            'checkpoint': self._checkpoint, 'discover': self._discover,
            'report_readiness': self._report_readiness, 'report_progress': self.progress.publish}
        self.get_logger().info(f'recording to {output} ({storage}); topics: '
                               f'{", ".join(sorted(self.core.wanted)) or "all published"}')
        self._discover()

    @property
    def starting(self) -> bool:
        """The start-up's fast discovery (a discovery round with every readiness report)."""
        return self.settle.starting

    @property
    def received(self) -> int:
        return self.core.received

    def _absolute(self, topic: str) -> str:
        return topic if topic.startswith('/') else self.resolve_topic_name(topic)

    def _discover(self) -> None:
        if self._writer is None:
            return
        for topic, types in self.get_topic_names_and_types():
            if not self.core.wants(topic):
                continue
            publishers = self.get_publishers_info_by_topic(topic)
            if not publishers:
                continue  # only subscribers so far: nothing to record, nor any QoS to store
            self._subscribe(topic, types[0], [offered_qos(info.qos_profile) for info in publishers])

    def _subscribe(self, topic: str, type_name: str, offered: List[Qos]) -> None:
        try:
            cls = message_class(type_name)
        except (ImportError, AttributeError, ValueError) as error:
            self.core.skip(topic, str(error))
            self.get_logger().warning(f'not recording {topic} ({type_name}): {error}')
            return
        if self._writer is None:   # closed by run_node's shutdown during this discovery round
            return
        choice = self.core.add(topic, type_name, offered, stamped=starts_with_header(cls))
        if choice is None:
            self.get_logger().warning(f'not recording {topic} ({type_name}): {self.core.skipped[topic]}')
            return
        self._topic_subscriptions[topic] = self.create_subscription(
            cls, topic, functools.partial(self._record, topic),
            _subscription_profile(choice.reliable, choice.latched), raw=True)
        self.get_logger().info(f'recording {topic} ({type_name})')

    def current_readiness(self) -> RecorderReadiness:
        """Whether every topic recorded (and every listed one) has matched a publisher now."""
        return readiness([(topic, sub.get_publisher_count()) for topic, sub in self._topic_subscriptions.items()],
                         self.core.missing())

    def _report_readiness(self) -> None:
        if self._writer is None:
            return
        if self.settle.starting:
            self._discover()   # a fresh round: a publisher that just appeared is not missed
        state = self.current_readiness()
        now = time.monotonic()
        if self.settle.update(state.ready, now, self.get_clock().now().nanoseconds):
            self.get_logger().info(f'all {len(state.recording)} recorded topics matched a publisher, '
                                   f'{now - self._created_s:.2f} s after start-up')
        self.readiness = state
        self._ready_pub.publish(state.to_message())

    def _record(self, topic: str, data: bytes) -> None:
        if self._writer is None:
            return
        stamp_ns = self.core.record(topic, self.get_clock().now().nanoseconds, data)
        if stamp_ns is not None and self.progress.enabled:
            self.progress.note(stamp_ns)
            # A backlog comes in one long executor step: the periodic report between
            # steps would stop, the clock would stop waiting and run ahead, and the
            # publishers' queues would overwrite what the recorder had not taken yet.
            self.progress.publish_if_due()

    def _checkpoint(self) -> None:
        if self._writer is not None:
            if self.core.held:   # messages taken before the first /clock: written once it speaks
                self.core.clock_started(self.get_clock().now().nanoseconds)
            self._writer.checkpoint()
            # the SIGKILL test reads these lines: a logged count is on disk
            self.get_logger().debug(f'checkpoint: {self._writer.message_count} messages')

    def run_periodic(self, now: float) -> None:
        """The checkpoint, the discovery and the reports, each when its steady-clock period is due."""
        for name in self._periodic.due(now):
            self._work[name]()
            self._periodic.ran(name, time.monotonic())

    @property
    def recorded_topics(self) -> List[str]:
        return sorted(self.core.recording)

    def close(self) -> None:
        """Close the bag (run_node calls this on SIGINT / SIGTERM / Ctrl-C)."""
        writer, self._writer = self._writer, None
        if writer is not None:
            self.core.close()
            self.get_logger().info(f'closed {writer.path}: {writer.message_count} messages')


def starts_with_header(cls: Any) -> bool:
    """Whether messages of ``cls`` begin with a ``std_msgs/Header`` (stamp first in the CDR)."""
    fields = iter(cls.get_fields_and_field_types().items())
    first = next(fields, None)
    return first is not None and first[1] == 'std_msgs/Header'


class RecorderExecutor:
    """rclpy's EventsExecutor (SingleThreadedExecutor if absent) stepped by ``spin_once``; between
    steps, in the same thread, every node's ``run_periodic(time.monotonic())``."""

    def __init__(self, factory: Optional[Callable[[], Any]] = None) -> None:
        self._executor = (factory or _events_executor)()
        self._nodes: List[Node] = []

    def add_node(self, node: Node) -> None:
        self._executor.add_node(node)
        self._nodes.append(node)

    def remove_node(self, node: Node) -> None:
        self._executor.remove_node(node)
        self._nodes.remove(node)

    def spin(self) -> None:
        """Spin until SIGINT / SIGTERM (or an rclpy shutdown); then drain what DDS has already
        delivered (until :data:`DRAIN_QUIET_S` without a message, at most :data:`DRAIN_MAX_S`)
        and return, so the node closes a bag that holds everything received. A second signal
        ends the drain at once."""
        signals: List[int] = []
        previous = {sig: signal.signal(sig, lambda number, _frame: signals.append(number))
                    for sig in (signal.SIGINT, signal.SIGTERM)}
        try:
            while not signals and self._ok():
                self._step(SPIN_STEP_S)
            deadline, quiet_since = time.monotonic() + DRAIN_MAX_S, time.monotonic()
            while len(signals) < 2 and self._ok() and time.monotonic() < deadline:
                before = self._received()
                self._step(DRAIN_STEP_S)
                if self._received() != before:
                    quiet_since = time.monotonic()
                elif time.monotonic() - quiet_since >= DRAIN_QUIET_S:
                    break
        finally:
            for sig, handler in previous.items():
                if handler is not None:  # None: a handler installed outside Python, left to rclpy
                    signal.signal(sig, handler)

    def _ok(self) -> bool:
        return all(node.context.ok() for node in self._nodes)

    def _received(self) -> int:
        return sum(int(getattr(node, 'received', 0)) for node in self._nodes)

    def _step(self, timeout_s: float) -> None:
        """Wait at most ``timeout_s`` for a message, take what else is queued for up to
        :data:`SPIN_STEP_S`, then run the periodic work. One message per step made the
        recording rate that of the periodic work: the start-up's discovery rounds take a
        second on a loaded machine, and a backlog then drained at one message a second."""
        self._executor.spin_once(timeout_sec=timeout_s)
        until = time.monotonic() + SPIN_STEP_S
        while time.monotonic() < until:
            before = self._received()
            self._executor.spin_once(timeout_sec=0.0)
            if self._received() == before:
                break
        now = time.monotonic()
        for node in self._nodes:
            periodic = getattr(node, 'run_periodic', None)
            if periodic is not None:
                periodic(now)

    def shutdown(self, timeout_sec: Optional[float] = None) -> Any:
        return self._executor.shutdown(timeout_sec)


def _events_executor() -> Any:
    """EventsExecutor; ``RESCUE_CRAFT_SIM_RECORDER_EXECUTOR=single`` forces the SingleThreadedExecutor
    (for comparisons: it loses samples at x10, docs/bags.md)."""
    if os.environ.get('RESCUE_CRAFT_SIM_RECORDER_EXECUTOR', 'events') == 'single':
        return SingleThreadedExecutor()
    try:
        from rclpy.experimental import EventsExecutor
    except ImportError:
        return SingleThreadedExecutor()
    return EventsExecutor()


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(BagRecorderNode, args, executor_factory=RecorderExecutor)


if __name__ == '__main__':
    raise SystemExit(main())
