"""FPSO rigid-body motion from waves and RAOs, and kinematics of points fixed to the hull.

Motions at the CoG (MODEL.md §1, §3): sway ``η2`` (m, +y outboard), heave ``η3`` (m, +z up),
roll ``η4`` (rad, positive when the launch side goes up). A body point ``b = (b_y, b_z)``
(from the CoG) sits at ``r = (η2, z_G + η3) + R(η4) b``; its velocity and acceleration are
exact derivatives (no small-angle shortcut).

With a six-DoF directional table (MODEL.md §12.3) the planar model is driven by the hull's
section at the davit station ``x_d``: sway ``η2 + x_d η6``, heave ``η3 − x_d η5`` and the roll
(pitch and yaw linearised, roll exact in the kernel), and the nock's fore-aft motion
``η1 + b_z η5 − b_y η6`` is reported beside it (out of the plane, not judged).
First-order wave loads only: mooring, drift and wind on the FPSO are neglected.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Tuple, Union, cast

import numpy as np

from rescue_craft_sim.settings.config_io import ParameterError, choice, config_dir, from_mapping, load_yaml, num, text
from rescue_craft_sim.vessel.rao import (DirectionalRaoTable, RaoTable, is_directional_table,
                                        load_directional_rao_table, load_rao_table)
from rescue_craft_sim.vessel.ship_frame import LAUNCH_SIDES, outboard_sign
from rescue_craft_sim.sea.waves import WaveField, harmonic_sum


@dataclass(frozen=True)
class FpsoGeometry:
    """Hull and davit geometry (config/fpso.yaml). Heights are above the still waterline."""

    beam_m: float = num(58.0, 'm', 'assumption: generic VLCC-size FPSO', lo=1.0)
    draft_m: float = num(20.0, 'm', 'assumption: generic VLCC-size FPSO', lo=0.1)
    cog_z_m: float = num(-5.0, 'm', 'assumption: CoG 5 m below the waterline')
    rao_file: str = text('rao/generic_fpso_beam_seas.rao', 'docs/rao.md')
    # the six-DoF table a sea from other than the beam needs when rao_file is a beam table
    directional_rao_file: str = text('rao/generic_fpso_6dof.rao', 'docs/rao.md §7 (MODEL.md §12.3)')
    davit_station_m: float = num(-100.0, 'm', 'MODEL.md §12.1: the davit along the hull from the CoG, forward '
                                 'positive (ASSUMPTION: aft, beside the accommodation)', lo=-400.0, hi=400.0)
    davit_outreach_m: float = num(2.0, 'm', 'davit datasheet outreach', lo=0.0)
    davit_nock_height_m: float = num(26.0, 'm', 'MODEL.md §3 (max lowering height 31 m)', lo=0.0)
    boom_hinge_height_m: float = num(12.0, 'm', 'MODEL.md §7', lo=0.0)
    # The model plane is always the launch side's (y outboard); the side only decides how it
    # maps onto REP-103's y-to-port at the message boundary (rescue_craft_sim.vessel.ship_frame).
    launch_side: str = choice('port', LAUNCH_SIDES, 'the davit\'s side: port or starboard (REP-103 frames)')

    @property
    def outboard_sign(self) -> float:
        """+1 port, -1 starboard: REP-103 y (to port) = sign x model y (outboard)."""
        return outboard_sign(self.launch_side)

    @property
    def nock_body_m(self) -> tuple[float, float]:
        """Conventional davit nock in body coordinates (from the CoG)."""
        return (0.5 * self.beam_m + self.davit_outreach_m, self.davit_nock_height_m - self.cog_z_m)

    @property
    def hinge_body_m(self) -> tuple[float, float]:
        """Concept boom hinge on the side shell, body coordinates."""
        return (0.5 * self.beam_m, self.boom_hinge_height_m - self.cog_z_m)

    def rao_path(self, base: Optional[Path] = None) -> Path:
        path = Path(self.rao_file)
        return path if path.is_absolute() else (base or config_dir()) / path

    def directional_rao_path(self, base: Optional[Path] = None) -> Path:
        path = Path(self.directional_rao_file)
        return path if path.is_absolute() else (base or config_dir()) / path


AnyRao = Union[RaoTable, DirectionalRaoTable]


def fpso_rao_for(geometry: FpsoGeometry, waves: Optional[WaveField] = None, base: Optional[Path] = None) -> AnyRao:
    """The RAO table that drives the FPSO on ``waves``: ``rao_file`` as it is (a v4 beam table is
    read as v4 reads it) when it covers the sea, else ``directional_rao_file``. A beam table covers a
    sea whose every component comes from exactly 90° (the v4 case, bit for bit); any other sea needs
    the six-DoF table (MODEL.md §12.3)."""
    path = geometry.rao_path(base)
    if is_directional_table(path):
        return _directional_table(path)
    if waves is None or waves.is_beam:
        return load_rao_table(path)
    return _directional_table(geometry.directional_rao_path(base))


@functools.lru_cache(maxsize=4)
def _directional_table_version(path: str, mtime_ns: int) -> DirectionalRaoTable:
    return load_directional_rao_table(path)


def _directional_table(path: Path) -> DirectionalRaoTable:
    """The six-DoF table at ``path``, read once per file version (as vessel.near_field reads its
    table): every ensemble in a sea from other than the beam asks for it, and parsing the text
    file takes longer than several launches' set-up."""
    try:
        mtime = path.stat().st_mtime_ns
    except OSError:
        return load_directional_rao_table(path)   # its own error names the file
    return _directional_table_version(str(path), mtime)


