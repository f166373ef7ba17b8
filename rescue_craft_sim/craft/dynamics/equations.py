"""Kinematics and the nonlinear equations of motion of the launch (MODEL.md §5, §7).

Generalised coordinates ``q = [β, u, φ, θ]``: boom angle from the FPSO's body vertical
(concept only; frozen for the conventional davit), wire elongation, wire angle and craft
angle from the vertical (positive towards +y). With ``L = l0 + s(t) + u``,
``e(a) = (sin a, -cos a)`` and ``n(a) = de/da = (cos a, sin a)``:

    base (nock or boom tip)  r_b                      (tip: r_hinge + l_boom (sin γ, cos γ), γ = β - η4)
    hook                     r_l = r_b + L e(φ)
    craft CoG                r_c = r_l + l_rc e(θ)

Each point's acceleration is ``r̈_k = J_k q̈ + ā_k`` with ``J_k = ∂r_k/∂q`` and ``ā_k`` holding
the base (nock) acceleration, the winch's s̈, centripetal and Coriolis terms (``2 L̇ φ̇ n``,
``-L φ̇² e``, ``-l_rc θ̇² e(θ)``, ``-l_boom γ̇² ...``). Lagrange's equations for these point
masses plus the craft's rotary inertia are then exactly

    M(q) = Σ m_k J_kᵀ J_k + I_xx e_θ e_θᵀ,      Q = Σ J_kᵀ (F_k - m_k ā_k) + Q_wire + Q_damping

(the kinetic energy is ½ Σ m_k |ṙ_k|² + ½ I_xx θ̇²; d/dt ∂T/∂q̇ - ∂T/∂q = Σ m_k J_kᵀ r̈_k).
Nothing is linearised: M depends on φ - θ and L, and Q carries every velocity term.
The derivation is written out in docs/dynamics.md; the energy test checks it.
"""
from __future__ import annotations

import math

import numpy as np
from rescue_craft_sim.craft import _numba_cache  # noqa: F401  (before numba: keys its cache by the sources)
from numba import njit

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.vessel.near_field import NEAR_FIELD_BREAKS
from rescue_craft_sim.craft.dynamics.forces import (added_mass_kg, boom_stop_moment_n_m, fender_force_n,
                                                    hull_shell_terms, hull_shell_y_from, hull_shell_y_rate_m_s,
                                                    hydrostatics_and_hydrodynamics, luff_constants, luff_stiffness_n_m,
                                                    luff_tension_from, painter_tension_n, wind_force_y_n,
                                                    wire_law_constants, wire_tension_from)


@njit(cache=True, error_model='numpy', inline='always')
def smooth_ramp(t, duration):
    """10x³ - 15x⁴ + 6x⁵ and its first two time derivatives."""
    if duration <= 0.0 or t >= duration:
        return 1.0, 0.0, 0.0
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    x = t / duration
    r = x**3 * (10.0 - 15.0 * x + 6.0 * x * x)
    dr = 30.0 * x * x * (1.0 - x) ** 2 / duration
    ddr = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / duration**2
    return r, dr, ddr


MOTION_COEF_SIZE = 20   # interpolate_motion's per-interval cache: interval + 1, h, 3 x c0..c5


