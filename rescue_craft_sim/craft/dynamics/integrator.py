"""The one integrator: fixed-step classical RK4 over ``M(q) q̈ = Q`` for either design, with
the launch sequence (MODEL.md §5), events, per-phase peaks, output sampling and the
fail-safe stops of MODEL.md §9.

Why fixed-step RK4: the stiffest mode (the craft on the wire or the fender, ~26 rad/s) is
resolved with ω·dt ≈ 0.13 at the default 5 ms; nonsmooth events (slack/snap, contact,
water entry) then cost one step's accuracy each, and a fixed grid makes a live run that
receives motion in pieces bit-identical to the same run done in one go. Convergence is
shown by halving the step (test and README).
"""
from __future__ import annotations

import math

import numpy as np
from rescue_craft_sim.craft import _numba_cache  # noqa: F401  (before numba: keys its cache by the sources)
from numba import njit, prange

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.dynamics.equations import (W_GATE_ON, WORK_SIZE, no_luff_table, rhs, tip_profile, wave_at,
                        wave_bound_margin, wave_bound_near, wave_bound_sums, wave_cache_size)
from rescue_craft_sim.craft.dynamics.forces import series_stiffness_n_m, static_elongation_m

RUNNING, RELEASED, CAPSIZED, DIVERGED, NO_WATER_CONTACT, FENDER_LIMIT, HOOK_ABOVE_DAVIT = 0, 1, 2, 3, 4, 5, 6
RECOVERED, NOT_RECOVERED = 7, 8
PHASE_STOWED, PHASE_LOWERING, PHASE_SPLASH, PHASE_RELEASED = 0, 1, 2, 3
# the recovery (MODEL.md §13): alongside (afloat, free of the wire), hooked afloat, the haul-in
# to lift-off, hoisting clear of the waves; it ends stowed (PHASE_STOWED) at the davit head
PHASE_ALONGSIDE, PHASE_HOOKED, PHASE_LIFT_OFF, PHASE_HOISTING = 4, 5, 6, 7
# the concept's stowing (MODEL.md §13.1 step 5): from the winch's stop at the stowed wire length
# until its boom, luffed in on the swing-out's tip profile reversed, is back at β0
PHASE_STOWING = 8
WINCH_AT_REST_M_S = 1e-3   # the fall winch counts as stopped below this speed


@njit(cache=True, error_model='numpy')
def _start_fall_winch(t, p, ctl):
    ctl[L.C_FALL_SPEED_CMD] = p[L.P_PAYOUT_SPEED]
    ctl[L.C_FALL_ACCEL_LIMIT] = p[L.P_WINCH_ACCEL]
    ctl[L.C_T_CRAFT_WINCH] = t


@njit(cache=True, error_model='numpy')
def _hang_in_equilibrium(x, p, diag):
    """The craft hangs still relative to the nock (q̇ = 0) along the effective gravity of
    the nock's acceleration and the wind on the craft, the wire carrying it: the state a
    craft released from its gripes settles to, so a launch in a running sea starts without
    a jolt (MODEL.md §5). (The wind acts on the craft only; spreading it over hook and
    craft leaves a residual of a few mm/s² at gale force.)"""
    g = p[L.P_GRAVITY]
    total = p[L.P_CRAFT_MASS] + p[L.P_HOOK_MASS]
    lateral = diag[L.D_WIND_FORCE] / total - diag[L.D_NOCK_AY]
    vertical = g + diag[L.D_NOCK_AZ]
    angle = math.atan2(lateral, vertical)
    x[L.X_PHI] = angle
    x[L.X_THETA] = angle
    for i in range(L.X_BETA_DOT, L.X_THETA_DOT + 1):
        x[i] = 0.0
    weight = total * math.sqrt(lateral * lateral + vertical * vertical)
    x[L.X_U] = static_elongation_m(p, weight, p[L.P_INITIAL_LENGTH] + x[L.X_S])


@njit(cache=True, error_model='numpy')
def _timed_entry(t, x, ctl, p):
    """Timed water entry (MODEL.md §11, an option): brake the fall winch so that it stops
    at the hold pay-out (braking at ``stop_decel`` from its speed: s + v²/2a reaches the
    mark), hold, and pay out again at ``hold_resume``. Off (NaN hold pay-out) the sequence
    is untouched. A craft that a wave reaches during the hold goes on as any first contact
    while lowering does: the winch pays out again at once (:func:`sequence_update`), then
    the splash-zone sequence."""
    if math.isnan(ctl[L.C_T_HOLD]):
        speed = x[L.X_S_DOT]
        if x[L.X_S] + 0.5 * speed * speed / p[L.P_STOP_DECEL] >= ctl[L.C_HOLD_PAYOUT] - 1e-9:
            ctl[L.C_FALL_SPEED_CMD] = 0.0
            ctl[L.C_FALL_ACCEL_LIMIT] = p[L.P_STOP_DECEL]
            ctl[L.C_T_HOLD] = t
            return True
        return False
    if math.isnan(ctl[L.C_T_RESUME]) and t >= ctl[L.C_HOLD_RESUME] - 1e-9:
        ctl[L.C_FALL_SPEED_CMD] = p[L.P_PAYOUT_SPEED]
        ctl[L.C_FALL_ACCEL_LIMIT] = p[L.P_WINCH_ACCEL]
        ctl[L.C_T_RESUME] = t
        return True
    return False


