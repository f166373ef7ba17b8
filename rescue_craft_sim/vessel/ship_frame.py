"""The launch side and the ship frame: the one mirror between the model plane and ROS (pure core).

The model (MODEL.md §1) is planar with ``y`` positive **outboard**, towards the launch side,
and roll η4 positive when the launch side goes up; the dynamics, the hull's side shell, the
nock and the waves (which come from the launch side) are written once in that plane.

ROS frames follow REP-103 whatever the side: ``x`` forward, ``y`` to **port**, ``z`` up, and
rotations about ``+x`` positive when the port side goes up. So for a port davit the model
plane *is* the (y, z) plane of ``world``; for a starboard davit it is its mirror image:

    ROS y = s · model y,   ROS z = model z,   ROS angle about +x = s · model angle,

with ``s = outboard_sign(side)`` (+1 port, −1 starboard), and the same for rates and
accelerations (and for the y components in a rotated body frame). The mirror is applied
only where messages are built (``ros/motion_messages.py``) and read
(:mod:`rescue_craft_sim.live.message_fields`), so a starboard launch in a mirrored sea is the
port launch with mirrored signs, and the port default is unchanged (``s = 1.0`` multiplies
exactly).

Odometry twists are expressed in the child frame (``nav_msgs/Odometry``: "the twist is in
this coordinate frame"); :func:`world_to_body_yz` and :func:`body_to_world_yz` rotate a
(y, z) vector between ``world`` and a body rolled by an angle about +x.

A gyro's true heading (degrees clockwise from north, the nautical convention) becomes a
REP-103/105 orientation in one place, :func:`heading_to_yaw_rad` and
:func:`heading_quaternion`: the ENU frame's yaw is counter-clockwise from east, so
``yaw = π/2 − heading`` (north 0° → +90°, east 90° → 0°, south 180° → −90°, west 270° → 180°).

A sea's true direction ``Θ`` (where it comes *from*, clockwise from north: a radar's, a
forecast's or the crew's) and the true heading ``ψ`` give the model's relative direction
``μ`` (MODEL.md §12.1: from the bow, positive towards the launch side) in one place,
:func:`relative_direction_deg`, and back, :func:`true_direction_deg`: ``μ = s · (ψ − Θ)``
with ``s = outboard_sign(side)`` (a sea from the port beam of a ship heading north comes from
270° true: μ = 90° for a port davit, 270° for a starboard one).
"""
from __future__ import annotations

import math
from typing import Optional, Tuple

Quaternion = Tuple[float, float, float, float]   # (x, y, z, w)

LAUNCH_SIDES = ('port', 'starboard')
"""The davit's side; the model's outboard direction is +y (port) or −y (starboard) of REP-103."""


def outboard_sign(side: str) -> float:
    """+1.0 for a port davit, −1.0 for starboard: ROS y = sign · model y (a ValueError names the side)."""
    if side == 'port':
        return 1.0
    if side == 'starboard':
        return -1.0
    raise ValueError(f'launch_side must be port or starboard, got {side!r}')


def world_to_body_yz(angle_rad: float, y: float, z: float) -> Tuple[float, float]:
    """(y, z) of a world-frame vector in a body rolled by ``angle_rad`` about +x: ``R(a)ᵀ v``."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return c * y + s * z, -s * y + c * z


def body_to_world_yz(angle_rad: float, y: float, z: float) -> Tuple[float, float]:
    """The inverse of :func:`world_to_body_yz`: ``R(a) v``."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return c * y - s * z, s * y + c * z


def roll_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Rotation about +x of quaternion (x, y, z, w) (its roll angle; planar motion assumed)."""
    return math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))


def heading_to_yaw_rad(heading_deg: float) -> float:
    """The ENU yaw (rad, counter-clockwise from east, in (−π, π]) of a true heading in degrees
    clockwise from north (REP-103/105: x east, y north, z up in the world frame)."""
    if not math.isfinite(heading_deg):
        raise ValueError(f'heading {heading_deg} is not a finite number of degrees')
    yaw = math.radians(90.0 - heading_deg)
    yaw = math.atan2(math.sin(yaw), math.cos(yaw))
    return math.pi if yaw == -math.pi else yaw


def attitude_quaternion(roll_rad: float, pitch_rad: float, yaw_rad: float) -> Quaternion:
    """(x, y, z, w) of the REP-103 body (x forward, y port, z up) rotated by ``yaw`` about z,
    then ``pitch`` about y (bow down positive), then ``roll`` about x (port side up positive)."""
    cr, sr = math.cos(roll_rad / 2.0), math.sin(roll_rad / 2.0)
    cp, sp = math.cos(pitch_rad / 2.0), math.sin(pitch_rad / 2.0)
    cy, sy = math.cos(yaw_rad / 2.0), math.sin(yaw_rad / 2.0)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def heading_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """The true heading (deg clockwise from north, in [0, 360)) of an ENU orientation: the
    inverse of :func:`heading_quaternion` (yaw = 90° − heading)."""
    yaw_rad = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    # rounded to 1e-9 deg: north's round trip is 0, not 1.4e-14 or 359.99999999999997
    return wrap_deg(round(90.0 - math.degrees(yaw_rad), 9))


def heading_quaternion(heading_deg: float) -> Quaternion:
    """The ENU orientation (x, y, z, w) of a ship on true heading ``heading_deg`` (level)."""
    return attitude_quaternion(0.0, 0.0, heading_to_yaw_rad(heading_deg))


def wrap_deg(direction_deg: float) -> float:
    """A direction in [0, 360) deg (−90 → 270)."""
    wrapped = math.fmod(float(direction_deg), 360.0)
    wrapped = wrapped + 360.0 if wrapped < 0.0 else wrapped
    return 0.0 if wrapped == 360.0 else wrapped + 0.0   # + 0.0: no −0


def relative_direction_deg(true_deg: float, heading_deg: float, launch_side: str) -> float:
    """The relative direction μ (deg from the bow, positive towards ``launch_side``, in [0, 360))
    of a sea coming from ``true_deg`` (true, clockwise from north) to a ship on ``heading_deg``."""
    return wrap_deg(outboard_sign(launch_side) * (float(heading_deg) - float(true_deg)))


def true_direction_deg(relative_deg: float, heading_deg: float, launch_side: str) -> float:
    """The inverse of :func:`relative_direction_deg`: the true direction (deg, where the sea
    comes from, in [0, 360)) of the relative direction ``relative_deg`` on ``heading_deg``."""
    return wrap_deg(float(heading_deg) - outboard_sign(launch_side) * float(relative_deg))


def scenario_true_directions_deg(direction_deg: float, swell_direction_deg: Optional[float],
                                 wind_direction_deg: Optional[float], heading_deg: float,
                                 launch_side: str) -> Tuple[float, float, float]:
    """The true directions (deg, where each comes from) of a scenario's wind sea, swell and wind,
    given relative to the bow (:data:`None`: not in the scenario, NaN out) on ``heading_deg``:
    what a simulated gyro and wave radar report for it (fpso_motion's ``wave_direction``)."""
    def true_deg(relative_deg: Optional[float]) -> float:
        return math.nan if relative_deg is None else true_direction_deg(relative_deg, heading_deg, launch_side)
    return true_deg(direction_deg), true_deg(swell_direction_deg), true_deg(wind_direction_deg)
