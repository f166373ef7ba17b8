"""The ``rescue-craft-sim`` command line: which modules its light paths load, its environment,
and ``simulate`` / ``predict`` / ``workability`` through ``cli.main`` (good and bad input).

The import-structure tests run a fresh interpreter (this one has loaded everything already)
and look at ``sys.modules``: a structural check, not a timing (scripts/bench_startup.py times).
"""
from __future__ import annotations

import csv
import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.cli.commands import simulate as simulate_command
from rescue_craft_sim.cli.commands.motion import welch_psd

HEAVY = ('numba', 'scipy.signal', 'rclpy', 'matplotlib')
"""Never loaded by building the parser (numpy, scipy and rosbags neither)."""
CALM = ['--hs', '0', '--tp', '8', '--wind-kn', '0']   # the wind given: no note about it on stderr
# a wire of absurd stiffness: RK4 at the default step leaves the model's bounds within ~1 s
DIVERGING = ['--sea-state', '1', '--set', 'wire.shock_absorber=false', '--set', 'wire.arm_stiffness_n_m=1e13',
             '--set', 'wire.youngs_modulus_pa=1e16']


def loaded_after(code: str, env: dict | None = None) -> dict:
    """Run ``code`` in a fresh interpreter; return ``{'modules': [...], 'env': ...}`` it reports."""
    probe = (f'import sys, json, os\n{code}\n'
             'print(json.dumps({"modules": sorted(sys.modules), '
             '"openblas": os.environ.get("OPENBLAS_NUM_THREADS")}))')
    done = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True, timeout=120,
                          env=dict(os.environ) if env is None else env)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def run_cli(argv, capsys) -> tuple:
    """(exit status, stdout, stderr) of ``cli.main(argv)`` in this process."""
    try:
        status = cli.main(argv)
    except SystemExit as stop:  # --help, argparse's own errors
        status = stop.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def assert_one_line_error(status, out, err, command, named) -> None:
    lines = err.strip().splitlines()
    assert status == 2, err
    assert out == '', out                       # nothing half-printed: no level at all, never a GO
    assert len(lines) == 1, err
    assert lines[0].startswith(f'rescue-craft-sim {command}: error:'), err
    assert named in lines[0], err
    assert 'Traceback' not in err


# --------------------------------------------------------------------------- light paths

def test_building_the_parser_loads_no_numerics():
    report = loaded_after('from rescue_craft_sim import cli\n'
                          'parser = cli.build_parser()\n'
                          'parser.parse_args(["simulate", "--sea-state", "5", "--json"])')
    for name in HEAVY + ('numpy', 'scipy', 'rosbags', 'dask', 'distributed'):
        assert name not in report['modules'], name


@pytest.mark.parametrize('argv', [['--help'], ['predict', '--help'], ['simulate', '--help'],
                                  ['workability', '--help'], ['window', '--help'], ['replay', '--help'],
                                  ['graph', '--help'], ['bag-verify', '--help']])
def test_help_loads_no_numerics(argv):
    report = loaded_after('from rescue_craft_sim import cli\n'
                          'try:\n'
                          f'    cli.main({argv!r})\n'
                          'except SystemExit as stop:\n'
                          '    assert stop.code == 0\n')
    for name in HEAVY + ('numpy', 'rosbags', 'dask', 'distributed'):
        assert name not in report['modules'], name


@pytest.mark.parametrize('argv', [['simulate', '--hs', '0', '--tp', '8', '--json'],
                                  ['predict', '--sea-state', '3', '--runs', '2', '--json']])
def test_simulate_and_predict_load_no_ros_plots_or_scipy_signal(argv):
    report = loaded_after(f'from rescue_craft_sim import cli\nassert cli.main({argv!r}) == 0')
    assert 'numba' in report['modules']   # it did run the kernel
    for name in ('scipy.signal', 'rclpy', 'matplotlib'):
        assert name not in report['modules'], name


def test_motion_loads_neither_numba_nor_scipy_signal():
    report = loaded_after('from rescue_craft_sim import cli\n'
                          'assert cli.main(["motion", "--sea-state", "5", "--duration", "60", "--json"]) == 0')
    for name in HEAVY:
        assert name not in report['modules'], name


def test_openblas_threads_set_before_numpy_unless_the_user_chose():
    env = {k: v for k, v in os.environ.items() if k != 'OPENBLAS_NUM_THREADS'}
    code = ('from rescue_craft_sim import cli\n'
            'assert "numpy" not in sys.modules\n'
            'assert cli.main(["motion", "--hs", "0", "--tp", "8", "--duration", "10", "--json"]) == 0\n'
            'assert "numpy" in sys.modules')
    assert loaded_after(code, env)['openblas'] == '1'
    assert loaded_after(code, dict(env, OPENBLAS_NUM_THREADS='2'))['openblas'] == '2'


