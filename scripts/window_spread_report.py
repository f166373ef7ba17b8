#!/usr/bin/env python3
"""The window members' spread against the forecast's error in a short-crested sea (MODEL.md §12.6).

Per seed: the polar scans of the last 120 s at ``--at``, the fit (``--fit``), and over
0-``--lead`` s ahead the RMS error of its prediction of the wave at the FPSO and of the nock's
vertical motion against the truth, beside the spread (RMS over time of the std over
``--draws`` members) of the ensemble members' error draws, the predictable zone not applied:

- ``covariance``: the fit's least-squares covariance (``WaveForecast.perturbed``; the line fit's
  members and the directional fit's before its own error model);
- ``fit of a sea``: the directional fit's members (``FitEstimator``): the fit corrected by its
  own fit of a random sea of the sea state, plus that sea (its every component).

Members draw from the window's stream of each member seed. Prints only.

    .venv/bin/python scripts/window_spread_report.py [--seeds 4] [--spreading 4] [--fit directional]
"""
from __future__ import annotations

import argparse
import dataclasses
import os

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.sea.wave_radar import RadarSettings, WaveRadar, sector_centre_deg, system_directions  # noqa: E402
from rescue_craft_sim.sea.waves import realise_waves  # noqa: E402
from rescue_craft_sim.vessel.fpso_motion import fpso_rao_for  # noqa: E402
from rescue_craft_sim.windows.directional_fit import polar_forecast  # noqa: E402
from rescue_craft_sim.windows.launch_window import WINDOW_STREAM_KEY  # noqa: E402
from rescue_craft_sim.windows.wave_prediction import (PredictionSettings, combine_fields,  # noqa: E402
                                                      predicted_quantity)


def rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(values))))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sea-state', default='3')
    parser.add_argument('--seeds', type=int, default=4)
    parser.add_argument('--first-seed', type=int, default=1)
    parser.add_argument('--at', type=float, default=600.0)
    parser.add_argument('--lead', type=float, default=90.0)
    parser.add_argument('--draws', type=int, default=15)
    parser.add_argument('--spreading', type=float, default=4.0)
    parser.add_argument('--wave-dir', type=float, default=90.0)
    parser.add_argument('--fit', default='directional', choices=('directional', 'long-crested'))
    args = parser.parse_args()
    sea = sea_state_by_number(args.sea_state)
    base = load_launch_config('conventional')
    waves = dataclasses.replace(base.waves, spreading_n=args.spreading, direction_deg=args.wave_dir)
    radar_settings = RadarSettings(scan='polar')
    print(f'{sea.name}, cos^{args.spreading:g} from {args.wave_dir:g} deg, {args.fit} fit, now {args.at:g} s, '
          f'0-{args.lead:g} s ahead, {args.draws} draws; RMS error / spread of the draws, m')
    print('| seed | quantity | forecast RMS error | covariance draws | fit-of-a-sea draws |')
    print('|---|---|---|---|---|')
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        truth = realise_waves(sea, seed, waves)
        rao = fpso_rao_for(base.fpso, truth, base.folder)
        radar = WaveRadar(truth, radar_settings, seed=seed)
        scans = radar.polar_history(args.at, 120.0, sector_centre_deg(radar_settings, system_directions(sea, waves)))
        forecast = polar_forecast(scans, radar_settings, sea, PredictionSettings(fit=args.fit), waves)
        t = forecast.fit_time_s + np.arange(0.0, args.lead, 0.5)
        covariance, fitted_sea = [], []
        for m in range(args.draws):
            rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(1000 * seed + m,
                                                                             spawn_key=(WINDOW_STREAM_KEY,))))
            covariance.append(forecast.perturbed(rng))
            if forecast.member_error is not None:
                other = realise_waves(sea, 1_000_000 + 1000 * seed + m, waves)
                fitted_sea.append(combine_fields([forecast.member_error.member_field(forecast.field, other, rng),
                                                  other]))
        for q in ('wave', 'nock'):
            def series(field: object) -> np.ndarray:
                return predicted_quantity(field, q, t, rao, base.fpso)  # type: ignore[arg-type]
            error = rms(series(forecast.field) - series(truth))
            spreads = [rms(np.std(np.array([series(f) for f in draws]), axis=0)) if draws else float('nan')
                       for draws in (covariance, fitted_sea)]
            print(f'| {seed} | {q} | {error:.3f} | {spreads[0]:.3f} | {spreads[1]:.3f} |')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
