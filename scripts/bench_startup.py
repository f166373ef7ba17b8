#!/usr/bin/env python3
"""Benchmark: whole-process start-up of the ``rescue-craft-sim`` command line.

Runs each command as its own process ``--runs`` times (default 7, round-robin so that a
change of machine load hits every command alike, after one untimed warm-up run of each that
fills the bytecode and numba caches) and prints per command the median and minimum wall time,
the median CPU time of the process (user + sys: less sensitive to other sessions on the
cores) and the target beside the median. Figures only, nothing asserted; run it
on a quiet machine:

    nice -n 10 .venv/bin/python scripts/bench_startup.py [--runs 7] [--save now.json]
    nice -n 10 .venv/bin/python scripts/bench_startup.py --checkout /tmp/old --save before.json
    nice -n 10 .venv/bin/python scripts/bench_startup.py --baseline before.json [--phases]

``--phases`` adds the simulate command's steps one by one (where its time goes).
``--worker`` adds ``simulate`` and ``motion`` served by a warm worker (``rescue-craft-sim worker
start``, in a private temporary folder; its CPU is the caller's plus the worker's forked child's,
read from the worker's /proc counters). The other rows run with ``RESCUE_CRAFT_SIM_WORKER=off``.
``--checkout DIR`` times another source tree of the package (e.g. ``git archive REV | tar -x
-C DIR``) with this venv; ``--baseline FILE`` prints a saved run beside this one.
PYTHONDONTWRITEBYTECODE is removed from the children's environment: a normal install keeps
its bytecode cache (``--no-bytecode-cache`` keeps the variable, if set, as it is).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional

COMMANDS = (
    ('--help', ['--help'], 0.3),
    ('predict --help', ['predict', '--help'], 0.3),
    ('motion --sea-state 5 --duration 60 --json', ['motion', '--sea-state', '5', '--duration', '60', '--json'], 0.3),
    ('simulate --sea-state 5 --seed 1 --json', ['simulate', '--sea-state', '5', '--seed', '1', '--json'], 0.5),
    ('predict --sea-state 3 --runs 25 --json', ['predict', '--sea-state', '3', '--runs', '25', '--json'], None),
)
"""(label, arguments, target whole-process wall time in s or None) of every timed command."""

PHASES_CODE = '''
import json, os, time
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')   # as rescue-craft-sim sets it
marks = [('interpreter start-up', time.process_time())]
def mark(name):
    marks.append((name, time.process_time()))
import numpy
mark('import numpy')
import numba
mark('import numba')
from rescue_craft_sim.decision import limits
from rescue_craft_sim.craft import parameters, simulation
from rescue_craft_sim.sea.sea_states import sea_state_by_number
mark('import the package modules')
config = parameters.load_launch_config('conventional')
sea = sea_state_by_number(5)
policy = limits.load_limit_policy()
mark('read config/')
from numba.core.registry import cpu_target
cpu_target.target_context.refresh()
mark('numba target initialisation')
from scipy.special import ndtri
mark('import scipy.special (gusts)')
from rescue_craft_sim.craft.dynamics import forces, integrator
for kernel in (forces.static_elongation_m, integrator.advance_ensemble):
    for key in kernel._cache._cache_file._load_index():
        kernel.compile(key[0])
mark('load 2 kernels from the cache')
simulation.simulate_launch(config, sea, 1)
mark('the launch (waves, FPSO motion, kernel)')
print(json.dumps([[name, t - marks[i - 1][1] if i else t] for i, (name, t) in enumerate(marks)]))
'''
"""The steps of ``simulate --sea-state 5 --seed 1`` one by one, CPU time each (``--phases``)."""


WORKER_COMMANDS = tuple((f'{label} (warm worker)', argv, target) for label, argv, target in COMMANDS
                        if argv[0] in ('simulate', 'motion'))
"""The rows of ``--worker``: the commands a running worker serves."""
CLK_TCK = os.sysconf('SC_CLK_TCK')


def reaped_cpu_s(pid: Optional[int]) -> float:
    """CPU of the reaped children of process ``pid`` (cutime + cstime, /proc/<pid>/stat), s."""
    if pid is None:
        return 0.0
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[13]) + int(fields[14])) / CLK_TCK


def run_once(command: List[str], env: Dict[str, str], worker_pid: Optional[int] = None) -> tuple:
    """(wall s, CPU s) of one whole process (and of the worker's child that served it, if
    ``worker_pid``); raises on a non-zero exit status."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    served_before = reaped_cpu_s(worker_pid)
    started = time.perf_counter()
    done = subprocess.run(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f'{" ".join(command)}: exit status {done.returncode}: {done.stderr.strip()}')
    served = reaped_cpu_s(worker_pid) - served_before
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime) + served


def measure(runs: int, env: Dict[str, str], executable: str, commands: tuple = COMMANDS,
            worker_pid: Optional[int] = None) -> Dict[str, dict]:
    samples: Dict[str, List[tuple]] = {label: [] for label, _, _ in commands}
    for label, argv, _ in commands:   # warm-up: bytecode, numba cache (a compile, if empty)
        run_once([executable, *argv], env, worker_pid)
    for _ in range(runs):
        for label, argv, _ in commands:
            samples[label].append(run_once([executable, *argv], env, worker_pid))
    return {label: {'wall_median_s': statistics.median(w for w, _ in values),
                    'wall_min_s': min(w for w, _ in values),
                    'cpu_median_s': statistics.median(c for _, c in values), 'runs': len(values)}
            for label, values in samples.items()}


