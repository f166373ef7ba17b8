#!/usr/bin/env python3
"""Prediction error of the radar fits against lead in short-crested seas (MODEL.md §12.6).

For each spreading (cos^n, n = 2, 4, 10, and long-crested) and seed: the polar scans of the
last 120 s at ``--at`` (default radar settings), the directional fit and the long-crested fit
(v4's, of the ray along the sector's centre) of the same scans, and the correlation and RMS
error / std of the truth of the predicted wave at the FPSO CoG and nock vertical motion,
pooled over the seeds, per lead bin, inside each fit's own predictable zone. Prints only.

    .venv/bin/python scripts/radar_2d_report.py [--seeds 5] [--sea-state 3] [--spreadings 2,4,10,lc]
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.sea.wave_radar import RadarSettings, WaveRadar, sector_centre_deg, system_directions  # noqa: E402
from rescue_craft_sim.sea.waves import realise_waves  # noqa: E402
from rescue_craft_sim.vessel.fpso_motion import fpso_rao_for  # noqa: E402
from rescue_craft_sim.windows.directional_fit import polar_forecast  # noqa: E402
from rescue_craft_sim.windows.wave_prediction import PredictionSettings, predicted_quantity  # noqa: E402

LEADS = ((0, 10), (10, 20), (20, 30), (30, 45), (45, 60), (60, 90), (90, 120))
QUANTITIES = ('wave', 'nock')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sea-state', default='3')
    parser.add_argument('--seeds', type=int, default=5)
    parser.add_argument('--first-seed', type=int, default=1)
    parser.add_argument('--at', type=float, default=600.0)
    parser.add_argument('--spreadings', default='2,4,10,lc')
    args = parser.parse_args()
    sea = sea_state_by_number(args.sea_state)
    base = load_launch_config('conventional')
    radar_settings = RadarSettings(scan='polar')
    print(f'{sea.name}, seeds {args.first_seed}..{args.first_seed + args.seeds - 1}, now {args.at:g} s, '
          f'{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; corr / RMS error ÷ std, inside the zone')
    print('| sea | fit | quantity | ' + ' | '.join(f'{a}–{b} s' for a, b in LEADS) + ' | fit wall s |')
    print('|---|---|---|' + '---|' * (len(LEADS) + 1))
    for label in args.spreadings.split(','):
        n = None if label == 'lc' else float(label)
        waves = dataclasses.replace(base.waves, spreading_n=n)
        config = dataclasses.replace(base, waves=waves)
        pooled = {(fit, q): {lead: ([], []) for lead in LEADS} for fit in ('directional', 'long-crested')
                  for q in QUANTITIES}
        walls = {'directional': [], 'long-crested': []}
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            truth = realise_waves(sea, seed, waves)
            rao = config.rao if truth.is_beam else fpso_rao_for(config.fpso, truth, config.folder)
            radar = WaveRadar(truth, radar_settings, seed=seed)
            centre = sector_centre_deg(radar_settings, system_directions(sea, waves))
            scans = radar.polar_history(args.at, 120.0, centre)
            for fit in ('directional', 'long-crested'):
                t0 = time.perf_counter()
                forecast = polar_forecast(scans, radar_settings, sea, PredictionSettings(fit=fit), waves)
                walls[fit].append(time.perf_counter() - t0)
                for q in QUANTITIES:
                    zone = forecast.zone(q, rao, config.fpso)
                    tau = np.arange(0.0, 120.0, 0.5)
                    t = forecast.fit_time_s + tau
                    pred = predicted_quantity(forecast.field, q, t, rao, config.fpso)
                    true = predicted_quantity(truth, q, t, rao, config.fpso)
                    inside = zone.contains(tau)
                    for lead in LEADS:
                        at = inside & (tau >= lead[0]) & (tau < lead[1])
                        pooled[(fit, q)][lead][0].append(pred[at])
                        pooled[(fit, q)][lead][1].append(true[at])
        for (fit, q), by_lead in pooled.items():
            cells = []
            for lead in LEADS:
                p, tr = (np.concatenate(v) for v in by_lead[lead])
                cells.append('—' if p.size < 10 else
                             f'{np.corrcoef(p, tr)[0, 1]:.2f}/{np.sqrt(np.mean((p - tr) ** 2)) / np.std(tr):.2f}')
            sea_label = 'long-crested' if n is None else f'n = {n:g}'
            print(f'| {sea_label} | {fit} | {q} | ' + ' | '.join(cells) + f' | {np.median(walls[fit]):.1f} |')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
