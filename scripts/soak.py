#!/usr/bin/env python3
"""Soak: run ``rescue-craft-sim graph`` for N minutes and print each node's RSS over time.

    .venv/bin/python scripts/soak.py [--minutes 30] [--rate-factor 4] [--interval-s 30]
                                     [--runs 30] [--domain-id 109] [--csv FILE]
                                     [--tracemalloc-dir DIR] [-- GRAPH_ARG ...]

The graph runs on simulated time (``--sim-time``, ``--rate-factor`` simulated seconds per
wall second; x4 fills the advisor's 1800 s window after 7.5 wall minutes). Every
``--interval-s`` the RSS of each node process is read from ``/proc/<pid>/status`` (by the
PIDs that ``graph`` prints, so only this soak's processes are looked at); a node's child
processes (the advisor's prediction worker) are summed in a separate column, so the
node's own growth is not hidden by a worker that comes and goes. At the end: per node the
first, peak and last RSS, and the slope over the last third of the run (MB/min), with a
verdict "levels off" when that slope is below ``--flat-mb-per-min``. Arguments after ``--`` go
to ``graph`` as they are, e.g. ``-- --windows --design concept`` with ``--sea-state 4 --runs 50``
for the chaos run's graph (without its recorder, alerts and faults).

``--tracemalloc-dir DIR`` runs launch_advisor under tracemalloc (via a sitecustomize on
the children's PYTHONPATH: the node's code is untouched) and writes the top allocation
growth against the first snapshot to DIR/launch_advisor_<pid>.txt every
``--tracemalloc-period-s``. It slows the advisor (at x4 it lagged into STALE and window
restarts): use it at ``--rate-factor 1`` to find what grows, not for RSS figures.

Stops only what it started: SIGINT to the ``graph`` command (which stops its nodes by PID).
"""
from __future__ import annotations

import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Dict, List, Optional, Tuple

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rescue_craft_sim.supervisor.graph import graph_environment  # noqa: E402
from rescue_craft_sim.supervisor.procfs import children_of, rss_mb  # noqa: E402

NODES = ('fpso_motion', 'launch_dynamics', 'limit_monitor', 'launch_advisor', 'graph_driver')
STARTED = re.compile(r'started (\w+) \(pid (\d+)\)')

SITECUSTOMIZE = '''\
# Written by scripts/soak.py --tracemalloc-dir: traces launch_advisor only (not its worker).
import os, sys
def _rcs_soak_trace():
    argv = getattr(sys, 'orig_argv', sys.argv)
    if not any(a.endswith('launch_advisor') or a == 'rescue_craft_sim.ros.nodes.launch_advisor' for a in argv):
        return
    import threading, time, tracemalloc
    out_dir = os.environ['RCS_SOAK_TRACEMALLOC_DIR']
    period_s = float(os.environ.get('RCS_SOAK_TRACEMALLOC_PERIOD_S', '60'))
    tracemalloc.start(int(os.environ.get('RCS_SOAK_TRACEMALLOC_FRAMES', '6')))
    def dump():
        time.sleep(min(period_s, 20.0))
        first = tracemalloc.take_snapshot()
        path = os.path.join(out_dir, f'launch_advisor_{os.getpid()}.txt')
        started = time.monotonic()
        while True:
            time.sleep(period_s)
            snap = tracemalloc.take_snapshot()
            current, peak = tracemalloc.get_traced_memory()
            lines = [f'=== t = {time.monotonic() - started:.0f} s after the first snapshot; traced '
                     f'{current / 1e6:.1f} MB (peak {peak / 1e6:.1f} MB)']
            for stat in snap.compare_to(first, 'lineno')[:15]:
                lines.append('  ' + str(stat))
            lines.append('  -- top growth by traceback:')
            for stat in snap.compare_to(first, 'traceback')[:4]:
                lines.append(f'  {stat.size_diff / 1e6:+.2f} MB, {stat.count_diff:+d} blocks')
                lines += ['      ' + line for line in stat.traceback.format()]
            with open(path, 'a') as stream:
                stream.write('\\n'.join(lines) + '\\n')
    threading.Thread(target=dump, daemon=True, name='rcs_soak_tracemalloc').start()
try:
    _rcs_soak_trace()
except Exception as _error:  # never break the node for the soak's sake
    sys.stderr.write(f'soak tracemalloc hook failed: {_error}\\n')
'''


