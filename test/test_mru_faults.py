"""MRU input faults (rescue_craft_sim.vessel.mru, pure; the node over DDS on ROS_DOMAIN_ID 222).

- A quaternion whose norm is not 1 (x20, say) is rejected and counted with a one-line
  reason: never normalised silently, never turned into roll.
- A frozen sensor (bit-identical values with advancing stamps for longer than
  ``frozen_after_s``) is stale: no CoG sample comes out until the values move again;
  a real MRU's noise never repeats exactly, and a short run of equal values passes.
- A sample stamped beyond ``future_tolerance_s`` ahead of the node's clock is dropped,
  counted, and does not block the stream: the next good samples come out at once.
"""
from __future__ import annotations

import math
import time

import numpy as np
import pytest

from rescue_craft_sim.vessel.fpso_motion import fpso_response
from rescue_craft_sim.vessel.mru import (FROZEN_AFTER_S, QUATERNION_NORM_TOLERANCE, MruToFpso, mru_readings,
                                  unit_quaternion_problem)
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import realise_waves

LEVER_ARM = (12.0, 31.0)
RATE_HZ = 50.0
HOUR_NS = 3600 * 10**9


def roll_quaternion(roll_rad: float):
    return (math.sin(roll_rad / 2.0), 0.0, 0.0, math.cos(roll_rad / 2.0))


class Stream:
    """A synthetic MRU stream of sea state 6 at 50 Hz (exact rigid-body readings)."""

    def __init__(self, seconds: float = 12.0) -> None:
        waves = realise_waves(sea_state_by_number('6'), seed=3)
        self.t = 100.0 + np.arange(int(seconds * RATE_HZ)) / RATE_HZ
        motion = fpso_response(waves).motion(self.t)
        self.r = mru_readings(motion.displacement, motion.velocity, motion.acceleration, LEVER_ARM)

    def push(self, core: MruToFpso, i: int, *, stamp_ns=None, values_of=None, quaternion=None,
             now_ns='same'):
        """Both halves of sample ``i`` (stamped ``stamp_ns``, values of sample ``values_of``);
        the node's clock at the stamp unless ``now_ns`` says otherwise."""
        t_ns = int(round(self.t[i] * 1e9)) if stamp_ns is None else stamp_ns
        j = i if values_of is None else values_of
        clock = t_ns if now_ns == 'same' else now_ns
        q = roll_quaternion(float(self.r['roll'][j])) if quaternion is None else quaternion
        first = core.push_imu_orientation(t_ns, q, float(self.r['roll_rate'][j]),
                                          self.r['force_body_yz'][:, j], now_ns=clock)
        second = core.push_heave_sway(t_ns, self.r['position_yz'][:, j], self.r['velocity_yz'][:, j],
                                      now_ns=clock)
        assert first is None or second is None
        return first if first is not None else second


@pytest.fixture(scope='module')
def stream() -> Stream:
    return Stream()


def test_the_unit_quaternion_rule():
    assert unit_quaternion_problem(*roll_quaternion(0.3)) is None
    assert unit_quaternion_problem(0.0, 0.0, 0.0, 1.0 + 0.5 * QUATERNION_NORM_TOLERANCE) is None
    reason = unit_quaternion_problem(*(20.0 * v for v in roll_quaternion(0.0005)))
    assert reason is not None and 'norm 20' in reason and '\n' not in reason
    assert unit_quaternion_problem(0.0, 0.0, 0.0, 0.0) is not None           # "no orientation"
    assert unit_quaternion_problem(math.nan, 0.0, 0.0, 1.0) is not None


def test_a_non_unit_quaternion_is_rejected_never_normalised(stream):
    core = MruToFpso(LEVER_ARM)
    out = [stream.push(core, i, quaternion=tuple(20.0 * v for v in roll_quaternion(float(stream.r['roll'][i]))))
           for i in range(50)]
    assert all(sample is None for sample in out)
    assert core.rejected['non_unit_quaternion'] == 50
    assert 'norm' in core.last_rejection and 'not 1' in core.last_rejection
    good = [stream.push(core, i) for i in range(50, 60)]       # unit quaternions again: accepted
    assert sum(sample is not None for sample in good) == 8


