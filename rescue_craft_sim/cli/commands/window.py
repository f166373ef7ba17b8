"""``rescue-craft-sim window``: the launch window of one simulated sea at time --at."""
from __future__ import annotations

import argparse
import math
import shlex
from typing import Any, Dict, Tuple

from rescue_craft_sim.settings.choices import DESIGNS
from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.cli.commands.common import (DIRECTION_OPTIONS, LONG_CRESTED, add_direction_arguments,
                                                  add_operation_argument, add_sea_arguments, add_set_argument,
                                                  direction_overrides, split_overrides, print_json, sea_from_args,
                                                  sea_to_dict, shipped_default)
from rescue_craft_sim.craft.kernel_cache import announce_compilation
from rescue_craft_sim.cli.commands.options import CommandOptions, SettingType

NAME = 'window'
HELP = ('find the best winch-start time over the next minutes from a simulated wave radar '
        '(or the FPSO motion alone) in the sea of --seed at time --at (MODEL.md §11)')
WINDOW = 'rescue_craft_sim.windows.launch_window:WindowSettings'   # the search's own settings
WINDOW_FILE = 'launch_window.yaml'
RADAR = 'rescue_craft_sim.sea.wave_radar:RadarSettings'
EPILOG = ('Start times are absolute model time, the time base of sequence.winch_start_s: '
          '"rescue-craft-sim simulate --design D --sea-state N --seed K '
          '--set sequence.winch_start_s=<best_start_s>" replays the advised launch in the same sea '
          'and wind (the nominal runs use the gusts of --seed); its peaks equal the predicted '
          'nominal peaks when the prediction is perfect. With --operation recovery (the lift window) '
          'the start times are haul-in starts and "simulate --operation recovery '
          '--set recovery.hook_on_s=<best_start_s - recovery.hooked_s>" replays the advised recovery.')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.epilog = EPILOG
    parser.add_argument('--design', choices=DESIGNS, default='conventional')
    add_sea_arguments(parser)
    add_direction_arguments(parser)
    parser.add_argument('--seed', type=SettingType(CommandOptions, 'seed'), default=1, metavar='K',
                        help='the sea realisation (and radar noise)')
    parser.add_argument('--at', type=SettingType(CommandOptions, 'at_s'), default=600.0, metavar='S',
                        help='model time of "now", s (default 600: after the radar and motion '
                             'warm-up; at least 120 s for the radar history)')
    parser.add_argument('--horizon', type=SettingType(WINDOW, 'horizon_s'), metavar='S',
                        help='candidate starts over the next S s, 0 to 600 '
                             f'(default: {shipped_default(WINDOW_FILE, "horizon_s")})')
    parser.add_argument('--step', type=SettingType(WINDOW, 'candidate_step_s'), metavar='S',
                        help='candidate spacing, s, 0.5 to 60 '
                             f'(default: {shipped_default(WINDOW_FILE, "candidate_step_s")})')
    parser.add_argument('--source', choices=('radar', 'motion'), default='radar')
    parser.add_argument('--runs', type=SettingType(WINDOW, 'ensemble_runs'), metavar='N',
                        help='ensemble runs per ensemble candidate, 1 to 10000 '
                             f'(default: {shipped_default(WINDOW_FILE, "ensemble_runs")})')
    parser.add_argument('--fit', choices=('directional', 'long-crested'),
                        help='the fit of the polar radar scans, which a short-crested sea or a swell from '
                             'another direction gets (MODEL.md §12.6; default: '
                             f'{shipped_default("wave_prediction.yaml", "fit")})')
    parser.add_argument('--range', type=SettingType(RADAR, 'range_m'), metavar='M',
                        help='radar range R used by the fit, m, up to 20000 '
                             f'(default: {shipped_default("wave_radar.yaml", "range_m")})')
    parser.add_argument('--timed-entry', action='store_true',
                        help='timed water entry (MODEL.md §11): the winch starts now, the craft holds '
                             'at 3 sigma of its motion relative to the waves above the water, and the '
                             'candidates are the water-entry times after the hold')
    add_operation_argument(parser, 'the lift window (MODEL.md §13.3): the candidates are haul-in starts of a '
                           'craft hooked on recovery.hooked_s before, judged as predict --operation recovery '
                           '(radar only; no timed entry)')
    parser.add_argument('--config', metavar='DIR', help='folder of the model parameter files (default config/)')
    add_set_argument(parser)
    parser.add_argument('--json', action='store_true', help='print one JSON object')


