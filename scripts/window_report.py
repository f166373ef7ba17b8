#!/usr/bin/env python3
"""Launch-window study report: plots of scripts/window_validation.py results and the
workability gained, weighted by the sea-state probabilities (MODEL.md §11).

    .venv/bin/python scripts/window_report.py --validation docs/studies/window_validation_ss3_conventional.json \
        docs/studies/window_validation_ss6_concept.json --starts docs/studies/window_starts.json \
        --out docs/studies/windows

For each design and sea state 1-8: P(SS) from the workability study's CSV
(docs/studies/workability_v4/workability.csv, the MODEL.md §2 table), and the share of
launches that reach no NO-GO level ("GO share": the true launch is GO or CAUTION), started
at a random candidate time and at the advised time:

- validated sea states (a window_validation JSON): both measured, over its seeds;
- the others (``--starts``, random and oracle starts of the true sea only): random measured;
  advised unknown but bounded by the oracle; where the oracle equals random (every start
  fine, or every start NO-GO) timing cannot change anything and the gain is 0.

Weighted gain = Σ P(SS) (advised − random); the upper bound adds Σ P(SS) (oracle − random)
over the sea states not validated. Prints the tables; writes ``windows.md`` and PNGs.
"""
from __future__ import annotations

import argparse
import csv
import json
import re
import sys
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np

REPO = Path(__file__).resolve().parents[1]
WORKABILITY_CSV = REPO / 'docs' / 'studies' / 'workability_v4' / 'workability.csv'
SEA_STATES = [str(n) for n in range(1, 9)]
SAME = 0.005   # oracle within half a point of random: timing cannot change the outcome


def sea_probabilities(path: Path) -> Dict[str, float]:
    """P(SS) (fraction) of the workability study's baseline rows."""
    out = {}
    with open(path, encoding='utf-8') as stream:
        for row in csv.DictReader(stream):
            if row['variant'] == 'baseline' and row['design'] == 'conventional':
                out[row['sea_state']] = float(row['probability_pct']) / 100.0
    return out


LOG_LINE = re.compile(r'radar seed (\d+): advised \+(\d+) s p=([\d.]+) -> (\d), now p=([\d.]+) -> (\d), '
                      r'random ([\d.]+), oracle (\d)')


def rows_from_log(path: Path) -> List[dict]:
    """Per-seed rows of a window_validation.py run from its printed lines (a run stopped
    before it wrote its JSON): advised / now / random / oracle, p_exceed of best and now."""
    rows = []
    for line in path.read_text().splitlines():
        m = LOG_LINE.search(line)
        if m:
            rows.append({'seed': int(m[1]), 'best_start_in_s': float(m[2]), 'p_exceed_best': float(m[3]),
                         'advised': float(m[4]), 'p_exceed_now': float(m[5]), 'now': float(m[6]),
                         'random': float(m[7]), 'oracle': float(m[8])})
    return rows


ERROR_LINE = re.compile(r'^\s+(radar|motion)\s+(\w+)\s+(.*)$')
ERROR_CELL = re.compile(r'(\d+-\d+)s (-?[\d.]+)/([\d.]+)')


def errors_from_log(path: Path) -> dict:
    """The prediction-error table (part A) from a run's printed lines."""
    table: dict = {}
    for line in path.read_text().splitlines():
        m = ERROR_LINE.match(line)
        if m and 'seed' not in line:
            for span, corr, nrmse in ERROR_CELL.findall(m[3]):
                table.setdefault(m[1], {}).setdefault(m[2], {})[span] = {
                    'correlation': float(corr), 'nrmse': float(nrmse)}
    return table


