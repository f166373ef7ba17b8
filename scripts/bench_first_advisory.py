#!/usr/bin/env python3
"""Benchmark: when the main job's first advisory comes, beside 0, 2 and 4 CPU hogs.

For each hog count (busy loops at normal priority, started here and ended by PID), runs the
README's main job (``rescue-craft-sim graph --sea-state 5 --sim-time --rate-factor 4 --runs
200``, or ``--real-time`` without ``--sim-time``) until its first GO / CAUTION / NO-GO
advisory, then stops it (SIGINT to the command, which stops its nodes by PID) and prints: the
graph time of that advisory, the wall time from the session's start to it, the wall time from
the command's start, and how many progress reports ("prediction running: N/200 launches")
came before it. ``--ensemble`` adds the cost of the progress reports to a 200-run ensemble
(``simulate_ensemble`` with and without ``progress``, alternated). Figures only, nothing
asserted; other sessions on the cores change them:

    .venv/bin/python scripts/bench_first_advisory.py [--hogs 0 2 4] [--repeats 1] [--ensemble]
"""
from __future__ import annotations

import argparse
import os
import re
import signal
import statistics
import subprocess
import sys
import time
from typing import Dict, List, Optional, Tuple

from rescue_craft_sim.supervisor.graph import graph_environment

MAIN_JOB = ['--sea-state', '5', '--duration', '600', '--rate-factor', '4', '--runs', '200',
            '--trigger-at', '-1']
"""The main job's arguments (scripts/run_main.sh), without a launch and long enough to wait."""
FIRST = re.compile(r'\[t = +([0-9.]+) s\] ADVISORY (GO|CAUTION|NO-GO) ')
PROGRESS = re.compile(r'prediction running: \d+/\d+ launches')


def first_advisory(sim_time: bool, domain_id: int, timeout_s: float) -> Tuple[Optional[float], Optional[float],
                                                                             float, int, str]:
    """(graph time of the first completed advisory, wall s from the session start, wall s from
    the command start, progress lines before it, its level) of one main job."""
    command = [sys.executable, '-m', 'rescue_craft_sim.cli', 'graph', *MAIN_JOB,
               '--domain-id', str(domain_id)] + (['--sim-time'] if sim_time else [])
    started = time.monotonic()
    job = subprocess.Popen(command, env=graph_environment(domain_id), text=True, stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, start_new_session=True)
    session_at: Optional[float] = None
    progress = 0
    try:
        assert job.stdout is not None
        for line in job.stdout:
            now = time.monotonic()
            if line.startswith('graph started'):
                session_at = now
            progress += bool(PROGRESS.search(line))
            found = FIRST.search(line)
            if found:
                session_s = now - session_at if session_at is not None else None
                return float(found.group(1)), session_s, now - started, progress, found.group(2)
            if now - started > timeout_s:
                break
        return None, None, time.monotonic() - started, progress, 'none'
    finally:
        if job.poll() is None:
            os.kill(job.pid, signal.SIGINT)   # the command stops its nodes by PID
            try:
                job.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.killpg(job.pid, signal.SIGKILL)


def ensemble_cost(repeats: int) -> None:
    """A 200-run ensemble with and without progress reports, alternated (median wall s)."""
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.sea.sea_states import sea_state_by_number
    from rescue_craft_sim.craft.simulation import simulate_ensemble
    config, sea, seeds = load_launch_config('conventional'), sea_state_by_number(5), list(range(1, 201))
    simulate_ensemble(config, sea, seeds[:2])   # load the kernels
    times: Dict[str, List[float]] = {'without': [], 'with': []}
    for _ in range(repeats):
        for label in ('without', 'with'):
            t0 = time.perf_counter()
            simulate_ensemble(config, sea, seeds, progress=(lambda done, n: None) if label == 'with' else None)
            times[label].append(time.perf_counter() - t0)
    a, b = statistics.median(times['without']), statistics.median(times['with'])
    print(f'200-run ensemble, {repeats} alternated runs each: without progress {a:.2f} s median, least '
          f'{min(times["without"]):.2f} s; with progress (a watching thread) {b:.2f} s, least '
          f'{min(times["with"]):.2f} s '
          f'({100.0 * (b - a) / a:+.1f} % median); load average {os.getloadavg()[0]:.1f}')


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--hogs', type=int, nargs='*', default=[0, 2, 4],
                        help='CPU hogs per row (default 0 2 4; --hogs alone: no main job)')
    parser.add_argument('--repeats', type=int, default=1, help='main jobs per row (default 1)')
    parser.add_argument('--real-time', action='store_true', help='the main job on wall time (no --sim-time)')
    parser.add_argument('--domain-id', type=int, default=165, help='ROS_DOMAIN_ID of the jobs (default 165)')
    parser.add_argument('--timeout', type=float, default=900.0, help='longest wait per job, wall s (default 900)')
    parser.add_argument('--ensemble', action='store_true', help='also the cost of the progress reports')
    args = parser.parse_args(argv)
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
    mode = 'wall time' if args.real_time else 'simulated time x4'
    print(f'main job ({mode}, 200 runs, sea state 5) until its first advisory; {os.cpu_count()} cores')
    for count in args.hogs:
        for _ in range(args.repeats):
            hogs = [subprocess.Popen([sys.executable, '-c', 'while True: pass']) for _ in range(count)]
            try:
                time.sleep(1.0 if count else 0.0)
                load = os.getloadavg()[0]
                t, session_s, wall_s, progress, level = first_advisory(not args.real_time, args.domain_id,
                                                                       args.timeout)
            finally:
                for hog in hogs:
                    hog.kill()
                    hog.wait()
            if t is None:
                print(f'  {count} hogs: no advisory within {wall_s:.0f} s of wall time (load {load:.1f})')
                continue
            session = f'{session_s:6.1f} s' if session_s is not None else '     ?'
            print(f'  {count} hogs: first advisory {level:<7} at t = {t:6.1f} s of graph time, {session} of wall '
                  f'time after the session start ({wall_s:6.1f} s after the command), {progress} progress '
                  f'reports before it; load average {load:.1f} at the start')
    if args.ensemble:
        ensemble_cost(max(5, args.repeats))
    return 0


if __name__ == '__main__':
    sys.exit(main())
