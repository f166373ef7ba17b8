"""The bridge page's server is safe by default (display/web_server.py, real sockets on 127.0.0.1,
no ROS): bound to loopback unless configured, read-only (GET only, 405 for every other method,
no request body read), bounded (connections, page feeds, header sizes, idle connections), and
a page elsewhere can neither read it through a rebound DNS name (Host) nor open its feed
(Origin). Text from messages is escaped in the JSON and set as text by the page's script; the
browser test (test_bridge_page_escaping.py) shows it in Chromium.
"""
from __future__ import annotations

import asyncio
import json
import re
import socket
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any, Dict, Iterator, List

import aiohttp
import pytest

from rescue_craft_sim.display.web_server import SECURITY_HEADERS, WEB_DIR, ServerLimits, WebServer, is_loopback

SCRIPT_REASON = 'GO: <script>window.pwned = 1</script><img src=x onerror="window.pwned = 2">'


class Snapshots:
    """The state the server shows, and how often it was read (the server only ever reads it)."""

    def __init__(self) -> None:
        self.reads = 0
        self.state: Dict[str, Any] = {'level': 'STALE', 'reason': SCRIPT_REASON}

    def __call__(self) -> Dict[str, Any]:
        self.reads += 1
        return dict(self.state)


def serve(idle_timeout_s: float) -> Iterator[tuple]:
    snapshots = Snapshots()
    server = WebServer('127.0.0.1', 0, snapshots, lambda: 0.1,
                       limits=ServerLimits(max_connections=6, max_clients=2, max_request_bytes=2048,
                                           idle_timeout_s=idle_timeout_s))
    port = server.start()
    try:
        yield server, port, snapshots
    finally:
        server.stop()


@pytest.fixture
def served() -> Iterator[tuple]:
    """6 connections, 2 feeds, 2048 bytes, idle connections closed after 1 s."""
    yield from serve(1.0)


@pytest.fixture
def served_patient() -> Iterator[tuple]:
    """The same bounds, idle connections kept 60 s: a test that holds connections or feeds
    open on a loaded machine does not see them closed (and their places freed) under it."""
    yield from serve(60.0)


def request(port: int, path: str = '/api/state', method: str = 'GET', data: bytes = None,
            headers: Dict[str, str] = None) -> tuple:
    """(status, headers, body) of one request (an HTTP error is a status too)."""
    req = urllib.request.Request(f'http://127.0.0.1:{port}{path}', method=method, data=data, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=10) as response:
            return response.status, dict(response.headers), response.read()
    except urllib.error.HTTPError as error:
        return error.code, dict(error.headers), error.read()


def raw_exchange(port: int, payload: bytes, timeout_s: float = 10.0) -> bytes:
    with socket.create_connection(('127.0.0.1', port), timeout=timeout_s) as sock:
        sock.sendall(payload)
        chunks = []
        try:
            while True:
                chunk = sock.recv(65536)
                if not chunk:
                    break
                chunks.append(chunk)
        except (socket.timeout, ConnectionResetError):   # a refusal may reset after its answer
            pass
        return b''.join(chunks)


def test_the_page_binds_to_loopback_unless_configured(served, repo_root):
    from rescue_craft_sim.ros.nodes.bridge_display import PARAMETERS
    from rescue_craft_sim.settings.config_io import load_yaml
    server, port, _ = served
    specs = {spec.name: spec for spec in PARAMETERS}
    assert specs['host'].default == '127.0.0.1' and specs['host'].read_only and specs['port'].read_only
    shipped = load_yaml(repo_root / 'config' / 'nodes' / 'bridge_display.yaml')['/**']['ros__parameters']
    assert shipped['host'] == '127.0.0.1'
    assert server.address == ('127.0.0.1', port)
    assert is_loopback('127.0.0.1') and is_loopback('::1') and is_loopback('localhost')
    assert not is_loopback('0.0.0.0') and not is_loopback('192.0.2.1') and not is_loopback('evil.example')
    for name in ('max_connections', 'max_clients', 'max_request_bytes', 'idle_timeout_s'):
        assert specs[name].read_only and shipped[name] == specs[name].default, name


