"""Motion messages (builtin_interfaces/Time, nav_msgs/Odometry, geometry_msgs/AccelStamped and
WrenchStamped, sensor_msgs/Imu) <-> core values. Every number comes from the core
(:class:`rescue_craft_sim.live.stages.CraftOutput`: rates, the wire force, the IMU's specific
force with the config's gravity); this module only fills and reads fields.

Frames (docs/ros_interface.md, DESIGN.md): REP-103 whatever the davit's side. The model
plane (y outboard, z up) is the (y, z) plane of frame ``world`` (x forward along the FPSO,
y to port) for a port davit, and its mirror image for a starboard one
(:mod:`rescue_craft_sim.vessel.ship_frame`: ``launch_side``); roll η4 and the craft angle θ are
rotations about +x. Odometry twists are in the child frame (nav_msgs/Odometry), accelerations
(AccelStamped) and wire forces in ``world``. Stamps are model time: ``t_s`` = the ROS time
of the stamp in s. Reading fields back (stamps, FPSO motion) is
:mod:`rescue_craft_sim.live.message_fields`.
"""
from __future__ import annotations

import math
from typing import Any, Mapping, Optional, Sequence, Tuple

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu

from rescue_craft_sim.live.message_fields import ConversionError, stamp_to_s
from rescue_craft_sim.vessel.ship_frame import outboard_sign, world_to_body_yz
from rescue_craft_sim.live.stages import CraftOutput, craft_output, specific_force_body

WORLD_FRAME = 'world'
Vector3 = Tuple[float, float, float]