@njit(cache=True, error_model='numpy', inline='always')
def interpolate_motion(t, times, disp, vel, acc, hint, w, c, o):
    """Quintic Hermite interpolation of FPSO CoG motion samples (position, velocity and
    acceleration matched at both ends of the interval), into w[o:o + 3] displacement,
    w[o + 3:o + 6] velocity, w[o + 6:o + 9] acceleration. ``hint[0]`` caches the interval
    index and w[c:c + MOTION_COEF_SIZE] (zeros = empty) that interval's polynomial, which
    serves every evaluation inside it (about 40 per 50 ms sample interval); both belong to
    one set of sample arrays. (Offsets into one scratch array, not views: no reference
    counting per call.)"""
    n = times.size
    if n == 1 or t <= times[0]:
        for j in range(3):
            w[o + j], w[o + 3 + j], w[o + 6 + j] = disp[j, 0], vel[j, 0], acc[j, 0]
        return
    if t > times[n - 1] + 1e-9:   # beyond the newest sample: hold it (the integrator never asks)
        for j in range(3):
            w[o + j], w[o + 3 + j], w[o + 6 + j] = disp[j, n - 1], vel[j, n - 1], acc[j, n - 1]
        return
    # A time on (or within 1 ns of) a sample is evaluated from the interval that ENDS there,
    # never from the sample itself or the next interval: a record that ends at that sample
    # (a live session) then gives the same bits as a longer one.
    i = hint[0]
    if i < 0 or i >= n - 1 or times[i] > t:
        i = 0
    while i < n - 2 and times[i + 1] < t - 1e-9:
        i += 1
    hint[0] = i
    if w[c + 0] != i + 1.0:
        h = times[i + 1] - times[i]
        w[c + 0], w[c + 1] = i + 1.0, h
        for j in range(3):
            c0 = disp[j, i]
            c1 = vel[j, i] * h
            c2 = 0.5 * acc[j, i] * h * h
            delta = disp[j, i + 1] - c0 - c1 - c2
            slope = vel[j, i + 1] * h - c1 - 2.0 * c2
            curve = acc[j, i + 1] * h * h - 2.0 * c2
            base = 2 + 6 * j
            w[c + base], w[c + base + 1], w[c + base + 2] = c0, c1, c2
            w[c + base + 3] = 10.0 * delta - 4.0 * slope + 0.5 * curve
            w[c + base + 4] = -15.0 * delta + 7.0 * slope - curve
            w[c + base + 5] = 6.0 * delta - 3.0 * slope + 0.5 * curve
    h = w[c + 1]
    s = (t - times[i]) / h
    for j in range(3):
        base = 2 + 6 * j
        c0, c1, c2 = w[c + base], w[c + base + 1], w[c + base + 2]
        c3, c4, c5 = w[c + base + 3], w[c + base + 4], w[c + base + 5]
        w[o + j] = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
        w[o + 3 + j] = (c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / h
        w[o + 6 + j] = (2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (h * h)


@njit(cache=True, error_model='numpy', inline='always')
def fpso_motion_at(t, ramp_on, p, times, disp, vel, acc, hint, w, c, o):
    """FPSO motion at t; from rest (``ramp_on``) it is r(t)·η(t) with exact derivatives
    (MODEL.md §5 step 1), in a running sea (a launch at any time, v4) it is η(t).
    Into w[o:o + 9]; ``hint`` and w[c:]: :func:`interpolate_motion`'s caches."""
    interpolate_motion(t, times, disp, vel, acc, hint, w, c, o)
    if ramp_on < 0.5:
        return
    r, dr, ddr = smooth_ramp(t + p[L.P_TIME_ORIGIN], p[L.P_RAMP_S])
    for j in range(3):
        x, v, a = w[o + j], w[o + 3 + j], w[o + 6 + j]
        w[o + j] = r * x
        w[o + 3 + j] = dr * x + r * v
        w[o + 6 + j] = ddr * x + 2.0 * dr * v + r * a


# The wave's reference grid (wave_at): |δ| <= ω_max·dt/2 + k_max·dy/2 = 0.14 rad at the
# band's 3 rad/s (0.28 at 5 rad/s, the widest band of the low sea states), where the
# carried phasors' series error is below 1e-13 (3e-11) of each component's amplitude.
# A coarser grid means fewer refreshes (256 cos/sin each); 20 ms and 5 cm before model 0.3.0.
WAVE_REF_DT_S = 0.06
WAVE_REF_DY_M = 0.1


@njit(cache=True, error_model='numpy')
def wave_cache_size(n_components: int) -> int:
    """Length of the per-run cache array :func:`wave_at` needs: the grid point, then the
    phasors there, room for the phasors carried to (y, t), the products k ω and ω², a
    second grid point with its phasors (the one before), then ω sin θ and ω² sin θ."""
    return 6 + 10 * n_components




# fastmath 'reassoc' lets the compiler split the seven sums into SIMD partial sums (round-off
# only, and only in the near field: the incident wave's sums, v4's, keep their component order);
# the table's rows taken as contiguous slices first, so that the loop vectorises (3x faster).
# Not inlined: the flag holds in this function's own compiled body.
@njit(cache=True, error_model='numpy', fastmath={'reassoc'})
def near_field_sums(y, omega, k, carried_re, carried_im, out):
    """The hull's near field at the craft (MODEL.md §12.4) into out[0:7], as :func:`wave_at`.

    ``k`` = [k_y (N), sin θ (N), the breakpoints y_b (NEAR_FIELD_BREAKS, increasing), then per
    segment j (before y_b[0], between breakpoints, after the last) and per component the local
    transfer functions' value at the segment's start and slope in y: 8 rows of N, elevation
    (re, im, slope re, slope im) and velocity along y (the same)] (vessel/near_field.py).
    With P_i the incident phasor at (y, t) and L_i(y) the local elevation transfer function,
    ζ = Re Σ L_i P_i, ∂ζ/∂y = Re Σ (L_i' + i k_y L_i) P_i, v_y = Re Σ V_i P_i, time
    derivatives by iω."""
    n = omega.size
    breaks = 2 * n
    j = 0
    while j < NEAR_FIELD_BREAKS and y >= k[breaks + j]:
        j += 1
    start = k[breaks] if j == 0 else k[breaks + j - 1]
    dy = y - start
    base = breaks + NEAR_FIELD_BREAKS + j * 8 * n
    e_re, e_im = k[base:base + n], k[base + n:base + 2 * n]
    de_re, de_im = k[base + 2 * n:base + 3 * n], k[base + 3 * n:base + 4 * n]
    v_re, v_im = k[base + 4 * n:base + 5 * n], k[base + 5 * n:base + 6 * n]
    dv_re, dv_im = k[base + 6 * n:base + 7 * n], k[base + 7 * n:base + 8 * n]
    k_y = k[:n]
    zeta = zeta_t = zeta_y = zeta_yt = v_y = zeta_tt = v_y_t = 0.0
    for i in range(n):
        pr = carried_re[i]
        pi = carried_im[i]
        br, bi = de_re[i], de_im[i]
        lr = e_re[i] + br * dy
        li = e_im[i] + bi * dy
        qr = lr * pr - li * pi          # L P
        qi = lr * pi + li * pr
        sr = br * pr - bi * pi          # L' P
        si = br * pi + bi * pr
        vr0 = v_re[i] + dv_re[i] * dy
        vi0 = v_im[i] + dv_im[i] * dy
        vr = vr0 * pr - vi0 * pi        # V P
        vi = vr0 * pi + vi0 * pr
        w = omega[i]
        ky = k_y[i]
        zeta += qr
        zeta_t -= w * qi
        zeta_tt -= w * w * qr
        zeta_y += sr - ky * qi
        zeta_yt -= w * (si + ky * qr)
        v_y += vr
        v_y_t -= w * vi
    out[0], out[1], out[2], out[3], out[4] = zeta, zeta_t, zeta_y, zeta_yt, v_y
    out[5], out[6] = zeta_tt, v_y_t


@njit(cache=True, error_model='numpy')
def wave_at(y, t, omega, k, amp, phase, cache, out):
    """ζ, ∂ζ/∂t, ∂ζ/∂y, ∂²ζ/∂y∂t, the surface particle velocity v_y, ∂²ζ/∂t² and ∂v_y/∂t
    at (y, t) into out[0:7]: ζ = Σ a cos(ωt + k_y y + ε) (MODEL.md §12.2 at x = 0).

    ``k`` holds the y-wavenumbers ``k_i sin θ_i``, optionally followed by the projections
    ``sin θ_i`` of the orbital velocity on y (WaveField.kernel_wavenumbers); without them
    (length N) every component is a beam sea's, sin θ = 1.

    The phasors a·exp(iψ) are evaluated exactly at the nearest point of a fixed (t, y)
    grid (WAVE_REF_DT_S, WAVE_REF_DY_M) and carried to (y, t) by an 8th-order Taylor series of
    exp(iδ), |δ| ≲ 0.14 rad (error < 1e-13). The grid is fixed, so the result is a pure function of
    (y, t) — independent of call history — at a tenth of the cost of cos/sin per component.
    The carried phasors are formed in one loop (independent per component, so the
    compiler can use SIMD) and summed in a second, in component order.
    """
    n = omega.size
    t_ref = math.floor(t / WAVE_REF_DT_S + 0.5) * WAVE_REF_DT_S
    y_ref = math.floor(y / WAVE_REF_DY_M + 0.5) * WAVE_REF_DY_M
    kw = cache[3 + 4 * n:3 + 5 * n]
    ww = cache[3 + 5 * n:3 + 6 * n]
    ws = cache[6 + 8 * n:6 + 9 * n]
    wws = cache[6 + 9 * n:6 + 10 * n]
    if cache[2] < 0.5:          # first use: the products the sums need (the same bits as inline)
        projected = k.size >= 2 * n
        for i in range(n):
            kw[i] = k[i] * omega[i]
            ww[i] = omega[i] * omega[i]
            s_y = k[n + i] if projected else 1.0     # x 1.0 is exact: a beam sea keeps its bits
            ws[i] = omega[i] * s_y
            wws[i] = ww[i] * s_y
    if cache[2] < 0.5 or cache[0] != t_ref or cache[1] != y_ref:
        # the grid point before is kept in a second slot: a dry stride's skipped step
        # start comes back to it after the stride's last stage (integrator.advance)
        other = 3 + 6 * n
        hit = cache[other + 2] > 0.5 and cache[other] == t_ref and cache[other + 1] == y_ref
        for i in range(3):
            cache[i], cache[other + i] = cache[other + i], cache[i]
        for i in range(3, 3 + 2 * n):
            cache[i], cache[other + i] = cache[other + i], cache[i]
        if not hit:
            for i in range(n):
                psi = omega[i] * t_ref + k[i] * y_ref + phase[i]
                cache[3 + i] = amp[i] * math.cos(psi)
                cache[3 + n + i] = amp[i] * math.sin(psi)
            cache[0], cache[1], cache[2] = t_ref, y_ref, 1.0
    dt = t - t_ref
    dy = y - y_ref
    ref_re = cache[3:3 + n]
    ref_im = cache[3 + n:3 + 2 * n]
    carried_re = cache[3 + 2 * n:3 + 3 * n]
    carried_im = cache[3 + 3 * n:3 + 4 * n]
    for i in range(n):
        d = omega[i] * dt + k[i] * dy
        d2 = d * d
        c = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0 - d2 / 40320.0)))
        s = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 / 5040.0)))
        zr = ref_re[i]
        zi = ref_im[i]
        carried_re[i] = zr * c - zi * s
        carried_im[i] = zr * s + zi * c
    if k.size > 2 * n:
        near_field_sums(y, omega, k, carried_re, carried_im, out)
        return
    zeta = 0.0
    zeta_t = 0.0
    zeta_y = 0.0
    zeta_yt = 0.0
    v_y = 0.0
    zeta_tt = 0.0
    v_y_t = 0.0
    for i in range(n):
        re = carried_re[i]
        im = carried_im[i]
        zeta += re
        zeta_t -= omega[i] * im
        zeta_y -= k[i] * im
        zeta_yt -= kw[i] * re
        v_y -= ws[i] * re
        zeta_tt -= ww[i] * re
        v_y_t += wws[i] * im
    out[0], out[1], out[2], out[3], out[4] = zeta, zeta_t, zeta_y, zeta_yt, v_y
    out[5], out[6] = zeta_tt, v_y_t


