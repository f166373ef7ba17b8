"""``rescue-craft-sim simulate``: one launch, its peaks, and optionally its time series."""
from __future__ import annotations

import argparse
import csv
import math
import os
import tempfile
from typing import Optional

from ..choices import DESIGNS, POLICY_HELP
from .common import add_sea_arguments, check_new_file, print_json, sea_from_args, sea_to_dict

NAME = 'simulate'
HELP = 'simulate one launch (stowed to 5 s after release) and print its peaks'
EXIT_JUDGED = 0
"""Exit status of a launch simulated to an outcome and judged (whatever the judgement)."""
EXIT_NOT_JUDGED = 3
"""Exit status of a run that cannot be judged: diverged (no peaks reported) or ended before
water contact (peaks so far reported)."""
EPILOG = (f'Exit status: {EXIT_JUDGED} the launch reached an outcome (released, capsized, fender limit, '
          f'hook above the davit) and was judged, GO and NO-GO alike; {EXIT_NOT_JUDGED} the run cannot '
          'be judged: it diverged (left the model\'s physical bounds: its numbers are not valid, no '
          'peaks are reported, "valid": false and null peaks in --json) or reached '
          'sequence.max_duration_s before water contact (the peaks so far are reported, not judged); '
          '2 bad input (one line naming the argument, nothing simulated); 1 an --out file that '
          'could not be written (one line).')
KERNELS = True  # the launch kernel: cli.py says so when it must be compiled first


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.epilog = EPILOG
    parser.add_argument('--design', choices=DESIGNS, default='conventional')
    add_sea_arguments(parser)
    parser.add_argument('--seed', type=int, default=1, metavar='K')
    parser.add_argument('--dt', type=float, metavar='S', help='integration step, s (default config/numerics.yaml)')
    parser.add_argument('--config', metavar='DIR', help='config folder (default: the shipped config/)')
    parser.add_argument('--out', metavar='RUN.csv',
                        help='write the time series (CSV) to this new file (its folder must exist)')
    parser.add_argument('--rate', type=float, default=20.0, metavar='HZ',
                        help='time-series rate for --out, Hz > 0 (default 20)')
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


_RUN_KEYS = ('design', 'seed', 'status', 'failure_reason', 'valid', 'simulated_s', 'wall_time_s')
"""What ``peaks_summary`` keeps for a run that is not valid; every peak becomes null."""


def _nulled(value):
    return {k: _nulled(v) for k, v in value.items()} if isinstance(value, dict) else None


def peaks_summary(peaks, wall_time_s: float) -> dict:
    """The JSON object of issue 3 (and every peak besides). For a run that is not valid
    (diverged) ``valid`` is false and every peak null: its numbers are artefacts."""
    finite = lambda v: v if (not isinstance(v, float) or math.isfinite(v)) else None  # noqa: E731
    summary = {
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
        'valid': bool(peaks.valid),
    }
    if not peaks.valid:
        summary = {k: (v if k in _RUN_KEYS else _nulled(v)) for k, v in summary.items()}
    return summary


def _write_series(path: str, series: dict) -> None:
    """The time series as CSV, written whole or not at all (a temporary file beside it, renamed)."""
    from ..dynamics.layout import PHASES
    from ..simulation import SERIES_COLUMNS
    names = SERIES_COLUMNS + ('slack',)
    folder = os.path.dirname(os.path.abspath(path))
    fd, partial = tempfile.mkstemp(dir=folder, prefix='.rescue-craft-sim-', suffix='.csv.partial')
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.fchmod(fd, 0o666 & ~umask)   # the mode open() would give, not mkstemp's private 0600
        with os.fdopen(fd, 'w', newline='', encoding='utf-8') as stream:
            writer = csv.writer(stream)
            writer.writerow(names)
            for row in zip(*[series[name] for name in names]):
                writer.writerow([PHASES[int(v)] if name == 'phase' else
                                 (int(v) if name == 'slack' else f'{v:.9g}')
                                 for name, v in zip(names, row)])
        os.replace(partial, path)
    except BaseException as error:
        if os.path.exists(partial):
            os.unlink(partial)
        if isinstance(error, OSError):   # one line naming the option (cli.py: exit status 1)
            raise OSError(error.errno, f'--out {path}: could not write the time series: '
                          f'{error.strerror or error}') from error
        raise


