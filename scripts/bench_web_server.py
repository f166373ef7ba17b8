#!/usr/bin/env python3
"""Measurement: what the bridge page's server (display/web_server.py) answers to hostile or
excessive clients at its default limits (ServerLimits), over real sockets on 127.0.0.1 (no
ROS): the status of each refusal, how long an idle or trickled connection is held, the
connection and feed bounds, and how fast ``/api/state`` is served. Figures only, nothing
asserted (test/test_bridge_web_server.py asserts the behaviour); docs/security.md quotes them:

    nice -n 10 .venv/bin/python scripts/bench_web_server.py [--requests 2000] [--browser]

``--browser`` also prints how many headers and bytes headless Chromium's requests for a page
carry (Debian's chromium and chromium-driver, as the browser tests use them): what
``MAX_HEADERS`` and the lower bound of ``max_request_bytes`` leave room for.

The state served is a bridge view's snapshot-sized dict (a reason holding ``<script>``).
"""
from __future__ import annotations

import argparse
import asyncio
import http.client
import json
import socket
import statistics
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import aiohttp  # noqa: E402

from rescue_craft_sim.display.web_server import ServerLimits, WebServer  # noqa: E402

STATE: Dict[str, Any] = {'level': 'CAUTION', 'reason': 'CAUTION: <script>alert(1)</script>',
                         'accel': {'t_s': [0.1 * k for k in range(600)], 'a_y_g': [0.01] * 600,
                                   'a_z_g': [1.0] * 600}}


def status_of(port: int, payload: bytes) -> str:
    """The status line the server answers ``payload`` with ('' if it closed without one)."""
    with socket.create_connection(('127.0.0.1', port), timeout=30) as sock:
        sock.sendall(payload)
        data = b''
        try:
            while b'\r\n' not in data:
                chunk = sock.recv(4096)
                if not chunk:
                    break
                data += chunk
        except (socket.timeout, ConnectionResetError):
            pass
    return data.split(b'\r\n', 1)[0].decode('latin-1')


def held_s(port: int, payload: bytes, trickle: Optional[bytes] = None, limit_s: float = 120.0) -> float:
    """Seconds from sending ``payload`` until the server closes the connection; ``trickle``
    is sent every 0.5 s meanwhile (a client that never finishes its headers)."""
    with socket.create_connection(('127.0.0.1', port), timeout=30) as sock:
        start = time.monotonic()
        if payload:
            sock.sendall(payload)
        sock.settimeout(0.5)
        while time.monotonic() - start < limit_s:
            try:
                if sock.recv(65536) == b'':
                    break
            except socket.timeout:
                if trickle:
                    sock.sendall(trickle)
            except ConnectionResetError:
                break
        return time.monotonic() - start


def connections_answered(port: int, count: int) -> Dict[str, int]:
    """Open ``count`` connections at once, send nothing: how many were held open (served) and
    how many answered 503 and closed at once."""
    time.sleep(2.0)   # the earlier probes' connections are closed by then
    opened = [socket.create_connection(('127.0.0.1', port), timeout=30) for _ in range(count)]
    time.sleep(1.0)
    answers = {'held open': 0, '503': 0, 'other': 0}
    try:
        for sock in opened:
            sock.setblocking(False)
            try:
                data = sock.recv(1024)
            except BlockingIOError:
                answers['held open'] += 1
                continue
            answers['503' if data.startswith(b'HTTP/1.1 503') else 'other'] += 1
    finally:
        for sock in opened:
            sock.close()
    return answers


async def feeds(port: int, count: int, origin: Optional[str] = None) -> List[Any]:
    """Open ``count`` page feeds one after another: 'open' or the refusal's status, each."""
    await asyncio.sleep(2.0)   # the earlier probes' connections are closed by then
    results: List[Any] = []
    async with aiohttp.ClientSession() as session:
        opened = []
        for _ in range(count):
            try:
                ws = await session.ws_connect(f'http://127.0.0.1:{port}/ws',
                                              headers={'Origin': origin} if origin else {})
            except aiohttp.WSServerHandshakeError as error:
                results.append(error.status)
                continue
            opened.append(ws)
            await ws.receive(timeout=10)
            results.append('open')
        for ws in opened:
            await ws.close()
    return results


def request_rate(port: int, requests: int) -> tuple:
    """(requests per s, median ms, p99 ms) of sequential GET /api/state on one keep-alive connection."""
    connection = http.client.HTTPConnection('127.0.0.1', port, timeout=30)
    times = []
    start = time.perf_counter()
    for _ in range(requests):
        t0 = time.perf_counter()
        connection.request('GET', '/api/state')
        response = connection.getresponse()
        response.read()
        times.append(time.perf_counter() - t0)
    total = time.perf_counter() - start
    connection.close()
    times.sort()
    return requests / total, 1e3 * statistics.median(times), 1e3 * times[int(0.99 * (len(times) - 1))]