@njit(cache=True, error_model='numpy', inline='always')
def body_point(b_y, b_z, p, w, f, o):
    """Position, velocity, acceleration (y, z each) of a hull-fixed point into w[o:o + 6],
    from the FPSO motion at w[f:f + 9]."""
    roll, roll_rate, roll_acc = w[f + 2], w[f + 5], w[f + 8]
    c, s = math.cos(roll), math.sin(roll)
    rb_y, rb_z = c * b_y - s * b_z, s * b_y + c * b_z
    drb_y, drb_z = -s * b_y - c * b_z, c * b_y - s * b_z
    w[o + 0] = w[f + 0] + rb_y
    w[o + 1] = p[L.P_COG_Z] + w[f + 1] + rb_z
    w[o + 2] = w[f + 3] + roll_rate * drb_y
    w[o + 3] = w[f + 4] + roll_rate * drb_z
    w[o + 4] = w[f + 6] + roll_acc * drb_y - roll_rate**2 * rb_y
    w[o + 5] = w[f + 7] + roll_acc * drb_z - roll_rate**2 * rb_z


@njit(cache=True, error_model='numpy')
def luff_geometry(p, beta):
    """Luffing-wire length from the hull sheave to the boom tip and dL/dβ (body frame)."""
    lb, hs = p[L.P_BOOM_LENGTH], p[L.P_SHEAVE_ABOVE_HINGE]
    length = math.sqrt(lb * lb - 2.0 * lb * hs * math.cos(beta) + hs * hs)
    return length, lb * hs * math.sin(beta) / length


@njit(cache=True, error_model='numpy', inline='always')
def drive_accel(speed_cmd, speed, accel_limit, tau):
    """Speed-controlled winch drive with an acceleration limit (a trapezoidal profile)."""
    a = (speed_cmd - speed) / tau
    if a > accel_limit:
        return accel_limit
    if a < -accel_limit:
        return -accel_limit
    return a


@njit(cache=True, error_model='numpy')
def tip_profile(p, tau):
    """Prescribed boom-tip travel (MODEL.md §7, v4): distance s (m) along the tip's arc,
    speed and acceleration at time tau (s) from the swing-out start, and the profile's
    duration. Speed ramps follow 10x³-15x⁴+6x⁵ (zero acceleration and jerk-limited at both
    ends) whose peak acceleration is the limit; a short travel lowers the peak speed."""
    distance = p[L.P_BOOM_LENGTH] * (p[L.P_BOOM_MAX_RAD] - p[L.P_BETA0])
    v_max, a_max = p[L.P_TIP_SPEED], p[L.P_TIP_ACCEL]
    ramp = 1.875 * v_max / a_max          # peak of d/dt(v r(t/T)) is 1.875 v/T
    if distance < v_max * ramp:
        v_max = math.sqrt(distance * a_max / 1.875)
        ramp = 1.875 * v_max / a_max
    cruise = (distance - v_max * ramp) / v_max
    total = 2.0 * ramp + cruise
    if tau <= 0.0:
        return 0.0, 0.0, 0.0, total
    if tau >= total:
        return distance, 0.0, 0.0, total
    if tau < ramp:
        x = tau / ramp
        return (v_max * ramp * x**4 * (2.5 - 3.0 * x + x * x),
                v_max * x**3 * (10.0 - 15.0 * x + 6.0 * x * x),
                v_max / ramp * 30.0 * x * x * (1.0 - x)**2, total)
    if tau <= ramp + cruise:
        return 0.5 * v_max * ramp + v_max * (tau - ramp), v_max, 0.0, total
    x = (total - tau) / ramp
    return (distance - v_max * ramp * x**4 * (2.5 - 3.0 * x + x * x),
            v_max * x**3 * (10.0 - 15.0 * x + 6.0 * x * x),
            -v_max / ramp * 30.0 * x * x * (1.0 - x)**2, total)


@njit(cache=True, error_model='numpy')
def luff_unstretched_static_m(p, beta_rad):
    """Unstretched luffing-tackle length u that holds a still boom at β with the craft
    hanging from its tip, FPSO upright: tension T from the moment balance about the hinge,
    and u = L - T/K(u) with K(u) = 1/(1/k_base + u/(n EA)) solved in closed form,
    u = (L - T/k_base) / (1 + T/(n EA))."""
    total = p[L.P_BOOM_MASS] + p[L.P_CRAFT_MASS] + p[L.P_HOOK_MASS]
    length, dlength = luff_geometry(p, beta_rad)
    tension = total * p[L.P_GRAVITY] * p[L.P_BOOM_LENGTH] * math.sin(beta_rad) / dlength
    return (length - tension / p[L.P_LUFF_BASE_STIFFNESS]) / (
        1.0 + tension / (p[L.P_LUFF_PARTS] * p[L.P_AXIAL_STIFFNESS]))


@njit(cache=True, error_model='numpy')
def luff_unstretched_m(p, ctl, t):
    """The prescribed luffing-tackle length and its rate: the static length for the boom
    angle a rigid boom would have on the tip profile (MODEL.md §7, v4)."""
    if ctl[L.C_SWING_ACTIVE] < 0.5:
        return luff_unstretched_static_m(p, p[L.P_BETA0]), 0.0
    if p[L.P_OPERATION] > 0.5 and not math.isnan(ctl[L.C_T_LUFF_IN]):
        # a recovery's stowing (MODEL.md §13.1 step 5): the swing-out's profile reversed in
        # time, from β_max (before its start) back to β0 (after its end)
        _, _, _, duration = tip_profile(p, 0.0)
        s_tip, v_tip, _, _ = tip_profile(p, duration - (t - ctl[L.C_T_LUFF_IN]))
        v_tip = -v_tip
    else:
        s_tip, v_tip, _, _ = tip_profile(p, t - ctl[L.C_T_SWING])
    beta = p[L.P_BETA0] + s_tip / p[L.P_BOOM_LENGTH]
    h = 1e-5
    slope = (luff_unstretched_static_m(p, beta + h) - luff_unstretched_static_m(p, beta - h)) / (2.0 * h)
    return luff_unstretched_static_m(p, beta), slope * v_tip / p[L.P_BOOM_LENGTH]


LUFF_TABLE_STAGES = 3   # rows per step in a luff table: the RK4 stage times t, t + dt/2, t + dt


