"""The launch's statics and the kernel's parameter packing (pure Python and numpy).

What both the simulation (:mod:`rescue_craft_sim.craft.simulation`) and the timed entry
(:mod:`rescue_craft_sim.craft.timed_entry`) need of a configuration before any step runs:
the static hang tension, the floating drafts, the luffing tackle's MBL, the fall wire's
static stretch, and the flat parameter vector the compiled kernel reads (indices in
:mod:`.layout`). Neither of those two modules is imported here.
"""
from __future__ import annotations

import math

import numpy as np

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.parameters import ADDED_MASS_MODES, WINCH_MODES, LaunchConfig
from rescue_craft_sim.sea.waves import wind_projection


def static_hang_tension_n(config: LaunchConfig) -> float:
    """The weight (N) the fall wire carries while the craft and its hook hang free."""
    return (config.craft.mass_kg + config.wire.hook_mass_kg) * config.environment.gravity_m_s2


def static_floating_draft_m(config: LaunchConfig) -> float:
    """(M_rc + M_lock)/(ρ l b): the hook rides on the craft until release."""
    c = config.craft
    return (c.mass_kg + config.wire.hook_mass_kg) / (
        config.environment.water_density_kg_m3 * c.length_m * c.beam_m)


def static_wire_elongation_m(p: np.ndarray, tension_n: float, unstretched_m: float) -> float:
    """The fall wire's static stretch (m) at ``tension_n`` for ``unstretched_m`` paid out:
    the piecewise wire law inverted by the kernel's own bisection."""
    # the compiled wire law: imported here so that the light importers of the statics (the
    # timed entry's EntryWindow in live/message_fields) do not load numba
    from rescue_craft_sim.craft.dynamics.forces import static_elongation_m
    return float(static_elongation_m(p, tension_n, unstretched_m))


def static_draft_with_set_tension_m(config: LaunchConfig) -> float:
    """Floating draft while the constant-tension winch holds its set tension."""
    c, env = config.craft, config.environment
    carried = config.winch.constant_tension_fraction * c.mass_kg
    return max(c.mass_kg + config.wire.hook_mass_kg - carried, 0.0) / (
        env.water_density_kg_m3 * c.length_m * c.beam_m)


def tackle_mbl_n(config: LaunchConfig) -> float:
    """The concept's luffing tackle: n parts of the fall rope (MODEL.md §7)."""
    return config.concept.luff_parts * config.wire.mbl_n


