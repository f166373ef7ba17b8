"""``python -m rescue_craft_sim.cli.worker_server serve``: the warm worker's server process.

:mod:`rescue_craft_sim.cli.warm_worker` is the client side and the protocol (stdlib only, so a
command that finds no worker pays nothing); this module is the side that ``worker start``
runs in the background: it warms up numba and the kernels, binds the socket and forks one
child per command. What a child runs is handed in (``run_command``; by default the command
line's ``main`` without the worker), so the client module never imports the command line
and the command line imports neither side's server: the only edge back to the command line
is this module's, and nothing imports this module (``worker start`` runs it with ``python -m``).
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import select
import signal
import socket
import struct
import sys
import time
import traceback
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

from rescue_craft_sim.cli import main as cli_main
from rescue_craft_sim.cli.warm_worker import (IDLE_TIMEOUT_S, SERVER_MODULE, WorkerError, private_dir,
                                              receive_message, send_message, socket_path, worker_dir,
                                              worker_key)

MAX_SOCKET_PATH_BYTES = 107   # sun_path is 108 bytes on Linux, the last one the terminating NUL
Runner = Callable[[List[str]], int]
"""Runs one command line in this process (no worker) and returns its exit status."""


def _warm_up(run_command: Runner) -> None:
    """Import and load what the forwarded commands use: one quiet sea-state-5 launch and a
    short motion record, so each child starts with the kernels compiled and the modules imported."""
    # lazy: numpy loads with numba, after main() has set OPENBLAS_NUM_THREADS (read once, at load)
    import numba
    # GNU OpenMP, numba's default layer here, aborts a forked child that runs a parallel
    # kernel (a one-launch simulate runs the ensemble kernel with one run); numba's own
    # workqueue layer survives fork. One run per command: the layer changes no result.
    numba.config.THREADING_LAYER = 'workqueue'  # type: ignore[attr-defined]
    for argv in (['simulate', '--sea-state', '5', '--seed', '1', '--json'],
                 ['motion', '--sea-state', '5', '--duration', '10', '--json']):
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            run_command(argv)


def _peer_uid(conn: socket.socket) -> int:
    credentials = conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize('3i'))
    return struct.unpack('3i', credentials)[1]


def _run_child(request_: Dict[str, Any], fds: List[int], run_command: Runner) -> None:
    """In the forked child: become the client's command process, run it, exit with its status."""
    # the signal dispositions of a new interpreter (Ctrl-C -> KeyboardInterrupt, EPIPE -> BrokenPipeError)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGCHLD, signal.SIG_DFL)
    signal.signal(signal.SIGPIPE, signal.SIG_IGN)
    for target, fd in zip((0, 1, 2), fds):
        os.dup2(fd, target)
        os.close(fd)
    # fresh text streams on the client's fds, buffered as a new interpreter would buffer them
    sys.stdin = io.TextIOWrapper(open(0, 'rb', closefd=False), encoding=sys.stdin.encoding)
    sys.stdout = io.TextIOWrapper(open(1, 'wb', closefd=False), encoding=sys.stdout.encoding,
                                  line_buffering=os.isatty(1))
    sys.stderr = io.TextIOWrapper(open(2, 'wb', closefd=False), encoding=sys.stderr.encoding,
                                  errors='backslashreplace', line_buffering=True)
    code = 1
    try:
        os.chdir(request_['cwd'])
        os.umask(int(request_['umask']))     # files written as the caller would write them
        niceness = int(request_['niceness'])  # `nice rescue-craft-sim ...` is honoured (a child
        if niceness > os.getpriority(os.PRIO_PROCESS, 0):   # can only lower its priority)
            os.setpriority(os.PRIO_PROCESS, 0, niceness)
        os.environ.clear()
        os.environ.update(request_['env'])
        code = run_command(list(request_['argv']))
    except SystemExit as done:   # argparse: --help (0) or a usage error (2)
        code = done.code if isinstance(done.code, int) else (0 if done.code is None else 1)
        if isinstance(done.code, str):
            print(done.code, file=sys.stderr)
    except BaseException:   # noqa: BLE001 - report it as the process would have, then exit
        traceback.print_exc()
        code = 1
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(int(code) & 0xFF)