def slope_mb_per_min(points: List[Tuple[float, float]]) -> float:
    """Least-squares slope of (t_s, rss_mb) points, MB per minute."""
    if len(points) < 2:
        return float('nan')
    n = len(points)
    mean_t = sum(t for t, _ in points) / n
    mean_v = sum(v for _, v in points) / n
    sxx = sum((t - mean_t) ** 2 for t, _ in points)
    if sxx == 0:
        return float('nan')
    return 60.0 * sum((t - mean_t) * (v - mean_v) for t, v in points) / sxx


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--minutes', type=float, default=30.0, help='wall minutes to run (default 30)')
    parser.add_argument('--rate-factor', type=float, default=4.0, help='sim seconds per wall second (default 4)')
    parser.add_argument('--interval-s', type=float, default=30.0, help='RSS sample period, wall s (default 30)')
    parser.add_argument('--runs', type=int, default=30, help='ensemble size of each prediction (default 30)')
    parser.add_argument('--sea-state', default='5')
    parser.add_argument('--domain-id', type=int, default=109, help='ROS_DOMAIN_ID (default 109)')
    parser.add_argument('--csv', type=Path, default=None, help='also write the samples to this CSV')
    parser.add_argument('--flat-mb-per-min', type=float, default=0.5,
                        help='a last-third slope below this counts as levelled off (default 0.5)')
    parser.add_argument('--tracemalloc-dir', type=Path, default=None,
                        help='trace launch_advisor allocations, reports into this folder')
    parser.add_argument('--tracemalloc-period-s', type=float, default=60.0)
    parser.add_argument('graph_args', nargs='*', help='extra arguments for graph (after --)')
    args = parser.parse_args(argv)

    env = graph_environment(args.domain_id)
    env.setdefault('OPENBLAS_NUM_THREADS', '1')
    if args.tracemalloc_dir is not None:
        args.tracemalloc_dir.mkdir(parents=True, exist_ok=True)
        hook_dir = Path(tempfile.mkdtemp(prefix='rcs_soak_hook_'))
        (hook_dir / 'sitecustomize.py').write_text(SITECUSTOMIZE)
        env['PYTHONPATH'] = os.pathsep.join(filter(None, [str(hook_dir), env.get('PYTHONPATH', '')]))
        env['RCS_SOAK_TRACEMALLOC_DIR'] = str(args.tracemalloc_dir.resolve())
        env['RCS_SOAK_TRACEMALLOC_PERIOD_S'] = str(args.tracemalloc_period_s)
    wall_s = args.minutes * 60.0
    # Graph time to run: longer than the soak, which ends the graph itself after --minutes.
    duration_s = (wall_s + 300.0) * args.rate_factor
    command = [sys.executable, '-m', 'rescue_craft_sim.cli', 'graph', '--sim-time',
               '--rate-factor', f'{args.rate_factor:g}', '--duration', f'{duration_s:g}',
               '--runs', str(args.runs), '--sea-state', str(args.sea_state),
               '--domain-id', str(args.domain_id), *args.graph_args]
    print('soak: ' + ' '.join(command), flush=True)
    graph = subprocess.Popen(command, env=env, text=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             start_new_session=True)
    pids: Dict[str, int] = {}
    log: List[str] = []
    started = threading.Event()

    def read_output() -> None:
        for line in graph.stdout:
            log.append(line.rstrip())
            match = STARTED.search(line)
            if match:
                pids[match.group(1)] = int(match.group(2))
            if 'graph started' in line:
                started.set()
            if 'ADVISORY' in line or 'error' in line.lower() or 'exited' in line or 'respawn' in line:
                print(f'  graph | {line.rstrip()}', flush=True)
        started.set()

    reader = threading.Thread(target=read_output, daemon=True)
    reader.start()
    samples: Dict[str, List[Tuple[float, float]]] = {}
    child_samples: Dict[str, List[Tuple[float, float]]] = {}
    csv_rows: List[str] = []
    status = 0
    try:
        if not started.wait(timeout=180.0) or graph.poll() is not None:
            print('soak: the graph did not start:\n' + '\n'.join(log[-30:]), file=sys.stderr)
            return 1
        t0 = time.monotonic()
        names = [n for n in NODES if n in pids]
        header = f'{"wall_s":>7} {"sim_s":>7} ' + ' '.join(f'{n:>16}' for n in names) + \
            f' {"advisor_children":>16}   (RSS, MB)'
        print(header, flush=True)
        csv_rows.append('wall_s,' + ','.join(names) + ',launch_advisor_children')
        next_at = t0
        while True:
            now = time.monotonic()
            if graph.poll() is not None:
                print(f'soak: the graph ended early with status {graph.returncode}', file=sys.stderr)
                status = 1
                break
            if now >= next_at:
                t = now - t0
                row = []
                for name in names:
                    # The PID may change if graph respawned the node: follow its latest line.
                    value = rss_mb(pids[name])
                    row.append(value)
                    if value is not None:
                        samples.setdefault(name, []).append((t, value))
                kids = sum(v for v in (rss_mb(p) for p in children_of(pids.get('launch_advisor', -1)))
                           if v is not None) if 'launch_advisor' in pids else float('nan')
                child_samples.setdefault('launch_advisor', []).append((t, kids))
                cells = ' '.join(f'{v:16.1f}' if v is not None else f'{"gone":>16}' for v in row)
                print(f'{t:7.0f} {t * args.rate_factor:7.0f} {cells} {kids:16.1f}', flush=True)
                csv_rows.append(f'{t:.1f},' + ','.join('' if v is None else f'{v:.2f}' for v in row)
                                + f',{kids:.2f}')
                next_at += args.interval_s
            if now - t0 >= wall_s:
                break
            time.sleep(min(1.0, max(0.05, next_at - time.monotonic())))
    except KeyboardInterrupt:
        print('soak: interrupted', file=sys.stderr)
    finally:
        if graph.poll() is None:
            os.kill(graph.pid, signal.SIGINT)  # graph forwards it to its nodes, by PID
            try:
                graph.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.kill(graph.pid, signal.SIGKILL)
                graph.wait()
        # Never leave a node behind: whatever graph did not stop, stop here, by its PID.
        for name, pid in pids.items():
            for sig in (signal.SIGINT, signal.SIGKILL):
                if rss_mb(pid) is None:
                    break
                print(f'soak: {name} (pid {pid}) outlived graph: sending {sig.name}', file=sys.stderr)
                try:
                    os.kill(pid, sig)
                except ProcessLookupError:
                    break
                deadline = time.monotonic() + 10.0
                while rss_mb(pid) is not None and time.monotonic() < deadline:
                    time.sleep(0.1)
        reader.join(timeout=5)
    if args.csv is not None:
        args.csv.write_text('\n'.join(csv_rows) + '\n')
    print('\nsummary (RSS MB; slope of the last third of the run, MB/min):')
    for name, points in list(samples.items()) + [('advisor_children', child_samples.get('launch_advisor', []))]:
        if not points:
            continue
        values = [v for _, v in points]
        tail = [p for p in points if p[0] >= points[-1][0] * 2.0 / 3.0]
        slope = slope_mb_per_min(tail)
        verdict = 'levels off' if abs(slope) < args.flat_mb_per_min else 'still changing'
        print(f'  {name:<16} first {values[0]:7.1f}  peak {max(values):7.1f}  last {values[-1]:7.1f}  '
              f'last-third slope {slope:+6.2f} MB/min  -> {verdict}')
    print(f'graph exit status {graph.returncode}; last lines:')
    for line in log[-6:]:
        print('  ' + line)
    return status


if __name__ == '__main__':
    sys.exit(main())