@njit(cache=True, error_model='numpy')
def _float_alongside(x, p, diag):
    """The recovery's start (MODEL.md §13.1 step 1): the craft floats at its static draft on
    the wave below the nock (the concept: its boom tip), at rest, the wire free of it.
    The pay-out s is the wire length that reaches it (u = 0)."""
    x[L.X_PHI] = 0.0
    x[L.X_THETA] = 0.0
    keel = diag[L.D_ZETA_AT_CRAFT] - p[L.P_STATIC_DRAFT]
    length = diag[L.D_NOCK_Z] - p[L.P_HOOK_TO_COG] - p[L.P_COG_ABOVE_KEEL] - keel
    x[L.X_S] = length - p[L.P_INITIAL_LENGTH]
    x[L.X_U] = 0.0
    x[L.X_S_DOT] = 0.0
    for i in range(L.X_BETA_DOT, L.X_THETA_DOT + 1):
        x[i] = 0.0
    # with φ = θ = 0 the craft would move with the nock: the wire's rates cancel the nock's
    # velocity, so the craft starts at rest (the transient settles while it lies alongside)
    x[L.X_PHI_DOT] = -diag[L.D_NOCK_VY] / max(length, 1e-3)
    x[L.X_U_DOT] = diag[L.D_NOCK_VZ]


@njit(cache=True, error_model='numpy')
def _recovery_update(t, x, ctl, p, diag, peaks):
    """The recovery sequence (MODEL.md §13.1) after the shared fail-safe checks: hook-on at
    the winch start (the state stays continuous: the wire is attached at its current length,
    u = 0, its winch at rest), hooked afloat on the tension controller (or a holding winch),
    the haul-in at the lift speed, hoisting once the keel clears the waves, the brake at the
    stowed wire length. Lift-off, re-contact and snap events are recorded here. Returns True
    when a control or the state changed."""
    changed = False
    phase = int(ctl[L.C_PHASE])
    g = p[L.P_GRAVITY]
    if phase == PHASE_ALONGSIDE and t >= ctl[L.C_WINCH_START] - 1e-9:
        length = diag[L.D_WIRE_LENGTH]
        length_d = x[L.X_S_DOT] + x[L.X_U_DOT]
        x[L.X_S] = length - p[L.P_INITIAL_LENGTH]
        x[L.X_U] = 0.0
        x[L.X_S_DOT] = 0.0
        x[L.X_U_DOT] = length_d
        ctl[L.C_RELEASED] = 0.0
        ctl[L.C_T_HOOK_ON] = t
        ctl[L.C_PHASE] = PHASE_HOOKED
        phase = PHASE_HOOKED
        ctl[L.C_FALL_SPEED_CMD] = 0.0
        ctl[L.C_FALL_ACCEL_LIMIT] = p[L.P_CT_ACCEL]
        if p[L.P_HOOK_ON_MODE] > 0.5:   # the tension controller takes up the slack from zero
            ctl[L.C_TENSION_MODE] = 1.0
            ctl[L.C_CT_T0] = t
            ctl[L.C_CT_TENSION0] = 0.0
            ctl[L.C_CT_INTEGRAL] = 0.0
        ctl[L.C_WAS_TAUT] = 0.0
        changed = True
    if phase == PHASE_HOOKED:
        peaks[L.K_HOOKED_REL_SPEED_MAX] = max(peaks[L.K_HOOKED_REL_SPEED_MAX], abs(x[L.X_U_DOT]))
        if t >= ctl[L.C_T_HOOK_ON] + p[L.P_HOOKED_S] - 1e-9:
            ctl[L.C_TENSION_MODE] = 0.0
            ctl[L.C_FALL_SPEED_CMD] = -p[L.P_LIFT_SPEED]
            ctl[L.C_FALL_ACCEL_LIMIT] = p[L.P_LIFT_ACCEL]
            ctl[L.C_T_LIFT] = t
            ctl[L.C_PHASE] = PHASE_LIFT_OFF
            phase = PHASE_LIFT_OFF
            changed = True
    wet = diag[L.D_DRAFT] > 0.0
    if phase == PHASE_LIFT_OFF or phase == PHASE_HOISTING or phase == PHASE_STOWING or (
            phase == PHASE_STOWED and not math.isnan(ctl[L.C_T_LIFT])):
        lifted = not math.isnan(ctl[L.C_T_FIRST_LIFTOFF])
        if not lifted:
            # lifted off once the keel is dry AND the wire carries the weight (MODEL.md §13.1
            # step 3): a keel the snatch of the tightening wire throws clear for an instant,
            # on a wire still short of the weight, settles back and is not yet lifted (its
            # touch-down is no crest's re-contact)
            if not wet and diag[L.D_WIRE_TENSION] >= (p[L.P_CRAFT_MASS] + p[L.P_HOOK_MASS]) * g:
                ctl[L.C_T_FIRST_LIFTOFF] = t
                ctl[L.C_T_LIFTOFF] = t
                lifted = True
        elif ctl[L.C_WET_PREV] > 0.5 and not wet:
            ctl[L.C_T_LIFTOFF] = t
        elif ctl[L.C_WET_PREV] < 0.5 and wet:
            peaks[L.K_RECONTACT_COUNT] += 1.0
        if lifted:
            tension = diag[L.D_WIRE_TENSION]
            if ctl[L.C_WAS_TAUT] < 0.5 and tension > 0.0:
                peaks[L.K_LIFTOFF_SNAP_COUNT] += 1.0
            peaks[L.K_LIFTOFF_TENSION_MAX] = max(peaks[L.K_LIFTOFF_TENSION_MAX], tension)
            if wet:
                peaks[L.K_RECONTACT_ACCEL_Z_UP_MAX] = max(peaks[L.K_RECONTACT_ACCEL_Z_UP_MAX],
                                                          diag[L.D_CRAFT_AZ] / g)
        if phase == PHASE_LIFT_OFF and lifted and not wet:
            # the keel's height above the still waterline in the frame of the point it hangs
            # from: the highest relative wave expected is hoist_clearance above it
            keel_in_frame = diag[L.D_CRAFT_Z] - p[L.P_COG_ABOVE_KEEL] \
                - (diag[L.D_NOCK_Z] - p[L.P_SUSPENSION_Z])
            if keel_in_frame >= p[L.P_HOIST_CLEARANCE]:
                # to the hoisting speed, and later to rest, on the davit winch's own ramps
                # (MODEL.md §4): the fast haul-in's 2 m/s² would jolt the hanging craft
                ctl[L.C_FALL_SPEED_CMD] = -p[L.P_HOIST_SPEED]
                ctl[L.C_FALL_ACCEL_LIMIT] = p[L.P_WINCH_ACCEL]
                ctl[L.C_T_HOIST] = t
                ctl[L.C_PHASE] = PHASE_HOISTING
                phase = PHASE_HOISTING
                changed = True
        if phase == PHASE_HOISTING or phase == PHASE_LIFT_OFF:
            # stop at the stowed wire length on the davit's ramp (MODEL.md §4); a short hoist
            # (the concept below its tip) that reaches the mark still fast brakes harder, just
            # enough to stop there, at most at the §5 brake's deceleration
            speed = x[L.X_S_DOT]
            to_go = x[L.X_S] - p[L.P_STOWED_PAYOUT]
            if to_go - 0.5 * speed * speed / p[L.P_WINCH_ACCEL] <= 1e-9:
                decel = min(max(p[L.P_WINCH_ACCEL], 0.5 * speed * speed / max(to_go, 1e-3)), p[L.P_STOP_DECEL])
                ctl[L.C_FALL_SPEED_CMD] = 0.0
                ctl[L.C_FALL_ACCEL_LIMIT] = decel
                # the conventional davit's craft is secured at the nock: stowed; the concept's
                # boom has still to luff in
                phase = PHASE_STOWING if p[L.P_DESIGN_CONCEPT] > 0.5 else PHASE_STOWED
                if phase == PHASE_STOWED:
                    ctl[L.C_T_STOWED] = t
                ctl[L.C_PHASE] = phase
                changed = True
    if phase == PHASE_STOWING:
        # the launch's order reversed (MODEL.md §7): the swing-out ends, the boom settles,
        # then the fall winch starts; here the winch stops, the craft settles on its short
        # wire for the boom's settle time, then the boom luffs in on the tip profile reversed
        if math.isnan(ctl[L.C_T_WINCH_STOPPED]) and abs(x[L.X_S_DOT]) < WINCH_AT_REST_M_S:
            ctl[L.C_T_WINCH_STOPPED] = t
        if math.isnan(ctl[L.C_T_LUFF_IN]) and t >= ctl[L.C_T_WINCH_STOPPED] + p[L.P_BOOM_SETTLE] - 1e-9:
            ctl[L.C_T_LUFF_IN] = t
            changed = True
        _, _, _, duration = tip_profile(p, 0.0)
        if t >= ctl[L.C_T_LUFF_IN] + duration - 1e-9:   # (False while NaN)
            ctl[L.C_T_STOWED] = t
            ctl[L.C_PHASE] = PHASE_STOWED
            phase = PHASE_STOWED
            changed = True
    ctl[L.C_WET_PREV] = 1.0 if wet else 0.0
    if wet and abs(diag[L.D_HEEL_FROM_SLOPE]) > p[L.P_CAPSIZE_HEEL_RAD]:
        ctl[L.C_STATUS] = CAPSIZED
        return False
    if phase == PHASE_STOWED and t >= ctl[L.C_T_STOWED] + p[L.P_RUN_AFTER_STOWED] - 1e-9:
        ctl[L.C_STATUS] = RECOVERED
        return False
    if t - ctl[L.C_RUN_START] >= p[L.P_MAX_DURATION]:
        ctl[L.C_STATUS] = NOT_RECOVERED
    return changed


