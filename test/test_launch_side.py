"""A starboard davit: REP-103 frames either way, the model plane mirrored at the
message boundary; Odometry twists in the child frame; IMU covariances as sensor_msgs/Imu defines them.

The test of the mirror: a starboard launch in a mirrored sea (waves from starboard, i.e. the
port sea's messages with every y and every rotation about +x negated) gives the same peaks as
the port launch, and its published craft messages are the port ones with mirrored signs.
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from rescue_craft_sim.vessel.fpso_motion import FpsoGeometry, load_fpso_geometry
from rescue_craft_sim.live.message_fields import ConversionError, bag_conventions, fpso_motion, planar_twist
from rescue_craft_sim.ros import conversions as c
from rescue_craft_sim.bags.replay_harness import HarnessOptions, StreamMessage, run_harness
from rescue_craft_sim.vessel.ship_frame import outboard_sign, world_to_body_yz

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / 'scripts'))
import record_scenarios  # noqa: E402

COG_Z = load_fpso_geometry().cog_z_m


def mirrored(message):
    """The same message in the mirror-image sea: every y and every rotation about +x negated
    (built field by field, independent of the encoder)."""
    import copy
    out = copy.deepcopy(message)
    if hasattr(out, 'pose'):       # Odometry: pose, orientation (about +x), twist
        out.pose.pose.position.y *= -1.0
        out.pose.pose.orientation.x *= -1.0
        out.twist.twist.linear.y *= -1.0
        out.twist.twist.angular.x *= -1.0
    elif hasattr(out, 'accel'):    # AccelStamped
        out.accel.linear.y *= -1.0
        out.accel.angular.x *= -1.0
    return out


def motion_stream(scenario, mirror: bool):
    messages = record_scenarios.motion_messages(scenario)
    return [StreamMessage(topic, ns, mirrored(m) if mirror and topic.startswith('fpso/') else m)
            for topic, ns, m in messages]


def test_the_side_is_a_checked_setting_of_the_geometry_and_port_by_default():
    assert load_fpso_geometry().launch_side == 'port' and FpsoGeometry().outboard_sign == 1.0
    assert FpsoGeometry(launch_side='starboard').outboard_sign == -1.0
    with pytest.raises(ValueError, match='launch_side must be port or starboard'):
        outboard_sign('stbd')
    from rescue_craft_sim.settings.config_io import ParameterError, from_mapping
    with pytest.raises(ParameterError, match='launch_side'):
        from_mapping(FpsoGeometry, {'launch_side': 'left'}, 'fpso.yaml', partial=True)


def test_port_messages_keep_the_model_plane_and_twist_is_in_the_child_frame():
    """Port: pose and acceleration are the model values exactly (bit for bit, as before the
    side existed); the twist is the world velocity rotated into the rolled body."""
    roll, v = 0.12, (0.7, -0.4)
    odom, accel = c.fpso_motion_to_messages(3.0, (0.5, 0.2, roll), (v[0], v[1], 0.03), (0.1, -0.2, 0.004), COG_Z)
    assert odom.pose.pose.position.y == 0.5 and odom.pose.pose.position.z == COG_Z + 0.2
    assert accel.accel.linear.y == 0.1 and accel.accel.angular.x == 0.004
    assert odom.child_frame_id == 'fpso_cog' and odom.header.frame_id == 'world'
    body = world_to_body_yz(roll, *v)
    assert (odom.twist.twist.linear.y, odom.twist.twist.linear.z) == body
    assert body != pytest.approx(v, abs=1e-3)        # the rotation is not a no-op at 0.12 rad
    # and decoding rotates it back
    _t, disp, vel, acc = fpso_motion(odom, accel, COG_Z)
    assert vel[:2] == pytest.approx(v, abs=1e-15) and disp[2] == pytest.approx(roll, abs=1e-15)
    # a bag recorded before the convention (twist in world) is read as it was written
    assert planar_twist(odom, 'world')[:2] == body


def test_starboard_messages_are_the_port_messages_mirrored():
    motion = ((0.5, 0.2, 0.12), (0.7, -0.4, 0.03), (0.1, -0.2, 0.004))
    port = c.fpso_motion_to_messages(3.0, *motion, COG_Z)
    starboard = c.fpso_motion_to_messages(3.0, *motion, COG_Z, launch_side='starboard')
    for ours, theirs in zip(starboard, port):
        want = mirrored(theirs)
        if hasattr(want, 'pose'):
            for field in ('position', 'orientation'):
                assert getattr(ours.pose.pose, field) == getattr(want.pose.pose, field), field
            assert ours.twist.twist == want.twist.twist
        else:
            assert ours.accel == want.accel
    # decoded with its side, the starboard pair is the same model-plane sample
    decoded = fpso_motion(*starboard, COG_Z, 'starboard')
    for a, b in zip(decoded[1:], fpso_motion(*port, COG_Z)[1:]):
        assert np.array_equal(a, b)


@pytest.fixture(scope='module')
def launches():
    """One sea-state-5 conventional launch (collisions included), port and mirrored starboard."""
    scenario = record_scenarios.Scenario(sea_state='5', design='conventional', seed=1, duration_s=60.0,
                                         rate_hz=20.0)
    custom = {'launch_start_s': '2.0', 'seed': '1', 'design': 'conventional', 'sea_state': '5'}
    options = HarnessOptions(schedule='timer', advisor=False)
    results = {}
    for side in ('port', 'starboard'):
        stream = motion_stream(scenario, mirror=side == 'starboard')
        results[side] = run_harness(stream, options, {**custom, 'launch_side': side}, end_s=61.0)
    return results


def _finished(result):
    events = [o.payload for o in result.outputs if o.topic == 'launch/events' and o.payload.kind == 'finished']
    assert events, 'the launch did not finish inside the record'
    return events[-1].detail


def test_a_starboard_launch_in_a_mirrored_sea_gives_the_port_peaks(launches):
    port, starboard = _finished(launches['port']), _finished(launches['starboard'])
    assert port['status'] == 'released' and port['collision_count'] >= 1   # the hull is hit: contact side matters
    assert json.dumps(starboard, sort_keys=True) == json.dumps(port, sort_keys=True)


def test_the_starboard_craft_messages_are_the_port_ones_mirrored(launches):
    port = [o for o in launches['port'].outputs if o.topic == 'craft/accel']
    starboard = [o for o in launches['starboard'].outputs if o.topic == 'craft/accel']
    assert len(port) == len(starboard) > 100
    for topic in ('craft/odom', 'craft/accel', 'craft/imu', 'wire/tension'):
        ours = [c.harness_output_message(o, 'starboard') for o in launches['starboard'].outputs if o.topic == topic]
        theirs = [c.harness_output_message(o, 'port') for o in launches['port'].outputs if o.topic == topic]
        swing = 0.0
        for a, b in zip(ours, theirs):
            if topic == 'craft/odom':
                assert a.pose.pose.position.y == -b.pose.pose.position.y
                assert a.pose.pose.orientation.x == -b.pose.pose.orientation.x
                assert a.twist.twist.linear.y == -b.twist.twist.linear.y
                assert a.twist.twist.linear.z == b.twist.twist.linear.z
                swing = max(swing, abs(b.pose.pose.position.y))
            elif topic == 'craft/accel':
                assert (a.accel.linear.y, a.accel.linear.z) == (-b.accel.linear.y, b.accel.linear.z)
            elif topic == 'craft/imu':
                assert a.orientation.x == -b.orientation.x and a.angular_velocity.x == -b.angular_velocity.x
                assert a.linear_acceleration.y == -b.linear_acceleration.y
                assert a.linear_acceleration.z == b.linear_acceleration.z
            else:
                assert (a.wrench.force.y, a.wrench.force.z) == (-b.wrench.force.y, b.wrench.force.z)
        if topic == 'craft/odom':
            # a port craft hangs at +y (outboard, to port); a starboard one at -y
            assert swing > 30.0
            assert all(m.pose.pose.position.y < 0 for m in ours)


def test_bags_say_which_side_and_twist_frame_they_hold():
    assert bag_conventions({}) == ('port', 'child')
    assert bag_conventions({'launch_side': 'starboard', 'odom_twist_frame': 'child'}) == ('starboard', 'child')
    with pytest.raises(ConversionError, match='odom_twist_frame'):
        bag_conventions({'odom_twist_frame': 'body'})
    with pytest.raises(ValueError, match='launch_side'):
        bag_conventions({'launch_side': 'aft'})


# ----------------------------------------------------------------------------- IMU covariances

def test_the_simulated_imu_gives_every_estimate_with_its_covariance_unknown():
    """sensor_msgs/Imu: all zeros = "covariance unknown"; -1 in element 0 = "no estimate". The
    simulated craft IMU estimates orientation, rate and specific force (noise-free): no -1."""
    imu = c.craft_imu_message(1.0, 0.2, 0.1, (0.5, -1.0), 9.81)
    for name in ('orientation', 'angular_velocity', 'linear_acceleration'):
        covariance = list(getattr(imu, f'{name}_covariance'))
        assert covariance == [0.0] * 9 and not c.covariance_unavailable(covariance), name
    t_s, orientation, force = c.imu_to_core(imu)
    assert t_s == 1.0 and math.isclose(orientation[0], math.sin(0.1))


def test_an_imu_without_an_orientation_estimate_is_refused_by_name():
    imu = c.craft_imu_message(1.0, 0.2, 0.1, (0.5, -1.0), 9.81)
    imu.orientation_covariance[0] = -1.0
    with pytest.raises(ConversionError, match='orientation_covariance'):
        c.imu_to_core(imu)


def test_a_starboard_radar_scan_lies_at_negative_y_and_reads_back_as_ranges():
    port = c.radar_scan_to_cloud(12.5, [200.0, 207.5], [0.25, -0.1])
    starboard = c.radar_scan_to_cloud(12.5, [200.0, 207.5], [0.25, -0.1], launch_side='starboard')
    y = np.frombuffer(bytes(starboard.data), dtype='<f8').reshape(-1, 2)[:, 0]
    assert y.tolist() == [-200.0, -207.5] and bytes(port.data) != bytes(starboard.data)
    for message, side in ((port, 'port'), (starboard, 'starboard')):
        _stamp, ranges, elevation = c.cloud_to_radar_scan(message, side)
        assert ranges.tolist() == [200.0, 207.5] and elevation.tolist() == [0.25, -0.1]


def test_a_bag_from_before_the_child_frame_twist_is_converted_for_a_live_replay():
    """replay (live) of a bag without odom_twist_frame: bag_player re-expresses its Odometry
    twists in the child frame, so the nodes read the velocities that were recorded."""
    from rclpy.serialization import deserialize_message, serialize_message
    from nav_msgs.msg import Odometry
    from rescue_craft_sim.ros.bag_player import world_twist_to_child_frame
    now, _accel = c.fpso_motion_to_messages(3.0, (0.5, 0.2, 0.12), (0.7, -0.4, 0.03), (0.0, 0.0, 0.0), COG_Z)
    legacy = deserialize_message(serialize_message(now), Odometry)    # the same sample as recorded before:
    legacy.twist.twist.linear.y, legacy.twist.twist.linear.z = 0.7, -0.4   # twist in world
    converted = deserialize_message(world_twist_to_child_frame(serialize_message(legacy)), Odometry)
    assert c.planar_twist(converted) == pytest.approx(c.planar_twist(now), abs=1e-15)
    assert c.planar_twist(converted)[:2] == pytest.approx((0.7, -0.4), abs=1e-15)
