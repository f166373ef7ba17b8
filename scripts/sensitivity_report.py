#!/usr/bin/env python3
"""Tornado table and plot of the sensitivity study (README "Sensitivity").

Reads the CSV that ``rescue-craft-sim workability --study sensitivity`` wrote and shows, for
each design and sea state, how far each uncertain input (one variant each, see
``rescue_craft_sim.workability.SENSITIVITY_VARIANTS``) moves the probability of reaching the
NO-GO level of the criteria that limit the baseline (the two with the largest baseline
probability, and any criterion a variant moves by 10 points or more).

    rescue-craft-sim workability --study sensitivity --sea-states 3,5 --runs 200 --out OUT --no-plots
    scripts/sensitivity_report.py OUT/workability_*.csv --out docs/studies/sensitivity
"""
from __future__ import annotations

import argparse
import csv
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


def markdown(table, labels, criteria, command: str) -> str:
    lines = [f'Probability of reaching the NO-GO level, per variant (`{command}`); '
             'the baseline row is the shipped configuration; each other row changes one input.', '']
    for (design, sea_state), cell in sorted(table.items()):
        chosen = limiting(cell, criteria)
        lines.append(f'**{design}, sea state {sea_state}** (decision of the baseline: '
                     f'{cell["baseline"]["__decision__"]})')
        lines.append('')
        lines.append('| variant | ' + ' | '.join(chosen) + ' | decision |')
        lines.append('|---|' + '---|' * (len(chosen) + 1))
        for variant in ['baseline'] + sorted(v for v in cell if v != 'baseline'):
            values = cell[variant]
            cells = []
            for c in chosen:
                v, b = values[c], cell['baseline'][c]
                delta = '' if variant == 'baseline' else f' ({100 * (v - b):+.0f})'
                cells.append(f'{100 * v:.0f} %{delta}')
            lines.append(f'| {labels[variant]} | ' + ' | '.join(cells) + f' | {values["__decision__"]} |')
        lines.append('')
    return '\n'.join(lines)


def plot(table, labels, criteria, path: Path) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    cells = sorted(table.items())
    fig, axes = plt.subplots(1, len(cells), figsize=(4.2 * len(cells), 6.0), sharey=True)
    variants = sorted({v for _, cell in cells for v in cell if v != 'baseline'})
    for ax, ((design, sea_state), cell) in zip(axes, cells):
        base = cell['baseline']
        deltas, names = [], []
        for v in variants:   # the criterion this input moves most, and by how much
            moves = [(100 * (cell[v][c] - base[c]), c) for c in criteria
                     if v in cell and cell[v].get(c) == cell[v].get(c) and base.get(c) == base.get(c)]
            delta, name = max(moves, key=lambda m: abs(m[0])) if moves else (0.0, '')
            deltas.append(delta)
            names.append(name if abs(delta) >= 0.5 else '')
        colours = ['tab:red' if d > 0 else 'tab:blue' for d in deltas]
        ax.barh(range(len(variants)), deltas, color=colours)
        for y, (d, name) in enumerate(zip(deltas, names)):
            if name:
                ax.annotate(name, (d, y), xytext=(3 if d > 0 else -3, 0), textcoords='offset points',
                            ha='left' if d > 0 else 'right', va='center', fontsize=7)
        ax.axvline(0.0, color='black', linewidth=0.8)
        ax.set_xlim(-75, 75)
        ax.set_title(f'{design}, sea state {sea_state} (baseline {base["__decision__"]})', fontsize=10)
        ax.set_xlabel('largest change in P(reaching a NO-GO level), points')
        ax.grid(axis='x', alpha=0.3)
    axes[0].set_yticks(range(len(variants)))
    axes[0].set_yticklabels([labels[v] for v in variants], fontsize=9)
    fig.suptitle('Sensitivity: how far each uncertain input (one at a time) moves a NO-GO probability; bar label = the criterion moved most')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('csv', type=Path)
    parser.add_argument('--out', type=Path, default=Path('sensitivity'))
    parser.add_argument('--command', default='rescue-craft-sim workability --study sensitivity '
                        '--sea-states 3,5 --runs 200')
    args = parser.parse_args()
    table, labels, criteria = load(args.csv)
    args.out.mkdir(parents=True, exist_ok=True)
    text = markdown(table, labels, criteria, args.command)
    (args.out / 'sensitivity.md').write_text(text + '\n', encoding='utf-8')
    plot(table, labels, criteria, args.out / 'sensitivity_tornado.png')
    print(text)
    print(f'wrote {args.out / "sensitivity.md"} and {args.out / "sensitivity_tornado.png"}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
