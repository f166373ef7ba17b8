"""The force library (MODEL.md §5-§7), shared by both designs. SI units; forces in N.

Each function is a small compiled (numba) law with no knowledge of the design: the
equations of motion call them and project their results on the generalised coordinates.
"""
from __future__ import annotations

import math

from rescue_craft_sim.craft import _numba_cache  # noqa: F401  (before numba: keys its cache by the sources)
from numba import njit

from rescue_craft_sim.craft.dynamics import layout as L


@njit(cache=True, error_model='numpy', inline='always')
def series_stiffness_n_m(p, unstretched_length_m, above_preload):
    """K = 1/(1/k1 + 1/k2 [+ 1/k3]): wire EA/L, davit arm, shock absorber above its preload."""
    k1 = p[L.P_AXIAL_STIFFNESS] / max(unstretched_length_m, 1e-3)
    compliance = 1.0 / k1 + 1.0 / p[L.P_ARM_STIFFNESS]
    if above_preload and p[L.P_ABSORBER_ON] > 0.5:
        compliance += 1.0 / p[L.P_ABSORBER_STIFFNESS]
    return 1.0 / compliance


@njit(cache=True, error_model='numpy', inline='always')
def wire_damping_n_s_m(p, unstretched_length_m):
    """C = 1/(1/c1 + 1/c2), c1 = ζ1 2√(k1 M_rc), c2 = ζ2 2√(k2 M_rc)."""
    k1 = p[L.P_AXIAL_STIFFNESS] / max(unstretched_length_m, 1e-3)
    c1 = p[L.P_WIRE_DAMPING_RATIO] * 2.0 * math.sqrt(k1 * p[L.P_CRAFT_MASS])
    c2 = p[L.P_ARM_DAMPING_RATIO] * 2.0 * math.sqrt(p[L.P_ARM_STIFFNESS] * p[L.P_CRAFT_MASS])
    if c1 <= 0.0 or c2 <= 0.0:
        return 0.0
    return 1.0 / (1.0 / c1 + 1.0 / c2)


@njit(cache=True, error_model='numpy', inline='always')
def wire_law_constants(p, unstretched_length_m):
    """The fall wire's constants for one unstretched length: stiff-branch stiffness (N/m),
    the elongation of the absorber's kink (m), soft-branch stiffness (N/m) and the damping
    coefficient (N s/m). The kernel keeps them while the length does not change (hang,
    swing-out): the same values, so the same tension."""
    k_stiff = series_stiffness_n_m(p, unstretched_length_m, False)
    k_soft = series_stiffness_n_m(p, unstretched_length_m, True)
    return k_stiff, p[L.P_ABSORBER_PRELOAD] / k_stiff, k_soft, wire_damping_n_s_m(p, unstretched_length_m)


@njit(cache=True, error_model='numpy', inline='always')
def wire_elastic_from(p, elongation_m, k_stiff, u_kink, k_soft):
    """:func:`wire_elastic_force_n` from :func:`wire_law_constants`."""
    if elongation_m <= 0.0:
        return 0.0
    if p[L.P_ABSORBER_ON] < 0.5 or elongation_m <= u_kink:
        return k_stiff * elongation_m
    return p[L.P_ABSORBER_PRELOAD] + k_soft * (elongation_m - u_kink)


@njit(cache=True, error_model='numpy', inline='always')
def wire_elastic_force_n(p, elongation_m, unstretched_length_m):
    """Elastic part of the fall-wire tension for elongation ``u`` (0 when slack).

    Stiff branch (wire + arm) up to the absorber preload, softer branch (absorber in
    series) above it; continuous at the kink.
    """
    if elongation_m <= 0.0:
        return 0.0
    k_stiff, u_kink, k_soft, _ = wire_law_constants(p, unstretched_length_m)
    return wire_elastic_from(p, elongation_m, k_stiff, u_kink, k_soft)


