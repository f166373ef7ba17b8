#!/usr/bin/env python3
"""Where a launch's CPU time goes in the compiled kernel, by phase and by piece.

    .venv/bin/python scripts/profile_kernel.py phases [--design concept] [--runs 20] [--stride 1|2]
                                                      [--piece-s 0.5] [--repeat 1]
        kernel CPU per phase of the launch: each run advanced serially in pieces of piece-s
        model seconds (thread CPU time per piece, booked to the phase at the piece's start;
        --piece-s 80: one piece per run, the kernel total as an ensemble runs it)
    NUMBA_DISABLE_JIT=1 .venv/bin/python scripts/profile_kernel.py counts [--design concept] [--seed 1]
        per phase: right-hand-side evaluations, wave sums at the craft (the dry stride's anchors
        included), wave-grid refreshes
        (256 cos/sin each) and prescribed-tackle recomputations (plain Python, ~20 s a run)
    --directional (phases, counts): scripts/bench_directional.py's sea (two systems, the near field)
    .venv/bin/python scripts/profile_kernel.py pieces [--design concept]
        ns per call of the kernel's pieces at a state 20 s into the launch
    .venv/bin/python scripts/profile_kernel.py ensemble [--design concept] [--runs 200]
        a prediction's ensemble as it runs (all threads): wall and CPU of the per-run set-up
        (thread pool) and of the compiled ensemble; PYTHONPATH=<another checkout> times that one

Timing belongs here, not in tests. On a shared machine take the smallest of a few runs and
compare variants one after the other (CPU time per run rises with the load).
"""
from __future__ import annotations

import argparse
import collections
import math
import os
import time

import numpy as np

from rescue_craft_sim.craft import simulation as S
from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.sea.sea_states import sea_state_by_number

DIRECTIONAL_WAVES = {'direction_deg': 60.0, 'spreading_n': 4.0, 'swell_hs_m': 1.5, 'swell_tp_s': 13.0,
                     'swell_direction_deg': 120.0, 'swell_spreading_n': 10.0, 'near_field': 'bem'}
NAMES = {0.0: 'hang', 0.5: 'swing-out + settle', 1.0: 'lowering', 2.0: 'splash zone', 3.0: 'released'}


def _phase(ctl: np.ndarray) -> float:
    phase = float(ctl[L.C_PHASE])
    if phase == 1.0 and math.isnan(ctl[L.C_T_CRAFT_WINCH]):
        return 0.5          # the concept's boom swings out; the craft winch has not started
    return phase


def _config(args: argparse.Namespace):
    # (no override without --stride: a checkout before the option times too)
    overrides: dict = {'numerics': {'dry_stride': args.stride}} if args.stride else {}
    if args.directional:      # scripts/bench_directional.py's sea: two systems and the near field
        overrides['waves'] = DIRECTIONAL_WAVES
    return S.load_launch_config(args.design, overrides=overrides or None)


def phases(args: argparse.Namespace) -> None:
    from rescue_craft_sim.craft.dynamics.integrator import advance
    booked: dict = collections.defaultdict(lambda: [0.0, 0.0])    # phase -> [CPU s, model s]

    def serial(xs, ctls, peaks, k_ends, p, times, disps, vels, accs, w_omega, w_k, w_amp, w_phase,
               gusts, outs, filled, *luff_tab):
        got = np.zeros(xs.shape[0], dtype=np.int64)
        for r in range(xs.shape[0]):
            phase, k0, started = _phase(ctls[r]), peaks[r, L.K_STEPS], time.thread_time()
            got[r] = advance(xs[r], ctls[r], peaks[r], int(k_ends[r]), p, times, disps[r], vels[r],
                             accs[r], w_omega[r], w_k[r], w_amp[r], w_phase[r], gusts[r], outs[r],
                             filled[r], *luff_tab)
            booked[phase][0] += time.thread_time() - started
            booked[phase][1] += (peaks[r, L.K_STEPS] - k0) * p[L.P_DT]
        return got
    S._HORIZON_CHUNK_S = args.piece_s
    S._advance_many = serial
    config, sea = _config(args), sea_state_by_number(args.sea_state)
    S.simulate_ensemble(config, sea, [9999, 9998])       # compile / load the cache
    best: dict = {}
    for _ in range(args.repeat):      # the repetition with the least kernel CPU
        booked.clear()
        S.simulate_ensemble(config, sea, list(range(1, args.runs + 1)))
        if not best or sum(c for c, _ in booked.values()) < sum(c for c, _ in best.values()):
            best = {k: list(v) for k, v in booked.items()}
    booked = best
    total = sum(cpu for cpu, _ in booked.values())
    print(f'{args.design}, sea state {args.sea_state}, {args.runs} runs (least of {args.repeat}), '
          f'pieces of {args.piece_s} s, stride {args.stride}, load average {os.getloadavg()[0]:.1f}')
    for phase in sorted(booked):
        cpu, model = booked[phase]
        steps = model / config.numerics.time_step_s
        print(f'  {NAMES[phase]:20s} {cpu / args.runs * 1e3:6.2f} ms CPU/run  {model / args.runs:5.1f} s '
              f'simulated  {cpu / steps * 1e6:5.2f} us per 5 ms step  {100 * cpu / total:5.1f} %')
    print(f'  {"kernel":20s} {total / args.runs * 1e3:6.2f} ms CPU/run')


