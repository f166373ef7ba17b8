"""The recovery run (MODEL.md §13): hook-on, lift-off, hoisting and (the concept) stowing, on
the launch's kernel.

The recovery is the same equations, forces and integrator as the launch
(craft/dynamics/); only the sequence differs (integrator._recovery_update). This module
sets a run up and reads its outcome:

- **Timing**: the craft floats alongside from ``hook_on_s - alongside_s`` (model time,
  the sea running, no ramp unless that start is within the launch's ramp), hook-on at
  ``hook_on_s``; reported times are from hook-on.
- **Parameters**: config/recovery.yaml on the kernel's recovery slots; while hooked
  afloat the launch's constant-tension controller (winch.yaml's speed, bandwidth, ramp)
  holds ``hook_on_tension_fraction`` M_rc g. Alongside, the coxswain's engine holds
  station against the mean wind (``engine_hold``): the kernel's released-craft thrust
  slot carries that force (the §5 sail-away thrust is not applied).
- **Hoisting clearance**: ``clearance_sigma_factor`` × σ of the suspension point's
  vertical motion relative to the wave below it (timed_entry.keel_relative_sigma_m, the
  spectrum through the RAOs), at least ``clearance_min_m``.
- **DNV cross-check** (MODEL.md §13.2): the lift speed against the significant relative
  velocity ``2 σ_v`` between hook and water (same transfer, weighted by ω²): re-contact is
  avoided when the hoist outruns the water. It is printed beside the simulated outcome,
  not used by it.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any, Dict, Optional, Sequence, Tuple

import numpy as np

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.dynamics.statics import static_floating_draft_m, tackle_mbl_n
from rescue_craft_sim.craft.parameters import HOOK_ON_MODES
from rescue_craft_sim.craft.timed_entry import (SIGMA_GRID_POINTS, keel_relative_transfer, suspension_body_point_m)
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.sea.spectra import spectrum_of
from rescue_craft_sim.sea.waves import _band
from rescue_craft_sim.vessel.fpso_motion import AnyRao

if TYPE_CHECKING:   # annotations only: no import at run time
    from rescue_craft_sim.craft.parameters import LaunchConfig


def relative_motion_sigmas(config: LaunchConfig, sea: SeaState, rao: Optional[AnyRao] = None
                           ) -> Tuple[float, float]:
    """(σ of the relative vertical motion in m, σ of its velocity in m/s) between the point the
    craft hangs from and the wave below it: the spectrum through the RAOs, or for a regular
    wave its single component (amplitude Hs/2)."""
    if sea.hs_m <= 0.0:
        return 0.0, 0.0
    if sea.spectrum == 'regular':
        omega = np.array([2.0 * math.pi / sea.tp_s])
        gain = float(np.abs(keel_relative_transfer(config, omega, rao))[0])
        sigma = 0.5 * sea.hs_m * gain / math.sqrt(2.0)
        return sigma, sigma * float(omega[0])
    low, high = _band(sea, config.waves)
    omega = np.linspace(low, high, SIGMA_GRID_POINTS)
    density = spectrum_of(sea, omega) * np.abs(keel_relative_transfer(config, omega, rao)) ** 2
    return (math.sqrt(float(np.trapezoid(density, omega))),
            math.sqrt(float(np.trapezoid(density * omega**2, omega))))


def recovery_run_start_s(config: LaunchConfig, hook_on_s: Optional[float] = None) -> Tuple[float, bool]:
    """(run start in model time, whether the FPSO motion and wind ramp in from rest) of the
    recovery hooking on at ``hook_on_s`` (default ``recovery.hook_on_s``)."""
    rec = config.recovery
    start = (rec.hook_on_s if hook_on_s is None else hook_on_s) - rec.alongside_s
    ramp_on = start <= config.sequence.ramp_s + 1e-9
    return max(start, 0.0), ramp_on


def mean_wind_force_n(config: LaunchConfig, p: np.ndarray, sea: SeaState) -> float:
    """The mean wind force (N, along +y) on the floating craft's exposed side, the kernel's
    law (forces.wind_force_y_n) at the mean wind and the static draft."""
    exposed = (config.craft.height_m - static_floating_draft_m(config)) / config.craft.height_m
    v = p[L.P_WIND_Y] * sea.wind_mean_m_s
    return float(p[L.P_WIND_FORCE_FACTOR] * 0.5 * p[L.P_RHO_AIR] * p[L.P_DRAG_AREA_Y] * exposed
                 * p[L.P_DRAG_COEF_Y] * v * abs(v))


def set_recovery_parameters(p: np.ndarray, config: LaunchConfig, sea: SeaState,
                            rao: Optional[AnyRao] = None) -> None:
    """Turn the parameter vector of a launch into that of a recovery (in place)."""
    rec = config.recovery
    g = config.environment.gravity_m_s2
    sigma_m, _ = relative_motion_sigmas(config, sea, rao)
    _b_y, b_z = suspension_body_point_m(config)
    p[L.P_OPERATION] = 1.0
    p[L.P_HOOK_ON_MODE] = float(HOOK_ON_MODES.index(rec.hook_on_mode))
    p[L.P_HOOKED_S] = rec.hooked_s
    p[L.P_LIFT_SPEED] = rec.lift_speed_m_s
    p[L.P_LIFT_ACCEL] = rec.lift_accel_m_s2
    p[L.P_HOIST_SPEED] = rec.hoist_speed_m_s
    p[L.P_HOIST_CLEARANCE] = max(rec.clearance_sigma_factor * sigma_m, rec.clearance_min_m)
    p[L.P_SUSPENSION_Z] = config.fpso.cog_z_m + b_z
    p[L.P_STOWED_PAYOUT] = rec.stowed_wire_length_m - config.wire.initial_length_m
    p[L.P_RUN_AFTER_STOWED] = rec.run_after_stowed_s
    p[L.P_MAX_DURATION] = rec.max_duration_s
    p[L.P_CT_TENSION] = rec.hook_on_tension_fraction * config.craft.mass_kg * g
    # alongside (the kernel's released craft): the engine holds station, no sail-away
    p[L.P_SAIL_THRUST] = -mean_wind_force_n(config, p, sea) if rec.engine_hold else 0.0
    p[L.P_SAIL_BUILD_UP] = 1e-3


def recovery_initial_state(config: LaunchConfig, p: np.ndarray, run_start_s: float, ramp_on: bool,
                           hook_on_s: Optional[float] = None) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The state at the run's start: afloat below the suspension point with the FPSO at rest,
    free of the wire (the kernel places it on the wave at its first step); hook-on at
    ``hook_on_s`` (default ``recovery.hook_on_s``)."""
    x = np.zeros(L.N_STATE)
    x[L.X_S] = p[L.P_SUSPENSION_Z] - config.wire.hook_to_cog_m - config.craft.cog_above_keel_m \
        + static_floating_draft_m(config) - config.wire.initial_length_m
    if config.design == 'concept':
        x[L.X_BETA] = p[L.P_BOOM_MAX_RAD]
    ctl = np.zeros(L.N_CONTROL)
    for name in ('t_contact', 't_release', 't_boom_reached', 't_craft_winch', 't_brake', 't_swing',
                 'painter_length0', 'ct_t0', 'hold_payout', 'hold_resume', 't_hold', 't_resume',
                 'stride_anchor_t', 't_hook_on', 't_lift', 't_first_liftoff', 't_liftoff', 't_hoist',
                 't_stowed', 't_winch_stopped', 't_luff_in'):
        ctl[L.CONTROL_NAMES.index(name)] = math.nan
    ctl[L.C_PHASE] = 4.0            # integrator.PHASE_ALONGSIDE
    ctl[L.C_RELEASED] = 1.0          # free of the wire until hook-on
    ctl[L.C_T_RELEASE] = run_start_s - 1.0   # the engine's thrust is on from the start
    ctl[L.C_WET_PREV] = 1.0
    ctl[L.C_DONE_STEP] = -1.0
    ctl[L.C_RUN_START] = run_start_s
    ctl[L.C_WINCH_START] = config.recovery.hook_on_s if hook_on_s is None else hook_on_s
    ctl[L.C_RAMP_ON] = 1.0 if ramp_on else 0.0
    ctl[L.C_NEXT_OUTPUT] = run_start_s
    ctl[L.C_FALL_ACCEL_LIMIT] = config.winch.accel_m_s2
    if config.design == 'concept':   # swung out: the boom's prescribed tip motion has ended
        ctl[L.C_SWING_ACTIVE] = 1.0
        ctl[L.C_T_SWING] = -1e9
    peaks = np.zeros(L.N_PEAKS)
    peaks[L.K_HULL_CLEARANCE_MIN] = math.inf
    peaks[L.K_RELEASE_KEEL_HEIGHT] = math.nan
    return x, ctl, peaks


