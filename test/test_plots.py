"""Report plots: one style per criterion everywhere, the bound the decision
uses, Hs on the x-axis, launch events and the series' rate, all from data (no study re-run)."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip('matplotlib')

from rescue_craft_sim.studies import plots  # noqa: E402
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
PNG_MAGIC = b'\x89PNG\r\n\x1a\n'


def test_every_shipped_criterion_has_its_own_style_and_label():
    names = [c.name for c in load_limit_policy().criteria] + [c.name for c in load_limit_policy('v3').criteria]
    styles = {name: tuple(plots.criterion_style(name).values()) for name in names}
    assert len(set(styles.values())) == len(styles)                     # no two criteria look alike
    assert len({s[0] for s in styles.values()}) == len(styles)          # not even by colour alone
    assert plots.criterion_style('accel_y_launch') == plots.criterion_style('accel_y_launch', ['x', 'y'])
    assert all(plots.criterion_label(n) != n for n in names)            # a reader's label for each
    # a user's criterion gets a slot of its own, the same whatever else is plotted beside it
    assert plots.criterion_style('my_crit', ['my_crit']) not in [plots.criterion_style(n) for n in names]


def test_exceedance_plot_from_a_stored_csv(tmp_path):
    rows = list(csv.DictReader((REPO / 'docs/studies/workability_v4/workability.csv').open()))
    criteria = [k[:-len('.p_exceed')] for k in rows[0] if k.endswith('.p_exceed') and 'caution' not in k]
    path = plots.plot_exceedance(rows, criteria, tmp_path / 'e.png', 'test', x_key='sea_state')
    assert path.read_bytes().startswith(PNG_MAGIC)


def test_sample_launch_events_are_found_in_the_series():
    t = np.arange(0.0, 10.0, 0.005)
    phase = np.where(t < 6.0, 1, np.where(t < 8.0, 2, 3))
    force = np.where(((t > 2.0) & (t < 2.1)) | ((t > 4.0) & (t < 4.05)), 1e4, 0.0)
    events = plots._events({'time_s': t, 'phase': phase, 'collision_force_n': force})
    assert events['water'] == pytest.approx(6.0) and events['release'] == pytest.approx(8.0)
    assert events['contacts'] == pytest.approx([2.005, 4.005], abs=0.006)
