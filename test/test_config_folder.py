"""A config folder of one's own: ``--config DIR`` reads every file from DIR, fpso.yaml's
relative ``rao_file`` included (it resolves against the folder of the fpso.yaml naming it),
and the RAO table is read once, when the configuration is loaded, never by the physics.
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.craft.simulation import simulate_ensemble
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.settings.config_io import config_dir

OWN_RAO = 'rao/own_fpso.rao'   # a name the shipped config/ does not have


@pytest.fixture
def own_config(tmp_path: Path) -> Path:
    """A copy of the shipped config/ whose fpso.yaml names its own table by a relative path:
    the shipped table with every amplitude halved."""
    folder = tmp_path / 'my_config'
    shutil.copytree(config_dir(), folder)
    shipped = (config_dir() / 'rao' / 'generic_fpso_beam_seas.rao').read_text().splitlines()
    lines, header = [], None
    for line in shipped:
        tokens = line.split()
        if not tokens or line.lstrip().startswith('#'):
            lines.append(line)
        elif header is None:
            header = tokens
            lines.append(line)
        else:
            lines.append(' '.join(str(float(v) * 0.5) if '_amp_' in name else v
                                  for name, v in zip(header, tokens)))
    (folder / OWN_RAO).write_text('\n'.join(lines) + '\n')
    fpso = (folder / 'fpso.yaml').read_text().splitlines()
    (folder / 'fpso.yaml').write_text('\n'.join(f'rao_file: {OWN_RAO}' if line.startswith('rao_file:') else line
                                                for line in fpso) + '\n')
    return folder


def test_a_relative_rao_file_resolves_against_the_config_folder(own_config):
    config = load_launch_config('conventional', own_config)
    assert Path(config.rao.source) == own_config / OWN_RAO
    shipped = load_launch_config('conventional')
    np.testing.assert_allclose(config.rao.amplitude, 0.5 * shipped.rao.amplitude, rtol=1e-6)


def test_an_override_of_the_rao_file_resolves_against_the_config_folder(own_config):
    shipped = load_launch_config('conventional', own_config)
    config = load_launch_config('conventional', own_config,
                                overrides={'fpso': {'rao_file': 'rao/generic_fpso_beam_seas.rao'}})
    assert Path(config.rao.source) == own_config / 'rao' / 'generic_fpso_beam_seas.rao'
    np.testing.assert_allclose(config.rao.amplitude, 2.0 * shipped.rao.amplitude, rtol=1e-6)


def test_the_physics_reads_no_rao_file(own_config):
    """Loaded once at the edge: the file may be gone by the time the ensemble runs."""
    config = load_launch_config('conventional', own_config)
    (own_config / OWN_RAO).unlink()
    peaks = simulate_ensemble(config, sea_state_by_number(3), [1, 2])
    assert [p.seed for p in peaks] == [1, 2]


def test_simulate_with_an_own_config_folder(own_config, capsys):
    assert cli.main(['simulate', '--sea-state', '3', '--config', str(own_config), '--json']) == 0
    own = json.loads(capsys.readouterr().out)
    assert cli.main(['simulate', '--sea-state', '3', '--json']) == 0
    shipped = json.loads(capsys.readouterr().out)
    assert own['status'] == shipped['status'] == 'released'
    assert own != shipped      # the halved table moves the FPSO, and so the craft, less


def test_predict_with_an_own_config_folder(own_config, capsys):
    assert cli.main(['predict', '--sea-state', '3', '--runs', '3', '--seed', '1',
                     '--config', str(own_config), '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out.get('error') is None, out['error']
    assert out['n_runs'] == out['n_valid'] == 3 and out['reason'].startswith(out['level'])
