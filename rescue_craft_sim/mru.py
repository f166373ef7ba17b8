"""FPSO CoG motion from a motion reference unit (MRU): the pure core of ``mru_adapter``.

An FPSO's MRU gives, at its own location P (body coordinates ``b = (b_y, b_z)`` from the
CoG, the *lever arm*):

- an IMU sample: roll η4 (orientation about +x), roll rate η̇4, and the specific force
  ``f = R(η4)ᵀ (a_P − g)`` in the MRU's (body) frame, as ``sensor_msgs/Imu`` carries them
  (gravity included: at rest it reads +9.81 m/s² on z);
- heave and sway of P: its displacement from its rest position ``(s_P, h_P)`` and their rates,
  e.g. as ``nav_msgs/Odometry`` (position y, z; twist linear y, z).

With ``R = R(η4)`` (MODEL.md §1) the CoG motion follows by exact rigid-body kinematics:

    η2 = s_P + b_y − (R b)_y,          η3 = h_P + b_z − (R b)_z
    v_G = v_P − η̇4 R′b,               a_P = R f + g,      g = (0, −9.81)
    a_G = a_P − η̈4 R′b + η̇4² R b,     R′ = dR/dη4

The roll acceleration η̈4, which no IMU message carries, is the central difference of the
roll rate over the neighbouring samples, so each CoG sample is given one MRU sample late
(20 ms at 50 Hz), second-order accurate. A gap longer than ``max_gap_s``, a stamp that does
not increase, or a non-finite value restarts the difference (counted in ``rejected``).
IMU and heave/sway samples are paired by exact stamp, as the MRU stamps both from one
measurement; unpaired ones are dropped after ``max_pending`` newer samples.
"""
from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Dict, Optional, Sequence, Tuple

import numpy as np

GRAVITY_M_S2 = 9.81


@dataclass(frozen=True)
class FpsoSample:
    """One CoG sample: stamp (ns) and (sway m, heave m, roll rad) with rates and accelerations."""

    t_ns: int
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


@dataclass
class _Paired:
    t_ns: int
    roll: float
    rate: float
    force_yz: Tuple[float, float]
    position_yz: Tuple[float, float]
    velocity_yz: Tuple[float, float]


