#!/usr/bin/env python3
"""Where can launch timing help? Random and oracle starts of the TRUE launch per sea state.

For each DESIGN:SEA_STATE cell and seeds 1..N: the true launch (the nominal run on the
true sea, perfect prediction, the scenario's gusts) at each of 19 winch starts every 5 s
from 600 s; "random" is the mean over the starts, "oracle" the best of them (exceedance:
any NO-GO level reached; ``*_go``: strict GO, no CAUTION either). Timing cannot help where
oracle = random (every start fine, or every start NO-GO); MODEL.md §11's validation belongs
where random starts exceed 20-80 % of the time. Appends to (or creates) the JSON file:

    .venv/bin/python scripts/window_starts.py OUT.json 3 conventional:4 concept:7
"""
from __future__ import annotations

import json
import os
import sys
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from rescue_craft_sim.windows.launch_window import (RadarForecast, WindowSettings, nominal_runs,  # noqa: E402
                                            run_exceeds, run_level)
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.vessel.rao import load_rao_table  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.craft.simulation import load_launch_config  # noqa: E402
from rescue_craft_sim.windows.wave_prediction import WaveForecast  # noqa: E402
from rescue_craft_sim.sea.waves import realise_waves  # noqa: E402

AT_S = 600.0
STARTS_S = [AT_S + 5.0 * k for k in range(19)]


def main() -> int:
    if len(sys.argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    out_path, seeds, cells = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    policy = load_limit_policy()
    out = json.load(open(out_path)) if os.path.exists(out_path) else {}
    for cell in cells:
        design, ss = cell.split(':')
        config = load_launch_config(design)
        rao = load_rao_table(config.fpso.rao_path())
        sea = sea_state_by_number(ss)
        started = time.perf_counter()
        rows = []
        for seed in range(1, seeds + 1):
            truth = realise_waves(sea, seed, config.waves)
            forecast = RadarForecast(WaveForecast.perfect_from(truth, AT_S), rao, sea, config.waves, config.fpso)
            peaks = nominal_runs(config, sea, forecast, AT_S, STARTS_S, seed, WindowSettings())
            exceed = np.array([run_exceeds(p, policy, design) for p in peaks], float)
            go = np.array([run_level(p, policy, design) == 'GO' for p in peaks], float)
            rows.append({'random': exceed.mean(), 'oracle': exceed.min(), 'random_go': go.mean(),
                         'oracle_go': go.max()})
        summary = {k: float(np.mean([r[k] for r in rows])) for k in ('random', 'oracle', 'random_go', 'oracle_go')}
        out[f'{design}:{ss}'] = {'n_seeds': seeds, **summary, 'wall_s': time.perf_counter() - started}
        print(cell, out[f'{design}:{ss}'], flush=True)
        with open(out_path, 'w', encoding='utf-8') as stream:
            json.dump(out, stream, indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main())
