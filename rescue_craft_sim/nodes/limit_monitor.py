"""``limit_monitor`` node: live comparison of a launch with the operational limits.

Wraps :class:`rescue_craft_sim.limits.LimitMonitor`. Inputs: the craft CoG acceleration
(``craft/accel``, kinematic, no gravity) or any craft IMU (``craft/imu``, specific force,
so a real craft IMU can be monitored; ``acceleration_source`` picks one), the wire
tension (``wire/tension``) and the launch phase (``launch/phase``). Output: one
DiagnosticStatus per criterion in a DiagnosticArray on ``limit_status`` and ``/diagnostics``,
at ``publish_rate_hz``, plus the rejected-sample counters.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, Dict, Optional, Sequence, Set

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import AccelStamped, WrenchStamped
from rclpy.node import Node
from sensor_msgs.msg import Imu
from std_msgs.msg import String
from std_srvs.srv import Trigger

from ..config_io import config_dir
from ..limits import LimitMonitor, load_limit_policy
from ..parameters import DESIGNS
from ..stages import LimitReport
from . import conversions, qos
from .sim_progress import SimProgressReporter
from .runtime import ParamSpec, ValidatedParameters, any_string, in_range, one_of, run_node, status_name

NAME = 'limit_monitor'

PARAMETERS = (
    ParamSpec('design', 'conventional', 'davit design whose criteria apply: conventional | concept',
              one_of(DESIGNS)),
    ParamSpec('acceleration_source', 'accel', 'accel: craft/accel (kinematic); imu: craft/imu '
              '(specific force, e.g. a real craft IMU)', one_of(('accel', 'imu'))),
    ParamSpec('limits_file', 'limits.yaml', 'limit policy, relative to config/ or absolute', any_string),
    ParamSpec('publish_rate_hz', 2.0, 'status publication rate, Hz', in_range(0.01, 100.0)),
)


class LimitMonitorNode(Node):
    """Wraps :class:`rescue_craft_sim.stages.LimitReport` (the harness runs the same one)."""

    def __init__(self) -> None:
        super().__init__(NAME)
        self._report: Optional[LimitReport] = None
        self._timer: Any = None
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
        if changed & {'design', 'limits_file'}:
            path = Path(values['limits_file'])
            policy = load_limit_policy(path if path.is_absolute() else config_dir() / path)
            self._prepared = LimitMonitor(policy, values['design'])

    def _apply(self, values: Dict[str, Any], changed: Set[str]) -> None:
        """add_post_set_parameters_callback (and at start-up): the side effects."""
        if changed & {'design', 'limits_file'} and self._prepared is not None:
            monitor, self._prepared = self._prepared, None
            if self._report is None:
                self._report = LimitReport(monitor, values['design'], values['acceleration_source'])
            else:
                self._report.replace_monitor(monitor, values['design'])
        assert self._report is not None
        self._report.acceleration_source = values['acceleration_source']
        if 'publish_rate_hz' in changed:
            if self._timer is not None:
                self.destroy_timer(self._timer)
            self._timer = self.create_timer(1.0 / values['publish_rate_hz'], self._publish)

    @property
    def report(self) -> LimitReport:
        assert self._report is not None, 'parameters are applied in __init__'
        return self._report

    def _uses(self, source: str) -> bool:
        return self.report.acceleration_source == source

    def _on_accel(self, msg: AccelStamped) -> None:
        if self._uses('accel'):
            t_s, a_y, a_z = conversions.accel_to_yz(msg)
            self.report.monitor.update_acceleration(t_s, a_y, a_z)
            self.progress.note(conversions.stamp_to_ns(msg.header.stamp))

    def _on_imu(self, msg: Imu) -> None:
        if self._uses('imu'):
            try:
                t_s, orientation, force = conversions.imu_to_core(msg)
            except conversions.ConversionError as error:   # an estimate flagged -1: disregarded
                self.report.monitor.rejected['no_estimate'] += 1
                self.get_logger().warning(f'craft/imu sample ignored: {error}', throttle_duration_sec=5.0)
                return
            self.report.monitor.update_imu(t_s, orientation, force)
            self.progress.note(conversions.stamp_to_ns(msg.header.stamp))

    def _on_tension(self, msg: WrenchStamped) -> None:
        self.report.monitor.update_tension(*conversions.wrench_to_tension(msg))

    def _on_phase(self, msg: String) -> None:
        try:
            self.report.set_phase(msg.data)
        except ValueError as error:
            self.get_logger().warning(f'launch/phase: {error}')

    def _on_reset(self, _request: Any, response: Any) -> Any:
        self.report.monitor.reset()
        response.success = True
        response.message = 'peaks cleared'
        return response

    def _publish(self) -> None:
        t_s = self.get_clock().now().nanoseconds * 1e-9
        array = conversions.limit_summary_to_array(self.report.summary(t_s), status_name(self))
        self._pub_status.publish(array)
        self._pub_diagnostics.publish(array)


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(LimitMonitorNode, args)


if __name__ == '__main__':
    sys.exit(main())
