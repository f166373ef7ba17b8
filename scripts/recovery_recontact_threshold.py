#!/usr/bin/env python3
"""The re-contact threshold in a regular wave against the keel that outruns the water (MODEL.md §13.4,
docs/recovery.md).

Per seed (wave phase): the lowest lift speed above which no run re-contacts (a 0.05 grid of the
relative velocity's amplitude a ω from 0.3 to 1.5, then bisected), the lift-off phase θ0 of the run
at that speed, and the analytic threshold recontact_speed_ratio(θ0, head start / a) without and with
the keel's head start (its height at lift-off plus the wire's stretch beyond the weight), and with
the craft's pendulum swing from its wire angle at lift-off (the last column's ratio is against that).

    PYTHONPATH=$PWD .venv/bin/python scripts/recovery_recontact_threshold.py [--design concept] [--seeds 1 2 3]
"""
import argparse
import math
import sys
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.craft.recovery import (liftoff_swing, recontact_speed_ratio,  # noqa: E402
                                             regular_wave_liftoff, relative_motion_sigmas)
from rescue_craft_sim.craft.simulation import simulate_recovery  # noqa: E402
from rescue_craft_sim.sea.sea_states import SeaState  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--design', default='conventional')
    parser.add_argument('--hs', type=float, default=2.0, help='regular wave height, m')
    parser.add_argument('--tp', type=float, default=7.0, help='regular wave period, s')
    parser.add_argument('--seeds', type=int, nargs='+', default=list(range(1, 9)), help='wave phases')
    args = parser.parse_args()
    config = load_launch_config(args.design)
    sea = SeaState(hs_m=args.hs, tp_s=args.tp, spectrum='regular')
    omega = 2.0 * math.pi / args.tp
    amplitude_v = math.sqrt(2.0) * relative_motion_sigmas(config, sea)[1]
    cut = config.recovery.alongside_s + 35.0     # re-contact ends where the hoist starts, well before

    def run(seed: int, factor: float, rate_hz=None):
        lift = replace(config.recovery, lift_speed_m_s=factor * amplitude_v, max_duration_s=cut)
        return simulate_recovery(replace(config, recovery=lift), sea, seed, output_rate_hz=rate_hz)

    print(f'{args.design}, regular wave H {args.hs} m T {args.tp} s: a omega = {amplitude_v:.3f} m/s')
    print('seed  threshold/(a omega)  lift-off phase (deg)  rigid line  with head start  wire angle (deg)'
          '  with swing  sim/analytic')
    for seed in args.seeds:
        wet = [f for f in np.round(np.arange(0.30, 1.51, 0.05), 2) if run(seed, float(f)).recovery.recontact_count]
        if not wet:
            print(f'{seed:4d}  no re-contact from 0.3 up')
            continue
        below, above = float(max(wet)), float(max(wet)) + 0.05
        for _ in range(6):
            trial = 0.5 * (below + above)
            if run(seed, trial).recovery.recontact_count:
                below = trial
            else:
                above = trial
        result = run(seed, above, 100.0)
        phase, head_m, amplitude_m = regular_wave_liftoff(config, result.series, omega,
                                                          result.recovery.first_liftoff_s)
        rigid = recontact_speed_ratio(phase)
        started = recontact_speed_ratio(phase, head_m / amplitude_m)
        swing = liftoff_swing(config, result.series, result.recovery.first_liftoff_s)
        swung = recontact_speed_ratio(phase, head_m / amplitude_m, swing, amplitude_m, omega)
        wrapped = math.degrees((phase + math.pi) % (2.0 * math.pi) - math.pi)
        print(f'{seed:4d}  {above:19.3f}  {wrapped:20.0f}  {rigid:10.3f}  {started:15.3f}  '
              f'{math.degrees(swing.angle_rad):16.1f}  {swung:10.3f}  {above / swung:12.3f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