def build_forecast(args: Any, sea, config, rao) -> Tuple[Any, dict]:
    """The forecast of the chosen source for the sea of ``args.seed`` at ``args.at``."""
    # the numerics load here, not with the parser (start-up)
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    import numpy as np

    from rescue_craft_sim.vessel.fpso_motion import FpsoResponse, fpso_rao_for
    from rescue_craft_sim.windows.directional_fit import polar_forecast
    from rescue_craft_sim.windows.launch_window import MotionForecast, RadarForecast
    from rescue_craft_sim.windows.motion_prediction import fit_motion_forecaster, load_motion_prediction_settings
    from rescue_craft_sim.windows.wave_prediction import check_radar_history, fit_scans, load_prediction_settings
    from rescue_craft_sim.sea.wave_radar import (WaveRadar, load_radar_settings, sector_centre_deg,
                                                 system_directions, uses_polar_scan)
    from rescue_craft_sim.sea.waves import realise_waves
    truth = realise_waves(sea, args.seed, config.waves)
    if not truth.is_beam:   # a directional sea drives the FPSO through the six-DoF table (MODEL.md §12.3)
        rao = fpso_rao_for(config.fpso, truth, config.folder)
    if args.source == 'radar':
        overrides = {'range_m': args.range} if args.range is not None else None
        try:
            radar_settings = load_radar_settings(overrides=overrides)
        except ParameterError as error:   # a rule between settings (the range beyond the hull shadow)
            raise ParameterError(f'--range {args.range:g}: {error}' if overrides else str(error)) from None
        prediction = load_prediction_settings(overrides={'fit': args.fit} if args.fit else None)
        radar = WaveRadar(truth, radar_settings, seed=args.seed)
        systems = system_directions(sea, config.waves)
        polar = uses_polar_scan(radar_settings, systems)
        if polar:   # MODEL.md §12.6: a short-crested sea, or systems from more than one direction
            centre = sector_centre_deg(radar_settings, systems)
            polar_scans = radar.polar_history(args.at, prediction.history_s, centre)
            check_radar_history(polar_scans, radar_settings.scan_period_s, prediction.history_s)
            fit = polar_forecast(polar_scans, radar_settings, sea, prediction, config.waves)
            if not fit.field.is_beam:
                rao = fpso_rao_for(config.fpso, fit.field, config.folder)
        else:
            scans = radar.history(args.at, prediction.history_s)
            check_radar_history(scans, radar_settings.scan_period_s, prediction.history_s)
            fit = fit_scans(scans, radar_settings, prediction, config.waves)
        info: Dict[str, object] = {'n_scans': fit.n_scans, 'history_s': fit.history_s,
                                   'residual_rms_m': round(fit.residual_rms_m, 4), 'fit_time_s': fit.fit_time_s}
        if polar:
            assert fit.sector_deg is not None
            info.update({'scan': 'polar', 'fit': fit.fit,
                         'sector_deg': [fit.sector_deg[0] - fit.sector_deg[1], fit.sector_deg[0] + fit.sector_deg[1]],
                         'not_predictable': list(fit.unpredictable)})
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
    """The options of ``simulate`` that give it this search's sea, wind and model parameters."""
    parts = [f'--sea-state {args.sea_state}'] if args.sea_state is not None else \
        [f'--hs {args.hs:g}', f'--tp {args.tp:g}']
    for name in ('gamma', 'wind_kn', 'wind_std_kn'):
        value = getattr(args, name)
        if value is not None:
            parts.append(f'--{name.replace("_", "-")} {value:g}')
    if args.regular:
        parts.append('--regular')
    for option, key, _metavar, _words in DIRECTION_OPTIONS:
        if hasattr(args, f'waves_{key}'):
            value = getattr(args, f'waves_{key}')
            shown = LONG_CRESTED if value is None else value if isinstance(value, str) else f'{value:g}'
            parts.append(f'{option} {shown}')
    if args.config:
        parts.append(f'--config {shlex.quote(args.config)}')
    parts += [f'--set {shlex.quote(item)}' for item in args.set]
    return ' '.join(parts)


