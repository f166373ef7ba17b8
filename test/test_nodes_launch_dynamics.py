"""launch_dynamics over real DDS (ROS_DOMAIN_ID 42): this test is the FPSO, lying still.

With the FPSO still, the craft hangs plumb below the nock at the static hang tension
(M_rc + M_lock) g, its IMU reads +g along its up axis and its kinematic acceleration is
zero; one craft sample comes per motion sample, stamped on the motion grid; the phase
goes stowed -> lowering; the launch refuses to start before any motion, and while one runs.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from geometry_msgs.msg import AccelStamped, WrenchStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs.msg import Imu  # noqa: E402
from std_msgs.msg import String  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from still_fpso_graph import GEOMETRY, RATE_HZ, graph_fixture, still_fpso  # noqa: E402

DOMAIN_ID = 42


graph = graph_fixture(DOMAIN_ID)


def test_refuses_to_start_without_motion(graph):
    reply = graph.call(Trigger, 'launch/start', timeout_s=30.0)
    assert not reply.success and 'no FPSO motion' in reply.message


def test_still_fpso_static_hang_then_lowering(graph):
    accel = graph.collect(AccelStamped, 'craft/accel', qos.SENSOR)
    odom = graph.collect(Odometry, 'craft/odom', qos.SENSOR)
    imu = graph.collect(Imu, 'craft/imu', qos.SENSOR)
    tension = graph.collect(WrenchStamped, 'wire/tension', qos.SENSOR)
    phases = graph.collect(String, 'launch/phase', qos.EVENTS)
    graph.spin_until(lambda: phases and phases[-1].data == 'stowed', 20.0, 'latched phase stowed')
    timer = still_fpso(graph)
    try:
        graph.spin_for(0.5)
        reply = graph.call(Trigger, 'launch/start')
        assert reply.success, reply.message
        assert not graph.call(Trigger, 'launch/start').success  # one launch at a time
        graph.spin_until(lambda: len(tension) >= 25 and len(imu) >= 25, 30.0, '25 craft samples')
        graph.spin_until(lambda: any(p.data == 'lowering' for p in phases), 60.0, 'phase lowering')
    finally:
        graph.node.destroy_timer(timer)
    config = load_launch_config('conventional')
    weight_n = (config.craft.mass_kg + config.wire.hook_mass_kg) * 9.81
    first = tension[0]
    force = np.array([first.wrench.force.y, first.wrench.force.z])
    assert np.linalg.norm(force) == pytest.approx(weight_n, rel=0.01)
    # the craft starts hanging in equilibrium with the wind of that moment (spec v4: gusts are
    # a function of absolute time, sea state 1: a few knots, < 0.5 % of the weight), so the
    # wire leans by F_wind / W and the craft sits off plumb by the hang times that ratio
    assert abs(force[0]) < 5e-3 * weight_n
    nock_y, nock_z = GEOMETRY.nock_body_m[0], GEOMETRY.davit_nock_height_m
    craft = odom[0].pose.pose.position
    hang_m = nock_z - craft.z                            # wire + hook-to-CoG, a few metres
    assert abs(craft.y - nock_y) == pytest.approx(hang_m * abs(force[0] / force[1]), abs=2e-4)
    assert config.wire.hook_to_cog_m + config.wire.initial_length_m == pytest.approx(hang_m, abs=0.05)
    assert math.hypot(accel[0].accel.linear.y, accel[0].accel.linear.z) < 1e-3
    assert imu[0].linear_acceleration.z == pytest.approx(9.81, abs=1e-3)
    # One craft sample per motion sample, on the motion grid, in order.
    stamps = np.array([conversions.stamp_to_ns(m.header.stamp) for m in accel])
    assert np.all(np.diff(stamps) > 0)
    steps = np.diff(stamps) * 1e-9 * RATE_HZ            # in motion periods (gaps are the probe's)
    assert np.median(steps) == pytest.approx(1.0, abs=1e-4)
    assert np.allclose(steps, np.round(steps), atol=1e-4)