def merged(data: dict, log_rows: List[dict]) -> dict:
    """``data`` (a window_validation JSON) with the seeds of ``log_rows`` it lacks added to
    its summary; calibration stays the JSON's own (the log does not list every candidate)."""
    outcomes = data['outcomes_radar']
    have = {r['seed'] for r in outcomes['rows']}
    rows = outcomes['rows'] + [r for r in log_rows if r['seed'] not in have]
    summary = {k: float(np.mean([r[k] for r in rows])) for k in ('advised', 'now', 'random', 'oracle')}
    for k in ('advised_go', 'now_go', 'random_go', 'oracle_go'):   # only where every row has it
        if all(k in r for r in rows):
            summary[k] = float(np.mean([r[k] for r in rows]))
    summary['n_seeds'] = len(rows)
    summary['calibration_seeds'] = len(outcomes['rows'])
    return {**data, 'outcomes_radar': {**outcomes, 'rows': rows, 'summary': summary}}


def load_validations(paths: List[Path], logs: List[Path]) -> Dict[Tuple[str, str], dict]:
    out = {}
    for path in paths:
        data = json.loads(path.read_text())
        key = (data['args']['design'], str(data['args']['sea_state']))
        out[key] = merged(out[key], data['outcomes_radar']['rows']) if key in out else data
    for log in logs:   # named like its JSON: ..._ss<N>_<design>[...].txt
        m = re.search(r'ss(\d+)_(conventional|concept)', log.name)
        if m is None or (m[2], m[1]) not in out:
            raise SystemExit(f'{log}: name it ..._ss<N>_<design>..., with a --validation JSON of the same')
        key = (m[2], m[1])
        out[key] = merged(out[key], rows_from_log(log))
        if not out[key].get('prediction_error'):
            out[key]['prediction_error'] = errors_from_log(log)
    return out


def gain_table(design: str, probabilities: Dict[str, float], validations: Dict[Tuple[str, str], dict],
               starts: Dict[str, dict]) -> Tuple[List[dict], dict]:
    rows = []
    for ss in SEA_STATES:
        p = probabilities.get(ss, 0.0)
        row = {'sea_state': ss, 'p_ss': p, 'source': '', 'random_go': None, 'advised_go': None,
               'oracle_go': None, 'gain': None, 'bound': None, 'seeds': 0}
        validated = validations.get((design, ss))
        quick = starts.get(f'{design}:{ss}')
        if validated is not None:
            s = validated['outcomes_radar']['summary']
            row.update(source=f'window_validation, radar, {s["n_seeds"]} seeds', seeds=s['n_seeds'],
                       random_go=1.0 - s['random'], advised_go=1.0 - s['advised'],
                       oracle_go=1.0 - s['oracle'])
            row['gain'] = row['bound'] = row['advised_go'] - row['random_go']
        elif quick is not None:
            row.update(source=f'random/oracle starts, {quick["n_seeds"]} seeds', seeds=quick['n_seeds'],
                       random_go=1.0 - quick['random'], oracle_go=1.0 - quick['oracle'])
            room = row['oracle_go'] - row['random_go']
            row['bound'] = room
            row['gain'] = 0.0 if room <= SAME else None
        elif p == 0.0:
            row.update(source='P(SS) = 0', gain=0.0, bound=0.0)
        rows.append(row)
    measured = sum(r['p_ss'] * r['gain'] for r in rows if r['gain'] is not None)
    upper = sum(r['p_ss'] * (r['bound'] if r['bound'] is not None else 1.0) for r in rows)
    random_total = sum(r['p_ss'] * (r['random_go'] if r['random_go'] is not None else 0.0) for r in rows)
    unknown = [r['sea_state'] for r in rows if r['gain'] is None]
    return rows, {'gain': measured, 'upper_bound': upper, 'random_go': random_total, 'unknown': unknown}


def pct(v) -> str:
    return '–' if v is None else f'{100.0 * v:.1f} %'


