#!/usr/bin/env python3
"""Offline replay harness speed: simulated seconds per wall second (prints figures).

    .venv/bin/python scripts/bench_harness.py [--minutes 10] [--advisor-minutes 3]

1. A bench bag: ``--minutes`` of 50 Hz FPSO + nock motion of sea state 5 (the fpso_motion
   node's messages, as scripts/record_scenarios.py makes them), written to a temp folder.
2. Reading it: open + decode every message (bag_io / rosbags).
3. Motion + dynamics + monitor path: the harness without the advisor, a launch started
   every 60 s so the integrator works the whole time (target >= 60x: 1 h in <= 60 s).
4. With the advisor at its configured period and ensemble size (config/advisor.yaml), on
   the first ``--advisor-minutes`` of the same bag.
5. Each checked-in scenario bag replayed as the library test does (recorded schedule).
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / 'scripts'))

import record_scenarios as scenarios  # noqa: E402
from rescue_craft_sim.decision.advisory import load_advisor_settings  # noqa: E402
from rescue_craft_sim.bags.reader import BagWriter  # noqa: E402
from rescue_craft_sim.bags.replay_harness import HarnessOptions, bag_stream, replay_bag, run_harness  # noqa: E402


def write_bench_bag(path: Path, minutes: float, rate_hz: float) -> int:
    scenario = scenarios.Scenario('5', 'conventional', 500, duration_s=60.0 * minutes, rate_hz=rate_hz)
    messages = scenarios.motion_messages(scenario)
    with BagWriter(path, compress=True, custom_data=scenarios.custom_data(scenario)) as writer:
        for topic, _stamp, message in messages:
            if '/' + topic not in writer.topics:
                writer.add_topic('/' + topic, scenarios._type_name(message),
                                 [scenarios.offered_qos(scenarios.TOPIC_QOS[topic])])
        for topic, stamp_ns, message in messages:
            writer.write('/' + topic, stamp_ns, scenarios.canonical_cdr(message))
    return len(messages)


def timed(label: str, simulated_s: float, fn):
    started = time.perf_counter()
    value = fn()
    wall = time.perf_counter() - started
    print(f'{label:<58s} {simulated_s:8.0f} s simulated in {wall:7.2f} s wall = {simulated_s / wall:7.1f}x',
          flush=True)
    return value, wall


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--minutes', type=float, default=10.0, help='bench bag length (default 10)')
    parser.add_argument('--advisor-minutes', type=float, default=3.0,
                        help='motion fed to the advisor path (default 3)')
    parser.add_argument('--rate-hz', type=float, default=50.0, help='motion rate (default 50)')
    args = parser.parse_args()
    settings = load_advisor_settings()
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / 'bench'
        started = time.perf_counter()
        count = write_bench_bag(bag, args.minutes, args.rate_hz)
        size = sum(p.stat().st_size for p in bag.iterdir())
        print(f'bench bag: {args.minutes:g} min of {args.rate_hz:g} Hz motion, {count} messages, '
              f'{size / 1e6:.1f} MB, made in {time.perf_counter() - started:.1f} s')
        duration_s = 60.0 * args.minutes
        (inputs, _recorded, custom), read_wall = timed('read + decode the bag', duration_s, lambda: bag_stream(bag))
        custom = dict(custom, launch_start_s=repr(scenarios.CLOCK_START_S + 5.0))
        custom.pop('advisor_settings', None)   # the node's configured settings, not the library's
        path_options = HarnessOptions(schedule='timer', advisor=False, launch_every_s=60.0)
        result, dyn_wall = timed('motion + dynamics + monitor (a launch every 60 s)', duration_s,
                                 lambda: run_harness(inputs, path_options, custom))
        launches = sum(1 for o in result.outputs if o.topic == 'launch/events' and o.payload.kind == 'finished')
        print(f'  {launches} launches, {len(result.outputs)} outputs; with reading: '
              f'{duration_s / (dyn_wall + read_wall):.1f}x; 1 h would take {3600 * dyn_wall / duration_s:.0f} s '
              f'(+ {3600 * read_wall / duration_s:.0f} s reading)')
        advisor_s = 60.0 * min(args.advisor_minutes, args.minutes)
        end_ns = int((scenarios.CLOCK_START_S + advisor_s) * 1e9)
        head = [m for m in inputs if m.stamp_ns <= end_ns]
        advisor_options = HarnessOptions(schedule='timer', launch_every_s=60.0)
        result, _wall = timed(f'+ advisor (node settings; workers {settings.workers or "all"})', advisor_s,
                              lambda: run_harness(head, advisor_options, custom))
        print(f'  {len(result.advisories)} advisories, '
              f'{sum(1 for a in result.advisories if a.level != "STALE")} predictions of '
              f'{result.settings.n_runs} runs every {result.settings.period_s:g} s, '
              f'source {result.advisories[-1].values.get("source")}')
    index = REPO / 'bags' / 'index.yaml'
    if index.exists():
        import yaml
        total_sim = total_wall = 0.0
        for entry in yaml.safe_load(index.read_text())['scenarios']:
            started = time.perf_counter()
            replay_bag(REPO / 'bags' / entry['path'])
            total_wall += time.perf_counter() - started
            total_sim += entry['duration_s']
        print(f'{"scenario library (recorded schedule, its own advisor settings)":<58s} {total_sim:8.0f} s '
              f'simulated in {total_wall:7.2f} s wall = {total_sim / total_wall:7.1f}x')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
