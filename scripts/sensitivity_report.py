#!/usr/bin/env python3
"""Tornado table and plot of the sensitivity study (docs/studies/sensitivity/sensitivity.md; README "Findings").

Reads the CSV that ``rescue-craft-sim workability --study sensitivity`` wrote and shows, for
each design and sea state, how far each uncertain input (one variant each, see
``rescue_craft_sim.studies.workability.SENSITIVITY_VARIANTS``) moves the probability of reaching the
NO-GO level of the criteria that limit the baseline (the two with the largest baseline
probability, and any criterion a variant moves by 10 points or more).

    rescue-craft-sim workability --study sensitivity --sea-states 3,5 --runs 200 --out OUT --no-plots
    scripts/sensitivity_report.py OUT/workability_*.csv --out docs/studies/sensitivity

The directional study (``--study sensitivity_directional``) is reported the same way, with
``--baseline`` naming its baseline sea, ``--runs`` and ``--title``.
"""
from __future__ import annotations

import argparse
import csv
import sys
from collections import defaultdict
from pathlib import Path
from typing import Dict, List, Tuple


def _float(text: str) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        return float('nan')


def load(path: Path) -> Tuple[Dict[Tuple[str, str], Dict[str, Dict[str, float]]], Dict[str, str], List[str]]:
    """{(design, sea_state): {variant: {criterion: p_exceed}}}, variant labels, criteria."""
    table: Dict[Tuple[str, str], Dict[str, Dict[str, float]]] = defaultdict(dict)
    labels: Dict[str, str] = {}
    criteria: List[str] = []
    with path.open(encoding='utf-8') as handle:
        for row in csv.DictReader(handle):
            labels[row['variant']] = row['variant_label']
            values = {}
            for key, text in row.items():
                if key.endswith('.p_exceed') and not key.endswith('caution_p_exceed'):
                    name = key[:-len('.p_exceed')]
                    values[name] = _float(text)
                    if name not in criteria:
                        criteria.append(name)
            values['__decision__'] = row['decision']   # type: ignore[assignment]
            values['__limiting__'] = row.get('limiting_criterion') or ''   # type: ignore[assignment]
            table[(row['design'], row['sea_state'])][row['variant']] = values
    return table, labels, criteria


def limiting(cell: Dict[str, Dict[str, float]], criteria: List[str]) -> List[str]:
    base = cell['baseline']
    ranked = sorted((c for c in criteria if base.get(c, float('nan')) == base.get(c, float('nan'))),
                    key=lambda c: -base[c])
    chosen = [c for c in ranked[:2] if base[c] > 0]
    for variant, values in cell.items():
        for c in criteria:
            v, b = values.get(c, float('nan')), base.get(c, float('nan'))
            if v == v and b == b and abs(v - b) >= 0.10 and c not in chosen:
                chosen.append(c)
    return chosen or ranked[:1]


SHIPPED_BASELINE = 'the shipped configuration'


def markdown(table, labels, criteria, command: str, baseline: str = SHIPPED_BASELINE,
             show_limiting: bool = False) -> str:
    lines = [f'Probability of reaching the NO-GO level, per variant (`{command}`); '
             f'the baseline row is {baseline}; each other row changes one input.', '']
    for (design, sea_state), cell in sorted(table.items()):
        chosen = limiting(cell, criteria)
        lines.append(f'**{design}, sea state {sea_state}** (decision of the baseline: '
                     f'{cell["baseline"]["__decision__"]})')
        lines.append('')
        extra = ' limiting |' if show_limiting else ''   # a CAUTION may rest on no NO-GO probability shown
        lines.append('| variant | ' + ' | '.join(chosen) + ' | decision |' + extra)
        lines.append('|---|' + '---|' * (len(chosen) + 1 + show_limiting))
        for variant in ['baseline'] + sorted(v for v in cell if v != 'baseline'):
            values = cell[variant]
            cells = []
            for c in chosen:
                v, b = values[c], cell['baseline'][c]
                delta = '' if variant == 'baseline' else f' ({100 * (v - b):+.0f})'
                cells.append(f'{100 * v:.0f} %{delta}')
            limiting_cell = f' {values["__limiting__"]} |' if show_limiting else ''
            lines.append(f'| {labels[variant]} | ' + ' | '.join(cells) + f' | {values["__decision__"]} |'
                         + limiting_cell)
        lines.append('')
    return '\n'.join(lines)