def markdown(tables: Dict[str, Tuple[List[dict], dict]], validations, commands: str) -> str:
    lines = ['# Launch windows: validation and workability gained (MODEL.md §11)', '', commands, '',
             '"GO share": the share of true launches that reach no NO-GO level (GO or CAUTION), the '
             'complement of the exceedance the validation counts. Random start: the mean over the 19 '
             'candidate starts (every 5 s over 90 s from 600 s) of each sea; advised: the window\'s best '
             'start; oracle: the best true start of each sea.', '']
    for (design, ss), data in sorted(validations.items()):
        s = data['outcomes_radar']['summary']
        cal_note = '' if s.get('calibration_seeds', s['n_seeds']) == s['n_seeds'] else \
            f' (calibration from {s["calibration_seeds"]} of them)'
        lines += [f'## {design}, sea state {ss} ({s["n_seeds"]} seeds, radar{cal_note})', '',
                  '| start | NO-GO reached (true launch) | strict GO |', '|---|---|---|']
        for key in ('advised', 'now', 'random', 'oracle'):
            go = s.get(f'{key}_go')
            lines.append(f'| {key} | {100 * s[key]:.0f} % | {"–" if go is None else f"{100 * go:.0f} %"} |')
        errors = data.get('prediction_error', {})
        if errors:
            spans = list(next(iter(next(iter(errors.values())).values())))
            lines += ['', 'Prediction error against lead (correlation / RMS error ÷ std of the truth):', '',
                      '| source, quantity | ' + ' | '.join(f'{span} s' for span in spans) + ' |',
                      '|---|' + '---|' * len(spans)]
            for source, quantities in errors.items():
                for quantity, cells in quantities.items():
                    lines.append(f'| {source}, {quantity} | ' + ' | '.join(
                        f'{cells[span]["correlation"]:.2f} / {cells[span]["nrmse"]:.2f}' if span in cells else '–'
                        for span in spans) + ' |')
        lines += ['', 'Calibration (ensemble candidates: predicted P(exceed) → realised):', '',
                  '| bin | n | predicted | realised |', '|---|---|---|---|']
        for c in data['outcomes_radar']['calibration']:
            lines.append(f'| {c["bin"]} | {c["n"]} | {c["predicted"]:.2f} | {c["realised"]:.2f} |')
        lines.append('')
    for design, (rows, total) in tables.items():
        lines += [f'## Workability gained, {design}', '',
                  '| sea state | P(SS) | GO share, random start | GO share, advised start | oracle | gain | from |',
                  '|---|---|---|---|---|---|---|']
        for r in rows:
            gain = ('–' if r['gain'] is None and r['bound'] is None else
                    f'≤ {100 * r["bound"]:.1f} points (not validated)' if r['gain'] is None else
                    f'{100 * r["gain"]:+.1f} points')
            lines.append(f'| {r["sea_state"]} | {pct(r["p_ss"])} | {pct(r["random_go"])} | '
                         f'{pct(r["advised_go"])} | {pct(r["oracle_go"])} | {gain} | {r["source"] or "–"} |')
        lines += ['', f'Weighted by P(SS): GO share at random starts {pct(total["random_go"])}; '
                  f'gained by advised starts **{100 * total["gain"]:+.1f} points** of the time '
                  f'(validated and no-room sea states), at most {100 * total["upper_bound"]:+.1f} points '
                  f'if every sea state not validated ({", ".join(total["unknown"]) or "none"}) reached its oracle.', '']
    return '\n'.join(lines)