@njit(cache=True, error_model='numpy')
def sequence_update(t, x, ctl, p, diag, peaks):
    """Launch sequence and fail-safe checks at the start of a step. Returns True when a
    control or the state changed (the caller then re-evaluates the right-hand side)."""
    changed = False
    for i in range(x.size):
        if not math.isfinite(x[i]):
            ctl[L.C_STATUS], ctl[L.C_FAILURE] = DIVERGED, 1
            return False
    if abs(x[L.X_PHI]) > 0.5 * math.pi:
        if diag[L.D_WIRE_TENSION] <= 0.0:
            # a slack wire with the hook above the davit head: a wave has thrown the craft up
            # to its davit (the concept's boom tip swings within a few metres of the crests
            # when the FPSO rolls): a hazard outcome, judged (NO-GO), not a numerical failure
            ctl[L.C_STATUS], ctl[L.C_FAILURE] = HOOK_ABOVE_DAVIT, 7
        else:   # a taut wire beyond 90° is outside the model
            ctl[L.C_STATUS], ctl[L.C_FAILURE] = DIVERGED, 2
        return False
    if diag[L.D_WIRE_LENGTH] <= 0.0:
        ctl[L.C_STATUS], ctl[L.C_FAILURE] = DIVERGED, 5
        return False
    if diag[L.D_CRAFT_VY]**2 + diag[L.D_CRAFT_VZ]**2 > 50.0**2:
        ctl[L.C_STATUS], ctl[L.C_FAILURE] = DIVERGED, 6
        return False
    if diag[L.D_INDENTATION] > p[L.P_FENDER_MAX_COMPRESSION]:
        # a real (judged) outcome, not a numerical failure: MODEL.md §8
        ctl[L.C_STATUS], ctl[L.C_FAILURE] = FENDER_LIMIT, 3
        return False
    recovery = p[L.P_OPERATION] > 0.5
    if ctl[L.C_EQUILIBRATED] < 0.5:
        if recovery:
            _float_alongside(x, p, diag)
        else:
            _hang_in_equilibrium(x, p, diag)
        ctl[L.C_EQUILIBRATED] = 1.0
        changed = True
    if p[L.P_PAINTER_ON] > 0.5 and math.isnan(ctl[L.C_PAINTER_LENGTH0]):
        ctl[L.C_PAINTER_LENGTH0] = diag[L.D_PAINTER_LENGTH]
        changed = True
    if recovery:
        return _recovery_update(t, x, ctl, p, diag, peaks) or changed
    elapsed = t - ctl[L.C_RUN_START]
    phase = int(ctl[L.C_PHASE])
    concept = p[L.P_DESIGN_CONCEPT] > 0.5
    if phase == PHASE_STOWED and t >= ctl[L.C_WINCH_START] - 1e-9:
        ctl[L.C_PHASE] = PHASE_LOWERING
        phase = PHASE_LOWERING
        if concept:
            ctl[L.C_SWING_ACTIVE] = 1.0
            ctl[L.C_T_SWING] = t
        else:
            _start_fall_winch(t, p, ctl)
        changed = True
    if concept and ctl[L.C_SWING_ACTIVE] > 0.5:
        if math.isnan(ctl[L.C_T_BOOM_REACHED]):
            _, _, _, duration = tip_profile(p, 0.0)
            if t >= ctl[L.C_T_SWING] + duration - 1e-9:
                ctl[L.C_T_BOOM_REACHED] = t
        if not math.isnan(ctl[L.C_T_BOOM_REACHED]) and math.isnan(ctl[L.C_T_CRAFT_WINCH]) \
                and t >= ctl[L.C_T_BOOM_REACHED] + p[L.P_BOOM_SETTLE] - 1e-9:
            _start_fall_winch(t, p, ctl)
            changed = True
    if phase == PHASE_LOWERING and not math.isnan(ctl[L.C_HOLD_PAYOUT]) \
            and not math.isnan(ctl[L.C_T_CRAFT_WINCH]):
        changed = _timed_entry(t, x, ctl, p) or changed
    draft = diag[L.D_DRAFT]
    if phase == PHASE_LOWERING and draft > 0.0:
        ctl[L.C_T_CONTACT] = t
        ctl[L.C_PHASE] = PHASE_SPLASH
        phase = PHASE_SPLASH
        if not math.isnan(ctl[L.C_T_HOLD]) and math.isnan(ctl[L.C_T_RESUME]):
            # a wave reached the keel during a timed hold: pay out again at once, and on
            # until the craft floats (the brake below waits for no wet hold): held on a
            # stopped winch, or given only the usual few seconds of pay-out from its hold
            # height, it would be lifted and dropped by the waves until the release timed
            # out. Untimed runs never get here.
            ctl[L.C_FALL_SPEED_CMD] = p[L.P_PAYOUT_SPEED]
            ctl[L.C_FALL_ACCEL_LIMIT] = p[L.P_WINCH_ACCEL]
            ctl[L.C_T_RESUME] = t
            changed = True
        if p[L.P_WINCH_MODE] == 2:   # the tension controller takes over bumplessly
            ctl[L.C_TENSION_MODE] = 1.0
            ctl[L.C_CT_T0] = t
            ctl[L.C_CT_TENSION0] = diag[L.D_WIRE_TENSION]
            ctl[L.C_CT_INTEGRAL] = diag[L.D_WINCH_SPEED]
            changed = True
    if phase == PHASE_SPLASH:
        since_contact = t - ctl[L.C_T_CONTACT]
        wet_hold = ctl[L.C_T_RESUME] == ctl[L.C_T_CONTACT]   # resumed by the contact itself
        if p[L.P_WINCH_MODE] == 0 and math.isnan(ctl[L.C_T_BRAKE]) and not wet_hold \
                and since_contact >= p[L.P_PAYOUT_AFTER_CONTACT] - 1e-9:
            ctl[L.C_FALL_SPEED_CMD] = 0.0
            ctl[L.C_FALL_ACCEL_LIMIT] = p[L.P_STOP_DECEL]
            ctl[L.C_T_BRAKE] = t
            changed = True
        # with a set tension on the wire the craft floats higher: compare with that draft
        floating = p[L.P_STATIC_DRAFT_CT] if ctl[L.C_TENSION_MODE] > 0.5 else p[L.P_STATIC_DRAFT]
        waterborne = draft >= p[L.P_RELEASE_DRAFT] * floating
        timed_out = since_contact >= p[L.P_RELEASE_TIMEOUT] - 1e-9
        if (since_contact >= p[L.P_RELEASE_AFTER_CONTACT] - 1e-9 and waterborne) or timed_out:
            ctl[L.C_RELEASED] = 1.0
            ctl[L.C_T_RELEASE] = t
            ctl[L.C_PHASE] = PHASE_RELEASED
            ctl[L.C_TENSION_MODE] = 0.0
            ctl[L.C_FALL_SPEED_CMD] = 0.0
            ctl[L.C_RELEASE_TIMED_OUT] = 1.0 if (timed_out and not waterborne) else 0.0
            peaks[L.K_RELEASE_KEEL_HEIGHT] = diag[L.D_KEEL_ABOVE_WATER]
            phase = PHASE_RELEASED
            changed = True
    if draft > 0.0 and abs(diag[L.D_HEEL_FROM_SLOPE]) > p[L.P_CAPSIZE_HEEL_RAD] \
            and phase >= PHASE_SPLASH:
        ctl[L.C_STATUS] = CAPSIZED
        return False
    if phase == PHASE_RELEASED and t >= ctl[L.C_T_RELEASE] + p[L.P_RUN_AFTER_RELEASE] - 1e-9:
        ctl[L.C_STATUS] = RELEASED
        return False
    if elapsed >= p[L.P_MAX_DURATION]:
        ctl[L.C_STATUS] = NO_WATER_CONTACT
    return changed


