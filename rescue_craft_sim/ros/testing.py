"""Helpers for driving the node graph from a test or a benchmark over real DDS.

:class:`GraphUnderTest` starts nodes as subprocesses (the parent's environment plus the
graph's, its own ROS_DOMAIN_ID), owns an rclpy context of its own on the same domain for
probes, and stops only the processes it started (by PID). Waiting is always a bounded
loop on a condition (matched publishers, a received message), never a bare sleep.
"""
from __future__ import annotations

import json
import os
import socket
import tempfile
import time
import urllib.request
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
import rclpy
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter, parameter_value_to_python

from rescue_craft_sim.supervisor.graph import Supervisor, graph_environment, node_command


class GraphUnderTest:
    """Node subprocesses + a probe node, on one ROS domain. Use as a context manager."""

    def __init__(self, domain_id: int, log_dir: Optional[Path] = None) -> None:
        self.domain_id = int(domain_id)
        self.env = graph_environment(self.domain_id)
        self.log_dir = Path(log_dir or tempfile.mkdtemp(prefix=f'rcs_graph_{domain_id}_'))
        self.supervisor = Supervisor(self.env)
        self._logs: List[Any] = []
        # The probe shares the children's discovery settings.
        for key in ('ROS_AUTOMATIC_DISCOVERY_RANGE', 'FASTRTPS_DEFAULT_PROFILES_FILE'):
            os.environ[key] = self.env[key]
        os.environ.pop('ROS_LOCALHOST_ONLY', None)
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=self.domain_id)
        self.node: Node = rclpy.create_node(f'probe_{os.getpid()}_{self.domain_id}', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    # processes ---------------------------------------------------------------------
    def start(self, name: str, parameters: Optional[Mapping[str, object]] = None,
              use_sim_time: bool = False, module: Optional[str] = None,
              params_file: Optional[Path] = None, node_name: Optional[str] = None):
        """Start node ``module`` (default ``name``) as process ``name``; output to log files."""
        extra = ['-r', f'__node:={node_name}'] if node_name else []
        command = node_command(module or name, parameters, params_file=params_file,
                               use_sim_time=use_sim_time, extra_ros_args=extra)
        out = open(self.log_dir / f'{name}.log', 'w')
        self._logs.append(out)
        return self.supervisor.start(name, command, stdout=out, stderr=out)

    def log(self, name: str) -> str:
        return (self.log_dir / f'{name}.log').read_text()

    def close(self) -> Dict[str, Optional[int]]:
        statuses = self.supervisor.stop_all()
        for stream in self._logs:
            stream.close()
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
        return statuses

    def __enter__(self) -> 'GraphUnderTest':
        return self

    def __exit__(self, *_exc) -> None:
        self.close()

    # waiting -------------------------------------------------------------------------
    def spin_until(self, condition: Callable[[], bool], timeout_s: float, what: str = 'condition') -> None:
        """Spin the probe until ``condition()`` holds; AssertionError after ``timeout_s``."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            dead = self.supervisor.exited()
            if time.monotonic() > deadline:
                logs = {p.name: self.log(p.name)[-2000:] for p in self.supervisor.processes}
                raise AssertionError(f'timed out after {timeout_s} s waiting for {what}; '
                                     f'exited: {[p.name for p in dead]}; logs: {logs}')
            self.executor.spin_once(timeout_sec=0.05)

    def spin_for(self, duration_s: float) -> None:
        """Keep processing callbacks for ``duration_s`` (to collect a window of messages)."""
        deadline = time.monotonic() + duration_s
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.02)

    def wait_for_publisher(self, topic: str, count: int = 1, timeout_s: float = 20.0) -> None:
        self.spin_until(lambda: self.node.count_publishers(topic) >= count, timeout_s,
                        f'{count} publisher(s) on {topic}')

    def wait_for_subscriber(self, topic: str, count: int = 1, timeout_s: float = 20.0) -> None:
        self.spin_until(lambda: self.node.count_subscribers(topic) >= count, timeout_s,
                        f'{count} subscriber(s) on {topic}')

    def collect(self, msg_type, topic: str, qos) -> List[Any]:
        """Subscribe; the returned list fills as messages arrive (while spinning)."""
        received: List[Any] = []
        self.node.create_subscription(msg_type, topic, received.append, qos)
        return received

    def call(self, srv_type, name: str, request=None, timeout_s: float = 20.0):
        client = self.node.create_client(srv_type, name)
        self.spin_until(client.service_is_ready, timeout_s, f'service {name}')
        future = client.call_async(request or srv_type.Request())
        self.spin_until(future.done, timeout_s, f'reply of {name}')
        return future.result()

    def set_parameters(self, node_name: str, values: Mapping[str, Any], timeout_s: float = 20.0):
        """Set parameters of ``node_name`` through its parameter service; the results list."""
        request = SetParameters.Request()
        request.parameters = [Parameter(key, value=value).to_parameter_msg()
                              for key, value in values.items()]
        return self.call(SetParameters, f'/{node_name}/set_parameters', request, timeout_s).results

    def get_parameters(self, node_name: str, names: Sequence[str], timeout_s: float = 20.0) -> List[Any]:
        request = GetParameters.Request(names=list(names))
        reply = self.call(GetParameters, f'/{node_name}/get_parameters', request, timeout_s)
        return [parameter_value_to_python(value) for value in reply.values]


def advisor_listeners(graph: GraphUnderTest, follow_up: str = '') -> Tuple[List[Any], List[Any]]:
    """(advisories, what follows them) the advisor publishes, each item (monotonic arrival s,
    message), filling while the probe spins (each on the QoS its topic is published with);
    ``follow_up`` the topic after the advisory (default ``lee_advice``; ``recovery_advisory``)."""
    # lazy: the message modules load with the probe, not with this module
    from diagnostic_msgs.msg import DiagnosticStatus

    from rescue_craft_sim.ros import qos
    from rescue_craft_sim.settings import topics
    advisories: List[Any] = []
    follow_ups: List[Any] = []
    graph.node.create_subscription(DiagnosticStatus, topics.ADVISORY,
                                   lambda m: advisories.append((time.monotonic(), m)), qos.advisory_qos())
    graph.node.create_subscription(DiagnosticStatus, follow_up or topics.LEE_ADVICE,
                                   lambda m: follow_ups.append((time.monotonic(), m)), qos.LATCHED)
    return advisories, follow_ups


def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago (for a bridge display under test)."""
    with socket.socket() as probe:
        probe.bind(('127.0.0.1', 0))
        return int(probe.getsockname()[1])


def http_json(url: str, timeout_s: float = 2.0) -> Optional[Any]:
    """The JSON at ``url`` (a bridge display's ``/api/state``), or None if it cannot be had."""
    try:
        with urllib.request.urlopen(url, timeout=timeout_s) as reply:
            return json.loads(reply.read())
    except (OSError, ValueError):
        return None


def write_test_rao(folder: Path) -> Path:
    """A small RAO table for tests (single-DoF oscillators; roll peaks at 0.48 rad/s), so the
    node tests do not depend on the shipped default table. Returns its path."""
    omega = np.linspace(0.1, 3.2, 80)
    lines = ['# test table: single-DoF oscillators, not a real hull',
             'omega_rad_s sway_amp_m_per_m sway_phase_deg heave_amp_m_per_m heave_phase_deg '
             'roll_amp_deg_per_m roll_phase_deg']
    for w in omega:
        def oscillator(natural, damping, static):
            h = static / complex(1.0 - (w / natural) ** 2, 2.0 * damping * w / natural)
            return abs(h), float(np.degrees(np.angle(h)))
        sway = (0.9 * np.exp(-w), 90.0)
        heave = oscillator(0.55, 0.15, 1.0)
        roll = oscillator(0.48, 0.08, 0.5 * w / 0.48)
        lines.append(f'{w:.4f} {sway[0]:.5g} {sway[1]:.5g} {heave[0]:.5g} {heave[1]:.5g} '
                     f'{roll[0]:.5g} {roll[1]:.5g}')
    path = Path(folder) / 'test_table.rao'
    path.write_text('\n'.join(lines) + '\n')
    return path


class StillFpso:
    """A still FPSO (zero motion, every sample fresh) and, with ``heading_deg``, its gyro on
    ``fpso/heading``: what a test or benchmark of the advisor feeds it, one sample per step."""

    def __init__(self, graph: GraphUnderTest, heading_deg: Optional[float] = None) -> None:
        # lazy: the message modules load with the probe, not with this module
        from geometry_msgs.msg import AccelStamped, QuaternionStamped
        from nav_msgs.msg import Odometry

        from rescue_craft_sim.ros import conversions, qos
        from rescue_craft_sim.settings import topics
        from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
        from rescue_craft_sim.vessel.ship_frame import heading_quaternion
        self.graph = graph
        self._conversions = conversions
        self._cog_z_m = load_fpso_geometry().cog_z_m
        self._odom = graph.node.create_publisher(Odometry, topics.FPSO_ODOM, qos.SENSOR)
        self._accel = graph.node.create_publisher(AccelStamped, topics.FPSO_ACCEL, qos.SENSOR)
        self._heading = None
        if heading_deg is not None:
            self._heading = graph.node.create_publisher(QuaternionStamped, topics.FPSO_HEADING, qos.SENSOR)
            self._heading_msg = QuaternionStamped()
            self._heading_msg.header.frame_id = 'world'
            q = self._heading_msg.quaternion
            q.x, q.y, q.z, q.w = heading_quaternion(heading_deg)

    def turn(self, heading_deg: float) -> None:
        """The gyro says ``heading_deg`` from the next step on (made with a heading only)."""
        # lazy: as in __init__, the helpers load with the probe, not with this module
        from rescue_craft_sim.vessel.ship_frame import heading_quaternion
        assert self._heading is not None, 'a StillFpso made without a heading has no gyro'
        q = self._heading_msg.quaternion
        q.x, q.y, q.z, q.w = heading_quaternion(heading_deg)

    def step(self, step_s: float = 0.02) -> None:
        """One sample stamped now, then spin ``step_s``."""
        t_s = self.graph.node.get_clock().now().nanoseconds * 1e-9
        odom, accel = self._conversions.fpso_motion_to_messages(t_s, (0.0,) * 3, (0.0,) * 3, (0.0,) * 3,
                                                                self._cog_z_m)
        self._odom.publish(odom)
        self._accel.publish(accel)
        if self._heading is not None:
            self._heading_msg.header.stamp = self._conversions.s_to_stamp(t_s)
            self._heading.publish(self._heading_msg)
        self.graph.spin_for(step_s)

    def until(self, condition: Callable[[], bool], timeout_s: float, what: str) -> None:
        """Feed samples until ``condition()`` holds (an AssertionError after ``timeout_s``)."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            assert time.monotonic() < deadline, f'timed out after {timeout_s} s waiting for {what}'
            self.step()


def first_judged_after_advisory(graph: GraphUnderTest, parameters: Mapping[str, Any], topic: str,
                                timeout_s: float) -> Tuple[float, Any, Any]:
    """Start launch_advisor with ``parameters``, feed it a still FPSO, and wait for the first
    judged (not STALE) status on ``topic`` (what follows the advisory: ``lee_advice``,
    ``recovery_advisory``). Returns (monotonic s of the first motion sample, the first judged
    advisory, the first judged ``topic`` status), each of the two as (monotonic s received,
    (level, reason, values)): the benchmarks' figures."""
    # lazy: the message modules load with the helper, not with this module
    from rescue_craft_sim.decision.levels import Level
    from rescue_craft_sim.ros import conversions
    from rescue_craft_sim.settings import topics
    graph.start('launch_advisor', dict(parameters))
    verdicts, follow_ups = advisor_listeners(graph, topic)
    fpso = StillFpso(graph)
    graph.wait_for_subscriber(topics.FPSO_ODOM)

    def judged(items: List[Any]) -> List[Any]:
        read = [(t, conversions.status_to_advisory_fields(m)) for t, m in items]
        return [(t, f) for t, f in read if f[0] != Level.STALE]

    started = time.monotonic()
    fpso.until(lambda: bool(judged(follow_ups)), timeout_s, f'the first judged {topic}')
    return started, judged(verdicts)[0], judged(follow_ups)[0]
