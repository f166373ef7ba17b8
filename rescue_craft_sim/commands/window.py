"""``rescue-craft-sim window``: the launch window of one simulated sea at time --at."""
from __future__ import annotations

import argparse
import math
from typing import Any, Dict, Tuple

from ..choices import DESIGNS
from .common import add_sea_arguments, print_json, sea_from_args, sea_to_dict

NAME = 'window'
HELP = ('find the best winch-start time over the next minutes from a simulated wave radar '
        '(or the FPSO motion alone) in the sea of --seed at time --at (MODEL.md §11)')
KERNELS = True  # the launch kernel: cli.py says so when it must be compiled first
EPILOG = ('Start times are absolute model time, the time base of sequence.winch_start_s: '
          '"rescue-craft-sim simulate --design D --sea-state N --seed K '
          '--set sequence.winch_start_s=<best_start_s>" replays the advised launch in the same sea '
          'and wind (the nominal runs use the gusts of --seed); its peaks equal the predicted '
          'nominal peaks when the prediction is perfect.')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.epilog = EPILOG
    parser.add_argument('--design', choices=DESIGNS, default='conventional')
    add_sea_arguments(parser)
    parser.add_argument('--seed', type=int, default=1, metavar='K', help='the sea realisation (and radar noise)')
    parser.add_argument('--at', type=float, default=600.0, metavar='S',
                        help='model time of "now", s (default 600: after the radar and motion '
                             'warm-up; at least 120 s for the radar history)')
    parser.add_argument('--horizon', type=float, metavar='S', help='candidate starts over the next S s (default 90)')
    parser.add_argument('--step', type=float, metavar='S', help='candidate spacing, s (default 5)')
    parser.add_argument('--source', choices=('radar', 'motion'), default='radar')
    parser.add_argument('--runs', type=int, metavar='N', help='ensemble runs per ensemble candidate (default 25)')
    parser.add_argument('--range', type=float, metavar='M', help='radar range R used by the fit, m (default 1500)')
    parser.add_argument('--timed-entry', action='store_true',
                        help='timed water entry (MODEL.md §11): the winch starts now, the craft holds '
                             'at 3 sigma of its motion relative to the waves above the water, and the '
                             'candidates are the water-entry times after the hold')
    parser.add_argument('--json', action='store_true', help='print one JSON object')


def build_forecast(args: Any, sea, config, rao) -> Tuple[Any, dict]:
    """The forecast of the chosen source for the sea of ``args.seed`` at ``args.at``."""
    # the numerics load here, not with the parser (issue 13: start-up)
    import numpy as np

    from ..fpso_motion import FpsoResponse
    from ..launch_window import MotionForecast, RadarForecast
    from ..motion_prediction import fit_motion_forecaster, load_motion_prediction_settings
    from ..wave_prediction import check_radar_history, fit_scans, load_prediction_settings
    from ..wave_radar import WaveRadar, load_radar_settings
    from ..waves import realise_waves
    truth = realise_waves(sea, args.seed, config.waves)
    if args.source == 'radar':
        overrides = {'range_m': args.range} if args.range is not None else None
        radar_settings = load_radar_settings(overrides=overrides)
        prediction = load_prediction_settings()
        radar = WaveRadar(truth, radar_settings, seed=args.seed)
        scans = radar.history(args.at, prediction.history_s)
        check_radar_history(scans, radar_settings.scan_period_s, prediction.history_s)
        fit = fit_scans(scans, radar_settings, prediction, config.waves)
        info: Dict[str, object] = {'n_scans': fit.n_scans, 'history_s': fit.history_s,
                                   'residual_rms_m': round(fit.residual_rms_m, 4), 'fit_time_s': fit.fit_time_s}
        return RadarForecast(fit, rao, sea, config.waves, config.fpso), info
    settings = load_motion_prediction_settings()
    dt = config.numerics.motion_sample_interval_s
    first = max(0.0, args.at - settings.history_s)
    measured = FpsoResponse(truth, rao).motion(np.arange(math.ceil(first / dt), math.floor(args.at / dt) + 1) * dt)
    forecaster = fit_motion_forecaster(measured, args.at, settings)
    info = {'horizons_s': forecaster.horizons_s,
            'orders': {k: m.order for k, m in forecaster.models.items()}}
    return MotionForecast(forecaster, rao, sea, config.waves), info