@njit(cache=True, error_model='numpy')
def tension_control(t, x, ctl, p, diag):
    """The constant-tension winch (MODEL.md §5, v4): a PI law on the tension error whose
    output is the pay-out speed command, within the winch's speed limit (the drive adds
    its acceleration limit). Gains follow from the wire: K_p = ω_c / K(L), so the loop
    crosses over at ω_c whatever the paid-out length; T_i = 4/ω_c. Bumpless: the integral
    starts at the pay-out speed at hand-over and the set point ramps from the tension at
    hand-over. Anti-windup: the integral stops while the command is at its limit and the
    error would drive it further. Runs once per step (a digital controller at 1/dt)."""
    tension = diag[L.D_WIRE_TENSION]
    ramp = min((t - ctl[L.C_CT_T0]) / p[L.P_CT_RAMP], 1.0)
    set_point = ctl[L.C_CT_TENSION0] + (p[L.P_CT_TENSION] - ctl[L.C_CT_TENSION0]) * ramp
    error = tension - set_point       # too much tension -> pay out faster
    stiffness = series_stiffness_n_m(p, p[L.P_INITIAL_LENGTH] + x[L.X_S],
                                     tension > p[L.P_ABSORBER_PRELOAD])
    kp = p[L.P_CT_BANDWIDTH] / stiffness
    ki = kp * p[L.P_CT_BANDWIDTH] / 4.0
    raw = ctl[L.C_CT_INTEGRAL] + kp * error
    limit = p[L.P_CT_SPEED]
    command = min(max(raw, -limit), limit)
    if command == raw or (raw > limit and error < 0.0) or (raw < -limit and error > 0.0):
        ctl[L.C_CT_INTEGRAL] += ki * error * p[L.P_DT]
    ctl[L.C_FALL_SPEED_CMD] = command
    ctl[L.C_FALL_ACCEL_LIMIT] = p[L.P_CT_ACCEL]


