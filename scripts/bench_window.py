#!/usr/bin/env python3
"""Benchmark: wall time of one launch-window search at the default horizon (MODEL.md §11).

Prints, per source (radar, motion-only), the time of the forecast (radar: 49 scans fitted by
least squares; motion: three AR fits with their held-out horizons) and of the window search
(19 nominal runs, then 4 x 25 ensemble runs), after a warm-up search so numba's one-off
compilation is reported apart. Target: <= 10 s per search on the 2-core machine, so that a
window is fresh well inside its predictable zone. Prints only; asserts nothing.

    .venv/bin/python scripts/bench_window.py [--sea-state 3] [--design conventional] [--seed 1] [--at 600]
"""
from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from rescue_craft_sim.fpso_motion import FpsoResponse  # noqa: E402
from rescue_craft_sim.launch_window import (MotionForecast, RadarForecast, WindowSettings,  # noqa: E402
                                            search_window)
from rescue_craft_sim.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.motion_prediction import fit_motion_forecaster  # noqa: E402
from rescue_craft_sim.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.rao import load_rao_table  # noqa: E402
from rescue_craft_sim.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.wave_prediction import fit_scans  # noqa: E402
from rescue_craft_sim.wave_radar import RadarSettings, WaveRadar  # noqa: E402
from rescue_craft_sim.waves import realise_waves  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sea-state', default='3')
    parser.add_argument('--design', default='conventional')
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--at', type=float, default=600.0)
    args = parser.parse_args()
    sea = sea_state_by_number(args.sea_state)
    config = load_launch_config(args.design)
    rao = load_rao_table(config.fpso.rao_path())
    policy = load_limit_policy()
    settings = WindowSettings()
    truth = realise_waves(sea, args.seed, config.waves)
    print(f'{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; {sea.name}, {args.design}, '
          f'horizon {settings.horizon_s:g} s every {settings.candidate_step_s:g} s, ensembles of '
          f'{settings.ensemble_runs} for now + {settings.ensemble_candidates} candidates')
    started = time.perf_counter()
    radar = WaveRadar(truth, RadarSettings(), seed=args.seed)
    warm = fit_scans(radar.history(args.at, 120.0), radar.settings, waves=config.waves)
    search_window(config, sea, RadarForecast(warm, rao, sea, config.waves, config.fpso), args.at, policy,
                  settings=WindowSettings(horizon_s=5.0, ensemble_runs=2, ensemble_candidates=1))
    print(f'warm-up (numba compile or cache load): {time.perf_counter() - started:.1f} s')
    for source in ('radar', 'motion'):
        t0 = time.perf_counter()
        if source == 'radar':
            scans = radar.history(args.at, 120.0)
            t_scan = time.perf_counter() - t0
            forecast = RadarForecast(fit_scans(scans, radar.settings, waves=config.waves), rao, sea,
                                     config.waves, config.fpso)
        else:
            dt = config.numerics.motion_sample_interval_s
            measured = FpsoResponse(truth, rao).motion(np.arange(0.0, args.at + 1e-9, dt))
            t_scan = time.perf_counter() - t0
            forecast = MotionForecast(fit_motion_forecaster(measured, args.at), rao, sea, config.waves)
        t_fit = time.perf_counter() - t0 - t_scan
        window = search_window(config, sea, forecast, args.at, policy, settings=settings,
                               nominal_seed=args.seed)
        timing = window.timings
        print(f'{source:<6}: inputs {t_scan:.2f} s, forecast {t_fit:.2f} s, search {window.wall_time_s:.2f} s '
              f'({timing["nominal_runs"]} nominal runs {timing["nominal_s"]:.2f} s, '
              f'{timing["ensemble_runs"]} ensemble runs {timing["ensemble_s"]:.2f} s); '
              f'forecast + search {t_fit + window.wall_time_s:.2f} s -> {window.message}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
