"""Reading the fields of decoded messages into core values (pure core: no message import).

The functions here only read attributes (``msg.header.stamp.sec`` ...), so they take rclpy
messages and ``rosbags`` message objects alike: the nodes decode what they receive with
them (through :mod:`rescue_craft_sim.ros.conversions`), and the offline replay harness
decodes a bag with them at its edge (:func:`decode_stream_message`). Building messages is
the nodes' job (``nodes/``), never the core's.

``DiagnosticStatus.level`` is ``bytes`` in rclpy and an ``int`` in rosbags; both are read
here, in one place (:func:`read_status`, :func:`level_name`), for every reader of
``advisory`` and ``launch_window`` (bridge display, console, graph driver, bag and replay
readers). A level other than the four constants is read as STALE with a reason naming it:
a reader never shows a level it cannot vouch for, and never fails on one.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict, NamedTuple, Optional, Tuple

import numpy as np

from rescue_craft_sim.decision.levels import ALIASES, Level
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.settings import topics
from rescue_craft_sim.settings.seeding import MAX_SEED
from rescue_craft_sim.vessel.ship_frame import body_to_world_yz, outboard_sign
from rescue_craft_sim.craft.timed_entry import EntryWindow
from rescue_craft_sim.vessel.ship_frame import roll_from_quaternion as roll_from_quaternion   # re-exported

# The levels, their DiagnosticStatus codes and other spellings: decision.levels.Level alone.
LEVEL_ALIASES = ALIASES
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
    try:
        return Level.parse(level_name_).code
    except ValueError as error:
        raise ConversionError(f'level: {error}') from None


def _level_code(level: Any) -> Optional[int]:
    """The code of a level as received: one byte (rclpy) or an int (rosbags); None otherwise."""
    if isinstance(level, (bytes, bytearray)):
        return level[0] if len(level) == 1 else None
    if isinstance(level, int) and not isinstance(level, bool):
        return level
    return None


def _level_text(level: Any) -> str:
    code = _level_code(level)
    return repr(level) if code is None else str(code)


def level_name(level: Any) -> Level:
    """GO / CAUTION / NO-GO / STALE of a DiagnosticStatus level (bytes from rclpy, int from
    bags); STALE for any other value (:func:`read_status` says which). Never raises."""
    code = _level_code(level)
    return (code is not None and Level.from_code(code)) or Level.STALE


class StatusReading(NamedTuple):
    """A received DiagnosticStatus as a reader shows it."""

    level: str                 # GO / CAUTION / NO-GO / STALE (STALE when the message is malformed)
    reason: str                # the status's message, or why it is read as STALE
    values: Dict[str, str]
    problem: str               # '' or what was wrong with the message (for the reader's log and count)


def read_status(status: Any, what: str = 'advisory') -> StatusReading:
    """Read a DiagnosticStatus of topic ``what`` for display: an unknown level (not 0..3)
    or unreadable fields give STALE with the reason ("unknown advisory level 4"); the
    malformed message's own text is not shown as its reason. Never raises."""
    try:
        values = values_dict(status)
        message = str(status.message)
        level = status.level
    except Exception as error:  # noqa: BLE001 - a reader must survive any malformed message
        problem = f'unreadable {what} message ({type(error).__name__}: {error})'
        return StatusReading(Level.STALE, f'STALE: {problem}', {}, problem)
    code = _level_code(level)
    if code is None or Level.from_code(code) is None:
        problem = f'unknown {what} level {_level_text(level)}'
        return StatusReading(Level.STALE, f'STALE: {problem}', values, problem)
    return StatusReading(level_name(level), message, values, '')


def several_writers(count: Optional[int], what: str = 'advisory') -> Optional[str]:
    """Why a reader matched with ``count`` writers of ``what`` shows STALE (None: it need not):
    with more than one, which message is current cannot be told."""
    if count is None or count <= 1:
        return None
    number = 'two' if count == 2 else str(count)
    return f'{number} {what} publishers: cannot tell which is current'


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
    rotations about +x are mirrored for a starboard davit (:mod:`rescue_craft_sim.vessel.ship_frame`).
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
    return {str(kv.key): str(kv.value) for kv in status.values}


