#!/usr/bin/env python3
"""Benchmark: wall time of one launch-window search at the default horizon (MODEL.md §11).

Prints, per source (radar, motion-only), the time of the forecast (radar: 49 scans fitted by
least squares; motion: three AR fits with their held-out horizons) and of the window search
(19 nominal runs, then 4 x 25 ensemble runs), after a warm-up search so numba's one-off
compilation is reported apart. Target: <= 10 s per search on the 2-core machine, so that a
window is fresh well inside its predictable zone. Prints only; asserts nothing.

    .venv/bin/python scripts/bench_window.py [--sea-state 3] [--design conventional] [--seed 1] [--at 600]

``--spreading N``: a short-crested wind sea (cos^N, MODEL.md §12.6): the radar scans a polar
sector and the forecast is the directional fit (``--fit long-crested``: v4's fit of the
sector's central ray); the search drives the FPSO through the six-DoF table. Prints the polar
scans' synthesis (the simulated sensor) apart from the fit.

``--graph``: the "radar-to-window latency in the graph". Runs ``rescue-craft-sim graph
--windows`` in real time (its own ROS domain) with a probe that records, in wall time, each
radar scan's arrival, each finished search (``launch_window/search`` on /diagnostics: the
newest scan it used, ``radar_scan_stamp_s``, and its wall time) and each ``launch_window``
message; a window message is matched to its search by ``stamp_s``. Prints, over the
``--minutes`` after the first search: the newest scan's stamp -> the search's result out of
the node (its report, sent with the window), and its parts: the scan's age when the search
started (the 10 s search period's phase) and search start -> result out; and the scan stamp
-> ``launch_window`` received for the searches that changed the window (only a change of
level or text is published; a search that outlasts its best start gives a STALE window).

    .venv/bin/python scripts/bench_window.py --graph [--minutes 3] [--domain-id 182] [--sea-state 3]
        [--spreading 4 --wave-dir 60 [--fit long-crested]]   # polar scans in the graph

``--graph --lift-window``: the same graph with the lift window beside the launch window (``graph
--windows --lift-window``: two window searches on the same cores); the search figures are printed
for each window, and with them, for both runs, the launch advisory's age when each new prediction
arrived (ROS now minus its ``stamp_s``, the time it is for) against its 15 s freshness budget,
and the CPU seconds each of launch_advisor and the window nodes used in the measured minutes
(each node's session: the node and its worker process), a cost the other jobs on the machine
do not change as they change the wall times.
"""
from __future__ import annotations

import argparse
import math
import os
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from rescue_craft_sim.vessel.fpso_motion import FpsoResponse  # noqa: E402
from rescue_craft_sim.windows.launch_window import (MotionForecast, RadarForecast, WindowSettings,  # noqa: E402
                                            search_window)
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.windows.motion_prediction import fit_motion_forecaster  # noqa: E402
from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.vessel.rao import load_rao_table  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.windows.wave_prediction import fit_scans  # noqa: E402
from rescue_craft_sim.sea.wave_radar import RadarSettings, WaveRadar  # noqa: E402
from rescue_craft_sim.sea.waves import realise_waves  # noqa: E402
from rescue_craft_sim.vessel.fpso_motion import fpso_rao_for  # noqa: E402
from rescue_craft_sim.windows.directional_fit import polar_forecast  # noqa: E402
from rescue_craft_sim.windows.wave_prediction import PredictionSettings  # noqa: E402


FRESHNESS_BUDGET_S = 15.0   # the launch advisory's (docs/benchmarks.md)


