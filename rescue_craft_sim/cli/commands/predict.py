"""``rescue-craft-sim predict``: Monte-Carlo launch prediction and the go/no-go decision."""
from __future__ import annotations

import argparse
import math
import os
import shlex
import sys
from typing import TYPE_CHECKING, Any, Dict, Optional, Tuple

from rescue_craft_sim.settings.choices import DESIGNS, MAX_HEADING_OFFSET_DEG, POLICY_HELP, SIDE_CHOICES
from rescue_craft_sim.decision.levels import Level
# light: distributed loads only when a scheduler is asked for
from rescue_craft_sim.studies.cluster import SCHEDULER_HELP, cluster_ensemble, dask_client, parse_scheduler
from rescue_craft_sim.cli.commands.common import (add_direction_arguments, add_operation_argument, add_sea_arguments,
                                                  add_set_argument,
                                                  check_new_file, criterion_value_text, direction_overrides,
                                                  parse_overrides, print_json, sea_from_args, sea_to_dict,
                                                  shipped_default, split_overrides)
from rescue_craft_sim.craft.kernel_cache import announce_compilation
from rescue_craft_sim.cli.commands.options import CommandOptions, SettingType

if TYPE_CHECKING:  # the numerics load when the command runs, not with the parser
    from rescue_craft_sim.decision.lee import LeeAdvice
    from rescue_craft_sim.decision.prediction import EnsemblePrediction

NAME = 'predict'
HELP = ('predict a launch (or with --operation recovery a recovery) now (Monte-Carlo ensemble) and print '
        'GO / CAUTION / NO-GO with the reason')
ADVISOR_SETTINGS = 'rescue_craft_sim.decision.advisory:AdvisorSettings'   # --runs and --seed: the advisor's own


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--design', choices=DESIGNS, default='conventional', help='davit design')
    add_operation_argument(parser, 'an ensemble of recoveries (hook-on, lift-off, hoisting) judged by the same '
                                   'policy for its phases, the DNV lift-off cross-check printed beside; not with '
                                   '--sides, --heading-offsets, --report or --scheduler')
    add_sea_arguments(parser)
    add_direction_arguments(parser)
    parser.add_argument('--runs', type=SettingType(ADVISOR_SETTINGS, 'n_runs'), metavar='N',
                        help=f'ensemble size, 1 to 100000 (default: {shipped_default("advisor.yaml", "n_runs")})')
    parser.add_argument('--seed', type=SettingType(ADVISOR_SETTINGS, 'seed'), metavar='K',
                        help=f'first seed; runs use K .. K+N-1 (default: {shipped_default("advisor.yaml", "seed")})')
    parser.add_argument('--limits', metavar='NAME|FILE', help=POLICY_HELP)
    parser.add_argument('--config', metavar='DIR', help='folder of the model parameter files (default config/)')
    add_set_argument(parser)
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--report', metavar='DECISION.html',
                        help='also write a one-page, self-contained, printable decision record into this new '
                             'file (inputs, model and policy versions, verdict and reason, criteria, exceedance '
                             'plot, when and by what; docs/plots_and_scene.md)')
    lee = parser.add_argument_group('the lee: sides and headings (MODEL.md §12.7; docs/directional_seas.md)')
    lee.add_argument('--sides', choices=SIDE_CHOICES, default=None,
                     help='launch: the davit on the launch side only (the default); both: also the davit on the '
                          'other side, which sees the same sea mirrored (a sea from DEG is from -DEG there): JSON '
                          '"sides", one text line per side, and which side is the lee')
    lee.add_argument('--heading-offsets', type=heading_offsets, metavar='DEG,DEG,...',
                     help='also judge the launch with the FPSO turned by each offset (deg, change of the true '
                          'heading: positive clockwise seen from above, the bow to starboard; within ±180), on '
                          'each side judged: every wave system\'s and the wind\'s direction from the bow moves '
                          '(+DEG on a port davit, -DEG on a starboard one); JSON "heading_advice". '
                          'e.g. --heading-offsets -30,-15,15,30')
    parser.add_argument('--curtail', action='store_true',
                        help='stop each ensemble after 1/8, 1/4 or 1/2 of its runs (from 100 runs) once they '
                             'settle a NO-GO, i.e. the other runs cannot make it better: the level is the whole '
                             "ensemble's, the probabilities those of the runs made (what the live recovery "
                             'advisory and lee advice do; docs/decision.md)')
    parser.add_argument('--scheduler', metavar='local|tcp://HOST:PORT', help=SCHEDULER_HELP)
    parser.add_argument('--workers', type=SettingType(CommandOptions, 'workers'), default=None, metavar='N',
                        help='with --scheduler local: worker processes (default: the number of cores)')


