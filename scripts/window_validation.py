#!/usr/bin/env python3
"""Validation of the launch windows (MODEL.md §11) on simulated seas where the truth is known.

Part A — prediction error against the lead time τ (from "now" = --at): correlation and
normalised RMS error (RMS error / std of the truth) of the wave at the FPSO, the FPSO roll
and the nock's vertical motion, for the radar fit and the motion-only AR forecast, pooled
over --error-seeds seeds.

Part B — over --seeds seeds (default sea state 3, conventional davit, where random starts
exceed 20-80 % of the time), the rate of NO-GO exceedance of the TRUE launch started at
the advised time, "now", a random candidate time (the mean over the candidates), and the
oracle (the best candidate of the true outcomes). The truth runs are the nominal runs on
the true sea with the scenario's gusts; the window's nominal runs use other gusts (seed +
500000), so the advice knows nothing of the true wind, and the ensemble members' seeds
differ per scenario (all scenarios are looked at the same --at). Calibration: predicted
P(exceed) of every ensemble candidate against the realised frequency.

Part C (``--timed-entry``, radar) — the timed water entry (MODEL.md §11's option,
rescue_craft_sim/craft/timed_entry.py) against untimed launches, over the same seeds: per sea, one
untimed and one timed window search at --at; the TRUE launches of every candidate of both
(untimed: winch starts every 5 s; timed: the winch starts at --at, water entries every 5 s
from the earliest a hold allows). Rates of NO-GO exceedance of the timed launch at the
advised entry, at the earliest entry (no hold), at a random entry, the timed oracle, and of
the untimed launch at the advised start, now, a random start and the untimed oracle; and
per criterion, how often it reached its NO-GO level in each case (which criteria changed);
and how often a wave reached the keel during the hold (before the winch paid out again).
``--hold-sigma`` overrides ``sequence.hold_sigma_factor`` (3 σ is higher than the concept's
craft hangs at the start of the lowering in sea state 6).

Part D (``--operation recovery``, radar) — the lift window (MODEL.md §13.3), validated as
part B: over the same seeds, the TRUE recovery (perfect prediction, the scenario's own gusts)
hauled in at the advised moment, now, a random candidate (the mean over the candidates) and
the oracle (the best true candidate, per figure): the rate of the §13 recovery judgement
reaching NO-GO, the share of lift-offs caught again by a crest (re-contact), the share with
a snap after lift-off, the largest wire tension after lift-off / (MBL/6); which criteria
reached NO-GO; how well the window's nominal severities order the true ones (Spearman, per
sea, over its candidates); calibration of the ensembles' P(exceed).

Directions (MODEL.md §12.6, part B only): ``--wave-dir``, ``--spreading``, ``--swell-*``,
``--wind-dir``, ``--near-field`` and ``--fit`` are the ``window`` command's own options (its
parser and forecast, rescue_craft_sim/cli/commands/window.py): each scenario's window is searched
on the polar scans and the chosen fit as ``window --seed K`` would, and the true launches drive
the FPSO through the six-DoF table. Part A in a short-crested sea is scripts/radar_2d_report.py.

Smoke run:   .venv/bin/python scripts/window_validation.py --seeds 2 --error-seeds 2
Short-crested: .venv/bin/python scripts/window_validation.py --error-seeds 0 --seeds 30 --runs 15 \
               --spreading 4 --wave-dir 90 --fit directional
Lift window: .venv/bin/python scripts/window_validation.py --operation recovery --error-seeds 0 --seeds 10 --horizon 30
Full run:    .venv/bin/python scripts/window_validation.py --seeds 100 --json out.json
Timed entry: .venv/bin/python scripts/window_validation.py --timed-entry --seeds 100 --error-seeds 0 --json t.json
Prints only; asserts nothing.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from rescue_craft_sim.cli.commands.common import add_direction_arguments, direction_overrides  # noqa: E402
from rescue_craft_sim.cli.commands.window import build_forecast  # noqa: E402
from rescue_craft_sim.vessel.fpso_motion import FpsoGeometry, FpsoResponse, RigidMotion, fpso_rao_for  # noqa: E402
from rescue_craft_sim.craft.simulation import load_launch_config  # noqa: E402
from rescue_craft_sim.craft.timed_entry import earliest_entry_s, entry_plan, hold_height_m  # noqa: E402
from rescue_craft_sim.windows.launch_window import (MotionForecast, RadarForecast, WindowSettings,  # noqa: E402
                                            nominal_recoveries, nominal_runs, run_exceeds, run_level,
                                            run_severity, search_window)
from rescue_craft_sim.decision.limits import evaluate_launch, load_limit_policy  # noqa: E402
from rescue_craft_sim.windows.motion_prediction import fit_motion_forecaster  # noqa: E402
from rescue_craft_sim.vessel.rao import load_rao_table  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.windows.wave_prediction import WaveForecast, fit_scans, predicted_quantity  # noqa: E402
from rescue_craft_sim.sea.wave_radar import RadarSettings, WaveRadar  # noqa: E402
from rescue_craft_sim.sea.waves import realise_waves  # noqa: E402

LEAD_BINS_S = [(0, 10), (10, 20), (20, 30), (30, 45), (45, 60), (60, 90), (90, 120), (120, 150)]
CAL_BINS = [(0.0, 0.1), (0.1, 0.3), (0.3, 0.6), (0.6, 0.9), (0.9, 1.0001)]


def measured_motion(truth, rao, at_s: float, history_s: float, dt: float) -> RigidMotion:
    first = max(0.0, at_s - history_s)
    return FpsoResponse(truth, rao).motion(np.arange(math.ceil(first / dt), math.floor(at_s / dt) + 1) * dt)


def nock_z(displacement: np.ndarray, geometry: FpsoGeometry) -> np.ndarray:
    b_y, b_z = geometry.nock_body_m
    roll = displacement[2]
    return displacement[1] + np.sin(roll) * b_y + np.cos(roll) * b_z - b_z


def prediction_errors(args, sea, config, rao) -> dict:
    geometry = config.fpso
    pooled = {}   # (source, quantity, bin) -> (pred list, truth list)

    def add(source, quantity, tau, pred, truth):
        for a, b in LEAD_BINS_S:
            m = (tau >= a) & (tau < b)
            if np.any(m):
                key = (source, quantity, f'{a}-{b}')
                p, t = pooled.setdefault(key, ([], []))
                p.append(pred[m])
                t.append(truth[m])

    tau = np.arange(0.0, 150.0, 0.5)
    for seed in range(args.first_seed, args.first_seed + args.error_seeds):
        truth = realise_waves(sea, seed, config.waves)
        t = args.at + tau
        true = {q: predicted_quantity(truth, q, t, rao, geometry) for q in ('wave', 'roll', 'nock')}
        radar = WaveRadar(truth, RadarSettings(), seed=seed)
        fit = fit_scans(radar.history(args.at, 120.0), radar.settings, waves=config.waves)
        for q in ('wave', 'roll', 'nock'):
            add('radar', q, tau, predicted_quantity(fit.field, q, t, rao, geometry), true[q])
        fc = fit_motion_forecaster(measured_motion(truth, rao, args.at, 600.0,
                                                   config.numerics.motion_sample_interval_s), args.at)
        steps = int(tau[-1] / fc.settings.step_s) + 1
        ft = fc.now_s + fc.settings.step_s * np.arange(1, steps + 1)
        mean = fc.forecast(steps)
        pred = {'roll': np.interp(t, ft, mean[2]), 'nock': np.interp(t, ft, nock_z(mean, geometry))}
        for q in ('roll', 'nock'):
            add('motion', q, tau, pred[q], true[q])
    table = {}
    for (source, quantity, span), (p, tr) in pooled.items():
        p, tr = np.concatenate(p), np.concatenate(tr)
        table.setdefault(source, {}).setdefault(quantity, {})[span] = {
            'correlation': float(np.corrcoef(p, tr)[0, 1]),
            'nrmse': float(np.sqrt(np.mean((p - tr) ** 2)) / np.std(tr))}
    return table


def scenario_settings(args, seed: int, **changes) -> WindowSettings:
    # every scenario is looked at the same --at: members' seeds of their own per scenario,
    # or the unknown part (beyond the zone / AR horizon) would be the same draw in all
    return WindowSettings(horizon_s=args.horizon, ensemble_runs=args.runs,
                          ensemble_seed=1_000_000 + 1000 * seed, **changes)


def scenario_forecast(args, truth, sea, config, rao, source: str, seed: int, settings: WindowSettings):
    """What the window of scenario ``seed`` is searched on: the radar fit of its scans, or
    the AR forecast of its measured motion, at --at. With the direction options, the window
    command's own forecast (polar scans and --fit in a short-crested sea, the six-DoF table)."""
    if args.directional:
        forecast, info = build_forecast(argparse.Namespace(seed=seed, at=args.at, source=source, range=None,
                                                           fit=args.fit), sea, config, rao)
        args.forecast_info.setdefault(seed, info)
        return forecast
    if source == 'radar':
        radar = WaveRadar(truth, RadarSettings(), seed=seed)
        fit = fit_scans(radar.history(args.at, 120.0), radar.settings, waves=config.waves)
        return RadarForecast(fit, rao, sea, config.waves, config.fpso)
    fc = fit_motion_forecaster(measured_motion(truth, rao, args.at, 600.0,
                                               config.numerics.motion_sample_interval_s), args.at)
    return MotionForecast(fc, rao, sea, config.waves, settings.blend_s)