def test_only_get_is_served_and_nothing_else_is_read(served):
    _, port, snapshots = served
    status, headers, body = request(port)
    assert status == 200 and json.loads(body)['level'] == 'STALE'
    for name, value in SECURITY_HEADERS.items():
        assert headers.get(name) == value, name
    for path in ('/', '/api/state', '/ws', '/static/bridge.js', '/nope', '/api/parameters'):
        for method in ('POST', 'PUT', 'PATCH', 'DELETE', 'OPTIONS', 'TRACE', 'CONNECT'):
            status, headers, _ = request(port, path, method, data=b'{"heartbeat_timeout_s": 0}')
            assert status == 405 and headers.get('Allow') == 'GET, HEAD', (method, path, status)
    reads = snapshots.reads
    status, _, _ = request(port, '/api/state', 'GET', data=b'n_runs=1', headers={'Content-Type': 'text/plain'})
    assert status == 413
    assert snapshots.reads == reads   # a refused request never reached the state
    assert request(port, '/nope')[0] == 404 and request(port, '/static/../../setup.py')[0] in (403, 404)
    assert request(port, '/static/bridge.js')[0] == 200


def test_the_json_escapes_markup_and_the_page_sets_text_only(served):
    _, port, _ = served
    _, headers, body = request(port)
    assert b'<' not in body and b'>' not in body and json.loads(body)['reason'] == SCRIPT_REASON
    assert headers['Content-Type'].startswith('application/json')
    script = (WEB_DIR / 'bridge.js').read_text(encoding='utf-8')
    for sink in ('innerHTML', 'outerHTML', 'insertAdjacentHTML', 'document.write', 'eval(', 'new Function',
                 'setAttribute(\'on', 'srcdoc'):
        assert sink not in script, f'bridge.js uses {sink}: text from messages could become markup'
    assert 'textContent' in script
    page = (WEB_DIR / 'index.html').read_text(encoding='utf-8')
    assert not re.search(r'<script(?![^>]*\bsrc=)', page), 'an inline script (the CSP would block it)'
    assert not re.search(r'\son[a-z]+=|\sstyle=|<style', page), 'inline handlers or styles (blocked by the CSP)'


def test_a_foreign_host_header_is_refused_on_loopback(served):
    _, port, _ = served
    assert request(port, headers={'Host': f'localhost:{port}'})[0] == 200
    assert request(port, headers={'Host': f'[::1]:{port}'})[0] == 200
    status, _, body = request(port, headers={'Host': f'rebound.example:{port}'})
    assert status == 403 and b'this computer only' in body
    assert request(port, '/', headers={'Host': '192.0.2.7'})[0] == 403
    # brackets that do not pair are no loopback address (the fuzz suite found '[::1' let in)
    assert all(request(port, '/', headers={'Host': host})[0] == 403 for host in ('[::1', '[::1]x', '::1]'))


async def _feeds(port: int, count: int, origin: str = None) -> List[Any]:
    """Open ``count`` page feeds at once; each a received state, or the refusal's status."""
    results: List[Any] = []
    async with aiohttp.ClientSession() as session:
        sockets = []
        for _ in range(count):
            headers = {'Origin': origin} if origin else {}
            try:
                ws = await session.ws_connect(f'http://127.0.0.1:{port}/ws', headers=headers)
            except aiohttp.WSServerHandshakeError as error:
                results.append(error.status)
                continue
            sockets.append(ws)
            message = await ws.receive(timeout=10)
            results.append(json.loads(message.data))
        for ws in sockets:
            await ws.close()
    return results


def test_page_feeds_are_bounded_and_only_for_this_page(served_patient):
    server, port, _ = served_patient
    results = asyncio.run(_feeds(port, 3))
    assert [r['reason'] if isinstance(r, dict) else r for r in results] == [SCRIPT_REASON, SCRIPT_REASON, 503]
    assert server.refused['clients'] == 1
    assert isinstance(asyncio.run(_feeds(port, 1))[0], dict)   # a feed frees its place when it closes
    assert asyncio.run(_feeds(port, 1, origin='http://evil.example'))[0] == 403
    assert isinstance(asyncio.run(_feeds(port, 1, origin=f'http://127.0.0.1:{port}'))[0], dict)


