"""The bridge page's web server (aiohttp on its own thread and event loop; no rclpy): read-only
and bounded by default.

What it serves: ``/`` the page, ``/static/…`` its CSS and script, ``/api/state`` the view's
JSON once, ``/ws`` a WebSocket pushing that JSON every update period. What keeps it safe
(docs/security.md):

- **loopback by default**: the node's ``host`` is 127.0.0.1 unless configured; when it is a
  loopback address, a request whose ``Host`` header names another host is refused (403), so a
  web page elsewhere cannot read the state through a DNS name rebound to 127.0.0.1;
- **read-only**: only GET (and HEAD) of the paths above; every other method on any path is
  405; a request announcing a body is 413 and closed, the body never read. The server holds
  no handle on the advisor or any node's parameters: the page can show the advice, never
  change it;
- **bounded**: at most ``max_connections`` open TCP connections (more are answered 503 and
  closed at once), at most ``max_clients`` WebSocket feeds (503 before the upgrade), request
  line and headers at most ``max_request_bytes`` each and 32 headers, WebSocket frames from
  the page at most ``max_request_bytes`` (the page sends none), idle connections closed after
  ``idle_timeout_s`` (also one whose request headers are still trickling in), a WebSocket
  that answers no ping within ``idle_timeout_s`` closed; a request aiohttp cannot parse is
  answered 400, counted (``refused['malformed']``) and not logged;
- a WebSocket whose ``Origin`` is another site is refused (403): a page elsewhere cannot
  subscribe to the feed from the officer's browser;
- the page's text is set with ``textContent`` only (web/bridge.js), and every response
  carries a Content-Security-Policy allowing this server's own script and nothing inline,
  so text from a message (a reason holding ``<script>``) is shown as text, never run.
"""
from __future__ import annotations

import asyncio
import ipaddress
import json
import logging
import math
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, Optional, Set, Tuple

from aiohttp import WSMsgType, web
from aiohttp.http_exceptions import HttpProcessingError

WEB_DIR = Path(__file__).resolve().parent / 'web'   # the page's files

SECURITY_HEADERS = {
    'Content-Security-Policy': "default-src 'none'; script-src 'self'; style-src 'self'; connect-src 'self'; "
                               "img-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'",
    'X-Content-Type-Options': 'nosniff',
    'X-Frame-Options': 'DENY',
    'Referrer-Policy': 'no-referrer',
    'Cache-Control': 'no-store',
}
READ_METHODS = ('GET', 'HEAD')
MAX_HEADERS = 32   # headers of one request at most (headless Chromium sends 14 for a page: bench_web_server.py)
LIMIT_RANGES: Dict[str, Tuple[float, float]] = {   # what ServerLimits and the node's parameters accept
    'max_connections': (1, 10_000),
    'max_clients': (1, 1_000),
    'max_request_bytes': (1024, 1_048_576),   # 1 KiB at least: a page request of headless Chromium is 635 bytes
    'idle_timeout_s': (1.0, 600.0),
}


class ServerStartError(RuntimeError):
    """The page cannot be served (address in use, bad address, no start in time)."""


@dataclass(frozen=True)
class ServerLimits:
    """Bounds of the page's server (defaults: a bridge has a few screens, not hundreds)."""

    max_connections: int = 64        # open TCP connections (a browser opens up to 6 per page)
    max_clients: int = 16            # WebSocket feeds at once
    max_request_bytes: int = 8192    # request line, each header, a WebSocket frame from the page
    idle_timeout_s: float = 15.0     # an idle keep-alive connection, an unanswered WebSocket ping

    def __post_init__(self) -> None:
        for name in ('max_connections', 'max_clients', 'max_request_bytes'):
            value = getattr(self, name)
            low, high = LIMIT_RANGES[name]
            if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
                raise ValueError(f'{name} = {value!r} must be an integer in [{low:g}, {high:g}]')
        if self.max_clients > self.max_connections:
            raise ValueError(f'max_clients = {self.max_clients} must be at most max_connections = '
                             f'{self.max_connections}')
        low, high = LIMIT_RANGES['idle_timeout_s']
        if not (isinstance(self.idle_timeout_s, (int, float)) and not isinstance(self.idle_timeout_s, bool)
                and math.isfinite(self.idle_timeout_s) and low <= self.idle_timeout_s <= high):
            raise ValueError(f'idle_timeout_s = {self.idle_timeout_s!r} must be in [{low:g}, {high:g}] s')


def is_loopback(host: str) -> bool:
    """True for 127.0.0.0/8, ::1 and ``localhost`` (what the default binds)."""
    host = host.strip()
    if host.lower() == 'localhost':
        return True
    if host.startswith('[') and host.endswith(']'):   # an IPv6 literal in brackets, whole
        host = host[1:-1]
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:   # a name, or brackets that do not pair ('[::1'): not this computer
        return False


