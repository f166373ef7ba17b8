"""The MRU input route: rescue_craft_sim.vessel.mru (pure) and the mru_adapter node over real DDS
(ROS_DOMAIN_ID 111). A synthetic MRU stream, made from FPSO motion of the shipped RAO table
by exact rigid-body kinematics at a lever arm, must give back the CoG motion that
fpso_motion publishes (the advisor's input), the roll acceleration to the accuracy of its
central difference."""
from __future__ import annotations

import math
import time

import numpy as np
import pytest

from rescue_craft_sim.vessel.fpso_motion import fpso_response
from rescue_craft_sim.vessel.mru import REJECTION_CAUSES, MruToFpso, mru_readings
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import realise_waves

LEVER_ARM = (12.0, 31.0)   # an MRU high on the launch side, m from the CoG
RATE_HZ = 50.0


def fpso_motion_samples(seconds: float = 60.0):
    sea = sea_state_by_number('6')
    waves = realise_waves(sea, seed=3)
    t = 100.0 + np.arange(int(seconds * RATE_HZ)) / RATE_HZ
    return fpso_response(waves).motion(t)


def feed(core, motion, readings, order='imu_first'):
    out = []
    for i, t in enumerate(motion.time_s):
        t_ns = int(round(t * 1e9))
        imu = (t_ns, readings['roll'][i], readings['roll_rate'][i], readings['force_body_yz'][:, i])
        pos = (t_ns, readings['position_yz'][:, i], readings['velocity_yz'][:, i])
        first, second = ((core.push_imu, imu), (core.push_heave_sway, pos))
        if order != 'imu_first' and i % 2:
            first, second = second, first
        for push, args in (first, second):
            sample = push(*args)
            if sample is not None:
                out.append(sample)
    return out


def test_synthetic_mru_stream_gives_back_the_cog_motion():
    motion = fpso_motion_samples()
    readings = mru_readings(motion.displacement, motion.velocity, motion.acceleration, LEVER_ARM)
    core = MruToFpso(LEVER_ARM)
    out = feed(core, motion, readings, order='alternate')
    assert len(out) == len(motion) - 2  # one sample late; the first and the last have no central difference
    index = {int(round(t * 1e9)): i for i, t in enumerate(motion.time_s)}
    disp_err = vel_err = acc_err = roll_acc_err = 0.0
    for sample in out:
        i = index[sample.t_ns]
        disp_err = max(disp_err, np.max(np.abs(sample.displacement - motion.displacement[:, i])))
        vel_err = max(vel_err, np.max(np.abs(sample.velocity - motion.velocity[:, i])))
        acc_err = max(acc_err, np.max(np.abs(sample.acceleration[:2] - motion.acceleration[:2, i])))
        roll_acc_err = max(roll_acc_err, abs(sample.acceleration[2] - motion.acceleration[2, i]))
    assert disp_err < 1e-9 and vel_err < 1e-9
    scale = np.max(np.abs(motion.acceleration[2]))
    assert roll_acc_err < 2e-3 * scale, (roll_acc_err, scale)      # central difference at 50 Hz
    lever = math.hypot(*LEVER_ARM)
    assert acc_err < 2e-3 * scale * lever + 1e-9, acc_err          # only through η̈4 × lever arm
    assert core.rejected == {cause: 0 for cause in REJECTION_CAUSES} and core.frozen is None


def test_bad_samples_are_rejected_and_a_gap_restarts():
    core = MruToFpso((0.0, 0.0), max_gap_s=0.5)
    still = dict(force=(0.0, 9.81), pos=(0.0, 0.0), vel=(0.0, 0.0))

    def push(t_s, roll=0.0, rate=0.0, **kw):
        values = {**still, **kw}
        core.push_imu(int(t_s * 1e9), roll, rate, values['force'])
        return core.push_heave_sway(int(t_s * 1e9), values['pos'], values['vel'])

    assert push(0.00) is None and push(0.02) is None
    sample = push(0.04)
    assert sample is not None and sample.t_ns == int(0.02e9)
    assert np.allclose(sample.acceleration, 0.0) and np.allclose(sample.displacement, 0.0)
    assert push(0.06, roll=math.nan) is None and core.rejected['non_finite'] == 1
    assert push(0.01) is None and core.rejected['out_of_order'] == 1
    assert push(5.0) is None and core.rejected['gaps'] == 1
    assert push(5.02) is None and push(5.04) is not None
    with pytest.raises(ValueError):
        MruToFpso((math.nan, 0.0))


