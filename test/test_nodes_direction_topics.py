"""The heading and the wave direction on topics over real DDS (ROS_DOMAIN_ID 174, 175).

174: the test is the FPSO's motion, its gyro (``fpso/heading``, 0°) and its wave radar
(``wave_direction``: the sea from 300° true). The advisor (2 runs: every level NO-GO, the
physics is test_lee_live's and test_direction_input's) judges both davits on the relative
direction the topics give, 60° for the port davit; turned to 30°, the sea is beam-on (90°):
the advisory and the lee advice go STALE, then the lee advice is judged again on 90°.

175: ``fpso_motion`` publishes its scenario's true heading and the sea's true direction
(relative 60° on heading 45° for a port davit: 345° true), and follows a new heading.
"""
from __future__ import annotations

import math
import time

import pytest

rclpy = pytest.importorskip('rclpy')

from geometry_msgs.msg import QuaternionStamped, Vector3Stamped  # noqa: E402

from rescue_craft_sim.ros import qos  # noqa: E402
from rescue_craft_sim.ros.ship_sensor_messages import true_directions_message  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest, StillFpso, advisor_listeners  # noqa: E402
from rescue_craft_sim.settings import topics  # noqa: E402
from rescue_craft_sim.vessel.ship_frame import heading_from_quaternion  # noqa: E402
from test_nodes_lee_advice import LEE_PARAMETERS, fields  # noqa: E402

ADVISOR_DOMAIN_ID, FPSO_DOMAIN_ID = 174, 175
ADVISOR_PARAMETERS = {**LEE_PARAMETERS, 'direction_deg': 90.0, 'heading_control': 'none',
                      'wave_direction_input': 'topic'}   # both davits; the direction from the topics


def test_a_turn_makes_the_lee_advice_stale_then_judges_it_again():
    with GraphUnderTest(ADVISOR_DOMAIN_ID) as g:
        g.start('launch_advisor', ADVISOR_PARAMETERS)
        advisories, lee = advisor_listeners(g)
        radar = g.node.create_publisher(Vector3Stamped, topics.WAVE_DIRECTION, qos.LATCHED)
        fpso = StillFpso(g, heading_deg=0.0)
        for topic in (topics.FPSO_ODOM, topics.FPSO_HEADING, topics.WAVE_DIRECTION):
            g.wait_for_subscriber(topic)
        now_s = g.node.get_clock().now().nanoseconds * 1e-9
        radar.publish(true_directions_message(now_s, 300.0, math.nan, math.nan))

        def judged_on(direction: str, since: float = 0.0):
            return [(t, m) for t, m in lee if t > since and fields(m)[0] != 'STALE'
                    and fields(m)[2].get('side.port.wave_dir_deg') == direction]

        fpso.until(lambda: judged_on('60'), 120.0, 'a lee advice judged on 60 deg')   # ~40 s on a loaded machine
        level, reason, values = fields(judged_on('60')[0][1])
        assert values['side.starboard.wave_dir_deg'] == '300' and values['lee'] == 'starboard'
        assert values['heading_deg'] == '0'

        turned_at = time.monotonic()
        fpso.turn(30.0)   # the sea stays at 300 deg true: beam-on to the port davit now
        fpso.until(lambda: judged_on('90', turned_at), 120.0, 'a lee advice judged again on 90 deg')
        after_advisories = [(t, fields(m)) for t, m in advisories if t > turned_at]
        after_lee = [(t, fields(m)) for t, m in lee if t > turned_at]
        stale_advisory = next((t, f) for t, f in after_advisories if f[0] == 'STALE')
        assert 'the relative wave direction changed (60 -> 90 deg from the bow' in stale_advisory[1][1]
        # no GO or NO-GO on the old direction after the turn: the first advisory after it is STALE
        assert after_advisories[0][1][0] == 'STALE', after_advisories[0][1][1]
        assert after_lee[0][1][0] == 'STALE', after_lee[0][1][1]
        assert any(f[1].startswith('STALE: the advisory is STALE (the relative wave direction changed')
                   for _, f in after_lee)
        level, reason, values = fields(judged_on('90', turned_at)[0][1])
        assert values['side.starboard.wave_dir_deg'] == '270' and values['heading_deg'] == '30'


def heading_of(message: QuaternionStamped) -> float:
    q = message.quaternion
    return heading_from_quaternion(q.x, q.y, q.z, q.w)


