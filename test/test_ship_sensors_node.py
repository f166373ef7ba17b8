"""The ship_sensors node over real DDS (ROS_DOMAIN_ID 191) and UDP on 127.0.0.1: gyro and MRU
sentences in; the heading, and mru/imu + mru/odom that mru_adapter turns into the FPSO's
motion; malformed lines counted; a silent MRU makes ship_sensors/status STALE naming it and,
through the advisor's input fault, the advisory too."""
from __future__ import annotations

import math
import socket

import pytest

from rescue_craft_sim.nmea.sentences import format_sentence

DOMAIN_ID = 191


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(('127.0.0.1', 0))
        return int(probe.getsockname()[1])


def signed(value: int) -> str:
    return ('-' if value < 0 else ' ') + f'{abs(value):04d}'


def tss1(roll_deg: float, heave_m: float, heave_accel_m_s2: float) -> str:
    vertical = int(round(heave_accel_m_s2 / 0.000625)) & 0xFFFF
    return (f':00{vertical:04X} {signed(int(round(heave_m * 100)))}F{signed(int(round(roll_deg * 100)))}'
            f' {signed(0)}\r\n')


def test_ship_sensors_into_the_mru_adapter_and_silence(tmp_path):
    from diagnostic_msgs.msg import DiagnosticStatus
    from geometry_msgs.msg import QuaternionStamped
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu

    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.testing import GraphUnderTest
    from rescue_craft_sim.vessel.ship_frame import roll_from_quaternion

    port = free_udp_port()
    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    with GraphUnderTest(DOMAIN_ID, log_dir=tmp_path) as graph:
        graph.start('ship_sensors', {'listen_port': port})
        graph.start('mru_adapter')
        headings = graph.collect(QuaternionStamped, 'fpso/heading', qos.SENSOR)
        imus = graph.collect(Imu, 'mru/imu', qos.SENSOR)
        odoms = graph.collect(Odometry, 'mru/odom', qos.SENSOR)
        cog = graph.collect(Odometry, 'fpso/odom', qos.SENSOR)
        statuses = graph.collect(DiagnosticStatus, 'ship_sensors/status', qos.LATCHED)
        graph.wait_for_publisher('mru/imu', timeout_s=60)
        graph.wait_for_publisher('fpso/odom', timeout_s=60)
        graph.spin_until(lambda: graph.node.count_subscribers('mru/imu') >= 2, 60, 'the probe and the adapter')
        graph.spin_until(lambda: statuses, 30, 'a first status')
        sent = 0
        for k in range(60):   # 3 s at 20 Hz, values moving (the adapter refuses a frozen MRU)
            t = 0.05 * k
            roll = 2.0 * math.sin(2 * math.pi * t / 10.0)
            roll_rate = 2.0 * 2 * math.pi / 10.0 * math.cos(2 * math.pi * t / 10.0)
            heave = 0.5 * math.sin(2 * math.pi * t / 8.0)
            heave_rate = 0.5 * 2 * math.pi / 8.0 * math.cos(2 * math.pi * t / 8.0)
            lines = [format_sentence('PSXN', ['24', f'{roll_rate:.2f}', '0.00', '0.00', f'{-heave_rate:.2f}']),
                     tss1(roll, heave, -0.5 * (2 * math.pi / 8.0) ** 2 * math.sin(2 * math.pi * t / 8.0))]
            if k % 2 == 0:
                lines.append(format_sentence('HEHDT', ['135.00', 'T']))
            if k == 30:
                lines.append('$HEHDT,135.00,T*00\r\n')   # a checksum error
                lines.append(':00FFCA -0003F-03')        # a truncated TSS1
            sender.sendto(''.join(lines).encode(), ('127.0.0.1', port))
            sent += 1
            graph.spin_for(0.05)
        graph.spin_until(lambda: len(imus) >= 0.8 * sent and len(cog) >= 0.5 * sent, 30, 'MRU epochs')
        graph.spin_until(lambda: headings, 10, 'a heading')
        # the heading: 135° true (south-east) is ENU yaw −45°
        q = headings[-1].quaternion
        assert math.degrees(2 * math.atan2(q.z, q.w)) == pytest.approx(-45.0, abs=1e-6)
        # one stamp per epoch on both halves, and the values as sent
        assert {conversions.stamp_to_ns(m.header.stamp) for m in imus[:20]} == \
            {conversions.stamp_to_ns(m.header.stamp) for m in odoms[:20]}
        rolls = [math.degrees(roll_from_quaternion(m.orientation.x, m.orientation.y, m.orientation.z,
                                                   m.orientation.w)) for m in imus]
        assert max(rolls) <= 2.0 + 1e-9 and max(rolls) > 1.0
        assert max(abs(m.pose.pose.position.z) for m in odoms) <= 0.5 + 1e-9
        # the adapter made FPSO CoG motion of them (roll in the pose)
        assert all(abs(roll_from_quaternion(m.pose.pose.orientation.x, m.pose.pose.orientation.y,
                                            m.pose.pose.orientation.z, m.pose.pose.orientation.w)) < math.radians(2.1)
                   for m in cog)
        graph.spin_until(lambda: conversions.values_dict(statuses[-1]).get('rejected_checksum') == '1'
                         and conversions.values_dict(statuses[-1]).get('rejected_truncated') == '1', 10,
                         'the bad lines counted')
        assert conversions.read_status(statuses[-1]).level == 'GO'
        # silence: the MRU and the gyro stop
        graph.spin_until(lambda: conversions.read_status(statuses[-1]).level == 'STALE', 10, 'STALE')
        assert 'MRU silent: no valid TSS1 within 0.5 s' in conversions.read_status(statuses[-1]).reason
        graph.spin_until(lambda: 'gyro silent' in statuses[-1].message, 10, 'the gyro named too (its limit is 1 s)')
        # the advisory learns it from the status: STALE with the reason naming the MRU
        graph.start('launch_advisor', {'n_runs': 1})
        advisories = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
        graph.spin_until(lambda: advisories and 'MRU silent' in advisories[-1].message, 90,
                         'an advisory naming the MRU')
        assert conversions.read_status(advisories[-1]).level == 'STALE'
        assert advisories[-1].message.startswith('STALE: MRU silent: no valid TSS1 within 0.5 s')
    sender.close()