def browser_requests() -> List[tuple]:
    """(request line, header count, bytes) of each request headless Chromium sends to load a
    page from a bare socket server on 127.0.0.1."""
    import os
    import threading
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    os.environ['SE_OFFLINE'] = 'true'   # never let Selenium Manager fetch a driver
    listener = socket.create_server(('127.0.0.1', 0))
    seen: List[tuple] = []

    def serve() -> None:
        while True:
            try:
                conn, _ = listener.accept()
            except OSError:   # closed
                return
            with conn:
                conn.settimeout(3)
                data = b''
                try:
                    while b'\r\n\r\n' not in data:
                        chunk = conn.recv(65536)
                        if not chunk:
                            break
                        data += chunk
                except socket.timeout:
                    pass
                if data:
                    head = data.split(b'\r\n\r\n')[0].split(b'\r\n')
                    seen.append((head[0].decode('latin-1'), len(head) - 1, len(data)))
                body = b'<html><body>page</body></html>'
                conn.sendall(b'HTTP/1.1 200 OK\r\nContent-Type: text/html\r\nContent-Length: %d\r\n'
                             b'Connection: close\r\n\r\n' % len(body) + body)
    threading.Thread(target=serve, daemon=True).start()
    options = Options()
    options.binary_location = '/usr/bin/chromium'
    for arg in ('--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run',
                '--disable-extensions', '--disable-background-networking', '--disable-component-update',
                '--disable-sync'):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(executable_path='/usr/bin/chromedriver'), options=options)
    try:
        driver.get(f'http://127.0.0.1:{listener.getsockname()[1]}/')
        time.sleep(1.0)   # the favicon request follows the page
    finally:
        driver.quit()
        listener.close()
    return seen


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--requests', type=int, default=2000, help='GET /api/state for the rate (default 2000)')
    parser.add_argument('--browser', action='store_true', help="also count headless Chromium's request headers")
    args = parser.parse_args()
    limits = ServerLimits()
    server = WebServer('127.0.0.1', 0, lambda: dict(STATE), lambda: 0.25, limits=limits)
    port = server.start()
    host = b'Host: 127.0.0.1\r\n'
    big = limits.max_request_bytes + 1
    try:
        print(f'limits: {limits}')
        print(f'one /api/state answer: {len(json.dumps(STATE))} bytes of JSON')
        rows = [
            ('GET /api/state', b'GET /api/state HTTP/1.1\r\n' + host + b'\r\n'),
            (f'request line of {big} bytes', b'GET /?' + b'a' * big + b' HTTP/1.1\r\n' + host + b'\r\n'),
            (f'one header of {big} bytes', b'GET / HTTP/1.1\r\n' + host + b'X-Big: ' + b'b' * big + b'\r\n\r\n'),
            ('64 headers', b'GET / HTTP/1.1\r\n' + host + b''.join(b'X-%d: 1\r\n' % k for k in range(64)) + b'\r\n'),
            ('POST /api/state with a body', b'POST /api/state HTTP/1.1\r\n' + host
             + b'Content-Length: 2\r\n\r\n{}'),
            ('PUT /', b'PUT / HTTP/1.1\r\n' + host + b'Content-Length: 0\r\n\r\n'),
            ('DELETE /ws', b'DELETE /ws HTTP/1.1\r\n' + host + b'\r\n'),
            ('GET with a 1 MB body announced', b'GET /api/state HTTP/1.1\r\n' + host
             + b'Content-Length: 1000000\r\n\r\n'),
            ('GET, Host: rebound.example', b'GET /api/state HTTP/1.1\r\nHost: rebound.example\r\n\r\n'),
            ('GET, no Host', b'GET /api/state HTTP/1.0\r\n\r\n'),
            ('GET /static/../../setup.py', b'GET /static/../../setup.py HTTP/1.1\r\n' + host + b'\r\n'),
        ]
        for what, payload in rows:
            print(f'{what:40s} -> {status_of(port, payload)}')
        for count in (limits.max_connections, limits.max_connections + 1, 2 * limits.max_connections):
            print(f'{count} connections at once, nothing sent -> {connections_answered(port, count)}')
        before = dict(server.refused)
        opened = asyncio.run(feeds(port, limits.max_clients + 1))
        print(f'{limits.max_clients + 1} page feeds -> {opened.count("open")} open, last: {opened[-1]} '
              f'(refused as feeds: {server.refused["clients"] - before["clients"]}, '
              f'as connections: {server.refused["connections"] - before["connections"]})')
        print(f'a feed with Origin http://evil.example -> {asyncio.run(feeds(port, 1, "http://evil.example"))[0]}')
        print(f'an idle connection (nothing sent) held {held_s(port, b""):.1f} s')
        trickled = held_s(port, b'GET / HTTP/1.1\r\n' + host, trickle=b'X-a: b\r\n')
        print(f'a request trickled one header line per 0.5 s held {trickled:.1f} s')
        rate, median_ms, p99_ms = request_rate(port, args.requests)
        print(f'GET /api/state x {args.requests}, one keep-alive connection: {rate:.0f} per s, '
              f'median {median_ms:.2f} ms, p99 {p99_ms:.2f} ms')
        print(f'refused, by cause: {server.refused}')
        if args.browser:
            for line, headers, size in browser_requests():
                print(f'headless Chromium: {line!r}: {headers} headers, {size} bytes')
    finally:
        server.stop()
    return 0


if __name__ == '__main__':
    sys.exit(main())
