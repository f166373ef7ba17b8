"""Feeding one event trace to a node over DDS and to its core in process (the trace tests).

:func:`node_session` starts rclpy in this process for a node class under test (its
``--ros-args`` given), on a ROS_DOMAIN_ID of this branch's range, loopback only;
:func:`play` publishes each event at its offset on wall time while spinning;
:func:`spin_until` spins until a condition holds (a paced trace: the next event goes out
once the node has answered the last, so nothing is dropped and nothing is timed);
:func:`wait_matched` waits for the node under test to subscribe to the probe's publishers;
:func:`paced_until` steps simulated time slowly until a condition holds (a window search);
:func:`run_core_trace` feeds the same events to a core on a ManualClock, ticking the
timers the core declares. :func:`distinct` keeps each change once (a heartbeat, a grown
age, a republished summary do not count twice).
"""
from __future__ import annotations

import sys
import time
from contextlib import contextmanager
from typing import Any, Callable, Iterable, Iterator, List, Mapping, Optional, Sequence, Tuple

import pytest

Event = Tuple[float, str, Any]   # offset s, kind, payload


@contextmanager
def node_session(monkeypatch, domain_id: int, argv: Sequence[str]) -> Iterator[Any]:
    rclpy = pytest.importorskip('rclpy')
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain_id))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.delenv('ROS_LOCALHOST_ONLY', raising=False)
    monkeypatch.setattr(sys, 'argv', list(argv))
    rclpy.init(args=list(argv))
    try:
        yield rclpy
    finally:
        rclpy.try_shutdown()


def play(executor: Any, events: Sequence[Event], end_s: float, publish: Callable[[float, str, Any], None],
         t0: float) -> None:
    """Publish each event when ``time.monotonic() - t0`` reaches its offset, spinning until ``end_s``."""
    pending = sorted(events, key=lambda e: e[0])
    while time.monotonic() - t0 < end_s:
        while pending and pending[0][0] <= time.monotonic() - t0:
            offset, kind, payload = pending.pop(0)
            publish(offset, kind, payload)
        executor.spin_once(timeout_sec=0.01)


def spin_until(executor: Any, condition: Callable[[], bool], what: str, timeout_s: float = 20.0) -> None:
    """Spin ``executor`` until ``condition()``; an AssertionError naming ``what`` after ``timeout_s``
    (a bound on a stuck node, not a measurement)."""
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, f'timed out waiting for {what}'
        executor.spin_once(timeout_sec=0.01)


def wait_matched(executor: Any, publishers: Iterable[Any], timeout_s: float = 20.0) -> None:
    """Spin until every one of ``publishers`` has a subscriber (the node under test)."""
    pubs = list(publishers)
    spin_until(executor, lambda: all(p.get_subscription_count() >= 1 for p in pubs),
               f'subscribers of {[p.topic_name for p in pubs]}', timeout_s)


def paced_until(executor: Any, condition: Callable[[], bool], step: Callable[[int], None], k: int, pace_s: float,
                what: str, timeout_s: float = 60.0) -> int:
    """Until ``condition()``: ``step(k + 1)``, ``step(k + 2)``, ... one every ``pace_s`` wall
    seconds, spinning in between (a search of a few wall seconds sees time move slowly); the
    last ``k`` stepped. An AssertionError naming ``what`` after ``timeout_s`` (a hang guard)."""
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, f'timed out waiting for {what}'
        k += 1
        step(k)
        next_step = time.monotonic() + pace_s
        while time.monotonic() < next_step and not condition():
            executor.spin_once(timeout_sec=0.01)
    return k


