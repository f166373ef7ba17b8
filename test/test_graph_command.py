"""``rescue-craft-sim graph`` as a user runs it (ROS_DOMAIN_ID 47 and 48).

- it starts every node as its own process, runs on simulated time faster than real
  time, triggers the launch, prints the advisory when it changes and ends after the
  duration with every child gone;
- Ctrl-C (SIGINT to the command) is forwarded: every child ends cleanly, no traceback;
- bad options are clear errors.
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip('rclpy')

from rescue_craft_sim.supervisor.graph import graph_environment  # noqa: E402

COMMAND = [sys.executable, '-m', 'rescue_craft_sim.cli', 'graph']
# Predictions stay small so the test is about the graph, not the ensemble.
SMALL_ADVISOR = ['--node-param', 'launch_advisor:n_runs:=4', '--node-param', 'launch_advisor:workers:=1']


def child_pids(text: str) -> dict:
    return {name: int(pid) for name, pid in re.findall(r'started (\w+) \(pid (\d+)\)', text)}


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie is gone for our purpose; the command reaps its children itself.
    try:
        return Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0] != 'Z'
    except FileNotFoundError:
        return False


def run_graph(args, domain_id):
    env = graph_environment(domain_id)
    return subprocess.Popen(COMMAND + args + ['--domain-id', str(domain_id)], env=env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)


def test_sim_time_session_runs_faster_than_real_time_and_ends_cleanly():
    duration_s = 60.0
    process = run_graph(['--sim-time', '--rate-factor', '10', '--duration', str(duration_s),
                         '--trigger-at', '5', '--sea-state', '3'] + SMALL_ADVISOR, 47)
    try:
        out, err = process.communicate(timeout=240)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 0, out + err
    assert 'Traceback' not in err, err
    pids = child_pids(out)
    assert set(pids) == {'fpso_motion', 'launch_dynamics', 'limit_monitor', 'launch_advisor', 'scene', 'graph_driver'}
    assert not [name for name, pid in pids.items() if alive(pid)]
    assert 'simulated time x10' in out
    assert 'launch/start: accepted' in out, out
    assert re.search(r'ADVISORY (GO|CAUTION|NO-GO|STALE)', out), out
    assert 'launch phase: lowering' in out
    assert 'duration reached' in out and 'all nodes stopped' in out


def test_ctrl_c_is_forwarded_and_every_child_stops_cleanly():
    process = run_graph(['--duration', '600'] + SMALL_ADVISOR, 48)
    seen = ''
    try:
        deadline = time.monotonic() + 120
        while 'graph started' not in seen and time.monotonic() < deadline:
            line = process.stdout.readline()
            if not line:
                break
            seen += line
        assert 'graph started' in seen, seen + process.stderr.read()
        pids = child_pids(seen)
        assert set(pids) == {'fpso_motion', 'launch_dynamics', 'limit_monitor', 'launch_advisor', 'scene',
                             'graph_driver'}
        os.kill(process.pid, signal.SIGINT)   # what a terminal's Ctrl-C sends
        out, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 0, seen + out + err
    assert 'interrupted, stopping the nodes' in err
    assert 'exit statuses' not in err, err  # every child ended with status 0
    assert 'Traceback' not in err, err
    assert not [name for name, pid in pids.items() if alive(pid)]


@pytest.mark.parametrize('args, message', [
    (['--sea-state', '12'], 'unknown sea state'),
    (['--duration', '-3'], '--duration'),
    (['--node-param', 'nonsense'], '--node-param'),
    (['--record-timeout', '-1'], '--record-timeout: graph_driver parameter recorder_timeout_s = -1.0 must be >= 0'),
    (['--record-timeout', 'nan'], '--record-timeout: graph_driver parameter recorder_timeout_s must be finite'),
    (['--alerts', 'bridge.local:60010'], "--alerts 'bridge.local:60010': 'bridge.local' is not an IPv4 address"),
    (['--alerts', '127.0.0.1:70000'], "port '70000' must be 1..65535"),
    (['--alerts', '127.0.0.1'], 'expected HOST:PORT'),
    (['--alerts', '127.0.0.1:60010', '--node-param', 'bridge_alerts:framing:=nmea'], '--node-param '
     'bridge_alerts:framing:=nmea: bridge_alerts'),
])
def test_bad_options_are_clear_errors(args, message):
    result = subprocess.run(COMMAND + args, env=graph_environment(48), text=True, capture_output=True,
                            timeout=120)
    assert result.returncode == 2
    assert message in result.stderr


def test_record_refuses_an_existing_folder(tmp_path):
    result = subprocess.run(COMMAND + ['--record', str(tmp_path)], env=graph_environment(48), text=True,
                            capture_output=True, timeout=120)
    assert result.returncode == 2
    assert 'already exists' in result.stderr