def heading_offsets(text: str) -> Tuple[float, ...]:
    """``--heading-offsets``: comma-separated offsets in degrees, each finite and within ±180."""
    offsets = []
    for item in text.split(','):
        try:
            value = float(item)
        except ValueError:
            raise argparse.ArgumentTypeError(f'{item.strip()!r} is not a number (expected e.g. -30,-15,15,30)') \
                from None
        if not math.isfinite(value) or abs(value) > MAX_HEADING_OFFSET_DEG:
            raise argparse.ArgumentTypeError(f'{item.strip()} is not within ±{MAX_HEADING_OFFSET_DEG:g} deg')
        offsets.append(value)
    return tuple(offsets)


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
        'planned_runs': prediction.planned_runs or prediction.n_runs,
        'wall_time_s': prediction.wall_time_s,
    }


def _headline(prediction: EnsemblePrediction, advisory: Any) -> str:
    """The decision line (the decision record's, studies/decision_record.py)."""
    # lazy: the record's module loads only when the command runs, never with the parser
    from rescue_craft_sim.studies.decision_record import record_headline
    return record_headline(prediction, advisory)


def _print_text(prediction: EnsemblePrediction, advisory: Any, quantities: Dict[str, str]) -> None:
    """The prediction as text; ``quantities``: criterion name -> the quantity it judges."""
    sea = prediction.sea
    operation = ', recovery' if prediction.operation == 'recovery' else ''
    print(f'{prediction.design} davit{operation}, {sea.name} (Hs {sea.hs_m:g} m, Tp {sea.tp_s:g} s, '
          f'wind {sea.wind_mean_kn:g} kn), {prediction.n_runs} runs (seeds '
          f'{prediction.seeds[0]}..{prediction.seeds[-1]}) in {prediction.wall_time_s:.1f} s wall time')
    print(f'  {_headline(prediction, advisory)}')
    if not prediction.criteria:
        return
    width = max([22] + [len(name) + 2 for name in prediction.criteria])
    print(f'  {"criterion":<{width}}{"CAUTION at":>12}{"P":>8}{"bound":>8}{"NO-GO at":>12}{"P":>8}{"bound":>8}'
          f'{"P50":>11}{"P90":>11}  outcome')
    for item in prediction.criteria.values():
        def level(v):
            return '-' if v is None or not math.isfinite(v) else \
                criterion_value_text(v, item.unit, quantities.get(item.name, ''))

        def pct(p, threshold):
            return '-' if threshold is None else f'{100 * p:.1f}%'
        print(f'  {item.name:<{width}}{level(item.caution_threshold):>12}'
              f'{pct(item.p_caution, item.caution_threshold):>8}'
              f'{pct(item.p_caution_upper, item.caution_threshold):>8}{level(item.threshold):>12}'
              f'{pct(item.p_exceed, item.threshold):>8}{pct(item.p_upper, item.threshold):>8}'
              f'{level(item.p50):>11}{level(item.p90):>11}  {item.outcome}')


def run(args: argparse.Namespace) -> int:
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.decision.advisory import load_advisor_settings
    from rescue_craft_sim.decision.limits import load_limit_policy
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.decision.prediction import ensemble_seeds
    sea = sea_from_args(args)
    settings = load_advisor_settings()
    runs = settings.n_runs if args.runs is None else args.runs
    seed = settings.seed if args.seed is None else args.seed
    config_overrides, limit_overrides = split_overrides(args.set)
    policy = load_limit_policy(args.limits, limit_overrides or None)
    config = load_launch_config(args.design, args.config, direction_overrides(args, config_overrides) or None)
    seeds = ensemble_seeds(seed, runs)
    scheduler = parse_scheduler(args.scheduler)
    if args.operation == 'recovery':
        launch_only = [name for name, given in (('--sides', args.sides), ('--heading-offsets', args.heading_offsets),
                                                ('--report', args.report), ('--scheduler', scheduler)) if given]
        if launch_only:
            raise ValueError(f'--operation recovery: {", ".join(launch_only)} judge a launch only')
        if config.sequence.timed_entry:
            raise ValueError('--operation recovery: sequence.timed_entry is a launch option')
    if args.report:   # before the ensemble, not after it
        # lazy: numpy loads when the command runs, never with the parser (test/test_cli.py)
        from rescue_craft_sim.studies.plots import optional_pyplot_available
        check_new_file(args.report, '--report')
        missing = optional_pyplot_available()
        if missing:
            raise ValueError(f'--report: {missing}')
    announce_compilation(NAME)   # input checked: the launch kernel runs next
    if scheduler is None:
        prediction, advisory, advice = _judge(args, config, sea, seeds, policy, {})
    else:
        workers = (os.cpu_count() or 1) if args.workers is None else args.workers
        with dask_client(scheduler, workers) as client:
            prediction, advisory, advice = _judge(args, config, sea, seeds, policy,
                                                  {'simulate': cluster_ensemble(client)})
    if args.report:
        _write_report(args, prediction, advisory, policy, config, sea)
    recovery = _recovery_summary(prediction)
    if args.json:
        summary = prediction_to_json(prediction, advisory)
        if recovery is not None:
            summary['operation'] = 'recovery'
            summary['recovery'] = recovery
        if advice is not None:
            summary.update(advice_to_json(advice))
        if args.report:
            summary['report_file'] = args.report
        print_json(summary)
    else:
        _print_text(prediction, advisory, {c.name: c.quantity for c in policy.criteria})
        if recovery is not None:
            # lazy: the recovery's module loads numpy, never with the parser (test/test_cli.py)
            from rescue_craft_sim.craft.recovery import recovery_summary_sentence
            print(f'  {recovery_summary_sentence(recovery)}')
        if advice is not None:
            _print_advice(advice)
        if args.report:
            print(f'  decision record: {args.report}')
    return 0


