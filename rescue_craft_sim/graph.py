"""Process supervisor of the node graph (pure: no rclpy).

Starts each node as its own process with the shipped params files, the localhost DDS
environment and the graph's ROS_DOMAIN_ID; stops them cleanly, one PID at a time:
SIGINT, then SIGTERM after a timeout, then SIGKILL. Used by ``rescue-craft-sim graph``,
the graph tests and scripts/bench_graph.py.
"""
from __future__ import annotations

import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, IO, List, Mapping, Optional, Sequence

from .config_io import config_dir

from .node_names import GRAPH_NODES  # noqa: F401 - the list lives in node_names
"""The node set, in start order (motion first: the others wait for it)."""

FASTDDS_PROFILE = 'fastdds_localhost.xml'


def graph_environment(domain_id: int, base: Optional[Mapping[str, str]] = None) -> Dict[str, str]:
    """The parent's environment plus what every ROS process of the graph needs.

    DDS stays on this machine (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, and
    ``ROS_LOCALHOST_ONLY`` unset, as Jazzy wants), its own ``ROS_DOMAIN_ID``, and the Fast
    DDS profile for quick discovery. The parent's variables are kept (the ROS wheels'
    bootstrap sets ``LD_LIBRARY_PATH`` that a child needs to import rclpy).
    """
    if not 0 <= int(domain_id) <= 232:
        raise ValueError(f'ROS_DOMAIN_ID = {domain_id} must be in 0..232')
    env = dict(os.environ if base is None else base)
    env.pop('ROS_LOCALHOST_ONLY', None)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['ROS_DOMAIN_ID'] = str(int(domain_id))
    env['FASTRTPS_DEFAULT_PROFILES_FILE'] = str(config_dir() / FASTDDS_PROFILE)
    env['PYTHONUNBUFFERED'] = '1'
    return env


def node_params_file(name: str) -> Path:
    """config/nodes/<name>.yaml (the node's shipped parameters)."""
    return config_dir() / 'nodes' / f'{name}.yaml'


def node_module_exists(name: str) -> bool:
    return importlib.util.find_spec(f'rescue_craft_sim.nodes.{name}') is not None


def node_executable(name: str) -> List[str]:
    """The console script next to this Python (the venv's bin/), else ``python -m``."""
    script = Path(sys.executable).parent / name
    if script.is_file() and os.access(script, os.X_OK):
        return [str(script)]
    found = shutil.which(name)
    if found and Path(found).parent == Path(sys.executable).parent:
        return [found]
    return [sys.executable, '-m', f'rescue_craft_sim.nodes.{name}']


def node_command(name: str, parameters: Optional[Mapping[str, object]] = None,
                 params_file: Optional[Path] = None, use_sim_time: bool = False,
                 log_level: Optional[str] = None, module_only: bool = False,
                 extra_ros_args: Sequence[str] = ()) -> List[str]:
    """Command line of one node: executable, then ``--ros-args`` with params file and overrides."""
    command = ([sys.executable, '-m', f'rescue_craft_sim.nodes.{name}'] if module_only
               else node_executable(name))
    ros_args: List[str] = []
    params_file = node_params_file(name) if params_file is None else params_file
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

    @property
    def pid(self) -> int:
        return self.popen.pid

    def running(self) -> bool:
        return self.popen.poll() is None


class Supervisor:
    """Owns child processes; stops them by PID (never by name)."""

    def __init__(self, env: Mapping[str, str]) -> None:
        self.env = dict(env)
        self.processes: List[ManagedProcess] = []

    def start(self, name: str, command: Sequence[str], stdout: Optional[IO] = None,
              stderr: Optional[IO] = None) -> ManagedProcess:
        # Own session: a terminal Ctrl-C reaches only the supervisor, which forwards it.
        popen = subprocess.Popen(list(command), env=self.env, stdout=stdout, stderr=stderr,
                                 start_new_session=True)
        process = ManagedProcess(name, popen, list(command))
        self.processes.append(process)
        return process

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