@njit(cache=True, error_model='numpy')
def luff_table(p, run_start_s, winch_start_s):
    """The prescribed luffing-tackle length and rate (:func:`luff_unstretched_m`) at every
    time the integrator will ask for them on the tip profile, for runs of one start: a
    concept ensemble shares them (the same parameters, the same swing-out start), so they
    are computed once instead of once per run. Row 0: the swing-out start t_swing, the
    first tabulated step's time and the number of steps; then per step (t = run_start +
    k dt, exactly as the integrator forms it) one row [t_stage, length, rate] for each
    stage time t, t + dt/2, t + dt. :func:`luff_unstretched_cached` answers from it only
    where the swing-out start and the time match to the bit, so it changes nothing."""
    dt = p[L.P_DT]
    k = 0.0                 # the step whose start begins the swing-out (integrator.sequence_update)
    while run_start_s + k * dt < winch_start_s - 1e-9:
        k += 1.0
    t_swing = run_start_s + k * dt
    _, _, _, duration = tip_profile(p, 0.0)
    n = int(duration / dt) + 2
    table = np.empty((1 + LUFF_TABLE_STAGES * n, 3))
    table[0, 0], table[0, 1], table[0, 2] = t_swing, t_swing, n
    ctl = np.zeros(L.N_CONTROL)
    ctl[L.C_SWING_ACTIVE], ctl[L.C_T_SWING] = 1.0, t_swing
    for i in range(n):
        t = run_start_s + (k + i) * dt
        for stage in range(LUFF_TABLE_STAGES):
            ts = t if stage == 0 else (t + 0.5 * dt if stage == 1 else t + dt)
            row = 1 + LUFF_TABLE_STAGES * i + stage
            table[row, 0] = ts
            table[row, 1], table[row, 2] = luff_unstretched_m(p, ctl, ts)
    return table


@njit(cache=True, error_model='numpy')
def no_luff_table():
    """A luff table that matches no run (a single run, or not the concept)."""
    return np.full((1, 3), np.nan)


@njit(cache=True, error_model='numpy', inline='always')
def luff_from_table(table, t_swing, t, dt):
    """Row of ``table`` (:func:`luff_table`) for stage time t of a swing-out that began at
    t_swing, or -1."""
    if table.shape[0] < 2 or table[0, 0] != t_swing:
        return -1
    n = int(table[0, 2])
    i = int((t - table[0, 1]) / dt)
    for step in range(max(i - 1, 0), min(i + 2, n)):
        for stage in range(LUFF_TABLE_STAGES):
            row = 1 + LUFF_TABLE_STAGES * step + stage
            if table[row, 0] == t:
                return row
    return -1


@njit(cache=True, error_model='numpy', inline='always')
def luff_unstretched_cached(p, ctl, t, work, table):
    """:func:`luff_unstretched_m` with a one-entry cache in ``work``: before the swing-out
    and after the tip profile ends the prescribed length is constant, and within it the
    RK4 midpoint stages share their time, so most calls are answered from the cache, the
    others from the ensemble's shared ``table`` where it has the time (the very values the
    function returns, so nothing changes)."""
    kind = 3.0                      # on the tip profile: keyed by t
    if ctl[L.C_SWING_ACTIVE] < 0.5:
        kind = 1.0                  # secured: the static length at β0
    else:
        if work[W_TIP_DURATION_SET] < 0.5:
            _, _, _, work[W_TIP_DURATION] = tip_profile(p, 0.0)
            work[W_TIP_DURATION_SET] = 1.0
        if t - ctl[L.C_T_SWING] >= work[W_TIP_DURATION]:
            kind = 2.0              # at β_max: constant from here on
        if p[L.P_OPERATION] > 0.5 and t >= ctl[L.C_T_LUFF_IN]:   # (False while NaN)
            # a recovery's luff-in, keyed by t; after it, at β0: constant
            kind = 4.0 if t - ctl[L.C_T_LUFF_IN] < work[W_TIP_DURATION] else 5.0
    keyed = kind == 3.0 or kind == 4.0
    if work[W_LUFF_KIND] == kind and (not keyed or work[W_LUFF_KEY] == t):
        return work[W_LUFF_LENGTH], work[W_LUFF_RATE]
    row = luff_from_table(table, ctl[L.C_T_SWING], t, p[L.P_DT]) if kind == 3.0 else -1
    if row >= 0:
        length, rate = table[row, 1], table[row, 2]
    else:
        length, rate = luff_unstretched_m(p, ctl, t)
    work[W_LUFF_KIND], work[W_LUFF_KEY] = kind, t
    work[W_LUFF_LENGTH], work[W_LUFF_RATE] = length, rate
    return length, rate


@njit(cache=True, error_model='numpy')
def solve_small(a, b, n_skip, x):
    """Solve a x = b in place (4x4, SPD) by Gaussian elimination, skipping the first n_skip
    rows (the frozen boom angle of the conventional davit). ``a`` and ``b`` are overwritten."""
    n = 4
    for i in range(n_skip):
        b[i] = 0.0
        x[i] = 0.0
    for col in range(n_skip, n):
        pivot = a[col, col]
        for row in range(col + 1, n):
            f = a[row, col] / pivot
            for k in range(col, n):
                a[row, k] -= f * a[col, k]
            b[row] -= f * b[col]
    for row in range(n - 1, n_skip - 1, -1):
        acc = b[row]
        for k in range(row + 1, n):
            acc -= a[row, k] * x[k]
        x[row] = acc / a[row, row]


@njit(cache=True, error_model='numpy', inline='always')
def solve_small_flat(w, a0, b0, x0, n_skip):
    """:func:`solve_small` on a row-major 4x4 matrix at ``w[a0:a0 + 16]``, right-hand side
    ``w[b0:b0 + 4]`` and solution ``w[x0:x0 + 4]`` (the same operations in the same order:
    the same bits), without making array views in the hot loop."""
    n = 4
    for i in range(n_skip):
        w[b0 + i] = 0.0
        w[x0 + i] = 0.0
    for col in range(n_skip, n):
        pivot = w[a0 + 4 * col + col]
        for row in range(col + 1, n):
            f = w[a0 + 4 * row + col] / pivot
            for k in range(col, n):
                w[a0 + 4 * row + k] -= f * w[a0 + 4 * col + k]
            w[b0 + row] -= f * w[b0 + col]
    for row in range(n - 1, n_skip - 1, -1):
        acc = w[b0 + row]
        for k in range(row + 1, n):
            acc -= w[a0 + 4 * row + k] * w[x0 + k]
        w[x0 + row] = acc / w[a0 + 4 * row + row]


WORK_SIZE = 164   # scratch floats rhs needs (views, no allocation per call)

