"""Lines from a UDP socket or a serial device, read in a background thread (no rclpy here,
but it belongs to the node wiring: the cores take the lines)."""
from __future__ import annotations

import select
import socket
import sys
import threading
from typing import Callable, Optional

LineHandler = Callable[[bytes, str], None]   # (payload, sender host)


class _Guarded:
    """Hands a payload to the handler; an exception from it drops that payload only (counted
    in ``failures``, one line on stderr): the reader thread must not die of one bad input,
    which would leave the node running deaf (its sensors silent, its commands unheard)."""

    failures = 0

    def _deliver(self, handler: LineHandler, payload: bytes, source: str) -> None:
        try:
            handler(payload, source)
        except Exception as error:  # noqa: BLE001 - see the class doc
            self.failures += 1
            print(f'{threading.current_thread().name}: input from {source} dropped: '
                  f'{type(error).__name__}: {str(error)[:200]!r}', file=sys.stderr, flush=True)


class DatagramReader(_Guarded):
    """Receives datagrams on ``host:port`` and hands each to ``handler`` from its own thread."""

    def __init__(self, host: str, port: int, handler: LineHandler) -> None:
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        # no SO_REUSEADDR: a second node on the same port fails at start-up instead of
        # silently sharing (and losing) the datagrams
        self.socket.bind((host, port))
        self.socket.settimeout(0.2)
        self._handler = handler
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=f'udp {host}:{port}', daemon=True)
        self._thread.start()

    @property
    def port(self) -> int:
        return int(self.socket.getsockname()[1])

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                payload, (host, _port) = self.socket.recvfrom(65535)
            except socket.timeout:
                continue
            except OSError:
                return
            self._deliver(self._handler, payload, host)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)
        self.socket.close()


class SerialLineReader(_Guarded):
    """Reads CR LF lines from a serial device already set up (baud rate, 8N1: ``stty``)."""

    def __init__(self, device: str, handler: LineHandler) -> None:
        self._file = open(device, 'rb', buffering=0)   # noqa: SIM115 - closed by close()
        self._handler = handler
        self._device = device
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=f'serial {device}', daemon=True)
        self._thread.start()

    def _run(self) -> None:
        buffer = b''
        while not self._stop.is_set():
            try:
                ready, _w, _x = select.select([self._file], [], [], 0.2)   # wakes up to see the stop flag
                chunk = self._file.read(256) if ready else b''
            except (OSError, ValueError):
                return
            if not chunk:
                self._stop.wait(0.01)
                continue
            buffer += chunk
            *lines, buffer = buffer.split(b'\n')
            for line in lines:
                self._deliver(self._handler, line + b'\n', self._device)
            buffer = buffer[-1024:]   # a line never ends: drop it rather than grow

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)
        self._file.close()


def open_reader(kind: str, host: str, port: int, device: str, handler: LineHandler) -> Optional[object]:
    if kind == 'serial':
        return SerialLineReader(device, handler)
    return DatagramReader(host, port, handler)
