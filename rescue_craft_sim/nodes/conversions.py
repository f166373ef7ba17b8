"""The one place where ROS messages meet the core (every node converts through here).

Frames (docs/ros_interface.md, DESIGN.md): the model plane (y outboard, z up) is the
(y, z) plane of frame ``world`` (x forward along the FPSO); roll η4 and the craft angle θ
are rotations about +x. Stamps are model time: ``t_s`` = the ROS time of the stamp in s.

``DiagnosticStatus.level`` is ``bytes`` in rclpy: levels are only ever made from the
message constants here (:data:`LEVEL_BYTES`), never from ASCII digits.
"""
from __future__ import annotations

import json
import math
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu
from std_msgs.msg import String

from ..message_fields import (LEVEL_ALIASES, SEA_STATE_KEYS, ConversionError, roll_from_quaternion,  # noqa: F401
                              level_name, stamp_to_ns, stamp_to_s, status_to_sea_state, values_dict)
from ..message_fields import fpso_motion as messages_to_fpso_motion  # noqa: F401
from ..message_fields import status_fields as status_to_advisory_fields  # noqa: F401
from ..sea_states import SeaState
from ..stages import CraftOutput, DynamicsOutput, EventOutput, LimitSummary, PhaseOutput, craft_output

WORLD_FRAME = 'world'

# Advisory / criterion level names <-> DiagnosticStatus level constants (bytes in rclpy).
LEVEL_BYTES: Dict[str, bytes] = {
    'GO': DiagnosticStatus.OK,
    'CAUTION': DiagnosticStatus.WARN,
    'NO-GO': DiagnosticStatus.ERROR,
    'STALE': DiagnosticStatus.STALE,
}
LEVEL_NAMES: Dict[bytes, str] = {value: name for name, value in LEVEL_BYTES.items()}
_LEVEL_ALIASES = LEVEL_ALIASES

Vector3 = Tuple[float, float, float]




# ----------------------------------------------------------------------------- time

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


# ----------------------------------------------------------------------------- levels

def level_bytes(name: str) -> bytes:
    """The DiagnosticStatus level constant for GO / CAUTION / NO-GO / STALE (or OK/WARN/ERROR)."""
    key = str(name).strip().upper()
    key = _LEVEL_ALIASES.get(key, key)
    try:
        return LEVEL_BYTES[key]
    except KeyError as error:
        raise ConversionError(f'level: unknown level name {name!r} '
                              f'(known: {", ".join(LEVEL_BYTES)})') from error


# ----------------------------------------------------------------------------- rotations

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


# ----------------------------------------------------------------------------- rigid motion

def planar_state_to_messages(t_s: 'float | int | Time', position_yz: Sequence[float],
                             velocity_yz: Sequence[float], acceleration_yz: Sequence[float],
                             angle_rad: float, rate_rad_s: float, angular_acc_rad_s2: float,
                             child_frame: str, frame: str = WORLD_FRAME) -> Tuple[Odometry, AccelStamped]:
    """Odometry (pose, twist in ``frame``) + AccelStamped (same stamp) of a planar body point.

    ``t_s``: model time in s, or exact ns (int), or a stamp. ``position_yz`` etc. are the
    (y, z) components; the angle is a rotation about +x.
    Twist and acceleration are expressed in ``frame`` (the inertial world frame), and
    ``child_frame_id`` only names the body: documented in docs/ros_interface.md.
    """
    stamp = as_stamp(t_s)
    odom = Odometry()
    odom.header.stamp = stamp
    odom.header.frame_id = frame
    odom.child_frame_id = child_frame
    odom.pose.pose.position.y = float(position_yz[0])
    odom.pose.pose.position.z = float(position_yz[1])
    q = roll_quaternion(float(angle_rad))
    o = odom.pose.pose.orientation
    o.x, o.y, o.z, o.w = q
    odom.twist.twist.linear.y = float(velocity_yz[0])
    odom.twist.twist.linear.z = float(velocity_yz[1])
    odom.twist.twist.angular.x = float(rate_rad_s)
    accel = AccelStamped()
    accel.header.stamp = Time(sec=stamp.sec, nanosec=stamp.nanosec)  # its own object, same instant
    accel.header.frame_id = frame
    accel.accel.linear.y = float(acceleration_yz[0])
    accel.accel.linear.z = float(acceleration_yz[1])
    accel.accel.angular.x = float(angular_acc_rad_s2)
    return odom, accel