@njit(cache=True, error_model='numpy')
def wire_elastic_energy_j(p, elongation_m, unstretched_length_m):
    """∫ T du of :func:`wire_elastic_force_n` (for the energy check)."""
    if elongation_m <= 0.0:
        return 0.0
    k_stiff = series_stiffness_n_m(p, unstretched_length_m, False)
    if p[L.P_ABSORBER_ON] < 0.5:
        return 0.5 * k_stiff * elongation_m**2
    u_kink = p[L.P_ABSORBER_PRELOAD] / k_stiff
    if elongation_m <= u_kink:
        return 0.5 * k_stiff * elongation_m**2
    k_soft = series_stiffness_n_m(p, unstretched_length_m, True)
    extra = elongation_m - u_kink
    return 0.5 * k_stiff * u_kink**2 + p[L.P_ABSORBER_PRELOAD] * extra + 0.5 * k_soft * extra**2


@njit(cache=True, error_model='numpy', inline='always')
def wire_tension_from(p, elongation_m, elongation_rate_m_s, k_stiff, u_kink, k_soft, damping_n_s_m):
    """:func:`wire_tension_n` from :func:`wire_law_constants`."""
    if elongation_m <= 0.0:
        return 0.0
    tension = wire_elastic_from(p, elongation_m, k_stiff, u_kink, k_soft) + damping_n_s_m * elongation_rate_m_s
    return tension if tension > 0.0 else 0.0


@njit(cache=True, error_model='numpy', inline='always')
def wire_tension_n(p, elongation_m, elongation_rate_m_s, unstretched_length_m):
    """T = K u + C u̇ while u > 0 and T > 0, else 0: a wire cannot push."""
    if elongation_m <= 0.0:
        return 0.0
    k_stiff, u_kink, k_soft, damping = wire_law_constants(p, unstretched_length_m)
    return wire_tension_from(p, elongation_m, elongation_rate_m_s, k_stiff, u_kink, k_soft, damping)


@njit(cache=True, error_model='numpy')
def luff_stiffness_n_m(p, unstretched_length_m):
    """Luffing tackle: K = 1/(1/k_base + L/(n EA)), n parts of the fall rope in parallel."""
    return 1.0 / (1.0 / p[L.P_LUFF_BASE_STIFFNESS]
                  + max(unstretched_length_m, 1e-3) / (p[L.P_LUFF_PARTS] * p[L.P_AXIAL_STIFFNESS]))


@njit(cache=True, error_model='numpy', inline='always')
def luff_constants(p, unstretched_length_m):
    """Luffing tackle stiffness (N/m) and damping coefficient (N s/m) for one unstretched
    length (constant once the boom has swung out: the kernel keeps them)."""
    k = luff_stiffness_n_m(p, unstretched_length_m)
    total_mass = p[L.P_BOOM_MASS] + p[L.P_CRAFT_MASS] + p[L.P_HOOK_MASS]
    return k, p[L.P_LUFF_DAMPING_RATIO] * 2.0 * math.sqrt(k * total_mass)


@njit(cache=True, error_model='numpy', inline='always')
def luff_tension_from(elongation_m, elongation_rate_m_s, k, c):
    """:func:`luff_tension_n` from :func:`luff_constants`."""
    if elongation_m <= 0.0:
        return 0.0
    tension = k * elongation_m + c * elongation_rate_m_s
    return tension if tension > 0.0 else 0.0


@njit(cache=True, error_model='numpy')
def luff_tension_n(p, elongation_m, elongation_rate_m_s, unstretched_length_m):
    """Luffing tackle of the concept boom: tension-only spring-damper (MODEL.md §7)."""
    if elongation_m <= 0.0:
        return 0.0
    k, c = luff_constants(p, unstretched_length_m)
    return luff_tension_from(elongation_m, elongation_rate_m_s, k, c)


@njit(cache=True, error_model='numpy')
def luff_elastic_energy_j(p, elongation_m, unstretched_length_m):
    if elongation_m <= 0.0:
        return 0.0
    return 0.5 * luff_stiffness_n_m(p, unstretched_length_m) * elongation_m**2