def status_fields(status: Any, what: str = 'advisory') -> Tuple[str, str, Dict[str, str]]:
    """DiagnosticStatus -> (level name, reason, values) (what a bridge consumer reads):
    :func:`read_status` without the problem. Never raises."""
    level, reason, values, _problem = read_status(status, what)
    return level, reason, values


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
    if not 0 <= seed <= MAX_SEED:   # a seed no node parameter or random stream can take
        raise ConversionError(f'sea_state: seed {seed} must be in [0, {MAX_SEED}]')
    sea = SeaState(spectrum=values['spectrum'], name=values.get('sea_name', message or 'custom'),
                   **numbers)
    return sea, seed


def status_to_sea_state(status: Any) -> Tuple[SeaState, int]:
    return sea_state_from_values(values_dict(status), status.message)


def entry_window(status: Any) -> EntryWindow:
    """A ``launch_window`` status -> :class:`~rescue_craft_sim.craft.timed_entry.EntryWindow`: STALE,
    or a window without ``best_entry_s`` (not a timed-entry search), gives no entry; a
    malformed number raises ConversionError."""
    values = values_dict(status)
    fresh = level_name(status.level) != Level.STALE
    try:
        entry = float(values['best_entry_s']) if fresh and 'best_entry_s' in values else None
        valid_until = float(values.get('valid_until_s', 'nan')) if fresh else math.nan
        stamp = float(values.get('stamp_s', 'nan'))
        first = float(values['first_entry_s']) if entry is not None and 'first_entry_s' in values else None
    except ValueError as error:
        raise ConversionError(f'launch_window: malformed number: {error}') from error
    return EntryWindow(fresh and entry is not None, entry, valid_until, stamp, first)


# ----------------------------------------------------------------------------- bag edge

ODOM, ACCEL, SEA_STATE = topics.FPSO_ODOM, topics.FPSO_ACCEL, topics.SEA_STATE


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


POINTFIELD_FLOAT64 = 8       # sensor_msgs/PointField.FLOAT64
RADAR_POINT_STEP = 16        # bytes: the two float64 fields


def radar_scan_fields(cloud: Any, launch_side: str = 'port') -> Tuple[float, np.ndarray, np.ndarray]:
    """A wave-radar PointCloud2 (float64 fields ``y``, ``z``; ``y`` negative for a starboard
    davit) -> (stamp s, range m, elevation m).

    The layout is checked before the payload is read (exactly the fields ``y`` at 0 and ``z``
    at 8, float64, little-endian, 16-byte points; a data length that is a whole number of
    points, ``width x height`` of them, at most ``wave_prediction.MAX_SCAN_CELLS``), so a
    malformed or huge cloud is one :class:`ConversionError` line and no array. The values are
    judged by the planner's intake (``wave_prediction.scan_fault``)."""
    from rescue_craft_sim.windows.wave_prediction import MAX_SCAN_CELLS
    layout = [(f.name, int(f.offset), int(f.datatype), int(f.count)) for f in cloud.fields]
    wanted = [(name, 8 * i, POINTFIELD_FLOAT64, 1) for i, name in enumerate(RADAR_FIELDS)]
    if layout != wanted:
        raise ConversionError(f'wave radar scan: expected float64 fields {RADAR_FIELDS} at offsets 0 and 8, '
                              f'got fields {[f[0] for f in layout]} (offset, datatype, count '
                              f'{[f[1:] for f in layout]})')
    if int(cloud.point_step) != RADAR_POINT_STEP:
        raise ConversionError(f'wave radar scan: point_step {int(cloud.point_step)}, expected {RADAR_POINT_STEP}')
    if bool(cloud.is_bigendian):
        raise ConversionError('wave radar scan: big-endian data, expected little-endian')
    size = len(cloud.data)
    if size % RADAR_POINT_STEP:
        raise ConversionError(f'wave radar scan: data length {size} bytes is not a multiple of point_step '
                              f'{RADAR_POINT_STEP}')
    points = size // RADAR_POINT_STEP
    if points != int(cloud.width) * int(cloud.height):
        raise ConversionError(f'wave radar scan: {points} points in the data, width x height '
                              f'{int(cloud.width)} x {int(cloud.height)}')
    if points > MAX_SCAN_CELLS:
        raise ConversionError(f'wave radar scan: {points} points: more than {MAX_SCAN_CELLS}')
    data = np.frombuffer(bytes(cloud.data), dtype='<f8').reshape(-1, 2)
    return stamp_to_s(cloud.header.stamp), outboard_sign(launch_side) * data[:, 0], data[:, 1].copy()


def header_stamp_ns(message: Any, default_ns: int) -> int:
    header = getattr(message, 'header', None)
    return default_ns if header is None else stamp_to_ns(header.stamp)
