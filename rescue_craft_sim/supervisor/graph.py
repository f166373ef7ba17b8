"""Process supervisor of the node graph (pure: no rclpy).

Starts each node as its own process with the shipped params files, the localhost DDS
environment and the graph's ROS_DOMAIN_ID; stops them cleanly, one PID at a time:
SIGINT, then SIGTERM after a timeout, then SIGKILL. Used by ``rescue-craft-sim graph``,
the graph tests and scripts/bench_graph.py.

Supervision: :class:`RespawnWatch` restarts a node that died from the
command line it was started with (the argv list, so no shell strips its quotes), at most
``RespawnPolicy.max_respawns`` times per node, after an exponential backoff; one death
never tears the graph down. A node that exits with status 2 (its start-up refused a
parameter) is not restarted: the same command would fail the same way. A node that has
used up its respawns is reported as given up, and the caller ends the graph.
"""
from __future__ import annotations

import ipaddress
import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Dict, IO, List, Mapping, Optional, Sequence

from rescue_craft_sim.settings import topics
from rescue_craft_sim.settings.config_io import check_setting, config_dir, integer, num

from rescue_craft_sim.settings.node_names import (GRAPH_NODES, LIFT_WINDOW_NODE, NODE_MODULES,  # noqa: F401
                                                  VIEW_NODES, WINDOW_NODES)   # the lists live in node_names
# GRAPH_NODES: the node set, in start order; WINDOW_NODES: launch windows (graph --windows);
# LIFT_WINDOW_NODE (graph --lift-window) runs the launch_window module (NODE_MODULES)

ALERTS_NODE = 'bridge_alerts'   # ``graph --alerts HOST:PORT`` adds it

FASTDDS_PROFILE = 'fastdds_localhost.xml'
ROS_DOMAIN_IDS = (0, 232)
"""The ROS_DOMAIN_IDs a graph may use (the range Fast DDS maps to ports on Linux)."""


def graph_environment(domain_id: int, base: Optional[Mapping[str, str]] = None) -> Dict[str, str]:
    """The parent's environment plus what every ROS process of the graph needs.

    DDS stays on this machine (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, and
    ``ROS_LOCALHOST_ONLY`` unset, as Jazzy wants), its own ``ROS_DOMAIN_ID``, and the Fast
    DDS profile for quick discovery. The parent's variables are kept (the ROS wheels'
    bootstrap sets ``LD_LIBRARY_PATH`` that a child needs to import rclpy).
    """
    if not ROS_DOMAIN_IDS[0] <= int(domain_id) <= ROS_DOMAIN_IDS[1]:
        raise ValueError(f'ROS_DOMAIN_ID = {domain_id} must be in {ROS_DOMAIN_IDS[0]}..{ROS_DOMAIN_IDS[1]}')
    env = dict(os.environ if base is None else base)
    env.pop('ROS_LOCALHOST_ONLY', None)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['ROS_DOMAIN_ID'] = str(int(domain_id))
    env['FASTRTPS_DEFAULT_PROFILES_FILE'] = str(config_dir() / FASTDDS_PROFILE)
    env['PYTHONUNBUFFERED'] = '1'
    return env


def alerts_destination(text: str) -> tuple:
    """(host, port) of ``--alerts HOST:PORT``: an IPv4 address and a UDP port 1..65535
    (a ValueError names what is wrong)."""
    host, sep, port = str(text).rpartition(':')
    if not sep:
        raise ValueError(f'--alerts {text!r}: expected HOST:PORT, e.g. 127.0.0.1:60010')
    try:
        ipaddress.IPv4Address(host)
    except ValueError:
        raise ValueError(f'--alerts {text!r}: {host!r} is not an IPv4 address') from None
    if not port.isdigit() or not 1 <= int(port) <= 65535:
        raise ValueError(f'--alerts {text!r}: port {port!r} must be 1..65535')
    return host, int(port)


def node_params_file(name: str) -> Path:
    """config/nodes/<name>.yaml (the node's shipped parameters)."""
    return config_dir() / 'nodes' / f'{name}.yaml'


def node_module_exists(name: str) -> bool:
    return importlib.util.find_spec(f'rescue_craft_sim.ros.nodes.{node_module(name)}') is not None


def node_module(name: str) -> str:
    """The module of ``rescue_craft_sim.ros.nodes`` that graph node ``name`` runs (:data:`NODE_MODULES`)."""
    return NODE_MODULES.get(name, name)


def node_executable(name: str) -> List[str]:
    """The console script next to this Python (the venv's bin/), else ``python -m``."""
    script = Path(sys.executable).parent / name
    if script.is_file() and os.access(script, os.X_OK):
        return [str(script)]
    found = shutil.which(name)
    if found and Path(found).parent == Path(sys.executable).parent:
        return [found]
    return [sys.executable, '-m', f'rescue_craft_sim.ros.nodes.{name}']


