"""The warm worker (rescue_craft_sim/cli/warm_worker.py) changes how fast, never what.

A command served by the worker must print the same output (bar its own wall time), write
the same files relative to the caller's folder, exit with the same status, stop on Ctrl-C
like a process would, end when its caller is killed, and never serve a caller whose sources
or import-time environment differ from the worker's. Timing is in scripts/bench_startup.py.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, Iterator, List

import pytest

from rescue_craft_sim.cli import warm_worker

CLI = [sys.executable, '-m', 'rescue_craft_sim.cli']
SIMULATE = ['simulate', '--sea-state', '5', '--seed', '3', '--json']
# a launch that takes many seconds of wall time (the winch pays out at 1 mm/s)
SLOW_SIMULATE = ['simulate', '--sea-state', '5', '--seed', '1', '--set', 'winch.payout_speed_m_s=0.001',
                 '--set', 'sequence.max_duration_s=100000', '--json']


def run(args: List[str], env: Dict[str, str], cwd: Path | None = None, worker: bool = True,
        timeout: float = 120.0) -> subprocess.CompletedProcess:
    env = dict(env, RESCUE_CRAFT_SIM_WORKER='auto' if worker else 'off')
    return subprocess.run(CLI + args, env=env, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def status(env: Dict[str, str]) -> Dict:
    return json.loads(run(['worker', 'status', '--json'], env).stdout)


def wait_for(predicate, timeout_s: float = 15.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def start_worker(env: Dict[str, str]) -> int:
    started = run(['worker', 'start', '--json', '--idle-timeout', '300'], env)
    assert started.returncode == 0, started.stderr
    return int(json.loads(started.stdout)['pid'])


def end_worker(env: Dict[str, str], pid: int) -> None:
    run(['worker', 'stop'], env)
    if not wait_for(lambda: not Path(f'/proc/{pid}').exists(), 10.0):
        os.kill(pid, signal.SIGKILL)


@pytest.fixture(scope='module')
def worker_env(tmp_path_factory) -> Iterator[Dict[str, str]]:
    env = dict(os.environ, RESCUE_CRAFT_SIM_WORKER_DIR=str(tmp_path_factory.mktemp('worker') / 'sockets'))
    pid = start_worker(env)
    yield env
    end_worker(env, pid)


def without_wall_time(text: str) -> Dict:
    summary = json.loads(text)
    assert summary.pop('wall_time_s') > 0.0
    return summary


def test_simulate_in_the_worker_prints_what_its_own_process_prints(worker_env):
    served = status(worker_env)['served']
    warm, cold = run(SIMULATE, worker_env), run(SIMULATE, worker_env, worker=False)
    assert warm.returncode == cold.returncode == 0, (warm.stderr, cold.stderr)
    assert status(worker_env)['served'] == served + 1     # it did run in the worker
    assert without_wall_time(warm.stdout) == without_wall_time(cold.stdout)
    assert warm.stderr == cold.stderr


def test_motion_in_the_worker_prints_what_its_own_process_prints(worker_env):
    args = ['motion', '--sea-state', '4', '--duration', '30', '--json']
    warm, cold = run(args, worker_env), run(args, worker_env, worker=False)
    assert warm.returncode == cold.returncode == 0, (warm.stderr, cold.stderr)
    assert without_wall_time(warm.stdout) == without_wall_time(cold.stdout)


@pytest.mark.parametrize('args, code', [
    (['simulate', '--sea-state', '99'], 2),                      # argparse/usage-level error
    (['simulate', '--sea-state', '5', '--set', 'winch.payout_speed_m_s=-1'], 2),   # parameter error
    (['simulate', '--help'], 0),
])
def test_status_and_messages_are_the_same(worker_env, args, code):
    warm, cold = run(args, worker_env), run(args, worker_env, worker=False)
    assert warm.returncode == cold.returncode == code
    assert (warm.stdout, warm.stderr) == (cold.stdout, cold.stderr)


def test_files_are_written_relative_to_the_callers_folder(worker_env, tmp_path):
    (tmp_path / 'warm').mkdir()
    (tmp_path / 'cold').mkdir()
    args = SIMULATE + ['--out', 'series.csv']
    assert run(args, worker_env, cwd=tmp_path / 'warm').returncode == 0
    assert run(args, worker_env, cwd=tmp_path / 'cold', worker=False).returncode == 0
    assert (tmp_path / 'warm' / 'series.csv').read_bytes() == (tmp_path / 'cold' / 'series.csv').read_bytes()


def test_the_callers_umask_and_niceness_apply(worker_env, tmp_path):
    env = dict(worker_env, RESCUE_CRAFT_SIM_WORKER='auto')
    served = status(worker_env)['served']
    shell = f'umask 077 && exec nice -n 7 {" ".join(CLI)} ' + ' '.join(SIMULATE + ['--out', 'series.csv'])
    done = subprocess.run(['sh', '-c', shell], env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert status(worker_env)['served'] == served + 1
    assert (tmp_path / 'series.csv').stat().st_mode & 0o777 == 0o600


def test_ctrl_c_stops_the_command_as_it_stops_a_process(worker_env):
    env = dict(worker_env, RESCUE_CRAFT_SIM_WORKER='auto')
    process = subprocess.Popen(CLI + SLOW_SIMULATE, env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        assert wait_for(lambda: status(worker_env)['running'] == 1, 30.0)
        process.send_signal(signal.SIGINT)
        out, err = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 130
    assert err.strip().endswith('interrupted')
    assert wait_for(lambda: status(worker_env)['running'] == 0)


def test_a_killed_caller_takes_its_command_with_it(worker_env):
    env = dict(worker_env, RESCUE_CRAFT_SIM_WORKER='auto')
    process = subprocess.Popen(CLI + SLOW_SIMULATE, env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    try:
        assert wait_for(lambda: status(worker_env)['running'] == 1, 30.0)
    finally:
        process.kill()
        process.wait()
    assert wait_for(lambda: status(worker_env)['running'] == 0)


def test_a_caller_with_another_import_environment_runs_in_its_own_process(tmp_path):
    env = dict(os.environ, RESCUE_CRAFT_SIM_WORKER_DIR=str(tmp_path / 'sockets'))
    pid = start_worker(env)
    try:
        other = dict(env, OMP_NUM_THREADS='3')      # read when numpy loads: the worker cannot honour it
        result = run(SIMULATE, other)
        assert result.returncode == 0, result.stderr
        assert json.loads(result.stdout)['status'] == 'released'
        # the worker had fixed another environment: it makes way instead of serving
        assert wait_for(lambda: not Path(f'/proc/{pid}').exists() or
                        Path(f'/proc/{pid}/stat').read_text().split()[2] == 'Z', 15.0)
        assert not list((tmp_path / 'sockets').glob('*.sock'))
    finally:
        end_worker(env, pid)


def test_no_worker_means_the_command_runs_as_before(tmp_path):
    env = dict(os.environ, RESCUE_CRAFT_SIM_WORKER_DIR=str(tmp_path / 'none'))
    assert run(['worker', 'status'], env).stdout.strip() == 'no worker running'
    result = run(SIMULATE, env)
    assert result.returncode == 0 and json.loads(result.stdout)['status'] == 'released'


def test_the_key_follows_every_source_file_and_the_import_environment(tmp_path):
    package = tmp_path / 'pkg'
    (package / 'sub').mkdir(parents=True)
    source = package / 'sub' / 'kernel.py'
    source.write_text('x = 1\n')
    key = warm_worker.worker_key(package, {})
    assert warm_worker.worker_key(package, {'HOME': '/elsewhere'}) == key    # read at run time
    assert warm_worker.worker_key(package, {'NUMBA_OPT': '0'}) != key
    assert warm_worker.worker_key(package, {'OPENBLAS_NUM_THREADS': '4'}) != key
    source.write_text('x = 2\n')
    assert warm_worker.worker_key(package, {}) != key


def test_a_socket_folder_others_can_write_is_refused(tmp_path):
    folder = tmp_path / 'open'
    folder.mkdir()
    folder.chmod(0o777)
    with pytest.raises(warm_worker.WorkerError, match='private'):
        warm_worker.private_dir(folder)
