"""Reading the fields of decoded messages into core values (pure core: no message import).

The functions here only read attributes (``msg.header.stamp.sec`` ...), so they take rclpy
messages and ``rosbags`` message objects alike: the nodes decode what they receive with
them (through :mod:`rescue_craft_sim.nodes.conversions`), and the offline replay harness
decodes a bag with them at its edge (:func:`decode_stream_message`). Building messages is
the nodes' job (``nodes/``), never the core's.

``DiagnosticStatus.level`` is ``bytes`` in rclpy and an ``int`` in rosbags; both are read
here, in one place (:func:`level_name`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple

import numpy as np

from .sea_states import SeaState
from .ship_frame import body_to_world_yz, outboard_sign
from .timed_entry import EntryWindow

# DiagnosticStatus levels (the message's constants OK/WARN/ERROR/STALE are 0/1/2/3).
LEVEL_CODES: Dict[str, int] = {'GO': 0, 'CAUTION': 1, 'NO-GO': 2, 'STALE': 3}
LEVEL_BY_CODE: Dict[int, str] = {code: name for name, code in LEVEL_CODES.items()}
LEVEL_ALIASES = {'OK': 'GO', 'WARN': 'CAUTION', 'WARNING': 'CAUTION', 'ERROR': 'NO-GO',
                 'NOGO': 'NO-GO', 'NO_GO': 'NO-GO'}
SEA_STATE_KEYS = ('hs_m', 'tp_s', 'gamma', 'spectrum', 'wind_mean_kn', 'wind_std_kn', 'seed')

MotionSample = Tuple[float, np.ndarray, np.ndarray, np.ndarray]


class ConversionError(ValueError):
    """A message cannot be turned into a core input (names the field)."""


def stamp_to_ns(stamp: Any) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def stamp_to_s(stamp: Any) -> float:
    return float(stamp.sec) + 1e-9 * float(stamp.nanosec)


def level_code(level_name_: str) -> int:
    """0..3 of GO / CAUTION / NO-GO / STALE (or OK / WARN / ERROR)."""
    key = str(level_name_).strip().upper()
    key = LEVEL_ALIASES.get(key, key)
    try:
        return LEVEL_CODES[key]
    except KeyError as error:
        raise ConversionError(f'level: unknown level name {level_name_!r} '
                              f'(known: {", ".join(LEVEL_CODES)})') from error


def level_name(level: 'bytes | int') -> str:
    """GO / CAUTION / NO-GO / STALE of a DiagnosticStatus level (bytes from rclpy, int from bags)."""
    code = level if isinstance(level, int) else (bytes(level)[0] if len(bytes(level)) == 1 else -1)
    try:
        return LEVEL_BY_CODE[code]
    except KeyError as error:
        raise ConversionError(f'level: unknown DiagnosticStatus level {level!r}') from error


def roll_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Rotation about +x of quaternion (x, y, z, w) (its roll angle; planar motion assumed)."""
    return math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))


TWIST_FRAMES = ('child', 'world')
"""How an Odometry's twist is read: ``child`` (nav_msgs/Odometry's definition, what every node
publishes since the bags' ``odom_twist_frame: child``) or ``world`` (bags recorded before it)."""


def planar_twist(odom: Any, twist_frame: str = 'child') -> Tuple[float, float, float]:
    """(v_y, v_z, angular rate about +x) of an Odometry in its header frame (``world``, REP-103).

    The twist is in the child frame (the body, rolled by the pose's angle about +x), so its
    linear part is rotated back into ``world``; ``twist_frame='world'`` reads a twist that was
    published in the header frame (bags recorded before the child-frame convention).
    """
    tw = odom.twist.twist
    if twist_frame == 'world':
        return float(tw.linear.y), float(tw.linear.z), float(tw.angular.x)
    if twist_frame != 'child':
        raise ConversionError(f'odometry: twist_frame must be one of {TWIST_FRAMES}, got {twist_frame!r}')
    o = odom.pose.pose.orientation
    v_y, v_z = body_to_world_yz(roll_from_quaternion(o.x, o.y, o.z, o.w), tw.linear.y, tw.linear.z)
    return v_y, v_z, float(tw.angular.x)


LAUNCH_SIDE_KEY, TWIST_FRAME_KEY = 'launch_side', 'odom_twist_frame'
"""Bag metadata (custom data) keys: the davit's side and how the bag's Odometry twists are expressed."""


LEGACY_CONVENTIONS = {LAUNCH_SIDE_KEY: 'port', TWIST_FRAME_KEY: 'world'}
"""What a bag recorded before these keys existed holds: a port davit, twists in ``world``."""


def bag_conventions(custom_data: Dict[str, str]) -> Tuple[str, str]:
    """(launch side, twist frame) of a message stream from its custom data; missing keys
    mean today's conventions (port, child frame). A bag read from disk without the keys
    gets :data:`LEGACY_CONVENTIONS` first (``replay_harness.bag_stream``)."""
    side = custom_data.get(LAUNCH_SIDE_KEY, 'port')
    outboard_sign(side)   # a bad value: ValueError naming it
    frame = custom_data.get(TWIST_FRAME_KEY, 'child')
    if frame not in TWIST_FRAMES:
        raise ConversionError(f'bag {TWIST_FRAME_KEY}: {frame!r} is not one of {TWIST_FRAMES}')
    return side, frame