@dataclass(frozen=True)
class RecoveryOutcome:
    """What a recovery adds to a launch's peaks (MODEL.md §13.2). Times from hook-on (s);
    NaN: never happened."""

    lift_start_s: float
    first_liftoff_s: float
    liftoff_s: float                       # the keel left the water for good
    hoist_start_s: float
    luff_in_start_s: float                 # the concept's boom starts to luff in (conventional: never)
    stowed_s: float                        # the winch at the stowed wire length; the concept: boom luffed in
    recontact_count: int                   # keel wet again after the first lift-off
    recontact_accel_z_up_max_g: float      # judged with the splash-zone vertical levels
    liftoff_snap_count: int                # slack-to-taut after the first lift-off
    liftoff_tension_max_n: float
    liftoff_tension_mbl6_ratio: float      # against MBL/6
    hooked_relative_speed_max_m_s: float   # hook vs lifting point while hooked afloat (reported, not judged)
    stowing_luff_tension_max_n: float      # the concept's luffing tackle while its boom luffs in (0: none)
    stowing_luff_tension_mbl6_ratio: float  # against the tackle's MBL/6 (judged over the whole run)
    hoist_clearance_m: float
    relative_motion_sigma_m: float
    significant_relative_velocity_m_s: float   # DNV cross-check: 2 σ_v
    lift_speed_m_s: float
    dnv_hoist_outruns_water: bool          # lift speed > significant relative velocity

    def to_dict(self) -> Dict[str, Any]:
        return asdict(self)