def test_numpy_welch_matches_scipy_signal():
    from scipy.signal import welch
    rng = np.random.default_rng(4)
    for n, rate_hz, nperseg in ((6000, 10.0, 2560), (601, 10.0, 601), (1000, 7.0, 333), (5, 2.0, 4)):
        t = np.arange(n) / rate_hz
        x = np.sin(0.65 * t) + 0.1 * rng.standard_normal(n) + 0.002 * np.arange(n)
        freq, psd = welch_psd(x, rate_hz, nperseg)
        ref_freq, ref_psd = welch(x, fs=rate_hz, nperseg=nperseg)
        np.testing.assert_allclose(freq, ref_freq, rtol=1e-12)
        np.testing.assert_allclose(psd, ref_psd, rtol=1e-9, atol=1e-15 * ref_psd.max())


# --------------------------------------------------------------------------- compile notice

def test_empty_kernel_cache_is_detected(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    probe = ('from rescue_craft_sim.craft import kernel_cache as c\n'
             'print(c.kernel_cache_empty(), c.kernel_cache_folder())')
    report = loaded_after(probe, env)
    assert 'numba' not in report['modules']   # the check itself loads no numba
    done = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True, env=env, timeout=60)
    empty, folder = done.stdout.split()
    assert empty == 'True' and folder.startswith(str(tmp_path)), done.stderr
    os.makedirs(folder)
    (tmp_path / os.path.basename(folder) / 'integrator.advance-54.py311.nbi').write_bytes(b'')
    done = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True, env=env, timeout=60)
    assert done.stdout.split()[0] == 'False', done.stderr


def test_kernel_cache_folder_is_where_numba_writes():
    """The folder named without numba is the one numba uses (its CACHE_DIR and its
    per-source-folder naming), so the notice cannot drift from the real cache."""
    import numba
    from numba.core.caching import _CacheLocator

    from rescue_craft_sim.craft import _numba_cache, kernel_cache  # noqa: F401 - sets numba's CACHE_DIR
    assert numba.config.CACHE_DIR == str(kernel_cache.numba_cache_dir())
    assert kernel_cache.kernel_cache_folder() == kernel_cache.numba_cache_dir() / \
        _CacheLocator.get_suitable_cache_subpath(str(kernel_cache.KERNEL_SOURCE))


@pytest.mark.parametrize('empty', [True, False])
def test_compile_notice_only_on_an_empty_cache(empty, monkeypatch, capsys):
    from rescue_craft_sim.craft import kernel_cache
    monkeypatch.setattr(kernel_cache, 'kernel_cache_empty', lambda: empty)
    status, out, err = run_cli(['simulate', *CALM, '--json'], capsys)
    assert status == 0
    notices = [line for line in err.splitlines() if cli.COMPILING_NOTICE in line]
    assert notices == (['rescue-craft-sim simulate: ' + cli.COMPILING_NOTICE] if empty else [])
    json.loads(out)   # stdout stays one JSON object
    status, out, err = run_cli(['motion', *CALM, '--duration', '10', '--json'], capsys)
    assert status == 0 and cli.COMPILING_NOTICE not in err   # motion runs no kernel


# --------------------------------------------------------------------------- simulate

def test_simulate_calm_sea_is_a_released_go_launch(capsys):
    """A flat calm (README findings): released, the water entry at 0.8 m/s decelerates the
    conventional craft by 0.276 g (upward, splash zone; MODEL.md's independent figure for the
    inertia form of added mass), no contact: judged GO, exit 0."""
    status, out, err = run_cli(['simulate', *CALM, '--json'], capsys)
    assert status == simulate_command.EXIT_JUDGED == 0, err
    summary = json.loads(out)
    assert summary['status'] == 'released' and summary['valid'] is True
    assert summary['splash']['accel_z_up_max_g'] == pytest.approx(0.276, abs=0.005)
    assert summary['launch']['max_abs_accel_y_g'] < 0.01 and summary['collisions'] == 0
    assert summary['judgement']['outcome'] == 'GO'


def test_simulate_text_has_a_unit_on_every_number(capsys):
    status, out, _ = run_cli(['simulate', '--sea-state', '3'], capsys)
    assert status == 0
    lines = out.splitlines()
    assert lines[0].startswith('conventional launch, sea state 3, seed 1: ')
    assert lines[-1].endswith(' s wall time')
    units, counts = {'s', 'm', 'g', 'kN', 'x'}, {'events', 'loads', 'collisions'}
    for line in lines[1:]:
        if line.startswith('  judged'):   # criterion values: limits.format_value, with units
            continue
        words = line.replace(',', ' ').replace('(', ' ').split()
        for i, word in enumerate(words):
            if re.fullmatch(r'-?\d+(\.\d+)?', word):
                after = words[i + 1] if i + 1 < len(words) else ''
                assert after in units or words[i - 1] in counts, (word, line)


