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

Faults, each rejected and counted in ``rejected`` with a one-line ``last_rejection``:

- an orientation quaternion whose norm is not 1 within ``QUATERNION_NORM_TOLERANCE``
  (:func:`unit_quaternion_problem`): a scaled or garbage quaternion is never normalised
  silently nor read as roll;
- a half stamped more than ``future_tolerance_s`` ahead of the receiving clock
  (:func:`rescue_craft_sim.settings.freshness.future_stamp_problem`): dropped before pairing, so
  it cannot make the later samples "out of order";
- a negative stamp (before the clock's epoch: no ROS stamp can carry the output), and a
  CoG sample that is not finite (inputs so large that the kinematics overflow);
- a frozen sensor: the values of one stream (IMU: roll, roll rate, specific force; or
  heave/sway: position, velocity) bit-identical over more than ``frozen_after_s`` of
  advancing stamps. A real MRU's noise never repeats exactly, so this is a stuck driver
  or a dead sensor re-sent: no CoG sample comes out (the advisor goes STALE) until the
  values move again; ``frozen`` says why meanwhile.
"""
from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np

from rescue_craft_sim.settings.freshness import FUTURE_TOLERANCE_S, future_stamp_problem
from rescue_craft_sim.sea.waves import GRAVITY_M_S2
from rescue_craft_sim.vessel.ship_frame import roll_from_quaternion

QUATERNION_NORM_TOLERANCE = 1e-3   # |‖q‖ − 1| allowed (float32 drivers are within ~1e-7)
FROZEN_AFTER_S = 1.0               # bit-identical values for longer (of stamps): a frozen sensor
REJECTION_CAUSES = ('non_finite', 'out_of_order', 'unpaired', 'gaps', 'no_estimate', 'non_unit_quaternion',
                    'future_stamp', 'frozen', 'negative_stamp')
STREAMS = ('IMU', 'heave/sway')


def unit_quaternion_problem(x: float, y: float, z: float, w: float,
                            tolerance: float = QUATERNION_NORM_TOLERANCE) -> Optional[str]:
    """Why (x, y, z, w) is not a unit quaternion within ``tolerance``, else None."""
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(norm):
        return 'orientation quaternion is not finite'
    if abs(norm - 1.0) > tolerance:
        return f'orientation quaternion norm {norm:.6g} is not 1 (tolerance {tolerance:g})'
    return None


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
    """Pairs MRU IMU and heave/sway samples and returns the FPSO CoG motion (one sample late).
    ``future_tolerance_s``, ``frozen_after_s``: the fault rules of the module doc (s)."""

    lever_arm_m: Tuple[float, float] = (0.0, 0.0)
    max_gap_s: float = 1.0
    max_pending: int = 100
    future_tolerance_s: float = FUTURE_TOLERANCE_S
    frozen_after_s: float = FROZEN_AFTER_S
    rejected: Dict[str, int] = field(default_factory=lambda: {cause: 0 for cause in REJECTION_CAUSES})
    last_rejection: Optional[str] = None       # why the newest rejected half or sample was rejected
    last_cause: Optional[str] = None           # its cause (a key of ``rejected``)
    frozen: Optional[str] = None               # why the sensor counts as frozen now, else None
    _imu: 'OrderedDict[int, tuple[Any, ...]]' = field(default_factory=OrderedDict)
    _position: 'OrderedDict[int, tuple[Any, ...]]' = field(default_factory=OrderedDict)
    _previous: Optional[_Paired] = None
    _current: Optional[_Paired] = None
    _last_t_ns: Optional[int] = None           # stamp of the last sample taken (frozen ones too)
    _runs: Dict[str, Tuple[tuple[Any, ...], int]] = field(default_factory=dict)   # stream -> (values, since ns)

    def __post_init__(self) -> None:
        b = tuple(float(v) for v in self.lever_arm_m)
        if len(b) != 2 or not all(math.isfinite(v) for v in b):
            raise ValueError(f'lever_arm_m = {self.lever_arm_m} must be two finite numbers (b_y, b_z) m')
        self.lever_arm_m = b
        if not (self.max_gap_s > 0 and math.isfinite(self.max_gap_s)):
            raise ValueError(f'max_gap_s = {self.max_gap_s} must be a finite number > 0')
        if not (self.future_tolerance_s >= 0 and math.isfinite(self.future_tolerance_s)):
            raise ValueError(f'future_tolerance_s = {self.future_tolerance_s} must be a finite number >= 0')
        if not (self.frozen_after_s > 0 and math.isfinite(self.frozen_after_s)):
            raise ValueError(f'frozen_after_s = {self.frozen_after_s} must be a finite number > 0')

    # inputs --------------------------------------------------------------------------
    def push_imu_orientation(self, t_ns: int, quaternion_xyzw: Sequence[float], roll_rate_rad_s: float,
                             force_body_yz: Sequence[float], now_ns: Optional[int] = None) -> Optional[FpsoSample]:
        """An IMU sample with its orientation as a quaternion (x, y, z, w): rejected unless
        it is a unit quaternion, else :meth:`push_imu` with its roll."""
        x, y, z, w = (float(v) for v in quaternion_xyzw)
        if not all(math.isfinite(v) for v in (x, y, z, w)):
            self._reject('non_finite', 'non-finite orientation quaternion')
            return None
        problem = unit_quaternion_problem(x, y, z, w)
        if problem is not None:
            self._reject('non_unit_quaternion', problem)
            return None
        return self.push_imu(t_ns, roll_from_quaternion(x, y, z, w), roll_rate_rad_s, force_body_yz, now_ns)

    def push_imu(self, t_ns: int, roll_rad: float, roll_rate_rad_s: float,
                 force_body_yz: Sequence[float], now_ns: Optional[int] = None) -> Optional[FpsoSample]:
        """An IMU sample (roll rad, roll rate rad/s, specific force y, z m/s²) stamped ``t_ns``;
        ``now_ns`` the receiving clock (None: none yet, no future check)."""
        return self._push(self._imu, self._position, int(t_ns),
                          (float(roll_rad), float(roll_rate_rad_s), tuple(map(float, force_body_yz))), now_ns)

    def push_heave_sway(self, t_ns: int, position_yz: Sequence[float],
                        velocity_yz: Sequence[float], now_ns: Optional[int] = None) -> Optional[FpsoSample]:
        """A heave/sway sample of the MRU point (m, m/s) stamped ``t_ns``; ``now_ns`` as
        :meth:`push_imu`."""
        return self._push(self._position, self._imu, int(t_ns),
                          (tuple(map(float, position_yz)), tuple(map(float, velocity_yz))), now_ns)

    def _reject(self, cause: str, why: str) -> None:
        """Count a rejection (the callers return None: no sample)."""
        self.rejected[cause] += 1
        self.last_rejection, self.last_cause = why, cause

    def _push(self, mine: OrderedDict[int, tuple[Any, ...]], other: OrderedDict[int, tuple[Any, ...]],
              t_ns: int, data: tuple[Any, ...],
              now_ns: Optional[int]) -> Optional[FpsoSample]:
        if t_ns < 0:   # before the clock's epoch: no output message can carry it
            self._reject('negative_stamp', f'stamp {t_ns * 1e-9:.9f} s is negative')
            return None
        future = future_stamp_problem(t_ns * 1e-9, None if now_ns is None else now_ns * 1e-9,
                                      self.future_tolerance_s)
        if future is not None:
            self._reject('future_stamp', future)
            return None
        if t_ns in other:
            theirs = other.pop(t_ns)
            imu, position = (data, theirs) if mine is self._imu else (theirs, data)
            return self._pair(t_ns, imu, position)
        mine[t_ns] = data
        while len(mine) > self.max_pending:
            mine.popitem(last=False)
            self.rejected['unpaired'] += 1
        return None

    def _pair(self, t_ns: int, imu: tuple[Any, ...], position: tuple[Any, ...]) -> Optional[FpsoSample]:
        roll, rate, force = imu
        pos, vel = position
        numbers = (roll, rate, *force, *pos, *vel)
        if not all(math.isfinite(v) for v in numbers):
            self._reject('non_finite', 'non-finite value')
            return None
        sample = _Paired(t_ns, roll, rate, force, pos, vel)
        if self._last_t_ns is not None and t_ns <= self._last_t_ns:
            self._reject('out_of_order', 'stamp not after the last sample')
            return None
        if self._last_t_ns is not None and (t_ns - self._last_t_ns) * 1e-9 > self.max_gap_s:
            self.rejected['gaps'] += 1
            self._previous, self._current = None, None
            self._runs.clear()
        self._last_t_ns = t_ns
        frozen = self._frozen_reason(t_ns, {'IMU': (roll, rate, *force), 'heave/sway': (*pos, *vel)})
        if frozen is not None:
            self.frozen = frozen
            self._previous, self._current = None, None   # the difference starts again on moving values
            self._reject('frozen', frozen)
            return None
        self.frozen = None
        current = self._current
        out = None
        if current is not None and self._previous is not None:
            span_s = (t_ns - self._previous.t_ns) * 1e-9
            out = self.cog_sample(current, (sample.rate - self._previous.rate) / span_s)
        self._previous, self._current = current, sample
        if out is not None and not all(np.all(np.isfinite(v)) for v in (out.displacement, out.velocity,
                                                                          out.acceleration)):
            self._reject('non_finite', 'CoG motion not finite (MRU values too large)')
            return None
        return out

    def _frozen_reason(self, t_ns: int, values: Dict[str, tuple[Any, ...]]) -> Optional[str]:
        """Each stream's run of bit-identical values: why the sensor is frozen, or None."""
        reason = None
        for stream, numbers in values.items():
            run = self._runs.get(stream)
            if run is None or run[0] != numbers:
                self._runs[stream] = (numbers, t_ns)
                continue
            held_s = (t_ns - run[1]) * 1e-9
            if held_s > self.frozen_after_s and reason is None:
                reason = (f'{stream} values bit-identical for {held_s:.2f} s of stamps (limit '
                          f'{self.frozen_after_s:g} s): frozen sensor')
        return reason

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
        a_g = a_p - roll_acc * drb + (p.rate * p.rate) * rb   # a product overflows to inf, ** raises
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
