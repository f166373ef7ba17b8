"""scripts/window_validation.py in a short-crested sea (MODEL.md §12.6): the window command's
direction options and --fit reach each scenario's search (the JSON names the sea and the fit
the searches rested on). No DDS. One seed, a 5 s horizon and two ensemble runs: the options'
path, not the validation's figures (docs/launch_windows.md §9 has those).
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / 'scripts' / 'window_validation.py'


def _run(*options: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *options], capture_output=True, text=True, timeout=600)


def test_spreading_and_fit_reach_the_search(tmp_path):
    out = tmp_path / 'v.json'
    done = _run('--error-seeds', '0', '--seeds', '1', '--first-seed', '2', '--runs', '2', '--horizon', '5',
                '--spreading', '4', '--wave-dir', '90', '--fit', 'long-crested', '--json', str(out))
    assert done.returncode == 0, done.stderr
    result = json.loads(out.read_text())
    assert result['waves']['spreading_n'] == 4.0 and result['waves']['direction_deg'] == 90.0
    forecast = result['outcomes_radar']['forecast']['2']
    assert forecast['scan'] == 'polar' and forecast['fit'] == 'long-crested'
    assert forecast['sector_deg'] == [30.0, 150.0]
    summary = result['outcomes_radar']['summary']
    assert summary['n_seeds'] == 1 and 0.0 <= summary['random'] <= 1.0


def test_directions_are_refused_outside_part_b():
    done = _run('--error-seeds', '2', '--seeds', '1', '--spreading', '4')
    assert done.returncode == 2 and 'part B only' in done.stderr
