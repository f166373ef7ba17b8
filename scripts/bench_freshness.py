#!/usr/bin/env python3
"""Advisory freshness, timed: wall seconds from a change of sea state to the first advisory for
the new sea, in real time with the advisor's default ensemble (the product's promise: 15 s).

    .venv/bin/python scripts/bench_freshness.py [--repeats 3] [--runs N] [--domain-id 158]

fpso_motion (sea state 3) and launch_advisor (``source: sea_state``) run as their own processes
on wall time; once the first prediction is out, fpso_motion's sea state is set to 5 through its
parameter service and the time to the first non-STALE advisory whose values name sea state 5 is
measured. Prints each time with the load average before and after it; asserts nothing (the
behaviour itself is test/test_advisory_freshness.py). Stops only the nodes it started.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from typing import List, Optional

from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')   # as rescue-craft-sim sets it

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402

PROMISE_S = 15.0


def time_one(domain_id: int, runs: Optional[int]) -> float:
    new_sea = sea_state_by_number('5').name
    with GraphUnderTest(domain_id) as g:
        g.start('fpso_motion', {'sea_state': '3', 'seed': 4})
        g.start('launch_advisor', {'source': 'sea_state', **({'n_runs': runs} if runs else {})})
        seen: List = []
        g.node.create_subscription(DiagnosticStatus, 'advisory', lambda m: seen.append((time.monotonic(), m)),
                                   qos.advisory_qos())
        g.spin_until(lambda: any(conversions.level_name(m.level) != 'STALE' for _, m in seen), 600.0,
                     'a first advisory on sea state 3')
        changed_at = time.monotonic()
        g.set_parameters('fpso_motion', {'sea_state': '5'})

        def fresh():
            return [t for t, m in seen if t >= changed_at and conversions.values_dict(m).get('sea_state') == new_sea
                    and conversions.level_name(m.level) != 'STALE']
        g.spin_until(lambda: bool(fresh()), 600.0, 'an advisory for sea state 5')
        return fresh()[0] - changed_at


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--runs', type=int, default=None, help='n_runs (default: config/advisor.yaml)')
    parser.add_argument('--domain-id', type=int, default=int(os.environ.get('ROS_DOMAIN_ID', '158')))
    args = parser.parse_args(argv)
    for k in range(args.repeats):
        before = os.getloadavg()[0]
        elapsed = time_one(args.domain_id, args.runs)
        after = os.getloadavg()[0]
        print(f'run {k + 1}: advisory for the new sea state {elapsed:.1f} s after the change '
              f'({"within" if elapsed <= PROMISE_S else "beyond"} the {PROMISE_S:g} s promise); '
              f'load average {before:.1f} before, {after:.1f} after, {os.cpu_count()} cores', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
