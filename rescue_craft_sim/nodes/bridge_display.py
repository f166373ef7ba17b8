"""``bridge_display`` node: the launch advisory on one local web page, for the bridge.

Thin wrapper over :class:`rescue_craft_sim.bridge_view.BridgeView` (every display rule,
STALE included, lives there). Subscribes to

- ``advisory`` (diagnostic_msgs/DiagnosticStatus), reliable + transient-local, depth 1, with
  no deadline or liveliness requested: compatible with the advisor's ``LATCHED`` profile
  and with ``advisory_qos()`` (deadline 2 s, liveliness lease 2 s) alike, since a reader that
  asks for less than the writer offers always matches. Liveliness changes of the advisor's
  writer are still reported to the reader (the writer's lease) and turn the page STALE;
  the heartbeat rule (``heartbeat_timeout_s``) catches an advisor that is alive but silent;
- ``launch_window`` (DiagnosticStatus, reliable + transient-local), when it is published;
- ``launch/phase`` (std_msgs/String, the EVENTS profile);
- ``craft/accel`` (geometry_msgs/AccelStamped), best effort: it matches a reliable or a
  best-effort publisher, and a lost sample only thins the plot;

and serves the page (``rescue_craft_sim/web/``: HTML, CSS and the canvas plot script, no
CDN, nothing fetched from outside) with aiohttp on ``host``:``port`` (default
127.0.0.1:8080): ``/`` the page, ``/ws`` a WebSocket pushing the view ``update_rate_hz``
times a second, ``/api/state`` the same JSON once. The page itself turns STALE when its
feed stops (the node died). The web server runs on its own thread and event loop; the
ROS callbacks and the server share the view under a lock. Ctrl-C, SIGINT, SIGTERM: the
server closes its connections and stops, the node exits with status 0.
"""
from __future__ import annotations

import asyncio
import json
import math
import sys
import threading
import time
from pathlib import Path
from typing import Any, Callable, Dict, Optional, Sequence

from aiohttp import WSMsgType, web
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import AccelStamped
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from ..bridge_view import DEFAULT_HEARTBEAT_TIMEOUT_S, BridgeView
from ..choices import DESIGNS
from ..config_io import config_dir
from ..limits import load_limit_policy
from . import conversions, qos
from .runtime import (ParamSpec, StartupError, ValidatedParameters, any_string, in_range, one_of,
                      run_node)
from .sea_parameters import launch_side_parameter

NAME = 'bridge_display'
WEB_DIR = Path(__file__).resolve().parent.parent / 'web'

ADVISORY_QOS = qos.LATCHED
"""Reliable, transient-local, depth 1, no deadline/liveliness requested (see the module doc)."""
WINDOW_QOS = qos.LATCHED
ACCEL_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=qos.SENSOR_DEPTH,
                       reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE)


def _heartbeat(value: Any) -> Optional[str]:
    bad = in_range(0.0, 60.0)(value)
    if bad:
        return bad
    return None if value == 0 or value >= 0.5 else f'= {value} must be 0 (off) or in [0.5, 60]'


PARAMETERS = (
    ParamSpec('host', '127.0.0.1', 'address the page is served on (read-only; 127.0.0.1: this computer '
              'only; 0.0.0.0 to serve the bridge network)', any_string),
    ParamSpec('port', 8080, 'TCP port of the page (read-only; 0: any free port, logged)',
              lambda v: None if isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= 65535
              else f'= {v!r} must be an integer in [0, 65535]'),
    ParamSpec('heartbeat_timeout_s', DEFAULT_HEARTBEAT_TIMEOUT_S,
              's; the page shows STALE when no advisory arrived for longer (0: off, for an advisor '
              'that publishes only on change)', _heartbeat),
    ParamSpec('history_s', 60.0, 's of craft acceleration on the rolling plot', in_range(5.0, 600.0)),
    ParamSpec('update_rate_hz', 4.0, 'Hz, page updates', in_range(0.5, 20.0)),
    ParamSpec('design', 'conventional', 'design whose acceleration limits are drawn until the advisory '
              'names one', one_of(DESIGNS)),
    ParamSpec('limits_file', 'limits.yaml', 'limit policy, relative to config/ or absolute', any_string),
    launch_side_parameter(),   # the plot's a_y is outboard-positive: REP-103 y mirrored for starboard
)