def counts(args: argparse.Namespace) -> None:
    if os.environ.get('NUMBA_DISABLE_JIT', '0') in ('', '0'):
        raise SystemExit('counts: run with NUMBA_DISABLE_JIT=1 (the counters wrap the plain-Python kernel)')
    from rescue_craft_sim.craft.dynamics import equations as E, integrator as I
    tally: dict = collections.defaultdict(collections.Counter)
    current = {'phase': 0.0}
    rhs, wave_at, luff = E.rhs, E.wave_at, E.luff_unstretched_m

    def counted_rhs(t, x, ctl, *rest):
        current['phase'] = _phase(ctl)
        tally[current['phase']]['rhs'] += 1
        return rhs(t, x, ctl, *rest)

    def counted_wave_at(y, t, omega, k, amp, phase, cache, out):
        c = tally[current['phase']]
        c['wave sums'] += 1
        t_ref = math.floor(t / E.WAVE_REF_DT_S + 0.5) * E.WAVE_REF_DT_S
        y_ref = math.floor(y / E.WAVE_REF_DY_M + 0.5) * E.WAVE_REF_DY_M
        other = 3 + 6 * omega.size     # wave_at keeps two grid points
        c['grid refreshes'] += (cache[2] < 0.5 or cache[0] != t_ref or cache[1] != y_ref) and not (
            cache[other + 2] > 0.5 and cache[other] == t_ref and cache[other + 1] == y_ref)
        return wave_at(y, t, omega, k, amp, phase, cache, out)

    def counted_luff(p, ctl, t):
        tally[current['phase']]['tackle lengths'] += 1
        return luff(p, ctl, t)
    E.rhs = I.rhs = counted_rhs
    E.wave_at, E.luff_unstretched_m = counted_wave_at, counted_luff
    I.wave_at = counted_wave_at      # the dry stride's anchors too
    peaks = S.simulate_ensemble(_config(args), sea_state_by_number(args.sea_state), [args.seed])[0]
    print(f'{args.design}, sea state {args.sea_state}, seed {args.seed} ({peaks.status}), stride {args.stride}')
    for phase in sorted(tally):
        print(f'  {NAMES[phase]:20s} ' + '  '.join(f'{k} {v:6d}' for k, v in sorted(tally[phase].items())))


