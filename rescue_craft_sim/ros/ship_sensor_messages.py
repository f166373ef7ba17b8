"""Ship-sensor samples (:mod:`rescue_craft_sim.vessel.ship_sensors`) as ROS messages, and the
sea's true directions on ``wave_direction`` (geometry_msgs/Vector3Stamped, docs/ros_interface.md:
``x`` the wind sea's, ``y`` the swell's, ``z`` the wind's direction, deg true, where each comes
from; NaN when not given)."""
from __future__ import annotations

from typing import Tuple

from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu

from rescue_craft_sim.ros.motion_messages import WORLD_FRAME, s_to_stamp
from rescue_craft_sim.live.direction_input import TrueDirections
from rescue_craft_sim.live import message_fields
from rescue_craft_sim.vessel.ship_frame import heading_quaternion
from rescue_craft_sim.vessel.ship_sensors import HeadingSample, MruEpoch

MRU_FRAME = 'mru'


def heading_message(sample: HeadingSample, frame: str = WORLD_FRAME) -> QuaternionStamped:
    """The gyro's true heading as an ENU orientation (REP-103/105; the core converted it)."""
    msg = QuaternionStamped()
    msg.header.stamp = s_to_stamp(sample.t_s)
    msg.header.frame_id = frame
    q = msg.quaternion
    q.x, q.y, q.z, q.w = sample.orientation
    return msg


def true_heading_message(t_s: float, heading_deg: float, frame: str = WORLD_FRAME) -> QuaternionStamped:
    """A true heading (deg clockwise from north) at ``t_s`` as ``fpso/heading`` carries it."""
    return heading_message(HeadingSample(t_s, heading_deg, heading_quaternion(heading_deg), ''), frame)


def true_directions_message(t_s: float, wave_deg: float, swell_deg: float, wind_deg: float,
                            frame: str = WORLD_FRAME) -> Vector3Stamped:
    """The sea's true directions (deg, where each system comes from; NaN: not given) at ``t_s``."""
    msg = Vector3Stamped()
    msg.header.stamp = s_to_stamp(t_s)
    msg.header.frame_id = frame
    msg.vector.x, msg.vector.y, msg.vector.z = float(wave_deg), float(swell_deg), float(wind_deg)
    return msg


def true_directions(msg: Vector3Stamped) -> TrueDirections:
    """A ``wave_direction`` message as the core's :class:`TrueDirections` (checked there; the
    offline replay harness decodes a bag's with the same reader)."""
    return message_fields.true_directions(msg)


def mru_epoch_messages(epoch: MruEpoch, frame: str = MRU_FRAME) -> Tuple[Imu, Odometry]:
    """``mru/imu`` + ``mru/odom`` of one epoch, with one stamp (``mru_adapter`` pairs them by it).

    The Odometry keeps an identity orientation, so its twist (heave and sway rates) is in
    ``world`` as the adapter reads it; covariances stay all zero ("unknown", not "no estimate")."""
    stamp = s_to_stamp(epoch.t_s)
    imu = Imu()
    imu.header.stamp = stamp
    imu.header.frame_id = frame
    o = imu.orientation
    o.x, o.y, o.z, o.w = epoch.orientation
    imu.angular_velocity.x = float(epoch.roll_rate_rad_s)
    imu.linear_acceleration.y = float(epoch.specific_force_yz_m_s2[0])
    imu.linear_acceleration.z = float(epoch.specific_force_yz_m_s2[1])
    odom = Odometry()
    odom.header.stamp = stamp
    odom.header.frame_id = WORLD_FRAME
    odom.child_frame_id = frame
    odom.pose.pose.position.y = float(epoch.sway_m)
    odom.pose.pose.position.z = float(epoch.heave_m)
    odom.pose.pose.orientation.w = 1.0
    odom.twist.twist.linear.y = float(epoch.sway_rate_m_s)
    odom.twist.twist.linear.z = float(epoch.heave_rate_m_s)
    return imu, odom
