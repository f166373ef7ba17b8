#!/usr/bin/env python3
"""Benchmark: synthesise 1 h of FPSO and davit-nock motion at 50 Hz from 256 wave components.

Prints the median wall time over a few repeats of each stage (wave realisation, FPSO
motion with exact derivatives, nock kinematics, wave elevation at the CoG) and of the whole
chain, then the same harmonic sum on the general (non-uniform time grid) path, and a note on
memory. Figures only, no pass/fail; run it on an idle machine:

    .venv/bin/python scripts/bench_motion.py [--duration 3600] [--rate 50] [--components 256]
"""
from __future__ import annotations

import argparse
import os
import statistics
import time
from typing import Callable

import numpy as np

from rescue_craft_sim.vessel.fpso_motion import body_point_kinematics, fpso_response, load_fpso_geometry
from rescue_craft_sim.vessel.rao import RaoFormatError, RaoTable, load_rao_table
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import _BASIS_ROWS, _CHUNK, WaveSettings, harmonic_sum, realise_waves


def median_time_s(action: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        action()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def rao_for_benchmark(path: str | None) -> tuple:
    """The shipped table, or (until it exists) a smooth stand-in: timing does not depend on it."""
    try:
        return load_rao_table(path or load_fpso_geometry().rao_path()), 'shipped table'
    except RaoFormatError as error:
        omega = np.linspace(0.05, 10.0, 200)
        amplitude = np.stack([np.exp(-omega), np.ones_like(omega), np.radians(2.0) * np.ones_like(omega)])
        return RaoTable(omega, amplitude, np.zeros_like(amplitude), 'stand-in'), f'stand-in ({error})'


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--duration', type=float, default=3600.0, help='record length, s')
    parser.add_argument('--rate', type=float, default=50.0, help='sample rate, Hz')
    parser.add_argument('--components', type=int, default=256, help='wave components')
    parser.add_argument('--repeats', type=int, default=5)
    parser.add_argument('--sea-state', default='5')
    parser.add_argument('--rao', help='RAO table (default: the shipped one)')
    args = parser.parse_args()

    sea = sea_state_by_number(args.sea_state)
    settings = WaveSettings(n_components=args.components)
    geometry = load_fpso_geometry()
    rao, rao_note = rao_for_benchmark(args.rao)
    t = np.arange(0.0, args.duration, 1.0 / args.rate)
    waves = realise_waves(sea, 1, settings)
    response = fpso_response(waves, rao)
    motion = response.motion(t)

    def whole_chain() -> None:
        chain_waves = realise_waves(sea, 2, settings)
        chain_motion = fpso_response(chain_waves, rao).motion(t)
        body_point_kinematics(chain_motion, geometry.nock_body_m, geometry.cog_z_m)

    stages = {
        'realise_waves (band, bin energies, seeded draws)': lambda: realise_waves(sea, 3, settings),
        'FPSO motion: 3 DoF x (displacement, velocity, acceleration)': lambda: response.motion(t),
        'nock kinematics (exact rotation)': lambda: body_point_kinematics(
            motion, geometry.nock_body_m, geometry.cog_z_m),
        'wave elevation at the CoG': lambda: response.elevation_at_cog(t),
    }
    print(f'{sea.name} (Hs {sea.hs_m} m, Tp {sea.tp_s} s), {args.components} components, '
          f'{args.duration:.0f} s at {args.rate:g} Hz = {t.size} samples; RAO: {rao_note}')
    print(f'median of {args.repeats} repeats:')
    for label, action in stages.items():
        print(f'  {label:<62} {median_time_s(action, args.repeats):7.3f} s')
    total = median_time_s(whole_chain, args.repeats)
    print(f'  {"WHOLE CHAIN: waves + FPSO motion + nock motion":<62} {total:7.3f} s '
          f'({args.duration / total:,.0f}x real time)')

    # the general path (cos/sin per sample), used for non-uniform grids, for comparison
    coef = np.concatenate([response._coef, 1j * waves.omega_rad_s * response._coef,
                           -(waves.omega_rad_s**2) * response._coef]).T
    jitter = t + 1e-6 * np.sin(np.arange(t.size))  # breaks uniformity (> 1 ns) harmlessly
    general = median_time_s(lambda: harmonic_sum(jitter, waves.omega_rad_s, coef), max(1, args.repeats // 2))
    print(f'  {"same FPSO motion on the general (non-uniform grid) path":<62} {general:7.3f} s')

    n, m = t.size, args.components
    print(f'memory: the harmonic sums run in chunks: on a uniform grid {_BASIS_ROWS} samples '
          f'with two {_BASIS_ROWS} x {m} cos/sin tables ({2 * _BASIS_ROWS * m * 8 / 1e6:.1f} MB, '
          f'cache-resident), else {_CHUNK} samples ({2 * _CHUNK * m * 8 / 1e6:.0f} MB of cos/sin); '
          f'never a full {n} x {m} phase matrix ({n * m * 8 / 1e6:.0f} MB per real array). '
          f'The outputs (9 series of FPSO motion + 6 of nock kinematics) take {15 * n * 8 / 1e6:.0f} MB.')
    print(f'load average while running: {" ".join(f"{x:.2f}" for x in os.getloadavg())} '
          f'({os.cpu_count()} cores); figures from a busy machine are pessimistic. '
          f'OPENBLAS_NUM_THREADS={os.environ.get("OPENBLAS_NUM_THREADS", "unset")} '
          '(threaded OpenBLAS on busy cores is many times slower: set it to 1)')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
