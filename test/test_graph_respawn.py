"""``rescue-craft-sim graph`` supervision over real DDS (ROS_DOMAIN_ID 102, wall time).

The motion source is SIGKILLed under ``graph``: the other nodes keep running, the advisory
goes STALE within 2 s (the advisor's staleness rule), graph says it restarts the node, and
after the restart a fresh advisory (a prediction stamped after the restart) arrives. A
second death with ``--max-respawns 1`` ends the graph with status 1 and a clear message,
every child gone.
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import List, Tuple

import pytest

pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 102
STARTED = re.compile(r'started (\w+) \(pid (\d+)\)')


def alive(pid: int) -> bool:
    try:
        return Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0] != 'Z'
    except FileNotFoundError:
        return False


def test_a_killed_motion_source_is_restarted_and_the_advisory_recovers():
    with GraphUnderTest(DOMAIN_ID) as g:
        advisories: List[Tuple[float, DiagnosticStatus]] = []
        g.node.create_subscription(DiagnosticStatus, 'advisory',
                                   lambda msg: advisories.append((time.monotonic(), msg)), qos.LATCHED)
        command = [sys.executable, '-m', 'rescue_craft_sim.cli', 'graph', '--duration', '900',
                   '--trigger-at', '-1', '--sea-state', '3', '--runs', '4', '--max-respawns', '1',
                   '--respawn-backoff', '2', '--domain-id', str(DOMAIN_ID),
                   '--node-param', 'launch_advisor:workers:=1', '--node-param', 'launch_advisor:period_s:=10.0']
        graph = g.supervisor.start('graph', command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        lines: List[Tuple[float, str]] = []

        def read() -> None:
            for raw in graph.popen.stdout:
                lines.append((time.monotonic(), raw.decode(errors='replace').rstrip()))
        threading.Thread(target=read, daemon=True).start()

        def output() -> str:
            return '\n'.join(line for _, line in lines)

        def pids() -> dict:
            found = {}
            for _, line in lines:
                for name, pid in STARTED.findall(line):
                    found[name] = int(pid)
            return found

        def level(msg: DiagnosticStatus) -> str:
            return conversions.level_name(msg.level)

        def spin_until(condition, timeout_s: float, what: str) -> None:
            deadline = time.monotonic() + timeout_s
            while not condition():
                assert time.monotonic() < deadline, f'timed out waiting for {what}:\n{output()}'
                g.executor.spin_once(timeout_sec=0.02)

        spin_until(lambda: any(level(m) != 'STALE' for _, m in advisories), 240.0, 'a first prediction')
        before = pids()
        assert set(before) >= {'fpso_motion', 'launch_dynamics', 'limit_monitor', 'launch_advisor'}

        killed_at = time.monotonic()
        os.kill(before['fpso_motion'], signal.SIGKILL)
        spin_until(lambda: any(t > killed_at and level(m) == 'STALE' for t, m in advisories), 10.0,
                   'STALE after the kill')
        stale_after_s = min(t for t, m in advisories if t > killed_at and level(m) == 'STALE') - killed_at
        print(f'\nSTALE received {stale_after_s:.2f} s after the SIGKILL of fpso_motion')
        assert stale_after_s <= 2.0, f'STALE came {stale_after_s:.2f} s after the kill'
        assert not any(t > killed_at and level(m) == 'GO' for t, m in advisories
                       if t < killed_at + stale_after_s), 'a GO between the kill and the STALE'

        spin_until(lambda: 'restarted fpso_motion' in output(), 30.0, 'the restart')
        assert re.search(r'node fpso_motion \(pid \d+\) died \(killed by SIGKILL\); restarting in 2 s '
                         r'\(respawn 1 of 1\)', output()), output()
        restarted_at = next(t for t, line in lines if 'restarted fpso_motion' in line)
        after = pids()
        assert after['fpso_motion'] != before['fpso_motion']
        ros_restart_s = g.node.get_clock().now().nanoseconds * 1e-9 - (time.monotonic() - restarted_at)

        def fresh() -> bool:
            return any(t > restarted_at and level(m) != 'STALE'
                       and float(conversions.values_dict(m).get('stamp_s', 'nan')) > ros_restart_s
                       for t, m in advisories)
        spin_until(fresh, 120.0, 'a fresh advisory after the restart')
        for name in ('launch_dynamics', 'limit_monitor', 'launch_advisor'):
            assert after[name] == before[name] and alive(before[name]), f'{name} was disturbed'

        # A second death uses up --max-respawns 1: the graph ends, status 1, names the node.
        os.kill(after['fpso_motion'], signal.SIGKILL)
        status = graph.popen.wait(timeout=60)
        time.sleep(0.2)  # let the reader take the last lines
        assert status == 1, output()
        assert 'respawns exhausted (max 1)' in output() and 'stopping the graph' in output(), output()
        assert not [name for name, pid in after.items() if alive(pid)]