def true_launches(args, truth, sea, config, rao, seed: int, settings: WindowSettings, starts, entries=None):
    """The TRUE launches (perfect prediction, the scenario's own gusts) of the candidates:
    winch starts ``starts`` (timed entry: and water entries ``entries``)."""
    perfect = RadarForecast(WaveForecast.perfect_from(truth, args.at), rao, sea, config.waves, config.fpso)
    return nominal_runs(config, sea, perfect, args.at, starts, seed, settings, entries=entries)


def window_outcomes(args, sea, config, rao, policy, source: str) -> dict:
    rows, calibration = [], []
    started = time.perf_counter()
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        settings = scenario_settings(args, seed)
        truth = realise_waves(sea, seed, config.waves)
        forecast = scenario_forecast(args, truth, sea, config, rao, source, seed, settings)
        window = search_window(config, sea, forecast, args.at, policy, settings=settings,
                               nominal_seed=seed + 500_000)
        # the truth drives the FPSO through the table its own sea needs (six-DoF off the beam)
        true_rao = fpso_rao_for(config.fpso, truth, config.folder) if args.directional else rao
        starts = [c.start_s for c in window.candidates]
        true_peaks = true_launches(args, truth, sea, config, true_rao, seed, settings, starts)
        exceed = np.array([run_exceeds(p, policy, config.design) for p in true_peaks], dtype=float)
        # strict GO (no criterion even at its CAUTION level) of the true launches, for the
        # workability weighting (scripts/window_report.py)
        go = np.array([run_level(p, policy, config.design) == 'GO' for p in true_peaks], dtype=float)
        best = starts.index(window.best_start_s)
        rows.append({'seed': seed, 'advised': exceed[best], 'now': exceed[0], 'random': float(np.mean(exceed)),
                     'oracle': float(np.min(exceed)), 'advised_go': go[best], 'now_go': go[0],
                     'random_go': float(np.mean(go)), 'oracle_go': float(np.max(go)),
                     'best_start_in_s': window.best_start_s - args.at,
                     'p_exceed_best': window.p_exceed_best, 'p_exceed_now': window.p_exceed_now,
                     'predictable_s': window.predictable_s, 'wall_time_s': window.wall_time_s})
        for i, c in enumerate(window.candidates):
            if c.p_exceed is not None:
                calibration.append((c.p_exceed, exceed[i]))
        print(f'  {source} seed {seed}: advised +{window.best_start_s - args.at:.0f} s '
              f'p={window.p_exceed_best:.2f} -> {int(exceed[best])}, now p={window.p_exceed_now:.2f} '
              f'-> {int(exceed[0])}, random {np.mean(exceed):.2f}, oracle {int(np.min(exceed))} '
              f'({window.wall_time_s:.1f} s)', flush=True)
    n = len(rows)
    summary = {k: float(np.mean([r[k] for r in rows])) for k in ('advised', 'now', 'random', 'oracle', 'advised_go',
                                                                 'now_go', 'random_go', 'oracle_go')}
    summary['n_seeds'] = n
    summary['wall_time_s'] = time.perf_counter() - started
    return {'summary': summary, 'calibration': calibration_table(calibration), 'rows': rows}


