"""The command line consistent with itself: help texts quote the config's defaults, ``--set``
on every command that loads the model, the wind of an Hs-Tp sea said, a study too small for
a GO said up front and in its table, the decision line and units of ``predict``.

In-process through ``cli.main``; the ensembles are stand-ins (no kernel runs), so these stay fast.
"""
from __future__ import annotations

import csv
import json
import shutil

import pytest
import yaml

from rescue_craft_sim import cli
from rescue_craft_sim.craft.simulation import LaunchPeaks
from rescue_craft_sim.decision import prediction as prediction_module
from rescue_craft_sim.settings.config_io import config_dir
from test_cli import assert_one_line_error, run_cli

CALM_PEAKS = dict(
    failure_reason='', time_to_water_s=30.0, release_time_s=33.0, release_keel_height_m=-0.2,
    release_timed_out=False, launch_accel_y_max_g=0.01, launch_accel_z_up_max_g=0.01,
    launch_accel_z_down_max_g=0.0, splash_accel_y_max_g=0.01, splash_accel_z_up_max_g=0.25,
    splash_accel_z_down_max_g=0.0, wire_tension_max_n=37e3, wire_tension_mbl_ratio=0.12,
    collision_count=0, collision_force_max_n=0.0, collision_indentation_max_m=0.0,
    released_accel_y_max_g=0.04, released_collision_count=0, released_collision_force_max_n=0.0,
    released_indentation_max_m=0.0, hull_clearance_min_m=1.0, slack_events=0, snap_events=0,
    constant_tension_saturated_s=0.0, boom_reached_time_s=float('nan'), craft_winch_start_s=0.0,
    luff_tension_max_n=150e3, luff_tension_mbl_ratio=0.129, painter_tension_max_n=0.0,
    winch_start_time_s=0.0, simulated_s=38.0)


@pytest.fixture
def calm_ensemble(monkeypatch):
    """``predict`` runs a stand-in ensemble of calm launches; the configs it got are kept."""
    configs = []
    real = prediction_module.predict_launch

    def fake_simulate(config, sea, seeds, **kwargs):
        return [LaunchPeaks(design=config.design, seed=s, status='released', **CALM_PEAKS) for s in seeds]

    def predict(config, sea, seeds, policy, **kwargs):
        configs.append(config)
        return real(config, sea, seeds, policy, **dict(kwargs, simulate=fake_simulate))
    monkeypatch.setattr(prediction_module, 'predict_launch', predict)
    return configs


# --------------------------------------------------------------------------- help defaults

@pytest.fixture
def edited_config(tmp_path, monkeypatch):
    """A copy of the shipped config/ with other defaults, as the one the commands read."""
    folder = tmp_path / 'config'
    shutil.copytree(config_dir(), folder)
    for name, changes in (('advisor.yaml', {'n_runs': 123, 'seed': 7}),
                          ('launch_window.yaml', {'horizon_s': 77.0, 'ensemble_runs': 31})):
        data = yaml.safe_load((folder / name).read_text())
        data.update(changes)
        (folder / name).write_text(yaml.safe_dump(data))
    monkeypatch.setenv('RESCUE_CRAFT_SIM_CONFIG', str(folder))
    return folder


@pytest.mark.parametrize('command, expected', [
    ('predict', ['n_runs of config/advisor.yaml, 123', 'seed of config/advisor.yaml, 7']),
    ('graph', ['n_runs of config/advisor.yaml, 123']),
    ('window', ['horizon_s of config/launch_window.yaml, 77', 'ensemble_runs of config/launch_window.yaml, 31']),
])
def test_help_quotes_the_defaults_of_the_config(command, expected, edited_config, capsys):
    status, out, _ = run_cli([command, '--help'], capsys)
    text = ' '.join(out.split())
    assert status == 0
    for words in expected:
        assert words in text, words


def test_help_runs_default_is_what_predict_runs(calm_ensemble, capsys):
    shipped = yaml.safe_load((config_dir() / 'advisor.yaml').read_text())['n_runs']
    _, out, _ = run_cli(['predict', '--help'], capsys)
    assert f'config/advisor.yaml, {shipped})' in ' '.join(out.split())
    status, out, err = run_cli(['predict', '--sea-state', '3', '--json'], capsys)
    assert status == 0, err
    assert json.loads(out)['n_runs'] == shipped


# --------------------------------------------------------------------------- --set

def test_predict_set_reaches_the_model(calm_ensemble, capsys):
    rao = config_dir() / 'rao' / 'generic_fpso_beam_seas_roll5pct.rao'
    status, out, err = run_cli(['predict', '--sea-state', '3', '--runs', '30', '--json',
                                '--set', f'fpso.rao_file={rao}', '--set', 'winch.payout_speed_m_s=0.5'], capsys)
    assert status == 0, err
    assert calm_ensemble[-1].fpso.rao_file == str(rao)
    assert calm_ensemble[-1].winch.payout_speed_m_s == 0.5


