"""Advisory freshness in the live graph (domain 153): after a change of sea state the advisor
predicts for the new sea, and nothing predicted for the old one is published after it.

fpso_motion and launch_advisor run as their own processes on wall time. Once the first
prediction (sea state 3) is out, fpso_motion's sea state is switched to 5 through its parameter
service (what an operator or a wave radar does); the advisor re-predicts on the new
``sea_state`` message. Asserted: an advisory computed for sea state 5 (``values['sea_state']``)
comes, it is a completed prediction (not STALE) with the ensemble asked for, and once it is out
no advisory names sea state 3 again. Nothing here is timed or skipped: the waits are hang guards
(minutes), so a loaded machine makes the test slower, never skipped. How fast the new advisory
comes (the 15 s promise) is a benchmark: scripts/bench_freshness.py (docs/benchmarks.md).
"""
from __future__ import annotations

import time

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402

DOMAIN_ID = 153
RUNS = 30
HANG_GUARD_S = 600.0


def advisory_sea(msg: DiagnosticStatus) -> str:
    return str(conversions.values_dict(msg).get('sea_state', ''))


def test_the_advisory_follows_a_new_sea_state_and_never_returns_to_the_old_one():
    old_sea, new_sea = sea_state_by_number('3').name, sea_state_by_number('5').name
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('fpso_motion', {'sea_state': '3', 'seed': 4})
        g.start('launch_advisor', {'source': 'sea_state', 'n_runs': RUNS})
        advisories = []
        g.node.create_subscription(DiagnosticStatus, 'advisory',
                                   lambda msg: advisories.append((time.monotonic(), msg)), qos.advisory_qos())
        g.spin_until(lambda: any(conversions.level_name(m.level) != 'STALE' for _, m in advisories),
                     HANG_GUARD_S, 'a first advisory on sea state 3 (the kernels may compile first)')
        assert advisory_sea(advisories[-1][1]) == old_sea
        changed_at = time.monotonic()
        g.set_parameters('fpso_motion', {'sea_state': '5'})

        def fresh():
            return [(t, m) for t, m in advisories if t >= changed_at and advisory_sea(m) == new_sea
                    and conversions.level_name(m.level) != 'STALE']
        g.spin_until(lambda: bool(fresh()), HANG_GUARD_S, 'an advisory for sea state 5')
        first_new_at, first_new = fresh()[0]
        g.spin_for(3.0)   # heartbeats after it
    print(f'advisory for the new sea state {first_new_at - changed_at:.1f} s after the change (not asserted)')
    values = conversions.values_dict(first_new)
    assert int(values['n_runs']) == RUNS and values['source'] == 'sea_state'
    after = [m for t, m in advisories if t > first_new_at]
    assert after, 'no heartbeat after the new advisory'
    assert all(advisory_sea(m) == new_sea for m in after if advisory_sea(m)), \
        [advisory_sea(m) for m in after]