def s_to_stamp(t_s: float) -> Time:
    """ROS stamp of model time ``t_s`` (rounded to the nanosecond; t_s >= 0)."""
    if not math.isfinite(t_s) or t_s < 0:
        raise ConversionError(f'stamp: t_s = {t_s} must be finite and >= 0')
    ns = int(round(t_s * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def ns_to_stamp(t_ns: int) -> Time:
    if t_ns < 0:
        raise ConversionError(f'stamp: t_ns = {t_ns} must be >= 0')
    return Time(sec=int(t_ns) // 1_000_000_000, nanosec=int(t_ns) % 1_000_000_000)


def as_stamp(t: 'float | int | Time') -> Time:
    """A stamp from model time in s (float), in ns (int) or a stamp itself."""
    if isinstance(t, Time):
        return t
    if isinstance(t, (int, np.integer)) and not isinstance(t, bool):
        return ns_to_stamp(int(t))
    return s_to_stamp(float(t))


def roll_quaternion(roll_rad: float) -> Tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of a rotation ``roll_rad`` about +x."""
    half = 0.5 * roll_rad
    return (math.sin(half), 0.0, 0.0, math.cos(half))


def _set_xyz(target: Any, values: 'Sequence[float] | np.ndarray') -> None:
    target.x, target.y, target.z = float(values[0]), float(values[1]), float(values[2])


def _xyz(source) -> np.ndarray:
    return np.array([source.x, source.y, source.z], dtype=float)


def _check_finite(name: str, values: np.ndarray) -> None:
    if not np.all(np.isfinite(values)):
        raise ConversionError(f'{name}: not finite ({values.tolist()})')


def planar_state_to_messages(t_s: 'float | int | Time', position_yz: Sequence[float],
                             velocity_yz: Sequence[float], acceleration_yz: Sequence[float],
                             angle_rad: float, rate_rad_s: float, angular_acc_rad_s2: float,
                             child_frame: str, frame: str = WORLD_FRAME,
                             launch_side: str = 'port') -> Tuple[Odometry, AccelStamped]:
    """Odometry + AccelStamped (same stamp) of a planar body point, from model-plane values.

    ``t_s``: model time in s, or exact ns (int), or a stamp. ``position_yz`` etc. are the
    model's (y outboard, z) components; the angle is a rotation about the model's +x.
    ``launch_side`` mirrors them onto REP-103 (:mod:`rescue_craft_sim.vessel.ship_frame`). The pose
    is in ``frame``; the twist in ``child_frame`` (the body, rolled by the angle), as
    nav_msgs/Odometry defines it; the acceleration in ``frame``.
    """
    side = outboard_sign(launch_side)
    angle = side * float(angle_rad)
    stamp = as_stamp(t_s)
    odom = Odometry()
    odom.header.stamp = stamp
    odom.header.frame_id = frame
    odom.child_frame_id = child_frame
    odom.pose.pose.position.y = side * float(position_yz[0])
    odom.pose.pose.position.z = float(position_yz[1])
    q = roll_quaternion(angle)
    o = odom.pose.pose.orientation
    o.x, o.y, o.z, o.w = q
    # twist in the child frame: the world velocity rotated into the body
    odom.twist.twist.linear.y, odom.twist.twist.linear.z = world_to_body_yz(
        angle, side * float(velocity_yz[0]), float(velocity_yz[1]))
    odom.twist.twist.angular.x = side * float(rate_rad_s)
    accel = AccelStamped()
    accel.header.stamp = Time(sec=stamp.sec, nanosec=stamp.nanosec)  # its own object, same instant
    accel.header.frame_id = frame
    accel.accel.linear.y = side * float(acceleration_yz[0])
    accel.accel.linear.z = float(acceleration_yz[1])
    accel.accel.angular.x = side * float(angular_acc_rad_s2)
    return odom, accel


def fpso_motion_to_messages(t_s: 'float | int | Time', displacement: Sequence[float], velocity: Sequence[float],
                            acceleration: Sequence[float], cog_z_m: float,
                            child_frame: str = 'fpso_cog', launch_side: str = 'port') -> Tuple[Odometry, AccelStamped]:
    """FPSO CoG sample (sway m, heave m, roll rad; and rates) -> Odometry + AccelStamped.

    Pose position is (0, η2, z_G + η3), the CoG's inertial position (mirrored for starboard).
    """
    d, v, a = displacement, velocity, acceleration
    return planar_state_to_messages(t_s, (d[0], cog_z_m + d[1]), (v[0], v[1]), (a[0], a[1]),
                                    d[2], v[2], a[2], child_frame, launch_side=launch_side)


def _imu_message(t_s: float, angle_rad: float, rate_rad_s: float, specific_force_body_xyz: Sequence[float],
                 frame: str, side: float) -> Imu:
    """A craft IMU sample in REP-103 (``side`` from :func:`~rescue_craft_sim.vessel.ship_frame.outboard_sign`)."""
    imu = Imu()
    imu.header.stamp = s_to_stamp(t_s)
    imu.header.frame_id = frame
    o = imu.orientation
    o.x, o.y, o.z, o.w = roll_quaternion(side * float(angle_rad))
    imu.angular_velocity.x = side * float(rate_rad_s)
    f = specific_force_body_xyz
    _set_xyz(imu.linear_acceleration, (float(f[0]), side * float(f[1]), float(f[2])))
    # Orientation, rate and specific force are all estimated (no -1 in any element 0); the
    # noise-free simulation has no covariance to give: all zeros = "covariance unknown".
    return imu


def craft_imu_message(t_s: float, angle_rad: float, rate_rad_s: float,
                      acceleration_yz: Sequence[float], gravity_m_s2: float, frame: str = 'craft_imu',
                      launch_side: str = 'port') -> Imu:
    """A simulated craft IMU at the CoG, as a real one reads it (gravity included): the
    core's :func:`~rescue_craft_sim.live.stages.specific_force_body` in the craft frame."""
    f_body = specific_force_body(angle_rad, (float(acceleration_yz[0]), float(acceleration_yz[1])), gravity_m_s2)
    return _imu_message(t_s, angle_rad, rate_rad_s, f_body, frame, outboard_sign(launch_side))


def covariance_unavailable(covariance: Sequence[float]) -> bool:
    """True when a sensor_msgs/Imu covariance says "no estimate" (-1 in element 0): the reader
    must disregard the associated estimate."""
    return len(covariance) > 0 and float(covariance[0]) == -1.0


def imu_to_core(imu: Imu) -> Tuple[float, Tuple[float, float, float, float], Vector3]:
    """IMU message -> (t_s, orientation (x, y, z, w), specific force in the IMU frame m/s²).

    An orientation or specific force flagged "no estimate" (-1 in element 0 of its
    covariance) is a :class:`ConversionError`: the craft's acceleration cannot be judged without both.
    """
    for name in ('orientation', 'linear_acceleration'):
        if covariance_unavailable(getattr(imu, f'{name}_covariance')):
            raise ConversionError(f'craft imu: {name}_covariance[0] = -1: the IMU gives no {name} estimate')
    o = imu.orientation
    return (stamp_to_s(imu.header.stamp), (o.x, o.y, o.z, o.w),
            tuple(_xyz(imu.linear_acceleration).tolist()))


def tension_wrench_message(t_s: float, tension_n: float, wire_angle_rad: float,
                           frame: str = WORLD_FRAME, launch_side: str = 'port') -> WrenchStamped:
    """Wire force on the hook, in ``world``: magnitude ``tension_n`` along the wire, upwards
    to the nock, i.e. (0, -T sin φ, T cos φ) in the model plane (mirrored for starboard)."""
    return _wrench_message(t_s, (-float(tension_n) * math.sin(wire_angle_rad),
                                 float(tension_n) * math.cos(wire_angle_rad)), frame, outboard_sign(launch_side))


def _wrench_message(t_s: float, force_yz: Sequence[float], frame: str, side: float) -> WrenchStamped:
    wrench = WrenchStamped()
    wrench.header.stamp = s_to_stamp(t_s)
    wrench.header.frame_id = frame
    wrench.wrench.force.y = side * float(force_yz[0])
    wrench.wrench.force.z = float(force_yz[1])
    return wrench


def wrench_to_tension(wrench: WrenchStamped) -> Tuple[float, float]:
    """(t_s, tension N) = the magnitude of the force, so a 1-axis load cell works too."""
    return stamp_to_s(wrench.header.stamp), float(np.linalg.norm(_xyz(wrench.wrench.force)))


def accel_to_yz(accel: AccelStamped, launch_side: str = 'port') -> Tuple[float, float, float]:
    """(t_s, a_y m/s², a_z m/s²) of an AccelStamped in ``world``, in the model plane
    (a_y outboard: mirrored for starboard)."""
    return (stamp_to_s(accel.header.stamp), outboard_sign(launch_side) * float(accel.accel.linear.y),
            float(accel.accel.linear.z))


def craft_output_to_messages(out: CraftOutput, imu_frame: str = 'craft_imu', launch_side: str = 'port'
                             ) -> Tuple[Odometry, AccelStamped, Imu, WrenchStamped]:
    """One core :class:`~rescue_craft_sim.live.stages.CraftOutput` -> craft Odometry, AccelStamped,
    Imu (specific force, as a real IMU reads) and the wire WrenchStamped, all with its stamp,
    mirrored onto REP-103 for ``launch_side``. Every number comes from the core; the angular
    acceleration is published as 0."""
    odom, accel = planar_state_to_messages(out.t_s, out.position_yz, out.velocity_yz, out.acceleration_yz,
                                           out.angle_rad, out.rate_rad_s, 0.0, 'craft_cog',
                                           launch_side=launch_side)
    side = outboard_sign(launch_side)
    imu = _imu_message(out.t_s, out.angle_rad, out.rate_rad_s, out.specific_force_body, imu_frame, side)
    wrench = _wrench_message(out.t_s, out.force_yz, WORLD_FRAME, side)
    return odom, accel, imu, wrench


def craft_sample_to_messages(sample: Mapping[str, object], hook_to_cog_m: float, gravity_m_s2: float,
                             previous: Optional[Mapping[str, object]] = None, launch_side: str = 'port'
                             ) -> Tuple[Odometry, AccelStamped, Imu, WrenchStamped]:
    """A ``CraftSample`` straight to messages (through the core's :func:`craft_output`)."""
    return craft_output_to_messages(craft_output(sample, previous, hook_to_cog_m, gravity_m_s2),
                                    launch_side=launch_side)
