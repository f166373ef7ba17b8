"""The scene node over real DDS (ROS_DOMAIN_ID 50): this test plays fpso_motion and
launch_dynamics; the MarkerArray on ``scene`` puts the craft box on the published craft
pose and the davit head and the wire's top on the published nock, and drops the wire once
the hook is released. Prints the node's CPU share at 10 Hz (a benchmark: printed, not asserted)."""
from __future__ import annotations

import math
import os
import time

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import WrenchStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from std_msgs.msg import String  # noqa: E402
from visualization_msgs.msg import Marker, MarkerArray  # noqa: E402

from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.nodes.scene import SCENE_QOS  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402

DOMAIN_ID = 50
CONFIG = load_launch_config('conventional')


def odom(t_s, y, z, roll, child):
    msg = Odometry()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = conversions.s_to_stamp(t_s), 'world', child
    msg.pose.pose.position.y, msg.pose.pose.position.z = y, z
    qx, _qy, _qz, qw = conversions.roll_quaternion(roll)
    msg.pose.pose.orientation.x, msg.pose.pose.orientation.w = qx, qw
    return msg


def wrench(t_s, fy, fz):
    msg = WrenchStamped()
    msg.header.stamp, msg.header.frame_id = conversions.s_to_stamp(t_s), 'world'
    msg.wrench.force.y, msg.wrench.force.z = fy, fz
    return msg


def cpu_s(pid: int) -> float:
    fields = open(f'/proc/{pid}/stat').read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def markers_of(array):
    return {(m.ns, m.id): m for m in array.markers}


def test_scene_markers_follow_the_published_poses():
    with GraphUnderTest(DOMAIN_ID) as g:
        process = g.start('scene', {'publish_rate_hz': 10.0})
        pubs = {topic: g.node.create_publisher(kind, topic, q) for topic, kind, q in (
            ('fpso/odom', Odometry, qos.SENSOR), ('nock/odom', Odometry, qos.SENSOR),
            ('craft/odom', Odometry, qos.SENSOR), ('wire/tension', WrenchStamped, qos.SENSOR),
            ('launch/phase', String, qos.EVENTS), ('sea_state', DiagnosticStatus, qos.LATCHED))}
        scenes = g.collect(MarkerArray, 'scene', SCENE_QOS)
        for topic in pubs:
            g.wait_for_subscriber(topic)
        fpso = CONFIG.fpso
        roll = 0.02
        nock = (fpso.beam_m / 2 + fpso.davit_outreach_m + 0.3, fpso.davit_nock_height_m - 0.4)
        theta, craft = 0.05, (nock[0] + 0.4, 14.0)
        t_s = 100.0
        pubs['fpso/odom'].publish(odom(t_s, 0.2, fpso.cog_z_m + 0.1, roll, 'fpso_cog'))
        pubs['nock/odom'].publish(odom(t_s, *nock, roll, 'davit_nock'))
        pubs['craft/odom'].publish(odom(t_s, *craft, theta, 'craft_cog'))
        pubs['wire/tension'].publish(wrench(t_s, -3.0e4 * math.sin(0.03), 3.0e4 * math.cos(0.03)))
        pubs['launch/phase'].publish(String(data='lowering'))
        g.spin_until(lambda: scenes and ('craft', 0) in markers_of(scenes[-1])
                     and markers_of(scenes[-1])[('craft', 0)].pose.position.z == craft[1], 20.0,
                     'a scene with the craft')
        scene = markers_of(scenes[-1])
        box = scene[('craft', 0)]
        assert box.header.frame_id == 'world' and box.type == Marker.CUBE
        assert (box.pose.position.y, box.pose.position.z) == pytest.approx(craft, abs=1e-12)
        assert conversions.roll_from_quaternion(box.pose.orientation.x, box.pose.orientation.y,
                                                box.pose.orientation.z, box.pose.orientation.w) == pytest.approx(theta)
        assert (box.scale.x, box.scale.y, box.scale.z) == (CONFIG.craft.length_m, CONFIG.craft.beam_m,
                                                           CONFIG.craft.height_m)
        head = scene[('davit', 1)].pose.position
        assert (head.y, head.z) == pytest.approx(nock, abs=1e-12)
        wire = scene[('wire', 0)]
        assert wire.action == Marker.ADD and wire.type == Marker.LINE_STRIP
        top, hook = wire.points
        assert (top.y, top.z) == pytest.approx(nock, abs=1e-12)
        l_rc = CONFIG.wire.hook_to_cog_m
        assert (hook.y, hook.z) == pytest.approx((craft[0] - l_rc * math.sin(theta), craft[1] + l_rc * math.cos(theta)))
        assert conversions.stamp_to_s(box.header.stamp) == pytest.approx(t_s)
        assert 'lowering' in scene[('label', 0)].text and '30.0 kN' in scene[('label', 0)].text
        # released: the wire and the hook go
        pubs['launch/phase'].publish(String(data='released'))
        g.spin_until(lambda: markers_of(scenes[-1])[('wire', 0)].action == Marker.DELETE, 20.0, 'the wire deleted')
        # the sea surface of the published sea state replaces the still waterline
        pubs['sea_state'].publish(conversions.sea_state_to_status(sea_state_by_number('5'), 7))
        g.spin_until(lambda: 'no sea_state' not in markers_of(scenes[-1])[('label', 0)].text, 20.0,
                     'a scene with the sea')
        assert len({p.z for p in markers_of(scenes[-1])[('sea', 0)].points}) > 10
        # benchmark: the node's CPU over 10 s of 10 Hz scenes, inputs at 20 Hz (printed, not asserted)
        before_cpu, before_wall, count = cpu_s(process.pid), time.monotonic(), len(scenes)
        t_end = time.monotonic() + 10.0
        while time.monotonic() < t_end:
            t_s += 0.05
            for name, pose in (('fpso/odom', (0.2, fpso.cog_z_m, roll)), ('nock/odom', (*nock, roll)),
                               ('craft/odom', (*craft, theta))):
                pubs[name].publish(odom(t_s, *pose, name.split('/')[0]))
            g.spin_for(0.05)
        share = 100.0 * (cpu_s(process.pid) - before_cpu) / (time.monotonic() - before_wall)
        print(f'\nscene node: {len(scenes) - count} scenes in 10 s, CPU {share:.1f} % of one core '
              f'(inputs 3 x 20 Hz, sea state 5 surface; load average {os.getloadavg()[0]:.1f})')
        assert process.running()
