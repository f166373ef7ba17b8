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
from typing import Dict, Iterable, Mapping, Optional, Sequence, Tuple

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import AccelStamped, WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu
from std_msgs.msg import String

from ..sea_states import SeaState

WORLD_FRAME = 'world'
GRAVITY_M_S2 = 9.81

# Advisory / criterion level names <-> DiagnosticStatus level constants (bytes in rclpy).
LEVEL_BYTES: Dict[str, bytes] = {
    'GO': DiagnosticStatus.OK,
    'CAUTION': DiagnosticStatus.WARN,
    'NO-GO': DiagnosticStatus.ERROR,
    'STALE': DiagnosticStatus.STALE,
}
LEVEL_NAMES: Dict[bytes, str] = {value: name for name, value in LEVEL_BYTES.items()}
# Names the limit monitor's criteria may use for the same three severities.
_LEVEL_ALIASES = {'OK': 'GO', 'WARN': 'CAUTION', 'WARNING': 'CAUTION', 'ERROR': 'NO-GO',
                  'NOGO': 'NO-GO', 'NO_GO': 'NO-GO'}

Vector3 = Tuple[float, float, float]


class ConversionError(ValueError):
    """A message cannot be turned into a core input (names the field)."""


# ----------------------------------------------------------------------------- time

def stamp_to_s(stamp: Time) -> float:
    return float(stamp.sec) + 1e-9 * float(stamp.nanosec)


def stamp_to_ns(stamp: Time) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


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

def level_bytes(level_name: str) -> bytes:
    """The DiagnosticStatus level constant for GO / CAUTION / NO-GO / STALE (or OK/WARN/ERROR)."""
    key = str(level_name).strip().upper()
    key = _LEVEL_ALIASES.get(key, key)
    try:
        return LEVEL_BYTES[key]
    except KeyError as error:
        raise ConversionError(f'level: unknown level name {level_name!r} '
                              f'(known: {", ".join(LEVEL_BYTES)})') from error


def level_name(level: bytes | int) -> str:
    """GO / CAUTION / NO-GO / STALE of a DiagnosticStatus level (bytes from rclpy, int from bags)."""
    if isinstance(level, int):
        level = bytes([level])
    try:
        return LEVEL_NAMES[bytes(level)]
    except KeyError as error:
        raise ConversionError(f'level: unknown DiagnosticStatus level {level!r}') from error


# ----------------------------------------------------------------------------- rotations

def roll_quaternion(roll_rad: float) -> Tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of a rotation ``roll_rad`` about +x."""
    half = 0.5 * roll_rad
    return (math.sin(half), 0.0, 0.0, math.cos(half))


def roll_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Rotation about +x of quaternion (x, y, z, w) (its roll angle; planar motion assumed)."""
    return math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))


def _set_xyz(target, values: Sequence[float]) -> None:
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


def messages_to_fpso_motion(odom: Odometry, accel: AccelStamped, cog_z_m: float
                            ) -> Tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """Odometry + AccelStamped of the FPSO CoG -> (t_s, displacement, velocity, acceleration).

    Arrays are (sway, heave, roll) and rates. NaN is passed through (the core rejects and
    counts it); a stamp mismatch is a :class:`ConversionError`.
    """
    if stamp_to_ns(odom.header.stamp) != stamp_to_ns(accel.header.stamp):
        raise ConversionError('fpso motion: odom and accel stamps differ')
    p, o = odom.pose.pose.position, odom.pose.pose.orientation
    roll = roll_from_quaternion(o.x, o.y, o.z, o.w)
    tw, ac = odom.twist.twist, accel.accel
    displacement = np.array([p.y, p.z - cog_z_m, roll], dtype=float)
    velocity = np.array([tw.linear.y, tw.linear.z, tw.angular.x], dtype=float)
    acceleration = np.array([ac.linear.y, ac.linear.z, ac.angular.x], dtype=float)
    return stamp_to_s(odom.header.stamp), displacement, velocity, acceleration


# ----------------------------------------------------------------------------- craft

def craft_imu_message(t_s: float, angle_rad: float, rate_rad_s: float,
                      acceleration_yz: Sequence[float], frame: str = 'craft_imu') -> Imu:
    """A simulated craft IMU at the CoG, as a real one reads it (gravity included).

    Specific force ``f = a - g`` (``g`` = (0, 0, -9.81) in ``world``), expressed in the
    craft frame, which is rotated by ``angle_rad`` about +x: a craft hanging still reads
    +9.81 m/s² along its z axis, a free fall reads 0.
    """
    f_world = np.array([0.0, float(acceleration_yz[0]), float(acceleration_yz[1]) + GRAVITY_M_S2])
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