@njit(cache=True, error_model='numpy', inline='always')
def judged_phase(phase):
    """The launch phase whose peaks a recovery phase fills (MODEL.md §13.2): afloat and free
    of the wire as after a release (record_peaks skips it: judged from hook-on); hooked afloat and the lift-off as the splash zone (its
    vertical levels judge a re-contact); hoisting, the concept's stowing and stowed as the
    launch phase (hanging beside the hull). A launch phase is its own."""
    if phase == PHASE_ALONGSIDE:
        return PHASE_RELEASED
    if phase == PHASE_HOOKED or phase == PHASE_LIFT_OFF:
        return PHASE_SPLASH
    if phase == PHASE_HOISTING or phase == PHASE_STOWING:
        return PHASE_LOWERING
    return phase


@njit(cache=True, error_model='numpy')
def record_peaks(ctl, p, diag, peaks):
    """Per-phase peaks at the integration rate (MODEL.md §8). Everything from the moment
    the craft hangs free is judged (the crew is aboard): the hang counts as launch phase."""
    if int(ctl[L.C_PHASE]) == PHASE_ALONGSIDE:
        return   # a recovery is judged from hook-on (MODEL.md §13.2), not its placed start's settling
    phase = judged_phase(int(ctl[L.C_PHASE]))
    g = p[L.P_GRAVITY]
    ay, az = diag[L.D_CRAFT_AY] / g, diag[L.D_CRAFT_AZ] / g
    if phase == PHASE_RELEASED:
        peaks[L.K_RELEASED_ACCEL_Y_MAX] = max(peaks[L.K_RELEASED_ACCEL_Y_MAX], abs(ay))
    else:
        base = L.K_SPLASH_ACCEL_Y_MAX if phase == PHASE_SPLASH else L.K_LAUNCH_ACCEL_Y_MAX
        peaks[base] = max(peaks[base], abs(ay))
        peaks[base + 1] = max(peaks[base + 1], az)
        peaks[base + 2] = max(peaks[base + 2], -az)
        taut = diag[L.D_WIRE_TENSION] > 0.0
        if ctl[L.C_WAS_TAUT] > 0.5 and not taut:
            peaks[L.K_SLACK_EVENTS] += 1.0
        elif ctl[L.C_WAS_TAUT] < 0.5 and taut:
            peaks[L.K_SNAP_EVENTS] += 1.0
        ctl[L.C_WAS_TAUT] = 1.0 if taut else 0.0
    peaks[L.K_WIRE_TENSION_MAX] = max(peaks[L.K_WIRE_TENSION_MAX], diag[L.D_WIRE_TENSION])
    contact = diag[L.D_COLLISION_FORCE] > 0.0
    if phase == PHASE_RELEASED:
        count, force, depth = (L.K_RELEASED_COLLISION_COUNT, L.K_RELEASED_COLLISION_FORCE_MAX,
                               L.K_RELEASED_INDENTATION_MAX)
    else:
        count, force, depth = L.K_COLLISION_COUNT, L.K_COLLISION_FORCE_MAX, L.K_INDENTATION_MAX
    if contact and ctl[L.C_WAS_CONTACT] < 0.5:
        peaks[count] += 1.0
    ctl[L.C_WAS_CONTACT] = 1.0 if contact else 0.0
    peaks[force] = max(peaks[force], diag[L.D_COLLISION_FORCE])
    peaks[depth] = max(peaks[depth], diag[L.D_INDENTATION])
    peaks[L.K_HULL_CLEARANCE_MIN] = min(peaks[L.K_HULL_CLEARANCE_MIN], diag[L.D_HULL_CLEARANCE])
    peaks[L.K_LUFF_TENSION_MAX] = max(peaks[L.K_LUFF_TENSION_MAX], diag[L.D_LUFF_TENSION])
    if int(ctl[L.C_PHASE]) == PHASE_STOWING:
        peaks[L.K_STOWING_LUFF_TENSION_MAX] = max(peaks[L.K_STOWING_LUFF_TENSION_MAX], diag[L.D_LUFF_TENSION])
    peaks[L.K_PAINTER_TENSION_MAX] = max(peaks[L.K_PAINTER_TENSION_MAX], diag[L.D_PAINTER_TENSION])
    if diag[L.D_CT_SATURATED] > 0.5:
        peaks[L.K_CT_SATURATED_S] += p[L.P_DT]