def graph_latency(args: argparse.Namespace) -> int:
    """``--graph``: the live graph's radar-to-window latency (module doc)."""
    import re
    import sys

    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from sensor_msgs.msg import PointCloud2

    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.testing import GraphUnderTest
    from rescue_craft_sim.supervisor.procfs import session_cpu_s

    def values(status) -> dict:
        return {kv.key: kv.value for kv in status.values}

    nodes = ('launch_window', 'lift_window') if args.lift_window else ('launch_window',)
    scans = []                                   # (stamp s, wall s)
    searches = {node: [] for node in nodes}      # (values, wall s)
    windows = {node: [] for node in nodes}       # (values, message, wall s)
    advisories = []                              # (values, level, wall s)

    def on_diagnostics(msg) -> None:
        for st in msg.status:
            node = st.name.rpartition('/search')[0].rpartition('/')[2] if st.name.endswith('/search') else ''
            if node in searches:
                searches[node].append((values(st), time.time()))

    # past the longest wait for the first searches and the minutes measured: the bench stops the graph
    duration_s = 600.0 + 60.0 * args.minutes + 60.0
    with GraphUnderTest(args.domain_id) as g:
        g.node.create_subscription(PointCloud2, 'wave_radar/scan', lambda m: scans.append(
            (conversions.stamp_to_s(m.header.stamp), time.time())), qos.SENSOR)
        g.node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, qos.DIAGNOSTICS)
        for node in nodes:   # the topic is the node's name: launch_window, lift_window
            g.node.create_subscription(DiagnosticStatus, node, lambda m, node=node: windows[node].append(
                (values(m), m.message, time.time())), qos.LATCHED)
        g.node.create_subscription(DiagnosticStatus, 'advisory', lambda m: advisories.append(
            (values(m), conversions.level_name(m.level), time.time())), qos.LATCHED)
        command = [sys.executable, '-m', 'rescue_craft_sim.cli', 'graph', '--windows', '--sea-state', args.sea_state,
                   '--design', args.design, '--seed', str(args.seed), '--duration', f'{duration_s:g}',
                   '--trigger-at', '-1', '--domain-id', str(args.domain_id)]
        if args.spreading is not None:   # a short-crested sea: the radar scans polar, the window fits them
            command += ['--wave-dir', f'{args.wave_dir:g}', '--spreading', f'{args.spreading:g}',
                        '--node-param', f'launch_window:fit:={args.fit}']
        if args.lift_window:
            command += ['--lift-window'] + ([] if args.spreading is None else
                                            ['--node-param', f'lift_window:fit:={args.fit}'])
        graph = g.supervisor.start('graph', command, stdout=open(g.log_dir / 'graph.log', 'w'))
        g.spin_until(lambda: all(any('radar_scan_stamp_s' in v for v, _wall in searches[node]) for node in nodes),
                     600.0, 'the first search of each window')
        load0 = os.getloadavg()[0]
        first_wall = time.time()
        # each node leads its own session (the graph starts it so): its pid from the graph's output
        pids = {name: int(pid) for name, pid in re.findall(r'started (\w+) \(pid (\d+)\)',
                                                           (g.log_dir / 'graph.log').read_text())}
        counted = ('launch_advisor',) + nodes
        cpu0 = {name: session_cpu_s(pids[name]) for name in counted}
        g.spin_until(lambda: time.time() - first_wall > 60.0 * args.minutes or not graph.running(),
                     60.0 * args.minutes + 30.0, 'the measured minutes')
        measured_s = time.time() - first_wall
        # read while the nodes still run (a node gone has no CPU left to count)
        cpu = {name: session_cpu_s(pids[name]) - cpu0[name] if graph.running() else math.nan for name in counted}
    load1 = os.getloadavg()[0]
    scan_delay = [wall - stamp for stamp, wall in scans]
    sea = '' if args.spreading is None else \
        f' cos^{args.spreading:g} from {args.wave_dir:g} deg, polar, {args.fit} fit,'
    print(f'bench_window --graph: sea state {args.sea_state},{sea} {args.design}, real time, '
          f'{args.minutes:g} min after the first search, load average {load0:.2f} -> {load1:.2f}, '
          f'{os.cpu_count()} cores, nice {os.nice(0)}; windows: {", ".join(nodes)}')
    print(f'  radar scans: {len(scans)}, scan stamp -> scan received p50 {1e3 * np.median(scan_delay):.1f} ms, '
          f'max {1e3 * np.max(scan_delay):.1f} ms')
    status = 0
    for node in nodes:
        print(f'  {node}:')
        status |= _print_searches(searches[node], windows[node], first_wall, node)
    _print_advisory_ages(advisories, first_wall)
    print(f'  CPU in the {measured_s:.0f} s measured ({os.cpu_count() * measured_s:.0f} core-s on the machine): '
          + ', '.join(f'{name} {cpu_s:.0f} s' for name, cpu_s in cpu.items()))
    return status


