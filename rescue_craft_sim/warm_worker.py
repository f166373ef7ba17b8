"""A warm worker: one-launch commands without paying numba's start-up in every process.

A ``rescue-craft-sim simulate`` process spends ~0.5 s importing and initialising numba and
~0.5 s more loading the cached kernels, for a launch that itself takes ~0.1 s (README
"Benchmarks"). ``rescue-craft-sim worker start`` starts a background process that has done
that once; while it runs, ``simulate`` and ``motion`` hand their arguments, working folder,
environment and standard streams to it over a Unix socket, and the worker forks a child that
runs the command exactly as the process would have run it (same code path, the user's
terminal or pipes as its stdin/stdout/stderr, the caller's umask and niceness, same exit
status). When no worker is running
-- the default -- or the worker is from another version of the sources, the command runs in
its own process as before: the worker only ever changes how fast, never what.

What the worker fixes at its start and therefore keys on (a client with a different key
runs in-process, and the stale worker exits): the interpreter, the package folder, the
size and modification time of every source file of the package, and the environment
variables read when numpy and numba load (``NUMBA_*``, the BLAS thread counts,
``XDG_CACHE_HOME``). Everything a command reads at run time (config/, RAO tables, bags, the
rest of the environment) is read afresh by each child.

Protocol (one connection per command, same user only: the socket's folder is private and
the peer's uid is checked): the client sends a length-prefixed JSON request and, for a run,
its fds 0, 1, 2 (SCM_RIGHTS); the worker answers ``P`` + the child's pid, later ``X`` + the
exit status, or ``K`` when the keys differ. Ctrl-C in the client is forwarded to the child.
This module imports only the standard library, so the client side costs nothing.
"""
from __future__ import annotations

import hashlib
import json
import os
import select
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Union

_PACKAGE = Path(__file__).resolve().parent
FORWARDED_COMMANDS = ('simulate', 'motion')
"""The subcommands a running worker serves (short, single-process ones; the ensemble
commands run numba's thread pool, which is not started in a forked child)."""
IDLE_TIMEOUT_S = 1800.0
"""Default: a worker with no request for this long exits (``worker start --idle-timeout``)."""
_IMPORT_TIME_ENV = ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS',
                    'XDG_CACHE_HOME', 'PYTHONPATH', 'PYTHONHASHSEED')
_HEADER = struct.Struct('!I')
_MAX_REQUEST_BYTES = 1 << 20


class WorkerError(RuntimeError):
    """The worker cannot be started or reached (the message says why)."""


def worker_dir() -> Path:
    """The private folder of this user's worker sockets: ``$RESCUE_CRAFT_SIM_WORKER_DIR``, else
    ``$XDG_RUNTIME_DIR/rescue-craft-sim``, else ``/tmp/rescue-craft-sim-<uid>``."""
    if os.environ.get('RESCUE_CRAFT_SIM_WORKER_DIR'):
        return Path(os.environ['RESCUE_CRAFT_SIM_WORKER_DIR'])
    runtime = os.environ.get('XDG_RUNTIME_DIR')
    if runtime and os.path.isdir(runtime) and os.access(runtime, os.W_OK):
        return Path(runtime) / 'rescue-craft-sim'
    return Path('/tmp') / f'rescue-craft-sim-{os.getuid()}'


def socket_path() -> Path:
    """One worker per user and package folder (a second checkout has its own)."""
    tag = hashlib.sha1(str(_PACKAGE).encode()).hexdigest()[:12]
    return worker_dir() / f'worker-{tag}.sock'


def worker_key(package: Path = _PACKAGE, environ: Optional[Mapping[str, str]] = None) -> str:
    """What the worker fixed when it started (module docstring); ~1 ms of stat calls."""
    if environ is None:
        environ = os.environ
    digest = hashlib.sha256(f'{sys.executable}\0{package}\0'.encode())
    for path in sorted(package.rglob('*.py')):
        stat = path.stat()
        digest.update(f'{path.relative_to(package)}:{stat.st_size}:{stat.st_mtime_ns}\0'.encode())
    for name in sorted(environ):
        if name.startswith('NUMBA_') or name in _IMPORT_TIME_ENV:
            digest.update(f'{name}={environ[name]}\0'.encode())
    return digest.hexdigest()[:20]


