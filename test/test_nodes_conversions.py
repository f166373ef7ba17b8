"""rescue_craft_sim.ros.conversions without middleware: frames, gravity, levels, round trips."""
from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from rescue_craft_sim.decision.advisory import Advisory  # noqa: E402
from rescue_craft_sim.vessel.fpso_motion import RigidMotion, body_point_kinematics  # noqa: E402
from rescue_craft_sim.ros import conversions as c  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402


def test_levels_are_the_message_constants_never_ascii_digits():
    assert c.level_bytes('GO') == DiagnosticStatus.OK == b'\x00'
    assert c.level_bytes('CAUTION') == DiagnosticStatus.WARN
    assert c.level_bytes('NO-GO') == DiagnosticStatus.ERROR
    assert c.level_bytes('STALE') == DiagnosticStatus.STALE != b'3'
    assert c.level_name(DiagnosticStatus.ERROR) == 'NO-GO'
    assert c.level_name(3) == 'STALE'            # rosbags gives an int
    with pytest.raises(c.ConversionError, match='unknown level'):
        c.level_bytes('MAYBE')


def test_roll_is_a_rotation_about_plus_x_launch_side_up():
    roll = 0.2
    x, y, z, w = c.roll_quaternion(roll)
    assert c.roll_from_quaternion(x, y, z, w) == pytest.approx(roll)
    # Rotating +y (outboard) by a positive roll lifts it: z component sin(roll) > 0.
    v = 2 * np.cross([x, y, z], np.cross([x, y, z], [0, 1, 0]) + w * np.array([0, 1, 0]))
    assert (np.array([0, 1, 0]) + v)[2] == pytest.approx(math.sin(roll))


def test_fpso_motion_round_trip_and_nock_kinematics():
    d, v, a = (0.3, -0.4, 0.05), (0.1, 0.2, 0.01), (-0.02, 0.03, 0.001)
    odom, accel = c.fpso_motion_to_messages(12_000_000_000, d, v, a, -5.0)
    t, d2, v2, a2 = c.messages_to_fpso_motion(odom, accel, -5.0)
    assert t == 12.0
    np.testing.assert_allclose(d2, d, atol=1e-12)
    np.testing.assert_allclose(v2, v)
    np.testing.assert_allclose(a2, a)
    assert odom.pose.pose.position.z == pytest.approx(-5.0 - 0.4)
    accel.header.stamp.nanosec += 1           # the two headers do not share one stamp object
    with pytest.raises(c.ConversionError, match='stamps differ'):
        c.messages_to_fpso_motion(odom, accel, -5.0)
    # The nock message carries exact rigid-body kinematics of the core.
    motion = RigidMotion(np.array([12.0]), *(np.array(x, dtype=float).reshape(3, 1) for x in (d, v, a)))
    nock = body_point_kinematics(motion, (31.0, 31.0), -5.0)
    n_odom, n_accel = c.planar_state_to_messages(12.0, nock.position_m[:, 0], nock.velocity_m_s[:, 0],
                                                 nock.acceleration_m_s2[:, 0], d[2], v[2], a[2], 'davit_nock')
    assert n_accel.accel.linear.z == pytest.approx(nock.acceleration_m_s2[1, 0])


def test_imu_reads_specific_force_gravity_included():
    still = c.craft_imu_message(1.0, 0.0, 0.0, (0.0, 0.0), 9.81)
    assert still.linear_acceleration.z == pytest.approx(9.81)
    falling = c.craft_imu_message(1.0, 0.4, 0.0, (0.0, -9.81), 9.81)
    assert math.hypot(falling.linear_acceleration.y, falling.linear_acceleration.z) == pytest.approx(0.0, abs=1e-12)
    heeled = c.craft_imu_message(1.0, 0.3, 0.0, (0.0, 0.0), 9.81)
    assert heeled.linear_acceleration.y == pytest.approx(9.81 * math.sin(0.3))
    assert heeled.linear_acceleration.z == pytest.approx(9.81 * math.cos(0.3))


def test_craft_sample_wire_force_points_from_hook_to_nock():
    phi = 0.1                                  # wire swung outboard
    length, hook_to_cog = 6.0, 2.0
    nock = np.array([31.0, 26.0])
    hook = nock + length * np.array([math.sin(phi), -math.cos(phi)])
    craft = hook + hook_to_cog * np.array([math.sin(phi), -math.cos(phi)])
    sample = {'time_s': 5.0, 'theta_rad': phi, 'craft_y_m': craft[0], 'craft_z_m': craft[1],
              'craft_vy_m_s': 0.0, 'craft_vz_m_s': 0.0, 'craft_ay_m_s2': 0.0, 'craft_az_m_s2': 0.0,
              'nock_y_m': nock[0], 'nock_z_m': nock[1], 'wire_tension_n': 40_000.0}
    previous = dict(sample, time_s=4.98, theta_rad=phi - 0.002)
    odom, accel, imu, wrench = c.craft_sample_to_messages(sample, hook_to_cog, 9.81, previous)
    force = np.array([wrench.wrench.force.y, wrench.wrench.force.z])
    assert np.linalg.norm(force) == pytest.approx(40_000.0)
    np.testing.assert_allclose(force / 40_000.0, [-math.sin(phi), math.cos(phi)], atol=1e-12)
    assert c.wrench_to_tension(wrench) == (5.0, pytest.approx(40_000.0))
    assert odom.twist.twist.angular.x == pytest.approx(0.1)   # backward difference 0.002 rad / 0.02 s


def test_sea_state_and_advisory_round_trips():
    sea = sea_state_by_number(6)
    status = c.sea_state_to_status(sea, 9)
    back, seed = c.status_to_sea_state(status)
    assert (back.hs_m, back.tp_s, back.wind_mean_kn, back.wind_std_kn, seed) == \
        (sea.hs_m, sea.tp_s, sea.wind_mean_kn, sea.wind_std_kn, 9)
    status.values = [kv for kv in status.values if kv.key != 'tp_s']
    with pytest.raises(c.ConversionError, match="'tp_s'"):
        c.status_to_sea_state(status)
    advisory = Advisory('NO-GO', 'NO-GO: collision_force ...', {'n_runs': '30'}, 1797291234.123456)
    msg = c.advisory_to_status(advisory, 'launch_advisor', 'conventional')
    level, reason, values = c.status_to_advisory_fields(msg)
    assert (level, reason, values['n_runs'], values['level']) == ('NO-GO', advisory.reason, '30', 'NO-GO')
    assert float(values['stamp_s']) == pytest.approx(advisory.stamp_s, abs=1e-6)
    assert msg.level == DiagnosticStatus.ERROR
