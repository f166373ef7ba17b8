#!/usr/bin/env python3
"""Benchmark: what a recovery run costs against a launch (MODEL.md §13), each design.

The same ensemble (seeds, sea state, policy) predicted as a launch and as a recovery through
``predict_launch(..., operation=...)``, the advisor's own route. Prints per design: wall and CPU
time of the ensemble, runs per second, the simulated seconds per run (a recovery lies alongside,
hooks on, lifts off and hoists to the stow: longer than a launch's lowering and sail-away) and
the CPU cost per simulated second, so a difference in cost can be told from a difference in
length. A warm-up ensemble first keeps numba's one-off compilation apart.

    .venv/bin/python scripts/bench_recovery_cost.py [--runs 50] [--sea-state 3] [--seed 1]
"""
from __future__ import annotations

import argparse
import os
import time

# One BLAS thread, as rescue-craft-sim sets it (scripts/bench_prediction.py says why).
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.craft.simulation import simulate_launch, simulate_recovery  # noqa: E402
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.decision.prediction import ensemble_seeds, predict_launch  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402

OPERATIONS = ('launch', 'recovery')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--runs', type=int, default=50)
    parser.add_argument('--sea-state', default='3')
    parser.add_argument('--seed', type=int, default=1)
    args = parser.parse_args()
    sea = sea_state_by_number(args.sea_state)
    policy = load_limit_policy()
    seeds = ensemble_seeds(args.seed, args.runs)
    print(f'{args.runs}-run ensembles, {sea.name} (Hs {sea.hs_m} m, Tp {sea.tp_s} s), {os.cpu_count()} cores, '
          f'load average {os.getloadavg()[0]:.1f} at the start (other load inflates wall times, not CPU times)')
    print(f'  {"design":<13}{"operation":<10}{"wall s":>8}{"CPU s":>8}{"runs/s":>8}{"sim s/run":>11}'
          f'{"CPU ms per sim s":>18}  outcome')
    for design in ('conventional', 'concept'):
        config = load_launch_config(design)
        cpu_per_run = {}
        for operation in OPERATIONS:
            predict_launch(config, sea, ensemble_seeds(10_000, 2), policy, operation=operation)   # warm-up
            simulate = simulate_launch if operation == 'launch' else simulate_recovery
            # the simulated length of a run: a few single runs of the same seeds, outside the timing
            simulated_s = sum(simulate(config, sea, seed).peaks.simulated_s for seed in seeds[:5]) / len(seeds[:5])
            started, cpu_started = time.perf_counter(), time.process_time()
            prediction = predict_launch(config, sea, seeds, policy, operation=operation)
            wall, cpu = time.perf_counter() - started, time.process_time() - cpu_started
            cpu_per_run[operation] = cpu / args.runs
            print(f'  {design:<13}{operation:<10}{wall:8.2f}{cpu:8.2f}{args.runs / wall:8.1f}{simulated_s:11.1f}'
                  f'{1e3 * cpu / args.runs / simulated_s:18.2f}  {prediction.n_valid} valid')
        print(f'  {design:<13}a recovery run costs {cpu_per_run["recovery"] / cpu_per_run["launch"]:.2f} '
              'launch runs (CPU)')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