def test_simulate_sea_state_0_is_the_0_to_1_row(capsys):
    results = []
    for number in ('0', '0-1', '1'):
        status, out, err = run_cli(['simulate', '--sea-state', number, '--json'], capsys)
        assert status == 0, err
        summary = json.loads(out)
        summary.pop('wall_time_s')
        results.append(summary)
    assert results[0] == results[1] == results[2]
    assert results[0]['sea_state']['hs_m'] == 0.05 and results[0]['sea_state']['tp_s'] == 5.0


def test_a_diverged_run_prints_no_peaks_and_exits_3(capsys):
    status, out, _ = run_cli(['simulate', *DIVERGING], capsys)
    assert status == simulate_command.EXIT_NOT_JUDGED == 3
    assert ': diverged' in out.splitlines()[0]
    assert 'no peaks reported' in out
    for peak_word in ('|a_y|', 'wire tension', 'collisions', 'judged'):
        assert peak_word not in out
    status, out, _ = run_cli(['simulate', *DIVERGING, '--json'], capsys)
    assert status == 3
    summary = json.loads(out)
    assert summary['valid'] is False and summary['status'] == 'diverged' and summary['failure_reason']
    assert summary['launch'] == {k: None for k in summary['launch']}
    assert summary['wire_tension_max_kn'] is None and summary['collisions'] is None
    assert summary['judgement']['outcome'] is None


def test_a_run_stopped_before_water_contact_is_not_judged(capsys):
    status, out, _ = run_cli(['simulate', *CALM, '--set', 'sequence.max_duration_s=5', '--json'], capsys)
    assert status == 3
    summary = json.loads(out)
    assert summary['status'] == 'no_water_contact' and summary['valid'] is True
    assert summary['time_to_water_s'] is None and summary['judgement']['outcome'] is None


def test_help_documents_the_exit_statuses(capsys):
    status, out, _ = run_cli(['simulate', '--help'], capsys)
    text = ' '.join(out.split())
    assert status == 0
    assert 'Exit status: 0 the launch reached an outcome' in text and '3 the run cannot be judged' in text
    assert '0 and 0-1 name it too' in text


def test_simulate_out_writes_the_series_at_the_rate(tmp_path, capsys):
    out_file = tmp_path / 'run.csv'
    status, out, err = run_cli(['simulate', *CALM, '--out', str(out_file), '--rate', '4', '--json'], capsys)
    assert status == 0, err
    summary = json.loads(out)
    rows = list(csv.DictReader(open(out_file)))
    times = np.array([float(r['time_s']) for r in rows])
    np.testing.assert_allclose(np.diff(times), 0.25, atol=1e-6)
    assert times[-1] == pytest.approx(summary['simulated_s'], abs=0.25)
    assert rows[0]['phase'] == 'stowed' and rows[-1]['phase'] == 'released'
    assert sorted(p.name for p in tmp_path.iterdir()) == ['run.csv']   # no partial file left


def test_simulate_write_failure_is_one_line_and_leaves_nothing(tmp_path, capsys):
    target = tmp_path / ('a' * 300 + '.csv')   # passes the checks; the file system refuses the name
    status, out, err = run_cli(['simulate', *CALM, '--out', str(target)], capsys)
    assert status == 1 and out == ''
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('rescue-craft-sim simulate: error: [Errno 36] --out ')
    assert lines[0].endswith('could not write the time series: File name too long')
    assert list(tmp_path.iterdir()) == []   # the partial file removed


@pytest.mark.parametrize('argv, named', [
    (['--rate', '0', '--out', 'x.csv'], 'argument --rate: must be >= 0.01 and <= 1000 Hz, got 0'),
    (['--rate', '-5'], 'argument --rate: must be >= 0.01 and <= 1000 Hz, got -5'),
    (['--rate', 'nan'], '--rate'),
    (['--rate', 'abc'], 'argument --rate'),
    (['--seed', '-1'], '--seed'),
    (['--dt', '0.5'], 'argument --dt: must be >= 1e-05 and <= 0.05 s, got 0.5'),
    (['--set', 'winch.bogus_key=1'], 'bogus_key'),
    (['--design', 'catapult'], 'argument --design'),
    (['--limits', 'v9'], "'v9'"),
])
def test_simulate_bad_input_is_one_line_with_exit_2(argv, named, capsys):
    status, out, err = run_cli(['simulate', '--sea-state', '3', *argv], capsys)
    assert_one_line_error(status, out, err, 'simulate', named)


@pytest.mark.parametrize('number', ['10', '-1', 'five', '1.5'])
def test_unknown_sea_states_are_one_line_with_exit_2(number, capsys):
    status, out, err = run_cli(['simulate', '--sea-state', number], capsys)
    assert_one_line_error(status, out, err, 'simulate', f'unknown sea state {number!r}')
    assert '0 and "0-1" name 1' in err


