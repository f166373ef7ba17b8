"""``rescue-craft-sim workability``: sea states × designs × seeds → table, workability, plots."""
from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import List

from ..choices import DESIGNS, POLICY_HELP, STUDIES
from ..cluster import SCHEDULER_HELP, parse_scheduler   # light: distributed loads only when asked for
from ..config_io import ParameterError
from .common import print_json

NAME = 'workability'
HELP = ('workability study: sea states 1-8 (or an Hs-Tp grid) x designs x seeds -> exceedance '
        'table (CSV, Markdown), workability %, PNG plots; resumable, parallel')
KERNELS = True  # the launch kernel: cli.py says so when it must be compiled first


def _floats(text: str, flag: str) -> List[float]:
    try:
        values = [float(v) for v in text.split(',') if v.strip()]
    except ValueError:
        raise ParameterError(f'{flag}: expected comma-separated numbers, got {text!r}') from None
    if not values:
        raise ParameterError(f'{flag}: no value given')
    return values


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--sea-states', default='1-8', metavar='LIST',
                        help='table sea states, e.g. 1-8 or 2,4,6 (default 1-8)')
    parser.add_argument('--hs-grid', metavar='LIST', help='instead of --sea-states: Hs values, m (e.g. 1,2,3)')
    parser.add_argument('--tp-grid', metavar='LIST', help='with --hs-grid: Tp values, s (e.g. 8,10,12)')
    parser.add_argument('--wind-kn', type=float, metavar='W',
                        help='with --hs-grid: mean wind, kn (default: the table row of nearest Hs)')
    parser.add_argument('--designs', default=','.join(DESIGNS), metavar='LIST',
                        help='designs, comma-separated (default conventional,concept)')
    parser.add_argument('--runs', type=int, default=50, metavar='N', help='launches per cell (default 50)')
    parser.add_argument('--seed', type=int, default=1, metavar='K', help='first seed (default 1)')
    parser.add_argument('--study', choices=STUDIES, default='baseline',
                        help='appendix study: shock absorber on/off, pay-out 0.5 vs 0.8 m/s, '
                             'constant-tension winch (default baseline)')
    parser.add_argument('--ct-speed-m-min', type=float, default=120.0, metavar='V',
                        help='constant-tension study: winch speed limit, m/min (default 120)')
    parser.add_argument('--out', default='workability', metavar='DIR',
                        help='output folder; holds the cell cache, so a rerun resumes (default ./workability)')
    parser.add_argument('--workers', type=int, default=1, metavar='N',
                        help='processes running cells side by side (default 1: each ensemble already '
                             'runs its launches in parallel on every core, numba threads)')
    parser.add_argument('--scheduler', metavar='local|tcp://HOST:PORT', help=SCHEDULER_HELP)
    parser.add_argument('--no-plots', action='store_true', help='skip the PNG plots')
    parser.add_argument('--plot-sea-state', metavar='KEY',
                        help='sea state of the sample-launch plot (default 5 if studied, else the last)')
    parser.add_argument('--limits', metavar='NAME|FILE', help=POLICY_HELP)
    parser.add_argument('--config', metavar='DIR', help='folder of the model parameter files (default config/)')
    parser.add_argument('--json', action='store_true', help='print a JSON summary on stdout')


def run(args: argparse.Namespace) -> int:
    # the numerics load here, not with the parser (issue 13: start-up)
    from ..limits import load_limit_policy
    from ..prediction import ensemble_seeds
    from ..workability import (grid_sea_states, parse_sea_state_list, run_study, sample_launch_series,
                               study_variants, table_sea_states)
    if args.runs < 1:
        raise ParameterError(f'--runs must be >= 1, got {args.runs}')
    if args.workers < 1:
        raise ParameterError(f'--workers must be >= 1, got {args.workers}')
    scheduler = parse_scheduler(args.scheduler)
    designs = [d.strip() for d in args.designs.split(',') if d.strip()]
    for d in designs:
        if d not in DESIGNS:
            raise ParameterError(f'--designs: {d!r} is not one of {DESIGNS}')
    if args.hs_grid or args.tp_grid:
        if not (args.hs_grid and args.tp_grid):
            raise ParameterError('give both --hs-grid and --tp-grid')
        hs = _floats(args.hs_grid, '--hs-grid')
        tp = _floats(args.tp_grid, '--tp-grid')
        if any(h < 0 for h in hs) or any(t <= 0 for t in tp):
            raise ParameterError('--hs-grid must be >= 0 and --tp-grid > 0')
        seas = grid_sea_states(hs, tp, args.wind_kn)
    else:
        seas = table_sea_states(parse_sea_state_list(args.sea_states))
    policy = load_limit_policy(args.limits)
    variants = study_variants(args.study, args.ct_speed_m_min)
    seeds = ensemble_seeds(args.seed, args.runs)
    out = Path(args.out)
    command = 'rescue-craft-sim workability ' + ' '.join(shlex.quote(a) for a in sys.argv[2:]) \
        if len(sys.argv) > 1 and sys.argv[1] == NAME else ''
    study = run_study(variants, designs, seas, seeds, policy, out, workers=args.workers,
                      config_dir=args.config, command=command, scheduler=scheduler)
    plots = []
    if not args.no_plots:
        from ..plots import plot_exceedance, plot_sample_launches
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
        for variant in variants:
            launches = {}
            for design in designs:
                sample = sample_launch_series(variant, design, sea, seeds[0], args.config)
                launches[f'{design}, {sea.name}, seed {seeds[0]} ({sample["peaks"].status})'] = sample
            plots.append(plot_sample_launches(launches, policy, out / f'sample_launch_{variant.name}_{key}.png',
                                              f'Sample launches, {variant.label}'))
    summary = {'csv': str(study['csv']), 'markdown': str(study['markdown']),
               'plots': [str(p) for p in plots], 'workability': study['workability'],
               'cells': len(study['cells']), 'runs_per_cell': len(seeds)}
    if args.json:
        print_json(summary)
    else:
        print(study['markdown'].read_text(encoding='utf-8'))
        for path in [study['csv'], study['markdown'], *plots]:
            print(f'wrote {path}')
    return 0