def fpso_motion_to_messages(t_s: 'float | int | Time', displacement: Sequence[float], velocity: Sequence[float],
                            acceleration: Sequence[float], cog_z_m: float,
                            child_frame: str = 'fpso_cog') -> Tuple[Odometry, AccelStamped]:
    """FPSO CoG sample (sway m, heave m, roll rad; and rates) -> Odometry + AccelStamped.

    Pose position is (0, η2, z_G + η3), the CoG's inertial position.
    """
    d, v, a = displacement, velocity, acceleration
    return planar_state_to_messages(t_s, (d[0], cog_z_m + d[1]), (v[0], v[1]), (a[0], a[1]),
                                    d[2], v[2], a[2], child_frame)


# ----------------------------------------------------------------------------- craft

def craft_imu_message(t_s: float, angle_rad: float, rate_rad_s: float,
                      acceleration_yz: Sequence[float], gravity_m_s2: float, frame: str = 'craft_imu') -> Imu:
    """A simulated craft IMU at the CoG, as a real one reads it (gravity included).

    Specific force ``f = a - g`` (``g`` = (0, 0, -9.81) in ``world``), expressed in the
    craft frame, which is rotated by ``angle_rad`` about +x: a craft hanging still reads
    +9.81 m/s² along its z axis, a free fall reads 0.
    """
    f_world = np.array([0.0, float(acceleration_yz[0]), float(acceleration_yz[1]) + gravity_m_s2])
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    f_body = np.array([f_world[0], c * f_world[1] + s * f_world[2], -s * f_world[1] + c * f_world[2]])
    imu = Imu()
    imu.header.stamp = s_to_stamp(t_s)
    imu.header.frame_id = frame
    o = imu.orientation
    o.x, o.y, o.z, o.w = roll_quaternion(float(angle_rad))
    imu.angular_velocity.x = float(rate_rad_s)
    _set_xyz(imu.linear_acceleration, f_body)
    # Exact simulated values: covariances zero ("known"), per sensor_msgs/Imu.
    return imu


def imu_to_core(imu: Imu) -> Tuple[float, Tuple[float, float, float, float], Vector3]:
    """IMU message -> (t_s, orientation (x, y, z, w), specific force in the IMU frame m/s²)."""
    o = imu.orientation
    return (stamp_to_s(imu.header.stamp), (o.x, o.y, o.z, o.w),
            tuple(_xyz(imu.linear_acceleration).tolist()))


def tension_wrench_message(t_s: float, tension_n: float, wire_angle_rad: float,
                           frame: str = WORLD_FRAME) -> WrenchStamped:
    """Wire force on the hook, in ``world``: magnitude ``tension_n`` along the wire, upwards
    to the nock, i.e. (0, -T sin φ, T cos φ)."""
    wrench = WrenchStamped()
    wrench.header.stamp = s_to_stamp(t_s)
    wrench.header.frame_id = frame
    wrench.wrench.force.y = -float(tension_n) * math.sin(wire_angle_rad)
    wrench.wrench.force.z = float(tension_n) * math.cos(wire_angle_rad)
    return wrench


def wrench_to_tension(wrench: WrenchStamped) -> Tuple[float, float]:
    """(t_s, tension N) = the magnitude of the force, so a 1-axis load cell works too."""
    return stamp_to_s(wrench.header.stamp), float(np.linalg.norm(_xyz(wrench.wrench.force)))