def _host_name(header: str) -> str:
    """The host part of a ``Host`` header (``127.0.0.1:8080``, ``[::1]:8080``, ``localhost``)."""
    header = header.strip()
    if header.startswith('['):   # [v6]:port or [v6]; anything else after the bracket is malformed
        end = header.find(']')
        rest = header[end + 1:] if end > 0 else None
        if rest is None or (rest and not (rest.startswith(':') and rest[1:].isdigit())):
            return ''
        return header[1:end]
    return header.rsplit(':', 1)[0] if header.count(':') == 1 else header


def json_safe(value: Any) -> Any:
    """NaN and infinities become null (JSON has neither; the page shows them as unknown)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def state_json(state: Dict[str, Any]) -> str:
    """The page's JSON: ``<``, ``>`` and ``&`` as ``\\u`` escapes (the same JSON value), so that no
    text from a message reads as markup even if a browser took the JSON for HTML."""
    text = json.dumps(json_safe(state), allow_nan=False, separators=(',', ':'))
    return text.replace('<', '\\u003c').replace('>', '\\u003e').replace('&', '\\u0026')


class _Refused(asyncio.Protocol):
    """A connection over ``max_connections``: one 503 and closed, nothing read."""

    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        assert isinstance(transport, asyncio.Transport)
        transport.write(b'HTTP/1.1 503 Service Unavailable\r\nContent-Length: 0\r\nConnection: close\r\n\r\n')
        transport.close()


class _MalformedRequests(logging.Filter):
    """Drops aiohttp's record of a request it could not parse (an oversized line, too many
    headers, not HTTP at all), counting it as ``malformed``: a client must not be able to fill
    the node's log with tracebacks. Any other record (an error in a handler) passes."""

    def __init__(self, refused: Dict[str, int]) -> None:
        super().__init__()
        self._refused = refused

    def filter(self, record: logging.LogRecord) -> bool:
        error = record.exc_info[1] if record.exc_info else None
        if isinstance(error, HttpProcessingError):
            self._refused['malformed'] += 1
            return False
        return True