def calibration_table(calibration) -> list:
    """(predicted P(exceed), realised 0/1) pairs binned by CAL_BINS."""
    cal = []
    pairs = np.array(calibration) if calibration else np.zeros((0, 2))
    for a, b in CAL_BINS:
        m = (pairs[:, 0] >= a) & (pairs[:, 0] < b) if pairs.size else np.zeros(0, bool)
        if np.any(m):
            cal.append({'bin': f'{a:.1f}-{min(b, 1.0):.1f}', 'n': int(np.count_nonzero(m)),
                        'predicted': float(np.mean(pairs[m, 0])), 'realised': float(np.mean(pairs[m, 1]))})
    return cal


def nogo_criteria(peaks, policy) -> list:
    """Names of the criteria one true launch reaches the NO-GO level of (a run that cannot be
    judged: 'failed: <status>')."""
    if not peaks.valid:
        return [f'failed: {peaks.status}']
    return [r.name for r in evaluate_launch(peaks, policy) if r.outcome == 'NO-GO']


RECOVERY_FIGURES = ('exceed', 'recontact', 'snap', 'tension_mbl6')
RECOVERY_CASES = ('advised', 'now', 'random', 'oracle')


def spearman(a, b) -> float:
    """Rank correlation of two sequences (NaN when either is constant)."""
    ra = np.argsort(np.argsort(np.asarray(a, float))).astype(float)
    rb = np.argsort(np.argsort(np.asarray(b, float))).astype(float)
    if np.std(ra) == 0 or np.std(rb) == 0:
        return math.nan
    return float(np.corrcoef(ra, rb)[0, 1])