def plots(validations, tables, out: Path) -> List[Path]:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    written = []
    for (design, ss), data in sorted(validations.items()):
        s = data['outcomes_radar']['summary']
        fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(15, 4.5))
        keys = ['advised', 'now', 'random', 'oracle']
        ax1.bar(keys, [100 * s[k] for k in keys], color=['tab:green', 'tab:orange', 'tab:gray', 'tab:blue'])
        for i, k in enumerate(keys):
            ax1.text(i, 100 * s[k] + 1, f'{100 * s[k]:.0f} %', ha='center')
        ax1.set_ylabel('true launches reaching a NO-GO level (%)')
        ax1.set_ylim(0, 100)
        ax1.set_title(f'{design}, sea state {ss}: {s["n_seeds"]} seas (radar)')
        cal = data['outcomes_radar']['calibration']
        ax2.plot([0, 1], [0, 1], 'k:', label='perfect calibration')
        ax2.scatter([c['predicted'] for c in cal], [c['realised'] for c in cal],
                    s=[20 + 3 * c['n'] ** 0.8 for c in cal], color='tab:green', zorder=3)
        for c in cal:
            ax2.annotate(f'n={c["n"]}', (c['predicted'], c['realised']), textcoords='offset points', xytext=(6, -10))
        ax2.set_xlabel('predicted P(exceed) of an ensemble candidate')
        ax2.set_ylabel('realised frequency')
        ax2.set_xlim(-0.02, 1.02)
        ax2.set_ylim(-0.02, 1.02)
        ax2.set_title('calibration')
        ax2.legend(loc='upper left')
        errors = data.get('prediction_error', {}).get('radar', {})
        for quantity, style in (('wave', 'tab:blue'), ('roll', 'tab:orange'), ('nock', 'tab:green')):
            spans = errors.get(quantity, {})
            if not spans:
                continue
            mids = [np.mean([float(x) for x in span.split('-')]) for span in spans]
            ax3.plot(mids, [v['correlation'] for v in spans.values()], '-o', color=style, label=f'{quantity}: corr')
            ax3.plot(mids, [v['nrmse'] for v in spans.values()], '--s', color=style, label=f'{quantity}: nRMSE')
        ax3.set_xlabel('lead (s)')
        ax3.set_ylim(0, 1.1)
        ax3.set_title('radar prediction error against lead')
        ax3.legend(fontsize=8, loc='center left')
        fig.tight_layout()
        path = out / f'window_validation_ss{ss}_{design}.png'
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    fig, axes = plt.subplots(1, len(tables), figsize=(6.5 * len(tables), 5.0), squeeze=False)
    for ax, (design, (rows, total)) in zip(axes[0], tables.items()):
        x = np.arange(len(rows))
        random = [100 * (r['random_go'] or 0) for r in rows]
        advised = [100 * (r['advised_go'] if r['advised_go'] is not None else np.nan) for r in rows]
        oracle = [100 * (r['oracle_go'] if r['oracle_go'] is not None else np.nan) for r in rows]
        ax.bar(x - 0.27, random, 0.27, label='random start', color='tab:gray')
        ax.bar(x, advised, 0.27, label='advised start (validated)', color='tab:green')
        ax.bar(x + 0.27, oracle, 0.27, label='oracle start', color='tab:blue', alpha=0.6)
        for i, r in enumerate(rows):
            ax.text(i, 103, f'{100 * r["p_ss"]:.0f}%', ha='center', fontsize=8)
        ax.set_xticks(x, [r['sea_state'] for r in rows])
        ax.set_xlabel('sea state (P(SS) above the bars)')
        ax.set_ylabel('launches reaching no NO-GO level (%)')
        ax.set_ylim(0, 110)
        ax.set_title(f'{design}: weighted gain {100 * total["gain"]:+.1f} points')
        ax.legend(fontsize=8, loc='upper center', bbox_to_anchor=(0.5, -0.14), ncol=3)
    fig.tight_layout()
    path = out / 'window_workability_gain.png'
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)
    return written


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--validation', nargs='+', type=Path, required=True, help='window_validation.py JSON files')
    parser.add_argument('--starts', type=Path, help='random/oracle starts per design:sea state (JSON)')
    parser.add_argument('--log', nargs='*', type=Path, default=[],
                        help='printed output of a window_validation.py run stopped before its JSON: its '
                             'seeds are added to the validation of the same design and sea state')
    parser.add_argument('--workability', type=Path, default=WORKABILITY_CSV)
    parser.add_argument('--out', type=Path, required=True)
    parser.add_argument('--commands', default='', help='text put under the title (the commands that made it)')
    args = parser.parse_args()
    validations = load_validations(args.validation, args.log)
    starts = json.loads(args.starts.read_text()) if args.starts else {}
    probabilities = sea_probabilities(args.workability)
    tables = {design: gain_table(design, probabilities, validations, starts) for design in ('conventional', 'concept')}
    args.out.mkdir(parents=True, exist_ok=True)
    text = markdown(tables, validations, args.commands)
    (args.out / 'windows.md').write_text(text + '\n', encoding='utf-8')
    print(text)
    for path in plots(validations, tables, args.out):
        print(f'wrote {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