def test_mru_adapter_node_over_dds(tmp_path):
    """Best-effort MRU publishers in, fpso/odom + fpso/accel out, equal to fpso_motion's messages."""
    from geometry_msgs.msg import AccelStamped
    from nav_msgs.msg import Odometry
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import Imu

    from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.testing import GraphUnderTest

    motion = fpso_motion_samples(seconds=4.0)
    readings = mru_readings(motion.displacement, motion.velocity, motion.acceleration, LEVER_ARM)
    cog_z = load_fpso_geometry().cog_z_m
    with GraphUnderTest(111, log_dir=tmp_path) as graph:
        graph.start('mru_adapter', {'lever_arm_y_m': LEVER_ARM[0], 'lever_arm_z_m': LEVER_ARM[1]})
        odoms = graph.collect(Odometry, 'fpso/odom', qos.SENSOR)
        accels = graph.collect(AccelStamped, 'fpso/accel', qos.SENSOR)
        imu_pub = graph.node.create_publisher(Imu, 'mru/imu', qos_profile_sensor_data)
        odom_pub = graph.node.create_publisher(Odometry, 'mru/odom', qos_profile_sensor_data)
        graph.spin_until(lambda: imu_pub.get_subscription_count() >= 1 and odom_pub.get_subscription_count() >= 1
                         and graph.node.count_publishers('fpso/accel') >= 1, 30, 'the adapter to match')
        for i, t in enumerate(motion.time_s):
            t_ns = int(round(t * 1e9))
            imu = Imu()
            imu.header.stamp = conversions.ns_to_stamp(t_ns)
            imu.header.frame_id = 'mru'
            q = conversions.roll_quaternion(float(readings['roll'][i]))
            imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = q
            imu.angular_velocity.x = float(readings['roll_rate'][i])
            imu.linear_acceleration.y, imu.linear_acceleration.z = map(float, readings['force_body_yz'][:, i])
            odom = Odometry()
            odom.header.stamp = conversions.ns_to_stamp(t_ns)
            odom.pose.pose.position.y, odom.pose.pose.position.z = map(float, readings['position_yz'][:, i])
            odom.twist.twist.linear.y, odom.twist.twist.linear.z = map(float, readings['velocity_yz'][:, i])
            imu_pub.publish(imu)
            odom_pub.publish(odom)
            paced = time.monotonic() + 0.01  # 100 Hz: best effort drops what a burst overruns
            while time.monotonic() < paced:
                graph.executor.spin_once(timeout_sec=0.002)
        # best effort in: a sample may be lost under load, but most arrive
        graph.spin_until(lambda: len(accels) >= 0.8 * (len(motion) - 2), 30,
                         f'CoG samples (of {len(motion) - 2})')
        graph.spin_for(0.5)
    index = {int(round(t * 1e9)): i for i, t in enumerate(motion.time_s)}
    by_stamp = {conversions.stamp_to_ns(a.header.stamp): a for a in accels}
    checked = 0
    for odom in odoms:
        t_ns = conversions.stamp_to_ns(odom.header.stamp)
        if t_ns not in by_stamp:
            continue
        t_s, disp, vel, acc = conversions.messages_to_fpso_motion(odom, by_stamp[t_ns], cog_z)
        i = index[t_ns]
        # what fpso_motion would publish for this sample
        ref_odom, ref_accel = conversions.fpso_motion_to_messages(
            t_ns, motion.displacement[:, i], motion.velocity[:, i], motion.acceleration[:, i], cog_z)
        _, ref_disp, ref_vel, ref_acc = conversions.messages_to_fpso_motion(ref_odom, ref_accel, cog_z)
        assert odom.child_frame_id == ref_odom.child_frame_id and odom.header.frame_id == ref_odom.header.frame_id
        assert np.allclose(disp, ref_disp, atol=1e-9) and np.allclose(vel, ref_vel, atol=1e-9)
        scale = np.max(np.abs(motion.acceleration[2]))
        assert abs(acc[2] - ref_acc[2]) < 2e-3 * scale
        assert np.max(np.abs(acc[:2] - ref_acc[:2])) < 2e-3 * scale * math.hypot(*LEVER_ARM) + 1e-9
        checked += 1
    assert checked >= 0.8 * (len(motion) - 2)