def test_predict_set_reaches_the_limit_policy(calm_ensemble, capsys):
    """--set limits.KEY=VALUE: a key of the policy file, through the policy's schema."""
    status, out, err = run_cli(['predict', '--sea-state', '3', '--runs', '30', '--json',
                                '--set', 'limits.nogo_probability=0.2', '--set', 'limits.wire_safety_factor=10'],
                               capsys)
    assert status == 0, err
    values = json.loads(out)['values']
    assert values['nogo_probability'] == '0.2' and values['caution_probability'] == '0.1'
    assert float(values['wire_tension.threshold']) == pytest.approx(29800.0)   # MBL / 10


@pytest.mark.parametrize('command, extra', [('predict', []), ('simulate', []), ('window', []),
                                            ('workability', ['--no-plots', '--runs', '3'])])
def test_a_bad_limits_set_is_one_line_with_exit_2(command, extra, tmp_path, capsys):
    argv = [command, *extra, '--set', 'limits.confidence=1.5']
    argv += ['--out', str(tmp_path / 's')] if command == 'workability' else ['--sea-state', '3']
    status, out, err = run_cli(argv, capsys)
    assert_one_line_error(status, out, err, command, 'overrides: confidence must be > 0 and < 1, got 1.5')
    assert not (tmp_path / 's').exists()


@pytest.mark.parametrize('command, extra', [('predict', []), ('window', []),
                                            ('workability', ['--no-plots', '--runs', '3'])])
def test_a_bad_set_is_one_line_with_exit_2(command, extra, tmp_path, capsys):
    argv = [command, *extra, '--set', 'winch.bogus_key=1']
    argv += ['--out', str(tmp_path / 's')] if command == 'workability' else ['--sea-state', '3']
    status, out, err = run_cli(argv, capsys)
    assert_one_line_error(status, out, err, command, 'bogus_key')
    assert not (tmp_path / 's').exists()


def test_workability_set_reaches_every_cell_and_its_cache_key(tmp_path, monkeypatch, capsys):
    from rescue_craft_sim.studies import workability
    seen = []

    def fake_run_cells(cells, seeds, out_dir, **kwargs):
        seen.extend(cells)
        return {cell: [] for cell in cells}
    monkeypatch.setattr(workability, 'run_cells', fake_run_cells)
    base = ['workability', '--sea-states', '3', '--designs', 'concept', '--runs', '30', '--no-plots', '--json']
    assert run_cli([*base, '--out', str(tmp_path / 'a')], capsys)[0] == 0
    status, _, err = run_cli([*base, '--out', str(tmp_path / 'b'), '--set', 'winch.payout_speed_m_s=0.5'], capsys)
    assert status == 0, err
    plain, changed = seen
    assert changed.variant.overrides == {'winch': {'payout_speed_m_s': 0.5}}
    assert changed.config_digest != plain.config_digest   # a cached cell of the other config is not reused


def test_workability_set_of_a_key_the_study_varies_is_refused(tmp_path, capsys):
    status, out, err = run_cli(['workability', '--study', 'payout_speed', '--set', 'winch.payout_speed_m_s=0.6',
                                '--no-plots', '--out', str(tmp_path / 's')], capsys)
    assert_one_line_error(status, out, err, 'workability', '--set winch.payout_speed_m_s')
    assert not (tmp_path / 's').exists()


# --------------------------------------------------------------------------- the wind of an Hs-Tp sea

def test_hs_tp_without_wind_says_the_wind_is_zero(calm_ensemble, capsys):
    table_wind = yaml.safe_load((config_dir() / 'sea_states.yaml').read_text())['sea_states']['4']['wind_mean_kn']
    status, out, err = run_cli(['predict', '--hs', '1.88', '--tp', '8.8', '--runs', '30', '--json'], capsys)
    assert status == 0, err
    assert json.loads(out)['sea_state']['wind_mean_kn'] == 0.0   # stdout stays one JSON object
    notes = [line for line in err.splitlines() if 'note:' in line]
    assert len(notes) == 1 and 'no wind (0 kn)' in notes[0] and f'{table_wind:g} kn' in notes[0]
    assert '--wind-kn' in notes[0]
    for argv in (['--hs', '1.88', '--tp', '8.8', '--wind-kn', '19'], ['--sea-state', '4']):
        status, _, err = run_cli(['predict', *argv, '--runs', '30', '--json'], capsys)
        assert status == 0 and 'note:' not in err, err


def test_motion_with_hs_tp_has_no_wind_note(capsys):
    status, _, err = run_cli(['motion', '--hs', '0', '--tp', '8', '--duration', '10', '--json'], capsys)
    assert status == 0 and 'note:' not in err, err


