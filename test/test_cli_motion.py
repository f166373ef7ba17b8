"""``rescue-craft-sim motion``: the statistics it prints, the calm sea, and argument errors."""
from __future__ import annotations

import json
import math
import os
import subprocess

import numpy as np
import pytest

from rescue_craft_sim.cli import main
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import load_wave_settings, realise_waves

REQUIRED_KEYS = ('hs_m', 'tp_s', 'roll_std_deg', 'nock_y_std_m', 'nock_z_std_m', 'nock_accel_max_ms2')
DURATION_S, RATE_HZ, SEED = 600.0, 10.0, 1  # the command's defaults for rate and seed


def run_cli(argv, capsys) -> tuple:
    """(exit status, stdout, stderr) of the command run in this process."""
    try:
        status = main(argv)
    except SystemExit as stop:  # argparse's own errors
        status = stop.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def hs_tolerance_m(sample_variance_stats, sampling_sigmas) -> tuple:
    """Expected 4·std of the record the command synthesises, and its sampling tolerance."""
    field = realise_waves(sea_state_by_number(5), SEED, load_wave_settings())
    t = np.arange(0.0, DURATION_S, 1.0 / RATE_HZ)
    variance, std = sample_variance_stats(field.amplitude_m, field.omega_rad_s, t)
    low = 4.0 * math.sqrt(max(variance - sampling_sigmas * std, 0.0))
    high = 4.0 * math.sqrt(variance + sampling_sigmas * std)
    return low, high


def test_sea_state_5_json_from_the_installed_command(venv_bin, sample_variance_stats, sampling_sigmas):
    command = [str(venv_bin / 'rescue-craft-sim'), 'motion', '--sea-state', '5',
               '--duration', str(DURATION_S), '--json']
    done = subprocess.run(command, capture_output=True, text=True, env=dict(os.environ), timeout=120)
    assert done.returncode == 0, done.stderr
    stats = json.loads(done.stdout)  # one JSON object and nothing else on stdout
    for key in REQUIRED_KEYS:
        assert key in stats
    assert set(stats['nock_accel_max_ms2']) == {'y', 'z'}
    low, high = hs_tolerance_m(sample_variance_stats, sampling_sigmas)
    assert low < 3.25 < high  # the band holds Hs²/16 within 1 %, so Hs 3.25 m is in the window
    assert low <= stats['hs_m'] <= high
    assert 0.75 * 9.7 < stats['tp_s'] < 1.3 * 9.7  # Welch peak of a 600 s record: coarse
    for key in ('roll_std_deg', 'nock_y_std_m', 'nock_z_std_m'):
        assert stats[key] > 0
    assert stats['nock_accel_max_ms2']['z'] > 0 and stats['nock_accel_max_ms2']['y'] > 0
    assert stats['sea_state']['hs_m'] == 3.25 and stats['n_components'] == 256


def test_calm_sea_gives_zeros(capsys):
    status, out, err = run_cli(['motion', '--hs', '0', '--tp', '8', '--duration', '60', '--json'], capsys)
    assert status == 0, err
    stats = json.loads(out)
    assert stats['hs_m'] == 0.0 and stats['tp_s'] is None
    for key in ('sway_std_m', 'heave_std_m', 'roll_std_deg', 'nock_y_std_m', 'nock_z_std_m'):
        assert stats[key] == 0.0
    assert stats['nock_accel_max_ms2'] == {'y': 0.0, 'z': 0.0}


def test_flat_rao_scales_the_wave_into_the_nock(write_rao, capsys):
    """With frequency-independent RAOs (phase 0) the motions are the wave scaled, so the
    statistics follow by hand: roll = 2°/m · ζ, heave = ζ, sway = ζ/2, and the nock at
    b = (31, 31) m rises by heave + b_y·roll (small roll) -- roll's sign included."""
    rao = write_rao([(0.05, 0.5, 0.0, 1.0, 0.0, 2.0, 0.0), (20.0, 0.5, 0.0, 1.0, 0.0, 2.0, 0.0)])
    status, out, err = run_cli(['motion', '--sea-state', '5', '--duration', '600', '--rao', str(rao),
                                '--json'], capsys)
    assert status == 0, err
    stats = json.loads(out)
    wave_std = stats['hs_m'] / 4.0
    assert stats['roll_std_deg'] == pytest.approx(2.0 * wave_std, rel=1e-9)
    assert stats['heave_std_m'] == pytest.approx(wave_std, rel=1e-9)
    assert stats['sway_std_m'] == pytest.approx(0.5 * wave_std, rel=1e-9)
    roll_per_m = math.radians(2.0)
    assert stats['nock_z_std_m'] == pytest.approx((1.0 + 31.0 * roll_per_m) * wave_std, rel=0.03)
    assert stats['nock_y_std_m'] == pytest.approx(abs(0.5 - 31.0 * roll_per_m) * wave_std, rel=0.05)


def test_text_output_names_the_quantities(capsys):
    status, out, err = run_cli(['motion', '--hs', '2', '--tp', '8', '--duration', '120'], capsys)
    assert status == 0, err
    for label in ('Hs (4 std)', 'roll', 'nock acceleration', 'nock std'):
        assert label in out


@pytest.mark.parametrize('argv, named', [
    (['--hs', '-1', '--tp', '8'], '--hs'),
    (['--hs', '2', '--tp', '0'], '--tp'),
    (['--hs', 'nan', '--tp', '8'], '--hs'),
    (['--hs', '2', '--tp', 'inf'], '--tp'),
    (['--hs', '2'], '--tp'),
    (['--sea-state', '12'], 'sea state'),
    (['--sea-state', '5', '--hs', '2'], '--sea-state'),
    (['--sea-state', '5', '--duration', '0'], '--duration'),
    (['--sea-state', '5', '--rate', '-10'], '--rate'),
    (['--sea-state', '5', '--seed', '-3'], '--seed'),
    (['--sea-state', '5', '--wind-kn', '-5'], '--wind-kn'),
    (['--sea-state', '5', '--gamma', '0.2'], 'gamma'),
    (['--hs', 'abc', '--tp', '8'], '--hs'),  # argparse's own message
    (['--sea-state', '5', '--rao', '/nonexistent/table.rao'], '/nonexistent/table.rao'),
])
def test_bad_arguments_exit_2_naming_the_argument(argv, named, capsys):
    status, out, err = run_cli(['motion', *argv], capsys)
    assert status == 2
    assert named in err
    assert out == ''  # nothing half-printed


def test_bad_argument_from_the_installed_command(venv_bin):
    done = subprocess.run([str(venv_bin / 'rescue-craft-sim'), 'motion', '--hs', '-1', '--tp', '8'],
                          capture_output=True, text=True, env=dict(os.environ), timeout=60)
    assert done.returncode == 2
    assert 'rescue-craft-sim motion: error: argument --hs: must be >= 0 and <= 30 m, got -1' in done.stderr


def test_help_lists_the_motion_command(capsys):
    status, out, _ = run_cli(['--help'], capsys)
    assert status == 0 and 'motion' in out
    status, out, _ = run_cli(['motion', '--help'], capsys)
    assert status == 0
    for option in ('--sea-state', '--hs', '--tp', '--gamma', '--wind-kn', '--duration', '--seed',
                   '--rao', '--json'):
        assert option in out
