"""The bridge console (``rescue-craft-sim-console``) over real DDS (ROS_DOMAIN_ID 101).

The advisory's publisher is a stand-in (test/advisory_standin.py) that follows the
contract of docs/ros_interface.md: ``qos.advisory_qos()``, a 1 Hz heartbeat and STALE on
an orderly shutdown (launch_advisor's side of it is the rules helper's; once it is on main,
these paths are the advisor's too). An already running console must show:

- the latched advisory at once when started after it was published;
- STALE (liveliness lost) within 3 s of a SIGKILL of the advisor;
- the advisor's own STALE on Ctrl-C (SIGINT);
- STALE (deadline missed) while a live advisor is silent, and the advisory again after;
- STALE (incompatible QoS) for a publisher that offers no deadline/liveliness.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip('rclpy')

from console_process import Console  # noqa: E402
from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from rescue_craft_sim.ros import qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 101
STANDIN = Path(__file__).resolve().parent / 'advisory_standin.py'


def start_standin(graph: GraphUnderTest, *args: str):
    log = open(graph.log_dir / 'standin.log', 'a')
    return graph.supervisor.start('standin', [sys.executable, str(STANDIN), *args], stdout=log,
                                  stderr=subprocess.STDOUT)


@pytest.fixture
def graph(tmp_path):
    with GraphUnderTest(DOMAIN_ID, log_dir=tmp_path) as g:
        yield g


def test_sigkill_of_the_advisor_shows_stale_within_3_s(graph):
    standin = start_standin(graph)
    graph.wait_for_publisher('advisory')
    console = Console(graph)  # started after the advisory: transient-local gives it at once
    console.wait_for('LAUNCH ADVISORY: GO', 60.0)
    killed_at = time.monotonic()
    os.kill(standin.pid, signal.SIGKILL)
    seen_at = console.wait_for('liveliness lost', 10.0, after=killed_at)
    print(f'\nliveliness lost shown {seen_at - killed_at:.2f} s after the SIGKILL')
    assert seen_at - killed_at <= 3.0, f'{seen_at - killed_at:.2f} s\n{console.text()}'
    assert 'GO' not in console.levels_after(killed_at), console.text()
    assert 'NOT VALID NOW): GO' in console.text()  # the last GO is shown as such, not as current


def test_a_restarted_advisor_counts_only_from_its_first_advisory(graph):
    """After liveliness lost, an advisor coming back is STALE until its own advisory arrives
    (the last advisory is the dead one's); then its GO is shown again."""
    standin = start_standin(graph)
    console = Console(graph)
    console.wait_for('LAUNCH ADVISORY: GO', 60.0)
    os.kill(standin.pid, signal.SIGKILL)
    lost_at = console.wait_for('liveliness lost', 10.0)
    standin.popen.wait(timeout=10)
    start_standin(graph)
    back_at = console.wait_for('LAUNCH ADVISORY: GO', 60.0, after=lost_at)
    between = [line for at, line in console.lines if lost_at <= at < back_at and line.startswith('LAUNCH')]
    assert all('STALE' in line for line in between), console.text()


def test_ctrl_c_of_the_advisor_shows_its_stale(graph):
    standin = start_standin(graph)
    console = Console(graph)
    console.wait_for('LAUNCH ADVISORY: GO', 60.0)
    stopped_at = time.monotonic()
    os.kill(standin.pid, signal.SIGINT)
    seen_at = console.wait_for('STALE: advisor shutting down', 10.0, after=stopped_at)
    print(f'\nshutdown STALE shown {seen_at - stopped_at:.2f} s after the SIGINT')
    assert seen_at - stopped_at <= 3.0, f'{seen_at - stopped_at:.2f} s\n{console.text()}'
    assert standin.popen.wait(timeout=10) == 0
    console.wait_for('liveliness lost', 10.0, after=stopped_at)  # and then: no advisor at all
    assert 'GO' not in console.levels_after(stopped_at), console.text()


def test_a_silent_advisor_misses_the_deadline_and_recovers(graph):
    start_standin(graph, '--pause-at-s', '6', '--pause-s', '5')
    console = Console(graph)
    first_go = console.wait_for('LAUNCH ADVISORY: GO', 60.0)
    missed_at = console.wait_for('deadline missed', 20.0, after=first_go)
    back_at = console.wait_for('LAUNCH ADVISORY: GO', 20.0, after=missed_at)
    assert back_at > missed_at
    assert 'liveliness lost' not in console.text()  # alive all along, only silent


def test_a_publisher_without_the_contract_is_shown_as_stale(graph):
    publisher = graph.node.create_publisher(DiagnosticStatus, 'advisory', qos.LATCHED)  # no deadline
    publisher.publish(DiagnosticStatus(level=DiagnosticStatus.OK, name='launch_advisor', message='GO: legacy'))
    console = Console(graph)
    graph.spin_until(lambda: any('incompatible QoS' in line for _, line in console.lines), 60.0,
                     'the console to report the incompatible publisher')
    assert 'LAUNCH ADVISORY: GO' not in console.text()