def load_fpso_geometry(path: Optional[Path | str] = None) -> FpsoGeometry:
    path = Path(path) if path is not None else config_dir() / 'fpso.yaml'
    return from_mapping(FpsoGeometry, load_yaml(path), str(path))


@dataclass(frozen=True)
class RigidMotion:
    """FPSO CoG motion samples: ``displacement`` etc. are (3, n): sway m, heave m, roll rad."""

    time_s: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray

    def __len__(self) -> int:
        return int(self.time_s.size)


@dataclass(frozen=True)
class PointKinematics:
    """Inertial position, velocity and acceleration of a point: each (2, n) as (y, z)."""

    position_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray


def body_point_kinematics(motion: RigidMotion, body_point_m: tuple[float, float], cog_z_m: float) -> PointKinematics:
    """Exact kinematics of the body point ``(b_y, b_z)`` (from the CoG) for ``motion``."""
    b_y, b_z = body_point_m
    roll, roll_rate, roll_acc = motion.displacement[2], motion.velocity[2], motion.acceleration[2]
    c, s = np.cos(roll), np.sin(roll)
    rb = np.stack([c * b_y - s * b_z, s * b_y + c * b_z])        # R(η4) b
    drb = np.stack([-s * b_y - c * b_z, c * b_y - s * b_z])      # R'(η4) b
    origin = np.stack([motion.displacement[0], cog_z_m + motion.displacement[1]])
    position = origin + rb
    velocity = motion.velocity[:2] + roll_rate * drb
    acceleration = motion.acceleration[:2] + roll_acc * drb - roll_rate**2 * rb
    return PointKinematics(position, velocity, acceleration)