def test_simulate_out_is_checked_before_the_run(tmp_path, monkeypatch, capsys):
    from rescue_craft_sim.craft import simulation
    monkeypatch.setattr(simulation, 'simulate_launch', lambda *a, **k: pytest.fail('simulated anyway'))
    existing = tmp_path / 'old.csv'
    existing.write_text('keep me')
    a_file = tmp_path / 'plain_file'
    a_file.write_text('')
    for target, named in ((existing, 'exists: refusing to overwrite it'),
                          (tmp_path / 'missing' / 'run.csv', 'does not exist'),
                          (a_file / 'run.csv', 'is not a folder')):
        status, out, err = run_cli(['simulate', '--sea-state', '3', '--out', str(target)], capsys)
        assert_one_line_error(status, out, err, 'simulate', named)
        assert f'--out {target}' in err
    assert existing.read_text() == 'keep me'


# --------------------------------------------------------------------------- predict

def test_predict_prints_the_level_once_with_units(capsys):
    status, out, err = run_cli(['predict', '--sea-state', '3', '--runs', '3', '--seed', '1'], capsys)
    assert status == 0, err
    lines = out.splitlines()
    assert lines[0].endswith('s wall time') and '3 runs (seeds 1..3)' in lines[0]
    # 3 runs cannot give a GO (the 95 % bound of 0/3 is 47 %): NO-GO, "ensemble too small"
    assert lines[1].startswith('  NO-GO: ')
    assert 'ensemble too small' in lines[1]
    levels = [line for line in lines if line.strip() in ('GO', 'CAUTION', 'NO-GO', 'STALE')]
    assert levels == []   # never on a line of its own as well
    status, out, _ = run_cli(['predict', '--sea-state', '3', '--runs', '3', '--seed', '1', '--json'], capsys)
    assert json.loads(out)['level'] == 'NO-GO' and json.loads(out)['n_runs'] == 3


@pytest.mark.parametrize('argv, named', [
    (['--runs', '0'], 'argument --runs: must be >= 1'),
    (['--runs', '-4'], 'argument --runs: must be >= 1'),
    (['--seed', '-1'], 'argument --seed: must be >= 0'),
    (['--sea-state', '10'], 'unknown sea state'),
    (['--hs', '2'], '--tp'),
    (['--hs', '-1', '--tp', '8'], 'argument --hs: must be >= 0'),
    (['--sea-state', '3', '--hs', '1'], 'not both'),
    (['--limits', 'v9'], "'v9'"),
])
def test_predict_bad_input_is_one_line_with_exit_2(argv, named, capsys):
    base = [] if any(a in argv for a in ('--sea-state', '--hs')) else ['--sea-state', '3']
    status, out, err = run_cli(['predict', *base, *argv], capsys)
    assert_one_line_error(status, out, err, 'predict', named)


# --------------------------------------------------------------------------- workability

def test_workability_small_study_through_main(tmp_path, capsys):
    out_dir = tmp_path / 'study'
    status, out, err = run_cli(['workability', '--sea-states', '0-1', '--designs', 'concept', '--runs', '3',
                                '--out', str(out_dir), '--no-plots', '--json'], capsys)
    assert status == 0, err
    summary = json.loads(out)
    assert summary['cells'] == 1 and summary['runs_per_cell'] == 3   # "0-1" is one row, not two
    rows = list(csv.DictReader(open(summary['csv'])))
    assert [r['sea_key'] for r in rows] == ['ss1'] and rows[0]['design'] == 'concept'
    assert rows[0]['decision'] == 'NO-GO'   # 3 runs cannot give a GO (ensemble too small)


@pytest.mark.parametrize('argv, named', [
    (['--runs', '0'], 'argument --runs: must be >= 1'),
    (['--workers', '0'], 'argument --workers: must be >= 1'),
    (['--designs', 'catapult'], "--designs: 'catapult'"),
    (['--sea-states', '12'], "unknown sea state '12'"),
    (['--sea-states', 'x-y'], 'cannot read range'),
    (['--hs-grid', '1,2'], 'give both --hs-grid and --tp-grid'),
    (['--hs-grid', '1,a', '--tp-grid', '8'], "argument --hs-grid: 'a': must be a number"),
    (['--study', 'nonsense'], 'argument --study'),
])
def test_workability_bad_input_is_one_line_with_exit_2(argv, named, tmp_path, capsys):
    status, out, err = run_cli(['workability', '--runs', '3', '--no-plots', '--out', str(tmp_path / 's'), *argv],
                               capsys)
    assert_one_line_error(status, out, err, 'workability', named)
    assert not (tmp_path / 's').exists()   # nothing started
