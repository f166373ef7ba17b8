"""``rescue-craft-sim simulate``: one launch, its peaks, and optionally its time series."""
from __future__ import annotations

import argparse
import csv
import math
import os
import tempfile
from typing import Any, Optional

from rescue_craft_sim.settings.choices import DESIGNS, POLICY_HELP
from rescue_craft_sim.cli.commands.common import (add_direction_arguments, add_operation_argument, add_sea_arguments,
                                                  add_set_argument,
                                                  check_new_file, direction_overrides, print_json, sea_from_args,
                                                  sea_to_dict, split_overrides)
from rescue_craft_sim.craft.kernel_cache import announce_compilation
from rescue_craft_sim.cli.commands.options import CommandOptions, SettingType
from rescue_craft_sim.craft.dynamics.layout import PHASES

NAME = 'simulate'
HELP = 'simulate one launch (stowed to 5 s after release) or recovery and print its peaks'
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
NUMERICS = 'rescue_craft_sim.craft.parameters:NumericsParameters'   # --dt and --rate: the model's numerics


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.epilog = EPILOG
    parser.add_argument('--design', choices=DESIGNS, default='conventional')
    add_operation_argument(parser, 'alongside, hook-on at recovery.hook_on_s, lift-off, hoisting, (the concept) '
                                   "the boom's luff-in, stowed",
                           also='the launch, then the same craft recovered in the same sea, hooked on where '
                                'the launch ended (judged: the recovery; the launch under launch_run)')
    add_sea_arguments(parser)
    add_direction_arguments(parser)
    parser.add_argument('--seed', type=SettingType(CommandOptions, 'seed'), default=1, metavar='K')
    parser.add_argument('--dt', type=SettingType(NUMERICS, 'time_step_s'), metavar='S',
                        help='integration step, s, 1e-5 to 0.05 (default config/numerics.yaml)')
    parser.add_argument('--config', metavar='DIR', help='config folder (default: the shipped config/)')
    parser.add_argument('--out', metavar='RUN.csv',
                        help='write the time series (CSV) to this new file (its folder must exist)')
    parser.add_argument('--rate', type=SettingType(NUMERICS, 'output_rate_hz'), default=20.0, metavar='HZ',
                        help='time-series rate for --out, Hz, 0.01 to 1000 (default 20)')
    add_set_argument(parser)
    parser.add_argument('--limits', metavar='NAME|FILE',
                        help=POLICY_HELP + '; the launch is judged against it')
    parser.add_argument('--plot', metavar='LAUNCH.png',
                        help='draw the launch into this new PNG (its folder must exist): accelerations against '
                             'the CAUTION and NO-GO levels of each phase, wire tension against MBL/6, hull '
                             'clearance, the phases shaded; from a series at the integration rate, so the '
                             'plotted peaks are the judged ones (docs/plots_and_scene.md)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')


def _g(value: float) -> Optional[float]:
    return round(value, 4) if math.isfinite(value) else None


_RUN_KEYS = ('design', 'seed', 'status', 'failure_reason', 'valid', 'simulated_s', 'wall_time_s')
"""What ``peaks_summary`` keeps for a run that is not valid; every peak becomes null."""


def _nulled(value):
    return {k: _nulled(v) for k, v in value.items()} if isinstance(value, dict) else None


def peaks_summary(peaks, wall_time_s: float) -> dict:
    """The JSON object of ``simulate --json`` (and every peak besides). For a run that is not valid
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


def directions_summary(config) -> dict:
    """The sea's directions and the wave model at the craft (MODEL.md §12), for --json."""
    w = config.waves
    out = {'wave_dir_deg': w.direction_deg, 'spreading_n': w.spreading_n, 'wind_dir_deg': w.wind_from_deg,
           'near_field': w.near_field, 'davit_station_m': config.fpso.davit_station_m}
    if w.swell_hs_m > 0.0:
        out['swell'] = {'hs_m': w.swell_hs_m, 'tp_s': w.swell_tp_s, 'dir_deg': w.swell_direction_deg,
                        'spreading_n': w.swell_spreading_n}
    return out