def plot(table, labels, criteria, path: Path, runs: int = 200, title: str = 'Sensitivity') -> None:
    """One panel per (design, sea state): per input, the change of the NO-GO probability of the
    criterion it moves most, the bar in that criterion's colour (rescue_craft_sim.studies.plots, the
    same colour as in every study plot) and one legend for all panels."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from rescue_craft_sim.studies.plots import LEGEND_PT, criterion_label, criterion_style
    cells = sorted(table.items())
    fig, axes = plt.subplots(1, len(cells), figsize=(4.4 * len(cells), 6.6), sharey=True)
    variants = sorted({v for _, cell in cells for v in cell if v != 'baseline'})
    moved = []
    largest = 0.0   # the x range: ±75 points, wider when a bar would not fit (a head sea's -96)
    for ax, ((design, sea_state), cell) in zip(axes, cells):
        base = cell['baseline']
        for y, v in enumerate(variants):   # the criterion this input moves most, and by how much
            moves = [(100 * (cell[v][c] - base[c]), c) for c in criteria
                     if v in cell and cell[v].get(c) == cell[v].get(c) and base.get(c) == base.get(c)]
            delta, name = max(moves, key=lambda m: abs(m[0])) if moves else (0.0, '')
            if abs(delta) < 0.5:
                continue   # no bar: the input moves nothing by half a point
            largest = max(largest, abs(delta))
            ax.barh(y, delta, color=criterion_style(name, criteria)['color'])
            text = f'{delta:+.1f}' if abs(delta) < 1 else f'{delta:+.0f}'
            ax.annotate(text, (delta, y), xytext=(3 if delta > 0 else -3, 0), textcoords='offset points',
                        ha='left' if delta > 0 else 'right', va='center', fontsize=LEGEND_PT)
            if name not in moved:
                moved.append(name)
        ax.axvline(0.0, color='black', linewidth=0.8)
        ax.set_title(f'{design}, sea state {sea_state}\n(baseline {base["__decision__"]})', fontsize=10)
        ax.set_xlabel('change in P(reaching the NO-GO level),\npercentage points', fontsize=9)
        ax.grid(axis='x', alpha=0.3)
    for ax in axes:
        ax.set_xlim(*((-75, 75) if largest <= 70 else (-110, 110)))
    axes[0].set_yticks(range(len(variants)))
    axes[0].set_yticklabels([labels[v] for v in variants], fontsize=9)
    handles = [Patch(color=criterion_style(name, criteria)['color'], label=criterion_label(name)) for name in moved]
    fig.legend(handles=handles, loc='lower center', ncol=4, fontsize=LEGEND_PT, frameon=False,
               title='criterion moved most (bar colour)', title_fontsize=LEGEND_PT)
    fig.suptitle(f'{title}: how far each uncertain input (one at a time) moves a NO-GO probability '
                 f'({runs} runs per cell)', fontsize=11)
    fig.tight_layout(rect=(0.0, 0.06 + 0.03 * ((len(handles) + 3) // 4), 1.0, 1.0))
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('csv', type=Path)
    parser.add_argument('--out', type=Path, default=Path('sensitivity'))
    parser.add_argument('--command', default='rescue-craft-sim workability --study sensitivity '
                        '--sea-states 3,5 --runs 200')
    parser.add_argument('--baseline', default=SHIPPED_BASELINE,
                        help='what the baseline row is, in the table\'s first sentence')
    parser.add_argument('--runs', type=int, default=200, help='runs per cell, for the plot\'s title')
    parser.add_argument('--title', default='Sensitivity', help='the plot title\'s first word(s)')
    parser.add_argument('--show-limiting', action='store_true',
                        help='add a column: the criterion that limits each decision (the study\'s CSV)')
    args = parser.parse_args()
    table, labels, criteria = load(args.csv)
    args.out.mkdir(parents=True, exist_ok=True)
    text = markdown(table, labels, criteria, args.command, args.baseline, args.show_limiting)
    (args.out / 'sensitivity.md').write_text(text + '\n', encoding='utf-8')
    plot(table, labels, criteria, args.out / 'sensitivity_tornado.png', args.runs, args.title)
    print(text)
    print(f'wrote {args.out / "sensitivity.md"} and {args.out / "sensitivity_tornado.png"}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