def run_core_trace(clock: Any, timers: Sequence[Any], events: Sequence[Event], end_s: float,
                   feed: Callable[[str, Any], Any], take: Callable[[Any], None]) -> None:
    """The events fed to a core (``feed``) at their offsets on ``clock`` (a ManualClock), the
    core's ``timers`` (TimerSpec) ticked in between, what each returns handed to ``take``.
    At equal times a timer goes first (as on the node, where a tick is already due)."""
    ticks = [(k * spec.period_s, 0, 'timer', spec.callback) for spec in timers
             for k in range(1, int(end_s / spec.period_s) + 1)]
    merged = sorted(ticks + [(t, 1, kind, payload) for t, kind, payload in events], key=lambda e: (e[0], e[1]))
    for t_s, _order, kind, payload in merged:
        clock.set(t_s)
        if kind == 'timer':
            take(payload())
        else:
            take(feed(kind, payload))


def distinct(seen: List[Tuple[Any, ...]], key: Callable[[Tuple[Any, ...]], Any] = lambda item: item[1:]
             ) -> List[Tuple[Any, ...]]:
    """Consecutive repeats counted once: items whose ``key`` (default: all but the time,
    item 0) equals the previous one's."""
    out: List[Tuple[Any, ...]] = []
    for item in seen:
        if not out or key(out[-1]) != key(item):
            out.append(item)
    return out


def sim_time_argv(node: str, parameters: Mapping[str, Any]) -> List[str]:
    """``node --ros-args`` on simulated time with each of ``parameters`` (``-p name:=value``)."""
    argv = [node, '--ros-args', '-p', 'use_sim_time:=true']
    for name, value in parameters.items():
        argv += ['-p', f'{name}:={value}']
    return argv


class WindowProbe:
    """A launch_window node run in this process on simulated time, and a probe beside it that
    drives ``/clock`` and sends radar scans: each once the node's clock reached its stamp, the
    next once the node took the last (a paced trace: nothing dropped, nothing timed).
    ``subscribe(probe)`` makes the probe's subscriptions before the node starts; ``on_scan(t_s)``
    (optional) runs after each scan is sent (another sensor beside the radar)."""

    def __init__(self, rclpy: Any, name: str, radar: Any, subscribe: Callable[[Any], None]) -> None:
        # lazy: the message modules load with rclpy, in the session
        from rclpy.executors import SingleThreadedExecutor
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import PointCloud2

        from rescue_craft_sim.ros import conversions, qos
        from rescue_craft_sim.ros.nodes.launch_window import LaunchWindowNode
        self._clock_type, self._conversions = Clock, conversions
        self.radar = radar
        self.probe = rclpy.create_node(name)
        subscribe(self.probe)
        self.clock_pub = self.probe.create_publisher(Clock, '/clock', 10)
        self.scan_pub = self.probe.create_publisher(PointCloud2, 'wave_radar/scan', qos.SENSOR)
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.probe)
        self.node = LaunchWindowNode()
        self.executor.add_node(self.node)
        self.on_scan: Optional[Callable[[float], None]] = None

    def set_clock(self, t_s: float) -> None:
        msg = self._clock_type()
        msg.clock.sec, msg.clock.nanosec = int(t_s), int(round((t_s % 1.0) * 1e9))
        self.clock_pub.publish(msg)
        spin_until(self.executor, lambda: self.node.get_clock().now().nanoseconds >= int(t_s * 1e9) - 1000,
                   f'the node at simulated {t_s} s')

    def taken(self) -> int:
        planner = self.node.core.planner
        return planner.accepted + sum(planner.rejected.values())

    def send_scan(self, k: int) -> None:
        """Radar scan ``k`` at its stamp, once the node's clock is there; until the node took it."""
        scan = self.radar.scan(k)
        self.set_clock(scan.stamp_s)
        taken = self.taken()
        self.scan_pub.publish(self._conversions.radar_scan_to_cloud(scan.stamp_s, scan.range_m, scan.elevation_m))
        if self.on_scan is not None:
            self.on_scan(scan.stamp_s)
        spin_until(self.executor, lambda: self.taken() > taken, f'scan {k} taken')

    def close(self) -> None:
        """The node's worker process stopped (unless closed already), the nodes destroyed."""
        if not self.node.core.closing:
            self.node.close()
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self.probe.destroy_node()