def _print_advisory_ages(advisories: list, first_wall: float) -> None:
    """The launch advisory's age as each new prediction arrived (its first message with a new
    ``stamp_s``), in the measured minutes: ROS now (wall, on real time) minus ``stamp_s``."""
    ages, seen = [], set()
    for v, level, wall in advisories:
        stamp = v.get('stamp_s')
        if level == 'STALE' or stamp is None or stamp in seen:
            continue
        seen.add(stamp)
        if wall >= first_wall:
            ages.append(wall - float(stamp))
    if not ages:
        print('  launch advisory: no new prediction in the measured minutes')
        return
    within = sum(age <= FRESHNESS_BUDGET_S for age in ages)
    print(f'  launch advisory: {len(ages)} new predictions, age on arrival p50 {np.median(ages):.2f} s, '
          f'max {np.max(ages):.2f} s; {within} of {len(ages)} within the {FRESHNESS_BUDGET_S:g} s freshness budget')


def _print_searches(searches: list, windows: list, first_wall: float, node: str) -> int:
    """One window node's searches in the measured minutes (module doc); 1: none finished."""
    done = [(v, wall) for v, wall in searches if wall >= first_wall and 'radar_scan_stamp_s' in v]
    # every search: scan stamp -> its result out of the node (the report is sent with the window)
    results = np.array([(wall - float(v['radar_scan_stamp_s']), float(v['stamp_s']) - float(v['radar_scan_stamp_s']),
                         wall - float(v['stamp_s']), float(v['search_wall_s']), float(v.get('fit_wall_s', 'nan')))
                        for v, wall in done]).reshape(-1, 5)
    # the windows published: the launch_window message received with its search's report
    arrivals = np.array([wall for _v, _message, wall in windows])
    published, levels = [], []
    for v, wall in done:
        if v.get('published') == 'True' and arrivals.size:
            nearest = int(np.argmin(np.abs(arrivals - wall)))
            if abs(arrivals[nearest] - wall) < 0.5:
                published.append(arrivals[nearest] - float(v['radar_scan_stamp_s']))
                levels.append(windows[nearest][1] if windows[nearest][0].get('level') == 'STALE'
                              else windows[nearest][0].get('level', '?'))
    if not len(results):
        print('  no search finished in the measured minutes')
        return 1
    print(f'  searches finished: {len(results)}')
    for col, label in ((0, 'newest scan stamp -> search result out'),
                       (1, '  of which: scan age at the search start'),
                       (2, '  of which: search start -> result out'),
                       (3, '  (search wall time in the worker)'),
                       (4, '  (of which the radar fit)')):
        print(f'  {label + ":":<46} p50 {np.nanmedian(results[:, col]):.2f} s, max {np.nanmax(results[:, col]):.2f} s')
    if published:
        print(f'  newest scan stamp -> {node} received:  p50 {np.median(published):.2f} s, '
              f'max {np.max(published):.2f} s ({len(published)} windows published: only a change of level '
              'or text is)')
        kinds = {level: levels.count(level) for level in sorted(set(levels))}
        print('  published: ' + ', '.join(f'{n} x {level}' for level, n in kinds.items()))
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sea-state', default='3')
    parser.add_argument('--design', default='conventional')
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--at', type=float, default=600.0)
    parser.add_argument('--spreading', type=float, default=None, help='a short-crested sea: cos^N (polar radar)')
    parser.add_argument('--fit', choices=('directional', 'long-crested'), default='directional',
                        help='with --spreading: the fit of the polar scans')
    parser.add_argument('--wave-dir', type=float, default=90.0,
                        help='--graph with --spreading: the wind sea\'s direction, deg from the bow (default 90)')
    parser.add_argument('--graph', action='store_true', help='radar-to-window latency in the live graph (with '
                        '--spreading: polar scans and the fit of --fit)')
    parser.add_argument('--minutes', type=float, default=3.0, help='--graph: minutes measured after the first window')
    parser.add_argument('--domain-id', type=int, default=182, help='--graph: ROS_DOMAIN_ID')
    parser.add_argument('--lift-window', action='store_true', help='--graph: the lift window too (graph --lift-window)')
    args = parser.parse_args()
    if args.graph:
        return graph_latency(args)
    sea = sea_state_by_number(args.sea_state)
    config = load_launch_config(args.design, None, None if args.spreading is None else
                                {'waves': {'spreading_n': args.spreading}})
    rao = load_rao_table(config.fpso.rao_path())
    policy = load_limit_policy()
    settings = WindowSettings()
    truth = realise_waves(sea, args.seed, config.waves)
    polar = args.spreading is not None
    if polar:
        rao = fpso_rao_for(config.fpso, truth, config.folder)
    prediction = PredictionSettings(fit=args.fit)

    def radar_fit(radar):
        """(scans' synthesis s, forecast) of the radar at --at: the line fit, or polar (--spreading)."""
        t0 = time.perf_counter()
        if not polar:
            scans = radar.history(args.at, 120.0)
            t_scan = time.perf_counter() - t0
            return t_scan, fit_scans(scans, radar.settings, waves=config.waves)
        scans = radar.polar_history(args.at, 120.0, config.waves.direction_deg)
        t_scan = time.perf_counter() - t0
        return t_scan, polar_forecast(scans, radar.settings, sea, prediction, config.waves)
    print(f'{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; {sea.name}'
          + ('' if not polar else f' cos^{args.spreading:g}, polar radar, {args.fit} fit') + f', {args.design}, '
          f'horizon {settings.horizon_s:g} s every {settings.candidate_step_s:g} s, ensembles of '
          f'{settings.ensemble_runs} for now + {settings.ensemble_candidates} candidates')
    started = time.perf_counter()
    radar = WaveRadar(truth, RadarSettings(scan='polar' if polar else 'line'), seed=args.seed)
    warm = radar_fit(radar)[1]
    search_window(config, sea, RadarForecast(warm, rao, sea, config.waves, config.fpso), args.at, policy,
                  settings=WindowSettings(horizon_s=5.0, ensemble_runs=2, ensemble_candidates=1))
    print(f'warm-up (numba compile or cache load): {time.perf_counter() - started:.1f} s')
    for source in (('radar',) if polar else ('radar', 'motion')):
        t0 = time.perf_counter()
        if source == 'radar':
            t_scan, fit = radar_fit(radar)
            forecast = RadarForecast(fit, rao, sea, config.waves, config.fpso)
        else:
            dt = config.numerics.motion_sample_interval_s
            measured = FpsoResponse(truth, rao).motion(np.arange(0.0, args.at + 1e-9, dt))
            t_scan = time.perf_counter() - t0
            forecast = MotionForecast(fit_motion_forecaster(measured, args.at), rao, sea, config.waves)
        t_fit = time.perf_counter() - t0 - t_scan
        window = search_window(config, sea, forecast, args.at, policy, settings=settings,
                               nominal_seed=args.seed)
        timing = window.timings
        print(f'{source:<6}: inputs {t_scan:.2f} s, forecast {t_fit:.2f} s, search {window.wall_time_s:.2f} s '
              f'({timing["nominal_runs"]} nominal runs {timing["nominal_s"]:.2f} s, '
              f'{timing["ensemble_runs"]} ensemble runs {timing["ensemble_s"]:.2f} s); '
              f'forecast + search {t_fit + window.wall_time_s:.2f} s -> {window.message}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