def recovery_outcome(config: LaunchConfig, sea: SeaState, p: np.ndarray, ctl: np.ndarray,
                     peaks: np.ndarray, rao: Optional[AnyRao] = None) -> RecoveryOutcome:
    hook_on = ctl[L.C_T_HOOK_ON]

    def since(index: int) -> float:
        value = ctl[index]
        return float(value - hook_on) if math.isfinite(value) and math.isfinite(hook_on) else math.nan

    sigma_m, sigma_v = relative_motion_sigmas(config, sea, rao)
    significant = 2.0 * sigma_v
    tension = float(peaks[L.K_LIFTOFF_TENSION_MAX])
    luff = float(peaks[L.K_STOWING_LUFF_TENSION_MAX])
    return RecoveryOutcome(
        lift_start_s=since(L.C_T_LIFT), first_liftoff_s=since(L.C_T_FIRST_LIFTOFF),
        liftoff_s=since(L.C_T_LIFTOFF), hoist_start_s=since(L.C_T_HOIST),
        luff_in_start_s=since(L.C_T_LUFF_IN), stowed_s=since(L.C_T_STOWED),
        recontact_count=int(peaks[L.K_RECONTACT_COUNT]),
        recontact_accel_z_up_max_g=float(peaks[L.K_RECONTACT_ACCEL_Z_UP_MAX]),
        liftoff_snap_count=int(peaks[L.K_LIFTOFF_SNAP_COUNT]),
        liftoff_tension_max_n=tension, liftoff_tension_mbl6_ratio=tension / (config.wire.mbl_n / 6.0),
        hooked_relative_speed_max_m_s=float(peaks[L.K_HOOKED_REL_SPEED_MAX]),
        stowing_luff_tension_max_n=luff, stowing_luff_tension_mbl6_ratio=luff / (tackle_mbl_n(config) / 6.0),
        hoist_clearance_m=float(p[L.P_HOIST_CLEARANCE]), relative_motion_sigma_m=sigma_m,
        significant_relative_velocity_m_s=significant, lift_speed_m_s=config.recovery.lift_speed_m_s,
        dnv_hoist_outruns_water=bool(config.recovery.lift_speed_m_s > significant),
    )


