#!/usr/bin/env python3
"""Benchmark: the extra time the live lee advice adds after an advisory. Prints; asserts nothing.

Starts launch_advisor over DDS (its own domain) with the lee advice on, feeds a still FPSO, and
prints, for the first prediction: when the advisory arrived (wall s from the motion's start), when
the lee advice arrived, the difference (what the advice adds after the advisory, which it never
delays), and the alternatives' ensemble wall time the node reports (``lee_wall_s``). The lee job
runs in a worker of its own (nice 15), so the figure depends on the other jobs on the machine:
the load average is printed beside it.

Run: .venv/bin/python scripts/bench_lee_live.py [--runs 30] [--davits port,starboard]
         [--heading-control 30] [--sea-state 3] [--wave-dir 60] [--domain-id 142]
"""
from __future__ import annotations

import argparse
import os

from rescue_craft_sim.live.lee_advice import lee_plan
from rescue_craft_sim.ros.testing import GraphUnderTest, first_judged_after_advisory
from rescue_craft_sim.settings import topics


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=30)
    parser.add_argument('--davits', default='port,starboard')
    parser.add_argument('--heading-control', default='30')
    parser.add_argument('--sea-state', default='3')
    parser.add_argument('--wave-dir', type=float, default=60.0)
    parser.add_argument('--domain-id', type=int, default=142)
    parser.add_argument('--timeout', type=float, default=900.0, help='wall s for the first lee advice')
    args = parser.parse_args()
    plan = lee_plan(args.davits, args.heading_control, 'port')
    with GraphUnderTest(args.domain_id) as g:
        started, (advised_at, (level, _reason, _values)), first = first_judged_after_advisory(
            g, {'n_runs': args.runs, 'period_s': 3600.0, 'sea_state': args.sea_state, 'sea_state_input': 'parameters',
                'direction_deg': args.wave_dir, 'davits': args.davits, 'heading_control': args.heading_control,
                'wave_direction_input': 'parameters', 'launch_side': 'port'}, topics.LEE_ADVICE, args.timeout)
        lee_at, (lee_level, lee_reason, values) = first
        print(f'launch_advisor, sea state {args.sea_state}, sea from {args.wave_dir:g} deg, {args.runs} runs per '
              f'ensemble; lee: davits {",".join(plan.sides)}, offsets {list(plan.offsets_deg)} '
              f'({plan.ensembles} ensemble{"" if plan.ensembles == 1 else "s"})')
        print(f'  advisory {level} after {advised_at - started:.1f} s (wall, from the first motion sample)')
        print(f'  lee advice {lee_level} after {lee_at - started:.1f} s: {lee_at - advised_at:.1f} s after the '
              f'advisory; the alternatives\' ensembles took {float(values["lee_wall_s"]):.1f} s wall')
        print(f'  advice: {lee_reason}')
        print(f'  load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores')


if __name__ == '__main__':
    main()
