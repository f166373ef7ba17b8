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
This module is the client side and the protocol; it imports only the standard library, so
the client side costs nothing, and nothing of :mod:`rescue_craft_sim.cli`. The server is
:mod:`rescue_craft_sim.cli.worker_server` (``start`` runs it with ``python -m``), which is
handed the command line's ``main`` to run: the command line is this module's client, never
its dependency.
"""
from __future__ import annotations

import hashlib
import json
import os
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple

_PACKAGE = Path(__file__).resolve().parent.parent   # the package folder (this module is in cli/)
FORWARDED_COMMANDS = ('simulate', 'motion')
"""The subcommands a running worker serves (short, single-process ones; the ensemble
commands run numba's thread pool, which is not started in a forked child)."""
IDLE_TIMEOUT_S = 1800.0
"""Default: a worker with no request for this long exits (``worker start --idle-timeout``)."""
_IMPORT_TIME_ENV = ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS',
                    'XDG_CACHE_HOME', 'PYTHONPATH', 'PYTHONHASHSEED')
SERVER_MODULE = 'rescue_craft_sim.cli.worker_server'
"""The module ``start`` runs with ``python -m`` as the server."""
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


def private_dir(folder: Path) -> None:
    """Create the socket folder 0700, or refuse one that another user could write to."""
    folder.mkdir(mode=0o700, parents=True, exist_ok=True)
    info = folder.stat()
    if info.st_uid != os.getuid() or info.st_mode & 0o077:
        raise WorkerError(f'{folder} must be owned by uid {os.getuid()} and private (mode 0700); '
                          f'it is uid {info.st_uid}, mode {oct(info.st_mode & 0o777)}')


def send_message(conn: socket.socket, message: Dict[str, Any], fds: Optional[List[int]] = None) -> None:
    body = json.dumps(message).encode()
    data = _HEADER.pack(len(body)) + body
    if fds:
        socket.send_fds(conn, [data], fds)
    else:
        conn.sendall(data)


def receive_message(conn: socket.socket, max_fds: int = 0) -> Tuple[Dict[str, Any], List[int]]:
    """(message, fds) of one request; raises WorkerError on a short or oversized one."""
    data, fds, _, _ = socket.recv_fds(conn, 65536, max_fds) if max_fds else (conn.recv(65536), [], 0, None)
    data = recv_exact(conn, _HEADER.size, data)
    (length,) = _HEADER.unpack_from(data)
    if length > _MAX_REQUEST_BYTES:
        raise WorkerError(f'request of {length} bytes')
    data = recv_exact(conn, _HEADER.size + length, data)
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
            send_message(conn, {'op': 'run', 'key': worker_key(), 'argv': list(argv), 'cwd': os.getcwd(),
                         'env': dict(os.environ), 'umask': umask,
                         'niceness': os.getpriority(os.PRIO_PROCESS, 0)}, [0, 1, 2])
            reply = conn.recv(1)
        except OSError:
            return None
        if reply != b'P':   # b'K': a worker of other sources (it exits); nothing: it is going
            return None
        (child,) = struct.unpack('!q', recv_exact(conn, 8))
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
            status = recv_exact(conn, 5)   # recv resumes after a forwarded signal (PEP 475)
        except (OSError, WorkerError):
            print(f'rescue-craft-sim {argv[0]}: error: the worker ended the command without an exit '
                  f'status (see {worker_dir()}/worker.log)', file=sys.stderr)
            return 1
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)
    return struct.unpack('!i', status[1:])[0]


def recv_exact(conn: socket.socket, size: int, data: bytes = b'') -> bytes:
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
            send_message(conn, {'op': op, 'key': worker_key()})
            answer, _ = receive_message(conn)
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
    private_dir(folder)
    with open(folder / 'worker.log', 'ab') as log:
        process = subprocess.Popen([sys.executable, '-m', SERVER_MODULE, 'serve',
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
