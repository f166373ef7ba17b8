"""Timed water entry (MODEL.md §11, an option; off by default).

Lower the craft to a **hold height** above the water, hold, and pay out again so that the
keel reaches the still waterline at a chosen model time ``entry_time_s`` (the start of
the best predicted window for the splash zone, :func:`rescue_craft_sim.windows.launch_window.search_window`
with ``timed_entry``).

- **Hold height**: ``sequence.hold_height_m``, or (0, the default) ``hold_sigma_factor``
  (3) times σ, the standard deviation of the keel's vertical motion relative to the wave
  surface below it for the sea running, from the spectrum and the RAOs (not a fixed
  number): the craft hangs from a point of the hull (the conventional nock, the concept's
  boom tip at β_max), whose vertical motion is ``H_heave + b_y H_roll`` (roll linearised),
  against the wave at that point's ``y`` (``e^{i k y}``, phases at the CoG):
  ``σ² = ∫ S(ω) |H_heave + b_y H_roll − e^{i k b_y}|² dω``. The pendulum's and the wire's
  own motion are left out (small against the nock's in the seas where a hold matters).
  Sea state 5, conventional: σ = 1.17 m, hold 3.50 m (MODEL.md §11: "~1.2 m").
- **Hold pay-out**: the pay-out at which the keel hangs ``hold height`` above the still
  waterline with the FPSO at rest (an operator's mark on the winch counter; the fall wire's
  static stretch included). The kernel brakes the winch at ``winch.stop_decel_m_s2`` so
  that it stops there.
- **Resume**: ``entry_time_s`` minus the nominal descent from the hold to the waterline
  (the winch's ramp at ``winch.accel_m_s2`` to ``payout_speed_m_s``); a resume time before
  the hold is reached means no hold at all. ``entry_time_s`` 0: hold ``hold_s``.

With ``sequence.timed_entry`` false nothing here runs and the kernel's hold controls stay
NaN, so every result is bit-identical to the kernel without the option.

Live (``launch_dynamics``, :class:`rescue_craft_sim.live.stages.DynamicsStage`): the entry comes
from the newest launch window that is not STALE (:class:`EntryWindow`); without one the
craft holds, up to ``sequence.max_hold_s``, then enters anyway and says so
(docs/launch_windows.md §6).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Optional, Tuple, cast

import numpy as np

from rescue_craft_sim.craft.dynamics.statics import parameter_vector, static_hang_tension_n, static_wire_elongation_m
from rescue_craft_sim.vessel.fpso_motion import AnyRao
from rescue_craft_sim.vessel.rao import RaoTable
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.sea.spectra import spectrum_of
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveSettings, _band

if TYPE_CHECKING:   # annotations only: no import at run time
    from rescue_craft_sim.craft.parameters import LaunchConfig

SIGMA_GRID_POINTS = 4000   # the σ integral: trapezoid over the wave band, far finer than any RAO feature


def suspension_body_point_m(config: LaunchConfig) -> Tuple[float, float]:
    """Body coordinates (from the FPSO CoG) of the point the fall wire hangs from during the
    lowering: the conventional nock, or the concept's boom tip at β_max."""
    fp = config.fpso
    if config.design == 'concept':
        beta = math.radians(config.concept.boom_max_deg)
        hinge_y, hinge_z = fp.hinge_body_m
        return (hinge_y + config.concept.boom_length_m * math.sin(beta),
                hinge_z + config.concept.boom_length_m * math.cos(beta))
    return fp.nock_body_m


def keel_relative_transfer(config: LaunchConfig, omega_rad_s: np.ndarray, rao: Optional[AnyRao] = None,
                           wave_settings: Optional[WaveSettings] = None) -> np.ndarray:
    """The complex transfer from the wave at the CoG to the vertical motion of the point the
    craft hangs from relative to the wave below it, ``H_heave + b_y H_roll − e^{i k b_y}``
    (module doc), at ``omega_rad_s``."""
    rao = rao if rao is not None else config.rao
    waves = wave_settings or config.waves
    b_y, _b_z = suspension_body_point_m(config)
    if isinstance(rao, RaoTable):
        h = rao.transfer(omega_rad_s)
    else:   # a six-DoF table: its (sway, heave, roll) in a long-crested sea from the mean direction
        h = rao.transfer(omega_rad_s, waves.direction_deg)[1:4]
    return cast(np.ndarray, h[1] + b_y * h[2] - np.exp(1j * omega_rad_s**2 / GRAVITY_M_S2 * b_y))


def keel_relative_sigma_m(config: LaunchConfig, sea: SeaState, rao: Optional[AnyRao] = None,
                          wave_settings: Optional[WaveSettings] = None) -> float:
    """σ (m) of the hanging keel's vertical motion relative to the wave surface below it,
    for the spectrum of ``sea`` through the RAOs (module doc)."""
    if sea.hs_m <= 0.0:
        return 0.0
    waves = wave_settings or config.waves
    low, high = _band(sea, waves)
    omega = np.linspace(low, high, SIGMA_GRID_POINTS)
    relative = keel_relative_transfer(config, omega, rao, waves)
    return math.sqrt(float(np.trapezoid(spectrum_of(sea, omega) * np.abs(relative) ** 2, omega)))


def hold_height_m(config: LaunchConfig, sea: SeaState, rao: Optional[AnyRao] = None) -> float:
    """The keel's hold height above the still waterline: ``sequence.hold_height_m`` when set
    (> 0), else ``hold_sigma_factor`` × :func:`keel_relative_sigma_m`."""
    seq = config.sequence
    if seq.hold_height_m > 0.0:
        return float(seq.hold_height_m)
    return seq.hold_sigma_factor * keel_relative_sigma_m(config, sea, rao)