def _print_text(summary: dict, peaks, sea_name: str, wall_time_s: float) -> None:
    from ..limits import format_value
    p = peaks
    print(f'{p.design} launch, {sea_name}, seed {p.seed}: {p.status}'
          + (f' ({p.failure_reason})' if p.failure_reason else ''))
    if not p.valid:   # its numbers are artefacts of the failure: no peaks, no judgement
        print(f'  not a valid launch: no peaks reported (exit status {EXIT_NOT_JUDGED}); '
              f'{p.simulated_s:.1f} s simulated in {wall_time_s:.2f} s wall time')
        return

    def fmt(value, unit):
        return 'never' if value is None else f'{value:.2f} {unit}'
    if 'timed_entry' in summary:
        te = summary['timed_entry']
        print(f'  timed entry: hold {te["hold_height_m"]:.2f} m above the water from {te["hold_reached_s"]:.1f} s, '
              f'pay out at {te["resume_s"]:.1f} s to enter at {te["entry_s"]:.1f} s (model time)')
    print(f'  water contact {fmt(summary["time_to_water_s"], "s")} after winch start, release '
          f'{fmt(summary["release_time_s"], "s")} after winch start, keel '
          f'{fmt(summary["release_keel_height_m"], "m")} above the water at release')
    for phase in ('launch', 'splash'):
        v = summary[phase]
        print(f'  {phase:<6}: |a_y| max {v["max_abs_accel_y_g"]} g, a_z up {v["accel_z_up_max_g"]} g, '
              f'down {v["accel_z_down_max_g"]} g')
    print(f'  wire tension max {summary["wire_tension_max_kn"]} kN ({summary["wire_tension_mbl_ratio"]:.3f} '
          f'x MBL), slack events {p.slack_events}, snap loads {p.snap_events}')
    print(f'  collisions {p.collision_count}, max force {summary["collision_force_max_kn"]} kN, '
          f'min hull clearance {summary["hull_clearance_min_m"]} m')
    judged = summary['judgement']
    worse = [f'{n} {format_value(c["value"], c["unit"])}: {c["outcome"]}'
             for n, c in judged.get('criteria', {}).items() if c['outcome'] != 'GO']
    print(f'  judged ({judged["policy"]} policy): {judged["outcome"] or judged["reason"]}'
          + (f' ({"; ".join(worse)})' if worse else ''))
    print(f'  {p.simulated_s:.1f} s simulated in {wall_time_s:.2f} s wall time')


def run(args: argparse.Namespace) -> int:
    # the numerics load here, not with the parser (issue 13: --help and the parser stay light)
    from ..limits import judge_launch_summary, load_limit_policy
    from ..parameters import load_launch_config
    from ..simulation import simulate_launch
    sea = sea_from_args(args)
    if args.seed < 0:
        raise ValueError(f'--seed must be >= 0, got {args.seed}')
    if not (math.isfinite(args.rate) and args.rate > 0):
        raise ValueError(f'--rate must be a finite number of Hz > 0, got {args.rate:g}')
    policy = load_limit_policy(args.limits)  # before the run: a bad name is a one-line error
    overrides = parse_overrides(args.set)
    if args.dt is not None:
        overrides.setdefault('numerics', {})['time_step_s'] = args.dt
    config = load_launch_config(args.design, args.config, overrides or None)
    if args.out:
        check_new_file(args.out, '--out')   # before the run, not after it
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
        _write_series(args.out, result.series)   # an invalid run's too: it shows how it failed
        summary['series_file'] = args.out
    if args.json:
        print_json(summary)
    else:
        _print_text(summary, result.peaks, sea.name, result.wall_time_s)
    return EXIT_JUDGED if summary['judgement'].get('outcome') else EXIT_NOT_JUDGED