def _private_dir(folder: Path) -> None:
    """Create the socket folder 0700, or refuse one that another user could write to."""
    folder.mkdir(mode=0o700, parents=True, exist_ok=True)
    info = folder.stat()
    if info.st_uid != os.getuid() or info.st_mode & 0o077:
        raise WorkerError(f'{folder} must be owned by uid {os.getuid()} and private (mode 0700); '
                          f'it is uid {info.st_uid}, mode {oct(info.st_mode & 0o777)}')


def _send(conn: socket.socket, message: Dict[str, Any], fds: Optional[List[int]] = None) -> None:
    body = json.dumps(message).encode()
    data = _HEADER.pack(len(body)) + body
    if fds:
        socket.send_fds(conn, [data], fds)
    else:
        conn.sendall(data)


def _receive(conn: socket.socket, max_fds: int = 0) -> tuple:
    """(message, fds) of one request; raises WorkerError on a short or oversized one."""
    data, fds, _, _ = socket.recv_fds(conn, 65536, max_fds) if max_fds else (conn.recv(65536), [], 0, None)
    data = _recv_exact(conn, _HEADER.size, data)
    (length,) = _HEADER.unpack_from(data)
    if length > _MAX_REQUEST_BYTES:
        raise WorkerError(f'request of {length} bytes')
    data = _recv_exact(conn, _HEADER.size + length, data)
    return json.loads(data[_HEADER.size:_HEADER.size + length]), list(fds)


def _connect(timeout_s: float = 5.0) -> Optional[socket.socket]:
    path = socket_path()
    if not path.exists():
        return None
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    conn.settimeout(timeout_s)
    try:
        conn.connect(str(path))
    except OSError:  # a worker that died without removing its socket
        conn.close()
        return None
    return conn


# ---------------------------------------------------------------- client side

def run_in_worker(argv: List[str]) -> Optional[int]:
    """Run ``rescue-craft-sim argv`` in the running worker and return its exit status, or
    None when there is no worker for these sources (the caller then runs it in-process)."""
    if not argv or argv[0] not in FORWARDED_COMMANDS:
        return None
    if os.environ.get('RESCUE_CRAFT_SIM_WORKER', 'auto') == 'off':
        return None
    conn = _connect()
    if conn is None:
        return None
    with conn:
        try:
            umask = os.umask(0o022)
            os.umask(umask)
            _send(conn, {'op': 'run', 'key': worker_key(), 'argv': list(argv), 'cwd': os.getcwd(),
                         'env': dict(os.environ), 'umask': umask,
                         'niceness': os.getpriority(os.PRIO_PROCESS, 0)}, [0, 1, 2])
            reply = conn.recv(1)
        except OSError:
            return None
        if reply != b'P':   # b'K': a worker of other sources (it exits); nothing: it is going
            return None
        (child,) = struct.unpack('!q', _recv_exact(conn, 8))
        conn.settimeout(None)

        def forward(signum: int, _frame: Any) -> None:
            try:
                os.kill(child, signum)
            except ProcessLookupError:
                pass
        try:   # Ctrl-C reaches this process only (the child is in the worker's session)
            previous = {sig: signal.signal(sig, forward) for sig in (signal.SIGINT, signal.SIGTERM)}
        except ValueError:   # not the main thread: no forwarding
            previous = {}
        try:
            status = _recv_exact(conn, 5)   # recv resumes after a forwarded signal (PEP 475)
        except (OSError, WorkerError):
            print(f'rescue-craft-sim {argv[0]}: error: the worker ended the command without an exit '
                  f'status (see {worker_dir()}/worker.log)', file=sys.stderr)
            return 1
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)
    return struct.unpack('!i', status[1:])[0]


