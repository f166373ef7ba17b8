"""Fuzzing the bridge page's server with requests over a real socket on 127.0.0.1
(display/web_server.py, hypothesis; no ROS): any method, path, headers and body a client
may send. Every request gets an HTTP answer, never a 5xx and never a traceback in the log;
a read (GET/HEAD) is the only thing that can get 200, and only with a loopback ``Host``
and no body; every answer the guard made carries the security headers; the server goes on
serving.

The inverted case runs the same property on a server whose guard refuses nothing: a
foreign ``Host`` then reads the state, which the property must catch.
"""
from __future__ import annotations

import re
from typing import Any, Iterator, Optional

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from fuzz_support import CaseCounter, fuzz_settings, property_fails, run_property
from test_bridge_web_server import raw_exchange
from rescue_craft_sim.display.web_server import SECURITY_HEADERS, ServerLimits, WebServer

LIMITS = ServerLimits(max_connections=8, max_clients=2, max_request_bytes=2048, idle_timeout_s=1.0)
ANSWERED = {200, 400, 403, 404, 405, 413, 414, 431}
METHODS = st.sampled_from(['GET', 'HEAD', 'POST', 'PUT', 'PATCH', 'DELETE', 'OPTIONS', 'TRACE', 'CONNECT',
                           'get', 'PROPFIND', 'G\x00T', 'GET /', ''])
PATHS = st.one_of(st.sampled_from(['/', '/api/state', '/ws', '/static/bridge.js', '/static/', '/static/../setup.py',
                                   '/static/%2e%2e/%2e%2e/setup.py', '//api/state', '/api/state?x=<script>', '*',
                                   'http://evil.example/', '']),
                  st.text(st.characters(min_codepoint=0x21, max_codepoint=0x7e), max_size=64).map(lambda t: '/' + t))
HOSTS = st.sampled_from([None, '127.0.0.1', '127.0.0.1:{port}', 'localhost:{port}', '[::1]:{port}', '127.9.9.9',
                         'rebound.example', 'rebound.example:{port}', '0.0.0.0', '', '[::1', ':::',
                         '127.0.0.1, evil.example'])
HEADER_NAMES = st.sampled_from(['Origin', 'Upgrade', 'Connection', 'Transfer-Encoding', 'Content-Length', 'Cookie',
                                'Accept', 'Sec-WebSocket-Key', 'Sec-WebSocket-Version', 'X-Forwarded-Host', 'Expect'])
HEADER_VALUES = st.one_of(st.sampled_from(['chunked', 'websocket', 'Upgrade', '0', '5', '-1', '99999999999999999999',
                                           'http://evil.example', 'null', '13', 'dGhlIHNhbXBsZSBub25jZQ==',
                                           '100-continue', 'keep-alive']),
                          st.text(st.characters(min_codepoint=0x20, max_codepoint=0x7e), max_size=40))


@st.composite
def requests(draw: Any) -> tuple:
    """(method, path, host template or None, [(name, value)], body bytes, HTTP version)."""
    headers = draw(st.lists(st.tuples(HEADER_NAMES, HEADER_VALUES), max_size=5))
    body = draw(st.one_of(st.just(b''), st.binary(max_size=64)))
    return (draw(METHODS), draw(PATHS), draw(HOSTS), headers, body, draw(st.sampled_from(['1.1', '1.0'])))


def encode(case: tuple, port: int) -> bytes:
    method, path, host, headers, body, version = case
    lines = [f'{method} {path} HTTP/{version}']
    if host is not None:
        lines.append(f'Host: {host.format(port=port)}')
    lines += [f'{name}: {value}' for name, value in headers]
    lines.append('Connection: close')
    return ('\r\n'.join(lines) + '\r\n\r\n').encode('latin-1') + body


def exchange(port: int, payload: bytes) -> bytes:
    """The whole answer to ``payload`` (the server closes: ``Connection: close``, or the idle
    timeout of 1 s for a request whose announced body never comes)."""
    return raw_exchange(port, payload)


def loopback_host(case: tuple, port: int) -> bool:
    host = case[2]
    return host is not None and host.format(port=port) in ('127.0.0.1', f'127.0.0.1:{port}', f'localhost:{port}',
                                                           f'[::1]:{port}', '127.9.9.9')


def check_answer(case: tuple, port: int, answer: bytes) -> None:
    method, path, _, headers, body, _ = case
    match = re.match(rb'HTTP/1\.[01] (\d{3}) ', answer)
    assert match, f'no HTTP answer: {answer[:120]!r}'
    status = int(match.group(1))
    assert status in ANSWERED, f'status {status}: {answer[:300]!r}'
    if status == 200:
        assert method in ('GET', 'HEAD'), f'{method!r} answered 200'
        assert loopback_host(case, port), f'Host {case[2]!r} answered 200'
        announced = any(name in ('Content-Length', 'Transfer-Encoding') and value.strip() not in ('', '0')
                        for name, value in headers)
        assert not announced, f'a request with a body answered 200: {headers}'
    head = answer.split(b'\r\n\r\n', 1)[0].decode('latin-1')
    if status in (200, 403, 404, 405, 413):   # answers the guard made (400s are aiohttp's parser's)
        for name, value in SECURITY_HEADERS.items():
            assert f'\r\n{name}: {value}' in head, f'{status} without {name}: {head}'


class OpenServer(WebServer):
    """The inverted target: a server whose guard refuses nothing."""

    def _refusal(self, request: Any) -> Optional[tuple]:
        return None


@pytest.fixture
def server_port() -> Iterator[int]:
    server = WebServer('127.0.0.1', 0, lambda: {'level': 'STALE', 'reason': '<script>x</script>'}, lambda: 0.1,
                       limits=LIMITS)
    port = server.start()
    try:
        yield port
    finally:
        server.stop()


def web_property(port: int, counter: CaseCounter, examples: int, shrink: bool = True):
    @fuzz_settings(examples, shrink)
    @given(requests())
    @example(('POST', '/api/state', '127.0.0.1', [('Content-Length', '2')], b'{}', '1.1'))
    @example(('GET', '/api/state', 'rebound.example', [], b'', '1.1'))
    @example(('GET', '/api/state', '127.0.0.1', [('Transfer-Encoding', 'chunked')], b'0\r\n\r\n', '1.1'))
    @example(('GET', '/ws', '127.0.0.1', [('Upgrade', 'websocket'), ('Connection', 'Upgrade'),
                                          ('Origin', 'http://evil.example')], b'', '1.1'))
    @example(('GET', '/static/%2e%2e/%2e%2e/setup.py', '127.0.0.1', [], b'', '1.1'))
    @counter
    def test(case) -> None:
        check_answer(case, port, exchange(port, encode(case, port)))
    return test


def test_fuzz_requests_to_the_page_server(server_port, request, capfd):
    counter = CaseCounter()
    run_property('page server requests', web_property(server_port, counter, 150), counter, request)
    assert exchange(server_port, b'GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n') \
        .startswith(b'HTTP/1.1 200'), 'the server stopped serving'
    logged = capfd.readouterr().err
    assert 'Traceback' not in logged and 'Error handling request' not in logged, logged[-2000:]


def test_fuzz_requests_inverted_a_guard_that_refuses_nothing_is_caught():
    server = OpenServer('127.0.0.1', 0, lambda: {'level': 'GO'}, lambda: 0.1, limits=LIMITS)
    port = server.start()
    try:
        failure = property_fails(web_property(port, CaseCounter(), 30, shrink=False))
    finally:
        server.stop()
    assert 'answered 200' in repr(failure), failure