@njit(cache=True, error_model='numpy', inline='always')
def output_row(t, ctl, p, diag, out, n_out):
    """Write the output row due at step start t (if any); returns the rows filled."""
    if n_out < out.shape[0] and t >= ctl[L.C_NEXT_OUTPUT] - 1e-9:
        out[n_out, 0] = t + p[L.P_TIME_ORIGIN]
        out[n_out, 1] = ctl[L.C_PHASE]
        for j in range(L.N_DIAG):
            out[n_out, 2 + j] = diag[j]
        n_out += 1
        ctl[L.C_NEXT_OUTPUT] += p[L.P_OUTPUT_INTERVAL]
    return n_out


STRIDE_ANCHOR_S = 0.25       # model s: the dry stride renews its wave anchor at most this often
STRIDE_TAUT_FRACTION = 0.25  # the wire must carry this share of the hanging weight to stride
STRIDE_MIN_SPEED_M_S = 1.0   # speeds below this count as this when the stride's reach is bounded
STRIDE_OMEGA_H = 0.35        # the largest ω·h of the wire's stiff mode a stride may take


@njit(cache=True, error_model='numpy', inline='always')
def _hull_clear(diag, h):
    """The hull out of the craft's reach over a stride of h s: the gap exceeds what the craft
    and the hull side (as fast as the nock) close at twice their speeds, plus 5 cm."""
    sideways = 2.0 * h * (abs(diag[L.D_CRAFT_VY]) + abs(diag[L.D_NOCK_VY]) + STRIDE_MIN_SPEED_M_S)
    return diag[L.D_HULL_CLEARANCE] >= sideways + 0.05


@njit(cache=True, error_model='numpy')
def dry_stride(t, k, x, ctl, p, diag, wave_cache, wave, w_omega, w_k, w_amp, w_phase, work):
    """How many time steps the next RK4 step may span (numerics.dry_stride; 1: one).

    A stride is offered only where the forces are smooth over it, judged from the state at
    the step start alone (never from the wave gate's history), so it is the same decision
    whether the run is fed in pieces or in one go. No timed hold or painter line, and the
    step count a multiple of the stride (strides end where pieces of whole motion samples
    end). Then either the craft hangs or is lowered dry: no tension control, the wire's
    stiff mode resolved (ω·h <= STRIDE_OMEGA_H), the wire taut with margin, the hull, the
    boom rest and the water out of the craft's reach over the stride at twice its speed
    (at least 1 m/s), the water bounded by the realisation's sums from an anchor where the
    wave at the craft was evaluated exactly (renewed at most every STRIDE_ANCHOR_S, kept in
    ctl) or by P_WAVE_BOUND. Or it floats released, clear of the hull, keel wet and deck
    dry: 2 steps. :func:`advance` still takes the stride back if an event or a contact
    falls inside it."""
    stride = int(p[L.P_DRY_STRIDE])
    if stride < 2 or p[L.P_PAINTER_ON] > 0.5 or not math.isnan(ctl[L.C_HOLD_PAYOUT]) \
            or p[L.P_OPERATION] > 0.5:   # the recovery: single steps throughout
        return 1
    if int(ctl[L.C_PHASE]) == PHASE_RELEASED:
        # afloat and free of the wire: its stiffest mode is the heave in the water (~5 rad/s)
        if int(k) % 2 != 0 or not _hull_clear(diag, 2.0 * p[L.P_DT]) or diag[L.D_DRAFT] <= 0.0 \
                or diag[L.D_DRAFT] >= p[L.P_CRAFT_HEIGHT]:
            return 1
        return 2
    if int(ctl[L.C_PHASE]) > PHASE_LOWERING or ctl[L.C_TENSION_MODE] > 0.5:
        return 1
    # the stride resolves the craft's stiffest mode, on the wire's stiff branch (below the
    # absorber's preload), with ω·h <= STRIDE_OMEGA_H: 2 steps on the short wire of the
    # hang and the swing-out (26 rad/s), 4 once the wire is about 9 m long (docs/dynamics.md:
    # with 0.55 the launch-phase peaks moved up to 0.8 %, with 0.35 at most 0.15 %)
    mass = p[L.P_CRAFT_MASS] + p[L.P_HOOK_MASS]
    omega_dt = math.sqrt(series_stiffness_n_m(p, p[L.P_INITIAL_LENGTH] + x[L.X_S], False) / mass) * p[L.P_DT]
    while stride > 1 and stride * omega_dt > STRIDE_OMEGA_H:
        stride //= 2
    # strides start on multiples of their length in steps from the run's start, which a
    # live session takes at a motion stamp: with samples every 4 steps (50 Hz) its pieces
    # end on a stride's end, so no craft sample waits for the next motion sample
    if stride < 2 or int(k) % stride != 0:
        return 1
    h = stride * p[L.P_DT]
    weight = mass * p[L.P_GRAVITY]
    if diag[L.D_WIRE_TENSION] < STRIDE_TAUT_FRACTION * weight:
        return 1
    if not _hull_clear(diag, h):
        return 1
    if p[L.P_DESIGN_CONCEPT] > 0.5 and \
            x[L.X_BETA] - p[L.P_BOOM_REST_RAD] < 2.0 * h * abs(x[L.X_BETA_DOT]) + 1e-3:
        return 1
    keel_z = diag[L.D_CRAFT_Z] - p[L.P_COG_ABOVE_KEEL] \
        - 2.0 * h * max(-diag[L.D_CRAFT_VZ], STRIDE_MIN_SPEED_M_S)
    if keel_z > p[L.P_WAVE_BOUND] + 1e-6:
        return stride             # above any wave the kernel considers
    y = diag[L.D_CRAFT_Y]
    model_t = t + p[L.P_TIME_ORIGIN]
    reach_y = 2.0 * h * max(abs(diag[L.D_CRAFT_VY]), STRIDE_MIN_SPEED_M_S)
    wave_bound_sums(w_omega, w_k, w_amp, work)
    for attempt in range(2):
        anchor_t = ctl[L.C_STRIDE_ANCHOR_T]
        if not math.isnan(anchor_t):
            tau0 = model_t - anchor_t
            tau1 = tau0 + h
            eta = abs(y - ctl[L.C_STRIDE_ANCHOR_Y]) + reach_y
            zeta_t = ctl[L.C_STRIDE_ANCHOR_ZETA_T]
            bound = wave_bound_near(ctl[L.C_STRIDE_ANCHOR_ZETA], max(zeta_t * tau0, zeta_t * tau1),
                                    abs(ctl[L.C_STRIDE_ANCHOR_ZETA_Y]) * eta, tau1, eta, work)
            if keel_z > bound + wave_bound_margin(y, model_t, work):
                return stride
            if tau0 < STRIDE_ANCHOR_S - 1e-9:
                return 1          # a recent anchor: no new one before STRIDE_ANCHOR_S
        if attempt == 1:
            return 1
        # the wave at the craft, exactly (a pure function of (y, t)): the new anchor
        wave_at(y, model_t, w_omega, w_k, w_amp, w_phase, wave_cache, wave)
        ctl[L.C_STRIDE_ANCHOR_T], ctl[L.C_STRIDE_ANCHOR_Y] = model_t, y
        ctl[L.C_STRIDE_ANCHOR_ZETA], ctl[L.C_STRIDE_ANCHOR_ZETA_T] = wave[0], wave[1]
        ctl[L.C_STRIDE_ANCHOR_ZETA_Y] = wave[2]
    return 1


