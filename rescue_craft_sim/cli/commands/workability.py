"""``rescue-craft-sim workability``: sea states × designs × seeds → table, workability, plots."""
from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from rescue_craft_sim.settings.choices import DESIGNS, POLICY_HELP, STUDIES
# light: distributed loads only when asked for
from rescue_craft_sim.studies.cluster import SCHEDULER_HELP, parse_scheduler
from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.cli.commands.common import (WAVES, SpreadingType, add_operation_argument, add_set_argument,
                                                  print_json,
                                                  split_overrides)
from rescue_craft_sim.craft.kernel_cache import announce_compilation
from rescue_craft_sim.cli.commands.options import CommandOptions, SettingListType, SettingType

NAME = 'workability'
HELP = ('workability study: sea states 1-8 (or an Hs-Tp grid) x designs x seeds [x directions: the '
        'operability polar] -> exceedance table (CSV, Markdown), workability %, PNG plots; resumable, parallel')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_operation_argument(parser, 'a workability study of recoveries (the same policy for its phases; '
                                   'not with --directions; no sample-launch plot)')
    parser.add_argument('--sea-states', default='1-8', metavar='LIST',
                        help='table sea states, e.g. 1-8 or 2,4,6 (default 1-8)')
    parser.add_argument('--hs-grid', type=SettingListType(SeaState, 'hs_m'), metavar='LIST',
                        help='instead of --sea-states: Hs values, m, 0 to 30 (e.g. 1,2,3)')
    parser.add_argument('--tp-grid', type=SettingListType(SeaState, 'tp_s'), metavar='LIST',
                        help='with --hs-grid: Tp values, s, 1 to 30 (e.g. 8,10,12)')
    parser.add_argument('--wind-kn', type=SettingType(SeaState, 'wind_mean_kn'), metavar='W',
                        help='with --hs-grid: mean wind, kn (default: the table row of nearest Hs)')
    parser.add_argument('--designs', default=','.join(DESIGNS), metavar='LIST',
                        help='designs, comma-separated (default conventional,concept)')
    parser.add_argument('--runs', type=SettingType(CommandOptions, 'study_runs'), default=50, metavar='N',
                        help='launches per cell (default 50)')
    parser.add_argument('--seed', type=SettingType(CommandOptions, 'seed'), default=1, metavar='K',
                        help='first seed (default 1)')
    parser.add_argument('--study', choices=STUDIES, default='baseline',
                        help='appendix study: shock absorber on/off, pay-out 0.5 vs 0.8 m/s, '
                             'constant-tension winch; sensitivity: one uncertain input at a time; '
                             'sensitivity_directional: one directional input at a time from a cos^4 beam sea '
                             '(default baseline)')
    parser.add_argument('--ct-speed-m-min', type=SettingType(CommandOptions, 'ct_speed_m_min'), default=120.0,
                        metavar='V',
                        help='constant-tension study: winch speed limit, m/min (default 120)')
    parser.add_argument('--out', default='workability', metavar='DIR',
                        help='output folder; holds the cell cache, so a rerun resumes (default ./workability)')
    parser.add_argument('--workers', type=SettingType(CommandOptions, 'workers'), default=1, metavar='N',
                        help='processes running cells side by side (default 1: each ensemble already '
                             'runs its launches in parallel on every core, numba threads)')
    parser.add_argument('--scheduler', metavar='local|tcp://HOST:PORT', help=SCHEDULER_HELP)
    parser.add_argument('--no-plots', action='store_true', help='skip the PNG plots')
    parser.add_argument('--plot-sea-state', metavar='KEY',
                        help='sea state of the sample-launch plot (default 5 if studied, else the last)')
    polar = parser.add_argument_group('operability polar (MODEL.md §12.7)')
    polar.add_argument('--directions', metavar='LIST',
                       help='study each relative direction of the wind sea, deg from the bow towards the launch '
                            'side (0 head, 90 beam from the launch side, 180 following): a list (0,90,180) or a '
                            'range with a step (0-345/15); writes polar.md and polar_*.png beside the tables '
                            '(instead of the exceedance and sample-launch plots)')
    polar.add_argument('--spreading', type=SpreadingType(WAVES, 'spreading_n'), default=None,
                       metavar='N|long-crested',
                       help='with --directions: the wind sea\'s cos^n spreading (MODEL.md §12.2 names 4), or '
                            'long-crested (default)')
    polar.add_argument('--heading-reach', type=float, default=30.0, metavar='DEG',
                       help='with --directions: how far the unit may turn for the heading-choice figure, deg '
                            '(default 30; offsets on the direction step)')
    parser.add_argument('--limits', metavar='NAME|FILE', help=POLICY_HELP)
    parser.add_argument('--config', metavar='DIR', help='folder of the model parameter files (default config/)')
    add_set_argument(parser)
    parser.add_argument('--json', action='store_true', help='print a JSON summary on stdout')


