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
only where messages are built (``nodes/motion_messages.py``) and read
(:mod:`rescue_craft_sim.message_fields`), so a starboard launch in a mirrored sea is the
port launch with mirrored signs, and the port default is unchanged (``s = 1.0`` multiplies
exactly).

Odometry twists are expressed in the child frame (``nav_msgs/Odometry``: "the twist is in
this coordinate frame"); :func:`world_to_body_yz` and :func:`body_to_world_yz` rotate a
(y, z) vector between ``world`` and a body rolled by an angle about +x.
"""
from __future__ import annotations

import math
from typing import Tuple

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