def _recv_exact(conn: socket.socket, size: int, data: bytes = b'') -> bytes:
    """``data`` completed from ``conn`` to at least ``size`` bytes; WorkerError at an early end."""
    while len(data) < size:
        more = conn.recv(size - len(data))
        if not more:
            raise WorkerError('the connection closed before the whole message')
        data += more
    return data


def request(op: str) -> Optional[Dict[str, Any]]:
    """``status`` or ``stop`` of the running worker; None when none is running."""
    conn = _connect()
    if conn is None:
        return None
    with conn:
        try:
            _send(conn, {'op': op, 'key': worker_key()})
            answer, _ = _receive(conn)
        except (OSError, WorkerError, ValueError):
            return None
    return answer


def start(idle_timeout_s: float = IDLE_TIMEOUT_S, wait_s: float = 120.0) -> Dict[str, Any]:
    """Start a worker in the background (its own session; log ``worker.log`` beside the
    socket) and return its status once it serves; a running one of the same sources is kept."""
    status = request('status')
    if status is not None and status.get('key') == worker_key():
        return status
    if status is not None:
        request('stop')
    folder = worker_dir()
    _private_dir(folder)
    with open(folder / 'worker.log', 'ab') as log:
        process = subprocess.Popen([sys.executable, '-m', 'rescue_craft_sim.warm_worker', 'serve',
                                    '--idle-timeout', repr(float(idle_timeout_s))],
                                   stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                                   start_new_session=True, cwd='/')
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise WorkerError(f'the worker exited with status {process.returncode} while starting '
                              f'(see {folder / "worker.log"})')
        status = request('status')
        if status is not None and status.get('pid') == process.pid:
            return status
        time.sleep(0.05)
    process.kill()
    raise WorkerError(f'the worker did not serve within {wait_s:.0f} s (see {folder / "worker.log"})')


# ---------------------------------------------------------------- worker side

def _warm_up() -> None:
    """Import and load what the forwarded commands use: one quiet sea-state-5 launch and a
    short motion record, so each child starts with the kernels compiled and the modules imported."""
    import contextlib
    import io

    import numba
    # GNU OpenMP, numba's default layer here, aborts a forked child that runs a parallel
    # kernel (a one-launch simulate runs the ensemble kernel with one run); numba's own
    # workqueue layer survives fork. One run per command: the layer changes no result.
    numba.config.THREADING_LAYER = 'workqueue'  # type: ignore[attr-defined]
    from . import cli
    for argv in (['simulate', '--sea-state', '5', '--seed', '1', '--json'],
                 ['motion', '--sea-state', '5', '--duration', '10', '--json']):
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            cli.main(argv, use_worker=False)


def _peer_uid(conn: socket.socket) -> int:
    credentials = conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize('3i'))
    return struct.unpack('3i', credentials)[1]


def _run_child(request_: Dict[str, Any], fds: List[int]) -> None:
    """In the forked child: become the client's command process, run it, exit with its status."""
    import io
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
        from . import cli
        code = cli.main(list(request_['argv']), use_worker=False)
    except SystemExit as done:   # argparse: --help (0) or a usage error (2)
        code = done.code if isinstance(done.code, int) else (0 if done.code is None else 1)
        if isinstance(done.code, str):
            print(done.code, file=sys.stderr)
    except BaseException:   # noqa: BLE001 - report it as the process would have, then exit
        import traceback
        traceback.print_exc()
        code = 1
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(int(code) & 0xFF)