def run(args: argparse.Namespace) -> int:
    # the numerics load here, not with the parser (start-up)
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.decision.limits import load_limit_policy
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.decision.prediction import ensemble_seeds, policy_minimum_runs_for_go
    from rescue_craft_sim.studies.workability import (grid_sea_states, parse_sea_state_list, run_study,
                                                      sample_launch_series, study_variants, table_sea_states,
                                                      too_small_note, with_directions, with_user_overrides)
    from rescue_craft_sim.studies.polar import parse_direction_list, polar_markdown
    scheduler = parse_scheduler(args.scheduler)
    designs = [d.strip() for d in args.designs.split(',') if d.strip()]
    for d in designs:
        if d not in DESIGNS:
            raise ParameterError(f'--designs: {d!r} is not one of {DESIGNS}')
    if args.hs_grid or args.tp_grid:
        if not (args.hs_grid and args.tp_grid):
            raise ParameterError('give both --hs-grid and --tp-grid')
        seas = grid_sea_states(args.hs_grid, args.tp_grid, args.wind_kn)
    else:
        seas = table_sea_states(parse_sea_state_list(args.sea_states))
    config_overrides, limit_overrides = split_overrides(args.set)
    policy = load_limit_policy(args.limits, limit_overrides or None)   # judges the cached runs too
    variants = study_variants(args.study, args.ct_speed_m_min)
    directions = None if args.directions is None else parse_direction_list(args.directions)
    recovery = args.operation == 'recovery'
    if recovery and directions is not None:
        raise ParameterError('--operation recovery: --directions (the polar) judges a launch only')
    if directions is None and args.spreading is not None:
        raise ParameterError('--spreading goes with --directions (else: --set waves.spreading_n=N)')
    if directions is not None:
        if args.hs_grid or args.tp_grid:
            raise ParameterError('--directions needs table sea states (their probabilities weight the polar)')
        if not (args.heading_reach >= 0.0 and args.heading_reach <= 180.0):
            raise ParameterError(f'--heading-reach must be 0 to 180 deg, got {args.heading_reach}')
        variants = with_directions(variants, directions, args.spreading)
    variants = with_user_overrides(variants, config_overrides)
    seeds = ensemble_seeds(args.seed, args.runs)
    for variant in variants:   # a bad --set is its one-line error before the warning below
        for design in designs:
            load_launch_config(design, args.config, overrides=dict(variant.overrides) or None)
    n_min = max(policy_minimum_runs_for_go(policy, d) for d in designs)
    if len(seeds) < n_min:   # said before the hours of runs, not only in the CSV afterwards
        print(f'rescue-craft-sim {NAME}: warning: {too_small_note(len(seeds), n_min)}; give --runs {n_min} '
              'or more for a study that can find workable sea states', file=sys.stderr)
    out = Path(args.out)
    command = 'rescue-craft-sim workability ' + ' '.join(shlex.quote(a) for a in sys.argv[2:]) \
        if len(sys.argv) > 1 and sys.argv[1] == NAME else ''
    announce_compilation(NAME)   # input checked: the launch kernel runs next
    study = run_study(variants, designs, seas, seeds, policy, out, workers=args.workers,
                      config_dir=args.config, command=command, scheduler=scheduler, operation=args.operation)
    plots = []
    polar_md = None
    if directions is not None:
        polar_md = out / 'polar.md'
        polar_md.write_text(polar_markdown(study['rows'], args.heading_reach, command), encoding='utf-8')
        if not args.no_plots:
            # lazy: matplotlib only when plots are asked for
            from rescue_craft_sim.studies.plots import plot_polar
            plots += plot_polar(study['rows'], out, f'{len(seeds)} runs per cell', args.heading_reach)
    elif not args.no_plots:
        # lazy: matplotlib only when plots are asked for
        from rescue_craft_sim.studies.plots import plot_exceedance, plot_sample_launches
        names = [c.name for c in policy.criteria]
        for variant in variants:
            rows = [r for r in study['rows'] if r['variant'] == variant.name]
            table = all(r['sea_state'] for r in rows)
            plots.append(plot_exceedance(
                rows, names, out / f'exceedance_{variant.name}.png',
                f'P(reaching NO-GO level) vs Hs, {variant.label}, {len(seeds)} runs per cell',
                x_key='sea_state' if table else 'hs_m', x_label='sea state' if table else 'Hs (m)'))
        keys = [key for key, _ in seas]
        wanted = args.plot_sea_state
        if wanted is None:
            key = 'ss5' if 'ss5' in keys else keys[-1]
        else:
            key = wanted if wanted in keys else f'ss{wanted}'
            if key not in keys:
                raise ParameterError(f'--plot-sea-state {wanted!r} is not in the study ({", ".join(keys)})')
        sea = dict(seas)[key]
        for variant in (() if recovery else variants):   # the sample plot draws launches
            launches = {}
            for design in designs:
                sample = sample_launch_series(variant, design, sea, seeds[0], args.config)
                launches[f'{design}, {sea.name}, seed {seeds[0]} ({sample["peaks"].status})'] = sample
            plots.append(plot_sample_launches(launches, policy, out / f'sample_launch_{variant.name}_{key}.png',
                                              f'Sample launches, {variant.label}'))
    summary = {'csv': str(study['csv']), 'markdown': str(study['markdown']),
               'plots': [str(p) for p in plots], 'workability': study['workability'],
               'cells': len(study['cells']), 'runs_per_cell': len(seeds)}
    if polar_md is not None:
        summary['polar'] = str(polar_md)
    if args.json:
        print_json(summary)
    else:
        print((polar_md or study['markdown']).read_text(encoding='utf-8'))
        for path in [study['csv'], study['markdown'], *([polar_md] if polar_md else []), *plots]:
            print(f'wrote {path}')
    return 0