def craft_sample_to_messages(sample: Mapping[str, object], hook_to_cog_m: float = 2.0,
                             previous: Optional[Mapping[str, object]] = None
                             ) -> Tuple[Odometry, AccelStamped, Imu, WrenchStamped]:
    """One ``rescue_craft_sim.launch.CraftSample`` -> craft Odometry, AccelStamped, Imu and the
    wire WrenchStamped, all with the sample's stamp.

    The craft angle rate is the sample's ``theta_dot_rad_s`` when the core gives it, else the
    backward difference to ``previous`` (0 for the first sample); the angular acceleration
    is not given by the core and is published as 0. The wire force acts on the hook, which
    sits ``hook_to_cog_m`` from the craft CoG along the craft's axis, towards the nock.
    """
    t_s = float(sample['time_s'])
    theta = float(sample['theta_rad'])
    if 'theta_dot_rad_s' in sample:
        rate = float(sample['theta_dot_rad_s'])
    elif previous is not None and float(sample['time_s']) > float(previous['time_s']):
        rate = (theta - float(previous['theta_rad'])) / (t_s - float(previous['time_s']))
    else:
        rate = 0.0
    position = (float(sample['craft_y_m']), float(sample['craft_z_m']))
    acceleration = (float(sample['craft_ay_m_s2']), float(sample['craft_az_m_s2']))
    odom, accel = planar_state_to_messages(
        t_s, position, (float(sample['craft_vy_m_s']), float(sample['craft_vz_m_s'])), acceleration,
        theta, rate, 0.0, 'craft_cog')
    imu = craft_imu_message(t_s, theta, rate, acceleration)
    if 'wire_angle_rad' in sample:
        wire_angle = float(sample['wire_angle_rad'])
    else:  # φ from the vertical, from the geometry
        hook = (position[0] - hook_to_cog_m * math.sin(theta), position[1] + hook_to_cog_m * math.cos(theta))
        wire = (float(sample['nock_y_m']) - hook[0], float(sample['nock_z_m']) - hook[1])
        wire_angle = math.atan2(-wire[0], wire[1]) if (wire[0] or wire[1]) else 0.0
    wrench = tension_wrench_message(t_s, float(sample['wire_tension_n']), wire_angle)
    return odom, accel, imu, wrench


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


def values_dict(status: DiagnosticStatus) -> Dict[str, str]:
    return {kv.key: kv.value for kv in status.values}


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


def status_to_advisory_fields(status: DiagnosticStatus) -> Tuple[str, str, Dict[str, str]]:
    """DiagnosticStatus -> (level name, reason, values) (what a bridge consumer reads)."""
    return level_name(status.level), status.message, values_dict(status)


def criterion_to_status(criterion, prefix: str) -> DiagnosticStatus:
    """Core ``CriterionStatus`` (name, level, value, threshold, margin, message) -> DiagnosticStatus."""
    values = {'value': criterion.value, 'threshold': criterion.threshold, 'margin': criterion.margin,
              'level': criterion.level}
    return diagnostic_status(f'{prefix}/{criterion.name}', criterion.level, criterion.message, values)


# ----------------------------------------------------------------------------- sea state

SEA_STATE_KEYS = ('hs_m', 'tp_s', 'gamma', 'spectrum', 'wind_mean_kn', 'wind_std_kn', 'seed')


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


def status_to_sea_state(status: DiagnosticStatus) -> Tuple[SeaState, int]:
    """Inverse of :func:`sea_state_to_status`; a missing or bad key names the key."""
    values = values_dict(status)
    missing = [key for key in SEA_STATE_KEYS if key not in values]
    if missing:
        raise ConversionError(f'sea_state: missing key {missing[0]!r}')
    try:
        numbers = {key: float(values[key]) for key in ('hs_m', 'tp_s', 'gamma',
                                                       'wind_mean_kn', 'wind_std_kn')}
        seed = int(values['seed'])
    except ValueError as error:
        raise ConversionError(f'sea_state: malformed number: {error}') from error
    sea = SeaState(spectrum=values['spectrum'], name=values.get('sea_name', status.message or 'custom'),
                   **numbers)
    return sea, seed


def optional_float(text: Optional[str]) -> float:
    """A KeyValue value as float (NaN when absent or not a number)."""
    try:
        return float(text) if text is not None else math.nan
    except ValueError:
        return math.nan


# ----------------------------------------------------------------------------- wave radar scans

RADAR_FIELDS = ('y', 'z')   # range along the incoming-wave line (= inertial y, m), elevation (m)


def radar_scan_to_cloud(stamp_s: float, range_m: Sequence[float], elevation_m: Sequence[float],
                        frame_id: str = 'world'):
    """A wave-radar scan as ``sensor_msgs/PointCloud2``: one point per range cell, float64
    fields ``y`` (range upwind from the FPSO CoG, m) and ``z`` (sea-surface elevation, m,
    NaN = no return), stamped in model time (MODEL.md §11)."""
    from sensor_msgs.msg import PointCloud2, PointField
    data = np.ascontiguousarray(np.stack([np.asarray(range_m, dtype='<f8'),
                                          np.asarray(elevation_m, dtype='<f8')], axis=1))
    msg = PointCloud2()
    msg.header.stamp = as_stamp(stamp_s)
    msg.header.frame_id = frame_id
    msg.height, msg.width = 1, int(data.shape[0])
    msg.fields = [PointField(name=name, offset=8 * i, datatype=PointField.FLOAT64, count=1)
                  for i, name in enumerate(RADAR_FIELDS)]
    msg.is_bigendian = False
    msg.point_step = 16
    msg.row_step = 16 * msg.width
    msg.data = data.tobytes()
    msg.is_dense = bool(np.all(np.isfinite(data)))
    return msg


def cloud_to_radar_scan(msg) -> Tuple[float, np.ndarray, np.ndarray]:
    """Inverse of :func:`radar_scan_to_cloud`: (stamp s, range m, elevation m)."""
    names = [f.name for f in msg.fields]
    if tuple(names[:2]) != RADAR_FIELDS or msg.point_step != 16 or msg.is_bigendian:
        raise ConversionError(f'wave radar scan: expected float64 fields {RADAR_FIELDS}, got {names}')
    data = np.frombuffer(bytes(msg.data), dtype='<f8').reshape(-1, 2)
    return stamp_to_s(msg.header.stamp), data[:, 0].copy(), data[:, 1].copy()