# The wave gate's memory inside ``work`` (see :func:`wave_may_reach`). ``work`` starts as
# zeros, which means: gate off, sums not yet taken, no anchor.
W_GATE_ON = 80          # 1: rhs may skip the wave sum where the wave provably cannot reach the keel
W_SUMS_READY = 81
W_SUM_A = 82            # Σ|a_i| (m)
W_SUM_AK = 83           # Σ|a_i| k_i (the steepest possible slope)
W_SUM_AW = 84           # Σ|a_i| ω_i (m/s, the fastest possible rise)
W_SUM_AWW = 85          # Σ|a_i| ω_i² (m/s²)
W_SUM_AKW = 86          # Σ|a_i| k_i ω_i (1/s)
W_SUM_AKK = 87          # Σ|a_i| k_i² (1/m)
W_ANCHOR_SET = 88       # 1 once the wave has been evaluated at the anchor below
W_ANCHOR_Y = 89         # m
W_ANCHOR_T = 90         # s, model time
W_ANCHOR_ZETA = 91      # ζ, ∂ζ/∂t and ∂ζ/∂y at the anchor
W_ANCHOR_ZETA_T = 92
W_ANCHOR_ZETA_Y = 93
W_LUFF_KEY = 94         # the prescribed luffing-tackle length's cache (luff_unstretched_cached)
W_LUFF_KIND = 95
W_LUFF_LENGTH = 96
W_LUFF_RATE = 97
W_JOINT_DAMPING = 98    # c_θ, a constant of the run (0 until first needed)
FP, BS, PA = 0, 9, 72                    # FPSO motion, base point, painter anchor inside work
JL, JC, MM, QQ, QDD = 24, 32, 48, 64, 68   # J_l, J_c, M, Q, q̈ inside work
W_MOTION_COEF = 100     # interpolate_motion's interval cache (MOTION_COEF_SIZE floats)
# Constants of the force laws kept while their input does not change (1 in the flag once
# set); each is the very value the law would compute, so nothing changes.
W_WIRE_SET = 120        # fall wire: forces.wire_law_constants for the unstretched length W_WIRE_KEY
W_WIRE_KEY = 121
W_WIRE_K_STIFF = 122
W_WIRE_U_KINK = 123
W_WIRE_K_SOFT = 124
W_WIRE_DAMPING = 125
W_LUFF_LAW_SET = 126    # luffing tackle: forces.luff_constants for the unstretched length W_LUFF_LAW_KEY
W_LUFF_LAW_KEY = 127
W_LUFF_K = 128
W_LUFF_C = 129
W_TIP_DURATION_SET = 130   # the tip profile's duration (s), a constant of the parameters
W_TIP_DURATION = 131
# Inputs that depend on the time alone (the FPSO motion, the nock's or hinge's kinematics,
# the gust speed), kept for the time W_TIME_KEY: RK4's two midpoint stages share their
# time, and a step's last stage usually has the next step's time to the bit.
W_TIME_SET = 132
W_TIME_KEY = 133
W_WIND_SPEED = 134      # m/s, after the start-up ramp
TB = 135                # the base point's hull-fixed kinematics (6 floats; BS adds the boom)
W_SHELL_OFFSET = 141    # forces.hull_shell_terms at that time
W_SHELL_SLOPE = 142
# A second slot of the same inputs for the time before (W_TIME2_KEY): a stride's skipped
# step starts come back to its stages' times (integrator.advance), so two slots answer them
TIME_SLOT = ((FP, 9), (W_WIND_SPEED, 9))   # (start, length) of the time inputs in work
W_TIME2_SET = 144
W_TIME2_KEY = 145
W_TIME2 = 146           # 18 floats: the FP block, then W_WIND_SPEED .. W_SHELL_SLOPE


@njit(cache=True, error_model='numpy', inline='always')
def assemble_mass_and_forces(work, n_skip, m_l, g, ab_l_y, ab_l_z, f_c_y, m_cy, ab_c_y, f_c_z, m_cz, ab_c_z):
    """M = Σ m_k J_kᵀ J_k and Q = Σ J_kᵀ (F_k - m_k ā_k) of the hook and craft (rows and
    columns from ``n_skip``) into work[MM:MM + 16] and work[QQ:QQ + 4]; the boom's, the
    wire's and the rotary terms are added by the caller."""
    work[QQ + 0] = 0.0
    for i in range(n_skip, 4):
        work[QQ + i] = work[JL + 0 + i] * (-m_l * ab_l_y) + work[JL + 4 + i] * (-m_l * g - m_l * ab_l_z) \
            + work[JC + 0 + i] * (f_c_y - m_cy * ab_c_y) + work[JC + 4 + i] * (f_c_z - m_cz * ab_c_z)
        for k in range(n_skip, 4):
            work[MM + 4 * i + k] = m_l * (work[JL + 0 + i] * work[JL + 0 + k] + work[JL + 4 + i] * work[JL + 4 + k]) \
                + m_cy * work[JC + 0 + i] * work[JC + 0 + k] + m_cz * work[JC + 4 + i] * work[JC + 4 + k]


@njit(cache=True, error_model='numpy', inline='always')
def time_inputs(t, ctl, p, times, disp, vel, acc, hint, gusts, work):
    """What the right-hand side needs of the time alone, into ``work``: the FPSO motion
    (FP), the kinematics of the nock or the boom hinge (TB) and the gust speed
    (W_WIND_SPEED), keyed by t (W_TIME_KEY)."""
    fpso_motion_at(t, ctl[L.C_RAMP_ON], p, times, disp, vel, acc, hint, work, W_MOTION_COEF, FP)
    if p[L.P_DESIGN_CONCEPT] > 0.5:
        body_point(p[L.P_HINGE_BY], p[L.P_HINGE_BZ], p, work, FP, TB)
    else:
        body_point(p[L.P_NOCK_BY], p[L.P_NOCK_BZ], p, work, FP, TB)
    # wind: gusts at fixed intervals of model time, linearly interpolated
    model_t = t + p[L.P_TIME_ORIGIN]
    gi = model_t / p[L.P_GUST_INTERVAL] - p[L.P_GUST_FIRST_INDEX]
    i0 = int(math.floor(gi))
    if i0 >= gusts.size - 1:
        wind_speed = gusts[gusts.size - 1]
    elif i0 < 0:
        wind_speed = gusts[0]
    else:
        frac = gi - i0
        wind_speed = gusts[i0] * (1.0 - frac) + gusts[i0 + 1] * frac
    if ctl[L.C_RAMP_ON] > 0.5:
        wind_ramp, _, _ = smooth_ramp(model_t, p[L.P_RAMP_S])
        wind_speed *= wind_ramp
    work[W_WIND_SPEED] = wind_speed
    work[W_SHELL_OFFSET], work[W_SHELL_SLOPE] = hull_shell_terms(p, work[FP + 0], work[FP + 2])
    work[W_TIME_KEY], work[W_TIME_SET] = t, 1.0


@njit(cache=True, error_model='numpy', inline='always')
def swap_time_slots(work):
    """Exchange the time inputs (and their key) with the second slot's."""
    j = W_TIME2
    for start, length in TIME_SLOT:
        for i in range(start, start + length):
            work[i], work[j] = work[j], work[i]
            j += 1
    work[W_TIME_KEY], work[W_TIME2_KEY] = work[W_TIME2_KEY], work[W_TIME_KEY]
    work[W_TIME_SET], work[W_TIME2_SET] = work[W_TIME2_SET], work[W_TIME_SET]


@njit(cache=True, error_model='numpy', inline='always')
def wave_may_reach(keel_z, y, t, omega, k, amp, work):
    """False only when the wave surface is provably below ``keel_z`` at (y, t), so that the
    wave sum can be skipped without changing any force (the craft is dry either way).

    The proof is a bound on ζ(y, t) = Σ a_i cos(ψ_i + δ_i), δ_i = ω_i τ + k_i η, from the
    last point where the wave was evaluated (the anchor: ζ_a, ζ_t, ζ_y at (y_a, t_a);
    τ = t - t_a, η = y - y_a). Each term differs from its anchor value by at most |a_i||δ_i|
    (first order) and from its tangent by at most |a_i| δ_i²/2 (cos'' is bounded by 1), so

        ζ ≤ ζ_a + Σ|a| ω |τ| + Σ|a| k |η|
        ζ ≤ ζ_a + ζ_t τ + ζ_y η + ½ (Σ|a|ω² τ² + 2 Σ|a|kω |τ||η| + Σ|a|k² η²)
        ζ ≤ Σ|a|

    and the smallest of the three is used. The margin covers the rounding of the evaluated
    sums, including the phase ω t at wall-clock times (~1e-6 rad at t ~ 1e9 s). The
    anchor depends on the call history; the answer (the forces) does not, because a skip
    happens only where the evaluated wave would give a dry craft too."""
    wave_bound_sums(omega, k, amp, work)
    bound = work[W_SUM_A]
    if work[W_ANCHOR_SET] > 0.5:
        tau = t - work[W_ANCHOR_T]
        eta = y - work[W_ANCHOR_Y]
        bound = wave_bound_near(work[W_ANCHOR_ZETA], work[W_ANCHOR_ZETA_T] * tau,
                                work[W_ANCHOR_ZETA_Y] * eta, abs(tau), abs(eta), work)
    return keel_z < bound + wave_bound_margin(y, t, work)