def node_command(name: str, parameters: Optional[Mapping[str, object]] = None,
                 params_file: Optional[Path] = None, use_sim_time: bool = False,
                 log_level: Optional[str] = None, module_only: bool = False,
                 extra_ros_args: Sequence[str] = ()) -> List[str]:
    """Command line of one node: executable, then ``--ros-args`` with params file and overrides
    (a node of :data:`NODE_MODULES`: its module's, renamed ``-r __node:=name``)."""
    module = node_module(name)
    command = ([sys.executable, '-m', f'rescue_craft_sim.ros.nodes.{module}'] if module_only
               else node_executable(module))
    ros_args: List[str] = ['-r', f'__node:={name}'] if module != name else []
    params_file = node_params_file(module) if params_file is None else params_file
    if params_file and Path(params_file).is_file():
        ros_args += ['--params-file', str(params_file)]
    overrides = dict(parameters or {})
    if use_sim_time:
        overrides['use_sim_time'] = True
    for key, value in overrides.items():
        ros_args += ['-p', f'{key}:={ros_parameter_text(value)}']
    if log_level:
        ros_args += ['--log-level', log_level]
    ros_args += list(extra_ros_args)
    return command + (['--ros-args'] + ros_args if ros_args else [])


def namespace_args(namespace: str) -> List[str]:
    """``--ros-args`` that put a node into ``namespace`` (empty: none): ``-r __ns:=/NS``, and
    the session's absolute topics ``/clock`` and ``/sim_progress`` remapped under ``/NS/`` so
    that two graphs on simulated time in one domain each keep their own governed clock
    (``/diagnostics`` stays shared; the status names differ)."""
    name = namespace.strip().strip('/')
    if not name:
        return []
    parts = name.split('/')
    if not all(part and (part[0].isalpha() or part[0] == '_') and all(c.isalnum() or c == '_' for c in part)
               for part in parts):
        raise ValueError(f'--namespace {namespace!r}: each part must start with a letter or _ and hold only '
                         'letters, digits and _')
    return ['-r', f'__ns:=/{name}'] + [arg for topic in (topics.CLOCK, topics.SIM_PROGRESS)
                                        for arg in ('-r', f'{topic}:=/{name}{topic}')]


def next_bag_folder(first: Path) -> Path:
    """Where a restarted recorder records: ``<first>.restart<k>`` with the lowest k not taken
    (the recorder never overwrites a bag, and the killed one stays as it was left)."""
    k = 1
    while True:
        candidate = first.with_name(f'{first.name}.restart{k}')
        if not candidate.exists():
            return candidate
        k += 1


def with_parameter(command: Sequence[str], name: str, value: object) -> List[str]:
    """``command`` with its ``-p name:=...`` replaced by ``value`` (appended if it had none)."""
    out = list(command)
    prefix = f'{name}:='
    for i in range(len(out) - 1):
        if out[i] == '-p' and out[i + 1].startswith(prefix):
            out[i + 1] = prefix + ros_parameter_text(value)
            return out
    if '--ros-args' not in out:
        out.append('--ros-args')
    return out + ['-p', prefix + ros_parameter_text(value)]


def ros_parameter_text(value: object) -> str:
    """A value as ``-p name:=value`` wants it (YAML): booleans lower case, strings quoted."""
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, int):
        return str(value)
    text = str(value)
    return "'" + text.replace("'", "''") + "'"


@dataclass
class ManagedProcess:
    name: str
    popen: subprocess.Popen
    command: List[str] = field(default_factory=list)
    stdout: Optional[IO] = None
    stderr: Optional[IO] = None
    respawns: int = 0                 # how often this node was restarted so far
    started_monotonic_s: float = field(default_factory=time.monotonic)

    @property
    def pid(self) -> int:
        return self.popen.pid

    def running(self) -> bool:
        return self.popen.poll() is None


SUPERVISOR_PID_ENV = 'RESCUE_CRAFT_SIM_SUPERVISOR_PID'
"""Set in each child's environment to the supervisor's pid: a node that finds it asks the kernel
for SIGTERM when its parent ends (:func:`end_with_parent`), so a supervisor killed with SIGKILL
(or a test runner stopped mid-test) leaves no node running on its ROS domain."""


def set_parent_death_signal(sig: int) -> bool:
    """Linux ``prctl(PR_SET_PDEATHSIG, sig)``: the kernel sends ``sig`` to this process when the
    thread that started it ends. False where it is not available (the caller goes on)."""
    import ctypes   # lazy: only the processes that tie their life to a parent load it
    try:
        return int(ctypes.CDLL(None, use_errno=True).prctl(1, int(sig))) == 0
    except (OSError, AttributeError):
        return False