def _write_series(path: str, series: dict) -> None:
    """The time series as CSV, written whole or not at all (a temporary file beside it, renamed)."""
    # lazy: numba loads when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.craft.simulation import FORE_AFT_COLUMNS, SERIES_COLUMNS
    names = SERIES_COLUMNS + ('slack',) + FORE_AFT_COLUMNS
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
        if isinstance(error, OSError):   # one line naming the option (cli/__init__.py: exit status 1)
            raise OSError(error.errno, f'--out {path}: could not write the time series: '
                          f'{error.strerror or error}') from error
        raise


def _print_text(summary: dict, peaks, sea_name: str, wall_time_s: float) -> None:
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.decision.levels import Level
    from rescue_craft_sim.decision.limits import format_value
    p = peaks
    operation = summary.get('operation', 'launch')
    print(f'{p.design} {operation}, {sea_name}, seed {p.seed}: {p.status}'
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
    if 'launch_run' in summary:
        first = summary['launch_run']
        print(f'  launch: {first["status"]}, release {fmt(first["release_time_s"], "s")} after winch start, '
              f'judged {first["judgement"]["outcome"] or first["judgement"]["reason"]}; '
              + (f'hook-on at {summary["hook_on_s"]:.2f} s (model time), where the launch ended'
                 if summary.get('recovery') else 'no recovery: the launch did not end released'))
    if summary.get('recovery'):
        r = summary['recovery']
        print(f'  haul-in {fmt(r["lift_start_s"], "s")} after hook-on, lift-off {fmt(r["liftoff_s"], "s")} '
              f'(first {fmt(r["first_liftoff_s"], "s")}), hoisting {fmt(r["hoist_start_s"], "s")}, '
              + (f'luff-in {fmt(r["luff_in_start_s"], "s")} (tackle max {r["stowing_luff_tension_mbl6_ratio"]} x '
                 'MBL/6), ' if summary['design'] == 'concept' else '')
              + f'stowed {fmt(r["stowed_s"], "s")}')
        print(f'  re-contacts {r["recontact_count"]} (a_z up max {r["recontact_accel_z_up_max_g"]} g), '
              f'snap loads after lift-off {r["liftoff_snap_count"]}, tension max after lift-off '
              f'{r["liftoff_tension_mbl6_ratio"]} x MBL/6, hook vs craft while hooked '
              f'{fmt(r["hooked_relative_speed_max_m_s"], "m/s")}')
        print(f'  DNV cross-check: lift speed {r["lift_speed_m_s"]} m/s against significant relative velocity '
              f'{r["significant_relative_velocity_m_s"]} m/s: '
              + ('the hoist outruns the water' if r['dnv_hoist_outruns_water'] else 're-contact expected'))
    else:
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
             for n, c in judged.get('criteria', {}).items() if c['outcome'] != Level.GO]
    print(f'  judged ({judged["policy"]} policy): {judged["outcome"] or judged["reason"]}'
          + (f' ({"; ".join(worse)})' if worse else ''))
    print(f'  {p.simulated_s:.1f} s simulated in {wall_time_s:.2f} s wall time')


def _series_rate(args: argparse.Namespace, time_step_s: float) -> tuple:
    """(output rate Hz or None, stride of the --out CSV in that series). With --plot the series
    is taken at the integration rate (every step: the plotted peaks are the judged ones) and
    --out keeps every k-th sample, k = integration rate / --rate, which must be a whole number."""
    if not args.plot:
        return (args.rate if args.out else None), 1
    integration_hz = 1.0 / time_step_s
    stride = integration_hz / args.rate
    if args.out and abs(stride - round(stride)) > 1e-9 * stride:
        raise ValueError(f'--rate {args.rate:g} with --plot: the integration rate {integration_hz:g} Hz must be a '
                         'whole multiple of it (the CSV keeps every k-th step of the plotted series)')
    return integration_hz, max(1, int(round(stride)))


def _plot(path: str, series: dict, design: str, policy: Any, title: str) -> None:
    # lazy: matplotlib loads only when a plot is asked for
    from rescue_craft_sim.studies.launch_plot import launch_plot_data, plot_launch, trace_from_series
    plot_launch(launch_plot_data(trace_from_series(series, design), policy, title), path)