@dataclass
class MruToFpso:
    """Pairs MRU IMU and heave/sway samples and returns the FPSO CoG motion (one sample late)."""

    lever_arm_m: Tuple[float, float] = (0.0, 0.0)
    max_gap_s: float = 1.0
    max_pending: int = 100
    rejected: Dict[str, int] = field(default_factory=lambda: {'non_finite': 0, 'out_of_order': 0,
                                                             'unpaired': 0, 'gaps': 0, 'no_estimate': 0})
    _imu: 'OrderedDict[int, tuple]' = field(default_factory=OrderedDict)
    _position: 'OrderedDict[int, tuple]' = field(default_factory=OrderedDict)
    _previous: Optional[_Paired] = None
    _current: Optional[_Paired] = None

    def __post_init__(self) -> None:
        b = tuple(float(v) for v in self.lever_arm_m)
        if len(b) != 2 or not all(math.isfinite(v) for v in b):
            raise ValueError(f'lever_arm_m = {self.lever_arm_m} must be two finite numbers (b_y, b_z) m')
        self.lever_arm_m = b
        if not (self.max_gap_s > 0 and math.isfinite(self.max_gap_s)):
            raise ValueError(f'max_gap_s = {self.max_gap_s} must be a finite number > 0')

    # inputs --------------------------------------------------------------------------
    def push_imu(self, t_ns: int, roll_rad: float, roll_rate_rad_s: float,
                 force_body_yz: Sequence[float]) -> Optional[FpsoSample]:
        return self._push(self._imu, self._position, int(t_ns),
                          (float(roll_rad), float(roll_rate_rad_s), tuple(map(float, force_body_yz))))

    def push_heave_sway(self, t_ns: int, position_yz: Sequence[float],
                        velocity_yz: Sequence[float]) -> Optional[FpsoSample]:
        return self._push(self._position, self._imu, int(t_ns),
                          (tuple(map(float, position_yz)), tuple(map(float, velocity_yz))))

    def _push(self, mine: OrderedDict, other: OrderedDict, t_ns: int, data: tuple) -> Optional[FpsoSample]:
        if t_ns in other:
            theirs = other.pop(t_ns)
            imu, position = (data, theirs) if mine is self._imu else (theirs, data)
            return self._pair(t_ns, imu, position)
        mine[t_ns] = data
        while len(mine) > self.max_pending:
            mine.popitem(last=False)
            self.rejected['unpaired'] += 1
        return None

    def _pair(self, t_ns: int, imu: tuple, position: tuple) -> Optional[FpsoSample]:
        roll, rate, force = imu
        pos, vel = position
        numbers = (roll, rate, *force, *pos, *vel)
        if not all(math.isfinite(v) for v in numbers):
            self.rejected['non_finite'] += 1
            return None
        sample = _Paired(t_ns, roll, rate, force, pos, vel)
        current = self._current
        if current is not None and t_ns <= current.t_ns:
            self.rejected['out_of_order'] += 1
            return None
        if current is not None and (t_ns - current.t_ns) * 1e-9 > self.max_gap_s:
            self.rejected['gaps'] += 1
            self._previous, current = None, None
        out = None
        if current is not None and self._previous is not None:
            span_s = (t_ns - self._previous.t_ns) * 1e-9
            out = self.cog_sample(current, (sample.rate - self._previous.rate) / span_s)
        self._previous, self._current = current, sample
        return out

    # kinematics ----------------------------------------------------------------------
    def cog_sample(self, p: _Paired, roll_acc: float) -> FpsoSample:
        b_y, b_z = self.lever_arm_m
        c, s = math.cos(p.roll), math.sin(p.roll)
        rb = np.array([c * b_y - s * b_z, s * b_y + c * b_z])       # R b
        drb = np.array([-s * b_y - c * b_z, c * b_y - s * b_z])     # R' b
        f_y, f_z = p.force_yz
        a_p = np.array([c * f_y - s * f_z, s * f_y + c * f_z - GRAVITY_M_S2])  # R f + g
        sway = p.position_yz[0] + b_y - rb[0]
        heave = p.position_yz[1] + b_z - rb[1]
        v_g = np.array(p.velocity_yz) - p.rate * drb
        a_g = a_p - roll_acc * drb + p.rate ** 2 * rb
        return FpsoSample(p.t_ns, np.array([sway, heave, p.roll]), np.array([v_g[0], v_g[1], p.rate]),
                          np.array([a_g[0], a_g[1], roll_acc]))


def mru_readings(displacement: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray,
                 lever_arm_m: Tuple[float, float]) -> Dict[str, np.ndarray]:
    """What an MRU at ``lever_arm_m`` reads for CoG motion arrays (3, n): the inverse of
    :class:`MruToFpso` (exact), used to make synthetic MRU streams for tests and demos."""
    b_y, b_z = lever_arm_m
    roll, rate, acc = displacement[2], velocity[2], acceleration[2]
    c, s = np.cos(roll), np.sin(roll)
    rb = np.stack([c * b_y - s * b_z, s * b_y + c * b_z])
    drb = np.stack([-s * b_y - c * b_z, c * b_y - s * b_z])
    position = displacement[:2] + rb - np.array([[b_y], [b_z]])
    vel = velocity[:2] + rate * drb
    a_p = acceleration[:2] + acc * drb - rate ** 2 * rb
    f_world = a_p + np.array([[0.0], [GRAVITY_M_S2]])
    force = np.stack([c * f_world[0] + s * f_world[1], -s * f_world[0] + c * f_world[1]])  # R^T f
    return {'roll': roll, 'roll_rate': rate, 'force_body_yz': force, 'position_yz': position,
            'velocity_yz': vel}