def fpso_motion(odom: Any, accel: Any, cog_z_m: float, launch_side: str = 'port',
                twist_frame: str = 'child') -> MotionSample:
    """Odometry + AccelStamped of the FPSO CoG -> (t_s, displacement, velocity, acceleration).

    Arrays are (sway, heave, roll) and rates in the model plane (y outboard): REP-103's y and
    rotations about +x are mirrored for a starboard davit (:mod:`rescue_craft_sim.ship_frame`).
    NaN is passed through (the core rejects and counts it); a stamp mismatch is a
    :class:`ConversionError`.
    """
    if stamp_to_ns(odom.header.stamp) != stamp_to_ns(accel.header.stamp):
        raise ConversionError('fpso motion: odom and accel stamps differ')
    side = outboard_sign(launch_side)
    p, o = odom.pose.pose.position, odom.pose.pose.orientation
    roll = roll_from_quaternion(o.x, o.y, o.z, o.w)
    v_y, v_z, rate = planar_twist(odom, twist_frame)
    ac = accel.accel
    displacement = np.array([side * p.y, p.z - cog_z_m, side * roll], dtype=float)
    velocity = np.array([side * v_y, v_z, side * rate], dtype=float)
    acceleration = np.array([side * ac.linear.y, ac.linear.z, side * ac.angular.x], dtype=float)
    return stamp_to_s(odom.header.stamp), displacement, velocity, acceleration


def values_dict(status: Any) -> Dict[str, str]:
    return {kv.key: kv.value for kv in status.values}


def status_fields(status: Any) -> Tuple[str, str, Dict[str, str]]:
    """DiagnosticStatus -> (level name, reason, values) (what a bridge consumer reads)."""
    return level_name(status.level), status.message, values_dict(status)


def sea_state_from_values(values: Dict[str, str], message: str = '') -> Tuple[SeaState, int]:
    """(sea state, seed) of a ``sea_state`` status's values; a missing or bad key names the key."""
    missing = [key for key in SEA_STATE_KEYS if key not in values]
    if missing:
        raise ConversionError(f'sea_state: missing key {missing[0]!r}')
    try:
        numbers = {key: float(values[key]) for key in ('hs_m', 'tp_s', 'gamma',
                                                       'wind_mean_kn', 'wind_std_kn')}
        seed = int(values['seed'])
    except ValueError as error:
        raise ConversionError(f'sea_state: malformed number: {error}') from error
    sea = SeaState(spectrum=values['spectrum'], name=values.get('sea_name', message or 'custom'),
                   **numbers)
    return sea, seed


def status_to_sea_state(status: Any) -> Tuple[SeaState, int]:
    return sea_state_from_values(values_dict(status), status.message)


def entry_window(status: Any) -> EntryWindow:
    """A ``launch_window`` status -> :class:`~rescue_craft_sim.timed_entry.EntryWindow`: STALE,
    or a window without ``best_entry_s`` (not a timed-entry search), gives no entry; a
    malformed number raises ConversionError."""
    values = values_dict(status)
    fresh = level_name(status.level) != 'STALE'
    try:
        entry = float(values['best_entry_s']) if fresh and 'best_entry_s' in values else None
        valid_until = float(values.get('valid_until_s', 'nan')) if fresh else math.nan
        stamp = float(values.get('stamp_s', 'nan'))
        first = float(values['first_entry_s']) if entry is not None and 'first_entry_s' in values else None
    except ValueError as error:
        raise ConversionError(f'launch_window: malformed number: {error}') from error
    return EntryWindow(fresh and entry is not None, entry, valid_until, stamp, first)


# ----------------------------------------------------------------------------- bag edge

ODOM, ACCEL, SEA_STATE = 'fpso/odom', 'fpso/accel', 'sea_state'


@dataclass(frozen=True)
class MotionHalf:
    """One half of an FPSO motion sample (its Odometry or its AccelStamped), as received."""
    kind: str          # ODOM or ACCEL
    message: Any


@dataclass(frozen=True)
class SeaStateInput:
    sea: Optional[SeaState]
    seed: int
    error: Optional[str] = None


def decode_input(topic: str, message: Any) -> Any:
    """A received input as the core takes it: a :class:`MotionHalf` (paired later by stamp)
    or a :class:`SeaStateInput`."""
    if topic in (ODOM, ACCEL):
        return MotionHalf(topic, message)
    if topic == SEA_STATE:
        try:
            sea, seed = status_to_sea_state(message)
        except ValueError as error:
            return SeaStateInput(None, 0, str(error))
        return SeaStateInput(sea, seed)
    raise ConversionError(f'{topic}: not an input topic')


RADAR_FIELDS = ('y', 'z')   # the scan line's inertial y (= ±range, REP-103), elevation (m)


def radar_scan_fields(cloud: Any, launch_side: str = 'port') -> Tuple[float, np.ndarray, np.ndarray]:
    """A wave-radar PointCloud2 (float64 fields ``y``, ``z``; ``y`` negative for a starboard
    davit) -> (stamp s, range m, elevation m)."""
    names = [f.name for f in cloud.fields]
    if tuple(names[:2]) != RADAR_FIELDS or int(cloud.point_step) != 16 or bool(cloud.is_bigendian):
        raise ConversionError(f'wave radar scan: expected float64 fields {RADAR_FIELDS}, got {names}')
    data = np.frombuffer(bytes(cloud.data), dtype='<f8').reshape(-1, 2)
    return stamp_to_s(cloud.header.stamp), outboard_sign(launch_side) * data[:, 0], data[:, 1].copy()


def header_stamp_ns(message: Any, default_ns: int) -> int:
    header = getattr(message, 'header', None)
    return default_ns if header is None else stamp_to_ns(header.stamp)
