"""Two graphs in one ROS domain (140), one per namespace and davit side.

``rescue-craft-sim graph --namespace port --launch-side port`` and ``--namespace starboard
--launch-side starboard`` (different designs, so that every advisory tells which graph it
came from) run side by side on simulated time, each launching at 5 s, each with its own ``/NS/clock``: their topics
are distinct, the status names on the shared ``/diagnostics`` are distinct (the nodes' fully
qualified names), each ``advisory`` comes from its own graph's advisor, and the starboard
davit's nock and craft are published at negative y (REP-103: y to port), the port ones at +y.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402

from rescue_craft_sim.supervisor.graph import namespace_args  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 140
GRAPHS = {'port': 'conventional', 'starboard': 'concept'}   # namespace (= side) -> design
NODES = ('fpso_motion', 'launch_dynamics', 'limit_monitor', 'launch_advisor')
SMALL_ADVISOR = ['--node-param', 'launch_advisor:n_runs:=4', '--node-param', 'launch_advisor:workers:=1']


def start_graph(namespace: str, design: str, env) -> subprocess.Popen:
    command = [sys.executable, '-m', 'rescue_craft_sim.cli', 'graph', '--namespace', namespace,
               '--launch-side', namespace, '--design', design, '--sea-state', '3', '--sim-time',
               '--rate-factor', '2', '--duration', '60', '--trigger-at', '5', '--domain-id',
               str(DOMAIN_ID)] + SMALL_ADVISOR
    return subprocess.Popen(command, env=env, text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)


def test_namespace_arguments_and_bad_names():
    assert namespace_args('') == [] and namespace_args('/') == []
    assert namespace_args('/port/') == ['-r', '__ns:=/port', '-r', '/clock:=/port/clock',
                                        '-r', '/sim_progress:=/port/sim_progress']
    with pytest.raises(ValueError, match='--namespace'):
        namespace_args('9lives')
    with pytest.raises(ValueError, match='--namespace'):
        namespace_args('a b')


def test_two_graphs_in_two_namespaces_do_not_collide():
    with GraphUnderTest(DOMAIN_ID) as g:
        statuses = []
        g.node.create_subscription(DiagnosticArray, '/diagnostics',
                                   lambda m: statuses.extend(m.status), qos.DIAGNOSTICS)
        advisories = {ns: g.collect(DiagnosticStatus, f'/{ns}/advisory', qos.LATCHED) for ns in GRAPHS}
        nocks = {ns: g.collect(Odometry, f'/{ns}/nock/odom', qos.SENSOR) for ns in GRAPHS}
        crafts = {ns: g.collect(Odometry, f'/{ns}/craft/odom', qos.SENSOR) for ns in GRAPHS}
        processes = {ns: start_graph(ns, design, g.env) for ns, design in GRAPHS.items()}
        try:
            names = lambda: {s.name for s in statuses}  # noqa: E731
            wanted = {f'{ns}/{node}' for ns in GRAPHS for node in ('launch_dynamics', 'limit_monitor',
                                                                   'launch_advisor')}
            g.spin_until(lambda: wanted <= names() and all(advisories.values()) and all(
                len(n) > 20 for n in nocks.values()) and all(len(c) > 20 for c in crafts.values()),
                180.0, f'status names {sorted(wanted)}, motion and craft samples')
            topics = {name for name, _types in g.node.get_topic_names_and_types()}
        finally:
            for process in processes.values():
                if process.poll() is None:
                    os.kill(process.pid, signal.SIGINT)
            outputs = {}
            for ns, process in processes.items():
                try:
                    outputs[ns] = process.communicate(timeout=60)
                except subprocess.TimeoutExpired:
                    os.killpg(process.pid, signal.SIGKILL)
                    outputs[ns] = process.communicate()
    for ns in GRAPHS:
        out, err = outputs[ns]
        assert 'Traceback' not in err, err
        assert 'all nodes stopped' in out, out + err
        assert f'namespace /{ns}, {ns} davit' in out.splitlines()[0], out
        for topic in ('fpso/odom', 'craft/accel', 'advisory', 'sea_state', 'clock', 'sim_progress'):
            assert f'/{ns}/{topic}' in topics, (ns, topic, sorted(topics))
    # nothing outside the namespaces
    assert not {'/fpso/odom', '/advisory', '/clock', '/sim_progress'} & topics, sorted(topics)
    # status names: distinct per graph, nothing un-namespaced
    assert not {n for n in names() if n.split('/')[0] in NODES}, sorted(names())
    # each advisory from its own graph's advisor (its design, its status name)
    for ns, design in GRAPHS.items():
        for status in advisories[ns]:
            assert status.name == f'{ns}/launch_advisor'
            assert status.hardware_id == design and conversions.values_dict(status)['design'] == design
    # REP-103 on both sides: the port nock at +y (to port), the starboard nock at -y
    assert all(m.pose.pose.position.y > 30.0 for m in nocks['port'])
    assert all(m.pose.pose.position.y < -30.0 for m in nocks['starboard'])
    # and each graph's launch_dynamics maps its craft the same way (hanging below its nock)
    assert all(m.pose.pose.position.y > 25.0 for m in crafts['port'])
    assert all(m.pose.pose.position.y < -25.0 for m in crafts['starboard'])