@dataclass(frozen=True)
class LiftOffSwing:
    """The craft's pendulum swing below the point it hangs from, at lift-off: the wire's angle
    to the vertical and its rate, and the pendulum's length (wire plus hook to CoG)."""

    length_m: float
    angle_rad: float
    rate_rad_s: float
    gravity_m_s2: float

    def drop_m(self, tau_s: np.ndarray) -> np.ndarray:
        """How far the craft has sunk relative to its hook line ``tau_s`` after lift-off as
        it swings: ``ℓ (cos φ(τ) − cos φ0)``, φ(τ) the free pendulum's
        ``φ0 cos Ωτ + (φ̇0/Ω) sin Ωτ``, Ω = √(g/ℓ) (the haul-in's shortening of ℓ over the
        second or two that matter is left out)."""
        big_omega = math.sqrt(self.gravity_m_s2 / self.length_m)
        phi = self.angle_rad * np.cos(big_omega * tau_s) + self.rate_rad_s / big_omega * np.sin(big_omega * tau_s)
        return self.length_m * (np.cos(phi) - math.cos(self.angle_rad))


def recontact_speed_ratio(lift_off_phase_rad: float, head_start: float = 0.0, swing: Optional[LiftOffSwing] = None,
                          amplitude_m: float = 1.0, omega_rad_s: float = 1.0) -> float:
    """The lowest lifting speed, as a fraction of the relative velocity's amplitude ``a ω``,
    at which a keel lifted off a regular wave is never reached again (docs/recovery.md).

    The water below the keel, relative to the point the craft hangs from, is ``a sin θ``
    (``θ = ω t + ε``); the keel leaves it at ``θ0``, ``head_start`` × ``a`` above it, and
    rises at ``v``: ``a (sin θ0 + head_start) + (v/ω)(θ − θ0)``. A later crest reaches it
    unless ``v / (a ω)`` is at least the steepest chord of the surface ahead,
    ``sup_{θ > θ0} (sin θ − sin θ0 − head_start) / (θ − θ0)``, found within one period
    (a later crest is the same height with a longer run). 0 at the crest, 0.725 at the
    trough, 1 (the hook outruns the water's peak velocity) at the mean level rising: the
    worst phase.

    A craft lifted at an angle to the vertical below its suspension point (``swing``; its
    ``amplitude_m`` a and ``omega_rad_s`` ω then scale it) swings down towards the plumb line
    and so sinks relative to the hook line by :meth:`LiftOffSwing.drop_m`: the chord's
    numerator gains ``drop / a``, and the threshold can exceed 1.
    """
    x = np.linspace(1e-6, 2.0 * math.pi, 20001)
    theta = lift_off_phase_rad + x
    rise = np.sin(theta) - math.sin(lift_off_phase_rad) - head_start
    if swing is not None:
        rise = rise + swing.drop_m(x / omega_rad_s) / amplitude_m
    return max(float(np.max(rise / x)), 0.0)


def recovery_ensemble_summary(outcomes: Sequence[Optional[RecoveryOutcome]]) -> Dict[str, Any]:
    """What an ensemble of recoveries adds to its judged criteria (MODEL.md §13.2): the DNV
    lift-off cross-check (the same for every run of one sea and lift speed) beside the
    simulated re-contacts, snaps after lift-off and lift-off times (s from hook-on)."""
    runs = [o for o in outcomes if o is not None]
    if not runs:
        return {'n_runs': 0}
    lifted = np.array([o.liftoff_s for o in runs if math.isfinite(o.liftoff_s)])
    recontacts = np.array([o.recontact_count for o in runs])
    snaps = np.array([o.liftoff_snap_count for o in runs])
    first = runs[0]
    return {
        'n_runs': len(runs),
        'lift_speed_m_s': first.lift_speed_m_s,
        'significant_relative_velocity_m_s': first.significant_relative_velocity_m_s,
        'dnv_hoist_outruns_water': first.dnv_hoist_outruns_water,
        'runs_with_recontact': int(np.count_nonzero(recontacts)),
        'recontact_count_max': int(recontacts.max()),
        'runs_with_liftoff_snap': int(np.count_nonzero(snaps)),
        'liftoff_snap_count_max': int(snaps.max()),
        'runs_lifted_off': int(lifted.size),
        'liftoff_s_p50': float(np.percentile(lifted, 50.0)) if lifted.size else None,
        'liftoff_s_p90': float(np.percentile(lifted, 90.0)) if lifted.size else None,
        'liftoff_tension_mbl6_ratio_max': float(max(o.liftoff_tension_mbl6_ratio for o in runs)),
    }


