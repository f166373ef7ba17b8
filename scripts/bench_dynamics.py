#!/usr/bin/env python3
"""Benchmark of the launch dynamics (issues 3 and 13). Prints figures; asserts nothing.

(a) one conventional sea-state-5 launch with the package's fixed-step RK4 kernel
    (in-process, warm: ``wall_time_s``);
(b) a 200-seed ensemble of each design at sea state 5 (all cores);
(c) the same launch as (a) integrated by scipy's RK45 (rtol 1e-6, max_step 0.01 s) on the
    compiled right-hand side and launch sequence, peaks taken from its dense output on the
    kernel's 5 ms grid;
(d) the same as (c) with the model in plain Python/NumPy, not calling compiled code: the
    kernel's own source run with NUMBA_DISABLE_JIT=1 in a subprocess, the wave sum at the
    craft as a vectorised NumPy sum of exact cos/sin (the model's definition) in place of
    the compiled Taylor-grid loop. The ratio (d)/(a) is the kernel's speed-up over a
    straightforward solve_ivp of the same model; the peaks of all three are printed.

Run: .venv/bin/python scripts/bench_dynamics.py [--runs 200] [--seed 1] [--skip-plain]
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import RK45

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.dynamics.integrator import RUNNING, evaluate, record_peaks, sequence_update
from rescue_craft_sim.vessel.fpso_motion import FpsoResponse
from rescue_craft_sim.craft.dynamics.statics import parameter_vector
from rescue_craft_sim.craft.simulation import (_peaks_from, initial_state, load_launch_config, simulate_ensemble,
                                               simulate_launch, wind_gusts_m_s)
from rescue_craft_sim.vessel.rao import load_rao_table
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import realise_waves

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


def numpy_wave_at(y, t, omega, k, amp, phase, cache, out):
    """The wave at the craft as the model defines it, ζ = Σ a cos(ωt + ky + ε) and the
    derivatives equations.wave_at returns, as vectorised NumPy sums (no Taylor grid)."""
    psi = omega * t + k * y + phase
    re, im = amp * np.cos(psi), amp * np.sin(psi)
    out[0] = re.sum()
    out[1] = -(omega * im).sum()
    out[2] = -(k * im).sum()
    out[3] = -(k * omega * re).sum()
    out[4] = -(omega * re).sum()
    out[5] = -(omega * omega * re).sum()
    out[6] = (omega * omega * im).sum()


def plain_worker(seed: int) -> None:
    """(d), run in a subprocess with NUMBA_DISABLE_JIT=1: prints one JSON line."""
    from numba import config as numba_config
    if not numba_config.DISABLE_JIT:
        raise SystemExit('--plain-worker needs NUMBA_DISABLE_JIT=1')
    from rescue_craft_sim.craft.dynamics import equations
    equations.wave_at = numpy_wave_at       # rhs looks it up at call time when not compiled
    sea = sea_state_by_number(5)
    config = load_launch_config('conventional')
    started, cpu_started = time.perf_counter(), time.process_time()
    peaks, n_rhs = solve_ivp_launch(config, sea, seed)
    wall, cpu = time.perf_counter() - started, time.process_time() - cpu_started
    print(json.dumps({'wall_s': wall, 'cpu_s': cpu, 'n_rhs': n_rhs, 'peaks': peaks.to_dict()}))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=200)
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--skip-plain', action='store_true', help='skip (d), the plain-NumPy solve_ivp')
    parser.add_argument('--plain-worker', action='store_true', help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.plain_worker:
        plain_worker(args.seed)
        return
    print(f'load average {os.getloadavg()[0]:.1f} (2 cores shared: wall times inflate with it)')
    sea = sea_state_by_number(5)
    config = load_launch_config('conventional')
    print(f'machine: {os.cpu_count()} cores; numba threads: {os.environ.get("NUMBA_NUM_THREADS", "all")}')
    started = time.perf_counter()
    simulate_launch(config, sea, args.seed)
    simulate_ensemble(load_launch_config('concept'), sea, [0, 1])
    print(f'first call (compile or load the cached kernel): {time.perf_counter() - started:.1f} s')

    times, cpus = [], []
    for _ in range(5):
        cpu_started = time.process_time()
        result = simulate_launch(config, sea, args.seed)
        cpus.append(time.process_time() - cpu_started)
        times.append(result.wall_time_s)
    single, single_cpu = float(np.median(times)), float(np.median(cpus))
    a = result.peaks
    print(f'(a) one conventional SS5 launch: {single:.3f} s wall ({single_cpu:.3f} s CPU) for '
          f'{a.simulated_s:.1f} s simulated = {a.simulated_s / single:.0f} simulated s per s '
          f'(median of 5); status {a.status}, {a.collision_count} collisions')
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
    plain = None
    if not args.skip_plain:
        env = dict(os.environ, NUMBA_DISABLE_JIT='1')
        done = subprocess.run([sys.executable, __file__, '--plain-worker', '--seed', str(args.seed)],
                              env=env, capture_output=True, text=True, check=True)
        plain = json.loads(done.stdout.strip().splitlines()[-1])
        print(f'(d) solve_ivp RK45 (rtol 1e-6, max_step 0.01 s), plain Python/NumPy model (no compiled '
              f'code): {plain["wall_s"]:.2f} s wall ({plain["cpu_s"]:.2f} s CPU), {plain["n_rhs"]} '
              f'right-hand sides; ratio (d)/(a) = {plain["wall_s"] / single:.0f} wall, '
              f'{plain["cpu_s"] / single_cpu:.0f} CPU')
    print('    peak                          kernel RK4   RK45 (c)    diff    RK45 (d)    diff')
    for name in PEAKS:
        va, vc = getattr(a, name), getattr(c, name)
        vd = plain['peaks'][name] if plain else float('nan')

        def rel(v: float) -> float:
            return (v - va) / abs(va) * 100 if va and math.isfinite(va) else float('nan')
        print(f'    {name:28s} {va:12.4g} {vc:10.4g} {rel(vc):+7.2f} % {vd:10.4g} {rel(vd):+7.2f} %')


if __name__ == '__main__':
    main()
