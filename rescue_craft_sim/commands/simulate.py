"""``rescue-craft-sim simulate``: one launch, its peaks, and optionally its time series."""
from __future__ import annotations

import argparse
import csv
import math
import os
from typing import Optional

from ..dynamics.layout import PHASES
from ..simulation import SERIES_COLUMNS, simulate_launch
from ..limits import POLICY_HELP, format_value, judge_launch_summary, load_limit_policy
from ..parameters import DESIGNS, load_launch_config
from .common import add_sea_arguments, print_json, sea_from_args, sea_to_dict

NAME = 'simulate'
HELP = 'simulate one launch (stowed to 5 s after release) and print its peaks'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--design', choices=DESIGNS, default='conventional')
    add_sea_arguments(parser)
    parser.add_argument('--seed', type=int, default=1, metavar='K')
    parser.add_argument('--dt', type=float, metavar='S', help='integration step, s (default config/numerics.yaml)')
    parser.add_argument('--config', metavar='DIR', help='config folder (default: the shipped config/)')
    parser.add_argument('--out', metavar='RUN.csv', help='write the time series (CSV) here')
    parser.add_argument('--rate', type=float, default=20.0, metavar='HZ',
                        help='time-series rate for --out (default 20)')
    parser.add_argument('--set', action='append', default=[], metavar='SECTION.KEY=VALUE',
                        help='override a parameter, e.g. --set winch.payout_speed_m_s=0.5 (repeatable)')
    parser.add_argument('--limits', metavar='NAME|FILE',
                        help=POLICY_HELP + '; the launch is judged against it')
    parser.add_argument('--json', action='store_true', help='print one JSON object')


def parse_overrides(items: list) -> dict:
    """``['winch.mode=continuous', 'wire.shock_absorber=false']`` → nested overrides (YAML scalars)."""
    import yaml
    overrides: dict = {}
    for item in items:
        key, sep, value = item.partition('=')
        section, dot, name = key.partition('.')
        if not sep or not dot or not section or not name:
            raise ValueError(f'--set {item!r}: expected SECTION.KEY=VALUE')
        overrides.setdefault(section, {})[name] = yaml.safe_load(value)
    return overrides


def _g(value: float) -> Optional[float]:
    return round(value, 4) if math.isfinite(value) else None


def peaks_summary(peaks, wall_time_s: float) -> dict:
    """The JSON object of issue 3 (and every peak besides)."""
    finite = lambda v: v if (not isinstance(v, float) or math.isfinite(v)) else None  # noqa: E731
    return {
        'design': peaks.design, 'seed': peaks.seed, 'status': peaks.status,
        'failure_reason': peaks.failure_reason,
        'time_to_water_s': finite(peaks.time_to_water_s),
        'release_time_s': finite(peaks.release_time_s),
        'release_keel_height_m': finite(peaks.release_keel_height_m),
        'launch': {'max_abs_accel_y_g': _g(peaks.launch_accel_y_max_g),
                   'max_abs_accel_z_g': _g(max(peaks.launch_accel_z_up_max_g, peaks.launch_accel_z_down_max_g)),
                   'accel_z_up_max_g': _g(peaks.launch_accel_z_up_max_g),
                   'accel_z_down_max_g': _g(peaks.launch_accel_z_down_max_g)},
        'splash': {'max_abs_accel_y_g': _g(peaks.splash_accel_y_max_g),
                   'max_abs_accel_z_g': _g(max(peaks.splash_accel_z_up_max_g, peaks.splash_accel_z_down_max_g)),
                   'accel_z_up_max_g': _g(peaks.splash_accel_z_up_max_g),
                   'accel_z_down_max_g': _g(peaks.splash_accel_z_down_max_g)},
        'wire_tension_max_kn': round(peaks.wire_tension_max_n / 1000.0, 3),
        'wire_tension_mbl_ratio': round(peaks.wire_tension_mbl_ratio, 4),
        'collisions': peaks.collision_count,
        'collision_force_max_kn': round(peaks.collision_force_max_n / 1000.0, 3),
        'collision_indentation_max_m': round(peaks.collision_indentation_max_m, 4),
        'hull_clearance_min_m': finite(round(peaks.hull_clearance_min_m, 4)),
        'slack_events': peaks.slack_events, 'snap_events': peaks.snap_events,
        'constant_tension_saturated_s': peaks.constant_tension_saturated_s,
        'boom_reached_time_s': finite(peaks.boom_reached_time_s),
        'simulated_s': round(peaks.simulated_s, 3),
        'wall_time_s': round(wall_time_s, 4),
    }


