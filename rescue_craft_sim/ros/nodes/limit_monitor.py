"""``limit_monitor`` node: live comparison of a launch with the operational limits.

Wraps :class:`rescue_craft_sim.decision.limits.LimitMonitor`. Inputs: the craft CoG acceleration
(``craft/accel``, kinematic, no gravity) or any craft IMU (``craft/imu``, specific force,
so a real craft IMU can be monitored; ``acceleration_source`` picks one), the wire
tension (``wire/tension``) and the launch phase (``launch/phase``). Output: one
DiagnosticStatus per criterion in a DiagnosticArray on ``limit_status`` and ``/diagnostics``,
at ``publish_rate_hz``, plus the rejected-sample counters.
"""
from __future__ import annotations

import sys
from typing import Any, Dict, Optional, Sequence, Set

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import AccelStamped, WrenchStamped
from rclpy.node import Node
from sensor_msgs.msg import Imu
from std_msgs.msg import String
from std_srvs.srv import Trigger

from rescue_craft_sim.decision.limits import LimitMonitor
from rescue_craft_sim.live.monitor import NAME, MonitorCore, monitor_parameters, parameter_schemas, prepare_monitor
from rescue_craft_sim.live.stages import LimitReport, LimitSummary
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.sim_progress import SimProgressReporter
from rescue_craft_sim.ros.runtime import (CoreTimers, NodeClock, ValidatedParameters, run_node, specs_from_schema,
                                          status_name)

PARAMETERS = tuple(spec for group in parameter_schemas()
                   for spec in specs_from_schema(group.cls, group.base, group.source))


class LimitMonitorNode(Node):
    """Converts messages for :class:`rescue_craft_sim.live.monitor.MonitorCore` (the harness
    runs the same one)."""

    def __init__(self) -> None:
        super().__init__(NAME)
        self._core: Optional[MonitorCore] = None
        self._core_timers = CoreTimers(self, self._publish)
        self._pub_status = self.create_publisher(DiagnosticArray, 'limit_status', qos.DIAGNOSTICS)
        self._pub_diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
        self._prepared: Optional[LimitMonitor] = None
        self.params = ValidatedParameters(self, PARAMETERS, self._apply, self._validate)
        self.progress = SimProgressReporter(self)
        self.create_subscription(AccelStamped, 'craft/accel', self._on_accel, qos.SENSOR)
        self.create_subscription(Imu, 'craft/imu', self._on_imu, qos.SENSOR)
        self.create_subscription(WrenchStamped, 'wire/tension', self._on_tension, qos.SENSOR)
        self.create_subscription(String, 'launch/phase', self._on_phase, qos.EVENTS)
        self.create_service(Trigger, '~/reset', self._on_reset)

    def _validate(self, values: Dict[str, Any], changed: Set[str]) -> None:
        """add_on_set_parameters_callback: a limits file that does not load is rejected."""
        settings = monitor_parameters(values)
        if changed & {'design', 'limits_file'}:
            self._prepared = prepare_monitor(settings)

    def _apply(self, values: Dict[str, Any], changed: Set[str]) -> None:
        """add_post_set_parameters_callback (and at start-up): the side effects."""
        settings = monitor_parameters(values)
        prepared, self._prepared = self._prepared, None
        if self._core is None:
            self._core = MonitorCore(settings, NodeClock(self), prepared)
        else:
            self._core.on_parameters(settings, changed, prepared)
        self._core_timers.sync(self._core.timers())   # made again only when their period changed

    @property
    def core(self) -> MonitorCore:
        assert self._core is not None, 'parameters are applied in __init__'
        return self._core

    @property
    def report(self) -> LimitReport:
        return self.core.report

    def _on_accel(self, msg: AccelStamped) -> None:
        t_s, a_y, a_z = conversions.accel_to_yz(msg)
        if self.core.on_accel(t_s, a_y, a_z):
            self.progress.note(conversions.stamp_to_ns(msg.header.stamp))

    def _on_imu(self, msg: Imu) -> None:
        try:
            t_s, orientation, force = conversions.imu_to_core(msg)
        except conversions.ConversionError as error:   # an estimate flagged -1: disregarded
            if self.core.on_imu_without_estimate():
                self.get_logger().warning(f'craft/imu sample ignored: {error}', throttle_duration_sec=5.0)
            return
        if self.core.on_imu(t_s, orientation, force):
            self.progress.note(conversions.stamp_to_ns(msg.header.stamp))

    def _on_tension(self, msg: WrenchStamped) -> None:
        self.core.on_tension(*conversions.wrench_to_tension(msg))

    def _on_phase(self, msg: String) -> None:
        problem = self.core.on_phase(msg.data)
        if problem is not None:
            self.get_logger().warning(f'launch/phase: {problem}')

    def _on_reset(self, _request: Any, response: Any) -> Any:
        self.core.on_reset()
        response.success = True
        response.message = 'peaks cleared'
        return response

    def _publish(self, summary: LimitSummary) -> None:
        array = conversions.limit_summary_to_array(summary, status_name(self))
        self._pub_status.publish(array)
        self._pub_diagnostics.publish(array)


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(LimitMonitorNode, args)


if __name__ == '__main__':
    sys.exit(main())
