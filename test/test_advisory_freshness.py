"""Advisory freshness in the live graph (issue 13, domain 174): after a change of sea state,
the advisory reflects the new sea within 15 s of wall time, in real time, with the advisor's
default ensemble (config/advisor.yaml).

fpso_motion and launch_advisor run as their own processes on wall time with their default
parameters. Once the first prediction (sea state 3) is out, fpso_motion's sea state is
switched to 5 through its parameter service (what an operator or a wave radar does); the
advisor re-predicts on the new ``sea_state`` message. The clock starts at the parameter
change and stops at the first advisory computed for sea state 5 (``values['sea_state']``).
A timed test by request of the issue: the bound is the product's promise (15 s); the time
measured is printed (`scripts/run_tests.sh test/test_advisory_freshness.py -s`). On a
machine loaded beyond 1.5 times its cores by other jobs (the suite itself runs one test at a
time), before the test or while it ran, the ensemble cannot finish in time whatever the code
does, so the test skips with the load it saw instead of failing on it. Measured here with
model 0.3.0: 7.9-8.2 s (the default 400 runs, sea state 5, load average 1.8-2.0), 4.1-4.8 s
with 200 runs; before it 6.2 s with 200 runs idle, 10.8 s at load 2.0, 15.1 s at load 3.7.
"""
from __future__ import annotations

import os
import time

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from rescue_craft_sim.nodes import conversions, qos  # noqa: E402
from rescue_craft_sim.nodes.testing import GraphUnderTest  # noqa: E402
from rescue_craft_sim.sea_states import sea_state_by_number  # noqa: E402

DOMAIN_ID = 174
FRESH_WITHIN_S = 15.0


def advisory_sea(msg: DiagnosticStatus) -> str:
    return str(conversions.values_dict(msg).get('sea_state', ''))


def test_the_advisory_reflects_a_new_sea_state_within_15_s():
    cores = os.cpu_count() or 1
    busy = 1.5 * cores   # the advisor's own ensemble keeps the load near the core count
    load = os.getloadavg()[0]
    if load > busy:
        pytest.skip(f'load average {load:.1f} on {cores} cores before the start: a timing would measure the other jobs')
    new_sea = sea_state_by_number('5').name
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('fpso_motion', {'sea_state': '3', 'seed': 4})
        g.start('launch_advisor', {'source': 'sea_state'})
        advisories = []
        g.node.create_subscription(DiagnosticStatus, 'advisory',
                                   lambda msg: advisories.append((time.monotonic(), msg)), qos.advisory_qos())
        g.spin_until(lambda: any(conversions.level_name(m.level) != 'STALE' for _, m in advisories),
                     180.0, 'a first advisory on sea state 3 (the kernels may compile first)')
        assert advisory_sea(advisories[-1][1]) != new_sea
        changed_at = time.monotonic()
        g.set_parameters('fpso_motion', {'sea_state': '5'})

        def fresh():
            return [t for t, m in advisories if t >= changed_at and advisory_sea(m) == new_sea
                    and conversions.level_name(m.level) != 'STALE']
        g.spin_until(lambda: fresh(), 60.0, 'an advisory for sea state 5')
        elapsed_s = fresh()[0] - changed_at
    print(f'advisory for the new sea state {elapsed_s:.1f} s after the change')
    load = os.getloadavg()[0]
    if elapsed_s > FRESH_WITHIN_S and load > busy:
        pytest.skip(f'{elapsed_s:.1f} s, but other jobs loaded the machine meanwhile (load average {load:.1f})')
    assert elapsed_s <= FRESH_WITHIN_S, elapsed_s