def _replay_start(window: Any, config: Any) -> str:
    """The ``simulate`` options that start the advised run: the winch start (timed entry: and
    the water entry), or a lift window's recovery hooked on ``recovery.hooked_s`` before the
    advised haul-in."""
    if window.operation == 'recovery':
        # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
        from rescue_craft_sim.windows.launch_window import hook_on_s
        return f' --operation recovery --set recovery.hook_on_s={hook_on_s(config, window.best_start_s):g}'
    timed = '' if window.best_entry_s is None else \
        f' --set sequence.timed_entry=true --set sequence.entry_time_s={window.best_entry_s:.6g}'
    return f' --set sequence.winch_start_s={window.best_start_s:g}' + timed


def run(args: argparse.Namespace) -> int:
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.windows.launch_window import load_window_settings, search_window
    from rescue_craft_sim.decision.limits import load_limit_policy
    from rescue_craft_sim.craft.parameters import load_launch_config
    sea = sea_from_args(args)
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
    config_overrides, limit_overrides = split_overrides(args.set)
    config_overrides = direction_overrides(args, config_overrides)
    config = load_launch_config(args.design, args.config, config_overrides or None)
    recovery = args.operation == 'recovery'
    if recovery and (args.source != 'radar' or settings.timed_entry or config.sequence.timed_entry):
        raise ValueError('--operation recovery: the lift window needs --source radar and no timed entry '
                         '(motion-only prediction cannot forecast the wave at the craft, MODEL.md §11)')
    rao = config.rao
    policy = load_limit_policy(None, limit_overrides or None)
    announce_compilation(NAME)   # input checked: the launch kernel runs next
    forecast, info = build_forecast(args, sea, config, rao)
    window = search_window(config, sea, forecast, args.at, policy, settings=settings,
                           nominal_seed=args.seed, operation=args.operation)
    summary = window.to_dict()
    summary.update({'seed': args.seed, 'sea_state': sea_to_dict(sea), 'forecast': info,
                    'replay': f'rescue-craft-sim simulate --design {args.design} {_sea_part(args)} '
                              f'--seed {args.seed}{_replay_start(window, config)}'})
    if args.json:
        print_json(summary)
        return 0
    kind = 'lift window (recovery)' if recovery else 'launch window'
    print(f'{window.design} {kind}, {sea.name}, seed {args.seed}, now = {args.at:g} s, '
          f'source {window.source}: {window.message}')
    if info.get('scan') == 'polar':
        sector = info['sector_deg']
        print(f'  radar: polar scan {sector[0]:g} to {sector[1]:g} deg, {info["fit"]} fit')
        for reason in info['not_predictable']:
            print(f'  {reason}')
    what = 'haul-in start' if recovery else 'winch start' if window.best_entry_s is None else \
        f'water entry {window.best_entry_s:.1f} s after a hold at {window.hold_height_m:.2f} m, winch start'
    print(f'  best {what} {window.best_start_s:g} s: P(exceed) {window.p_exceed_best:.2f} '
          f'({window.level_best}); now: {window.p_exceed_now:.2f} ({window.level_now}); '
          f'predictable {window.predictable_s:.0f} s; valid until {window.valid_until_s:.1f} s')
    column = 'haul_in_s' if recovery else 'start_s' if window.best_entry_s is None else 'entry_s'
    print(f'  {column}  nominal   severity  ensemble P(exceed)  level    in zone'
          + ('  re-contacts  snaps after lift-off' if recovery else ''))
    for c in window.candidates:
        p = '' if c.p_exceed is None else f'{c.p_exceed:.2f} ({c.n_runs} runs)'
        at = c.start_s if c.entry_s is None else c.entry_s
        own = '' if c.recovery is None else \
            f'  {c.recovery.recontact_count:11d}  {c.recovery.liftoff_snap_count:d}'
        print(f'  {at:7.1f}  {c.nominal_level:<8}  {c.nominal_severity:8.3f}  {p:<18}  '
              f'{(c.level or ""):<7}  {"yes" if c.inside_zone else "no":<7}' + own)
    run = 'recovery' if recovery else 'launch'
    print(f'  (severity: the nominal {run}\'s largest value / NO-GO level, >= 1 is NO-GO; P(exceed): '
          'the share of ensemble runs reaching a NO-GO level or failing)')
    print(f'  replay: {summary["replay"]}')
    print(f'  {window.wall_time_s:.1f} s wall time')
    return 0