@njit(cache=True, error_model='numpy')
def static_elongation_m(p, tension_n, unstretched_length_m):
    """The elongation at which the (monotonic, piecewise) fall-wire law carries
    ``tension_n``: bisection to machine precision."""
    low, high = 0.0, 1.0
    while wire_elastic_force_n(p, high, unstretched_length_m) < tension_n:
        high *= 2.0
    for _ in range(200):
        mid = 0.5 * (low + high)
        if wire_elastic_force_n(p, mid, unstretched_length_m) < tension_n:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)


@njit(cache=True, error_model='numpy')
def painter_tension_n(p, length_m, initial_length_m):
    """Painter line: pretensioned, tension-only, linear about its length when set."""
    tension = p[L.P_PAINTER_PRETENSION] + p[L.P_PAINTER_STIFFNESS] * (length_m - initial_length_m)
    return tension if tension > 0.0 else 0.0


@njit(cache=True, error_model='numpy', inline='always')
def added_mass_kg(p, draft_m):
    """Heave added mass a_z, its slope da_z/dd and sway added mass a_y at draft d (MODEL §6).

    Box law (modes inertia, lagrangian): a = C_a ρ l b d. Momentum mode: a V-bottom with
    deadrise β (Wagner's wetted half-width c = π d / (2 tan β), 2D added mass ½ ρ π c²
    per unit length) up to where it meets the box law, the box law above — so the
    rate-of-change term starts from zero instead of as the flat box's step.
    """
    rho, length, beam = p[L.P_RHO_WATER], p[L.P_CRAFT_LENGTH], p[L.P_CRAFT_BEAM]
    mode = p[L.P_ADDED_MASS_MODE]
    if mode < 0.5 or draft_m <= 0.0:
        return 0.0, 0.0, 0.0
    box_slope = p[L.P_ADDED_MASS_COEF_Z] * rho * length * beam
    a_y = p[L.P_ADDED_MASS_COEF_Y] * rho * length * beam * draft_m
    if 1.5 < mode < 2.5:
        wedge = 0.5 * rho * math.pi * length * (0.5 * math.pi / math.tan(p[L.P_DEADRISE_RAD]))**2
        if wedge * draft_m < box_slope:      # a_wedge = wedge d² below the crossing d* = box/wedge
            return wedge * draft_m**2, 2.0 * wedge * draft_m, a_y
    return box_slope * draft_m, box_slope, a_y


@njit(cache=True, error_model='numpy', inline='always')
def wind_force_y_n(p, wind_velocity_y_m_s, craft_velocity_y_m_s, exposed_fraction):
    """F_w = ½ ρ_air A_y C_d v_rel |v_rel|, v_rel = V_w - ẏ_rc, on the exposed side area."""
    v_rel = wind_velocity_y_m_s - craft_velocity_y_m_s
    return 0.5 * p[L.P_RHO_AIR] * p[L.P_DRAG_AREA_Y] * exposed_fraction * p[L.P_DRAG_COEF_Y] \
        * v_rel * abs(v_rel)


@njit(cache=True, error_model='numpy', inline='always')
def hull_shell_y_m(p, eta2, eta3, eta4, z_m):
    """Inertial y of the side shell (body line b_y = B/2) at height z: closed form of
    r = (η2, z_G + η3) + R(η4) (B/2, s) solved for s at the given z."""
    offset, slope = hull_shell_terms(p, eta2, eta4)
    return hull_shell_y_from(p, offset, slope, eta3, z_m)


@njit(cache=True, error_model='numpy', inline='always')
def hull_shell_terms(p, eta2, eta4):
    """The parts of :func:`hull_shell_y_m` that depend on the FPSO motion alone (the kernel
    keeps them per time): η2 + (B/2)/cos η4 (m) and tan η4."""
    return eta2 + p[L.P_HALF_BEAM_FPSO] / math.cos(eta4), math.tan(eta4)


@njit(cache=True, error_model='numpy', inline='always')
def hull_shell_y_from(p, offset_m, slope, eta3, z_m):
    """:func:`hull_shell_y_m` from :func:`hull_shell_terms` (the same operations)."""
    return offset_m - slope * (z_m - p[L.P_COG_Z] - eta3)