def _sea_part(args: argparse.Namespace) -> str:
    parts = [f'--sea-state {args.sea_state}'] if args.sea_state is not None else \
        [f'--hs {args.hs:g}', f'--tp {args.tp:g}']
    for name in ('gamma', 'wind_kn', 'wind_std_kn'):
        value = getattr(args, name)
        if value is not None:
            parts.append(f'--{name.replace("_", "-")} {value:g}')
    if args.regular:
        parts.append('--regular')
    return ' '.join(parts)


def run(args: argparse.Namespace) -> int:
    from ..launch_window import load_window_settings, search_window
    from ..limits import load_limit_policy
    from ..parameters import load_launch_config
    from ..rao import load_rao_table
    sea = sea_from_args(args)
    if args.seed < 0:
        raise ValueError(f'--seed must be >= 0, got {args.seed}')
    if not math.isfinite(args.at) or args.at < 0:
        raise ValueError(f'--at must be a finite time >= 0, got {args.at}')
    overrides = {}
    if args.horizon is not None:
        overrides['horizon_s'] = args.horizon
    if args.step is not None:
        overrides['candidate_step_s'] = args.step
    if args.runs is not None:
        overrides['ensemble_runs'] = args.runs
    if args.timed_entry:
        overrides['timed_entry'] = True
    settings = load_window_settings(overrides=overrides or None)
    config = load_launch_config(args.design)
    rao = load_rao_table(config.fpso.rao_path())
    policy = load_limit_policy()
    forecast, info = build_forecast(args, sea, config, rao)
    window = search_window(config, sea, forecast, args.at, policy, settings=settings,
                           nominal_seed=args.seed)
    summary = window.to_dict()
    timed = '' if window.best_entry_s is None else \
        f' --set sequence.timed_entry=true --set sequence.entry_time_s={window.best_entry_s:.6g}'
    summary.update({'seed': args.seed, 'sea_state': sea_to_dict(sea), 'forecast': info,
                    'replay': f'rescue-craft-sim simulate --design {args.design} {_sea_part(args)} '
                              f'--seed {args.seed} --set sequence.winch_start_s={window.best_start_s:g}'
                              + timed})
    if args.json:
        print_json(summary)
        return 0
    print(f'{window.design} launch window, {sea.name}, seed {args.seed}, now = {args.at:g} s, '
          f'source {window.source}: {window.message}')
    what = 'winch start' if window.best_entry_s is None else \
        f'water entry {window.best_entry_s:.1f} s after a hold at {window.hold_height_m:.2f} m, winch start'
    print(f'  best {what} {window.best_start_s:g} s: P(exceed) {window.p_exceed_best:.2f} '
          f'({window.level_best}); now: {window.p_exceed_now:.2f} ({window.level_now}); '
          f'predictable {window.predictable_s:.0f} s; valid until {window.valid_until_s:.1f} s')
    column = 'start_s' if window.best_entry_s is None else 'entry_s'
    print(f'  {column}  nominal   severity  ensemble P(exceed)  level    in zone')
    for c in window.candidates:
        p = '' if c.p_exceed is None else f'{c.p_exceed:.2f} ({c.n_runs} runs)'
        at = c.start_s if c.entry_s is None else c.entry_s
        print(f'  {at:7.1f}  {c.nominal_level:<8}  {c.nominal_severity:8.3f}  {p:<18}  '
              f'{(c.level or ""):<7}  {"yes" if c.inside_zone else "no"}')
    print('  (severity: the nominal launch\'s largest value / NO-GO level, >= 1 is NO-GO; P(exceed): '
          'the share of ensemble runs reaching a NO-GO level or failing)')
    print(f'  replay: {summary["replay"]}')
    print(f'  {window.wall_time_s:.1f} s wall time')
    return 0
