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

from geometry_msgs.msg import WrenchStamped  # noqa: E402
from std_msgs.msg import String  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from rescue_craft_sim.ros import qos  # noqa: E402
from still_fpso_graph import graph_fixture, still_fpso  # noqa: E402

DOMAIN_ID = 112


graph = graph_fixture(DOMAIN_ID)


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
        for service in ('launch/start', 'launch/start_recovery', 'launch/start_launch_recovery'):
            again = graph.call(Trigger, service)
            assert not again.success and 'a recovery is running' in again.message, again.message
        graph.spin_until(lambda: any(p.data == 'alongside' for p in phases) and len(tension) >= 25, 30.0,
                         'phase alongside and 25 craft samples')
    finally:
        graph.node.destroy_timer(timer)
    # alongside: afloat, free of the wire (hooked on only recovery.alongside_s after the start)
    assert all(abs(t.wrench.force.z) < 1e-9 and abs(t.wrench.force.y) < 1e-9 for t in tension[:25])