class FpsoResponse:
    """Linear FPSO response to one wave realisation: ``η_j = Re Σ H_j(ω_i, θ_i) a_i e^{i(ω_i t + ε_i)}``.

    ``motion`` gives the planar model's (sway, heave, roll): at the CoG for a v4 beam table
    (:class:`RaoTable`), at the davit station ``geometry.davit_station_m`` for a six-DoF
    :class:`DirectionalRaoTable` (module docstring). ``fore_aft_acceleration`` is the nock's
    acceleration along x (zero with a beam table: no surge, pitch or yaw in a beam sea)."""

    def __init__(self, waves: WaveField, rao: AnyRao, geometry: Optional[FpsoGeometry] = None) -> None:
        self.waves = waves
        self.rao = rao
        c = waves.complex_amplitude
        self._fore_aft = None
        if isinstance(rao, RaoTable):
            if not waves.is_beam:
                raise ParameterError(f'{rao.source or "the FPSO RAO table"} is a beam-sea table (90 deg only) and '
                                     'this sea has components from other directions: use a six-DoF table '
                                     '(fpso.rao_file=rao/generic_fpso_6dof.rao, MODEL.md §12.3)')
            self._coef = rao.transfer(waves.omega_rad_s) * c  # (3, N)
            return
        geometry = geometry or FpsoGeometry()
        directions = waves.direction_deg if waves.direction_deg is not None else np.full(c.size, 90.0)
        six = rao.transfer(waves.omega_rad_s, directions) * c        # (6, N): surge .. yaw
        x_d = geometry.davit_station_m
        b_y, b_z = geometry.nock_body_m
        self._coef = np.stack([six[1] + x_d * six[5], six[2] - x_d * six[4], six[3]])
        self._fore_aft = six[0] + b_z * six[4] - b_y * six[5]

    @property
    def planar_coefficients(self) -> np.ndarray:
        """(3, N) complex: each component's sway, heave and roll (the planar model's inputs) per
        unit of the wave at the CoG times its complex amplitude."""
        return cast(np.ndarray, self._coef)

    def motion(self, t_s: np.ndarray) -> RigidMotion:
        """Sway, heave, roll and their exact first and second time derivatives at ``t_s``."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        iw = 1j * self.waves.omega_rad_s
        columns = np.concatenate([self._coef, iw * self._coef, iw**2 * self._coef]).T  # (N, 9)
        sums = harmonic_sum(t, self.waves.omega_rad_s, columns)
        return RigidMotion(t, sums[:, 0:3].T.copy(), sums[:, 3:6].T.copy(), sums[:, 6:9].T.copy())

    def fore_aft(self, t_s: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The nock's fore-aft displacement (m), velocity (m/s) and acceleration (m/s²) at ``t_s``."""
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        if self._fore_aft is None:
            zero = np.zeros(t.size)
            return zero, zero.copy(), zero.copy()
        iw = 1j * self.waves.omega_rad_s
        columns = np.stack([self._fore_aft, iw * self._fore_aft, iw**2 * self._fore_aft], axis=1)
        sums = harmonic_sum(t, self.waves.omega_rad_s, columns)
        return sums[:, 0], sums[:, 1], sums[:, 2]

    def elevation_at_cog(self, t_s: np.ndarray) -> np.ndarray:
        return self.waves.elevation(0.0, t_s)


def fpso_response(waves: WaveField, rao: Optional[AnyRao] = None,
                  geometry: Optional[FpsoGeometry] = None) -> FpsoResponse:
    """The response for ``waves`` using ``rao`` or the table ``geometry`` names for this sea
    (:func:`fpso_rao_for`)."""
    geometry = geometry or load_fpso_geometry()
    if rao is None:
        rao = fpso_rao_for(geometry, waves)
    return FpsoResponse(waves, rao, geometry)


def smooth_ramp(t_s: np.ndarray, duration_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Taper ``r = 10x³ - 15x⁴ + 6x⁵`` (x = t/duration clipped to [0, 1]) with dr/dt, d²r/dt².

    Its first two derivatives vanish at both ends, so ramping a displacement history
    ``r·η`` (velocity ``r'η + rη'``, acceleration ``r''η + 2r'η' + rη''``) starts without shock.
    """
    t = np.asarray(t_s, dtype=float)
    if duration_s <= 0:
        one = np.ones_like(t)
        return one, 0.0 * t, 0.0 * t
    x = np.clip(t / duration_s, 0.0, 1.0)
    inside = (t > 0) & (t < duration_s)
    r = x**3 * (10.0 - 15.0 * x + 6.0 * x**2)
    dr = np.where(inside, 30.0 * x**2 * (1.0 - x) ** 2 / duration_s, 0.0)
    ddr = np.where(inside, 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / duration_s**2, 0.0)
    return r, dr, ddr


def ramp_motion(motion: RigidMotion, duration_s: float, start_s: float = 0.0) -> RigidMotion:
    """``motion`` tapered in from rest over ``duration_s`` from ``start_s`` (exact derivatives)."""
    r, dr, ddr = smooth_ramp(motion.time_s - start_s, duration_s)
    x, v, a = motion.displacement, motion.velocity, motion.acceleration
    return RigidMotion(motion.time_s, r * x, dr * x + r * v, ddr * x + 2.0 * dr * v + r * a)