@njit(cache=True, error_model='numpy', inline='always')
def stride_kept(x, p, diag, released):
    """False where a stride must be taken back: a hull contact, a slack wire, water at the
    keel or the concept's boom on its rest at one of its evaluations (each a one-sided
    contact that needs the single steps' resolution)."""
    if diag[L.D_COLLISION_FORCE] > 0.0:
        return False
    if released:      # afloat: the keel stays wet and the deck dry
        return 0.0 < diag[L.D_DRAFT] < p[L.P_CRAFT_HEIGHT]
    return diag[L.D_WIRE_TENSION] > 0.0 and diag[L.D_DRAFT] <= 0.0 \
        and (p[L.P_DESIGN_CONCEPT] < 0.5 or x[L.X_BETA] > p[L.P_BOOM_REST_RAD])


@njit(cache=True, error_model='numpy')
def advance(x, ctl, peaks, k_end, p, times, disp, vel, acc, w_omega, w_k, w_amp, w_phase,
            gusts, out, n_out, luff_tab):
    """Integrate one run from its current step k up to step ``k_end`` (an integer), or
    until it ends. Kernel times are ``run_start + k dt`` with k the integer step count, so
    a run fed in pieces is bit-identical to the run done in one go and the last step of a
    piece is never lost to rounding, whatever the size of the time stamps (the caller turns
    its time into a step count, :func:`rescue_craft_sim.craft.simulation.last_step`). A step's start
    (sequence, peaks, output) is processed once, even when a piece ends on it.
    ``luff_tab``: the concept ensemble's shared tackle lengths (equations.luff_table), or
    equations.no_luff_table(). Returns the number of output rows filled."""
    dt = p[L.P_DT]
    hint = np.zeros(1, dtype=np.int64)
    n = x.size
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    xs = np.empty(n)
    diag = np.empty(L.N_DIAG)
    scratch = np.empty(L.N_DIAG)
    work = np.zeros(WORK_SIZE)
    wave_cache = np.zeros(wave_cache_size(w_omega.size))
    wave = np.empty(7)
    k5 = np.empty(n)
    ctl_before = np.empty(ctl.size)
    ctl_seq = np.empty(ctl.size)
    peaks_before = np.empty(peaks.size)
    while ctl[L.C_STATUS] == RUNNING:
        k = peaks[L.K_STEPS]
        if k > k_end:
            break
        t = ctl[L.C_RUN_START] + k * dt
        # The wave gate (equations.wave_may_reach) changes no force, only the wave
        # diagnostics of a dry craft; it is off where those are used: a step start that
        # writes an output row, or in the splash zone (the keel height at release).
        work[W_GATE_ON] = p[L.P_WAVE_GATE]
        if ctl[L.C_DONE_STEP] < k and (int(ctl[L.C_PHASE]) == PHASE_SPLASH or (
                n_out < out.shape[0] and t >= ctl[L.C_NEXT_OUTPUT] - 1e-9)):
            work[W_GATE_ON] = 0.0
        rhs(t, x, ctl, p, times, disp, vel, acc, hint, w_omega, w_k, w_amp, w_phase, gusts, luff_tab, wave_cache, work, k1, diag)
        if ctl[L.C_DONE_STEP] < k:
            ctl[L.C_DONE_STEP] = k
            changed = sequence_update(t, x, ctl, p, diag, peaks)
            if ctl[L.C_TENSION_MODE] > 0.5 and ctl[L.C_STATUS] == RUNNING:
                tension_control(t, x, ctl, p, diag)
                changed = True
            if changed:
                rhs(t, x, ctl, p, times, disp, vel, acc, hint, w_omega, w_k, w_amp, w_phase, gusts, luff_tab, wave_cache, work, k1, diag)
            if ctl[L.C_STATUS] == DIVERGED:
                break
            record_peaks(ctl, p, diag, peaks)
            n_out = output_row(t, ctl, p, diag, out, n_out)
            if ctl[L.C_STATUS] != RUNNING:
                break
        if k >= k_end:
            break
        stride = 1
        if p[L.P_DRY_STRIDE] > 1.5:
            stride = dry_stride(t, k, x, ctl, p, diag, wave_cache, wave, w_omega, w_k, w_amp, w_phase, work)
            if stride > 1 and k + stride > k_end:
                break       # the piece ends mid-stride: the next piece takes it (pieces = one go)
        released = ctl[L.C_RELEASED] > 0.5
        while True:
            if stride == 1:
                h = dt
                t_half, t_full = t + 0.5 * h, t + h
            else:           # stage times on the step grid, the very times single steps use
                h = stride * dt
                t_half = ctl[L.C_RUN_START] + (k + 0.5 * stride) * dt
                t_full = ctl[L.C_RUN_START] + (k + stride) * dt
            kept = True
            work[W_GATE_ON] = p[L.P_WAVE_GATE]
            for i in range(n):
                xs[i] = x[i] + 0.5 * h * k1[i]
            rhs(t_half, xs, ctl, p, times, disp, vel, acc, hint, w_omega, w_k, w_amp, w_phase, gusts, luff_tab, wave_cache, work, k2, scratch)
            kept = kept and (stride == 1 or stride_kept(xs, p, scratch, released))
            for i in range(n):
                xs[i] = x[i] + 0.5 * h * k2[i]
            rhs(t_half, xs, ctl, p, times, disp, vel, acc, hint, w_omega, w_k, w_amp, w_phase, gusts, luff_tab, wave_cache, work, k3, scratch)
            kept = kept and (stride == 1 or stride_kept(xs, p, scratch, released))
            for i in range(n):
                xs[i] = x[i] + h * k3[i]
            rhs(t_full, xs, ctl, p, times, disp, vel, acc, hint, w_omega, w_k, w_amp, w_phase, gusts, luff_tab, wave_cache, work, k4, scratch)
            kept = kept and (stride == 1 or stride_kept(xs, p, scratch, released))
            if stride == 1:
                for i in range(n):
                    x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                break
            if kept:
                ctl_before[:] = ctl
                peaks_before[:] = peaks
                n_out_before = n_out
                for m in range(1, stride):
                    # a skipped step start, on RK4's continuous extension (third order): its
                    # fail-safe checks, peaks and output row as at any step start
                    th = m / stride
                    b1 = th - 1.5 * th * th + 2.0 / 3.0 * th * th * th
                    b23 = th * th - 2.0 / 3.0 * th * th * th
                    b4 = -0.5 * th * th + 2.0 / 3.0 * th * th * th
                    for i in range(n):
                        xs[i] = x[i] + h * (b1 * k1[i] + b23 * (k2[i] + k3[i]) + b4 * k4[i])
                    t_sub = ctl[L.C_RUN_START] + (k + m) * dt
                    work[W_GATE_ON] = p[L.P_WAVE_GATE]
                    if n_out < out.shape[0] and t_sub >= ctl[L.C_NEXT_OUTPUT] - 1e-9:
                        work[W_GATE_ON] = 0.0      # an output row: the wave diagnostics as always
                    rhs(t_sub, xs, ctl, p, times, disp, vel, acc, hint, w_omega, w_k, w_amp, w_phase, gusts, luff_tab, wave_cache, work, k5, scratch)
                    ctl[L.C_DONE_STEP] = k + m
                    ctl_seq[:] = ctl
                    sequence_update(t_sub, xs, ctl, p, scratch, peaks)
                    for i in range(ctl.size):      # an event inside the stride: take it back
                        if ctl[i] != ctl_seq[i] and not (math.isnan(ctl[i]) and math.isnan(ctl_seq[i])):
                            kept = False
                    if not (kept and stride_kept(xs, p, scratch, released)):
                        kept = False
                        break
                    record_peaks(ctl, p, scratch, peaks)
                    n_out = output_row(t_sub, ctl, p, scratch, out, n_out)
                if not kept:
                    ctl[:] = ctl_before
                    peaks[:] = peaks_before
                    n_out = n_out_before
            if kept:
                for i in range(n):
                    x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                break
            stride = 1      # taken back: the same step start, single steps
        peaks[L.K_STEPS] += stride
    return n_out