def accel_to_yz(accel: AccelStamped) -> Tuple[float, float, float]:
    """(t_s, a_y m/s², a_z m/s²) of an AccelStamped in ``world``."""
    return stamp_to_s(accel.header.stamp), float(accel.accel.linear.y), float(accel.accel.linear.z)


def craft_output_to_messages(out: CraftOutput, imu_frame: str = 'craft_imu'
                             ) -> Tuple[Odometry, AccelStamped, Imu, WrenchStamped]:
    """One core :class:`~rescue_craft_sim.stages.CraftOutput` -> craft Odometry, AccelStamped,
    Imu (specific force, as a real IMU reads) and the wire WrenchStamped, all with its stamp.
    Every number comes from the core; the angular acceleration is published as 0."""
    odom, accel = planar_state_to_messages(out.t_s, out.position_yz, out.velocity_yz, out.acceleration_yz,
                                           out.angle_rad, out.rate_rad_s, 0.0, 'craft_cog')
    imu = Imu()
    imu.header.stamp = s_to_stamp(out.t_s)
    imu.header.frame_id = imu_frame
    o = imu.orientation
    o.x, o.y, o.z, o.w = roll_quaternion(float(out.angle_rad))
    imu.angular_velocity.x = float(out.rate_rad_s)
    _set_xyz(imu.linear_acceleration, out.specific_force_body)
    # Exact simulated values: covariances zero ("known"), per sensor_msgs/Imu.
    wrench = WrenchStamped()
    wrench.header.stamp = s_to_stamp(out.t_s)
    wrench.header.frame_id = WORLD_FRAME
    wrench.wrench.force.y = float(out.force_yz[0])
    wrench.wrench.force.z = float(out.force_yz[1])
    return odom, accel, imu, wrench


def craft_sample_to_messages(sample: Mapping[str, object], hook_to_cog_m: float, gravity_m_s2: float,
                             previous: Optional[Mapping[str, object]] = None
                             ) -> Tuple[Odometry, AccelStamped, Imu, WrenchStamped]:
    """A ``CraftSample`` straight to messages (through the core's :func:`craft_output`)."""
    return craft_output_to_messages(craft_output(sample, previous, hook_to_cog_m, gravity_m_s2))


def limit_summary_to_array(summary: LimitSummary, name: str) -> DiagnosticArray:
    """limit_monitor's DiagnosticArray: the summary first, then one status per criterion."""
    statuses = [criterion_to_status(c, name) for c in summary.criteria]
    statuses.insert(0, diagnostic_status(name, summary.level, summary.message, summary.counters))
    return diagnostic_array(max(summary.t_s, 0.0), statuses)


def dynamics_output_messages(output: DynamicsOutput) -> List[Tuple[str, object]]:
    """(topic, message) pairs a launch_dynamics output is published as, in order."""
    if isinstance(output, CraftOutput):
        odom, accel, imu, wrench = craft_output_to_messages(output)
        # craft/accel first: the latency the benchmark measures ends there
        return [('craft/accel', accel), ('craft/odom', odom), ('craft/imu', imu), ('wire/tension', wrench)]
    if isinstance(output, EventOutput):
        return [('launch/events', event_message(output.t_s, output.kind, output.detail))]
    if isinstance(output, PhaseOutput):
        return [('launch/phase', string_message(output.phase))]
    raise TypeError(f'not a launch_dynamics output: {type(output).__name__}')


def string_message(text: str) -> String:
    return String(data=str(text))


def event_message(t_s: float, kind: str, detail: object) -> String:
    """A launch event as one JSON line: {"t_s", "kind", "detail"}."""
    return String(data=json.dumps({'t_s': float(t_s), 'kind': str(kind), 'detail': _jsonable(detail)}))


def _jsonable(value: object) -> object:
    if isinstance(value, (str, int, bool)) or value is None:
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return _jsonable(value.item())
    return str(value)


