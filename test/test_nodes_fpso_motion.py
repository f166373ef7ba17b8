"""fpso_motion over real DDS: message content, latched sea state, parameter validation.

ROS_DOMAIN_ID 40 (this module). The RAO table is a test table written into tmp_path, so
the test does not depend on the shipped default.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import AccelStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402

from rescue_craft_sim.vessel.fpso_motion import RigidMotion, body_point_kinematics, load_fpso_geometry  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest, write_test_rao  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402



DOMAIN_ID = 40


@pytest.fixture(scope='module')
def graph(tmp_path_factory):
    rao = write_test_rao(tmp_path_factory.mktemp('rao'))
    with GraphUnderTest(DOMAIN_ID) as g:
        g.rao_path = rao
        g.start('fpso_motion', {'rao_file': str(rao), 'sea_state': '6', 'rate_hz': 20.0, 'seed': 3})
        yield g


def _by_stamp(messages):
    return {conversions.stamp_to_ns(m.header.stamp): m for m in messages}


def test_nock_motion_is_the_exact_kinematics_of_the_published_cog_motion(graph):
    fpso_odom = graph.collect(Odometry, 'fpso/odom', qos.SENSOR)
    fpso_accel = graph.collect(AccelStamped, 'fpso/accel', qos.SENSOR)
    nock_odom = graph.collect(Odometry, 'nock/odom', qos.SENSOR)
    nock_accel = graph.collect(AccelStamped, 'nock/accel', qos.SENSOR)
    graph.spin_until(lambda: min(len(fpso_accel), len(nock_accel)) >= 30, 30.0, '30 motion samples')
    geometry = load_fpso_geometry()
    fo, fa, no, na = (_by_stamp(m) for m in (fpso_odom, fpso_accel, nock_odom, nock_accel))
    common = sorted(set(fo) & set(fa) & set(no) & set(na))
    assert len(common) >= 20
    # Stamps lie on the 20 Hz grid (k / rate_hz) and are 50 ms apart.
    steps = np.diff(common) * 1e-9
    assert np.allclose(steps[steps < 0.075], 0.05, atol=1e-6)
    assert np.all(np.array(common) % 50_000_000 == 0)
    samples = [conversions.messages_to_fpso_motion(fo[k], fa[k], geometry.cog_z_m) for k in common]
    t = np.array([s[0] for s in samples])
    motion = RigidMotion(t, *(np.stack([s[i] for s in samples], axis=1) for i in (1, 2, 3)))
    roll_activity = np.max(np.abs(motion.displacement[2])) + np.max(np.abs(motion.velocity[2]))
    assert roll_activity > 1e-3, 'sea state 6 must roll the FPSO'
    nock = body_point_kinematics(motion, geometry.nock_body_m, geometry.cog_z_m)
    got_position = np.array([[no[k].pose.pose.position.y, no[k].pose.pose.position.z] for k in common]).T
    # the twist is in the child frame (nav_msgs/Odometry): rotated back into world by the nock's roll
    got_velocity = np.array([conversions.planar_twist(no[k])[:2] for k in common]).T
    got_accel = np.array([[na[k].accel.linear.y, na[k].accel.linear.z] for k in common]).T
    np.testing.assert_allclose(got_position, nock.position_m, atol=1e-9)
    np.testing.assert_allclose(got_velocity, nock.velocity_m_s, atol=1e-9)
    np.testing.assert_allclose(got_accel, nock.acceleration_m_s2, atol=1e-9)
    # The nock carries the FPSO's roll; frames are as documented.
    k = common[0]
    roll = conversions.roll_from_quaternion(*(getattr(no[k].pose.pose.orientation, a) for a in 'xyzw'))
    assert roll == pytest.approx(motion.displacement[2, 0], abs=1e-12)
    assert no[k].header.frame_id == 'world' and fo[k].child_frame_id == 'fpso_cog'
    # The CoG sits at z_G + heave (about -5 m), the nock about 26 m above the water.
    assert fo[k].pose.pose.position.z == pytest.approx(geometry.cog_z_m + motion.displacement[1, 0])
    assert 15.0 < no[k].pose.pose.position.z < 37.0


def test_sea_state_is_latched_and_a_bad_parameter_is_rejected_with_a_reason(graph):
    sea_msgs = graph.collect(DiagnosticStatus, 'sea_state', qos.LATCHED)  # a late subscriber
    graph.spin_until(lambda: len(sea_msgs) >= 1, 20.0, 'latched sea_state')
    sea, seed = conversions.status_to_sea_state(sea_msgs[-1])
    assert sea.hs_m == sea_state_by_number(6).hs_m and seed == 3
    assert sea_msgs[-1].level == DiagnosticStatus.OK and isinstance(sea_msgs[-1].level, bytes)

    bad_values = {'hs_m': -1.0, 'rate_hz': 0.0, 'sea_state': '12', 'tp_s': math.nan, 'seed': -4,
                  'spectrum': 'pierson'}
    for name, value in bad_values.items():
        (result,) = graph.set_parameters('fpso_motion', {name: value})
        assert not result.successful, name
        assert name in result.reason, result.reason
    assert 'unknown sea state' in graph.set_parameters('fpso_motion', {'sea_state': '12'})[0].reason
    # Last good values kept, node still publishing.
    assert graph.get_parameters('fpso_motion', ['hs_m', 'rate_hz', 'sea_state']) == [3.25, 20.0, '6']
    count = len(sea_msgs)
    (ok,) = graph.set_parameters('fpso_motion', {'sea_state': '2'})
    assert ok.successful, ok.reason
    graph.spin_until(lambda: len(sea_msgs) > count, 20.0, 'sea_state update')
    sea, _ = conversions.status_to_sea_state(sea_msgs[-1])
    assert sea.hs_m == sea_state_by_number(2).hs_m
    accel = graph.collect(AccelStamped, 'nock/accel', qos.SENSOR)
    graph.spin_until(lambda: len(accel) >= 5, 20.0, 'motion after the change')
    assert graph.supervisor.find('fpso_motion').running()
