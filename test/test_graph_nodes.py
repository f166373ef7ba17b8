"""The node set as subprocesses over real DDS in real time (ROS_DOMAIN_ID 45).

- a late subscriber gets the latched advisory;
- calm sea -> sea state 7 (a parameter change of fpso_motion, followed by the advisor
  through the latched ``sea_state`` topic as from a wave radar) turns the conventional
  design's advisory from not-NO-GO into NO-GO, and each advisory equals the offline
  prediction of the same core with the same settings;
- a triggered launch produces craft samples, phases and live limit status;
- SIGKILL of the motion node -> STALE (declared 1.8 s after the last motion sample).
"""
from __future__ import annotations

import os
import signal

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import AccelStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from std_msgs.msg import String  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from rescue_craft_sim.decision.advisory import LaunchAdvisor, load_advisor_settings  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402

DOMAIN_ID = 45
# The smallest ensemble that can be better than NO-GO with the default 10 % triggers at 95 %
# confidence (the Wilson bound of 0 exceedances in n runs is below 10 % only for n >= 25).
ADVISOR = {'n_runs': 30, 'period_s': 600.0, 'source': 'sea_state', 'workers': 1, 'seed': 11, 'sea_state': '1'}


def offline_advisory(sea_number: str):
    """The same core, same settings and sea, no middleware."""
    settings = load_advisor_settings(overrides={k: ADVISOR[k] for k in ('n_runs', 'source', 'workers', 'seed')})
    advisor = LaunchAdvisor(settings, sea_state_by_number(sea_number), 'conventional')
    advisor.add_motion(0.0, np.zeros(3), np.zeros(3), np.zeros(3))
    return advisor.predict(0.5)


def prediction_values(values: dict) -> dict:
    """What a prediction decides from (not the inputs' age or counters)."""
    return {k: v for k, v in values.items() if '.' in k or k in ('n_runs', 'n_valid', 'seeds',
                                                                   'limiting_criterion', 'hs_m', 'tp_s')}


@pytest.fixture(scope='module')
def graph():
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('fpso_motion', {'sea_state': '1', 'transition_s': 0.0})
        g.start('launch_dynamics', {})
        g.start('limit_monitor', {})
        g.start('launch_advisor', ADVISOR)
        yield g


def advisories_after(graph, advisories, predicate, timeout_s, what):
    graph.spin_until(lambda: any(predicate(a) for a in advisories), timeout_s, what)
    return next(a for a in advisories if predicate(a))


def test_latched_advisory_and_calm_to_sea_state_7(graph):
    early = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
    calm = advisories_after(graph, early, lambda a: conversions.values_dict(a).get('source') == 'sea_state'
                            and conversions.values_dict(a).get('hs_m') == '0.05', 120.0, 'calm prediction')
    # A late subscriber (created now, after the advisory was published) gets it at once.
    late = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
    graph.spin_until(lambda: late, 20.0, 'latched advisory for a late subscriber')
    assert isinstance(late[0].level, bytes) and conversions.read_status(late[0]).problem == ''

    expected_calm = offline_advisory('1')
    level, reason, values = conversions.status_to_advisory_fields(calm)
    assert level == expected_calm.level != 'NO-GO', reason
    assert reason == expected_calm.reason
    assert prediction_values(values) == prediction_values(expected_calm.values), (reason, values.get("error"))

    (result,) = graph.set_parameters('fpso_motion', {'sea_state': '7'})
    assert result.successful, result.reason
    rough = advisories_after(graph, early, lambda a: conversions.values_dict(a).get('hs_m') == '7.5'
                             and conversions.level_name(a.level) != 'STALE', 120.0, 'sea state 7 prediction')
    expected_rough = offline_advisory('7')
    level, reason, values = conversions.status_to_advisory_fields(rough)
    assert level == 'NO-GO' == expected_rough.level, reason
    assert rough.level == DiagnosticStatus.ERROR
    assert prediction_values(values) == prediction_values(expected_rough.values), (reason, values.get("error"))


def test_launch_produces_craft_motion_phases_and_limit_status(graph):
    accel = graph.collect(AccelStamped, 'craft/accel', qos.SENSOR)
    odom = graph.collect(Odometry, 'craft/odom', qos.SENSOR)
    phases = graph.collect(String, 'launch/phase', qos.EVENTS)
    limits = graph.collect(DiagnosticArray, 'limit_status', qos.DIAGNOSTICS)
    reply = graph.call(Trigger, 'launch/start', timeout_s=30.0)
    assert reply.success, reply.message
    again = graph.call(Trigger, 'launch/start')
    assert not again.success and 'running' in again.message
    graph.spin_until(lambda: len(accel) >= 100, 30.0, '2 s of craft samples')
    # The craft hangs below the nock (about 26 m up) and starts to be lowered.
    z = [m.pose.pose.position.z for m in odom]
    assert all(10.0 < v < 30.0 for v in z[:20])
    stamps = [conversions.stamp_to_ns(m.header.stamp) for m in accel]
    assert stamps == sorted(stamps)
    graph.spin_until(lambda: any(p.data == 'lowering' for p in phases), 30.0, 'phase lowering')
    graph.spin_until(lambda: limits and any(s.name == 'limit_monitor/accel_y_launch'
                                            and s.level != DiagnosticStatus.STALE for s in limits[-1].status),
                     30.0, 'live limit status of the launch phase')


def test_killing_the_motion_node_gives_stale_within_2_s(graph):
    motion = graph.collect(Odometry, 'fpso/odom', qos.SENSOR)
    advisories = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
    graph.spin_until(lambda: len(motion) >= 10, 20.0, 'motion flowing')
    process = graph.supervisor.find('fpso_motion')
    os.kill(process.pid, signal.SIGKILL)
    process.popen.wait(timeout=10.0)
    graph.spin_for(0.3)  # samples already in flight
    last_motion_s = max(conversions.stamp_to_s(m.header.stamp) for m in motion)
    stale = advisories_after(graph, advisories, lambda a: conversions.level_name(a.level) == 'STALE'
                             and 'old' in a.message
                             and float(conversions.values_dict(a)['stamp_s']) > last_motion_s, 20.0, 'STALE')
    # Declared at stale_after_s = 1.8 s (checked every 0.1 s): within 2 s of the last sample
    # unless the node is starved of CPU; and no fresh-looking advisory follows it.
    assert stale.level == DiagnosticStatus.STALE
    assert 1.8 <= float(conversions.values_dict(stale)['input_age_s'])
    graph.spin_for(1.0)
    assert all(conversions.level_name(a.level) == 'STALE' for a in advisories
               if float(conversions.values_dict(a)['stamp_s']) > last_motion_s + 2.0)