# ----------------------------------------------------------------------------- diagnostics

def format_value(value: object) -> str:
    """A KeyValue value: floats with 6 significant digits, the rest as text."""
    if isinstance(value, (float, np.floating)):
        return f'{float(value):.6g}'
    return str(value)


def key_values(values: Mapping[str, object]) -> list:
    return [KeyValue(key=str(key), value=format_value(value)) for key, value in values.items()]


def diagnostic_status(name: str, level: str, message: str, values: Mapping[str, object],
                      hardware_id: str = '') -> DiagnosticStatus:
    """A DiagnosticStatus with ``level`` given by name (GO/CAUTION/NO-GO/STALE or OK/WARN/ERROR)."""
    return DiagnosticStatus(level=level_bytes(level), name=name, message=str(message),
                            hardware_id=hardware_id, values=key_values(values))


def diagnostic_array(t_s: float, statuses: Iterable[DiagnosticStatus]) -> DiagnosticArray:
    array = DiagnosticArray()
    array.header.stamp = s_to_stamp(t_s)
    array.status = list(statuses)
    return array


def advisory_to_status(advisory, name: str, hardware_id: str = '') -> DiagnosticStatus:
    """Core ``Advisory`` (level, reason, values, stamp_s) -> DiagnosticStatus.

    ``values`` keep the core's strings, plus ``level`` and ``stamp_s`` so a consumer that
    only reads key/values has everything.
    """
    values = dict(advisory.values)
    values.setdefault('level', advisory.level)
    values.setdefault('stamp_s', f'{float(advisory.stamp_s):.6f}')  # full precision: a ROS time
    return diagnostic_status(name, advisory.level, advisory.reason, values, hardware_id)


def criterion_to_status(criterion, prefix: str) -> DiagnosticStatus:
    """Core ``CriterionStatus`` (name, level, value, threshold, margin, message) -> DiagnosticStatus."""
    values = {'value': criterion.value, 'threshold': criterion.threshold, 'margin': criterion.margin,
              'level': criterion.level}
    return diagnostic_status(f'{prefix}/{criterion.name}', criterion.level, criterion.message, values)


# ----------------------------------------------------------------------------- sea state



def sea_state_to_status(sea: SeaState, seed: int, name: str = 'fpso_motion/sea_state'
                        ) -> DiagnosticStatus:
    """The running sea state as a DiagnosticStatus (level OK) with KeyValues of SEA_STATE_KEYS."""
    values = {'hs_m': repr(float(sea.hs_m)), 'tp_s': repr(float(sea.tp_s)),
              'gamma': repr(float(sea.gamma)), 'spectrum': sea.spectrum,
              'wind_mean_kn': repr(float(sea.wind_mean_kn)),
              'wind_std_kn': repr(float(sea.wind_std_kn)), 'seed': str(int(seed)),
              'sea_name': sea.name}
    return DiagnosticStatus(level=DiagnosticStatus.OK, name=name, message=sea.name,
                            hardware_id='', values=key_values(values))


def optional_float(text: Optional[str]) -> float:
    """A KeyValue value as float (NaN when absent or not a number)."""
    try:
        return float(text) if text is not None else math.nan
    except ValueError:
        return math.nan


# ----------------------------------------------------------------------------- harness outputs

def harness_output_message(output) -> object:
    """The message a node publishes for one :class:`rescue_craft_sim.replay_harness.HarnessOutput`
    (the harness itself stays free of message packages)."""
    payload = output.payload
    if output.topic == 'advisory':
        return advisory_to_status(payload, 'launch_advisor', payload.values.get('design', ''))
    if output.topic == 'limit_status':
        return limit_summary_to_array(payload, 'limit_monitor')
    for topic, message in dynamics_output_messages(payload):
        if topic == output.topic:
            return message
    raise ValueError(f'{output.topic}: not a harness output topic')
