#!/usr/bin/env python3
"""Re-draw the committed study plots from their stored tables, without re-running a study.

    .venv/bin/python scripts/replot_studies.py [--sample-launches]

- ``exceedance_<variant>.png`` of every study folder under docs/studies/ with a
  ``workability.csv`` (made by ``rescue-craft-sim workability``), from that CSV: the same
  rows the command plotted, in today's style (rescue_craft_sim/studies/plots.py);
- with ``--sample-launches``: ``docs/studies/workability_v4/sample_launch_baseline_ss5.png``,
  the two sea-state-5 seed-1 launches the study command draws (two launches, seconds);
- the sensitivity tornado is ``scripts/sensitivity_report.py``'s.

The archived first-wave study (``workability_v1_model_0.1.0``) is left as it was made: its
model version is not this one.
"""
from __future__ import annotations

import argparse
import csv
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.studies.plots import plot_exceedance, plot_sample_launches  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.studies.workability import sample_launch_series, study_variants  # noqa: E402

STUDIES = REPO / 'docs' / 'studies'
ARCHIVED = ('workability_v1_model_0.1.0',)


def criteria_of(rows) -> list:
    names = []
    for key in rows[0]:
        if key.endswith('.p_exceed') and not key.endswith('caution_p_exceed'):
            names.append(key[:-len('.p_exceed')])
    return names


def replot_exceedance(folder: Path) -> list:
    rows = list(csv.DictReader((folder / 'workability.csv').open(encoding='utf-8')))
    runs = re.search(r'--runs (\d+)', (folder / 'workability.md').read_text(encoding='utf-8'))
    written = []
    for variant in dict.fromkeys(r['variant'] for r in rows):
        mine = [r for r in rows if r['variant'] == variant]
        table = all(r['sea_state'] for r in mine)
        title = (f'P(reaching NO-GO level) vs Hs, {mine[0]["variant_label"]}, '
                 f'{runs.group(1) if runs else "?"} runs per cell')
        written.append(plot_exceedance(mine, criteria_of(mine), folder / f'exceedance_{variant}.png', title,
                                       x_key='sea_state' if table else 'hs_m'))
    return written


def replot_sample_launches() -> Path:
    variant = study_variants('baseline')[0]
    sea = sea_state_by_number('5')
    launches = {}
    for design in ('conventional', 'concept'):
        sample = sample_launch_series(variant, design, sea, 1)
        launches[f'{design}, {sea.name}, seed 1 ({sample["peaks"].status})'] = sample
    return plot_sample_launches(launches, load_limit_policy(), STUDIES / 'workability_v4' /
                                'sample_launch_baseline_ss5.png', f'Sample launches, {variant.label}')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--sample-launches', action='store_true', help='also re-run the two sample launches')
    args = parser.parse_args()
    written = []
    for csv_path in sorted(STUDIES.rglob('workability.csv')):
        folder = csv_path.parent
        if folder.name in ARCHIVED or not (folder / 'workability.md').exists():
            continue
        written += replot_exceedance(folder)
    if args.sample_launches:
        written.append(replot_sample_launches())
    for path in written:
        print(f'wrote {path.relative_to(REPO)}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
