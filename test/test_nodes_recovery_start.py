"""launch_dynamics' ``launch/start_recovery`` over real DDS (ROS_DOMAIN_ID 112): this test is the
FPSO, lying still, in sea state 1.

The recovery refuses to start before any motion; with motion it starts at the newest stamp,
the craft alongside (``launch/phase`` 'alongside'), afloat and free of the wire (no wire
tension); while it runs neither a launch nor a second recovery starts. (The recovery's run
itself, fed in pieces against the offline one, and its later phases: test/test_live_recovery.py.)
"""
from __future__ import annotations

import pytest

rclpy = pytest.importorskip('rclpy')

from geometry_msgs.msg import AccelStamped, WrenchStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from std_msgs.msg import String  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 112
GEOMETRY = load_fpso_geometry()
RATE_HZ = 50


@pytest.fixture(scope='module')
def graph():
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('launch_dynamics', {'sea_state': '1', 'sea_state_input': 'parameters', 'seed': 4})
        g.odom = g.node.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        g.accel = g.node.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        g.wait_for_subscriber('fpso/odom')
        g.wait_for_subscriber('fpso/accel')
        yield g


def still_fpso(graph):
    """A 50 Hz timer in the probe publishing a motionless FPSO at its ROS time."""
    def tick():
        k = graph.node.get_clock().now().nanoseconds * RATE_HZ // 1_000_000_000
        odom, accel = conversions.fpso_motion_to_messages(int(k * 1_000_000_000 // RATE_HZ), (0.0, 0.0, 0.0),
                                                          (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), GEOMETRY.cog_z_m)
        graph.odom.publish(odom)
        graph.accel.publish(accel)
    return graph.node.create_timer(1.0 / RATE_HZ, tick)


def test_a_recovery_starts_alongside_and_refuses_while_it_runs(graph):
    reply = graph.call(Trigger, 'launch/start_recovery', timeout_s=30.0)
    assert not reply.success and 'no FPSO motion' in reply.message
    phases = graph.collect(String, 'launch/phase', qos.EVENTS)
    tension = graph.collect(WrenchStamped, 'wire/tension', qos.SENSOR)
    graph.spin_until(lambda: phases and phases[-1].data == 'stowed', 20.0, 'latched phase stowed')
    timer = still_fpso(graph)
    try:
        graph.spin_for(0.5)
        reply = graph.call(Trigger, 'launch/start_recovery')
        assert reply.success and 'recovery 1 started' in reply.message and 'hook-on at' in reply.message, \
            reply.message
        for service in ('launch/start', 'launch/start_recovery'):
            again = graph.call(Trigger, service)
            assert not again.success and 'a recovery is running' in again.message, again.message
        graph.spin_until(lambda: any(p.data == 'alongside' for p in phases) and len(tension) >= 25, 30.0,
                         'phase alongside and 25 craft samples')
    finally:
        graph.node.destroy_timer(timer)
    # alongside: afloat, free of the wire (hooked on only recovery.alongside_s after the start)
    assert all(abs(t.wrench.force.z) < 1e-9 and abs(t.wrench.force.y) < 1e-9 for t in tension[:25])
