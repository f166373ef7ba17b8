"""``/sim_progress``: each node of a sim-time graph tells the clock how far it has got.

Under ``use_sim_time`` a node publishes, twenty times per wall second, a ``std_msgs/Header``
on ``/sim_progress``: ``frame_id`` its fully qualified name, ``stamp`` the simulated time
up to which it has done its work (a producer on a time grid: just before its next grid
point, everything due before it published; a consumer: the stamp of the newest sample it
processed).
``graph_driver`` holds ``/clock`` to at most ``max_lead_s`` ahead of the slowest node
(:class:`rescue_craft_sim.supervisor.sim_clock.ClockGovernor`), so a x10 graph on a loaded machine
slows down instead of losing samples. A node that has noted nothing for ``idle_after_s``
of wall time (no input: limit_monitor between launches) stops reporting, so it does not
hold the clock. Nothing is published on wall time (a real-time graph needs no governor).
"""
from __future__ import annotations

import time
from typing import Optional

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_msgs.msg import Header

from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.settings import topics

SIM_PROGRESS_TOPIC = topics.SIM_PROGRESS
REPORT_PERIOD_S = 0.05
"""Wall seconds between two reports: at x10, 0.5 s of simulated time, half the clock's
default lead (the governor's report timeout is 1 s of wall time)."""
IDLE_AFTER_S = 0.5
"""Wall seconds without a note after which the node counts as idle and stops reporting."""


class SimProgressReporter:
    """Notes a node's progress and reports it on ``/sim_progress`` (only under sim time).

    ``own_timer`` False: the caller calls :meth:`publish` itself every ``REPORT_PERIOD_S``
    (the recorder's executor runs no ROS timers)."""

    def __init__(self, node: Node, own_timer: bool = True) -> None:
        self._node = node
        self._name = node.get_fully_qualified_name()
        self._newest_ns: Optional[int] = None
        self._noted_wall_s = float('-inf')
        self._published_wall_s = float('-inf')
        self.enabled = bool(node.get_parameter('use_sim_time').value)
        self._publisher = (node.create_publisher(Header, SIM_PROGRESS_TOPIC, qos.PROGRESS)
                           if self.enabled else None)
        if self.enabled and own_timer:
            node.create_timer(REPORT_PERIOD_S, self.publish, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def note(self, stamp_ns: int) -> None:
        """Work done up to simulated time ``stamp_ns`` (integer ns of the node's clock)."""
        if self.enabled:
            if self._newest_ns is None or stamp_ns > self._newest_ns:
                self._newest_ns = int(stamp_ns)
            self._noted_wall_s = time.monotonic()

    def note_now(self) -> None:
        """Everything due up to the clock's reading is done."""
        if self.enabled:
            self.note(self._node.get_clock().now().nanoseconds)

    def publish(self) -> None:
        if self._publisher is None or self._newest_ns is None:
            return
        now = time.monotonic()
        if now - self._noted_wall_s > IDLE_AFTER_S:
            return   # idle: do not hold the clock
        header = Header(frame_id=self._name)
        header.stamp = conversions.ns_to_stamp(self._newest_ns)
        self._publisher.publish(header)
        self._published_wall_s = now

    def publish_if_due(self) -> None:
        """Publish when the last report is ``REPORT_PERIOD_S`` old: for a node that calls it
        from its message callback, so that it goes on holding the clock while it works
        through a backlog in one long executor step (the recorder: the EventsExecutor hands
        it every queued message of a topic in one step, during which nothing else runs)."""
        if self._publisher is not None and time.monotonic() - self._published_wall_s >= REPORT_PERIOD_S:
            self.publish()
