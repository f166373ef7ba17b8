#!/usr/bin/env python3
"""Benchmark: the recovery advisory's latency after the launch advisory. Prints; asserts nothing.

Starts launch_advisor over DDS (its own domain) with ``recovery_advisory: true``, feeds a still
FPSO, and prints, for the first prediction: when the advisory arrived (wall s from the motion's
start), when the judged recovery advisory arrived, the difference (what the recovery adds after
the advisory, which it never delays), and the recovery ensemble's own wall time
(``recovery_wall_s``), beside the advisory's 15 s freshness budget. The recovery runs in the
follow-up worker (nice 15), so the figure depends on the other jobs on the machine: the load
average is printed beside it.

Run: .venv/bin/python scripts/bench_recovery_live.py [--runs 30] [--sea-state 3] [--design conventional]
         [--recovery-max-runs N] [--domain-id 156]
"""
from __future__ import annotations

import argparse
import os

from rescue_craft_sim.ros.testing import GraphUnderTest, first_judged_after_advisory
from rescue_craft_sim.settings import topics

FRESHNESS_BUDGET_S = 15.0   # the advisory's, from the motion turning fresh (docs/benchmarks.md)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=30)
    parser.add_argument('--sea-state', default='3')
    parser.add_argument('--design', default='conventional')
    parser.add_argument('--recovery-max-runs', type=int, default=None,
                        help="the node's recovery_max_runs (default: its own, 100)")
    parser.add_argument('--domain-id', type=int, default=156)
    parser.add_argument('--timeout', type=float, default=900.0, help='wall s for the first recovery advisory')
    args = parser.parse_args()
    with GraphUnderTest(args.domain_id) as g:
        started, (advised_at, (level, _reason, _values)), first = first_judged_after_advisory(
            g, {'n_runs': args.runs, 'period_s': 3600.0, 'sea_state': args.sea_state, 'sea_state_input': 'parameters',
                'design': args.design, 'recovery_advisory': True,
                **({} if args.recovery_max_runs is None else {'recovery_max_runs': args.recovery_max_runs})},
            topics.RECOVERY_ADVISORY, args.timeout)
        recovery_at, (recovery_level, recovery_reason, values) = first
        since_motion_s = recovery_at - started
        print(f'launch_advisor, {args.design}, sea state {args.sea_state}, {args.runs} runs per ensemble, '
              'recovery_advisory: true')
        print(f'  advisory {level} after {advised_at - started:.1f} s (wall, from the first motion sample)')
        print(f'  recovery advisory {recovery_level} after {since_motion_s:.1f} s: {recovery_at - advised_at:.1f} s '
              f'after the advisory; its ensemble took {float(values["recovery_wall_s"]):.1f} s wall')
        print(f'  {"within" if since_motion_s <= FRESHNESS_BUDGET_S else "beyond"} the '
              f'{FRESHNESS_BUDGET_S:g} s freshness budget of the advisory')
        print(f'  recovery: {recovery_reason}')
        print(f'  load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores')


if __name__ == '__main__':
    main()
