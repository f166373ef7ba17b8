"""``ship_sensors`` node: the ship's gyro and motion reference unit, in their own language, into the graph.

Wraps :class:`rescue_craft_sim.vessel.ship_sensors.ShipSensors` (decoding, epochs, the
heading conversion, the counts and the silence rule live there). Reads lines over UDP
(``listen_host``:``listen_port``, plain sentences or IEC 61162-450 datagrams) or from a
serial device (``input: serial``, ``serial_device``: set up beforehand, e.g. ``stty``) and
publishes (SENSOR QoS):

- ``fpso/heading`` (geometry_msgs/QuaternionStamped, ``world`` ENU, REP-103/105): the gyro's
  true heading (HDT / THS);
- ``mru/imu`` (sensor_msgs/Imu) + ``mru/odom`` (nav_msgs/Odometry) with one stamp per MRU
  epoch (TSS1 + $PSXN,24, and $PSXN,23): what ``mru_adapter`` turns into ``fpso/odom`` +
  ``fpso/accel``. Sway is not in these sentences: 0 (docs/bridge_alerts.md);
- ``ship_sensors/status`` (DiagnosticStatus, latched; on change and every second) and
  ``/diagnostics``: GO, or STALE with a reason naming the silent sensor; values
  ``motion_fault`` (the MRU part, which ``launch_advisor`` takes as an input fault: the
  advisory goes STALE with that reason), ``heading_fault``, and the counters
  ``accepted_<sentence>``, ``rejected_<cause>`` (checksum errors, truncated lines,
  out-of-range values, foreign sentences ... are counted and dropped).
"""
from __future__ import annotations

import sys
import threading
import time
from typing import Any, Dict, Optional, Sequence

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import QuaternionStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import Imu

from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.settings.config_io import from_mapping
from rescue_craft_sim.settings import topics
from rescue_craft_sim.vessel.ship_sensors import HeadingSample, MruEpoch, ShipSensors, ShipSensorSettings
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.runtime import (StartupError, ValidatedParameters, run_node, specs_from_schema, status_name,
                                          steady_timer)
from rescue_craft_sim.ros.ship_sensor_messages import heading_message, mru_epoch_messages
from rescue_craft_sim.ros.udp_lines import open_reader

NAME = 'ship_sensors'
PARAMETERS = specs_from_schema(ShipSensorSettings, ShipSensorSettings(), 'ship_sensors parameters')
STATUS_PERIOD_S = 1.0


class ShipSensorsNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._lock = threading.Lock()
        self._core: Optional[ShipSensors] = None
        self._reader: Any = None
        self._last_status: Optional[tuple] = None
        self._status_sent = -float('inf')
        self.params = ValidatedParameters(self, PARAMETERS, self._apply)
        self._pub_heading = self.create_publisher(QuaternionStamped, topics.FPSO_HEADING, qos.SENSOR)
        self._pub_imu = self.create_publisher(Imu, 'mru/imu', qos.SENSOR)
        self._pub_odom = self.create_publisher(Odometry, 'mru/odom', qos.SENSOR)
        self._pub_status = self.create_publisher(DiagnosticStatus, 'ship_sensors/status', qos.LATCHED)
        self._pub_diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
        p = self.params
        try:
            self._reader = open_reader(p['input'], p['listen_host'], p['listen_port'], p['serial_device'],
                                       self._on_payload)
        except OSError as error:
            raise StartupError(f'cannot read the sensors ({p["input"]}): {error}') from None
        steady_timer(self, p['check_period_s'], self._check)
        where = p['serial_device'] if p['input'] == 'serial' else f'udp {p["listen_host"]}:{self._reader.port}'
        self.get_logger().info(f'ship sensors: reading {where}')

    def _apply(self, values: Dict[str, Any], changed: set) -> None:
        settings = from_mapping(ShipSensorSettings, {k: values[k] for k in (s.name for s in PARAMETERS)},
                                'ship_sensors parameters')
        with self._lock:
            if self._core is None:
                self._core = ShipSensors(settings)
            else:
                self._core.settings = settings

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_payload(self, payload: bytes, _sender: str) -> None:
        """The reader thread: decode, publish what completes."""
        with self._lock:
            assert self._core is not None
            outputs = self._core.feed_datagram(payload, self._now_s())
        for out in outputs:
            if isinstance(out, HeadingSample):
                self._pub_heading.publish(heading_message(out))
            elif isinstance(out, MruEpoch):
                imu, odom = mru_epoch_messages(out)
                self._pub_imu.publish(imu)
                self._pub_odom.publish(odom)

    def _check(self) -> None:
        with self._lock:
            assert self._core is not None
            fresh, reason, values = self._core.status(self._now_s())
        level = Level.GO if fresh else Level.STALE
        changed = (level, reason.split(' (')[0]) != self._last_status
        if changed and level == Level.STALE:   # one call site per severity (rclpy's logger insists)
            self.get_logger().warning(reason)
        elif changed:
            self.get_logger().info(reason)
        if changed or time.monotonic() - self._status_sent >= STATUS_PERIOD_S:
            self._last_status = (level, reason.split(' (')[0])
            self._status_sent = time.monotonic()
            status = conversions.diagnostic_status(status_name(self), level, reason, values)
            self._pub_status.publish(status)
            self._pub_diagnostics.publish(conversions.diagnostic_array(max(self._now_s(), 0.0), [status]))

    def close(self) -> None:
        if self._reader is not None:
            self._reader.close()


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(ShipSensorsNode, args)


if __name__ == '__main__':
    sys.exit(main())
