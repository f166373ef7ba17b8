"""FPSO motion source with smooth switching between sea states (pure: no rclpy).

The ``fpso_motion`` node asks this object for the CoG and nock motion at sample times.
When the sea state (or seed, or RAO table) changes at ``t_change``, the old and the new
responses are cross-faded over ``transition_s`` with the quintic taper of
:func:`rescue_craft_sim.vessel.fpso_motion.smooth_ramp`, differentiated exactly, so the nock
motion stays continuous in displacement, velocity and acceleration (a step would be an
artificial shock to the craft that no sea produces).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from typing import Optional, Union

import numpy as np

from rescue_craft_sim.vessel.fpso_motion import (FpsoGeometry, FpsoResponse, PointKinematics, RigidMotion,
                           body_point_kinematics, fpso_rao_for, smooth_ramp)
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.sea.waves import WaveSettings, realise_waves


@dataclass(frozen=True)
class MotionSample:
    """CoG motion and nock kinematics at the sample times."""

    cog: RigidMotion
    nock: PointKinematics


def make_response(sea: SeaState, seed: int, rao_path: Path, settings: WaveSettings,
                  geometry: Optional[FpsoGeometry] = None) -> FpsoResponse:
    """The FPSO response for one realisation (errors name the bad input): the table at
    ``rao_path`` when it covers the sea, else the geometry's six-DoF table (fpso_rao_for);
    with a six-DoF table the motion is the davit station's (MODEL.md §12.3)."""
    geometry = replace(geometry or FpsoGeometry(), rao_file=str(rao_path))
    waves = realise_waves(sea, seed, settings)
    return FpsoResponse(waves, fpso_rao_for(geometry, waves), geometry)


class _Blend:
    """``old`` faded into ``new`` from ``change_s`` over ``transition_s`` (exact derivatives)."""

    def __init__(self, old: Union[FpsoResponse, _Blend], new: FpsoResponse, change_s: float,
                 transition_s: float) -> None:
        self.old, self.new = old, new
        self.end_s = change_s + transition_s
        self.change_s, self.transition_s = change_s, transition_s

    def motion(self, t_s: np.ndarray) -> RigidMotion:
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        new = self.new.motion(t)
        if t.size and t.min() >= self.end_s:
            return new
        old = self.old.motion(t)
        r, dr, ddr = smooth_ramp(t - self.change_s, self.transition_s)
        dx = new.displacement - old.displacement
        dv = new.velocity - old.velocity
        return RigidMotion(
            t, old.displacement + r * dx, old.velocity + r * dv + dr * dx,
            old.acceleration + r * (new.acceleration - old.acceleration) + 2.0 * dr * dv + ddr * dx)


class MotionSource:
    """The FPSO motion that is running, with cross-faded changes (a change during a fade
    fades from the blend as it stands, so the motion stays smooth)."""

    def __init__(self, response: FpsoResponse, geometry: FpsoGeometry) -> None:
        self.geometry = geometry
        self._active: Union[FpsoResponse, _Blend] = response

    def switch(self, response: FpsoResponse, t_change_s: float, transition_s: float) -> None:
        """From ``t_change_s`` fade to ``response`` over ``transition_s`` (0 = at once)."""
        if transition_s > 0:
            self._active = _Blend(self._active, response, float(t_change_s), float(transition_s))
        else:
            self._active = response

    def cog_motion(self, t_s: np.ndarray) -> RigidMotion:
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        # Once every requested time is past a fade, forget the old sea.
        while isinstance(self._active, _Blend) and t.size and t.min() >= self._active.end_s:
            self._active = self._active.new
        return self._active.motion(t)

    def sample(self, t_s: np.ndarray) -> MotionSample:
        cog = self.cog_motion(t_s)
        nock = body_point_kinematics(cog, self.geometry.nock_body_m, self.geometry.cog_z_m)
        return MotionSample(cog, nock)