@pytest.mark.parametrize('frozen_half', ['imu', 'heave_sway', 'both'])
def test_a_frozen_sensor_stops_the_output_and_recovers_when_the_values_move(stream, frozen_half):
    core = MruToFpso(LEVER_ARM)
    out = {}
    for i in range(100):                                  # 2 s moving
        out[i] = stream.push(core, i)
    assert core.frozen is None
    for i in range(100, 300):                             # 4 s of advancing stamps, one set of values
        t_ns = int(round(stream.t[i] * 1e9))
        if frozen_half == 'both':
            out[i] = stream.push(core, i, values_of=99)
        else:
            r, j = stream.r, (99 if frozen_half == 'imu' else i)
            k = 99 if frozen_half == 'heave_sway' else i
            first = core.push_imu_orientation(t_ns, roll_quaternion(float(r['roll'][j])), float(r['roll_rate'][j]),
                                              r['force_body_yz'][:, j], now_ns=t_ns)
            second = core.push_heave_sway(t_ns, r['position_yz'][:, k], r['velocity_yz'][:, k], now_ns=t_ns)
            out[i] = first if first is not None else second
    published = [i for i in range(100, 300) if out[i] is not None]
    limit = 100 + int(FROZEN_AFTER_S * RATE_HZ) + 1
    assert published and max(published) <= limit, (max(published), limit)   # stops after frozen_after_s
    assert core.frozen is not None and 'frozen' in core.frozen and 'bit-identical' in core.frozen
    assert core.rejected['frozen'] >= 200 - (limit - 100) - 1
    recovered = [stream.push(core, i) for i in range(300, 310)]       # values move again
    assert core.frozen is None
    assert recovered[2] is not None and all(sample is not None for sample in recovered[2:])


def test_a_short_run_of_equal_values_passes(stream):
    core = MruToFpso(LEVER_ARM)
    for i in range(10):
        stream.push(core, i)
    run = int(0.5 * FROZEN_AFTER_S * RATE_HZ)
    out = [stream.push(core, i, values_of=9) for i in range(10, 10 + run)]
    assert all(sample is not None for sample in out) and core.frozen is None


def test_a_far_future_stamp_is_dropped_without_blocking_the_stream(stream):
    core = MruToFpso(LEVER_ARM)
    for i in range(20):
        stream.push(core, i)
    now_ns = int(round(stream.t[20] * 1e9))
    assert stream.push(core, 20, stamp_ns=now_ns + HOUR_NS, now_ns=now_ns) is None       # +1 h
    assert core.rejected['future_stamp'] == 2 and 'ahead of the clock' in core.last_rejection
    later = [stream.push(core, i) for i in range(21, 30)]
    assert all(sample is not None for sample in later)      # at once, the +1 h one never held
    assert core.rejected['out_of_order'] == 0
    # within the tolerance (the MRU's clock a little ahead of the node's): accepted
    t_ns = int(round(stream.t[30] * 1e9))
    assert stream.push(core, 30, now_ns=t_ns - int(0.5e9)) is not None


def test_without_a_clock_the_future_check_is_off(stream):
    core = MruToFpso(LEVER_ARM)
    for i in range(5):
        assert core.push_heave_sway(int(round(stream.t[i] * 1e9)), stream.r['position_yz'][:, i],
                                    stream.r['velocity_yz'][:, i], now_ns=None) is None
    assert core.rejected['future_stamp'] == 0


def test_settings_are_checked():
    for kwargs in ({'frozen_after_s': 0.0}, {'frozen_after_s': math.nan}, {'future_tolerance_s': -1.0},
                   {'future_tolerance_s': math.inf}):
        with pytest.raises(ValueError, match=next(iter(kwargs))):
            MruToFpso(LEVER_ARM, **kwargs)