def parameter_vector(config: LaunchConfig, wave_bound_m: float) -> np.ndarray:
    """The flat parameter vector the compiled kernel reads (indices in dynamics.layout)."""
    c, w, f, wi, env, seq, num, con, fp = (config.craft, config.wire, config.fender,
                                          config.winch, config.environment, config.sequence,
                                          config.numerics, config.concept, config.fpso)
    g = env.gravity_m_s2
    static_draft = static_floating_draft_m(config)
    metacentric = c.beam_m**2 / (12 * static_draft) + 0.5 * static_draft - c.cog_above_keel_m
    roll_stiffness = env.water_density_kg_m3 * g * c.length_m * c.beam_m * static_draft * metacentric
    re = config.restraints
    hinge_bz = fp.hinge_body_m[1]
    wind_y, wind_factor = wind_projection(config.waves.wind_from_deg, env.lee_wind_factor)
    values = {
        'design_concept': 1.0 if config.design == 'concept' else 0.0,
        'gravity': g, 'rho_air': env.air_density_kg_m3, 'rho_water': env.water_density_kg_m3,
        'craft_mass': c.mass_kg, 'craft_length': c.length_m, 'craft_beam': c.beam_m,
        'craft_height': c.height_m, 'craft_roll_inertia': c.roll_inertia_kg_m2,
        'cog_above_keel': c.cog_above_keel_m, 'drag_area_y': c.drag_area_y_m2,
        'drag_coef_y': c.drag_coefficient_y, 'damping_y': c.linear_damping_y_n_s_m,
        'damping_z': c.linear_damping_z_n_s_m, 'slam_area': c.slamming_area_m2,
        'slam_coef': c.slamming_coefficient, 'slam_depth': c.slam_depth_m,
        'roll_damping_ratio': c.roll_damping_ratio,
        'capsize_heel_rad': math.radians(c.capsize_heel_deg),
        'added_mass_mode': float(ADDED_MASS_MODES.index(c.added_mass)),
        'added_mass_coef_z': c.added_mass_coefficient_z, 'added_mass_coef_y': c.added_mass_coefficient_y,
        'deadrise_rad': math.radians(c.deadrise_deg),
        'hook_mass': w.hook_mass_kg, 'hook_to_cog': w.hook_to_cog_m,
        'initial_length': w.initial_length_m, 'axial_stiffness': w.axial_stiffness_n,
        'arm_stiffness': w.arm_stiffness_n_m, 'absorber_on': 1.0 if w.shock_absorber else 0.0,
        'absorber_stiffness': w.absorber_stiffness_n_m,
        'absorber_preload': c.mass_kg * g if w.absorber_preload_n is None else w.absorber_preload_n,
        'wire_damping_ratio': w.wire_damping_ratio, 'arm_damping_ratio': w.arm_damping_ratio,
        'swing_damping_ratio': w.swing_damping_ratio,
        'joint_damping_ratio': w.hook_joint_damping_ratio,
        'davit_friction_ratio': re.davit_friction_damping_ratio,
        'fender_stiffness': f.stiffness_n_m,
        'fender_damping': f.damping_ratio * 2.0 * math.sqrt(f.stiffness_n_m * c.mass_kg),
        'fender_max_compression': f.max_compression_m,
        'winch_mode': float(WINCH_MODES.index(wi.mode)),
        'payout_speed': wi.payout_speed_m_s, 'winch_accel': wi.accel_m_s2,
        'payout_after_contact': wi.payout_after_contact_s, 'stop_decel': wi.stop_decel_m_s2,
        'drive_tau': wi.drive_time_constant_s,
        'ct_tension': wi.constant_tension_fraction * c.mass_kg * g,
        'ct_speed': wi.constant_tension_speed_m_s, 'ct_accel': wi.constant_tension_accel_m_s2,
        'ct_bandwidth': wi.constant_tension_bandwidth_rad_s, 'ct_ramp': wi.constant_tension_ramp_s,
        'static_draft_ct': static_draft_with_set_tension_m(config),
        'ramp_s': seq.ramp_s, 'time_origin': 0.0,
        'release_after_contact': seq.release_after_contact_s,
        'release_draft': seq.release_draft_fraction, 'release_timeout': seq.release_timeout_s,
        'run_after_release': seq.run_after_release_s, 'max_duration': seq.max_duration_s,
        'sail_thrust': seq.sail_thrust_n, 'sail_build_up': seq.sail_build_up_s,
        'cog_z': fp.cog_z_m, 'half_beam_fpso': 0.5 * fp.beam_m,
        'nock_by': fp.nock_body_m[0], 'nock_bz': fp.nock_body_m[1],
        'hinge_by': fp.hinge_body_m[0], 'hinge_bz': hinge_bz,
        'boom_mass': con.boom_mass_kg, 'boom_length': con.boom_length_m,
        'sheave_above_hinge': con.sheave_above_hinge_m,
        'boom_max_rad': math.radians(con.boom_max_deg), 'tip_speed': con.tip_speed_m_s,
        'tip_accel': con.tip_accel_m_s2, 'luff_parts': float(con.luff_parts),
        'luff_base_stiffness': con.luff_base_stiffness_n_m,
        'luff_damping_ratio': con.luff_damping_ratio, 'boom_settle': con.boom_settle_s,
        'dt': num.time_step_s, 'output_interval': 1.0 / num.output_rate_hz,
        'wave_bound': wave_bound_m, 'gust_interval': env.gust_interval_s, 'gust_first_index': 0.0,
        'static_draft': static_draft,
        'roll_damping': c.roll_damping_ratio * 2.0 * math.sqrt(max(roll_stiffness, 0.0)
                                                               * c.roll_inertia_kg_m2),
        'beta0': math.radians(con.boom_start_deg),
        'boom_rest_rad': math.radians(con.boom_rest_deg),
        'boom_stop_stiffness': con.boom_rest_stiffness_n_m * con.boom_length_m**2,
        'boom_stop_damping': con.boom_rest_damping_ratio * 2.0 * con.boom_length_m**2 * math.sqrt(
            con.boom_rest_stiffness_n_m * (con.boom_mass_kg + c.mass_kg + w.hook_mass_kg)),
        'painter_on': 1.0 if re.painter_line else 0.0,
        'painter_by': 0.5 * fp.beam_m, 'painter_bz': re.painter_anchor_height_m - fp.cog_z_m,
        'painter_forward': re.painter_anchor_forward_m,
        'painter_pretension': re.painter_pretension_n, 'painter_stiffness': re.painter_stiffness_n_m,
        'wave_gate': 1.0 if num.wave_gating else 0.0,
        'dry_stride': float(num.dry_stride),
        'wind_y': wind_y, 'wind_force_factor': wind_factor,
        # the recovery's (rescue_craft_sim/craft/recovery.py sets operation and the rest per run)
        'operation': 0.0, 'hook_on_mode': 0.0, 'hooked_s': 0.0, 'lift_speed': 0.0, 'lift_accel': 1.0,
        'hoist_speed': 0.0, 'hoist_clearance': 0.0, 'suspension_z': 0.0, 'stowed_payout': 0.0,
        'run_after_stowed': 0.0,
    }
    missing = set(L.PARAM_NAMES) - set(values)
    if missing:  # pragma: no cover - a layout/wrapper mismatch is a programming error
        raise RuntimeError(f'parameter vector lacks {sorted(missing)}')
    return np.array([values[name] for name in L.PARAM_NAMES], dtype=float)
