#!/usr/bin/env python3
"""Calm-water entry peaks of both designs under every added-mass form (MODEL.md §6, v4).

Prints the upward and downward splash-zone peaks (g) of one launch into a flat calm per
design and form; docs/dynamics.md quotes this table. Usage: scripts/entry_peaks.py
"""
from __future__ import annotations

from rescue_craft_sim.craft.simulation import load_launch_config, simulate_launch
from rescue_craft_sim.craft.parameters import ADDED_MASS_MODES, DESIGNS
from rescue_craft_sim.sea.sea_states import SeaState

CALM = SeaState(hs_m=0.0, tp_s=8.0)


def main() -> None:
    print('| added mass | design | entry peak up (g) | down (g) | time to water (s) |')
    print('|---|---|---|---|---|')
    for mode in ('inertia', 'lagrangian', 'momentum', 'none'):
        assert mode in ADDED_MASS_MODES
        for design in DESIGNS:
            config = load_launch_config(design, overrides={'craft': {'added_mass': mode}})
            peaks = simulate_launch(config, CALM, 1).peaks
            print(f'| {mode} | {design} | {peaks.splash_accel_z_up_max_g:.3f} | '
                  f'{peaks.splash_accel_z_down_max_g:.3f} | {peaks.time_to_water_s:.1f} |')


if __name__ == '__main__':
    main()
