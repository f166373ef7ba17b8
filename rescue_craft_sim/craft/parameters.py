"""Typed parameters of the launch model, one YAML file per thing in config/ (MODEL.md §4).

Every field has a unit and a source in its metadata; values marked ASSUMPTION in the YAML
files are the model's own, not data. Unknown keys and out-of-range values are
:class:`~rescue_craft_sim.settings.config_io.ParameterError`s naming file and key.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Mapping, Optional

from rescue_craft_sim.settings.choices import DESIGNS as DESIGNS  # re-exported; its home is the light choices module
from rescue_craft_sim.settings.config_io import (ParameterError, choice, config_dir, flag, from_mapping, integer,
                                                 load_yaml, num)
from rescue_craft_sim.vessel.fpso_motion import FpsoGeometry, load_fpso_geometry
from rescue_craft_sim.vessel.fpso_motion import AnyRao
from rescue_craft_sim.vessel.rao import is_directional_table, load_directional_rao_table, load_rao_table
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveSettings, load_wave_settings

WINCH_MODES = ('payout_then_brake', 'continuous', 'constant_tension')
# splash-zone added mass (MODEL.md §6): the kernel reads the index of the mode
ADDED_MASS_MODES = ('none', 'inertia', 'momentum', 'lagrangian')


@dataclass(frozen=True)
class CraftParameters:
    mass_kg: float = num(3700.0, 'kg', 'MODEL.md §4', lo=1.0)
    length_m: float = num(7.7, 'm', 'MODEL.md §4', lo=0.1)
    beam_m: float = num(2.9, 'm', 'MODEL.md §4', lo=0.1)
    height_m: float = num(2.09, 'm', 'MODEL.md §4', lo=0.1)
    roll_inertia_kg_m2: float = num(3900.0, 'kg m2', 'MODEL.md §4', lo=1.0)
    cog_above_keel_m: float = num(1.045, 'm', 'assumption h/2', lo=0.0)
    drag_area_y_m2: float = num(7.0, 'm2', 'MODEL.md §4', lo=0.0)
    drag_coefficient_y: float = num(0.89, '-', 'MODEL.md §4', lo=0.0)
    linear_damping_y_n_s_m: float = num(2000.0, 'N s/m', 'MODEL.md §4', lo=0.0)
    linear_damping_z_n_s_m: float = num(5300.0, 'N s/m', 'MODEL.md §4', lo=0.0)
    slamming_area_m2: float = num(15.4, 'm2', 'MODEL.md §4', lo=0.0)
    slamming_coefficient: float = num(0.02, '-', 'reference study', lo=0.0)
    slam_depth_m: float = num(0.1, 'm', 'MODEL.md §6', lo=1e-4)
    roll_damping_ratio: float = num(0.10, '-', 'assumption', lo=0.0, hi=2.0)
    capsize_heel_deg: float = num(45.0, 'deg', 'MODEL.md §6', lo=1.0, hi=89.0)
    added_mass: str = choice('inertia', ADDED_MASS_MODES, 'MODEL.md §6 (spec v4: inertia by default)')
    added_mass_coefficient_z: float = num(1.36, '-', 'MODEL.md §4', lo=0.0)
    added_mass_coefficient_y: float = num(1.0, '-', 'MODEL.md §4', lo=0.0)
    deadrise_deg: float = num(20.0, 'deg', 'assumption (momentum form only)', lo=1.0, hi=60.0)


@dataclass(frozen=True)
class WireParameters:
    diameter_m: float = num(0.018, 'm', 'datasheet', lo=1e-4)
    mbl_n: float = num(298e3, 'N', 'datasheet', lo=1.0)
    youngs_modulus_pa: float = num(1e11, 'Pa', 'assumption', lo=1e6)
    metallic_area_factor: float = num(0.58, '-', 'assumption', lo=0.01, hi=1.0)
    arm_stiffness_n_m: float = num(4e6, 'N/m', 'assumption', lo=1.0)
    shock_absorber: bool = flag(True, 'MODEL.md §4')
    absorber_stiffness_n_m: float = num(1.2e5, 'N/m', 'assumption', lo=1.0)
    absorber_preload_n: Optional[float] = dataclasses.field(
        default=None, metadata={'kind': 'float_or_none', 'unit': 'N', 'min': 0.0,
                                'source': 'null = craft weight (reference study)'})
    wire_damping_ratio: float = num(0.05, '-', 'assumption', lo=0.0, hi=2.0)
    arm_damping_ratio: float = num(0.05, '-', 'assumption', lo=0.0, hi=2.0)
    hook_mass_kg: float = num(40.0, 'kg', 'assumption', lo=0.1)
    hook_to_cog_m: float = num(2.0, 'm', 'assumption', lo=0.01)
    initial_length_m: float = num(2.0, 'm', 'assumption', lo=0.1)
    swing_damping_ratio: float = num(0.02, '-', 'assumption', lo=0.0, hi=2.0)
    hook_joint_damping_ratio: float = num(0.05, '-', 'assumption', lo=0.0, hi=2.0)

    @property
    def axial_stiffness_n(self) -> float:
        """EA of the rope: E times the metallic area 0.58 π d²/4."""
        return self.youngs_modulus_pa * self.metallic_area_factor * math.pi * self.diameter_m**2 / 4.0


@dataclass(frozen=True)
class DavitParameters:
    mass_kg: float = num(3600.0, 'kg', 'datasheet', lo=0.0)
    safe_working_load_kg: float = num(4077.0, 'kg', 'datasheet', lo=0.0)
    max_lowering_height_m: float = num(31.0, 'm', 'datasheet', lo=0.0)
    max_hoisting_speed_m_min: float = num(18.0, 'm/min', 'datasheet', lo=0.0)
    max_lowering_speed_m_min: float = num(48.0, 'm/min', 'datasheet', lo=0.0)


@dataclass(frozen=True)
class ConceptParameters:
    boom_mass_kg: float = num(5000.0, 'kg', 'reference study', lo=1.0)
    boom_length_m: float = num(14.4, 'm', 'reference study', lo=0.5)
    sheave_above_hinge_m: float = num(6.0, 'm', 'assumption', lo=0.1)
    boom_start_deg: float = num(10.0, 'deg', 'assumption', lo=0.5, hi=80.0)
    boom_max_deg: float = num(95.0, 'deg', 'MODEL.md §7', lo=1.0, hi=150.0)
    tip_speed_m_s: float = num(0.8, 'm/s', 'reference study (boom lowering speed), MODEL.md §7', lo=1e-3)
    tip_accel_m_s2: float = num(0.1, 'm/s2', 'reference study (boom lowering acceleration)', lo=1e-3)
    luff_parts: int = integer(6, 'sized for the static load: see config/davit_concept.yaml', lo=1, hi=16)
    luff_base_stiffness_n_m: float = num(4e6, 'N/m', 'assumption', lo=1.0)
    luff_damping_ratio: float = num(0.05, '-', 'assumption', lo=0.0, hi=2.0)
    boom_settle_s: float = num(2.0, 's', 'assumption', lo=0.0)
    boom_rest_deg: float = num(10.0, 'deg', 'assumption: the boom rests against a stop at its start angle',
                               lo=-10.0, hi=80.0)
    boom_rest_stiffness_n_m: float = num(5e6, 'N/m', 'assumption: at the tip', lo=1.0)
    boom_rest_damping_ratio: float = num(0.2, '-', 'assumption', lo=0.0, hi=2.0)


@dataclass(frozen=True)
class FenderParameters:
    stiffness_n_m: float = num(2.5e6, 'N/m', 'reference study', lo=1.0)
    damping_ratio: float = num(0.10, '-', 'MODEL.md §4', lo=0.0, hi=2.0)
    max_compression_m: float = num(0.5, 'm', 'assumption', lo=1e-3)


@dataclass(frozen=True)
class WinchParameters:
    mode: str = choice('payout_then_brake', WINCH_MODES, 'MODEL.md §5')
    payout_speed_m_s: float = num(0.8, 'm/s', 'MODEL.md §4', lo=1e-3)
    accel_m_s2: float = num(0.1, 'm/s2', 'MODEL.md §4', lo=1e-3)
    payout_after_contact_s: float = num(3.0, 's', 'MODEL.md §5', lo=0.0)
    stop_decel_m_s2: float = num(1.0, 'm/s2', 'MODEL.md §5', lo=1e-3)
    drive_time_constant_s: float = num(0.1, 's', 'assumption', lo=1e-3, hi=10.0)
    constant_tension_fraction: float = num(0.5, '-', 'MODEL.md §5', lo=0.0, hi=2.0)
    constant_tension_speed_m_s: float = num(2.0, 'm/s', 'MODEL.md §5', lo=1e-3)
    constant_tension_accel_m_s2: float = num(2.0, 'm/s2', 'assumption', lo=1e-3)
    constant_tension_bandwidth_rad_s: float = num(5.0, 'rad/s', 'assumption: half the drive bandwidth (10 rad/s)',
                                                  lo=1e-3, hi=50.0)
    constant_tension_ramp_s: float = num(2.0, 's', 'MODEL.md §5', lo=1e-3)


@dataclass(frozen=True)
class RestraintParameters:
    """Swing restraints the reference study names as missing (MODEL.md §5, v4): options,
    off by default. Every value is an ASSUMPTION (config/restraints.yaml says why)."""

    painter_line: bool = flag(False, 'MODEL.md §5 (option)')
    painter_anchor_forward_m: float = num(20.0, 'm', 'assumption', lo=0.5)
    painter_anchor_height_m: float = num(5.0, 'm', 'assumption: above the still waterline', lo=-30.0, hi=60.0)
    painter_pretension_n: float = num(1000.0, 'N', 'assumption: tended by hand', lo=0.0)
    painter_stiffness_n_m: float = num(1.0e4, 'N/m', 'assumption: EA ~2e5 N over ~20 m', lo=0.0)
    davit_friction_damping_ratio: float = num(0.0, '-', 'assumption; 0 = off (MODEL.md §5)', lo=0.0, hi=2.0)


@dataclass(frozen=True)
class EnvironmentParameters:
    gravity_m_s2: float = num(GRAVITY_M_S2, 'm/s2', 'MODEL.md §1', lo=0.0)
    air_density_kg_m3: float = num(1.225, 'kg/m3', 'MODEL.md §4', lo=0.0)
    water_density_kg_m3: float = num(1025.0, 'kg/m3', 'MODEL.md §4', lo=1.0)
    gust_interval_s: float = num(1.0, 's', 'MODEL.md §5', lo=0.01)
    gust_std_factor: float = num(1.0, '-', 'MODEL.md §5 (1 = a quarter of the wind range); sensitivity',
                                 lo=0.0, hi=10.0)
    lee_wind_factor: float = num(0.5, '-', 'MODEL.md §12.5: the wind force on the craft when the wind blows '
                                 'from the far side (hull shelter); ASSUMPTION', lo=0.0, hi=1.0)


@dataclass(frozen=True)
class SequenceParameters:
    ramp_s: float = num(10.0, 's', 'MODEL.md §5', lo=0.0)
    winch_start_s: float = num(10.0, 's', 'MODEL.md §5', lo=0.0)
    release_after_contact_s: float = num(3.0, 's', 'MODEL.md §5', lo=0.0)
    release_draft_fraction: float = num(0.8, '-', 'MODEL.md §5', lo=0.0, hi=2.0)
    release_timeout_s: float = num(30.0, 's', 'MODEL.md §5', lo=0.0)
    run_after_release_s: float = num(5.0, 's', 'MODEL.md §5', lo=0.0)
    max_duration_s: float = num(400.0, 's', 'assumption', lo=1.0)
    hang_s: float = num(10.0, 's', 'MODEL.md §5 (v4)', lo=0.0)
    sail_thrust_n: float = num(3000.0, 'N', 'assumption, MODEL.md §5 step 5', lo=0.0)
    sail_build_up_s: float = num(1.0, 's', 'MODEL.md §5 step 5', lo=1e-3)
    # timed water entry (MODEL.md §11, option; rescue_craft_sim/craft/timed_entry.py)
    timed_entry: bool = flag(False, 'MODEL.md §11 (option): lower to a hold height, hold, enter at entry_time_s')
    hold_height_m: float = num(0.0, 'm', 'keel above the still waterline; 0: hold_sigma_factor x sigma of '
                               'the keel relative to the waves', lo=0.0, hi=30.0)
    hold_sigma_factor: float = num(3.0, '-', 'MODEL.md §11 (>= 3 sigma)', lo=0.0, hi=10.0)
    entry_time_s: float = num(0.0, 's', 'model time the keel is to reach the water; 0: after hold_s', lo=0.0)
    hold_s: float = num(10.0, 's', 'hold when no entry_time_s is given, ASSUMPTION', lo=0.0)
    max_hold_s: float = num(120.0, 's', 'live timed entry: the longest hold without a fresh launch window '
                            'before the craft enters anyway; ASSUMPTION: a window horizon (90 s) plus '
                            'one search (~30 s)', lo=0.0, hi=3600.0)


@dataclass(frozen=True)
class NumericsParameters:
    time_step_s: float = num(0.005, 's', 'convergence study', lo=1e-5, hi=0.05)
    motion_sample_interval_s: float = num(0.05, 's', 'interpolation error < 1e-6', lo=1e-4, hi=0.5)
    output_rate_hz: float = num(20.0, 'Hz', 'user', lo=0.01, hi=1000.0)
    wave_gating: bool = flag(True, 'docs/dynamics.md: skips the wave sum where it cannot reach the keel; same results')
    dry_stride: int = integer(4, 'docs/dynamics.md: time steps an RK4 step may span where the craft '
                                 'hangs dry and clear of hull and water (1: every step)', lo=1, hi=4)


HOOK_ON_MODES = ('slack', 'constant_tension')   # the kernel reads the index


@dataclass(frozen=True)
class RecoveryParameters:
    """The recovery run (MODEL.md §13; config/recovery.yaml says where each default comes from)."""

    hook_on_s: float = num(60.0, 's', 'model time of hook-on, MODEL.md §13.1 step 2', lo=0.0)
    alongside_s: float = num(30.0, 's', 'ASSUMPTION: the start transient settles', lo=0.0)
    engine_hold: bool = flag(True, 'ASSUMPTION: the engine holds station against the mean wind (MODEL.md §13.1)')
    hook_on_mode: str = choice('constant_tension', HOOK_ON_MODES, 'MODEL.md §13.1 step 2')
    hook_on_tension_fraction: float = num(0.2, '-', 'MODEL.md §13.1 step 2', lo=0.0, hi=2.0)
    hooked_s: float = num(10.0, 's', 'MODEL.md §13.1 step 2', lo=0.0)
    lift_speed_m_s: float = num(1.0, 'm/s', 'MODEL.md §13.1 step 3 (ASSUMPTION)', lo=1e-3, hi=5.0)
    lift_accel_m_s2: float = num(2.0, 'm/s2', 'ASSUMPTION: the tensioning winch', lo=1e-3, hi=20.0)
    hoist_speed_m_s: float = num(0.3, 'm/s', 'MODEL.md §13.1 step 4, davit datasheet', lo=1e-3, hi=5.0)
    clearance_sigma_factor: float = num(3.0, '-', 'MODEL.md §13.1 step 4', lo=0.0, hi=10.0)
    clearance_min_m: float = num(0.5, 'm', 'ASSUMPTION', lo=0.0, hi=20.0)
    stowed_wire_length_m: float = num(2.0, 'm', 'MODEL.md §4 (l0)', lo=0.1)
    run_after_stowed_s: float = num(5.0, 's', 'as MODEL.md §5 run_after_release', lo=0.0)
    max_duration_s: float = num(400.0, 's', 'ASSUMPTION', lo=1.0)


SECTIONS = {
    'craft': ('craft.yaml', CraftParameters),
    'wire': ('wire.yaml', WireParameters),
    'davit': ('davit_conventional.yaml', DavitParameters),
    'concept': ('davit_concept.yaml', ConceptParameters),
    'fender': ('fender.yaml', FenderParameters),
    'restraints': ('restraints.yaml', RestraintParameters),
    'winch': ('winch.yaml', WinchParameters),
    'environment': ('environment.yaml', EnvironmentParameters),
    'sequence': ('launch_sequence.yaml', SequenceParameters),
    'numerics': ('numerics.yaml', NumericsParameters),
    'recovery': ('recovery.yaml', RecoveryParameters),
}


@dataclass(frozen=True)
class LaunchConfig:
    """Everything a launch simulation needs besides the sea state and the seed.

    ``rao`` is the table ``fpso.rao_file`` names, read when the configuration is loaded (the
    physics reads no files); ``folder`` is the config folder the files came from, against
    which a relative ``rao_file`` resolves.
    """

    design: str
    craft: CraftParameters
    wire: WireParameters
    davit: DavitParameters
    concept: ConceptParameters
    fender: FenderParameters
    restraints: RestraintParameters
    winch: WinchParameters
    environment: EnvironmentParameters
    sequence: SequenceParameters
    numerics: NumericsParameters
    recovery: RecoveryParameters
    fpso: FpsoGeometry
    waves: WaveSettings
    folder: Path
    # compare=False: a table of arrays has no equality; fpso.rao_file and folder name it
    rao: AnyRao = field(compare=False, repr=False)

    def with_overrides(self, overrides: Mapping[str, Mapping[str, Any]]) -> 'LaunchConfig':
        """A copy with ``{section: {key: value}}`` applied (validated like the files)."""
        changes: Dict[str, Any] = {}
        for section, values in overrides.items():
            if section == 'design':
                changes['design'] = values
                continue
            if section not in SECTIONS and section not in ('fpso', 'waves'):
                raise ParameterError(f'override: unknown section {section!r} '
                                     f'(known: design, {", ".join(SECTIONS)}, fpso, waves)')
            current = getattr(self, section)
            changes[section] = from_mapping(type(current), values, f'override {section}',
                                            partial=True, base=current)
        if 'fpso' in changes and changes['fpso'].rao_file != self.fpso.rao_file:
            changes['rao'] = _load_rao(changes['fpso'], self.folder, 'override fpso')
        config = dataclasses.replace(self, **changes)
        _validate(config)
        return config


def _validate(config: LaunchConfig) -> None:
    if config.design not in DESIGNS:
        raise ParameterError(f'design {config.design!r} is not one of {DESIGNS}')
    max_lowering = config.davit.max_lowering_speed_m_min / 60.0
    if config.winch.payout_speed_m_s > max_lowering + 1e-9:
        raise ParameterError(f'winch.payout_speed_m_s = {config.winch.payout_speed_m_s} exceeds the '
                             f'davit max lowering speed {max_lowering:.3f} m/s')
    if config.numerics.motion_sample_interval_s < config.numerics.time_step_s:
        raise ParameterError('numerics.motion_sample_interval_s must be >= time_step_s')


def _load_rao(fpso: FpsoGeometry, folder: Path, source: str) -> AnyRao:
    """The table ``fpso.rao_file`` names (relative to ``folder``): a v4 beam table, or a six-DoF
    directional one, which then drives every sea (MODEL.md §12.3); a bad file is an error
    naming ``source``'s key and the file's own fault."""
    path = fpso.rao_path(folder)
    try:
        return load_directional_rao_table(path) if is_directional_table(path) else load_rao_table(path)
    except ValueError as error:   # RaoFormatError names the file and the line
        raise ParameterError(f'{source}: rao_file: {error}') from None


def load_launch_config(design: str = 'conventional', config_path: Optional[Path | str] = None,
                       overrides: Optional[Mapping[str, Mapping[str, Any]]] = None) -> LaunchConfig:
    """Read every parameter file from ``config_path`` (default: the shipped config/)."""
    folder = Path(config_path) if config_path is not None else config_dir()
    sections: Dict[str, Any] = {}
    for name, (filename, cls) in SECTIONS.items():
        path = folder / filename
        sections[name] = from_mapping(cls, load_yaml(path), str(path))
    fpso = load_fpso_geometry(folder / 'fpso.yaml')
    config = LaunchConfig(design=design, fpso=fpso, waves=load_wave_settings(folder / 'waves.yaml'),
                          folder=folder, rao=_load_rao(fpso, folder, str(folder / 'fpso.yaml')), **sections)
    _validate(config)
    return config.with_overrides(overrides) if overrides else config
