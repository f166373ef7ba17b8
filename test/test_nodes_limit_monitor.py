"""limit_monitor over real DDS (ROS_DOMAIN_ID 44): this test plays the craft.

A 0.7 g upward craft acceleration in the launch phase reaches Nordforsk level 2 (0.65 g)
but not level 3 (1.0 g): CAUTION under the default (spec v4) policy; 60 kN of wire tension is
above MBL/6 (49.7 kN): NO-GO.
A craft IMU (specific force, gravity included) reading a craft hanging still at a heel is
zero kinematic acceleration: no criterion moves. NaN samples are rejected and counted.
"""
from __future__ import annotations

import math

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import AccelStamped, WrenchStamped  # noqa: E402
from sensor_msgs.msg import Imu  # noqa: E402
from std_msgs.msg import String  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 44
G = 9.81


@pytest.fixture(scope='module')
def graph():
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('limit_monitor', {'publish_rate_hz': 10.0})
        g.pubs = {topic: g.node.create_publisher(kind, topic, q) for topic, kind, q in (
            ('craft/accel', AccelStamped, qos.SENSOR), ('craft/imu', Imu, qos.SENSOR),
            ('wire/tension', WrenchStamped, qos.SENSOR), ('launch/phase', String, qos.EVENTS))}
        for topic in g.pubs:
            g.wait_for_subscriber(topic)
        g.status = g.collect(DiagnosticArray, 'limit_status', qos.DIAGNOSTICS)
        yield g


def criteria(graph) -> dict:
    if not graph.status:
        return {}
    return {s.name.split('/', 1)[-1] if '/' in s.name else 'summary': s for s in graph.status[-1].status}


def wait_level(graph, name, level, what):
    graph.spin_until(lambda: name in criteria(graph) and criteria(graph)[name].level == conversions.level_bytes(level),
                     20.0, what)


def accel(t_s, a_y, a_z):
    msg = AccelStamped()
    msg.header.stamp = conversions.s_to_stamp(t_s)
    msg.header.frame_id = 'world'
    msg.accel.linear.y, msg.accel.linear.z = a_y, a_z
    return msg


def test_live_levels_from_acceleration_and_tension(graph):
    graph.pubs['launch/phase'].publish(String(data='lowering'))
    wait_level(graph, 'summary', 'STALE', 'monitor up')
    for k in range(5):
        graph.pubs['craft/accel'].publish(accel(10.0 + 0.02 * k, 0.01 * G, 0.1 * G))
    wait_level(graph, 'accel_z_up_launch', 'GO', '0.1 g up is GO')
    graph.pubs['craft/accel'].publish(accel(10.2, 0.0, 0.7 * G))
    wait_level(graph, 'accel_z_up_launch', 'CAUTION', '0.7 g up is CAUTION')
    status = criteria(graph)['accel_z_up_launch']
    values = conversions.values_dict(status)
    assert float(values['value']) == pytest.approx(0.7, rel=1e-4)
    assert float(values['threshold']) == pytest.approx(1.0)  # the next worse level: NO-GO at 1.0 g
    assert status.level == DiagnosticStatus.WARN and isinstance(status.level, bytes)
    graph.pubs['wire/tension'].publish(conversions.tension_wrench_message(10.3, 60_000.0, 0.05))
    wait_level(graph, 'wire_tension', 'NO-GO', '60 kN is NO-GO')
    assert float(conversions.values_dict(criteria(graph)['wire_tension'])['value']) == pytest.approx(60_000.0)
    wait_level(graph, 'summary', 'NO-GO', 'summary follows the worst criterion')
    graph.pubs['craft/accel'].publish(accel(10.4, math.nan, 0.0))
    graph.spin_until(lambda: conversions.values_dict(criteria(graph)['summary']).get('rejected_non_finite') == '1',
                     20.0, 'NaN counted')


def test_imu_input_removes_gravity(graph):
    (result,) = graph.set_parameters('limit_monitor', {'acceleration_source': 'imu'})
    assert result.successful, result.reason
    assert graph.call(Trigger, '/limit_monitor/reset').success
    wait_level(graph, 'accel_z_up_launch', 'STALE', 'peaks cleared')
    heel = 0.3
    for k in range(5):  # hanging still at 0.3 rad heel: reads +g along the craft's up axis
        imu = conversions.craft_imu_message(20.0 + 0.02 * k, heel, 0.0, (0.0, 0.0), 9.81)
        assert imu.linear_acceleration.z == pytest.approx(G * math.cos(heel))
        graph.pubs['craft/imu'].publish(imu)
    wait_level(graph, 'accel_z_up_launch', 'GO', 'IMU samples judged')
    for name in ('accel_y_launch', 'accel_z_up_launch', 'accel_z_down_launch'):
        assert float(conversions.values_dict(criteria(graph)[name])['value']) == pytest.approx(0.0, abs=1e-9)
    (bad,) = graph.set_parameters('limit_monitor', {'publish_rate_hz': -1.0})
    assert not bad.successful and 'publish_rate_hz' in bad.reason
    assert graph.supervisor.find('limit_monitor').running()
