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
from rescue_craft_sim.vessel.ship_frame import body_to_world_yz, heading_from_quaternion, outboard_sign
from rescue_craft_sim.live.direction_input import TrueDirections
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
POLAR_FIELDS = ('x', 'y', 'z')   # a polar scan's cell in world (REP-103), elevation (m)


POINTFIELD_FLOAT64 = 8       # sensor_msgs/PointField.FLOAT64
RADAR_POINT_STEP = 16        # bytes: the two float64 fields
POLAR_POINT_STEP = 24        # bytes: the three float64 fields
POLAR_GRID_TOLERANCE = 1e-6
"""A polar cell may lie this far (relative to its range) from its grid point (float rounding of
``r cos α``, ``r sin α``); farther, the cloud is not a polar grid and is refused."""
POLAR_DECIMALS = 9
"""Ranges (m) and azimuths (deg) read back from a polar cloud are rounded to 1e-9, so a grid sent
as ``r (cos α, sin α)`` reads back as the very numbers the radar scanned (200.0 m, 90.0 deg)."""


def _float64_points(cloud: Any, names: Tuple[str, ...], point_step: int, max_points: int, what: str) -> np.ndarray:
    """The points of a float64 cloud of fields ``names`` as an (n, len(names)) array: the layout
    is checked before the payload is read (exactly those fields at 0, 8, ..., float64,
    little-endian, ``point_step``-byte points; a data length that is a whole number of points,
    ``width x height`` of them, at most ``max_points``), so a malformed or huge cloud is one
    :class:`ConversionError` line and no array."""
    layout = [(f.name, int(f.offset), int(f.datatype), int(f.count)) for f in cloud.fields]
    wanted = [(name, 8 * i, POINTFIELD_FLOAT64, 1) for i, name in enumerate(names)]
    if layout != wanted:
        raise ConversionError(f'{what}: expected float64 fields {names} at offsets '
                              f'{", ".join(str(8 * i) for i in range(len(names)))}, '
                              f'got fields {[f[0] for f in layout]} (offset, datatype, count '
                              f'{[f[1:] for f in layout]})')
    if int(cloud.point_step) != point_step:
        raise ConversionError(f'{what}: point_step {int(cloud.point_step)}, expected {point_step}')
    if bool(cloud.is_bigendian):
        raise ConversionError(f'{what}: big-endian data, expected little-endian')
    size = len(cloud.data)
    if size % point_step:
        raise ConversionError(f'{what}: data length {size} bytes is not a multiple of point_step {point_step}')
    points = size // point_step
    if points != int(cloud.width) * int(cloud.height):
        raise ConversionError(f'{what}: {points} points in the data, width x height '
                              f'{int(cloud.width)} x {int(cloud.height)}')
    if points > max_points:
        raise ConversionError(f'{what}: {points} points: more than {max_points}')
    return np.frombuffer(bytes(cloud.data), dtype='<f8').reshape(-1, len(names))


def radar_scan_fields(cloud: Any, launch_side: str = 'port') -> Tuple[float, np.ndarray, np.ndarray]:
    """A wave-radar PointCloud2 (float64 fields ``y``, ``z``; ``y`` negative for a starboard
    davit) -> (stamp s, range m, elevation m).

    The layout is checked before the payload is read (exactly the fields ``y`` at 0 and ``z``
    at 8, float64, little-endian, 16-byte points; a data length that is a whole number of
    points, ``width x height`` of them, at most ``wave_prediction.MAX_SCAN_CELLS``), so a
    malformed or huge cloud is one :class:`ConversionError` line and no array. The values are
    judged by the planner's intake (``wave_prediction.scan_fault``)."""
    from rescue_craft_sim.windows.wave_prediction import MAX_SCAN_CELLS
    data = _float64_points(cloud, RADAR_FIELDS, RADAR_POINT_STEP, MAX_SCAN_CELLS, 'wave radar scan')
    return stamp_to_s(cloud.header.stamp), outboard_sign(launch_side) * data[:, 0], data[:, 1].copy()


