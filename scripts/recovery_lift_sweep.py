#!/usr/bin/env python3
"""Lift speed against re-contact and snap loads in a regular wave (MODEL.md §13.4, docs/recovery.md).

Runs the recovery at lift speeds that are fractions of the amplitude of the relative vertical
velocity between the suspension point and the water (craft.recovery.relative_motion_sigmas)
and prints, per seed and speed, the re-contact and snap counts after lift-off and the peak
wire tension after lift-off against MBL/6.

    PYTHONPATH=$PWD .venv/bin/python scripts/recovery_lift_sweep.py [--design concept] [--hs 2] [--tp 7]
"""
import argparse
import math
import sys
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.craft.recovery import relative_motion_sigmas  # noqa: E402
from rescue_craft_sim.craft.simulation import simulate_recovery  # noqa: E402
from rescue_craft_sim.sea.sea_states import SeaState  # noqa: E402

FACTORS = (0.25, 0.5, 0.75, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--design', default='conventional')
    parser.add_argument('--hs', type=float, default=2.0, help='regular wave height, m')
    parser.add_argument('--tp', type=float, default=7.0, help='regular wave period, s')
    parser.add_argument('--seeds', type=int, nargs='+', default=[3, 4], help='wave phases')
    args = parser.parse_args()
    config = load_launch_config(args.design)
    sea = SeaState(hs_m=args.hs, tp_s=args.tp, spectrum='regular')
    _, sigma_v = relative_motion_sigmas(config, sea)
    amplitude = math.sqrt(2.0) * sigma_v
    print(f'{args.design}, regular wave H {args.hs} m T {args.tp} s: relative velocity amplitude '
          f'{amplitude:.3f} m/s (2 sigma_v {2.0 * sigma_v:.3f} m/s)')
    print('seed  factor  v_lift_m_s  recontacts  snaps  tension/(MBL/6)')
    for seed in args.seeds:
        for factor in FACTORS:
            run = replace(config, recovery=replace(config.recovery, lift_speed_m_s=factor * amplitude))
            result = simulate_recovery(run, sea, seed)
            r = result.recovery
            assert r is not None
            print(f'{seed:4d}  {factor:6.2f}  {factor * amplitude:10.3f}  {r.recontact_count:10d}  '
                  f'{r.liftoff_snap_count:5d}  {r.liftoff_tension_mbl6_ratio:15.2f}  {result.peaks.status}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
