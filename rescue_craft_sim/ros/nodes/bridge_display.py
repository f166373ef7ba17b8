"""``bridge_display`` node: the launch advisory on one local web page, for the bridge.

Thin wrapper over :class:`rescue_craft_sim.display.bridge_view.BridgeView` (every display rule,
STALE included, lives there). Subscribes to

- ``advisory`` (diagnostic_msgs/DiagnosticStatus), reliable + transient-local, depth 1, with
  no deadline or liveliness requested: compatible with the advisor's ``LATCHED`` profile
  and with ``advisory_qos()`` (deadline 2 s, liveliness lease 2 s) alike, since a reader that
  asks for less than the writer offers always matches. Liveliness changes of the advisor's
  writer are still reported to the reader (the writer's lease) and turn the page STALE, and
  so does a second matched writer; the heartbeat rule (``heartbeat_timeout_s``, a safety
  setting: bounded to (1, 2] s and read-only at run time) catches an advisor that is alive
  but silent;
- ``launch_window`` and ``lift_window`` (DiagnosticStatus, reliable + transient-local), when
  they are published, each with the same events and heartbeat rule (display/bridge_view.py:
  when a window is shown valid);
- ``launch/phase`` (std_msgs/String, the EVENTS profile);
- ``craft/accel`` (geometry_msgs/AccelStamped), best effort: it matches a reliable or a
  best-effort publisher, and a lost sample only thins the plot;
- for the side view, what the ``scene`` node draws from: ``fpso/odom``, ``nock/odom``,
  ``craft/odom`` (nav_msgs/Odometry) and ``wire/tension`` (geometry_msgs/WrenchStamped), SENSOR
  (best effort), and ``sea_state`` (LATCHED); the geometry is the launch configuration's
  (``design``, ``launch_side``; the davit's deck at ``scene.DEFAULT_DECK_HEIGHT_M``);

a message that cannot be read (a level not 0..3) is logged, counted and shown as STALE; no
callback lets an exception end the node. It serves the page (``rescue_craft_sim/display/web/``:
HTML, CSS and the canvas plot script, no CDN, nothing fetched from outside) with
:class:`rescue_craft_sim.display.web_server.WebServer` on ``host``:``port`` (default
127.0.0.1:8080): ``/`` the page, ``/ws`` a WebSocket pushing the view ``update_rate_hz``
times a second, ``/api/state`` the same JSON once; read-only (GET only, 405 otherwise) and
bounded by the read-only ``max_connections``, ``max_clients``, ``max_request_bytes`` and
``idle_timeout_s`` (docs/security.md). The page itself turns STALE when its
feed stops (the node died). The web server runs on its own thread and event loop; the
ROS callbacks and the server share the view under a lock. Ctrl-C, SIGINT, SIGTERM: the
server closes its connections and stops, the node exits with status 0.
"""
from __future__ import annotations

import sys
import threading
import time
from pathlib import Path
from typing import Any, Dict, Optional, Sequence

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from rescue_craft_sim.display.bridge_view import (DEFAULT_HEARTBEAT_TIMEOUT_S, HEARTBEAT_TIMEOUT_RANGE_S, BridgeView,
                                                  heartbeat_timeout_problem)
from rescue_craft_sim.display.web_server import LIMIT_RANGES, ServerLimits, ServerStartError, WebServer
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.live.scene import DEFAULT_DECK_HEIGHT_M, scene_geometry
from rescue_craft_sim.settings import topics
from rescue_craft_sim.settings.choices import DESIGNS
from rescue_craft_sim.settings.config_io import config_dir
from rescue_craft_sim.windows.launch_window import load_window_settings
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.runtime import (ParamSpec, StartupError, ValidatedParameters, any_string, guarded, in_range,
                                          integer_in, one_of, run_node)
from rescue_craft_sim.ros.sea_parameters import launch_side_parameter

NAME = 'bridge_display'
LIMITS = ServerLimits()

ADVISORY_QOS = qos.LATCHED
"""Reliable, transient-local, depth 1, no deadline/liveliness requested (see the module doc)."""
WINDOW_QOS = qos.LATCHED
ACCEL_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=qos.SENSOR_DEPTH,
                       reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE)


def _limit(name: str, description: str) -> ParamSpec:
    """A read-only bound of the page's server, its default and range from web_server.py."""
    default = getattr(LIMITS, name)
    low, high = LIMIT_RANGES[name]
    check = in_range(low, high) if isinstance(default, float) else integer_in(int(low), int(high))
    return ParamSpec(name, default, description, check, read_only=True, minimum=low, maximum=high)