def recovery_summary_sentence(summary: Dict[str, Any]) -> str:
    """One line: the DNV cross-check beside what the ensemble simulated."""
    n = summary['n_runs']
    if not n:
        return 'recovery: no run returned an outcome'
    verdict = 'the hoist outruns the water' if summary['dnv_hoist_outruns_water'] else 're-contact expected'
    lifted = summary['runs_lifted_off']
    when = f' (P50 {summary["liftoff_s_p50"]:.1f} s after hook-on)' if lifted else ''
    return (f'recovery: DNV lift-off cross-check: lift speed {summary["lift_speed_m_s"]:.2f} m/s against '
            f'{summary["significant_relative_velocity_m_s"]:.2f} m/s significant relative velocity between '
            f'hook and water: {verdict}; simulated: re-contact in {summary["runs_with_recontact"]} of {n} runs '
            f'(up to {summary["recontact_count_max"]}), snap after lift-off in '
            f'{summary["runs_with_liftoff_snap"]} of {n}, lifted off in {lifted} of {n}{when}')


def liftoff_swing(config: LaunchConfig, series: Dict[str, np.ndarray], first_liftoff_s: float) -> LiftOffSwing:
    """The craft's swing at lift-off (``first_liftoff_s`` from hook-on) from a recovery's time
    series: the wire's angle to the vertical, its rate (central difference), and the
    pendulum's length, the wire's plus hook to CoG."""
    t = series['time_s']
    i = int(np.argmin(np.abs(t - (config.recovery.hook_on_s + first_liftoff_s))))
    angle = series['wire_angle_rad']
    j, k = max(i - 1, 0), min(i + 1, t.size - 1)
    return LiftOffSwing(length_m=float(series['wire_length_m'][i]) + config.wire.hook_to_cog_m,
                        angle_rad=float(angle[i]), rate_rad_s=float((angle[k] - angle[j]) / (t[k] - t[j])),
                        gravity_m_s2=config.environment.gravity_m_s2)


def regular_wave_liftoff(config: LaunchConfig, series: Dict[str, np.ndarray], omega_rad_s: float,
                         first_liftoff_s: float) -> Tuple[float, float, float]:
    """(lift-off phase θ0 in rad, the keel's head start in m, the relative surface's amplitude
    a in m) of a recovery in a regular wave, from its time series (docs/recovery.md): the
    surface below the keel relative to the suspension point, ``a sin(ω t + ε)``, fitted over
    the run; the head start is the keel's height above the water at lift-off plus the wire's
    stretch beyond the weight, ``(T0 − W)/K`` on the soft (absorber) branch, that the craft
    rises by as it settles on the wire. ``first_liftoff_s`` from hook-on."""
    t = series['time_s']
    relative = series['zeta_at_craft_m'] - series['nock_z_m']
    basis = np.column_stack([np.cos(omega_rad_s * t), np.sin(omega_rad_s * t), np.ones_like(t)])
    (c_cos, c_sin, _), *_ = np.linalg.lstsq(basis, relative, rcond=None)
    t_lift = config.recovery.hook_on_s + first_liftoff_s
    i = int(np.argmin(np.abs(t - t_lift)))
    wire = config.wire
    weight_n = (config.craft.mass_kg + wire.hook_mass_kg) * config.environment.gravity_m_s2
    stiffness = 1.0 / (1.0 / wire.absorber_stiffness_n_m + 1.0 / wire.arm_stiffness_n_m
                       + float(series['wire_length_m'][i]) / wire.axial_stiffness_n)
    head_start = float(series['keel_above_water_m'][i]) \
        + max(float(series['wire_tension_n'][i]) - weight_n, 0.0) / stiffness
    return omega_rad_s * t_lift + math.atan2(c_cos, c_sin), head_start, math.hypot(c_cos, c_sin)