@njit(cache=True, error_model='numpy')
def hull_shell_y_rate_m_s(p, eta2d, eta3, eta3d, eta4, eta4d, z_m, z_rate_m_s):
    """d/dt of :func:`hull_shell_y_m` along the craft's height history z(t)."""
    c = math.cos(eta4)
    return (eta2d + p[L.P_HALF_BEAM_FPSO] * math.sin(eta4) / c**2 * eta4d
            - eta4d / c**2 * (z_m - p[L.P_COG_Z] - eta3) - math.tan(eta4) * (z_rate_m_s - eta3d))


@njit(cache=True, error_model='numpy')
def fender_force_n(p, indentation_m, indentation_rate_m_s):
    """F_c = K_f δ + C_f δ̇ (damping only while loading, δ̇ > 0), F_c ≥ 0, along +y."""
    if indentation_m <= 0.0:
        return 0.0
    force = p[L.P_FENDER_STIFFNESS] * indentation_m
    if indentation_rate_m_s > 0.0:
        force += p[L.P_FENDER_DAMPING] * indentation_rate_m_s
    return force if force > 0.0 else 0.0


@njit(cache=True, error_model='numpy')
def hydrostatics_and_hydrodynamics(p, draft_m, v_normal_m_s, v_rel_y_m_s, heel_rel_rad,
                                   heel_rel_rate_rad_s, out):
    """Box-craft splash-zone loads (MODEL.md §6) into ``out``:
    [buoyancy ↑, damping z, damping y, slam ↑, roll moment (θ-positive)].

    ``v_normal`` = ż_rc - ζ̇ (negative = entering), ``v_rel_y`` = ẏ_rc - water particle v_y.
    Damping, roll restoring and roll damping scale with the immersion fraction
    min(d/d_slam, 1) so nothing switches on as a step.
    """
    rho_g = p[L.P_RHO_WATER] * p[L.P_GRAVITY]
    length, beam = p[L.P_CRAFT_LENGTH], p[L.P_CRAFT_BEAM]
    immersion = min(draft_m / p[L.P_SLAM_DEPTH], 1.0)
    out[0] = rho_g * length * beam * draft_m
    out[1] = -p[L.P_DAMPING_Z] * v_normal_m_s * immersion
    out[2] = -p[L.P_DAMPING_Y] * v_rel_y_m_s * immersion
    out[3] = 0.0
    if v_normal_m_s < 0.0 and draft_m < p[L.P_SLAM_DEPTH]:
        out[3] = 0.5 * p[L.P_RHO_WATER] * p[L.P_SLAM_COEF] * p[L.P_SLAM_AREA] * v_normal_m_s**2
    out[4] = 0.0
    if draft_m > 0.0:
        volume = length * beam * draft_m
        metacentric_height = beam**2 / (12.0 * draft_m) + 0.5 * draft_m - p[L.P_COG_ABOVE_KEEL]
        lever = metacentric_height * math.sin(heel_rel_rad)
        half_beam = 0.5 * beam
        if lever > half_beam:       # the small-angle lever overstates it at large heel
            lever = half_beam
        elif lever < -half_beam:
            lever = -half_beam
        out[4] = (-rho_g * volume * lever - p[L.P_ROLL_DAMPING] * heel_rel_rate_rad_s) * immersion


@njit(cache=True, error_model='numpy')
def boom_stop_moment_n_m(p, beta_rad, beta_rate_rad_s):
    """The boom rest: a one-sided stiff spring-damper that stops the concept boom falling
    inboard of ``boom_rest`` (a luffing wire can only pull; without a rest the boom falls
    onto the deck whenever the FPSO rolls its launch side up by more than β)."""
    overlap = p[L.P_BOOM_REST_RAD] - beta_rad
    if overlap <= 0.0:
        return 0.0
    moment = p[L.P_BOOM_STOP_STIFFNESS] * overlap - p[L.P_BOOM_STOP_DAMPING] * beta_rate_rad_s
    return moment if moment > 0.0 else 0.0