PARAMETERS = (
    ParamSpec('host', '127.0.0.1', 'address the page is served on (127.0.0.1: this computer only; '
              '0.0.0.0 to serve the bridge network; docs/security.md)', any_string, read_only=True),
    ParamSpec('port', 8080, 'TCP port of the page (0: any free port, logged)', integer_in(0, 65535),
              read_only=True, minimum=0, maximum=65535),
    _limit('max_connections', 'open TCP connections to the page at most (more: 503 and closed)'),
    _limit('max_clients', 'live page feeds (WebSockets) at most (more: 503)'),
    _limit('max_request_bytes', 'bytes of a request line, of each header and of a WebSocket frame from the '
           'page at most (no request body is accepted)'),
    _limit('idle_timeout_s', 's; an idle connection, or a page that answers no ping, is closed after it'),
    ParamSpec('heartbeat_timeout_s', DEFAULT_HEARTBEAT_TIMEOUT_S,
              's; the page shows STALE when no advisory (or launch window) arrived for longer; a safety '
              'setting: in (1, 2] s (longer than the 1 Hz heartbeat, at most the 2 s deadline), read-only '
              'at run time', heartbeat_timeout_problem, read_only=True,
              minimum=HEARTBEAT_TIMEOUT_RANGE_S[0], maximum=HEARTBEAT_TIMEOUT_RANGE_S[1]),
    ParamSpec('history_s', 60.0, 's of craft acceleration on the rolling plot', in_range(5.0, 600.0)),
    ParamSpec('update_rate_hz', 4.0, 'Hz, page updates', in_range(0.5, 20.0)),
    ParamSpec('design', 'conventional', 'design whose acceleration limits are drawn until the advisory '
              'names one', one_of(DESIGNS)),
    ParamSpec('limits_file', 'limits.yaml', 'limit policy, relative to config/ or absolute', any_string),
    launch_side_parameter(),   # the plot's a_y is outboard-positive: REP-103 y mirrored for starboard
)


class BridgeDisplayNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._lock = threading.Lock()
        self._view: Optional[BridgeView] = None
        self._server: Optional[WebServer] = None
        self.params = ValidatedParameters(self, PARAMETERS, self._apply)
        self.create_subscription(
            DiagnosticStatus, 'advisory',
            guarded(self, 'advisory', self._on_advisory, lambda why: self._on_unusable('advisory', why)),
            ADVISORY_QOS,
            event_callbacks=SubscriptionEventCallbacks(liveliness=self._on_liveliness, matched=self._on_matched,
                                                       incompatible_qos=self._on_incompatible_qos))
        for topic in (topics.LAUNCH_WINDOW, topics.LIFT_WINDOW):   # each with its own publisher's events
            self.create_subscription(
                DiagnosticStatus, topic, guarded(self, topic, self._window_callback(topic),
                                                 self._unusable_callback(topic)), WINDOW_QOS,
                event_callbacks=SubscriptionEventCallbacks(liveliness=self._window_liveliness_callback(topic),
                                                           matched=self._window_matched_callback(topic)))
        for topic, callback in ((topics.LEE_ADVICE, self._on_lee), (topics.RECOVERY_ADVISORY, self._on_recovery)):
            self.create_subscription(DiagnosticStatus, topic,
                                     guarded(self, topic, callback, self._unusable_callback(topic)), qos.LATCHED)
        self.create_subscription(String, 'launch/phase', self._on_phase, qos.EVENTS)
        self.create_subscription(AccelStamped, 'craft/accel', self._on_accel, ACCEL_QOS)
        for topic, kind, take, profile in ((topics.FPSO_ODOM, Odometry, 'on_fpso_odom', qos.SENSOR),
                                           (topics.NOCK_ODOM, Odometry, 'on_nock_odom', qos.SENSOR),
                                           (topics.CRAFT_ODOM, Odometry, 'on_craft_odom', qos.SENSOR),
                                           (topics.WIRE_TENSION, WrenchStamped, 'on_wire_tension', qos.SENSOR),
                                           (topics.SEA_STATE, DiagnosticStatus, 'on_sea_state', qos.LATCHED)):
            self.create_subscription(kind, topic, guarded(self, topic, self._to_view(take)), profile)
        try:
            limits = ServerLimits(self.params['max_connections'], self.params['max_clients'],
                                  self.params['max_request_bytes'], self.params['idle_timeout_s'])
        except ValueError as error:
            raise StartupError(str(error)) from None
        self._server = WebServer(self.params['host'], self.params['port'], self._snapshot,
                                 lambda: 1.0 / self.params['update_rate_hz'], limits=limits)
        try:
            port = self._server.start()
        except ServerStartError as error:
            raise StartupError(str(error)) from None
        self.url = f'http://{self.params["host"]}:{port}/'
        self.get_logger().info(f'bridge display serving {self.url}')
        print(f'bridge_display: serving {self.url}', flush=True)

    def _apply(self, values: Dict[str, Any], changed: set) -> None:
        if self._server is not None and changed & {'host', 'port'}:
            raise ValueError('host and port are fixed once the page is served (restart the node)')
        if self._view is None or changed & {'design', 'limits_file', 'history_s', 'launch_side'}:
            path = Path(values['limits_file'])
            policy = load_limit_policy(path if path.is_absolute() else config_dir() / path)
            geometries = {design: scene_geometry(load_launch_config(design), values['launch_side'],
                                                 DEFAULT_DECK_HEIGHT_M) for design in DESIGNS}
            window = load_window_settings()   # the window node's grace and search horizon
            view = BridgeView(policy, design=values['design'], heartbeat_timeout_s=values['heartbeat_timeout_s'],
                              history_s=values['history_s'], steady=time.monotonic,
                              window_start_grace_s=window.start_grace_s, window_horizon_s=window.horizon_s,
                              scene_geometries=geometries)
            with self._lock:
                if self._view is not None:
                    view.keep_received(self._view)
                self._view = view

    def _current_view(self) -> BridgeView:
        """The view (made by the first parameter callback, before any subscription)."""
        assert self._view is not None
        return self._view

    # callbacks -----------------------------------------------------------------------
    def _read(self, msg: DiagnosticStatus, what: str) -> conversions.StatusReading:
        reading = conversions.read_status(msg, what)
        if reading.problem:
            self.get_logger().warning(f'{what}: {reading.problem}: shown as STALE', throttle_duration_sec=10.0)
        return reading

    def _on_advisory(self, msg: DiagnosticStatus) -> None:
        level, reason, values, problem = self._read(msg, 'advisory')
        with self._lock:
            self._current_view().on_advisory(level, reason, values, malformed=bool(problem))

    def _on_lee(self, msg: DiagnosticStatus) -> None:
        level, reason, values, problem = self._read(msg, topics.LEE_ADVICE)
        with self._lock:
            self._current_view().on_lee_advice(level, reason, values, malformed=bool(problem))

    def _on_recovery(self, msg: DiagnosticStatus) -> None:
        level, reason, values, problem = self._read(msg, topics.RECOVERY_ADVISORY)
        with self._lock:
            self._current_view().on_recovery_advisory(level, reason, values, malformed=bool(problem))

    def _unusable_callback(self, what: str) -> Any:
        return lambda why: self._on_unusable(what, why)

    def _on_unusable(self, what: str, reason: str) -> None:
        """A message whose handling failed: STALE with the reason, counted (never the last level)."""
        with self._lock:
            view = self._current_view()
            take = {'advisory': view.on_advisory, topics.LEE_ADVICE: view.on_lee_advice,
                    topics.RECOVERY_ADVISORY: view.on_recovery_advisory,
                    topics.LIFT_WINDOW: view.on_lift_window}.get(what, view.on_launch_window)
            take('STALE', f'STALE: {reason}', {}, malformed=True)

    def _on_liveliness(self, info) -> None:
        alive = info.alive_count > 0
        text = f'advisory writers alive: {info.alive_count}, not alive: {info.not_alive_count}'
        if alive:
            self.get_logger().info(text)
        else:
            self.get_logger().warning(text)
        with self._lock:
            self._current_view().on_advisor_liveliness(alive)

    def _on_matched(self, info) -> None:
        text = f'advisory writers matched: {info.current_count}'
        if info.current_count:
            self.get_logger().info(text)
        else:
            self.get_logger().warning(text)
        with self._lock:
            self._current_view().on_advisor_matched(info.current_count)

    def _on_incompatible_qos(self, info) -> None:
        self.get_logger().error(f'an advisory publisher offers a QoS this display cannot match '
                                f'(policy {info.last_policy_kind}); its advisories do not arrive')

    def _window_callback(self, topic: str) -> Any:
        def on_window(msg: DiagnosticStatus) -> None:
            level, message, values, problem = self._read(msg, topic)
            with self._lock:
                self._current_view().on_window(topic, level, message, values, malformed=bool(problem))
        return on_window

    def _window_liveliness_callback(self, topic: str) -> Any:
        def on_liveliness(info) -> None:
            alive = info.alive_count > 0
            if not alive:
                self.get_logger().warning(f'{topic} writers alive: {info.alive_count}, '
                                          f'not alive: {info.not_alive_count}')
            with self._lock:
                self._current_view().on_window_liveliness(alive, topic)
        return on_liveliness

    def _window_matched_callback(self, topic: str) -> Any:
        def on_matched(info) -> None:
            with self._lock:
                self._current_view().on_window_matched(info.current_count, topic)
        return on_matched

    def _on_phase(self, msg: String) -> None:
        with self._lock:
            self._current_view().on_phase(msg.data)

    def _to_view(self, method: str):
        """A callback handing the message to the view's ``method`` (the side view's inputs)."""
        def deliver(msg: Any) -> None:
            with self._lock:
                getattr(self._current_view(), method)(msg)
        return deliver

    def _on_accel(self, msg: AccelStamped) -> None:
        t_s, a_y, a_z = conversions.accel_to_yz(msg, self.params['launch_side'])
        with self._lock:
            self._current_view().on_craft_accel(t_s, a_y, a_z)

    def _snapshot(self) -> Dict[str, Any]:
        ros_now_s = self.get_clock().now().nanoseconds * 1e-9
        with self._lock:
            state = self._current_view().snapshot(ros_now_s)
        state['display'] = {'node': self.get_fully_qualified_name(), 'served_at_s': time.time(),
                            'update_period_s': 1.0 / self.params['update_rate_hz']}
        return state

    def close(self) -> None:
        """Called by run_node on shutdown: stop serving before the node goes."""
        if self._server is not None:
            self._server.stop()


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(BridgeDisplayNode, args)


if __name__ == '__main__':
    sys.exit(main())
