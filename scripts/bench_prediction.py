#!/usr/bin/env python3
"""Benchmark: how long a 200-launch prediction takes for sea state 5, each design.

Prints wall times (target <= 15 s per design on the 2-core machine) for
  (a) the prediction from the sea-state parameters (predict_launch: ensemble + exceedance
      statistics + decision), and
  (b) the prediction from a measured 20-min FPSO-motion window (LaunchAdvisor.predict:
      stationarity check, Welch estimate, 200 coherent re-syntheses, ensemble, decision),
after a small warm-up ensemble so numba's one-off compilation is reported apart.

    .venv/bin/python scripts/bench_prediction.py [--runs 200] [--sea-state 5] [--config DIR]
                                                 [--added-mass none|inertia|momentum|lagrangian]
                                                 [--no-measured]
"""
from __future__ import annotations

import argparse
import os
import time

# One BLAS thread, as rescue-craft-sim and scripts/environment.sh set it: threaded OpenBLAS
# spins on the busy cores and made a 200-run concept prediction cost twice the CPU
# (docs/dynamics.md). Set before numpy loads.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from rescue_craft_sim.decision.advisory import (LaunchAdvisor, advisory_from_prediction,  # noqa: E402
                                                load_advisor_settings)
from rescue_craft_sim.vessel.fpso_motion import fpso_response  # noqa: E402
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.craft.parameters import ADDED_MASS_MODES, load_launch_config  # noqa: E402
from rescue_craft_sim.decision.prediction import ensemble_seeds, predict_launch  # noqa: E402
from rescue_craft_sim.vessel.rao import load_rao_table  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.sea.waves import realise_waves  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--runs', type=int, default=200)
    parser.add_argument('--sea-state', default='5')
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--config', help='model parameter folder (default config/)')
    parser.add_argument('--added-mass', choices=ADDED_MASS_MODES,
                        help='splash-zone added-mass form (default: config/craft.yaml, inertia)')
    parser.add_argument('--no-measured', action='store_true', help='skip the measured-window route')
    args = parser.parse_args()
    overrides = {'craft': {'added_mass': args.added_mass}} if args.added_mass else None
    sea = sea_state_by_number(args.sea_state)
    policy = load_limit_policy()
    seeds = ensemble_seeds(args.seed, args.runs)
    print(f'{args.runs}-launch prediction, {sea.name} (Hs {sea.hs_m} m, Tp {sea.tp_s} s), '
          f'{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} (other load inflates wall '
          f'times; CPU time / cores is the wall time the machine would take idle)')
    for design in ('conventional', 'concept'):
        config = load_launch_config(design, args.config, overrides=overrides)
        started = time.perf_counter()
        predict_launch(config, sea, ensemble_seeds(10_000, 2), policy)
        warm = time.perf_counter() - started
        started, cpu_started = time.perf_counter(), time.process_time()
        prediction = predict_launch(config, sea, seeds, policy)
        advisory = advisory_from_prediction(prediction, policy, 0.0)
        wall, cpu = time.perf_counter() - started, time.process_time() - cpu_started
        print(f'  {design:<12} sea-state prediction : {wall:6.2f} s wall, {cpu:6.2f} s CPU '
              f'({args.runs / wall:5.1f} launches/s; warm-up/compile {warm:.1f} s)  -> {advisory.level}, '
              f'{prediction.n_valid} valid, {len(prediction.failures)} failed; target <= 15 s: '
              f'{"met" if wall <= 15 else "MISSED"}')
        if args.no_measured:
            continue
        # measured window: 20 min of FPSO motion at 4 Hz from the RAO response of another seed
        settings = load_advisor_settings(overrides={'n_runs': args.runs, 'seed': args.seed, 'source': 'measured'})
        advisor = LaunchAdvisor(settings, sea, design, launch_config=config, policy=policy)
        response = fpso_response(realise_waves(sea, 424242, config.waves), load_rao_table(config.fpso.rao_path()))
        t = np.arange(0.0, settings.min_window_s + 1.0, 0.25)
        motion = response.motion(t)
        for i, ti in enumerate(t):
            advisor.add_motion(ti, motion.displacement[:, i], motion.velocity[:, i], motion.acceleration[:, i])
        started, cpu_started = time.perf_counter(), time.process_time()
        advisory = advisor.predict(float(t[-1]))
        wall, cpu = time.perf_counter() - started, time.process_time() - cpu_started
        print(f'  {design:<12} measured-window pred.: {wall:6.2f} s wall, {cpu:6.2f} s CPU  -> {advisory.level} '
              f'(source {advisory.values.get("source")}); target <= 15 s: {"met" if wall <= 15 else "MISSED"}')
        # the two routes should predict alike (same sea, the window from the RAO response)
        print(f'    {"criterion":<22}{"P(NO-GO) sea":>14}{"window":>9}{"P50 sea":>12}{"window":>12}')
        for name, item in prediction.criteria.items():
            if f'{name}.p_exceed' not in advisory.values:
                continue  # the measured prediction did not run (its reason is printed above)
            advisory_p = 100 * float(advisory.values[name + ".p_exceed"])
            print(f'    {name:<22}{100 * item.p_exceed:>13.1f}%{advisory_p:>8.1f}%'
                  f'{item.p50:>12.4g}{float(advisory.values[name + ".p50"]):>12.4g}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