def test_mru_adapter_node_rejects_faults_over_dds(tmp_path):
    """The node: x20 quaternions give no output, a frozen MRU stops it (and it recovers),
    a +1 h sample does not block the stream."""
    from geometry_msgs.msg import AccelStamped
    from nav_msgs.msg import Odometry
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import Imu

    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.testing import GraphUnderTest

    stream = Stream(seconds=40.0)
    with GraphUnderTest(222, log_dir=tmp_path) as graph:
        graph.start('mru_adapter', {'lever_arm_y_m': LEVER_ARM[0], 'lever_arm_z_m': LEVER_ARM[1]})
        accels = graph.collect(AccelStamped, 'fpso/accel', qos.SENSOR)
        imu_pub = graph.node.create_publisher(Imu, 'mru/imu', qos_profile_sensor_data)
        odom_pub = graph.node.create_publisher(Odometry, 'mru/odom', qos_profile_sensor_data)
        graph.spin_until(lambda: imu_pub.get_subscription_count() >= 1 and odom_pub.get_subscription_count() >= 1
                         and graph.node.count_publishers('fpso/accel') >= 1, 30, 'the adapter to match')
        clock0_ns = graph.node.get_clock().now().nanoseconds     # the adapter's clock: wall time
        base_ns = int(round(stream.t[0] * 1e9))

        def send(i, values_of=None, scale=1.0, offset_ns=0):
            j = i if values_of is None else values_of
            t_ns = clock0_ns + int(round(stream.t[i] * 1e9)) - base_ns + offset_ns
            imu = Imu()
            imu.header.stamp = conversions.ns_to_stamp(t_ns)
            q = conversions.roll_quaternion(float(stream.r['roll'][j]))
            imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = (scale * v for v in q)
            imu.angular_velocity.x = float(stream.r['roll_rate'][j])
            imu.linear_acceleration.y, imu.linear_acceleration.z = map(float, stream.r['force_body_yz'][:, j])
            odom = Odometry()
            odom.header.stamp = conversions.ns_to_stamp(t_ns)
            odom.pose.pose.position.y, odom.pose.pose.position.z = map(float, stream.r['position_yz'][:, j])
            odom.twist.twist.linear.y, odom.twist.twist.linear.z = map(float, stream.r['velocity_yz'][:, j])
            imu_pub.publish(imu)
            odom_pub.publish(odom)
            paced = time.monotonic() + 1.0 / RATE_HZ   # real time: the stamps follow the node's clock
            while time.monotonic() < paced:
                graph.executor.spin_once(timeout_sec=0.002)

        def received_between(i, k):
            lo = clock0_ns + int(round(stream.t[i] * 1e9)) - base_ns
            hi = clock0_ns + int(round(stream.t[k] * 1e9)) - base_ns
            return [a for a in accels if lo <= conversions.stamp_to_ns(a.header.stamp) < hi]

        for i in range(0, 100):            # x20 quaternions: nothing comes out
            send(i, scale=20.0)
        for i in range(100, 200):          # good samples, one +1 h sample among them
            send(i, offset_ns=HOUR_NS if i == 120 else 0)
        for i in range(200, 400):          # frozen: one set of values, advancing stamps
            send(i, values_of=199)
        for i in range(400, 500):          # moving again
            send(i)
        graph.spin_for(0.5)
        assert not received_between(0, 100), 'a non-unit quaternion was used'
        after_future = received_between(121, 200)
        assert len(after_future) >= 0.8 * 79, f'{len(after_future)} samples after the +1 h stamp'
        frozen_tail = received_between(200 + int(FROZEN_AFTER_S * RATE_HZ) + 2, 400)
        assert not frozen_tail, f'{len(frozen_tail)} samples published from a frozen MRU'
        assert len(received_between(403, 500)) >= 0.8 * 97, 'no recovery once the values move'
        log = graph.log('mru_adapter')
    assert 'norm' in log and 'frozen' in log and 'ahead of the clock' in log, log[-3000:]
