"""``rescue-craft-sim predict``: Monte-Carlo launch prediction and the go/no-go decision."""
from __future__ import annotations

import argparse
import math
import os
from typing import TYPE_CHECKING, Any, Dict, Optional

from ..choices import DESIGNS, POLICY_HELP
from ..cluster import SCHEDULER_HELP   # light: distributed loads only when a scheduler is asked for
from .common import add_sea_arguments, print_json, sea_from_args, sea_to_dict

if TYPE_CHECKING:  # the numerics load when the command runs, not with the parser
    from ..prediction import EnsemblePrediction

NAME = 'predict'
HELP = 'predict a launch now (Monte-Carlo ensemble) and print GO / CAUTION / NO-GO with the reason'
KERNELS = True  # the launch kernel: cli.py says so when it must be compiled first


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--design', choices=DESIGNS, default='conventional', help='davit design')
    add_sea_arguments(parser)
    parser.add_argument('--runs', type=int, metavar='N',
                        help='ensemble size (default: n_runs of config/advisor.yaml, 200)')
    parser.add_argument('--seed', type=int, metavar='K',
                        help='first seed; runs use K .. K+N-1 (default: seed of config/advisor.yaml)')
    parser.add_argument('--limits', metavar='NAME|FILE', help=POLICY_HELP)
    parser.add_argument('--config', metavar='DIR', help='folder of the model parameter files (default config/)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--scheduler', metavar='local|tcp://HOST:PORT', help=SCHEDULER_HELP)
    parser.add_argument('--workers', type=int, default=None, metavar='N',
                        help='with --scheduler local: worker processes (default: the number of cores)')


def _finite_or_none(value: Optional[float]) -> Optional[float]:
    return None if value is None or not math.isfinite(value) else float(value)


def prediction_to_json(prediction: EnsemblePrediction, advisory: Any) -> Dict[str, Any]:
    """The JSON object of ``predict --json`` (also used by the workability study)."""
    criteria = {}
    for name, item in prediction.criteria.items():
        criteria[name] = {
            'p_exceed': _finite_or_none(item.p_exceed), 'p_upper': _finite_or_none(item.p_upper),
            'threshold': _finite_or_none(item.threshold), 'n_exceed': item.n_exceed,
            'caution_p_exceed': _finite_or_none(item.p_caution),
            'caution_p_upper': _finite_or_none(item.p_caution_upper),
            'caution_threshold': _finite_or_none(item.caution_threshold),
            'p50': _finite_or_none(item.p50), 'p90': _finite_or_none(item.p90),
            'unit': item.unit, 'phase': item.phase, 'outcome': item.outcome,
            'description': item.description}
    return {
        'level': advisory.level, 'reason': advisory.reason, 'n_runs': prediction.n_runs,
        'n_valid': prediction.n_valid, 'design': prediction.design, 'source': prediction.source,
        'sea_state': sea_to_dict(prediction.sea), 'seeds': [prediction.seeds[0], prediction.seeds[-1]],
        'limiting_criterion': advisory.values.get('limiting_criterion'),
        'failures': [{'seed': f.seed, 'status': f.status, 'reason': f.reason} for f in prediction.failures],
        'error': prediction.error, 'criteria': criteria, 'values': advisory.values,
        'wall_time_s': prediction.wall_time_s,
    }


def _print_text(prediction: EnsemblePrediction, advisory: Any) -> None:
    from ..limits import format_value
    sea = prediction.sea
    print(f'{prediction.design} davit, {sea.name} (Hs {sea.hs_m:g} m, Tp {sea.tp_s:g} s, '
          f'wind {sea.wind_mean_kn:g} kn), {prediction.n_runs} runs (seeds '
          f'{prediction.seeds[0]}..{prediction.seeds[-1]}) in {prediction.wall_time_s:.1f} s wall time')
    # the level once: the reason starts with it ("NO-GO: ...")
    reason = advisory.reason if advisory.reason.startswith(advisory.level) else \
        f'{advisory.level}: {advisory.reason}'
    print(f'  {reason}')
    if not prediction.criteria:
        return
    width = max([22] + [len(name) + 2 for name in prediction.criteria])
    print(f'  {"criterion":<{width}}{"CAUTION at":>12}{"P":>8}{"bound":>8}{"NO-GO at":>12}{"P":>8}{"bound":>8}'
          f'{"P50":>11}{"P90":>11}  outcome')
    for item in prediction.criteria.values():
        def level(v):
            return '-' if v is None else format_value(v, item.unit)

        def pct(p, threshold):
            return '-' if threshold is None else f'{100 * p:.1f}%'
        print(f'  {item.name:<{width}}{level(item.caution_threshold):>12}'
              f'{pct(item.p_caution, item.caution_threshold):>8}'
              f'{pct(item.p_caution_upper, item.caution_threshold):>8}{level(item.threshold):>12}'
              f'{pct(item.p_exceed, item.threshold):>8}{pct(item.p_upper, item.threshold):>8}'
              f'{level(item.p50) if math.isfinite(item.p50) else "-":>11}'
              f'{level(item.p90) if math.isfinite(item.p90) else "-":>11}  {item.outcome}')


def run(args: argparse.Namespace) -> int:
    from ..advisory import advisory_from_prediction, load_advisor_settings
    from ..cluster import cluster_ensemble, dask_client, parse_scheduler
    from ..limits import load_limit_policy
    from ..parameters import load_launch_config
    from ..prediction import ensemble_seeds, predict_launch
    sea = sea_from_args(args)
    settings = load_advisor_settings()
    runs = settings.n_runs if args.runs is None else args.runs
    seed = settings.seed if args.seed is None else args.seed
    if runs < 1:
        raise ValueError(f'--runs must be >= 1, got {runs}')
    if seed < 0:
        raise ValueError(f'--seed must be >= 0, got {seed}')
    policy = load_limit_policy(args.limits)
    config = load_launch_config(args.design, args.config)
    seeds = ensemble_seeds(seed, runs)
    scheduler = parse_scheduler(args.scheduler)
    if scheduler is None:
        prediction = predict_launch(config, sea, seeds, policy, design=args.design)
    else:
        workers = (os.cpu_count() or 1) if args.workers is None else args.workers
        if workers < 1:
            raise ValueError(f'--workers must be >= 1, got {workers}')
        with dask_client(scheduler, workers) as client:
            prediction = predict_launch(config, sea, seeds, policy, design=args.design,
                                        simulate=cluster_ensemble(client))
    advisory = advisory_from_prediction(prediction, policy, 0.0, {'sea_state': sea.name})
    if args.json:
        print_json(prediction_to_json(prediction, advisory))
    else:
        _print_text(prediction, advisory)
    return 0