def measure_worker(runs: int, env: Dict[str, str], executable: str) -> Dict[str, dict]:
    """The forwarded commands with a warm worker of their own (started and stopped here)."""
    import tempfile
    with tempfile.TemporaryDirectory() as folder:
        worker_env = dict(env, RESCUE_CRAFT_SIM_WORKER='auto',
                          RESCUE_CRAFT_SIM_WORKER_DIR=str(Path(folder) / 'sockets'))
        started = subprocess.run([executable, 'worker', 'start', '--json', '--idle-timeout', '600'],
                                 env=worker_env, capture_output=True, text=True, check=True)
        pid = int(json.loads(started.stdout)['pid'])
        try:
            return measure(runs, worker_env, executable, WORKER_COMMANDS, pid)
        finally:
            subprocess.run([executable, 'worker', 'stop'], env=worker_env, capture_output=True)


def phases(runs: int, env: Dict[str, str]) -> List[tuple]:
    """(step, median CPU s) of the simulate command's steps, each run in a fresh interpreter."""
    samples: Dict[str, List[float]] = {}
    for _ in range(runs + 1):   # the first fills the caches, untimed
        done = subprocess.run([sys.executable, '-c', PHASES_CODE], env=env, capture_output=True, text=True,
                              check=True)
        for name, cpu_s in json.loads(done.stdout.strip().splitlines()[-1]):
            samples.setdefault(name, []).append(cpu_s)
    return [(name, statistics.median(values[1:])) for name, values in samples.items()]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=7, help='timed runs per command (default 7)')
    parser.add_argument('--checkout', metavar='DIR', help='time the package in DIR instead of this one')
    parser.add_argument('--save', metavar='FILE', help='write the figures as JSON')
    parser.add_argument('--baseline', metavar='FILE', help='a saved run to print beside this one')
    parser.add_argument('--phases', action='store_true',
                        help='also time the steps of the simulate command one by one (CPU)')
    parser.add_argument('--worker', action='store_true',
                        help='also time simulate and motion served by a warm worker')
    parser.add_argument('--no-bytecode-cache', action='store_true',
                        help='leave PYTHONDONTWRITEBYTECODE as it is in the environment')
    args = parser.parse_args()
    if args.runs < 1:
        parser.error(f'--runs must be >= 1, got {args.runs}')
    executable = str(Path(sys.executable).with_name('rescue-craft-sim'))
    env = dict(os.environ, RESCUE_CRAFT_SIM_WORKER='off')
    if not args.no_bytecode_cache:
        env.pop('PYTHONDONTWRITEBYTECODE', None)
    if args.checkout:
        env['PYTHONPATH'] = os.pathsep.join([str(Path(args.checkout).resolve())]
                                            + ([env['PYTHONPATH']] if env.get('PYTHONPATH') else []))
    baseline: Optional[dict] = json.loads(Path(args.baseline).read_text()) if args.baseline else None
    load_before = os.getloadavg()[0]
    figures = measure(args.runs, env, executable)
    rows = COMMANDS
    if args.worker:
        figures.update(measure_worker(args.runs, env, executable))
        rows = COMMANDS + WORKER_COMMANDS
    load_after = os.getloadavg()[0]
    source = args.checkout or 'this checkout'
    print(f'rescue-craft-sim whole-process start-up ({source}), {args.runs} runs per command, '
          f'load average {load_before:.1f} -> {load_after:.1f} on {os.cpu_count()} cores, '
          f'OPENBLAS_NUM_THREADS={env.get("OPENBLAS_NUM_THREADS", "unset")}, bytecode cache '
          f'{"off" if env.get("PYTHONDONTWRITEBYTECODE") else "on"}')
    header = f'  {"command":<58}{"wall median":>12}{"wall min":>10}{"CPU median":>12}{"target":>9}{"":8}'
    if baseline:
        header += f'{"before: wall median":>20}{"CPU median":>12}'
    print(header)
    for label, _, target in rows:
        f = figures[label]
        verdict = '' if target is None else ('met' if f['wall_median_s'] <= target else 'missed')
        line = (f'  {label:<58}{f["wall_median_s"]:>10.2f} s{f["wall_min_s"]:>8.2f} s'
                f'{f["cpu_median_s"]:>10.2f} s' + ('{:>9}'.format('-') if target is None else f'{target:>7.2f} s')
                + f'  {verdict:<6}')
        if baseline and label in baseline['figures']:
            b = baseline['figures'][label]
            line += f'{b["wall_median_s"]:>18.2f} s{b["cpu_median_s"]:>10.2f} s'
        print(line)
    if args.phases:
        steps = phases(args.runs, env)
        print(f'simulate --sea-state 5 --seed 1, step by step (median CPU of {args.runs} fresh interpreters):')
        for name, cpu_s in steps:
            print(f'  {name:<44}{cpu_s:>10.3f} s')
        print(f'  {"sum":<44}{sum(c for _, c in steps):>10.3f} s')
    if args.save:
        Path(args.save).write_text(json.dumps({'source': source, 'runs': args.runs,
                                               'load_average': [load_before, load_after],
                                               'figures': figures}, indent=2) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