def _judge(args: argparse.Namespace, config: Any, sea: Any, seeds: Any, policy: Any,
           predict_kwargs: Dict[str, Any]) -> Tuple[Any, Any, Optional[LeeAdvice]]:
    """The launch held, then (when asked) the other side and the headings on the same seeds."""
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.decision.advisory import advisory_from_prediction
    from rescue_craft_sim.decision.lee import held_alternative, lee_advice
    from rescue_craft_sim.decision.prediction import predict_curtailed, predict_launch
    predict = predict_curtailed if args.curtail else predict_launch
    prediction = predict(config, sea, seeds, policy, design=args.design, operation=args.operation, **predict_kwargs)
    advisory = advisory_from_prediction(prediction, policy, 0.0, {'sea_state': sea.name})
    if args.sides is None and not args.heading_offsets:
        return prediction, advisory, None
    advice = lee_advice(config, sea, seeds, policy, held_alternative(config, prediction, advisory),
                        both_sides=args.sides == 'both', heading_offsets_deg=args.heading_offsets or (),
                        predict=predict, **predict_kwargs)
    return prediction, advisory, advice


def _recovery_summary(prediction: EnsemblePrediction) -> Optional[Dict[str, Any]]:
    """A recovery ensemble's own outcome (craft.recovery.recovery_ensemble_summary), or None."""
    if prediction.operation != 'recovery':
        return None
    # lazy: the recovery's module loads numpy, never with the parser (test/test_cli.py)
    from rescue_craft_sim.craft.recovery import recovery_ensemble_summary
    return recovery_ensemble_summary(prediction.recovery)


def advice_to_json(advice: LeeAdvice) -> Dict[str, Any]:
    """The keys ``--sides`` and ``--heading-offsets`` add to ``predict --json``."""
    # lazy: the lee's module loads numpy, never with the parser (test/test_cli.py)
    from rescue_craft_sim.decision.lee import alternative_record
    return {'lee': advice.lee, 'sides': [alternative_record(a, advice.lee) for a in advice.sides],
            'heading_advice': [alternative_record(a, advice.lee) for a in advice.headings],
            'advice': advice.sentence()}


def _limiting_words(alternative: Any) -> str:
    """The limiting criterion and its probability at the level it sets (CAUTION's for a GO)."""
    name = alternative.limiting_criterion
    item = None if alternative.prediction is None else alternative.prediction.criteria.get(name)
    if item is None:   # no criterion sets the level (e.g. an ensemble too small for a GO): the reason does
        return alternative.advisory.reason
    nogo = alternative.level == Level.NO_GO or item.caution_threshold is None
    p, bound = (item.p_exceed, item.p_upper) if nogo else (item.p_caution, item.p_caution_upper)
    which = Level.NO_GO if nogo else Level.CAUTION
    return f'limiting {name}: P({which}) {100 * p:.1f} %, upper bound {100 * bound:.1f} %'


def _print_advice(advice: LeeAdvice) -> None:
    """One line per side, one per heading, then the advice."""
    for alternative in advice.sides:
        lee = ', the lee' if alternative.side == advice.lee else ''
        print(f'  {alternative.side} davit{lee} (sea from {alternative.waves.direction_deg:g} deg): '
              f'{alternative.level}; {_limiting_words(alternative)}')
    for alternative in advice.headings:
        print(f'  heading {alternative.heading_offset_deg:+g} deg, {alternative.side} davit (sea from '
              f'{alternative.waves.direction_deg:g} deg): {alternative.level}; {_limiting_words(alternative)}')
    print(f'  advice: {advice.sentence()}')


def _write_report(args: argparse.Namespace, prediction: Any, advisory: Any, policy: Any, config: Any,
                  sea: Any) -> None:
    """The decision record (studies/decision_record.py), written whole or not at all."""
    # lazy: the record's module (numpy, matplotlib) loads only when a record is asked for
    from rescue_craft_sim.studies.decision_record import (decision_record_html, input_rows, record_context,
                                                          record_headline, write_record_file)
    context = record_context(
        'rescue-craft-sim predict', 'rescue-craft-sim ' + shlex.join(getattr(args, 'argv', None) or sys.argv[1:]),
        input_rows(sea, prediction.design, args.config, parse_overrides(args.set), config.fpso.launch_side))
    text = decision_record_html(prediction, advisory, record_headline(prediction, advisory), policy, context)
    try:
        write_record_file(args.report, text)
    except OSError as error:
        raise OSError(error.errno, f'--report {args.report}: could not write the record: '
                      f'{error.strerror or error}') from error