def end_with_parent(sig: int = signal.SIGTERM) -> None:
    """In a node the supervisor started: ``sig`` when the supervisor ends, however it ends (a
    SIGTERM closes a node cleanly: the recorder's bag, the advisor's last STALE); at once if it
    has ended already (the parent changed before the request took hold)."""
    expected = os.environ.get(SUPERVISOR_PID_ENV, '')
    if not expected.isdigit():
        return
    if set_parent_death_signal(sig) and os.getppid() != int(expected):
        os.kill(os.getpid(), sig)


class Supervisor:
    """Owns child processes; stops them by PID (never by name). Each child's environment names
    this process (:data:`SUPERVISOR_PID_ENV`), so the nodes end with it."""

    def __init__(self, env: Mapping[str, str]) -> None:
        self.env = dict(env)
        self.processes: List[ManagedProcess] = []

    def start(self, name: str, command: Sequence[str], stdout: Optional[IO] = None,
              stderr: Optional[IO] = None) -> ManagedProcess:
        # Own session: a terminal Ctrl-C reaches only the supervisor, which forwards it.
        popen = subprocess.Popen(list(command), env=self._child_env(), stdout=stdout, stderr=stderr,
                                 start_new_session=True)
        process = ManagedProcess(name, popen, list(command), stdout, stderr)
        self.processes.append(process)
        return process

    def restart(self, process: ManagedProcess, command: Optional[Sequence[str]] = None) -> ManagedProcess:
        """Start ``process``'s recorded command (or ``command``) again, with the same name,
        output streams and environment, in its place; the old one must have exited."""
        if process.running():
            raise RuntimeError(f'{process.name} (pid {process.pid}) is still running')
        command = list(process.command if command is None else command)
        popen = subprocess.Popen(command, env=self._child_env(), stdout=process.stdout,
                                 stderr=process.stderr, start_new_session=True)
        fresh = ManagedProcess(process.name, popen, command, process.stdout, process.stderr,
                               process.respawns + 1)
        self.processes[self.processes.index(process)] = fresh
        return fresh

    def _child_env(self) -> Dict[str, str]:
        return {**self.env, SUPERVISOR_PID_ENV: str(os.getpid())}

    def find(self, name: str) -> ManagedProcess:
        for process in self.processes:
            if process.name == name:
                return process
        raise KeyError(name)

    def exited(self) -> List[ManagedProcess]:
        return [p for p in self.processes if not p.running()]

    def stop(self, process: ManagedProcess, sigint_timeout_s: float = 5.0,
             sigterm_timeout_s: float = 3.0) -> Optional[int]:
        """SIGINT, then SIGTERM, then SIGKILL to ``process`` (by PID); its exit status."""
        for sig, wait_s in ((signal.SIGINT, sigint_timeout_s), (signal.SIGTERM, sigterm_timeout_s),
                            (signal.SIGKILL, 5.0)):
            if not process.running():
                break
            try:
                os.kill(process.pid, sig)
            except ProcessLookupError:
                break
            try:
                process.popen.wait(timeout=wait_s)
            except subprocess.TimeoutExpired:
                continue
        return process.popen.poll()

    def stop_all(self, sigint_timeout_s: float = 5.0, sigterm_timeout_s: float = 3.0) -> Dict[str, Optional[int]]:
        """Stop every child: SIGINT to all at once, then escalate per process."""
        for process in self.processes:
            if process.running():
                try:
                    os.kill(process.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + sigint_timeout_s
        for process in self.processes:
            remaining = max(0.0, deadline - time.monotonic())
            try:
                process.popen.wait(timeout=remaining)
            except subprocess.TimeoutExpired:
                pass
        statuses = {}
        for process in self.processes:
            statuses[process.name] = self.stop(process, 0.0, sigterm_timeout_s) \
                if process.running() else process.popen.poll()
        return statuses


# ----------------------------------------------------------------------------- supervision

STARTUP_REFUSED_STATUS = 2
"""A node's exit status when its start-up refused a parameter (ros/runtime.py)."""


@dataclass(frozen=True)
class RespawnPolicy:
    """How a dead node is restarted: at most ``max_respawns`` times per node (0: never),
    the k-th restart (k = 0, 1, ...) after ``min(backoff_initial_s * backoff_factor**k,
    backoff_max_s)`` seconds."""

    max_respawns: int = integer(3, 'restarts of a node that died', lo=0, hi=100)
    # 2 s: a restarted node's start-up (imports, ~1 s of CPU) must not compete with the
    # advisor while it declares the death STALE (within 2 s: stale_after_s + check_period_s).
    # Restarted after 1 s, the motion source's STALE came 1.80-2.04 s after its SIGKILL (9
    # runs), after 3 s at 1.80 s in 5 of 5 (test/test_graph_respawn.py).
    backoff_initial_s: float = num(2.0, 's', 'wait before the first restart', lo=0.0, hi=600.0)
    backoff_factor: float = num(2.0, '-', 'growth of the wait per restart', lo=1.0, hi=10.0)
    backoff_max_s: float = num(16.0, 's', 'longest wait before a restart', lo=0.0, hi=600.0)

    def __post_init__(self) -> None:
        for name in ('max_respawns', 'backoff_initial_s', 'backoff_factor', 'backoff_max_s'):
            check_setting(RespawnPolicy, name, getattr(self, name), 'respawn policy')

    def delay_s(self, respawns_done: int) -> float:
        return float(min(self.backoff_initial_s * self.backoff_factor ** respawns_done, self.backoff_max_s))


def describe_exit(returncode: Optional[int]) -> str:
    """'status 1' or 'killed by SIGKILL' (Popen gives -N for a signal N)."""
    if returncode is None:
        return 'running'
    if returncode < 0:
        try:
            return f'killed by {signal.Signals(-returncode).name}'
        except ValueError:
            return f'killed by signal {-returncode}'
    return f'status {returncode}'


@dataclass(frozen=True)
class WatchEvent:
    """What :meth:`RespawnWatch.poll` saw: ``kind`` is 'died' (a restart is scheduled in
    ``delay_s``), 'restarted' (``process`` is the new one), or 'gave_up' (no more restarts)."""

    kind: str
    name: str
    pid: int
    message: str
    process: Optional[ManagedProcess] = None
    delay_s: float = 0.0


class RespawnWatch:
    """Watches ``names`` of ``supervisor``: a dead one is restarted per ``policy``.

    Call :meth:`poll` often (the graph command does, every 0.1 s); it never blocks: a
    restart waits for its backoff between polls, so other deaths are seen meanwhile.
    Processes not in ``names`` are not watched (the caller decides what their exit means).
    ``restart_commands`` maps a name to a function giving the command of its next restart
    from the dead process (the recorder's next bag folder); the others restart as they were.
    """

    def __init__(self, supervisor: Supervisor, names: Sequence[str], policy: RespawnPolicy,
                 clock=time.monotonic,
                 restart_commands: Optional[Mapping[str, Callable[[ManagedProcess], List[str]]]] = None) -> None:
        self.supervisor = supervisor
        self.restart_commands = dict(restart_commands or {})
        self.names = set(names)
        self.policy = policy
        self._clock = clock
        self._due: Dict[str, float] = {}          # name -> monotonic time of its restart
        self._given_up: Dict[str, str] = {}       # name -> why
        self.restarts: Dict[str, int] = {name: 0 for name in names}

    @property
    def given_up(self) -> Dict[str, str]:
        return dict(self._given_up)

    def poll(self) -> List[WatchEvent]:
        events: List[WatchEvent] = []
        now = self._clock()
        for process in list(self.supervisor.processes):
            name = process.name
            if name not in self.names or name in self._given_up or process.running():
                continue
            how = describe_exit(process.popen.returncode)
            if name not in self._due:
                if process.popen.returncode == STARTUP_REFUSED_STATUS:
                    why = (f'node {name} (pid {process.pid}) exited with {how}: its start-up refused a '
                           'parameter; not restarted (the same command would fail again)')
                elif process.respawns >= self.policy.max_respawns:
                    why = (f'node {name} (pid {process.pid}) died ({how}) after {process.respawns} '
                           f'respawn(s): respawns exhausted (max {self.policy.max_respawns})')
                else:
                    delay = self.policy.delay_s(process.respawns)
                    self._due[name] = now + delay
                    events.append(WatchEvent('died', name, process.pid,
                                             f'node {name} (pid {process.pid}) died ({how}); restarting in '
                                             f'{delay:g} s (respawn {process.respawns + 1} of '
                                             f'{self.policy.max_respawns})', process, delay))
                    continue
                self._given_up[name] = why
                events.append(WatchEvent('gave_up', name, process.pid, why, process))
            elif now >= self._due[name]:
                del self._due[name]
                make_command = self.restart_commands.get(name)
                fresh = self.supervisor.restart(process, make_command(process) if make_command else None)
                self.restarts[name] = fresh.respawns
                events.append(WatchEvent('restarted', name, fresh.pid,
                                         f'restarted {name} (pid {fresh.pid}), respawn {fresh.respawns} of '
                                         f'{self.policy.max_respawns}', fresh))
        return events