def json_safe(value: Any) -> Any:
    """NaN and infinities become null (JSON has neither; the page shows them as unknown)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


class WebServer:
    """aiohttp on its own thread and event loop; ``snapshot()`` gives the JSON-able state."""

    def __init__(self, host: str, port: int, snapshot: Callable[[], Dict[str, Any]],
                 period_s: Callable[[], float], web_dir: Path = WEB_DIR) -> None:
        self.host, self.port = host, int(port)
        self._snapshot, self._period_s, self._web_dir = snapshot, period_s, web_dir
        self._loop: Optional[asyncio.AbstractEventLoop] = None
        self._stop: Optional[asyncio.Event] = None
        self._clients: set = set()
        self._thread: Optional[threading.Thread] = None
        self._started = threading.Event()
        self._error: Optional[BaseException] = None

    # lifecycle -----------------------------------------------------------------------
    def start(self, timeout_s: float = 20.0) -> int:
        """Bind and serve; the bound port. StartupError if the address cannot be used."""
        self._thread = threading.Thread(target=self._run, name='bridge_display_web', daemon=True)
        self._thread.start()
        if not self._started.wait(timeout_s):
            raise StartupError(f'web server did not start within {timeout_s:g} s')
        if self._error is not None:
            raise StartupError(f'cannot serve on {self.host}:{self.port}: {self._error}')
        return self.port

    def stop(self, timeout_s: float = 5.0) -> None:
        loop, stop = self._loop, self._stop
        if loop is not None and stop is not None and not loop.is_closed():
            try:
                loop.call_soon_threadsafe(stop.set)
            except RuntimeError:  # the loop closed meanwhile
                pass
        if self._thread is not None:
            self._thread.join(timeout_s)

    def _run(self) -> None:
        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        self._loop = loop
        try:
            loop.run_until_complete(self._serve())
        except BaseException as error:  # noqa: BLE001 - reported to start()
            self._error = error
            self._started.set()
        finally:
            loop.close()

    async def _serve(self) -> None:
        self._stop = asyncio.Event()
        app = web.Application()
        app.router.add_get('/', self._index)
        app.router.add_get('/api/state', self._state)
        app.router.add_get('/ws', self._websocket)
        app.router.add_static('/static/', self._web_dir, show_index=False, follow_symlinks=False)
        app.on_shutdown.append(self._close_clients)
        runner = web.AppRunner(app, handle_signals=False, access_log=None, shutdown_timeout=2.0)
        await runner.setup()
        site = web.TCPSite(runner, self.host, self.port)
        try:
            await site.start()
        except OSError as error:
            await runner.cleanup()
            self._error = error
            self._started.set()
            return
        sockets = getattr(getattr(site, '_server', None), 'sockets', None) or []
        if sockets:
            self.port = int(sockets[0].getsockname()[1])
        self._started.set()
        await self._stop.wait()
        await runner.cleanup()

    async def _close_clients(self, _app: web.Application) -> None:
        for ws in list(self._clients):
            await ws.close(code=1001, message=b'bridge display stopping')

    # handlers ------------------------------------------------------------------------
    def _state_text(self) -> str:
        return json.dumps(json_safe(self._snapshot()), allow_nan=False, separators=(',', ':'))

    async def _index(self, _request: web.Request) -> web.StreamResponse:
        return web.FileResponse(self._web_dir / 'index.html', headers={'Cache-Control': 'no-store'})

    async def _state(self, _request: web.Request) -> web.Response:
        return web.Response(text=self._state_text(), content_type='application/json',
                            headers={'Cache-Control': 'no-store'})

    async def _websocket(self, request: web.Request) -> web.WebSocketResponse:
        ws = web.WebSocketResponse(heartbeat=10.0)
        await ws.prepare(request)
        self._clients.add(ws)
        sender = asyncio.ensure_future(self._push(ws))
        try:
            async for message in ws:  # the page sends nothing; this notices the close
                if message.type == WSMsgType.ERROR:
                    break
        finally:
            sender.cancel()
            self._clients.discard(ws)
        return ws

    async def _push(self, ws: web.WebSocketResponse) -> None:
        stop = self._stop
        assert stop is not None    # set by start() before any page is served
        try:
            while not ws.closed and not stop.is_set():
                await ws.send_str(self._state_text())
                try:
                    await asyncio.wait_for(stop.wait(), timeout=self._period_s())
                except asyncio.TimeoutError:
                    pass
        except (ConnectionError, RuntimeError):  # the page went away mid-send
            pass


class BridgeDisplayNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._lock = threading.Lock()
        self._view: Optional[BridgeView] = None
        self._server: Optional[WebServer] = None
        self.params = ValidatedParameters(self, PARAMETERS, self._apply)
        self.create_subscription(
            DiagnosticStatus, 'advisory', self._on_advisory, ADVISORY_QOS,
            event_callbacks=SubscriptionEventCallbacks(liveliness=self._on_liveliness, matched=self._on_matched,
                                                       incompatible_qos=self._on_incompatible_qos))
        self.create_subscription(DiagnosticStatus, 'launch_window', self._on_window, WINDOW_QOS)
        self.create_subscription(String, 'launch/phase', self._on_phase, qos.EVENTS)
        self.create_subscription(AccelStamped, 'craft/accel', self._on_accel, ACCEL_QOS)
        self._server = WebServer(self.params['host'], self.params['port'], self._snapshot,
                                 lambda: 1.0 / self.params['update_rate_hz'])
        port = self._server.start()
        self.url = f'http://{self.params["host"]}:{port}/'
        self.get_logger().info(f'bridge display serving {self.url}')
        print(f'bridge_display: serving {self.url}', flush=True)

    def _apply(self, values: Dict[str, Any], changed: set) -> None:
        if self._server is not None and changed & {'host', 'port'}:
            raise ValueError('host and port are fixed once the page is served (restart the node)')
        if self._view is None or changed & {'design', 'limits_file', 'heartbeat_timeout_s', 'history_s'}:
            path = Path(values['limits_file'])
            policy = load_limit_policy(path if path.is_absolute() else config_dir() / path)
            view = BridgeView(policy, design=values['design'], heartbeat_timeout_s=values['heartbeat_timeout_s'],
                              history_s=values['history_s'], steady=time.monotonic)
            with self._lock:
                if self._view is not None:  # keep what was received
                    view._advisory, view._advisor_alive = self._view._advisory, self._view._advisor_alive
                    view._advisor_writers = self._view._advisor_writers
                    view._phase, view._phase_steady_s = self._view._phase, self._view._phase_steady_s
                    view._window, view._accel = self._view._window, self._view._accel
                self._view = view

    def _current_view(self) -> BridgeView:
        """The view (made by the first parameter callback, before any subscription)."""
        assert self._view is not None
        return self._view

    # callbacks -----------------------------------------------------------------------
    def _on_advisory(self, msg: DiagnosticStatus) -> None:
        level, reason, values = conversions.status_to_advisory_fields(msg)
        with self._lock:
            self._current_view().on_advisory(level, reason, values)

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

    def _on_window(self, msg: DiagnosticStatus) -> None:
        level, message, values = conversions.status_to_advisory_fields(msg)
        with self._lock:
            self._current_view().on_launch_window(level, message, values)

    def _on_phase(self, msg: String) -> None:
        with self._lock:
            self._current_view().on_phase(msg.data)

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