class _Server:
    """The bound, warm worker: its socket, its running children and its counters."""

    def __init__(self, run_command: Runner, idle_timeout_s: float) -> None:
        self.run_command = run_command
        self.idle_timeout_s = idle_timeout_s
        self.key = worker_key()
        _warm_up(run_command)
        folder = worker_dir()
        private_dir(folder)
        self.path = socket_path()
        if len(os.fsencode(self.path)) > MAX_SOCKET_PATH_BYTES:
            raise WorkerError(f'socket path {self.path} is longer than the {MAX_SOCKET_PATH_BYTES} bytes a '
                              'Unix socket takes: set RESCUE_CRAFT_SIM_WORKER_DIR to a shorter folder')
        self.listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        # bound under a name no longer than the final one, then renamed (a path that fits fits here too)
        partial = folder / f'.{os.getpid()}.binding'
        self.listener.bind(str(partial))
        self.listener.listen(16)
        os.replace(partial, self.path)    # clients never reach a worker that is not warm yet
        self.bound_inode = os.stat(self.path).st_ino
        # a child's exit wakes the loop at once (its caller waits for the exit status)
        self.wake_read, self.wake_write = os.pipe()
        os.set_blocking(self.wake_read, False)
        os.set_blocking(self.wake_write, False)
        signal.set_wakeup_fd(self.wake_write)
        signal.signal(signal.SIGCHLD, lambda *_: None)
        self.started, self.served = time.time(), 0
        self.children: Dict[int, socket.socket] = {}
        self.last_activity = time.monotonic()
        self.stop = False

    def retire(self) -> None:
        """Take no new command (the running ones finish and get their status)."""
        self.listener.close()
        _unlink_if_ours(self.path, self.bound_inode)

    def reap(self) -> None:
        """Send each finished child's exit status to its caller."""
        while self.children:
            pid, status = os.waitpid(-1, os.WNOHANG)
            if pid == 0:
                return
            conn = self.children.pop(pid, None)
            if conn is None:
                continue
            code = os.waitstatus_to_exitcode(status)
            code = 128 - code if code < 0 else code    # killed by a signal: 128 + signal, as a shell says
            try:
                conn.sendall(b'X' + struct.pack('!i', code))
            except OSError:
                pass
            conn.close()

    def drain_wakeups(self) -> None:
        while True:
            try:
                if not os.read(self.wake_read, 512):
                    break
            except BlockingIOError:
                break

    def loop(self) -> None:
        while not self.stop or self.children:
            watched: List[Union[int, socket.socket]] = [self.wake_read, *self.children.values()]
            if not self.stop:
                watched.append(self.listener)
            readable, _, _ = select.select(watched, [], [], 1.0)
            if self.wake_read in readable:
                self.drain_wakeups()
            self.reap()
            for pid, conn in list(self.children.items()):
                if conn in readable and not _alive(conn):   # the client is gone (killed):
                    _terminate(pid)                          # its command goes with it
            if self.listener not in readable:
                if not self.children and time.monotonic() - self.last_activity > self.idle_timeout_s:
                    break
                continue
            self.accept()

    def accept(self) -> None:
        """Take one connection: a request from this user, or nothing."""
        conn, _ = self.listener.accept()
        self.last_activity = time.monotonic()
        try:
            conn.settimeout(5.0)
            if _peer_uid(conn) != os.getuid():
                conn.close()
                return
            message, fds = receive_message(conn, max_fds=3)
        except (OSError, WorkerError, ValueError):
            conn.close()
            return
        self.answer(conn, message, fds)

    def answer(self, conn: socket.socket, message: Dict[str, Any], fds: List[int]) -> None:
        op = message.get('op')
        if message.get('key') != self.key and op != 'stop':
            _close_fds(fds)
            conn.sendall(b'K')   # the sources changed since this worker started: make way
            conn.close()
            self.stop = True
            self.retire()
        elif op == 'status':
            send_message(conn, {'pid': os.getpid(), 'key': self.key, 'socket': str(self.path),
                                'served': self.served, 'running': len(self.children),
                                'started_unix_s': self.started, 'idle_timeout_s': self.idle_timeout_s})
            conn.close()
        elif op == 'stop':
            send_message(conn, {'pid': os.getpid(), 'stopping': True})
            conn.close()
            self.stop = True
            self.retire()
        elif op == 'run' and len(fds) == 3:
            self.fork(conn, message, fds)
        else:
            _close_fds(fds)
            conn.close()

    def fork(self, conn: socket.socket, message: Dict[str, Any], fds: List[int]) -> None:
        """One child per command; the caller gets its pid now and its exit status from reap."""
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            signal.set_wakeup_fd(-1)
            os.close(self.wake_read)
            os.close(self.wake_write)
            self.listener.close()
            conn.close()
            for other in self.children.values():
                other.close()
            _run_child(message, fds, self.run_command)
        _close_fds(fds)
        conn.sendall(b'P' + struct.pack('!q', pid))
        self.children[pid] = conn
        self.served += 1


def _close_fds(fds: List[int]) -> None:
    for fd in fds:
        os.close(fd)


def serve(run_command: Runner, idle_timeout_s: float = IDLE_TIMEOUT_S) -> int:
    """The worker's loop: warm up, then bind the socket and fork one child per command, which
    runs it with ``run_command``."""
    server = _Server(run_command, idle_timeout_s)
    print(f'{time.strftime("%Y-%m-%dT%H:%M:%S")} worker {os.getpid()} serving {server.path} (key {server.key})',
          flush=True)
    try:
        server.loop()
    finally:
        server.retire()
    print(f'{time.strftime("%Y-%m-%dT%H:%M:%S")} worker {os.getpid()} stopped after {server.served} commands',
          flush=True)
    return 0


def _alive(conn: socket.socket) -> bool:
    """False once the client's end of the connection has closed (it sends nothing else)."""
    try:
        return conn.recv(1, socket.MSG_PEEK | socket.MSG_DONTWAIT) != b''
    except BlockingIOError:
        return True
    except OSError:
        return False


def _terminate(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        pass


def _unlink_if_ours(path: Path, bound_inode: int) -> None:
    """Remove the socket unless a newer worker has already replaced it."""
    try:
        if os.stat(path).st_ino == bound_inode:
            os.unlink(path)
    except OSError:
        pass


def run_without_worker(argv: List[str]) -> int:
    """One command line in this process, as ``rescue-craft-sim`` runs it when no worker runs
    (never through the worker, or a served command would ask the worker again)."""
    return cli_main(argv, use_worker=False)


def main(argv: Optional[Sequence[str]] = None, run_command: Runner = run_without_worker) -> int:
    """The server process's entry (``python -m rescue_craft_sim.cli.worker_server serve``):
    serve the commands with ``run_command``."""
    parser = argparse.ArgumentParser(prog=f'python -m {SERVER_MODULE}')
    parser.add_argument('action', choices=('serve',))
    parser.add_argument('--idle-timeout', type=float, default=IDLE_TIMEOUT_S)
    args = parser.parse_args(argv)
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    return serve(run_command, args.idle_timeout)


if __name__ == '__main__':
    sys.exit(main())