@njit(cache=True, parallel=True, nogil=True, error_model='numpy')
def advance_ensemble(xs, ctls, peaks, k_ends, p, times, disps, vels, accs, w_omega, w_k, w_amp,
                     w_phase, gusts, outs, luff_tab):
    """:func:`advance` for many independent runs at once, one run per thread task. Without the
    GIL, so that a watching thread can report how many runs have ended meanwhile
    (``simulate_ensemble(progress=...)``)."""
    n_runs = xs.shape[0]
    filled = np.zeros(n_runs, dtype=np.int64)
    for r in prange(n_runs):
        filled[r] = advance(xs[r], ctls[r], peaks[r], k_ends[r], p, times, disps[r], vels[r], accs[r],
                            w_omega[r], w_k[r], w_amp[r], w_phase[r], gusts[r], outs[r], 0, luff_tab)
    return filled


@njit(cache=True, error_model='numpy')
def evaluate(t, x, ctl, p, times, disp, vel, acc, w_omega, w_k, w_amp, w_phase, gusts):
    """The right-hand side and diagnostics at one state (for tests and initial checks)."""
    dx = np.empty(x.size)
    diag = np.empty(L.N_DIAG)
    hint = np.zeros(1, dtype=np.int64)
    rhs(t, x, ctl, p, times, disp, vel, acc, hint, w_omega, w_k, w_amp, w_phase, gusts,
        no_luff_table(), np.zeros(wave_cache_size(w_omega.size)), np.zeros(WORK_SIZE), dx, diag)
    return dx, diag