def recovery_outcomes(args, sea, config, rao, policy) -> dict:
    """Part D (module doc): the lift window's advised haul-in against now, random and oracle."""
    rows, calibration = [], []
    criteria: dict = {'advised': {}, 'all': {}}
    started = time.perf_counter()
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        settings = scenario_settings(args, seed)
        truth = realise_waves(sea, seed, config.waves)
        forecast = scenario_forecast(args, truth, sea, config, rao, 'radar', seed, settings)
        window = search_window(config, sea, forecast, args.at, policy, settings=settings,
                               nominal_seed=seed + 500_000, operation='recovery')
        starts = [c.start_s for c in window.candidates]
        perfect = RadarForecast(WaveForecast.perfect_from(truth, args.at), rao, sea, config.waves, config.fpso)
        true_peaks, true_rec = nominal_recoveries(config, sea, perfect, args.at, starts, seed, settings)
        figures = {
            'exceed': np.array([run_exceeds(p, policy, config.design, 'recovery') for p in true_peaks], float),
            'recontact': np.array([r.recontact_count > 0 for r in true_rec], float),
            'snap': np.array([r.liftoff_snap_count > 0 for r in true_rec], float),
            'tension_mbl6': np.array([r.liftoff_tension_mbl6_ratio for r in true_rec], float)}
        best = starts.index(window.best_start_s)
        row = {'seed': seed, 'best_start_in_s': window.best_start_s - args.at, 'level_best': window.level_best,
               'p_exceed_best': window.p_exceed_best, 'p_exceed_now': window.p_exceed_now,
               'wall_time_s': window.wall_time_s,
               'rank_correlation': spearman([c.nominal_severity for c in window.candidates],
                                            [run_severity(p, policy, config.design, 'recovery')
                                             for p in true_peaks])}
        for name, values in figures.items():
            row[name] = {'advised': float(values[best]), 'now': float(values[0]),
                         'random': float(np.mean(values)), 'oracle': float(np.min(values)),
                         'by_candidate': values.tolist()}
        rows.append(row)
        for key, peaks_list in (('advised', [true_peaks[best]]), ('all', true_peaks)):
            for peaks in peaks_list:
                for name in nogo_criteria(peaks, policy):
                    criteria[key][name] = criteria[key].get(name, 0) + 1
        for i, c in enumerate(window.candidates):
            if c.p_exceed is not None:
                calibration.append((c.p_exceed, figures['exceed'][i]))
        e = row['exceed']
        print(f'  recovery seed {seed}: advised +{row["best_start_in_s"]:.0f} s {window.level_best} '
              f'p={window.p_exceed_best:.2f} -> {int(e["advised"])}, now p={window.p_exceed_now:.2f} '
              f'-> {int(e["now"])}, random {e["random"]:.2f}, oracle {int(e["oracle"])}; true NO-GO by '
              f'haul-in {"".join(str(int(v)) for v in e["by_candidate"])}, re-contact '
              f'{"".join(str(int(v)) for v in row["recontact"]["by_candidate"])}, snap '
              f'{"".join(str(int(v)) for v in row["snap"]["by_candidate"])}; rank corr '
              f'{row["rank_correlation"]:.2f} ({window.wall_time_s:.1f} s)', flush=True)
    n = len(rows)
    summary: dict = {name: {case: float(np.mean([r[name][case] for r in rows])) for case in RECOVERY_CASES}
                     for name in RECOVERY_FIGURES}
    corr = [r['rank_correlation'] for r in rows if math.isfinite(r['rank_correlation'])]
    n_candidates = len(rows[0]['exceed']['by_candidate']) if rows else 0
    summary.update(n_seeds=n, wall_time_s=time.perf_counter() - started,
                   rank_correlation_mean=float(np.mean(corr)) if corr else math.nan,
                   rank_correlation_seeds=len(corr),
                   advised_now_share=float(np.mean([r['best_start_in_s'] < 0.5 for r in rows])) if rows else 0.0)
    rates = {key: {name: k / (n if key == 'advised' else n * n_candidates)
                   for name, k in sorted(found.items(), key=lambda kv: -kv[1])}
             for key, found in criteria.items()}
    return {'summary': summary, 'criteria': rates, 'calibration': calibration_table(calibration), 'rows': rows}


