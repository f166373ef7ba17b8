#!/usr/bin/env python3
"""Timed water entry study report: tables and plots of ``scripts/window_validation.py
--timed-entry`` results (part C), in the style of scripts/window_report.py.

    .venv/bin/python scripts/timed_entry_report.py docs/studies/timed_entry_ss3_conventional.json \
        docs/studies/timed_entry_ss6_concept.json --out docs/studies/windows

For each JSON (one design and sea state): the exceedance rate of the TRUE launch (any NO-GO
level reached) with the timed entry at the advised entry, at the earliest entry (no hold), at
a random entry and the timed oracle, against the untimed launch at the advised start, now, a
random start and the untimed oracle; how often each criterion reached NO-GO; exceedance
against the hold time. Writes ``timed_entry.md`` and ``timed_entry_ss<N>_<design>.png`` (a
smaller run of the same design and sea state: ``..._<n>seas.png``).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import List

import numpy as np

CASES = [('timed_advised', 'timed, advised entry'), ('timed_earliest', 'timed, no hold'),
         ('timed_random', 'timed, random entry'), ('timed_oracle', 'timed, oracle'),
         ('untimed_advised', 'untimed, advised start'), ('untimed_now', 'untimed, now'),
         ('untimed_random', 'untimed, random start'), ('untimed_oracle', 'untimed, oracle')]
COLOURS = ['tab:green', 'tab:olive', 'tab:gray', 'tab:blue'] * 2


def title(data: dict) -> str:
    a, s = data['args'], data['timed_entry']['summary']
    return (f'{a["design"]}, sea state {a["sea_state"]}: {s["n_seeds"]} seas (radar), hold '
            f'{s["hold_height_m"]:.2f} m ({s["hold_sigma_factor"]:g} σ)')


def markdown(datasets: List[dict], commands: str, summary: str = '') -> str:
    lines = ['# Timed water entry: validation over many seas (MODEL.md §11)', '', commands, '',
             *([summary, ''] if summary else []),
             'True launch: the nominal run on the true sea with the scenario\'s own gusts. Untimed: the '
             'winch starts at a candidate time every 5 s over 90 s from 600 s (the window search of '
             'docs/launch_windows.md §4). Timed: the winch starts at 600 s, the craft holds at its hold '
             'height and enters the water at a candidate entry every 5 s from the earliest a hold allows '
             '(no hold). Advised: the best candidate of that search on the radar fit; random: the mean '
             'over the candidates; oracle: the best true candidate.', '']
    for data in datasets:
        result = data['timed_entry']
        s = result['summary']
        lines += [f'## {title(data)}', '', '| launch | NO-GO reached (true launch) |', '|---|---|']
        for key, label in CASES:
            lines.append(f'| {label} | {100 * s[key]:.0f} % |')
        lines += ['', f'Advised hold: {s["mean_advised_hold_s"]:.1f} s on average; earliest entry '
                  f'{s["earliest_entry_in_s"]:.1f} s after the winch start.'
                  + (f' A wave reached the keel during the hold in {100 * s["wet_hold_share"]:.0f} % of the '
                     f'timed candidates with a hold.' if 'wet_hold_share' in s else ''), '',
                  'Criteria reaching their NO-GO level (share of launches):', '',
                  '| criterion | timed, advised | untimed, advised | timed, all entries | untimed, all starts |',
                  '|---|---|---|---|---|']
        crit = result['criteria']
        names = sorted(set().union(*[set(v) for v in crit.values()]),
                       key=lambda n: -max(crit[k].get(n, 0.0) for k in crit))
        for name in names:
            cells = [f'{100 * crit[k].get(name, 0.0):.0f} %' for k in
                     ('timed_advised', 'untimed_advised', 'timed_all', 'untimed_all')]
            lines.append(f'| {name} | ' + ' | '.join(cells) + ' |')
        holds = result['by_hold_s']
        lines += ['', 'Timed exceedance against the hold (all seas):', '',
                  '| hold (s) | ' + ' | '.join(holds) + ' |', '|---|' + '---|' * len(holds),
                  '| NO-GO reached | ' + ' | '.join(f'{100 * v:.0f} %' for v in holds.values()) + ' |', '']
        cal = result.get('calibration', [])
        if cal:
            lines += ['Calibration of the timed search (ensemble candidates: predicted P(exceed) → realised):', '',
                      '| bin | n | predicted | realised |', '|---|---|---|---|']
            lines += [f'| {c["bin"]} | {c["n"]} | {c["predicted"]:.2f} | {c["realised"]:.2f} |' for c in cal]
            lines.append('')
    return '\n'.join(lines)


def plot(data: dict, out: Path, suffix: str = '') -> Path:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    result = data['timed_entry']
    s = result['summary']
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(16, 4.8))
    values = [100 * s[k] for k, _ in CASES]
    x = np.arange(len(CASES))
    ax1.bar(x, values, color=COLOURS, hatch=None)
    for i, v in enumerate(values):
        ax1.text(i, v + 1, f'{v:.0f} %', ha='center', fontsize=8)
    ax1.set_xticks(x, [key.replace('_', '\n') for key, _ in CASES], fontsize=8)
    ax1.axvline(3.5, color='k', lw=0.8, ls=':')
    ax1.set_ylabel('true launches reaching a NO-GO level (%)')
    ax1.set_ylim(0, 105)
    ax1.set_title(title(data), fontsize=9)
    holds = result['by_hold_s']
    ax2.plot([float(h) for h in holds], [100 * v for v in holds.values()], '-o', color='tab:red',
             label='timed entry after a hold of ...')
    ax2.axhline(100 * s['untimed_random'], color='tab:gray', ls='--', label='untimed, random start')
    ax2.axhline(100 * s['untimed_advised'], color='tab:green', ls='--', label='untimed, advised start')
    ax2.set_xlabel('hold before the water entry (s)')
    ax2.set_ylabel('true launches reaching a NO-GO level (%)')
    ax2.set_ylim(0, 105)
    ax2.set_title('the longer the hold, the worse')
    ax2.legend(fontsize=8, loc='lower right')
    crit = result['criteria']
    names = sorted(set(crit['timed_all']) | set(crit['untimed_all']),
                   key=lambda n: -max(crit['timed_all'].get(n, 0.0), crit['untimed_all'].get(n, 0.0)))[:6]
    y = np.arange(len(names))
    width = 0.2
    for j, (key, label, colour) in enumerate((('timed_advised', 'timed, advised', 'tab:green'),
                                              ('untimed_advised', 'untimed, advised', 'tab:cyan'),
                                              ('timed_all', 'timed, all entries', 'tab:red'),
                                              ('untimed_all', 'untimed, all starts', 'tab:gray'))):
        ax3.barh(y + (j - 1.5) * width, [100 * crit[key].get(n, 0.0) for n in names], width,
                 label=label, color=colour)
    ax3.set_yticks(y, names, fontsize=8)
    ax3.invert_yaxis()
    ax3.set_xlabel('launches reaching the criterion\'s NO-GO level (%)')
    ax3.set_title('which criteria decide')
    ax3.legend(fontsize=8, loc='best')
    fig.tight_layout()
    a = data['args']
    path = out / f'timed_entry_ss{a["sea_state"]}_{a["design"]}{suffix}.png'
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('results', nargs='+', type=Path, help='window_validation.py --timed-entry JSON files')
    parser.add_argument('--out', type=Path, required=True)
    parser.add_argument('--commands', default='', help='text put under the title (the commands that made it)')
    parser.add_argument('--summary', default='', help='text put under the commands (what the numbers say)')
    args = parser.parse_args()
    datasets = []
    for path in args.results:
        data = json.loads(path.read_text())
        if 'timed_entry' not in data:
            raise SystemExit(f'{path}: not a window_validation.py --timed-entry result (no "timed_entry")')
        datasets.append(data)
    args.out.mkdir(parents=True, exist_ok=True)
    text = markdown(datasets, args.commands, args.summary)
    (args.out / 'timed_entry.md').write_text(text + '\n', encoding='utf-8')
    print(text)
    largest: dict = {}   # per design and sea state: the run with the most seas has the plain name
    for data in datasets:
        key = (data['args']['design'], str(data['args']['sea_state']))
        largest[key] = max(largest.get(key, 0), data['timed_entry']['summary']['n_seeds'])
    for data in datasets:
        n = data['timed_entry']['summary']['n_seeds']
        key = (data['args']['design'], str(data['args']['sea_state']))
        print(f'wrote {plot(data, args.out, "" if n == largest[key] else f"_{n}seas")}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
