"""``bridge_alerts`` node: the advisory, the launch and lift windows and the ship sensors as bridge alerts.

Wraps :class:`rescue_craft_sim.live.bridge_alerts.BridgeAlerts` (priorities, states, the ACN
rules and the sentences live there). Subscribes ``advisory``, ``launch_window``,
``ship_sensors/status``, ``lee_advice``, ``recovery_advisory`` and ``lift_window``
(DiagnosticStatus, latched)
and ``launch/phase`` (String, EVENTS);
sends ALF on every change, ALC every ``alert_list_period_s`` and HBT every
``heartbeat_period_s`` over UDP to ``destination_host``:``destination_port`` (127.0.0.1 by
default; plain sentences, or ``framing: iec61162-450``); receives ACN on ``listen_host``:
``listen_port`` from ``acn_sources`` only, answering with ALF (accepted) or ARC (refused).
Malformed, foreign and unauthorised datagrams are counted and ignored. ``/diagnostics``
(status ``bridge_alerts``, every heartbeat): the counters and each alert's state.
Sentence layouts, the priority mapping and the states: docs/bridge_alerts.md.
"""
from __future__ import annotations

import socket
import sys
import threading
import time
from typing import Any, Callable, Dict, List, Optional, Sequence

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.node import Node
from std_msgs.msg import String

from rescue_craft_sim.live.bridge_alerts import ALERTS, BridgeAlerts, BridgeAlertSettings
from rescue_craft_sim.nmea.sentences import MAX_SENTENCE_CHARS
from rescue_craft_sim.settings.config_io import ParameterError, from_mapping
from rescue_craft_sim.settings.topics import LEE_ADVICE, LIFT_WINDOW, RECOVERY_ADVISORY
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.runtime import (StartupError, ValidatedParameters, guarded, run_node, specs_from_schema,
                                          status_name, steady_timer)
from rescue_craft_sim.ros.udp_lines import DatagramReader

NAME = 'bridge_alerts'
PARAMETERS = specs_from_schema(BridgeAlertSettings, BridgeAlertSettings(), 'bridge_alerts parameters')
TICK_PERIOD_S = 0.05
MAX_DATAGRAM_LINES = 1400 // MAX_SENTENCE_CHARS   # keep a datagram within one Ethernet frame


class BridgeAlertsNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._lock = threading.Lock()
        self._core: Optional[BridgeAlerts] = None
        self._receiver: Optional[DatagramReader] = None
        self.params = ValidatedParameters(self, PARAMETERS, self._apply)
        core = self._alerts()
        s = core.settings
        self._sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._destination = (s.destination_host, s.destination_port)
        if s.listen_port:
            try:
                self._receiver = DatagramReader(s.listen_host, s.listen_port, self._on_datagram)
            except OSError as error:
                raise StartupError(f'cannot receive ACN on {s.listen_host}:{s.listen_port}: {error}') from None
        self._pub_diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
        for key, topic in (('advisory', 'advisory'), ('launch_window', 'launch_window'),
                           ('ship_sensors', 'ship_sensors/status'), (LEE_ADVICE, LEE_ADVICE),
                           (RECOVERY_ADVISORY, RECOVERY_ADVISORY), (LIFT_WINDOW, LIFT_WINDOW)):
            self.create_subscription(DiagnosticStatus, topic, guarded(self, topic, self._status_callback(key)),
                                     qos.LATCHED)
        self.create_subscription(String, 'launch/phase', guarded(self, 'launch/phase', self._on_phase), qos.EVENTS)
        steady_timer(self, TICK_PERIOD_S, self._tick)
        self._heartbeats = 0
        self.get_logger().info(f'bridge alerts to udp {s.destination_host}:{s.destination_port} ({s.framing}); '
                               f'ACN on {s.listen_host}:{self.listen_port} from {", ".join(s.sources())}')

    @property
    def listen_port(self) -> int:
        return self._receiver.port if self._receiver is not None else 0

    def _apply(self, values: Dict[str, Any], changed: set) -> None:
        try:
            settings = from_mapping(BridgeAlertSettings, {spec.name: values[spec.name] for spec in PARAMETERS},
                                    'bridge_alerts parameters')
        except ParameterError as error:
            raise StartupError(str(error)) from None
        if self._core is None:
            self._core = BridgeAlerts(settings)

    def _alerts(self) -> BridgeAlerts:
        assert self._core is not None   # made by the first parameter callback
        return self._core

    def _send(self, lines: List[str]) -> None:
        for start in range(0, len(lines), MAX_DATAGRAM_LINES):
            with self._lock:
                payload = self._alerts().frame(lines[start:start + MAX_DATAGRAM_LINES])
            try:
                self._sender.sendto(payload, self._destination)
            except OSError as error:   # a network fault must not end the node; the bridge misses the heartbeat
                self.get_logger().error(f'alert datagram not sent to {self._destination}: {error}',
                                        throttle_duration_sec=5.0)

    def _status_callback(self, key: str) -> Callable[[DiagnosticStatus], None]:
        return lambda msg: self._on_status(key, msg)

    def _on_status(self, key: str, msg: DiagnosticStatus) -> None:
        reading = conversions.read_status(msg, key)
        with self._lock:
            lines = self._alerts().update(key, reading.level, reading.reason, time.monotonic(), reading.values)
        self._send(lines)

    def _on_phase(self, msg: String) -> None:
        with self._lock:
            lines = self._alerts().set_phase(str(msg.data), time.monotonic())
        self._send(lines)

    def _on_datagram(self, payload: bytes, host: str) -> None:
        with self._lock:
            core = self._alerts()
            before = dict(core.ignored)
            lines = core.receive(payload, host, time.monotonic())
            ignored = core.last_ignored if core.ignored != before else None
        if ignored:
            self.get_logger().warning(f'datagram from {host} ignored: {ignored}', throttle_duration_sec=5.0)
        self._send(lines)

    def _tick(self) -> None:
        with self._lock:
            lines = self._alerts().tick(time.monotonic())
        self._send(lines)
        if any(line[3:6] == 'HBT' for line in lines):
            self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        with self._lock:
            core = self._alerts()
            values: Dict[str, Any] = {'commands_accepted': core.commands_accepted,
                                      'commands_refused': core.commands_refused,
                                      **{f'ignored_{k}': v for k, v in core.ignored.items()},
                                      'last_ignored': core.last_ignored or ''}
            for definition in ALERTS:
                alert = core.alert(definition.key)
                values[f'{definition.key}_state'] = alert.state
                values[f'{definition.key}_priority'] = alert.priority or ''
            ignored = sum(core.ignored.values())
        status = conversions.diagnostic_status(status_name(self), 'WARN' if ignored else 'OK',
                                               'bridge alert sentences and commands', values)
        self._pub_diagnostics.publish(conversions.diagnostic_array(max(self.get_clock().now().nanoseconds * 1e-9,
                                                                       0.0), [status]))

    def close(self) -> None:
        if self._receiver is not None:
            self._receiver.close()
        self._sender.close()


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(BridgeAlertsNode, args)


if __name__ == '__main__':
    sys.exit(main())