def polar_scan_fields(cloud: Any, launch_side: str = 'port') -> Any:
    """A polar wave-radar PointCloud2 (MODEL.md §12.6; docs/ros_interface.md) -> a
    :class:`~rescue_craft_sim.sea.wave_radar.PolarScan`.

    The cloud is organised: ``height`` azimuths by ``width`` ranges, row-major, float64
    fields ``x``, ``y`` (the cell in ``world``, m, REP-103: x forward, y to port) and ``z``
    (elevation, m, NaN = no return), the cell (r, α) at ``x = r cos α``, ``y = ±r sin α``
    (α from the bow, positive towards the launch side: ``+`` for a port davit). The layout is
    checked before the payload is read (as :func:`radar_scan_fields`, 24-byte points, at most
    ``wave_prediction.MAX_POLAR_SCAN_CELLS``); the cells must then form that grid (every row
    one azimuth, every column one range), else :class:`ConversionError`. Ranges are read from
    the first row, azimuths from the outermost column (unwrapped, so a sector across 180° stays
    increasing); the sector's centre is the middle azimuth. The values (spacing, steps, NaN,
    plausibility, stamps) are judged by the planner's intake."""
    from rescue_craft_sim.sea.wave_radar import PolarScan
    from rescue_craft_sim.windows.wave_prediction import MAX_POLAR_SCAN_CELLS
    what = 'wave radar polar scan'
    data = _float64_points(cloud, POLAR_FIELDS, POLAR_POINT_STEP, MAX_POLAR_SCAN_CELLS, what)
    n_az, n_r = int(cloud.height), int(cloud.width)
    if n_az < 1 or n_r < 1:
        raise ConversionError(f'{what}: empty ({n_az} azimuths x {n_r} ranges)')
    grid = data.reshape(n_az, n_r, 3)
    x, y = grid[:, :, 0], outboard_sign(launch_side) * grid[:, :, 1]
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ConversionError(f'{what}: {int(np.count_nonzero(~(np.isfinite(x) & np.isfinite(y))))} cells '
                              'with a non-finite position')
    ranges = np.round(np.hypot(x[0], y[0]), POLAR_DECIMALS)
    azimuths = np.round(np.unwrap(np.degrees(np.arctan2(y[:, -1], x[:, -1])), period=360.0), POLAR_DECIMALS)
    cos_a, sin_a = np.cos(np.radians(azimuths)), np.sin(np.radians(azimuths))
    off = np.hypot(x - np.multiply.outer(cos_a, ranges), y - np.multiply.outer(sin_a, ranges))
    worst = int(np.argmax(off - POLAR_GRID_TOLERANCE * np.maximum(ranges[None, :], 1.0)))
    i, j = divmod(worst, n_r)
    if off[i, j] > POLAR_GRID_TOLERANCE * max(float(ranges[j]), 1.0):
        raise ConversionError(f'{what}: not a polar grid: cell (row {i}, column {j}) lies {off[i, j]:.3g} m from '
                              f'range {ranges[j]:g} m at azimuth {azimuths[i]:g} deg (rows: azimuths, columns: '
                              'ranges)')
    return PolarScan(stamp_to_s(cloud.header.stamp), ranges, azimuths, grid[:, :, 2].copy(),
                     float(azimuths[n_az // 2]))


def radar_cloud_scan(cloud: Any, launch_side: str = 'port') -> Any:
    """Any wave-radar PointCloud2 -> a ``RadarScan`` (fields ``y``, ``z``: the line) or a
    ``PolarScan`` (fields ``x``, ``y``, ``z``: the polar scan); told apart by their fields,
    each checked by its own decoder (a layout of neither is the line decoder's error)."""
    from rescue_craft_sim.sea.wave_radar import RadarScan
    if [f.name for f in cloud.fields] == list(POLAR_FIELDS):
        return polar_scan_fields(cloud, launch_side)
    return RadarScan(*radar_scan_fields(cloud, launch_side))


def fpso_heading_deg(message: Any) -> float:
    """An ``fpso/heading`` message (QuaternionStamped, an ENU orientation) as the true heading,
    deg clockwise from north (not finite: the core refuses and counts it)."""
    q = message.quaternion
    return heading_from_quaternion(q.x, q.y, q.z, q.w)


def true_directions(message: Any) -> TrueDirections:
    """A ``wave_direction`` message (Vector3Stamped: the wind sea's, the swell's and the wind's
    true directions, deg, NaN when not given) as the core's :class:`TrueDirections` (checked there)."""
    vector = message.vector
    return TrueDirections(float(vector.x), float(vector.y), float(vector.z), stamp_to_s(message.header.stamp))


def header_stamp_ns(message: Any, default_ns: int) -> int:
    header = getattr(message, 'header', None)
    return default_ns if header is None else stamp_to_ns(header.stamp)
