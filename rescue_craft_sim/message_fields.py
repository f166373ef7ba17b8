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


def fpso_motion(odom: Any, accel: Any, cog_z_m: float) -> MotionSample:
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


RADAR_FIELDS = ('y', 'z')   # range along the incoming-wave line (= inertial y, m), elevation (m)


def radar_scan_fields(cloud: Any) -> Tuple[float, np.ndarray, np.ndarray]:
    """A wave-radar PointCloud2 (float64 fields ``y``, ``z``) -> (stamp s, range m, elevation m)."""
    names = [f.name for f in cloud.fields]
    if tuple(names[:2]) != RADAR_FIELDS or int(cloud.point_step) != 16 or bool(cloud.is_bigendian):
        raise ConversionError(f'wave radar scan: expected float64 fields {RADAR_FIELDS}, got {names}')
    data = np.frombuffer(bytes(cloud.data), dtype='<f8').reshape(-1, 2)
    return stamp_to_s(cloud.header.stamp), data[:, 0].copy(), data[:, 1].copy()


def header_stamp_ns(message: Any, default_ns: int) -> int:
    header = getattr(message, 'header', None)
    return default_ns if header is None else stamp_to_ns(header.stamp)
