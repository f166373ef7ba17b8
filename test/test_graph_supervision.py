"""Supervision of the node graph without ROS (rescue_craft_sim.supervisor.graph.RespawnWatch).

Small Python child processes stand in for nodes: a dead one is restarted from its recorded
argv (quotes intact), with exponential backoff and a bound; a start-up refusal (status 2)
is not restarted; an unwatched process is left to the caller. Every child is stopped by
its PID at the end.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from rescue_craft_sim.supervisor.graph import (RespawnPolicy, RespawnWatch, Supervisor, describe_exit, next_bag_folder,
                                               with_parameter)

SLEEPER = [sys.executable, '-c', 'import time; time.sleep(60)']


def run_until(watch: RespawnWatch, condition, timeout_s: float = 20.0) -> list:
    events = []
    deadline = time.monotonic() + timeout_s
    while not condition(events):
        assert time.monotonic() < deadline, [e.message for e in events]
        events += watch.poll()
        time.sleep(0.01)
    return events


@pytest.fixture
def supervisor():
    sup = Supervisor(dict(os.environ))
    yield sup
    sup.stop_all(sigint_timeout_s=2.0, sigterm_timeout_s=2.0)


def test_policy_backoff_doubles_up_to_its_cap_and_is_validated():
    policy = RespawnPolicy(max_respawns=5, backoff_initial_s=1.0, backoff_factor=2.0, backoff_max_s=5.0)
    assert [policy.delay_s(k) for k in range(5)] == [1.0, 2.0, 4.0, 5.0, 5.0]
    for bad in ({'max_respawns': -1}, {'max_respawns': 2.5}, {'backoff_initial_s': -1.0},
                {'backoff_factor': 0.5}, {'max_respawns': True}):
        with pytest.raises(ValueError):
            RespawnPolicy(**bad)
    assert describe_exit(-signal.SIGKILL) == 'killed by SIGKILL' and describe_exit(3) == 'status 3'


def test_a_killed_node_is_restarted_from_its_recorded_argv(supervisor, tmp_path):
    record = tmp_path / 'argv.txt'
    # Writes its argv, then sleeps: the quoted -p value must arrive as it was first given.
    command = [sys.executable, '-c',
               f'import sys, time; open({str(record)!r}, "a").write(repr(sys.argv[1:]) + "\\n"); time.sleep(60)',
               '-p', "sea_state:='5'"]
    first = supervisor.start('fpso_motion', command)
    other = supervisor.start('launch_advisor', SLEEPER)
    watch = RespawnWatch(supervisor, ['fpso_motion', 'launch_advisor'],
                         RespawnPolicy(max_respawns=3, backoff_initial_s=0.2))
    deadline = time.monotonic() + 20
    while not record.exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    os.kill(first.pid, signal.SIGKILL)
    events = run_until(watch, lambda ev: any(e.kind == 'restarted' for e in ev))
    died, restarted = events[0], events[-1]
    assert died.kind == 'died' and 'killed by SIGKILL' in died.message and 'respawn 1 of 3' in died.message
    assert died.delay_s == pytest.approx(0.2)
    assert restarted.pid != first.pid and supervisor.find('fpso_motion') is restarted.process
    assert restarted.process.respawns == 1 and restarted.process.command == command
    assert other.running(), 'a death elsewhere must not touch the other nodes'
    deadline = time.monotonic() + 20
    while len(record.read_text().splitlines()) < 2 and time.monotonic() < deadline:
        time.sleep(0.01)
    assert record.read_text().splitlines() == [repr(['-p', "sea_state:='5'"])] * 2
    assert not watch.given_up


def test_respawns_are_bounded_with_growing_backoff_then_given_up(supervisor):
    supervisor.start('launch_dynamics', [sys.executable, '-c', 'raise SystemExit(1)'])
    watch = RespawnWatch(supervisor, ['launch_dynamics'],
                         RespawnPolicy(max_respawns=2, backoff_initial_s=0.1, backoff_factor=3.0))
    events = run_until(watch, lambda ev: any(e.kind == 'gave_up' for e in ev))
    assert [e.kind for e in events] == ['died', 'restarted', 'died', 'restarted', 'gave_up']
    assert [e.delay_s for e in events if e.kind == 'died'] == pytest.approx([0.1, 0.3])
    assert 'respawns exhausted (max 2)' in watch.given_up['launch_dynamics']
    assert 'status 1' in events[-1].message
    assert watch.poll() == []  # given up is final: no more events, no more restarts


def test_a_startup_refusal_is_not_restarted(supervisor):
    supervisor.start('limit_monitor', [sys.executable, '-c', 'raise SystemExit(2)'])
    watch = RespawnWatch(supervisor, ['limit_monitor'], RespawnPolicy(max_respawns=3, backoff_initial_s=0.0))
    events = run_until(watch, lambda ev: bool(ev))
    assert [e.kind for e in events] == ['gave_up']
    assert 'refused a parameter' in events[0].message


def test_unwatched_processes_are_left_alone(supervisor):
    supervisor.start('graph_driver', [sys.executable, '-c', 'raise SystemExit(0)'])
    watch = RespawnWatch(supervisor, ['fpso_motion'], RespawnPolicy())
    deadline = time.monotonic() + 20
    while supervisor.find('graph_driver').running() and time.monotonic() < deadline:
        time.sleep(0.01)
    assert watch.poll() == [] and len(supervisor.processes) == 1


def test_zero_respawns_gives_up_on_the_first_death(supervisor):
    process = supervisor.start('fpso_motion', SLEEPER)
    watch = RespawnWatch(supervisor, ['fpso_motion'], RespawnPolicy(max_respawns=0))
    os.kill(process.pid, signal.SIGKILL)
    events = run_until(watch, lambda ev: bool(ev))
    assert [e.kind for e in events] == ['gave_up'] and 'max 0' in events[0].message


def test_a_killed_recorder_restarts_into_the_next_free_bag_folder(supervisor, tmp_path):
    first = tmp_path / 'session'
    (tmp_path / 'session.restart1').mkdir()          # taken: the next one is restart2
    argv = SLEEPER + ['--ros-args', '-p', f"output:='{first}'", '-p', 'storage:=mcap']
    process = supervisor.start('bag_recorder', argv)

    def next_command(dead):
        return with_parameter(dead.command, 'output', str(next_bag_folder(first)))

    watch = RespawnWatch(supervisor, ['bag_recorder'], RespawnPolicy(max_respawns=2, backoff_initial_s=0.0),
                         restart_commands={'bag_recorder': next_command})
    os.kill(process.pid, signal.SIGKILL)
    events = run_until(watch, lambda evs: any(e.kind == 'restarted' for e in evs))
    fresh = [e for e in events if e.kind == 'restarted'][0].process
    assert f"output:='{tmp_path / 'session.restart2'}'" in fresh.command
    assert fresh.command.count('-p') == 2 and fresh.running()
    assert with_parameter(SLEEPER, 'output', 'x')[-3:] == ['--ros-args', '-p', "output:='x'"]


SUPERVISOR_KILLED = r'''
import sys, time
from rescue_craft_sim.supervisor.graph import Supervisor
child = [sys.executable, '-c', 'from rescue_craft_sim.supervisor.graph import end_with_parent; import time; '
         'end_with_parent(); print("tied", flush=True); time.sleep(60)']
process = Supervisor({**__import__('os').environ}).start('node', child)
print(process.pid, flush=True)
time.sleep(60)
'''


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f'/proc/{pid}/stat') as stat:   # a zombie waiting for its reaper counts as ended
        return stat.read().split(') ')[-1].split()[0] != 'Z'


def test_a_node_ends_when_its_supervisor_is_killed():
    """A graph killed with SIGKILL (or a test runner stopped mid-test) left its nodes running on
    their ROS domain, and the next graph there saw "3 publishers on /fpso/odom". A child of the
    Supervisor asks the kernel for SIGTERM when it ends (end_with_parent, as run_node does)."""
    supervisor = subprocess.Popen([sys.executable, '-c', SUPERVISOR_KILLED], stdout=subprocess.PIPE, text=True)
    try:
        child_pid = int(supervisor.stdout.readline())
        deadline = time.monotonic() + 20.0
        while not os.path.exists(f'/proc/{child_pid}') and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(1.0)   # the child has imported and tied itself
        assert _alive(child_pid)
        supervisor.kill()
        supervisor.wait(timeout=10)
        deadline = time.monotonic() + 10.0
        while _alive(child_pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not _alive(child_pid), 'the child outlived its supervisor'
    finally:
        if supervisor.poll() is None:
            supervisor.kill()
        try:
            os.kill(child_pid, signal.SIGKILL)
        except (ProcessLookupError, UnboundLocalError):
            pass
