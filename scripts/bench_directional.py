#!/usr/bin/env python3
"""Benchmark: cost per launch of the directional model (MODEL.md §12) against v4. Prints; asserts nothing.

v4: the shipped defaults (a long-crested beam sea from the launch side, the beam RAO table,
the incident wave at the craft). v5: a wind sea spread cos^4 from 60° and a swell (Hs 1.5 m,
Tp 13 s, cos^10 from 120°) with the six-DoF table and the hull's near field at the craft,
which doubles the wave components (each system keeps its N). Both at sea state 5, an
ensemble of ``--runs`` seeds per design, warm kernels (one small ensemble first); the figure
is process CPU per launch (the 2 shared cores make wall time depend on the other jobs), with
the load average printed beside it.

Run: .venv/bin/python scripts/bench_directional.py [--runs 40]
"""
from __future__ import annotations

import argparse
import os
import time

from rescue_craft_sim.craft.simulation import load_launch_config, simulate_ensemble
from rescue_craft_sim.sea.sea_states import sea_state_by_number

V5 = {'waves': {'direction_deg': 60.0, 'spreading_n': 4.0, 'swell_hs_m': 1.5, 'swell_tp_s': 13.0,
                'swell_direction_deg': 120.0, 'swell_spreading_n': 10.0, 'near_field': 'bem'}}
PARTS = {'two systems, incident wave': {'waves': dict(V5['waves'], near_field='incident')},
         'one system, near field': {'waves': {'direction_deg': 60.0, 'spreading_n': 4.0, 'near_field': 'bem'}}}


def cost(design: str, overrides, seeds) -> tuple:
    config = load_launch_config(design, overrides=overrides)
    sea = sea_state_by_number(5)
    cpu, wall = time.process_time(), time.perf_counter()
    runs = simulate_ensemble(config, sea, seeds)
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    simulated = sum(r.simulated_s for r in runs) / len(runs)
    return cpu / len(runs), wall / len(runs), simulated


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=40)
    args = parser.parse_args()
    seeds = list(range(args.runs))
    for design in ('conventional', 'concept'):   # warm: compile or load the cached kernels
        cost(design, None, [0, 1])
        cost(design, V5, [0, 1])
    print(f'load average {os.getloadavg()[0]:.1f} (2 cores shared)')
    for design in ('conventional', 'concept'):
        v4_cpu, v4_wall, v4_sim = cost(design, None, seeds)
        v5_cpu, v5_wall, v5_sim = cost(design, V5, seeds)
        print(f'{design:12s} v4: {v4_cpu * 1e3:6.1f} ms CPU/launch ({v4_wall * 1e3:6.1f} ms wall, '
              f'{v4_sim:5.1f} s simulated); v5 two systems + near field: {v5_cpu * 1e3:6.1f} ms CPU/launch '
              f'({v5_wall * 1e3:6.1f} ms wall, {v5_sim:5.1f} s simulated); ratio {v5_cpu / v4_cpu:.2f} CPU, '
              f'{(v5_cpu / v5_sim) / (v4_cpu / v4_sim):.2f} per simulated second')
        for name, overrides in PARTS.items():
            part_cpu, _, part_sim = cost(design, overrides, seeds)
            print(f'{"":12s}   {name}: {part_cpu * 1e3:6.1f} ms CPU/launch, ratio {part_cpu / v4_cpu:.2f}')


if __name__ == '__main__':
    main()