class WebServer:
    """aiohttp on its own thread and event loop; ``snapshot()`` gives the JSON-able state
    (called under the caller's lock); ``period_s()`` the WebSocket update period."""

    def __init__(self, host: str, port: int, snapshot: Callable[[], Dict[str, Any]],
                 period_s: Callable[[], float], web_dir: Path = WEB_DIR,
                 limits: Optional[ServerLimits] = None) -> None:
        self.host, self.port = host, int(port)
        self.address: tuple = ()          # (address, port) the listening socket is bound to
        self.limits = limits or ServerLimits()
        self._snapshot, self._period_s, self._web_dir = snapshot, period_s, web_dir
        self._loop: Optional[asyncio.AbstractEventLoop] = None
        self._stop: Optional[asyncio.Event] = None
        self._clients: Set[web.WebSocketResponse] = set()
        self._thread: Optional[threading.Thread] = None
        self._started = threading.Event()
        self._error: Optional[BaseException] = None
        self._pending_connections = 0     # accepted, not yet in aiohttp's list (the loop's thread only)
        self._state_cache: tuple = (-math.inf, '')   # (monotonic s, text): one JSON per period for all feeds
        self.refused: Dict[str, int] = {'connections': 0, 'clients': 0, 'methods': 0, 'bodies': 0, 'hosts': 0,
                                        'origins': 0, 'malformed': 0}   # requests refused, by cause
        # aiohttp's request log: a Logger of this server's own, outside logging's tree (no
        # handler of the process sees it; what passes the filter goes to stderr as warnings do)
        self._request_log = logging.Logger('bridge_display.web_server')
        self._request_log.addFilter(_MalformedRequests(self.refused))

    # lifecycle -----------------------------------------------------------------------
    def start(self, timeout_s: float = 20.0) -> int:
        """Bind and serve; the bound port. ServerStartError if the address cannot be used."""
        self._thread = threading.Thread(target=self._run, name='bridge_display_web', daemon=True)
        self._thread.start()
        if not self._started.wait(timeout_s):
            raise ServerStartError(f'web server did not start within {timeout_s:g} s')
        if self._error is not None:
            raise ServerStartError(f'cannot serve on {self.host}:{self.port}: {self._error}')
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

    def _application(self) -> web.Application:
        app = web.Application(middlewares=[self._guard], client_max_size=self.limits.max_request_bytes)
        app.router.add_get('/', self._index)
        app.router.add_get('/api/state', self._state)
        app.router.add_get('/ws', self._websocket)
        app.router.add_static('/static/', self._web_dir, show_index=False, follow_symlinks=False)
        app.on_shutdown.append(self._close_clients)
        return app

    async def _serve(self) -> None:
        self._stop = asyncio.Event()
        limit = self.limits.max_request_bytes
        runner = web.AppRunner(self._application(), handle_signals=False, access_log=None, shutdown_timeout=2.0,
                               keepalive_timeout=self.limits.idle_timeout_s, max_line_size=limit,
                               max_field_size=limit, max_headers=MAX_HEADERS, logger=self._request_log,
                               lingering_time=0)   # a refused body is not read: the connection is closed
        await runner.setup()
        server = runner.server
        assert server is not None
        try:
            listener = await asyncio.get_running_loop().create_server(
                lambda: self._connection(server), self.host, self.port, reuse_address=True)
        except OSError as error:
            await runner.cleanup()
            self._error = error
            self._started.set()
            return
        if listener.sockets:
            self.address = tuple(listener.sockets[0].getsockname()[:2])
            self.port = int(self.address[1])
        self._started.set()
        await self._stop.wait()
        listener.close()
        await runner.cleanup()

    def _connection(self, server: Any) -> asyncio.BaseProtocol:
        """A new TCP connection's protocol: aiohttp's, or a refusal over ``max_connections``.

        aiohttp lists a connection only in its ``connection_made``, which asyncio schedules
        (call_soon) when it makes the transport, right after this factory returns; the
        connections accepted in one batch are therefore counted as pending from here until
        the callback scheduled here, which runs just before that ``connection_made``
        (aiohttp's handler has ``__slots__``: its ``connection_made`` cannot be wrapped)."""
        if len(server.connections) + self._pending_connections >= self.limits.max_connections:
            self.refused['connections'] += 1
            return _Refused()
        self._pending_connections += 1
        asyncio.get_running_loop().call_soon(self._connection_registered)
        return server()

    def _connection_registered(self) -> None:
        self._pending_connections -= 1

    async def _close_clients(self, _app: web.Application) -> None:
        for ws in list(self._clients):
            await ws.close(code=1001, message=b'bridge display stopping')

    # the guard: methods, hosts, origins, headers -----------------------------------
    @web.middleware
    async def _guard(self, request: web.Request, handler: Callable[..., Any]) -> web.StreamResponse:
        problem = self._refusal(request)
        if problem is not None:
            status, reason, counter = problem
            self.refused[counter] += 1
            response: web.StreamResponse = web.Response(status=status, text=reason + '\n',
                                                        headers={'Allow': ', '.join(READ_METHODS)}
                                                        if status == 405 else None)
        else:
            try:
                response = await handler(request)
            except web.HTTPException as error:   # 404 and the like: with the same headers
                response = web.Response(status=error.status, text=f'{error.reason}\n')
        if not response.prepared:   # a WebSocket is prepared (upgraded) already
            response.headers.update(SECURITY_HEADERS)
        return response

    def _refusal(self, request: web.Request) -> Optional[tuple]:
        """(status, reason, counter) when ``request`` is refused before any handler, else None."""
        if request.method not in READ_METHODS:
            return 405, 'read-only: only GET is served', 'methods'
        if request.content_length or request.headers.get('Transfer-Encoding'):
            return 413, 'a request body is not accepted', 'bodies'
        if is_loopback(self.host) and not is_loopback(_host_name(request.headers.get('Host', ''))):
            return 403, 'served to this computer only (Host must be a loopback address)', 'hosts'
        origin = request.headers.get('Origin')
        if origin is not None and request.path == '/ws':
            scheme_host = origin.split('://', 1)[-1].rstrip('/')
            if scheme_host != request.headers.get('Host', ''):
                return 403, 'the feed is served to this page only (Origin differs from Host)', 'origins'
        return None

    # handlers ------------------------------------------------------------------------
    def _state_text(self) -> str:
        """The view as JSON, made at most once per update period (every feed sends the same)."""
        now = time.monotonic()
        made_at, text = self._state_cache
        if now - made_at >= 0.5 * self._period_s() or not text:
            text = state_json(self._snapshot())
            self._state_cache = (now, text)
        return text

    async def _index(self, _request: web.Request) -> web.StreamResponse:
        return web.FileResponse(self._web_dir / 'index.html')

    async def _state(self, _request: web.Request) -> web.Response:
        return web.Response(text=self._state_text(), content_type='application/json')

    async def _websocket(self, request: web.Request) -> web.StreamResponse:
        if len(self._clients) >= self.limits.max_clients:
            self.refused['clients'] += 1
            return web.Response(status=503, text=f'at most {self.limits.max_clients} page feeds at once\n',
                                headers={'Retry-After': '5'})
        ws = web.WebSocketResponse(heartbeat=min(10.0, self.limits.idle_timeout_s),
                                   max_msg_size=self.limits.max_request_bytes)
        self._clients.add(ws)   # before the upgrade's await: feeds upgrading at once count too
        try:
            await ws.prepare(request)
        except BaseException:
            self._clients.discard(ws)
            raise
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