@njit(cache=True, error_model='numpy', inline='always')
def wave_bound_sums(omega, k, amp, work):
    """The realisation's sums Σ|a|, Σ|a|k, Σ|a|ω, Σ|a|ω², Σ|a|kω, Σ|a|k² into work (once).

    With the hull's near field (``k`` longer than 2N: equations.near_field_sums) a component's
    elevation is |L| ≤ g_i times the incident one and its y-rate at most a (g_i |k_y| + max|L'|):
    the sums take a_i g_i and |k_y| + max|L'|/g_i (the last 2N entries of ``k``, vessel/near_field),
    and the second-order sums a huge value, so that only the hard and the first-order bounds act
    (L is piecewise linear in y: its slope jumps at the tabulated distances)."""
    if work[W_SUMS_READY] < 0.5:
        n = omega.size
        near = k.size > 2 * n
        s_a = s_ak = s_aw = s_aww = s_akw = s_akk = 0.0
        for i in range(n):
            a = abs(amp[i])
            k_abs = abs(k[i])      # k_y = k sin θ is negative for a sea from the far side
            if near:
                a *= k[k.size - 2 * n + i]
                k_abs += k[k.size - n + i]
            s_a += a
            s_ak += a * k_abs
            s_aw += a * omega[i]
            s_aww += a * omega[i] * omega[i]
            s_akw += a * k_abs * omega[i]
            s_akk += a * k_abs * k_abs
        if near:
            s_aww = s_akw = s_akk = 1e300
        work[W_SUM_A], work[W_SUM_AK], work[W_SUM_AW] = s_a, s_ak, s_aw
        work[W_SUM_AWW], work[W_SUM_AKW], work[W_SUM_AKK] = s_aww, s_akw, s_akk
        work[W_SUMS_READY] = 1.0


@njit(cache=True, error_model='numpy', inline='always')
def wave_bound_margin(y, t, work):
    """Rounding allowance of the bounds below, including the phase ω t at wall-clock times."""
    return 1e-6 + 1e-14 * (work[W_SUM_AW] * abs(t) + work[W_SUM_AK] * abs(y) + 10.0 * work[W_SUM_A])


@njit(cache=True, error_model='numpy', inline='always')
def wave_bound_near(zeta_a, rise_t, rise_y, tau_abs, eta_abs, work):
    """Upper bound on ζ at a distance (τ, η) from an anchor where ζ = ``zeta_a``
    (:func:`wave_may_reach`): ``rise_t`` and ``rise_y`` bound the tangent terms ζ_t τ and
    ζ_y η, ``tau_abs`` and ``eta_abs`` bound |τ| and |η| (:func:`wave_bound_sums` first)."""
    first = zeta_a + work[W_SUM_AW] * tau_abs + work[W_SUM_AK] * eta_abs
    second = zeta_a + rise_t + rise_y + 0.5 * (work[W_SUM_AWW] * tau_abs * tau_abs
                                              + 2.0 * work[W_SUM_AKW] * tau_abs * eta_abs
                                              + work[W_SUM_AKK] * eta_abs * eta_abs)
    return min(work[W_SUM_A], first, second)


@njit(cache=True, error_model='numpy', inline='always')
def anchor_wave(y, t, wave, work):
    """Remember the wave just evaluated at (y, t) as the gate's anchor."""
    work[W_ANCHOR_Y], work[W_ANCHOR_T] = y, t
    work[W_ANCHOR_ZETA], work[W_ANCHOR_ZETA_T], work[W_ANCHOR_ZETA_Y] = wave[0], wave[1], wave[2]
    work[W_ANCHOR_SET] = 1.0


