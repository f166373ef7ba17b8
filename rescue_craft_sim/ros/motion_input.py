"""FPSO CoG motion input shared by launch_dynamics and launch_advisor.

Subscribes ``fpso/odom`` + ``fpso/accel`` and hands each half to the core's
:class:`~rescue_craft_sim.live.stages.MotionPairer` (the harness pairs bags with the same
object); a completed pair becomes ``(t_s, displacement, velocity, acceleration)`` for the
core (which rejects and counts NaN, implausible and out-of-order samples itself).
`FpsoMotionInput.publishers` tells which nodes publish each topic (more
than one is an input fault for the advisor). ``sensor_fault`` is the ship sensors' own word
on the motion source (``ship_sensors/status``, value ``motion_fault``: "MRU silent: ..."), so
that an advisory made STALE by a silent MRU names it.
"""
from __future__ import annotations

from typing import Any, Callable, Dict, List, Optional

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import AccelStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node

from rescue_craft_sim.live.message_fields import ACCEL, ODOM
from rescue_craft_sim.live.stages import MotionPairer
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.sim_progress import SimProgressReporter

MotionCallback = Callable[[float, Any, Any, Any], None]


class FpsoMotionInput:
    """Pairs Odometry and AccelStamped of the FPSO CoG by stamp; calls ``on_sample``."""

    def __init__(self, node: Node, cog_z_m: float, on_sample: MotionCallback,
                 max_pending: int = 2 * qos.SENSOR_DEPTH, callback_group: Any = None,
                 progress: Optional[SimProgressReporter] = None, launch_side: str = 'port') -> None:
        self._node = node
        self._progress = progress   # notes each sample once the node has processed it
        self._cog_z_m = cog_z_m
        self._launch_side = launch_side   # REP-103 messages -> the model plane (ship_frame)
        self._on_sample = on_sample
        self.pairer = MotionPairer(max_pending)
        self.sensor_fault: Optional[str] = None   # the ship sensors' motion fault, None: none said
        node.create_subscription(DiagnosticStatus, 'ship_sensors/status', self._on_sensor_status, qos.LATCHED,
                                 callback_group=callback_group)
        self._subscriptions = {
            ODOM: node.create_subscription(Odometry, ODOM, self._on_odom, qos.SENSOR,
                                           callback_group=callback_group),
            ACCEL: node.create_subscription(AccelStamped, ACCEL, self._on_accel, qos.SENSOR,
                                            callback_group=callback_group)}

    @property
    def paired(self) -> int:
        return self.pairer.paired

    @property
    def unpaired(self) -> int:
        return self.pairer.unpaired

    def publishers(self) -> Dict[str, List[str]]:
        """{resolved topic name: the publishing nodes} of both motion topics (remaps applied)."""
        return {sub.topic_name: [f'{info.node_namespace.rstrip("/")}/{info.node_name}'
                                 for info in self._node.get_publishers_info_by_topic(sub.topic_name)]
                for sub in self._subscriptions.values()}

    def _on_sensor_status(self, msg: DiagnosticStatus) -> None:
        fault = conversions.values_dict(msg).get('motion_fault', '')
        self.sensor_fault = fault or None

    def _on_odom(self, msg: Odometry) -> None:
        self._take(ODOM, msg)

    def _on_accel(self, msg: AccelStamped) -> None:
        self._take(ACCEL, msg)

    def _take(self, kind: str, msg: Any) -> None:
        pair = self.pairer.add(kind, conversions.stamp_to_ns(msg.header.stamp), msg)
        if pair is not None:
            self._on_sample(*conversions.messages_to_fpso_motion(pair[0], pair[1], self._cog_z_m,
                                                                 self._launch_side))
            if self._progress is not None:
                self._progress.note(conversions.stamp_to_ns(msg.header.stamp))