def hold_payout_m(config: LaunchConfig, height_m: float) -> float:
    """The pay-out (m) at which the keel hangs ``height_m`` above the still waterline with
    the FPSO at rest: suspension point height − wire (l0 + s + static stretch) − hook-to-CoG
    − CoG above keel."""
    _b_y, b_z = suspension_body_point_m(config)
    point_z = config.fpso.cog_z_m + b_z
    below = config.wire.hook_to_cog_m + config.craft.cog_above_keel_m + height_m
    p = parameter_vector(config, 0.0)
    tension = static_hang_tension_n(config)
    payout = point_z - below - config.wire.initial_length_m
    for _ in range(3):   # the stretch depends (weakly) on the length paid out
        stretch = static_wire_elongation_m(p, tension, config.wire.initial_length_m + payout)
        payout = point_z - below - config.wire.initial_length_m - stretch
    if payout <= 0.0:
        raise ValueError(f'timed entry: a hold height of {height_m:.2f} m is above the keel at the '
                         f'start of the lowering')
    return payout


def ramp_time_s(distance_m: float, speed_m_s: float, accel_m_s2: float) -> float:
    """Time to cover ``distance_m`` from rest accelerating at ``accel_m_s2`` to ``speed_m_s``."""
    ramp = speed_m_s**2 / (2.0 * accel_m_s2)
    if distance_m <= ramp:
        return math.sqrt(2.0 * distance_m / accel_m_s2)
    return speed_m_s / accel_m_s2 + (distance_m - ramp) / speed_m_s


def descent_time_s(config: LaunchConfig, height_m: float) -> float:
    """Nominal time from the hold (at rest) to the keel at the still waterline."""
    wi = config.winch
    return ramp_time_s(height_m, wi.payout_speed_m_s, wi.accel_m_s2)


def hold_reached_after_s(config: LaunchConfig, payout_m: float) -> float:
    """Nominal time from the fall winch's start to its stop at the hold pay-out (ramp up,
    run, brake at ``stop_decel``)."""
    wi = config.winch
    braking = wi.payout_speed_m_s**2 / (2.0 * wi.stop_decel_m_s2)
    return ramp_time_s(max(payout_m - braking, 0.0), wi.payout_speed_m_s, wi.accel_m_s2) \
        + wi.payout_speed_m_s / wi.stop_decel_m_s2


def fall_winch_start_after_s(config: LaunchConfig) -> float:
    """Nominal time from ``winch_start_s`` to the fall winch's start: 0 for the conventional
    davit; the concept's swing-out and settling first."""
    if config.design != 'concept':
        return 0.0
    # lazy: numba only for the concept design (the window planner and live nodes stay numba-free)
    from rescue_craft_sim.craft.dynamics.equations import tip_profile
    duration = float(tip_profile(parameter_vector(config, 0.0), 0.0)[3])
    return duration + config.concept.boom_settle_s


@dataclass(frozen=True)
class EntryPlan:
    """What the kernel is given for one run: the hold pay-out and the resume time, and
    what they come from (model time, s)."""

    hold_height_m: float
    hold_payout_m: float
    hold_reached_s: float       # nominal: the winch stopped at the hold
    resume_s: float             # the winch pays out again
    entry_s: float              # nominal: the keel at the still waterline


def entry_plan(config: LaunchConfig, sea: SeaState, winch_start_s: float, entry_time_s: Optional[float] = None,
               rao: Optional[AnyRao] = None, height_m: Optional[float] = None) -> EntryPlan:
    """The hold and resume of a launch whose winch starts at ``winch_start_s`` and whose keel
    is to reach the water at ``entry_time_s`` (default ``sequence.entry_time_s``; 0: after a
    hold of ``sequence.hold_s``). An entry earlier than the hold allows enters right away."""
    seq = config.sequence
    height = hold_height_m(config, sea, rao) if height_m is None else float(height_m)
    payout = hold_payout_m(config, height)
    reached = winch_start_s + fall_winch_start_after_s(config) + hold_reached_after_s(config, payout)
    descent = descent_time_s(config, height)
    entry = seq.entry_time_s if entry_time_s is None else float(entry_time_s)
    if entry <= 0.0:
        entry = reached + seq.hold_s + descent
    resume = entry - descent
    return EntryPlan(height, payout, reached, resume, max(entry, reached + descent))


def earliest_entry_s(config: LaunchConfig, sea: SeaState, winch_start_s: float,
                     rao: Optional[AnyRao] = None) -> float:
    """The earliest entry a hold allows (no hold time) for a winch start at ``winch_start_s``."""
    plan = entry_plan(config, sea, winch_start_s, winch_start_s + 1e-3, rao)
    return plan.hold_reached_s + descent_time_s(config, plan.hold_height_m)


@dataclass(frozen=True)
class EntryWindow:
    """What a live launch knows of the newest ``launch_window`` message: whether it was a
    window (not STALE), its best water entry (None: not a timed-entry window), until when it
    holds (``valid_until_s``), its stamp, and its earliest candidate entry (model time, s)."""

    fresh: bool
    best_entry_s: Optional[float]
    valid_until_s: float
    stamp_s: float
    first_entry_s: Optional[float] = None   # its earliest candidate entry: it judged no entry before it

    def usable_at(self, t_s: float) -> bool:
        """True when the craft may be lowered into the water on this window at ``t_s``: a
        fresh timed-entry window whose validity has not run out (a window node that died
        leaves its last message latched: ``valid_until_s`` still ends it)."""
        return (self.fresh and self.best_entry_s is not None and math.isfinite(self.best_entry_s)
                and t_s <= self.valid_until_s)
