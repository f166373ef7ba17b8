"""Stand-ins for rescue_craft_sim.craft.simulation.LaunchPeaks (the fields of docs/DESIGN.md), so the
limit, prediction and decision logic can be tested without running the dynamics."""
from __future__ import annotations

import math
from dataclasses import dataclass, replace


@dataclass(frozen=True)
class FakePeaks:
    design: str = 'conventional'
    seed: int = 0
    status: str = 'released'
    failure_reason: str = ''
    time_to_water_s: float = 30.0
    release_time_s: float = 36.0
    release_keel_height_m: float = -0.1
    launch_accel_y_max_g: float = 0.05
    launch_accel_z_up_max_g: float = 0.05
    launch_accel_z_down_max_g: float = 0.05
    splash_accel_y_max_g: float = 0.05
    splash_accel_z_up_max_g: float = 0.10
    splash_accel_z_down_max_g: float = 0.10
    wire_tension_max_n: float = 40000.0
    wire_tension_mbl_ratio: float = 40000.0 / 298000.0
    collision_count: int = 0                      # before release (spec v4 peaks)
    collision_force_max_n: float = 0.0
    collision_indentation_max_m: float = 0.0
    released_collision_count: int = 0             # after release
    released_collision_force_max_n: float = 0.0
    released_indentation_max_m: float = 0.0
    released_accel_y_max_g: float = 0.05
    luff_tension_max_n: float = 150000.0          # concept: ~86 kN static on a 4 x 298 kN tackle
    luff_tension_mbl_ratio: float = 150000.0 / (4 * 298000.0)
    hull_clearance_min_m: float = 0.5
    slack_events: int = 0
    constant_tension_saturated_s: float = 0.0


def benign(seed: int = 0, **changes) -> FakePeaks:
    """A launch well inside every limit, with ``changes`` applied."""
    return replace(FakePeaks(seed=seed), **changes)


def ensemble(n: int, n_bad: int = 0, **bad_changes) -> list:
    """``n`` benign runs of which the first ``n_bad`` carry ``bad_changes``."""
    return [benign(i, **(bad_changes if i < n_bad else {})) for i in range(n)]


NAN = math.nan


def write_test_model_dir(folder):
    """config/ as shipped (its rao/ folder too: a study variant names a table there), with
    fpso.yaml's RAO table replaced by a smooth FPSO-like test table (single-DoF oscillators,
    roll peak 0.48 rad/s) at an absolute path. Returns the folder."""
    import shutil
    from pathlib import Path

    import numpy as np

    from rescue_craft_sim.settings.config_io import config_dir

    folder = Path(folder)
    for path in config_dir().glob('*.yaml'):
        shutil.copy(path, folder / path.name)
    shutil.copytree(config_dir() / 'rao', folder / 'rao', dirs_exist_ok=True)
    lines = ['# test-only RAO table', 'omega_rad_s sway_amp_m_per_m sway_phase_deg heave_amp_m_per_m '
             'heave_phase_deg roll_amp_deg_per_m roll_phase_deg']
    for w in np.linspace(0.1, 3.5, 35):
        def osc(wn, zeta, gain):
            return gain / (1 - (w / wn) ** 2 + 2j * zeta * w / wn)
        values = [f'{w:.4f}']
        for h in (osc(0.3, 0.5, 0.8), osc(0.55, 0.25, 1.0), osc(0.48, 0.1, 0.9)):
            values += [f'{abs(h):.6f}', f'{math.degrees(np.angle(h)):.4f}']
        lines.append(' '.join(values))
    rao = folder / 'test.rao'
    rao.write_text('\n'.join(lines) + '\n')
    text = (folder / 'fpso.yaml').read_text().splitlines()
    (folder / 'fpso.yaml').write_text('\n'.join(f'rao_file: {rao}' if line.startswith('rao_file:') else line
                                                for line in text) + '\n')
    return folder