async def _feeds_at_once(port: int, count: int) -> List[Any]:
    """Open ``count`` page feeds concurrently (the upgrades overlap); each the state received or
    the refusal's status."""
    async with aiohttp.ClientSession() as session:
        async def one() -> Any:
            try:
                ws = await session.ws_connect(f'http://127.0.0.1:{port}/ws')
            except aiohttp.WSServerHandshakeError as error:
                return error.status
            message = await ws.receive(timeout=10)
            await asyncio.sleep(0.3)   # hold the place while the others upgrade
            await ws.close()
            return json.loads(message.data)
        return list(await asyncio.gather(*(one() for _ in range(count))))


def test_feeds_upgrading_at_once_are_bounded_too(served_patient):
    server, port, _ = served_patient
    results = asyncio.run(_feeds_at_once(port, 5))
    assert sum(isinstance(r, dict) for r in results) == 2, results   # max_clients = 2
    assert sorted(r for r in results if not isinstance(r, dict)) == [503, 503, 503], results


async def _send_to_feed(port: int, text: str) -> Any:
    """Send ``text`` on a page feed; the first message that is not a state (the close)."""
    async with aiohttp.ClientSession() as session:
        ws = await session.ws_connect(f'http://127.0.0.1:{port}/ws')
        await ws.send_str(text)
        while True:
            message = await ws.receive(timeout=10)
            if message.type != aiohttp.WSMsgType.TEXT:
                return message.type, ws.close_code


def test_a_frame_from_the_page_over_the_limit_closes_its_feed(served):
    _, port, _ = served   # max_request_bytes = 2048
    kind, code = asyncio.run(_send_to_feed(port, 'x' * 4096))
    assert kind in (aiohttp.WSMsgType.CLOSE, aiohttp.WSMsgType.CLOSED, aiohttp.WSMsgType.CLOSING), kind
    assert code == 1009, code   # "message too big"


def test_connections_are_bounded(served_patient):
    server, port, _ = served_patient
    idle = [socket.create_connection(('127.0.0.1', port), timeout=10) for _ in range(6)]
    try:
        time.sleep(0.2)   # let the server register them
        with socket.create_connection(('127.0.0.1', port), timeout=10) as extra:   # answered at once, unread
            refused = extra.recv(1024)
        assert refused.startswith(b'HTTP/1.1 503'), refused[:80]
        assert server.refused['connections'] == 1
    finally:
        for sock in idle:
            sock.close()
    deadline = time.monotonic() + 20
    while request(port)[0] != 200:   # new ones are served again once the server has seen the closes
        assert time.monotonic() < deadline, 'no place freed after the idle connections closed'
        time.sleep(0.1)


def test_idle_connections_are_closed(served):
    server, port, _ = served
    idle = [socket.create_connection(('127.0.0.1', port), timeout=10) for _ in range(6)]
    try:
        for sock in idle:   # idle_timeout_s = 1 s: each idle connection is closed by the server
            sock.settimeout(20)
            assert sock.recv(1024) == b''
    finally:
        for sock in idle:
            sock.close()
    assert request(port)[0] == 200   # and new ones are served again


def test_a_trickled_request_is_closed_after_the_idle_timeout(served):
    """Headers sent a line at a time, never finished, do not hold a connection beyond
    ``idle_timeout_s`` (1 s here): the timer is not reset by data until a request is complete."""
    _, port, _ = served
    with socket.create_connection(('127.0.0.1', port), timeout=10) as sock:
        sock.sendall(b'GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n')
        sock.settimeout(0.25)
        closed = False
        for k in range(40):   # 10 s of one header line every 0.25 s
            try:
                if sock.recv(1024) == b'':
                    closed = True
                    break
            except socket.timeout:
                sock.sendall(b'X-%d: 1\r\n' % k)
            except ConnectionResetError:
                closed = True
                break
        assert closed and k < 39, 'the trickled request held its connection'