def paired_difference(rows, name: str, case: str, other: str) -> tuple:
    """Mean over the seeds of ``case`` minus ``other`` for figure ``name``, and its standard
    error (the seeds' spread / sqrt(n)): how far the advice's gain stands above sampling noise."""
    d = np.array([r[name][case] - r[name][other] for r in rows])
    return float(np.mean(d)), float(np.std(d, ddof=1) / math.sqrt(d.size)) if d.size > 1 else math.nan


def print_recovery(result, sea, design: str) -> None:
    s = result['summary']
    print(f'lift window, {sea.name}, {design}, {s["n_seeds"]} seeds (true recoveries; oracle: the best '
          f'candidate per figure), {s["wall_time_s"]:.0f} s:')
    print(f'  {"figure":<28}' + ''.join(f'{case:>9}' for case in RECOVERY_CASES))
    labels = {'exceed': 'NO-GO rate (§13 judgement)', 'recontact': 're-contact share',
              'snap': 'snap after lift-off share', 'tension_mbl6': 'tension after lift-off/MBL6'}
    for name in RECOVERY_FIGURES:
        print(f'  {labels[name]:<28}' + ''.join(f'{s[name][case]:>9.2f}' for case in RECOVERY_CASES))
    print(f'  advised "haul in now" in {100 * s["advised_now_share"]:.0f} % of seeds; nominal against true '
          f'severity over the candidates: Spearman {s["rank_correlation_mean"]:.2f} (mean of '
          f'{s["rank_correlation_seeds"]} seeds)')
    for other in ('now', 'random', 'oracle'):
        mean, se = paired_difference(result['rows'], 'exceed', 'advised', other)
        print(f'  NO-GO rate, advised minus {other}: {mean:+.2f} (standard error {se:.2f})')
    for key, rates in result['criteria'].items():
        print(f'  NO-GO criteria, {key}: ' + (', '.join(f'{name} {v:.2f}' for name, v in rates.items()) or 'none'))
    for row in result['calibration']:
        print(f'  calibration {row["bin"]}: predicted {row["predicted"]:.2f}, realised '
              f'{row["realised"]:.2f} (n = {row["n"]})')


