#!/usr/bin/env python3
"""Benchmark of the launch dynamics (issue 3). Prints figures; asserts nothing.

(a) one conventional sea-state-5 launch with the package's fixed-step RK4 kernel;
(b) a 200-seed ensemble of each design at sea state 5 (all cores);
(c) the same launch as (a) integrated by scipy's RK45 (rtol 1e-6, max_step 0.01 s) on the
    very same right-hand side and launch sequence, peaks taken from its dense output on the
    kernel's 5 ms grid, with the ratio (c)/(a) and the difference in peaks.

Run: .venv/bin/python scripts/bench_dynamics.py [--runs 200] [--seed 1]
"""
from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np
from scipy.integrate import RK45

from rescue_craft_sim.dynamics import layout as L
from rescue_craft_sim.dynamics.integrator import RUNNING, evaluate, record_peaks, sequence_update
from rescue_craft_sim.fpso_motion import FpsoResponse
from rescue_craft_sim.simulation import (_peaks_from, initial_state, load_launch_config,
                                     parameter_vector, simulate_ensemble, simulate_launch,
                                     wind_gusts_m_s)
from rescue_craft_sim.rao import load_rao_table
from rescue_craft_sim.sea_states import sea_state_by_number
from rescue_craft_sim.waves import realise_waves

PEAKS = ('launch_accel_y_max_g', 'launch_accel_z_up_max_g', 'launch_accel_z_down_max_g',
         'splash_accel_y_max_g', 'splash_accel_z_up_max_g', 'splash_accel_z_down_max_g',
         'wire_tension_max_n', 'collision_force_max_n', 'time_to_water_s')


def solve_ivp_launch(config, sea, seed):
    """The launch of :func:`simulate_launch`, stepped by scipy's RK45 instead of the kernel."""
    waves = realise_waves(sea, seed, config.waves)
    response = FpsoResponse(waves, load_rao_table(config.fpso.rao_path()))
    dt_motion = config.numerics.motion_sample_interval_s
    motion = response.motion(np.arange(0.0, config.sequence.max_duration_s + 2 * dt_motion, dt_motion))
    p = parameter_vector(config, waves.max_elevation_bound_m)
    x, ctl, peaks = initial_state(config, p)
    first_gust, gusts = wind_gusts_m_s(sea, seed, config)
    p[L.P_GUST_FIRST_INDEX] = first_gust
    args = (p, motion.time_s, motion.displacement, motion.velocity, motion.acceleration,
            waves.omega_rad_s, waves.wavenumber_rad_m, waves.amplitude_m, waves.phase_rad, gusts)
    n_rhs = [0]

    def fun(t, y):
        n_rhs[0] += 1
        return evaluate(t, y, ctl, *args)[0]

    dt = config.numerics.time_step_s
    grid_t = 0.0
    solver = RK45(fun, 0.0, x.copy(), config.sequence.max_duration_s, rtol=1e-6, atol=1e-9,
                  max_step=0.01)
    while ctl[L.C_STATUS] == RUNNING and solver.status == 'running':
        t_old = solver.t
        solver.step()
        dense = solver.dense_output()
        restart = False
        while grid_t <= solver.t + 1e-12:      # sequence and peaks on the kernel's 5 ms grid
            y = dense(grid_t) if grid_t > t_old else solver.y if grid_t >= solver.t else dense(grid_t)
            _, diag = evaluate(grid_t, y, ctl, *args)
            if sequence_update(grid_t, y, ctl, p, diag, peaks):
                _, diag = evaluate(grid_t, y, ctl, *args)
                restart = True
            record_peaks(ctl, p, diag, peaks)
            peaks[L.K_STEPS] = round(grid_t / dt)
            grid_t = round(grid_t / dt + 1) * dt
            if restart or ctl[L.C_STATUS] != RUNNING:
                break
        if restart and ctl[L.C_STATUS] == RUNNING:  # a control changed: restart from there
            t0 = grid_t - dt
            solver = RK45(fun, t0, dense(t0) if t0 <= solver.t else solver.y,
                          config.sequence.max_duration_s, rtol=1e-6, atol=1e-9, max_step=0.01)
    return _peaks_from(config, seed, peaks, ctl), n_rhs[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=200)
    parser.add_argument('--seed', type=int, default=1)
    args = parser.parse_args()
    sea = sea_state_by_number(5)
    config = load_launch_config('conventional')
    print(f'machine: {os.cpu_count()} cores; numba threads: {os.environ.get("NUMBA_NUM_THREADS", "all")}')
    started = time.perf_counter()
    simulate_launch(config, sea, args.seed)
    simulate_ensemble(load_launch_config('concept'), sea, [0, 1])
    print(f'first call (compile or load the cached kernel): {time.perf_counter() - started:.1f} s')

    times = []
    for _ in range(5):
        result = simulate_launch(config, sea, args.seed)
        times.append(result.wall_time_s)
    single = float(np.median(times))
    a = result.peaks
    print(f'(a) one conventional SS5 launch: {single:.3f} s wall for {a.simulated_s:.1f} s simulated '
          f'= {a.simulated_s / single:.0f} simulated s per s (median of 5); status {a.status}, '
          f'{a.collision_count} collisions')
    for design in ('conventional', 'concept'):
        cfg = load_launch_config(design)
        started = time.perf_counter()
        runs = simulate_ensemble(cfg, sea, range(args.runs))
        wall = time.perf_counter() - started
        simulated = sum(r.simulated_s for r in runs)
        statuses = {s: sum(r.status == s for r in runs) for s in sorted({r.status for r in runs})}
        print(f'(b) {args.runs}-seed {design} ensemble at SS5: {wall:.2f} s wall, '
              f'{simulated / wall:.0f} simulated s per s; {statuses}')
    started = time.perf_counter()
    c, n_rhs = solve_ivp_launch(config, sea, args.seed)
    ivp = time.perf_counter() - started
    print(f'(c) solve_ivp RK45 (rtol 1e-6, max_step 0.01 s) of the same launch: {ivp:.2f} s wall, '
          f'{n_rhs} right-hand sides; ratio (c)/(a) = {ivp / single:.0f}')
    print('    peak                          kernel RK4     RK45      difference')
    for name in PEAKS:
        va, vc = getattr(a, name), getattr(c, name)
        diff = (vc - va) / abs(va) * 100 if va and math.isfinite(va) else float('nan')
        print(f'    {name:28s} {va:12.4g} {vc:10.4g} {diff:+9.2f} %')


if __name__ == '__main__':
    main()