@njit(cache=True, error_model='numpy')
def rhs(t, x, ctl, p, times, disp, vel, acc, hint, w_omega, w_k, w_amp, w_phase, gusts,
        luff_tab, wave_cache, work, dx, diag):
    """State derivative ``dx`` and diagnostics ``diag`` at kernel time t (both written in
    place; model time is t + time_origin). ``work`` (WORK_SIZE floats) and ``wave_cache``
    are scratch owned by the caller; ``luff_tab``: :func:`luff_table` or :func:`no_luff_table`."""
    g = p[L.P_GRAVITY]
    m_c, m_l = p[L.P_CRAFT_MASS], p[L.P_HOOK_MASS]
    l_rc = p[L.P_HOOK_TO_COG]
    concept = p[L.P_DESIGN_CONCEPT] > 0.5
    released = ctl[L.C_RELEASED] > 0.5
    model_t = t + p[L.P_TIME_ORIGIN]

    if work[W_TIME_SET] < 0.5 or work[W_TIME_KEY] != t:
        if work[W_TIME2_SET] > 0.5 and work[W_TIME2_KEY] == t:
            swap_time_slots(work)           # the same values, kept from their time
        else:
            if work[W_TIME_SET] > 0.5:
                swap_time_slots(work)       # keep the current time's in the second slot
            time_inputs(t, ctl, p, times, disp, vel, acc, hint, gusts, work)
    for i in range(6):
        work[BS + i] = work[TB + i]

    beta, u, phi, theta = x[L.X_BETA], x[L.X_U], x[L.X_PHI], x[L.X_THETA]
    beta_d, u_d, phi_d, theta_d = x[L.X_BETA_DOT], x[L.X_U_DOT], x[L.X_PHI_DOT], x[L.X_THETA_DOT]
    s, s_d = x[L.X_S], x[L.X_S_DOT]

    # ---- base point: the nock, or the boom tip (concept) --------------------------------
    jb0 = 0.0                 # ∂r_b/∂β
    jb1 = 0.0
    luff_t = 0.0
    q_beta_luff = 0.0
    if concept:
        gamma = beta - work[FP + 2]
        gamma_d = beta_d - work[FP + 5]
        cg, sg = math.cos(gamma), math.sin(gamma)
        lb = p[L.P_BOOM_LENGTH]
        jb0, jb1 = lb * cg, -lb * sg
        work[BS + 0] += lb * sg
        work[BS + 1] += lb * cg
        work[BS + 2] += lb * gamma_d * cg
        work[BS + 3] += -lb * gamma_d * sg
        # ā_b: the hinge acceleration, -l_b η̈4 (cos γ, -sin γ), centripetal -l_b γ̇² (sin γ, cos γ)
        work[BS + 4] += -lb * work[FP + 8] * cg - lb * gamma_d**2 * sg
        work[BS + 5] += lb * work[FP + 8] * sg - lb * gamma_d**2 * cg
        luff_len, dluff = luff_geometry(p, beta)
        luff_unstretched, luff_rate = luff_unstretched_cached(p, ctl, t, work, luff_tab)   # prescribed (v4)
        if work[W_LUFF_LAW_SET] < 0.5 or work[W_LUFF_LAW_KEY] != luff_unstretched:
            work[W_LUFF_K], work[W_LUFF_C] = luff_constants(p, luff_unstretched)
            work[W_LUFF_LAW_KEY], work[W_LUFF_LAW_SET] = luff_unstretched, 1.0
        luff_t = luff_tension_from(luff_len - luff_unstretched, dluff * beta_d - luff_rate,
                                   work[W_LUFF_K], work[W_LUFF_C])
        q_beta_luff = -luff_t * dluff + boom_stop_moment_n_m(p, beta, beta_d)

    # ---- fall wire ----------------------------------------------------------------------
    unstretched = p[L.P_INITIAL_LENGTH] + s
    length = unstretched + u
    tension = 0.0
    if not released:
        if work[W_WIRE_SET] < 0.5 or work[W_WIRE_KEY] != unstretched:
            k_stiff, u_kink, k_soft, damping = wire_law_constants(p, unstretched)
            work[W_WIRE_K_STIFF], work[W_WIRE_U_KINK], work[W_WIRE_K_SOFT] = k_stiff, u_kink, k_soft
            work[W_WIRE_DAMPING], work[W_WIRE_KEY], work[W_WIRE_SET] = damping, unstretched, 1.0
        tension = wire_tension_from(p, u, u_d, work[W_WIRE_K_STIFF], work[W_WIRE_U_KINK],
                                    work[W_WIRE_K_SOFT], work[W_WIRE_DAMPING])
    # winch drive: s̈ from its speed command (the pay-out profile or the tension controller)
    s_dd = drive_accel(ctl[L.C_FALL_SPEED_CMD], s_d, ctl[L.C_FALL_ACCEL_LIMIT], p[L.P_DRIVE_TAU])
    length_d = s_d + u_d

    e_phi_y, e_phi_z = math.sin(phi), -math.cos(phi)
    n_phi_y, n_phi_z = math.cos(phi), math.sin(phi)
    e_th_y, e_th_z = math.sin(theta), -math.cos(theta)
    n_th_y, n_th_z = math.cos(theta), math.sin(theta)

    # hook: r_l = r_b + L e(φ)
    hook_y = work[BS + 0] + length * e_phi_y
    hook_z = work[BS + 1] + length * e_phi_z
    hook_vy = work[BS + 2] + length_d * e_phi_y + length * phi_d * n_phi_y
    hook_vz = work[BS + 3] + length_d * e_phi_z + length * phi_d * n_phi_z
    ab_l_y = work[BS + 4] + s_dd * e_phi_y + 2.0 * length_d * phi_d * n_phi_y - length * phi_d**2 * e_phi_y
    ab_l_z = work[BS + 5] + s_dd * e_phi_z + 2.0 * length_d * phi_d * n_phi_z - length * phi_d**2 * e_phi_z
    # craft CoG: r_c = r_l + l_rc e(θ)
    craft_y = hook_y + l_rc * e_th_y
    craft_z = hook_z + l_rc * e_th_z
    craft_vy = hook_vy + l_rc * theta_d * n_th_y
    craft_vz = hook_vz + l_rc * theta_d * n_th_z
    ab_c_y = ab_l_y - l_rc * theta_d**2 * e_th_y
    ab_c_z = ab_l_z - l_rc * theta_d**2 * e_th_z

    # Jacobians (columns β, u, φ, θ)
    # (rows y, z of J_l at work[JL:JL + 8] and of J_c at work[JC:JC + 8], row-major 2x4)
    work[JL + 0], work[JL + 4] = jb0, jb1
    work[JL + 1], work[JL + 5] = e_phi_y, e_phi_z
    work[JL + 2], work[JL + 6] = length * n_phi_y, length * n_phi_z
    work[JL + 3], work[JL + 7] = 0.0, 0.0
    for c in range(3):
        work[JC + c] = work[JL + c]
        work[JC + 4 + c] = work[JL + 4 + c]
    work[JC + 3], work[JC + 7] = l_rc * n_th_y, l_rc * n_th_z

    # ---- external forces on the craft CoG ----------------------------------------------
    keel_z = craft_z - p[L.P_COG_ABOVE_KEEL]
    zeta = zeta_t = slope = slope_t = water_vy = zeta_tt = water_ay = 0.0
    # The wave at the craft only where it can touch it: above P_WAVE_BOUND it is never
    # evaluated (the diagnostics then report ζ = 0), and with the gate on (the integrator's
    # stages that feed no output) not where wave_may_reach proves the keel clear of it.
    # Either way a skipped wave means a dry craft, exactly as the evaluated one would give.
    wet_possible = False
    if keel_z < p[L.P_WAVE_BOUND] + 1e-6:
        if work[W_GATE_ON] < 0.5 or wave_may_reach(keel_z, craft_y, model_t, w_omega, w_k, w_amp, work):
            wave = work[17:24]      # (a view only here: a dry step makes none)
            wave_at(craft_y, model_t, w_omega, w_k, w_amp, w_phase, wave_cache, wave)
            anchor_wave(craft_y, model_t, wave, work)
            wet_possible = True
            zeta, zeta_t, slope, slope_t, water_vy = wave[0], wave[1], wave[2], wave[3], wave[4]
            zeta_tt, water_ay = wave[5], wave[6]
    draft = 0.0
    submerged = False
    if wet_possible:
        draft = zeta - keel_z
        if draft < 0.0:
            draft = 0.0
        elif draft > p[L.P_CRAFT_HEIGHT]:
            draft = p[L.P_CRAFT_HEIGHT]
            submerged = True
    heel_rel = theta            # a dry craft: slope 0, θ - atan(0) is θ
    heel_rel_rate = theta_d
    if wet_possible:
        heel_rel = theta - math.atan(slope)
        heel_rel_rate = theta_d - slope_t / (1.0 + slope * slope)
    v_normal = craft_vz - zeta_t
    hydro0 = hydro1 = hydro2 = hydro3 = hydro4 = 0.0
    if draft > 0.0:
        hydro = work[40:45]
        for i in range(5):
            hydro[i] = 0.0
        hydrostatics_and_hydrodynamics(p, draft, v_normal, craft_vy - water_vy,
                                       heel_rel, heel_rel_rate, hydro)
        hydro0, hydro1, hydro2, hydro3, hydro4 = hydro[0], hydro[1], hydro[2], hydro[3], hydro[4]
    # added mass (MODEL.md §6, v4): on the mass matrix, relative to the water particle
    a_z, a_z_slope, a_y = added_mass_kg(p, draft)
    if submerged:
        a_z_slope = 0.0
    f_rate = 0.0            # the rate-of-change term of the momentum / Lagrangian forms
    mode = p[L.P_ADDED_MASS_MODE]
    if a_z_slope > 0.0 and mode > 1.5:
        a_z_rate = a_z_slope * (zeta_t + slope * craft_vy - craft_vz)   # ȧ = a'(d) ḋ
        if mode < 2.5:
            if a_z_rate > 0.0:   # momentum form: on entry only (a leaving body sheds no momentum here)
                f_rate = -a_z_rate * v_normal
        else:
            f_rate = -0.5 * a_z_rate * v_normal
    exposed = 1.0          # a dry keel: the whole side is in the wind
    if wet_possible:
        exposed = (keel_z + p[L.P_CRAFT_HEIGHT] - zeta) / p[L.P_CRAFT_HEIGHT]
        exposed = min(max(exposed, 0.0), 1.0)
    f_wind = p[L.P_WIND_FORCE_FACTOR] * wind_force_y_n(p, p[L.P_WIND_Y] * work[W_WIND_SPEED], craft_vy, exposed)
    # hull contact (both designs, MODEL.md §5, §7)
    shell_y = hull_shell_y_from(p, work[W_SHELL_OFFSET], work[W_SHELL_SLOPE], work[FP + 1], craft_z)
    clearance = craft_y - 0.5 * p[L.P_CRAFT_BEAM] - shell_y
    indentation = -clearance
    f_contact = 0.0
    if indentation > 0.0:
        shell_vy = hull_shell_y_rate_m_s(p, work[FP + 3], work[FP + 1], work[FP + 4], work[FP + 2], work[FP + 5],
                                         craft_z, craft_vz)
        f_contact = fender_force_n(p, indentation, shell_vy - craft_vy)
    # painter line (option): its transverse component, until the hook is released
    painter_t = 0.0
    painter_len = 0.0
    f_painter = 0.0
    if p[L.P_PAINTER_ON] > 0.5:
        body_point(p[L.P_PAINTER_BY], p[L.P_PAINTER_BZ], p, work, FP, PA)
        dy, dz = work[PA + 0] - craft_y, work[PA + 1] - craft_z
        dxf = p[L.P_PAINTER_FORWARD] - 0.5 * p[L.P_CRAFT_LENGTH]   # bow to the anchor, along x
        painter_len = math.sqrt(dxf * dxf + dy * dy + dz * dz)
        if not released:
            if math.isnan(ctl[L.C_PAINTER_LENGTH0]):
                painter_t = p[L.P_PAINTER_PRETENSION]
            else:
                painter_t = painter_tension_n(p, painter_len, ctl[L.C_PAINTER_LENGTH0])
            f_painter = painter_t * dy / painter_len
    # sail-away after release (MODEL.md §5 step 5): thrust builds up over sail_build_up
    f_sail = 0.0
    if released:
        f_sail = p[L.P_SAIL_THRUST] * min((t - ctl[L.C_T_RELEASE]) / p[L.P_SAIL_BUILD_UP], 1.0)

    f_c_y = f_wind + f_contact + hydro2 + f_painter + f_sail + a_y * water_ay
    f_c_z = -m_c * g + hydro0 + hydro1 + hydro3 + f_rate + a_z * zeta_tt

    # ---- generalised forces and mass matrix --------------------------------------------
    m_cy = m_c + a_y
    m_cz = m_c + a_z
    # The conventional davit's frozen β: its row and column unused. The two calls pass
    # n_skip as a literal so that the compiler unrolls the 4x4 loops (the same operations).
    if concept:
        assemble_mass_and_forces(work, 0, m_l, g, ab_l_y, ab_l_z, f_c_y, m_cy, ab_c_y, f_c_z, m_cz, ab_c_z)
    else:
        assemble_mass_and_forces(work, 1, m_l, g, ab_l_y, ab_l_z, f_c_y, m_cy, ab_c_y, f_c_z, m_cz, ab_c_z)
    work[MM + 15] += p[L.P_CRAFT_ROLL_INERTIA]
    work[QQ + 1] -= tension
    if tension > 0.0:   # sheave (and davit) friction on φ, hook-joint damping on θ̇ - φ̇: taut wire only
        total = m_c + m_l
        c_phi = 2.0 * (p[L.P_SWING_DAMPING_RATIO] + p[L.P_DAVIT_FRICTION_RATIO]) * total \
            * length**2 * math.sqrt(g / max(length, 1e-3))
        c_theta = work[W_JOINT_DAMPING]     # a constant of the run, computed once
        if c_theta == 0.0:
            c_theta = 2.0 * p[L.P_JOINT_DAMPING_RATIO] * math.sqrt(
                m_c * g * l_rc * (p[L.P_CRAFT_ROLL_INERTIA] + m_c * l_rc**2))
            work[W_JOINT_DAMPING] = c_theta
        work[QQ + 2] += -c_phi * phi_d + c_theta * (theta_d - phi_d)
        work[QQ + 3] += -c_theta * (theta_d - phi_d)
    work[QQ + 3] += hydro4
    if concept:
        m_b = p[L.P_BOOM_MASS]
        work[MM + 0] += m_b * (jb0 * jb0 + jb1 * jb1)
        work[QQ + 0] += jb0 * (-m_b * work[BS + 4]) + jb1 * (-m_b * g - m_b * work[BS + 5]) + q_beta_luff
    if concept:
        solve_small_flat(work, MM, QQ, QDD, 0)
    else:
        solve_small_flat(work, MM, QQ, QDD, 1)

    dx[L.X_BETA], dx[L.X_U], dx[L.X_PHI], dx[L.X_THETA] = beta_d, u_d, phi_d, theta_d
    for i in range(4):
        dx[4 + i] = work[QDD + i]
    dx[L.X_S], dx[L.X_S_DOT] = s_d, s_dd

    # craft CoG inertial acceleration r̈_c = J_c q̈ + ā_c
    craft_ay = ab_c_y
    craft_az = ab_c_z
    for i in range(4):
        craft_ay += work[JC + 0 + i] * work[QDD + i]
        craft_az += work[JC + 4 + i] * work[QDD + i]

    diag[L.D_NOCK_Y], diag[L.D_NOCK_Z] = work[BS + 0], work[BS + 1]
    diag[L.D_NOCK_VY], diag[L.D_NOCK_VZ] = work[BS + 2], work[BS + 3]
    diag[L.D_NOCK_AY] = work[BS + 4] + jb0 * work[QDD + 0]
    diag[L.D_NOCK_AZ] = work[BS + 5] + jb1 * work[QDD + 0]
    diag[L.D_CRAFT_Y], diag[L.D_CRAFT_Z] = craft_y, craft_z
    diag[L.D_CRAFT_VY], diag[L.D_CRAFT_VZ] = craft_vy, craft_vz
    diag[L.D_CRAFT_AY], diag[L.D_CRAFT_AZ] = craft_ay, craft_az
    diag[L.D_THETA] = theta
    diag[L.D_WIRE_TENSION] = tension
    diag[L.D_COLLISION_FORCE] = f_contact
    diag[L.D_INDENTATION] = indentation if indentation > 0.0 else 0.0
    diag[L.D_SLAM_FORCE] = hydro3
    diag[L.D_BUOYANCY] = hydro0
    diag[L.D_DAMPING_Z] = hydro1
    diag[L.D_DAMPING_Y] = hydro2
    diag[L.D_WIND_FORCE] = f_wind
    diag[L.D_ZETA_AT_CRAFT] = zeta
    diag[L.D_HULL_CLEARANCE] = clearance
    diag[L.D_DRAFT] = draft
    diag[L.D_HEEL_FROM_SLOPE] = heel_rel
    diag[L.D_BETA] = beta
    diag[L.D_LUFF_TENSION] = luff_t
    diag[L.D_KEEL_ABOVE_WATER] = keel_z - zeta
    diag[L.D_WINCH_PAYOUT] = s
    diag[L.D_WINCH_SPEED] = s_d
    diag[L.D_WIRE_LENGTH] = length
    diag[L.D_CT_SATURATED] = 1.0 if (ctl[L.C_TENSION_MODE] > 0.5
                                     and abs(ctl[L.C_FALL_SPEED_CMD]) >= p[L.P_CT_SPEED]) else 0.0
    diag[L.D_THETA_DOT] = theta_d
    diag[L.D_WIRE_ANGLE] = phi
    diag[L.D_ADDED_MASS_Z] = a_z
    diag[L.D_ADDED_MASS_FORCE] = f_rate - a_z * (craft_az - zeta_tt)
    diag[L.D_PAINTER_TENSION] = painter_t
    diag[L.D_PAINTER_LENGTH] = painter_len
    diag[L.D_SAIL_THRUST] = f_sail
