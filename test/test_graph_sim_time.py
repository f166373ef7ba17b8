"""use_sim_time + /clock (ROS_DOMAIN_ID 46): the graph runs faster than real time and gives
the same advisory as the offline computation with the same seed.

fpso_motion and launch_advisor run on simulated time from graph_driver's /clock at 4x
real time (at 4x the advisor's 2 x 200 motion messages per wall second leave room on 2
cores; scripts/bench_graph.py measures higher factors). Every stamp is simulated time.
"""
from __future__ import annotations

import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402

from rescue_craft_sim.decision.advisory import LaunchAdvisor, load_advisor_settings  # noqa: E402
from rescue_craft_sim.supervisor.graph import node_command  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402

DOMAIN_ID = 46
RATE_FACTOR = 4.0
ADVISOR = {'n_runs': 30, 'seed': 5, 'period_s': 600.0, 'source': 'sea_state', 'workers': 1,
           'sea_state': '3'}


def test_sim_time_faster_than_real_time_and_same_advisory_as_offline():
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('fpso_motion', {'sea_state': '3', 'seed': 5}, use_sim_time=True)
        g.start('launch_advisor', ADVISOR, use_sim_time=True)
        motion = []
        g.node.create_subscription(Odometry, 'fpso/odom', lambda m: motion.append(
            (conversions.stamp_to_s(m.header.stamp), time.monotonic())), qos.SENSOR)
        advisories = g.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
        g.supervisor.start('graph_driver', node_command('graph_driver', {
            'sim_time': True, 'rate_factor': RATE_FACTOR, 'duration_s': 600.0, 'trigger_at_s': -1.0,
            'expected_clock_subscribers': 2}, module_only=True),
            stdout=open(g.log_dir / 'graph_driver.log', 'w'))

        def predicted():
            return [a for a in advisories if conversions.values_dict(a).get('source') == 'sea_state']
        g.spin_until(lambda: predicted(), 120.0, 'a completed prediction under sim time')
        g.spin_until(lambda: len(motion) > 200, 30.0, 'motion samples')
    stamps = np.array(motion)
    # Simulated time (the stamps) advanced faster than the wall clock that received them.
    sim_span = stamps[-1, 0] - stamps[0, 0]
    wall_span = stamps[-1, 1] - stamps[0, 1]
    assert sim_span > 2.0 * wall_span, (sim_span, wall_span)
    assert stamps[0, 0] < 1e6  # simulated time from 1 s, not the wall clock's 1.8e9 s

    advisory = predicted()[0]
    level, reason, values = conversions.status_to_advisory_fields(advisory)
    settings = load_advisor_settings(overrides={k: ADVISOR[k] for k in ('n_runs', 'seed', 'source', 'workers')})
    offline = LaunchAdvisor(settings, sea_state_by_number('3'), 'conventional')
    stamp_s = float(values['stamp_s'])
    offline.add_motion(stamp_s - 0.1, np.zeros(3), np.zeros(3), np.zeros(3))
    expected = offline.predict(stamp_s)
    assert (level, reason) == (expected.level, expected.reason)
    decided = [k for k in expected.values if '.' in k] + ['n_runs', 'n_valid', 'seeds', 'limiting_criterion']
    assert {k: values[k] for k in decided} == {k: expected.values[k] for k in decided}