def pieces(args: argparse.Namespace) -> None:
    from numba import njit
    from rescue_craft_sim.craft.dynamics import equations as E
    from rescue_craft_sim.craft.dynamics.integrator import advance
    from rescue_craft_sim.craft.dynamics.statics import parameter_vector
    from rescue_craft_sim.vessel.fpso_motion import FpsoResponse
    from rescue_craft_sim.vessel.rao import load_rao_table
    from rescue_craft_sim.sea.waves import realise_waves
    if args.directional:
        raise SystemExit('pieces: a beam sea only (--directional: use phases or counts)')
    config, sea = _config(args), sea_state_by_number(args.sea_state)
    waves = realise_waves(sea, 1, config.waves)
    p = parameter_vector(config, waves.max_elevation_bound_m)
    timing = S.launch_timing(config)
    x, ctl, peaks = S.initial_state(config, p, timing)
    grid = np.arange(-2, 2400) * config.numerics.motion_sample_interval_s
    motion = FpsoResponse(waves, load_rao_table(config.fpso.rao_path())).motion(grid)
    first, gusts = S.wind_gusts_m_s(sea, 1, config, timing.run_start_s, timing.run_start_s + 200.0)
    p[L.P_GUST_FIRST_INDEX] = first
    w = (waves.omega_rad_s, waves.wavenumber_rad_m, waves.amplitude_m, waves.phase_rad)
    kin = (grid, motion.displacement, motion.velocity, motion.acceleration)
    advance(x, ctl, peaks, S.last_step(ctl, p, timing.run_start_s + 20.0), p, *kin, *w, gusts,
            np.zeros((0, 2 + L.N_DIAG)), 0, E.no_luff_table())
    t = ctl[L.C_RUN_START] + peaks[L.K_STEPS] * p[L.P_DT]

    @njit
    def rhs_loop(n, t, step, x, ctl, p, times, disp, vel, acc, w0, w1, w2, w3, gusts, gate):
        hint = np.zeros(1, dtype=np.int64)
        work = np.zeros(E.WORK_SIZE)
        cache = np.zeros(E.wave_cache_size(w0.size))
        dx, diag, table, total = np.empty(x.size), np.empty(L.N_DIAG), E.no_luff_table(), 0.0
        for i in range(n):
            work[E.W_GATE_ON] = gate
            E.rhs(t + i * step, x, ctl, p, times, disp, vel, acc, hint, w0, w1, w2, w3, gusts, table,
                  cache, work, dx, diag)
            total += dx[6]
        return total

    @njit
    def luff_loop(n, t, p, ctl):
        total = 0.0
        for i in range(n):
            length, rate = E.luff_unstretched_m(p, ctl, t + i * 1e-6)
            total += length + rate
        return total

    @njit
    def wave_loop(n, y, dy, w0, w1, w2, w3):
        cache, out, total = np.zeros(E.wave_cache_size(w0.size)), np.zeros(7), 0.0
        for i in range(n):
            E.wave_at(y + i * dy, 100.0, w0, w1, w2, w3, cache, out)
            total += out[0]
        return total

    def bench(name, fn, *fargs, n=100_000):
        fn(10, *fargs)
        best = min(_timed(fn, n, *fargs) for _ in range(5))
        print(f'  {name:52s} {best / n * 1e9:8.1f} ns')
    print(f'{args.design}: t = {t:.2f} s, phase {NAMES[_phase(ctl)]}, load average {os.getloadavg()[0]:.1f}')
    state = (x, ctl, p, *kin, *w, gusts)
    bench('right-hand side, dry, its time\'s inputs kept', rhs_loop, t, 0.0, *state, 1.0)
    bench('right-hand side, dry, a new time each call', rhs_loop, t, 1e-6, *state, 1.0)
    if args.design == 'concept':
        bench('prescribed tackle length and rate (luff_unstretched_m)', luff_loop, t, p, ctl)
    bench('wave at the craft, same grid point (carry + 7 sums)', wave_loop, 30.0, 1e-9, *w, n=20_000)
    bench('wave at the craft, a new grid point (+ 256 cos/sin)', wave_loop, 30.0, 0.05, *w, n=5_000)


def ensemble(args: argparse.Namespace) -> None:
    from rescue_craft_sim.decision import prediction as P
    from rescue_craft_sim.decision.limits import load_limit_policy
    spent: dict = collections.defaultdict(lambda: [0.0, 0.0])

    def timed(name, fn):
        def wrapper(*fargs, **kwargs):
            wall, cpu = time.perf_counter(), time.process_time()
            try:
                return fn(*fargs, **kwargs)
            finally:
                spent[name][0] += time.perf_counter() - wall
                spent[name][1] += time.process_time() - cpu
        return wrapper
    S._map_runs = timed('per-run set-up (thread pool)', S._map_runs)
    S._advance_many = timed('compiled ensemble', S._advance_many)
    config = _config(args)
    sea, policy = sea_state_by_number(args.sea_state), load_limit_policy()
    P.predict_launch(config, sea, P.ensemble_seeds(10_000, 2), policy)
    spent.clear()
    load, wall, cpu = os.getloadavg()[0], time.perf_counter(), time.process_time()
    P.predict_launch(config, sea, P.ensemble_seeds(1, args.runs), policy)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f'{args.design}, {args.runs} runs: {wall:.2f} s wall, {cpu:.2f} s CPU ({cpu / args.runs * 1e3:.1f} ms '
          f'per run), load average {load:.1f}')
    for name, (w, c) in spent.items():
        print(f'  {name:30s} {w:6.2f} s wall {c:6.2f} s CPU ({c / args.runs * 1e3:5.2f} ms per run)')


def _timed(fn, n, *fargs) -> float:
    started = time.thread_time()
    fn(n, *fargs)
    return time.thread_time() - started


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('what', choices=('phases', 'counts', 'pieces', 'ensemble'))
    parser.add_argument('--design', default='concept', choices=('conventional', 'concept'))
    parser.add_argument('--sea-state', default='5')
    parser.add_argument('--directional', action='store_true',
                        help='the directional sea of scripts/bench_directional.py (two systems, the near field)')
    parser.add_argument('--runs', type=int, default=20)
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--stride', type=int, choices=(1, 2, 4),
                        help='numerics.dry_stride (default: config/numerics.yaml)')
    parser.add_argument('--piece-s', type=float, default=0.5, help='phases: model seconds per advance call')
    parser.add_argument('--repeat', type=int, default=1, help='phases: repetitions, the least CPU is shown')
    args = parser.parse_args()
    {'phases': phases, 'counts': counts, 'pieces': pieces, 'ensemble': ensemble}[args.what](args)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