def test_a_refused_body_is_not_waited_for(served):
    """A request announcing a body it never sends is answered 413 and its connection closed at
    once: aiohttp would otherwise linger up to 10 s reading the body, holding a place of
    ``max_connections`` (6 here) each time."""
    server, port, _ = served
    for _ in range(8):
        with socket.create_connection(('127.0.0.1', port), timeout=5) as sock:
            sock.sendall(b'GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 1000000\r\n\r\n')
            answer = b''
            while True:
                chunk = sock.recv(65536)   # socket.timeout (5 s) here: the server held the connection
                if not chunk:
                    break
                answer += chunk
            assert answer.startswith(b'HTTP/1.1 413'), answer[:80]
    assert request(port)[0] == 200 and server.refused['connections'] == 0 and server.refused['bodies'] == 8


def test_oversized_request_lines_and_headers_are_refused(served, capfd):
    """Refused with a 4xx, counted as malformed, and not logged: a client cannot fill the
    node's log with aiohttp's tracebacks."""
    server, port, _ = served
    long_path = raw_exchange(port, b'GET /api/state?' + b'a' * 4096 + b' HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n')
    long_header = raw_exchange(port, b'GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: ' + b'b' * 4096
                               + b'\r\n\r\n')
    many = raw_exchange(port, b'GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n'
                        + b''.join(b'X-%d: 1\r\n' % k for k in range(64)) + b'\r\n')
    not_http = raw_exchange(port, b'\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03' + b'\x00' * 64)   # a TLS hello
    for answer in (long_path, long_header, many, not_http):
        assert re.match(rb'HTTP/1\.[01] (400|413|414|431)', answer), answer[:80]
    assert request(port)[0] == 200
    assert server.refused['malformed'] == 4, server.refused
    logged = capfd.readouterr().err
    assert 'Traceback' not in logged and 'Error handling request' not in logged, logged[-2000:]


def test_the_limits_are_checked():
    from rescue_craft_sim.ros.nodes.bridge_display import PARAMETERS
    from rescue_craft_sim.display.web_server import LIMIT_RANGES
    specs = {spec.name: spec for spec in PARAMETERS}
    for name, (low, high) in LIMIT_RANGES.items():   # the node's parameters take the server's ranges
        spec = specs[name]
        assert (spec.minimum, spec.maximum) == (low, high) and spec.problem(spec.default) is None, name
        assert spec.problem(low) is None and spec.problem(high) is None, name
        assert spec.problem(type(spec.default)(high) * 2) is not None and spec.problem(True) is not None, name
    assert specs['max_clients'].problem(0) and specs['max_request_bytes'].problem(8192.0)
    assert specs['port'].problem(65536) and specs['port'].problem(-1) and specs['port'].problem(0) is None
    with pytest.raises(ValueError, match='max_clients = 20 must be at most max_connections = 10'):
        ServerLimits(max_connections=10, max_clients=20)
    with pytest.raises(ValueError, match='max_request_bytes'):
        ServerLimits(max_request_bytes=10)
    with pytest.raises(ValueError, match='idle_timeout_s'):
        ServerLimits(idle_timeout_s=float('inf'))


def test_the_server_holds_no_way_to_change_the_advisor():
    """The page's server module reaches no ROS, no parameter service, no writer: only the
    snapshot it is given (a change of the advisor's settings would need one of these)."""
    import ast
    source = (Path(__file__).resolve().parent.parent / 'rescue_craft_sim' / 'display' / 'web_server.py').read_text()
    imported = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            imported.update(alias.name.split('.')[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            imported.add((node.module or '').split('.')[0])
    assert imported <= {'__future__', 'asyncio', 'ipaddress', 'json', 'logging', 'math', 'threading', 'time',
                        'dataclasses', 'pathlib', 'typing', 'aiohttp'}, imported
    for word in ('set_parameters', 'SetParameters', 'create_client', 'create_publisher', 'subprocess'):
        assert word not in source, word