def test_fpso_motion_publishes_its_heading_and_the_true_wave_direction():
    with GraphUnderTest(FPSO_DOMAIN_ID) as g:
        g.start('fpso_motion', {'sea_state': '3', 'rate_hz': 5.0, 'heading_deg': 45.0, 'direction_deg': 60.0,
                                'launch_side': 'port'})
        headings = g.collect(QuaternionStamped, topics.FPSO_HEADING, qos.SENSOR)
        directions = g.collect(Vector3Stamped, topics.WAVE_DIRECTION, qos.LATCHED)
        g.spin_until(lambda: headings and directions, 30.0, 'a heading and a wave direction')
        assert heading_of(headings[-1]) == pytest.approx(45.0)
        vector = directions[-1].vector
        assert vector.x == pytest.approx(345.0)   # 45 - 60: the sea on the port bow
        assert math.isnan(vector.y) and math.isnan(vector.z)   # no swell; the wind follows the wind sea
        assert directions[-1].header.stamp.sec > 0
        results = g.set_parameters('fpso_motion', {'heading_deg': 75.0})
        assert all(r.successful for r in results), results
        count = len(directions)
        g.spin_until(lambda: len(directions) > count and directions[-1].vector.x == pytest.approx(15.0), 30.0,
                     'the wave direction on the new heading')
        g.spin_until(lambda: heading_of(headings[-1]) == pytest.approx(75.0), 10.0, 'the new heading')


def test_fpso_motion_turns_in_a_fixed_sea_with_true_direction_parameters():
    """``direction_reference: north``: the sea stays at 300° true while the FPSO turns from 0° to
    30°: wave_direction keeps 300°, the heading moves, and the motion is re-made for the new
    relative direction (the node says it runs the sea again)."""
    with GraphUnderTest(FPSO_DOMAIN_ID) as g:
        g.start('fpso_motion', {'sea_state': '3', 'rate_hz': 5.0, 'heading_deg': 0.0, 'direction_deg': 300.0,
                                'direction_reference': 'north', 'launch_side': 'port'})
        headings = g.collect(QuaternionStamped, topics.FPSO_HEADING, qos.SENSOR)
        directions = g.collect(Vector3Stamped, topics.WAVE_DIRECTION, qos.LATCHED)
        g.spin_until(lambda: headings and directions, 30.0, 'a heading and a wave direction')
        assert directions[-1].vector.x == pytest.approx(300.0)
        assert g.log('fpso_motion').count('running sea state 3') == 1
        results = g.set_parameters('fpso_motion', {'heading_deg': 30.0})
        assert all(r.successful for r in results), results
        g.spin_until(lambda: heading_of(headings[-1]) == pytest.approx(30.0), 10.0, 'the new heading')
        count = len(directions)
        g.spin_until(lambda: len(directions) > count, 10.0, 'a wave direction after the turn')
        assert directions[-1].vector.x == pytest.approx(300.0)   # the sea did not turn with the ship
        g.spin_until(lambda: g.log('fpso_motion').count('running sea state 3') == 2, 10.0,
                     'the motion re-made for the relative direction 90 deg')


def test_launch_dynamics_takes_the_directions_from_the_topics_at_each_start():
    """``wave_direction_input: topic`` on launch_dynamics: refused without a heading, started on the
    relative direction the topics give (300 deg true on heading 30: beam-on, 90 deg), as the advisor
    judges it; the start's reply names where the sea comes from."""
    from std_srvs.srv import Trigger
    with GraphUnderTest(ADVISOR_DOMAIN_ID) as g:
        g.start('launch_dynamics', {'sea_state': '3', 'wave_direction_input': 'topic', 'launch_side': 'port',
                                    'direction_deg': 30.0})
        radar = g.node.create_publisher(Vector3Stamped, topics.WAVE_DIRECTION, qos.LATCHED)
        g.wait_for_subscriber(topics.WAVE_DIRECTION)
        fpso = StillFpso(g)   # motion, no gyro yet
        now_s = g.node.get_clock().now().nanoseconds * 1e-9
        radar.publish(true_directions_message(now_s, 300.0, math.nan, math.nan))
        for _ in range(25):
            fpso.step()
        reply = g.call(Trigger, 'launch/start', timeout_s=30.0)
        assert not reply.success and reply.message.startswith('no FPSO heading on fpso/heading'), reply.message
        gyro = StillFpso(g, heading_deg=30.0)
        g.wait_for_subscriber(topics.FPSO_HEADING)
        for _ in range(25):
            gyro.step()
        reply = g.call(Trigger, 'launch/start', timeout_s=30.0)
        assert reply.success, reply.message
        assert 'the sea from 90 deg off the bow (wave_direction, fpso/heading)' in reply.message, reply.message