def run(args: argparse.Namespace) -> int:
    sea = sea_from_args(args)
    if args.seed < 0:
        raise ValueError(f'--seed must be >= 0, got {args.seed}')
    policy = load_limit_policy(args.limits)  # before the run: a bad name is a one-line error
    overrides = parse_overrides(args.set)
    if args.dt is not None:
        overrides.setdefault('numerics', {})['time_step_s'] = args.dt
    config = load_launch_config(args.design, args.config, overrides or None)
    if args.out and os.path.exists(args.out):
        raise ValueError(f'--out {args.out} exists: refusing to overwrite it')
    result = simulate_launch(config, sea, args.seed, output_rate_hz=args.rate if args.out else None)
    summary = peaks_summary(result.peaks, result.wall_time_s)
    summary['sea_state'] = sea_to_dict(sea)
    if config.sequence.timed_entry:   # what the hold was (the run's peaks do not say)
        from ..timed_entry import entry_plan
        plan = entry_plan(config, sea, config.sequence.winch_start_s)
        summary['timed_entry'] = {'hold_height_m': round(plan.hold_height_m, 4),
                                  'hold_reached_s': round(plan.hold_reached_s, 3),
                                  'resume_s': round(plan.resume_s, 3), 'entry_s': round(plan.entry_s, 3)}
    try:
        summary['judgement'] = judge_launch_summary(result.peaks, policy)
    except AttributeError as error:  # peaks without a field the policy judges: say so, never a GO
        summary['judgement'] = {'policy': policy.name or policy.source, 'outcome': None,
                                'reason': f'not judged: {error}'}
    if args.out:
        assert result.series is not None  # asked for with output_rate_hz
        with open(args.out, 'w', newline='', encoding='utf-8') as stream:
            writer = csv.writer(stream)
            names = SERIES_COLUMNS + ('slack',)
            writer.writerow(names)
            columns = [result.series[name] for name in names]
            for row in zip(*columns):
                writer.writerow([PHASES[int(v)] if name == 'phase' else
                                 (int(v) if name == 'slack' else f'{v:.9g}')
                                 for name, v in zip(names, row)])
        summary['series_file'] = args.out
    if args.json:
        print_json(summary)
    else:
        p = result.peaks
        print(f'{p.design} launch, {sea.name}, seed {p.seed}: {p.status}'
              + (f' ({p.failure_reason})' if p.failure_reason else ''))
        if p.status == 'diverged':
            print('  the run left physical bounds: its numbers are not valid')
        fmt = lambda v, unit: 'never' if v is None else f'{v:.2f} {unit}'  # noqa: E731
        if 'timed_entry' in summary:
            te = summary['timed_entry']
            print(f'  timed entry: hold {te["hold_height_m"]:.2f} m above the water from {te["hold_reached_s"]:.1f} s, '
                  f'pay out at {te["resume_s"]:.1f} s to enter at {te["entry_s"]:.1f} s (model time)')
        print(f'  water contact {fmt(summary["time_to_water_s"], "s")} after winch start, release at '
              f'{fmt(summary["release_time_s"], "s")}, keel {fmt(summary["release_keel_height_m"], "m")} '
              f'above the water at release')
        for phase in ('launch', 'splash'):
            v = summary[phase]
            print(f'  {phase:<6}: |a_y| max {v["max_abs_accel_y_g"]} g, a_z up {v["accel_z_up_max_g"]} g, '
                  f'down {v["accel_z_down_max_g"]} g')
        print(f'  wire tension max {summary["wire_tension_max_kn"]} kN ({summary["wire_tension_mbl_ratio"]:.3f} MBL), '
              f'slack {p.slack_events}, snaps {p.snap_events}')
        print(f'  collisions {p.collision_count}, max force {summary["collision_force_max_kn"]} kN, '
              f'min hull clearance {summary["hull_clearance_min_m"]} m')
        judged = summary['judgement']
        worse = [f'{n} {format_value(c["value"], c["unit"])}: {c["outcome"]}'
                 for n, c in judged.get('criteria', {}).items() if c['outcome'] != 'GO']
        print(f'  judged ({judged["policy"]} policy): {judged["outcome"] or judged["reason"]}'
              + (f' ({"; ".join(worse)})' if worse else ''))
        print(f'  {p.simulated_s:.1f} s simulated in {result.wall_time_s:.2f} s')
    return 0 if result.peaks.valid else 3