def run(args: argparse.Namespace) -> int:
    # the numerics load here, not with the parser (--help and the parser stay light)
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.decision.limits import judge_launch_summary, load_limit_policy
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.craft.simulation import (fore_aft_summary, simulate_launch, simulate_launch_recovery,
                                                   simulate_recovery)
    import numpy as np
    sea = sea_from_args(args)
    overrides, limit_overrides = split_overrides(args.set)
    policy = load_limit_policy(args.limits, limit_overrides or None)  # before the run: a bad name is one line
    overrides = direction_overrides(args, overrides)
    if args.dt is not None:
        overrides.setdefault('numerics', {})['time_step_s'] = args.dt
    config = load_launch_config(args.design, args.config, overrides or None)
    if args.out:
        check_new_file(args.out, '--out')   # before the run, not after it
    if args.plot:
        check_new_file(args.plot, '--plot')
        # lazy: numpy loads when the command runs, never with the parser (test/test_cli.py)
        from rescue_craft_sim.studies.plots import optional_pyplot_available
        missing = optional_pyplot_available()
        if missing:
            raise ValueError(f'--plot: {missing}')
    rate_hz, stride = _series_rate(args, config.numerics.time_step_s)
    announce_compilation(NAME)   # input checked: the launch kernel runs next
    # the series is always made: the fore-aft swing (out of the plane) is computed from it
    if args.operation != 'launch' and config.sequence.timed_entry:
        raise ValueError(f'--operation {args.operation}: sequence.timed_entry is a launch option')
    launch_run = None
    if args.operation == 'recovery':
        result = simulate_recovery(config, sea, args.seed, output_rate_hz=rate_hz)
    elif args.operation == 'launch-recovery':
        both = simulate_launch_recovery(config, sea, args.seed, output_rate_hz=rate_hz)
        launch_run = peaks_summary(both.launch.peaks, both.launch.wall_time_s)
        launch_run['judgement'] = judge_launch_summary(both.launch.peaks, policy)
        result = both.recovery if both.recovery is not None else both.launch
        if both.recovery is not None and both.launch.series is not None and result.series is not None:
            # one series: the launch's, then the recovery's from the step after hook-on
            result.series = {k: np.concatenate([both.launch.series[k], v[1:]]) for k, v in result.series.items()}
    else:
        result = simulate_launch(config, sea, args.seed, output_rate_hz=rate_hz)
    summary = peaks_summary(result.peaks, result.wall_time_s)
    if args.operation != 'launch':
        summary['operation'] = args.operation
        summary['recovery'] = None if result.recovery is None else {
            k: (v if not isinstance(v, float) else _g(v)) for k, v in result.recovery.to_dict().items()}
    if launch_run is not None:
        summary['launch_run'] = launch_run
        summary['hook_on_s'] = _g(both.hook_on_s) if both.recovery is not None else None
    summary['sea_state'] = sea_to_dict(sea)
    summary['directions'] = directions_summary(config)
    if result.peaks.valid and result.series is not None:
        summary['fore_aft'] = fore_aft_summary(result.series)
    if config.sequence.timed_entry:   # what the hold was (the run's peaks do not say)
        # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
        from rescue_craft_sim.craft.timed_entry import entry_plan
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
        series = result.series if stride == 1 else {k: v[::stride] for k, v in result.series.items()}
        _write_series(args.out, series)   # an invalid run's too: it shows how it failed
        summary['series_file'] = args.out
    if args.plot:
        assert result.series is not None
        _plot(args.plot, result.series, config.design, policy, f'{result.peaks.design} launch, {sea.name}, '
              f'seed {result.peaks.seed}: {result.peaks.status}\njudged ({summary["judgement"].get("policy")} '
              f'policy): {summary["judgement"].get("outcome") or summary["judgement"].get("reason")}')
        summary['plot_file'] = args.plot
    if args.json:
        print_json(summary)
    else:
        _print_text(summary, result.peaks, sea.name, result.wall_time_s)
        if args.plot:
            print(f'  plot: {args.plot}')
    return EXIT_JUDGED if summary['judgement'].get('outcome') else EXIT_NOT_JUDGED