TIMED_KEYS = ('timed_advised', 'timed_earliest', 'timed_random', 'timed_oracle',
              'untimed_advised', 'untimed_now', 'untimed_random', 'untimed_oracle')


def timed_entry_outcomes(args, sea, config, rao, policy) -> dict:
    """Part C (module doc): the timed entry at the advised entry against untimed launches."""
    timed_config = config.with_overrides({'sequence': {'timed_entry': True, **(
        {} if args.hold_sigma is None else {'hold_sigma_factor': args.hold_sigma})}})
    height = hold_height_m(timed_config, sea, rao)
    first_entry = earliest_entry_s(timed_config, sea, args.at, rao)   # raises if the hold is too high
    rows, calibration = [], []
    criteria = {key: {} for key in ('timed_advised', 'untimed_advised', 'timed_all', 'untimed_all')}

    def count(key, peaks_list):
        for peaks in peaks_list:
            for name in nogo_criteria(peaks, policy):
                criteria[key][name] = criteria[key].get(name, 0) + 1

    started = time.perf_counter()
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        truth = realise_waves(sea, seed, config.waves)
        untimed_settings = scenario_settings(args, seed)
        timed_settings = scenario_settings(args, seed, timed_entry=True)
        forecast = scenario_forecast(args, truth, sea, config, rao, 'radar', seed, untimed_settings)
        untimed = search_window(config, sea, forecast, args.at, policy, settings=untimed_settings,
                                nominal_seed=seed + 500_000)
        timed = search_window(timed_config, sea, forecast, args.at, policy, settings=timed_settings,
                              nominal_seed=seed + 500_000)
        starts = [c.start_s for c in untimed.candidates]
        entries = [c.entry_s for c in timed.candidates]
        true_untimed = true_launches(args, truth, sea, config, rao, seed, untimed_settings, starts)
        true_timed = true_launches(args, truth, sea, timed_config, rao, seed, timed_settings,
                                   [c.start_s for c in timed.candidates], entries)
        # a wave that reaches the keel before the winch pays out again: contact during the hold
        resumes = [entry_plan(timed_config, sea, args.at, e, rao, height).resume_s for e in entries]
        wet_holds = [p.winch_start_time_s + p.time_to_water_s < r - 1e-6
                     for p, r, e in zip(true_timed, resumes, entries) if e > entries[0] + 1e-6]
        ex_u = np.array([run_exceeds(p, policy, config.design) for p in true_untimed], dtype=float)
        ex_t = np.array([run_exceeds(p, policy, config.design) for p in true_timed], dtype=float)
        best_u, best_t = starts.index(untimed.best_start_s), entries.index(timed.best_entry_s)
        count('untimed_advised', [true_untimed[best_u]])
        count('timed_advised', [true_timed[best_t]])
        count('untimed_all', true_untimed)
        count('timed_all', true_timed)
        for i, c in enumerate(timed.candidates):
            if c.p_exceed is not None:
                calibration.append((c.p_exceed, ex_t[i]))
        rows.append({'seed': seed, 'timed_advised': ex_t[best_t], 'timed_earliest': ex_t[0],
                     'timed_random': float(np.mean(ex_t)), 'timed_oracle': float(np.min(ex_t)),
                     'untimed_advised': ex_u[best_u], 'untimed_now': ex_u[0],
                     'untimed_random': float(np.mean(ex_u)), 'untimed_oracle': float(np.min(ex_u)),
                     'entry_in_s': timed.best_entry_s - args.at, 'hold_s': timed.best_entry_s - entries[0],
                     'start_in_s': untimed.best_start_s - args.at,
                     'p_exceed_timed': timed.p_exceed_best, 'p_exceed_untimed': untimed.p_exceed_best,
                     'timed_by_hold': ex_t.tolist(), 'wet_holds': int(sum(wet_holds)), 'holds': len(wet_holds),
                     'criteria_timed_advised': nogo_criteria(true_timed[best_t], policy),
                     'criteria_untimed_advised': nogo_criteria(true_untimed[best_u], policy)})
        r = rows[-1]
        print(f'  timed seed {seed}: entry +{r["entry_in_s"]:.0f} s (hold {r["hold_s"]:.0f} s) '
              f'p={timed.p_exceed_best:.2f} -> {int(r["timed_advised"])}; untimed +{r["start_in_s"]:.0f} s '
              f'p={untimed.p_exceed_best:.2f} -> {int(r["untimed_advised"])}; random timed '
              f'{r["timed_random"]:.2f} untimed {r["untimed_random"]:.2f}; oracle timed '
              f'{int(r["timed_oracle"])} untimed {int(r["untimed_oracle"])} '
              f'({untimed.wall_time_s + timed.wall_time_s:.1f} s)', flush=True)
    n = len(rows)
    summary = {k: float(np.mean([r[k] for r in rows])) for k in TIMED_KEYS}
    summary.update(n_seeds=n, wall_time_s=time.perf_counter() - started, hold_height_m=height,
                   hold_sigma_factor=timed_config.sequence.hold_sigma_factor,
                   earliest_entry_in_s=first_entry - args.at,
                   mean_advised_hold_s=float(np.mean([r['hold_s'] for r in rows])),
                   wet_hold_share=sum(r['wet_holds'] for r in rows) / max(sum(r['holds'] for r in rows), 1))
    # exceedance against the hold time (the timed candidates, pooled over the seeds)
    by_hold = np.mean([r['timed_by_hold'] for r in rows], axis=0)
    rates = {key: {name: k / (n if key.endswith('advised') else n * len(by_hold))
                   for name, k in sorted(found.items(), key=lambda kv: -kv[1])}
             for key, found in criteria.items()}
    return {'summary': summary, 'criteria': rates, 'by_hold_s': {
        f'{5.0 * k:g}': float(v) for k, v in enumerate(by_hold)},
        'calibration': calibration_table(calibration), 'rows': rows}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sea-state', default='3')
    parser.add_argument('--design', default='conventional', choices=('conventional', 'concept'))
    parser.add_argument('--seeds', type=int, default=100, help='seeds for the launch outcomes (part B)')
    parser.add_argument('--error-seeds', type=int, default=10, help='seeds for the prediction error (part A)')
    parser.add_argument('--first-seed', type=int, default=1)
    parser.add_argument('--at', type=float, default=600.0)
    parser.add_argument('--horizon', type=float, default=90.0)
    parser.add_argument('--runs', type=int, default=25)
    parser.add_argument('--source', choices=('radar', 'motion', 'both'), default='radar',
                        help='forecast(s) judged in part B (part A always shows both)')
    parser.add_argument('--json', metavar='FILE', help='write every figure here')
    parser.add_argument('--timed-entry', action='store_true',
                        help='part C: timed water entry against untimed launches (radar), instead of part B')
    parser.add_argument('--operation', choices=('launch', 'recovery'), default='launch',
                        help='recovery: part D, the lift window (radar), instead of part B')
    parser.add_argument('--hold-sigma', type=float, default=None,
                        help='part C: sequence.hold_sigma_factor (default: config/launch_sequence.yaml)')
    add_direction_arguments(parser)
    parser.add_argument('--fit', choices=('directional', 'long-crested'),
                        help='part B with directions: the fit of the polar scans (as window --fit; '
                             'default config/wave_prediction.yaml)')
    args = parser.parse_args()
    if args.operation == 'recovery' and (args.timed_entry or args.source != 'radar'):
        parser.error('--operation recovery: the lift window needs the radar and no timed entry')
    direction = direction_overrides(args, {})
    args.directional = bool(direction) or args.fit is not None
    if args.directional and (args.error_seeds > 0 or args.timed_entry or args.operation != 'launch'):
        parser.error('the direction options and --fit are for part B only: give --error-seeds 0 (part A in a '
                     'short-crested sea: scripts/radar_2d_report.py), no --timed-entry, --operation launch')
    sea = sea_state_by_number(args.sea_state)
    config = load_launch_config(args.design, None, direction or None)
    rao = load_rao_table(config.fpso.rao_path())
    policy = load_limit_policy()
    args.forecast_info = {}
    out = {'args': {k: v for k, v in vars(args).items() if k != 'forecast_info'},
           'waves': {key: getattr(config.waves, key) for key in (
               'direction_deg', 'spreading_n', 'swell_hs_m', 'swell_tp_s', 'swell_direction_deg',
               'swell_spreading_n', 'wind_direction_deg', 'near_field')}}
    started = time.perf_counter()
    if args.error_seeds > 0:
        table = prediction_errors(args, sea, config, rao)
        out['prediction_error'] = table
        print(f'prediction error against lead, {sea.name}, {args.error_seeds} seeds (corr / nRMSE):')
        for source, quantities in table.items():
            for quantity, spans in quantities.items():
                cells = '  '.join(f'{span}s {v["correlation"]:.2f}/{v["nrmse"]:.2f}' for span, v in spans.items())
                print(f'  {source:<6} {quantity:<5} {cells}')
    sources = ('radar', 'motion') if args.source == 'both' else (args.source,)
    if args.timed_entry and args.seeds > 0:
        sources = ()
        result = timed_entry_outcomes(args, sea, config, rao, policy)
        out['timed_entry'] = result
        s = result['summary']
        print(f'timed entry, {sea.name}, {args.design}, {s["n_seeds"]} seeds, hold {s["hold_height_m"]:.2f} m '
              f'({s["hold_sigma_factor"]:g} sigma): exceedance of the true launch: '
              + ', '.join(f'{k} {s[k]:.2f}' for k in TIMED_KEYS) + f' ({s["wall_time_s"]:.0f} s)')
        for key, rates in result['criteria'].items():
            print(f'  NO-GO criteria, {key}: ' + ', '.join(f'{name} {v:.2f}' for name, v in rates.items()))
        print(f'  timed candidates with a hold: the keel touched the water during the hold in '
              f'{100 * s["wet_hold_share"]:.0f} %')
        print('  timed exceedance against hold: ' + ', '.join(
            f'{h} s {v:.2f}' for h, v in result['by_hold_s'].items()))
    if args.operation == 'recovery':
        sources = ()
        if args.seeds > 0:
            result = recovery_outcomes(args, sea, config, rao, policy)
            out['recovery'] = result
            print_recovery(result, sea, args.design)
    for source in sources:
        if args.seeds <= 0:
            break
        result = window_outcomes(args, sea, config, rao, policy, source)
        if args.directional:   # what each search rested on: scan, fit, sector (the window's JSON 'forecast')
            result['forecast'] = {str(k): v for k, v in args.forecast_info.items()}
            args.forecast_info.clear()
        out[f'outcomes_{source}'] = result
        s = result['summary']
        print(f'{source}: exceedance rate of the true launch over {s["n_seeds"]} seeds, {sea.name}, '
              f'{args.design}: advised {s["advised"]:.2f}, now {s["now"]:.2f}, random {s["random"]:.2f}, '
              f'oracle {s["oracle"]:.2f} ({s["wall_time_s"]:.0f} s)')
        for other in ('now', 'random', 'oracle'):
            mean, se = paired_difference([{'exceed': r} for r in result['rows']], 'exceed', 'advised', other)
            s[f'advised_minus_{other}'] = [mean, se]
            print(f'  advised minus {other}: {mean:+.2f} (standard error {se:.2f})')
        for row in result['calibration']:
            print(f'  calibration {row["bin"]}: predicted {row["predicted"]:.2f}, realised '
                  f'{row["realised"]:.2f} (n = {row["n"]})')
    print(f'total wall time {time.perf_counter() - started:.0f} s')
    if args.json:
        with open(args.json, 'w', encoding='utf-8') as stream:
            json.dump(out, stream, indent=1, default=float)
    return 0


if __name__ == '__main__':
    sys.exit(main())