# --------------------------------------------------------------------------- a study too small for a GO

def test_a_study_too_small_for_a_go_says_so_first_and_in_its_table(tmp_path, monkeypatch, capsys):
    from rescue_craft_sim.studies import workability

    def fake_run_cells(cells, seeds, out_dir, **kwargs):
        return {cell: [dict(LaunchPeaks(design=cell.design, seed=s, status='released', **CALM_PEAKS).to_dict())
                       for s in seeds] for cell in cells}
    monkeypatch.setattr(workability, 'run_cells', fake_run_cells)
    status, out, err = run_cli(['workability', '--sea-states', '2,3', '--designs', 'conventional', '--runs', '3',
                                '--no-plots', '--out', str(tmp_path / 's')], capsys)
    assert status == 0, err
    warnings = [line for line in err.splitlines() if 'warning:' in line]
    assert len(warnings) == 1 and 'ensemble too small: 3 runs per cell, a GO needs at least 25' in warnings[0]
    assert '--runs 25' in warnings[0]
    rows = [line for line in out.splitlines() if line.startswith('| 2 ') or line.startswith('| 3 ')]
    assert len(rows) == 2
    for line in rows:
        assert 'NO-GO | ensemble too small (3 runs < 25) |' in line
    assert 'ensemble too small: 3 runs per cell, a GO needs at least 25' in out   # above the table
    rows = list(csv.DictReader(open(tmp_path / 's' / 'workability.csv')))
    assert [r['ensemble_too_small'] for r in rows] == ['True', 'True']


def test_a_study_large_enough_has_no_warning(tmp_path, monkeypatch, capsys):
    from rescue_craft_sim.studies import workability
    monkeypatch.setattr(workability, 'run_cells', lambda cells, seeds, out_dir, **kw: {c: [] for c in cells})
    status, _, err = run_cli(['workability', '--sea-states', '3', '--runs', '25', '--no-plots',
                              '--out', str(tmp_path / 's')], capsys)
    assert status == 0 and 'warning:' not in err, err


# --------------------------------------------------------------------------- predict's text

def test_a_go_with_no_exceedance_names_no_highest_risk(calm_ensemble, capsys):
    status, out, err = run_cli(['predict', '--design', 'concept', '--sea-state', '2', '--runs', '40'], capsys)
    assert status == 0, err
    headline = out.splitlines()[1]
    assert headline.startswith('  GO: none of the 40 runs reached a CAUTION or NO-GO level'), headline
    assert 'highest risk' not in out


def test_luff_tension_reads_as_a_fraction_of_the_mbl(calm_ensemble, capsys):
    status, out, err = run_cli(['predict', '--design', 'concept', '--sea-state', '2', '--runs', '30'], capsys)
    assert status == 0, err
    line = next(line for line in out.splitlines() if line.strip().startswith('luff_tension'))
    words = line.split()
    assert words[words.index('x') + 1] == 'MBL'
    assert '0.167 x MBL' in line and '0.129 x MBL' in line   # the NO-GO level (MBL / 6) and P50
    wire = next(line for line in out.splitlines() if line.strip().startswith('wire_tension'))
    assert 'kN' in wire


# --------------------------------------------------------------------------- compile notice

@pytest.mark.parametrize('argv', [['predict', '--help'], ['workability', '--help'], ['window', '--help'],
                                  ['simulate', '--help'], ['predict', '--sea-state', '3', '--runs', '0']])
def test_no_compile_notice_when_nothing_is_compiled(argv, monkeypatch, capsys):
    from rescue_craft_sim.craft import kernel_cache
    monkeypatch.setattr(kernel_cache, 'kernel_cache_empty', lambda: True)
    _, _, err = run_cli(argv, capsys)
    assert cli.COMPILING_NOTICE not in err


def test_no_compile_notice_when_the_kernels_are_compiled(calm_ensemble, monkeypatch, capsys):
    from rescue_craft_sim.craft import kernel_cache
    monkeypatch.setattr(kernel_cache, 'kernel_cache_empty', lambda: False)
    status, _, err = run_cli(['predict', '--sea-state', '3', '--runs', '30', '--json'], capsys)
    assert status == 0 and cli.COMPILING_NOTICE not in err


def test_no_compile_notice_before_a_bad_set(monkeypatch, capsys):
    """A refused --set is one line: no notice of a compile that never comes."""
    from rescue_craft_sim.craft import kernel_cache
    monkeypatch.setattr(kernel_cache, 'kernel_cache_empty', lambda: True)
    for command in ('predict', 'simulate', 'window'):
        status, out, err = run_cli([command, '--sea-state', '3', '--set', 'winch.bogus_key=1'], capsys)
        assert_one_line_error(status, out, err, command, 'bogus_key')