def serve(idle_timeout_s: float = IDLE_TIMEOUT_S) -> int:
    """The worker's loop: warm up, then bind the socket and fork one child per command."""
    key = worker_key()
    _warm_up()
    folder = worker_dir()
    _private_dir(folder)
    path = socket_path()
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    partial = folder / f'.{path.name}.{os.getpid()}'
    listener.bind(str(partial))
    listener.listen(16)
    os.replace(partial, path)    # clients never reach a worker that is not warm yet
    bound_inode = os.stat(path).st_ino
    # a child's exit wakes the loop at once (its caller waits for the exit status)
    wake_read, wake_write = os.pipe()
    os.set_blocking(wake_read, False)
    os.set_blocking(wake_write, False)
    signal.set_wakeup_fd(wake_write)
    signal.signal(signal.SIGCHLD, lambda *_: None)
    started, served = time.time(), 0
    children: Dict[int, socket.socket] = {}
    last_activity = time.monotonic()
    stop = False
    print(f'{time.strftime("%Y-%m-%dT%H:%M:%S")} worker {os.getpid()} serving {path} (key {key})',
          flush=True)

    def retire() -> None:
        """Take no new command (the running ones finish and get their status)."""
        listener.close()
        _unlink_if_ours(path, bound_inode)

    def reap() -> None:
        while children:
            pid, status = os.waitpid(-1, os.WNOHANG)
            if pid == 0:
                return
            conn = children.pop(pid, None)
            if conn is None:
                continue
            code = os.waitstatus_to_exitcode(status)
            code = 128 - code if code < 0 else code    # killed by a signal: 128 + signal, as a shell says
            try:
                conn.sendall(b'X' + struct.pack('!i', code))
            except OSError:
                pass
            conn.close()
    try:
        while not stop or children:
            watched: List[Union[int, socket.socket]] = [wake_read, *children.values()]
            if not stop:
                watched.append(listener)
            readable, _, _ = select.select(watched, [], [], 1.0)
            if wake_read in readable:
                while True:
                    try:
                        if not os.read(wake_read, 512):
                            break
                    except BlockingIOError:
                        break
            reap()
            for pid, conn in list(children.items()):
                if conn in readable and not _alive(conn):   # the client is gone (killed):
                    _terminate(pid)                          # its command goes with it
            if listener not in readable:
                if not children and time.monotonic() - last_activity > idle_timeout_s:
                    break
                continue
            conn, _ = listener.accept()
            last_activity = time.monotonic()
            try:
                conn.settimeout(5.0)
                if _peer_uid(conn) != os.getuid():
                    conn.close()
                    continue
                message, fds = _receive(conn, max_fds=3)
            except (OSError, WorkerError, ValueError):
                conn.close()
                continue
            op = message.get('op')
            if message.get('key') != key and op != 'stop':
                for fd in fds:
                    os.close(fd)
                conn.sendall(b'K')   # the sources changed since this worker started: make way
                conn.close()
                stop = True
                retire()
                continue
            if op == 'status':
                _send(conn, {'pid': os.getpid(), 'key': key, 'socket': str(path), 'served': served,
                             'running': len(children), 'started_unix_s': started,
                             'idle_timeout_s': idle_timeout_s})
                conn.close()
            elif op == 'stop':
                _send(conn, {'pid': os.getpid(), 'stopping': True})
                conn.close()
                stop = True
                retire()
            elif op == 'run' and len(fds) == 3:
                sys.stdout.flush()
                sys.stderr.flush()
                pid = os.fork()
                if pid == 0:
                    signal.set_wakeup_fd(-1)
                    os.close(wake_read)
                    os.close(wake_write)
                    listener.close()
                    conn.close()
                    for other in children.values():
                        other.close()
                    _run_child(message, fds)
                for fd in fds:
                    os.close(fd)
                conn.sendall(b'P' + struct.pack('!q', pid))
                children[pid] = conn
                served += 1
            else:
                for fd in fds:
                    os.close(fd)
                conn.close()
    finally:
        retire()
    print(f'{time.strftime("%Y-%m-%dT%H:%M:%S")} worker {os.getpid()} stopped after {served} commands',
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


def main(argv: Optional[List[str]] = None) -> int:
    import argparse
    parser = argparse.ArgumentParser(prog='python -m rescue_craft_sim.warm_worker')
    parser.add_argument('action', choices=('serve',))
    parser.add_argument('--idle-timeout', type=float, default=IDLE_TIMEOUT_S)
    args = parser.parse_args(argv)
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    return serve(args.idle_timeout)


if __name__ == '__main__':
    sys.exit(main())
