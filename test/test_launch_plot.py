"""``simulate --plot`` and ``replay BAG --plot``: the figure is written, and what it draws is the
run's own numbers (the peaks the JSON reports, the policy's levels, the bag's launch)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip('matplotlib')

from rescue_craft_sim import cli  # noqa: E402
from rescue_craft_sim.bags.launch_trace import read_launch_trace  # noqa: E402
from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.craft.simulation import simulate_launch  # noqa: E402
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.studies.launch_plot import (LaunchTrace, launch_plot_data, phase_spans,  # noqa: E402
                                                  trace_from_series)

REPO = Path(__file__).resolve().parents[1]
PNG_MAGIC = b'\x89PNG\r\n\x1a\n'


def run_cli(argv, capsys):
    status = cli.main(argv, use_worker=False)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


@pytest.fixture(scope='module')
def sea_state_5_launch():
    config = load_launch_config('conventional')
    sea = sea_state_by_number('5')
    result = simulate_launch(config, sea, 1, output_rate_hz=1.0 / config.numerics.time_step_s)
    return config, result


def test_plotted_peaks_are_the_judged_peaks_and_levels_the_policy(sea_state_5_launch):
    config, result = sea_state_5_launch
    policy = load_limit_policy()
    data = launch_plot_data(trace_from_series(result.series, 'conventional'), policy)
    peaks = result.peaks
    # the series is at the integration rate: every step's acceleration is plotted
    assert data.peaks['launch']['accel_y_max_g'] == pytest.approx(peaks.launch_accel_y_max_g, rel=1e-9)
    assert data.peaks['launch']['accel_z_down_max_g'] == pytest.approx(peaks.launch_accel_z_down_max_g, rel=1e-9)
    assert data.peaks['splash']['accel_z_up_max_g'] == pytest.approx(peaks.splash_accel_z_up_max_g, rel=1e-9)
    assert data.peaks['splash']['accel_y_max_g'] == pytest.approx(peaks.splash_accel_y_max_g, rel=1e-9)
    assert data.tension_max_kn * 1000.0 == pytest.approx(peaks.wire_tension_max_n, rel=1e-9)
    assert data.clearance_min_m == pytest.approx(peaks.hull_clearance_min_m, abs=1e-9)
    # each level is the policy's, drawn over the phase that criterion judges and nowhere else
    levels = {(lv.criterion, lv.outcome): lv for lv in data.levels}
    nogo_y = levels[('accel_y_launch', 'NO-GO')]
    assert nogo_y.value == policy.criterion('accel_y_launch').nogo_threshold == 0.35
    assert levels[('accel_y_splash', 'CAUTION')].value == policy.criterion('accel_y_splash').caution_threshold
    assert levels[('accel_z_up_splash', 'NO-GO')].value == policy.criterion('accel_z_up_splash').nogo_threshold
    # downward levels judged as excess over free fall sit below -1 g
    assert levels[('accel_z_down_splash', 'NO-GO')].value == pytest.approx(
        -(1.0 + policy.criterion('accel_z_down_splash').nogo_threshold))
    assert data.tension_nogo_kn == pytest.approx(policy.wire_mbl_n / policy.wire_safety_factor / 1000.0)
    splash = [(a, b) for name, a, b in data.phase_spans if name == 'splash_zone']
    assert levels[('accel_z_up_splash', 'NO-GO')].spans == tuple(splash)
    launch = [(a, b) for name, a, b in data.phase_spans if name in ('stowed', 'lowering')]
    assert nogo_y.spans == tuple(launch)
    t_water = result.peaks.time_to_water_s + config.sequence.winch_start_s
    assert splash[0][0] == pytest.approx(t_water, abs=2 * config.numerics.time_step_s)


def test_phase_spans_cover_the_run_without_gaps():
    t = np.arange(0.0, 10.0, 0.5)
    phase = np.array([0] * 4 + [1] * 8 + [2] * 4 + [3] * 4)
    spans = phase_spans(t, phase)
    assert [s[0] for s in spans] == ['stowed', 'lowering', 'splash_zone', 'released']
    assert spans[0][1] == 0.0 and spans[-1][2] == t[-1]
    assert all(a[2] == b[1] for a, b in zip(spans, spans[1:]))
    with pytest.raises(ValueError, match='samples'):
        LaunchTrace(t[:1], phase[:1], t[:1], t[:1], t[:1], None, 'conventional')


def test_simulate_plot_writes_the_png_and_reports_it(tmp_path, capsys):
    out = tmp_path / 'launch.png'
    status, stdout, err = run_cli(['simulate', '--sea-state', '3', '--seed', '2', '--plot', str(out), '--json'],
                                  capsys)
    assert status == 0, err
    assert out.read_bytes().startswith(PNG_MAGIC)
    assert json.loads(stdout)['plot_file'] == str(out)
    # refused before the run: an existing file is never overwritten
    status, stdout, err = run_cli(['simulate', '--sea-state', '3', '--plot', str(out)], capsys)
    assert status == 2 and '--plot' in err and 'exists' in err


def test_simulate_plot_with_out_keeps_the_requested_rate(tmp_path, capsys):
    out, csv_path = tmp_path / 'launch.png', tmp_path / 'run.csv'
    status, _stdout, err = run_cli(['simulate', '--hs', '0', '--tp', '8', '--plot', str(out), '--out',
                                    str(csv_path), '--rate', '20'], capsys)
    assert status == 0, err
    rows = csv_path.read_text().splitlines()
    times = [float(r.split(',')[0]) for r in rows[1:4]]
    assert np.diff(times) == pytest.approx([0.05, 0.05])
    status, _stdout, err = run_cli(['simulate', '--hs', '0', '--tp', '8', '--plot', str(tmp_path / 'b.png'),
                                    '--out', str(tmp_path / 'b.csv'), '--rate', '30'], capsys)
    assert status == 2 and 'whole multiple' in err


def test_replay_plot_draws_the_recorded_launch(tmp_path, capsys):
    bag = REPO / 'bags' / 'ss5_conventional'
    entry = next(e for e in yaml.safe_load((REPO / 'bags/index.yaml').read_text())['scenarios']
                 if e['name'] == 'ss5_conventional')
    reading = read_launch_trace(bag)
    assert reading['design'] == 'conventional' and reading['launch_side'] == 'port'
    trace = LaunchTrace(reading['time_s'], reading['phase'], reading['accel_y_m_s2'], reading['accel_z_m_s2'],
                        reading['wire_tension_n'], reading['hull_clearance_m'], reading['design'])
    data = launch_plot_data(trace, load_limit_policy())
    recorded = entry['launch']
    # sampled at the output rate: never above the judged peak, and close to it for slow quantities
    assert data.tension_max_kn * 1000.0 <= recorded['wire_tension_max_n'] * (1 + 1e-9)
    assert data.tension_max_kn * 1000.0 == pytest.approx(recorded['wire_tension_max_n'], rel=0.01)
    assert data.clearance_min_m == pytest.approx(recorded['hull_clearance_min_m'], abs=0.02)
    assert data.peaks['launch']['accel_y_max_g'] <= recorded['launch_accel_y_max_g'] * (1 + 1e-9)
    assert [s[0] for s in data.phase_spans] == ['stowed', 'lowering', 'splash_zone', 'released']
    out = tmp_path / 'replay.png'
    status, stdout, err = run_cli(['replay', str(bag), '--plot', str(out)], capsys)
    assert status == 0, err
    assert out.read_bytes().startswith(PNG_MAGIC)
    assert f'wire tension max {data.tension_max_kn:.1f} kN' in stdout


def test_replay_plot_of_a_bag_without_a_launch_is_one_line(tmp_path, capsys):
    status, stdout, err = run_cli(['replay', str(REPO / 'bags' / 'ss3_conventional_window'), '--plot',
                                   str(tmp_path / 'x.png')], capsys)
    assert status == 2 and 'holds no recorded launch' in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / 'x.png').exists()


def test_the_concept_plot_shows_its_judged_peaks_too():
    config = load_launch_config('concept')
    result = simulate_launch(config, sea_state_by_number('3'), 1, output_rate_hz=1.0 / config.numerics.time_step_s)
    data = launch_plot_data(trace_from_series(result.series, 'concept'), load_limit_policy())
    peaks = result.peaks
    assert data.peaks['launch']['accel_y_max_g'] == pytest.approx(peaks.launch_accel_y_max_g, rel=1e-9)
    assert data.peaks['splash']['accel_z_up_max_g'] == pytest.approx(peaks.splash_accel_z_up_max_g, rel=1e-9)
    assert data.tension_max_kn * 1000.0 == pytest.approx(peaks.wire_tension_max_n, rel=1e-9)
    assert data.clearance_min_m == pytest.approx(peaks.hull_clearance_min_m, abs=1e-9)


def test_a_bag_that_does_not_say_its_design_is_drawn_as_conventional_with_a_note(tmp_path, capsys):
    from rescue_craft_sim.bags.reader import open_bag
    from rescue_craft_sim.bags.writer import BagWriter
    source = REPO / 'bags' / 'ss2_conventional'
    copy = tmp_path / 'no_design'
    with open_bag(source) as reader:
        custom = {k: v for k, v in reader.custom_data.items() if k != 'design'}
        topics = {name: info for name, info in reader.topics.items()}
        with BagWriter(copy, custom_data=custom) as writer:
            for name, info in topics.items():
                writer.add_topic(name, info.msgtype, info.qos)
            for m in reader.messages(decode=False):
                writer.write(m.topic, m.timestamp_ns, m.raw)
    assert read_launch_trace(copy)['design_source'] == 'assumed'
    assert read_launch_trace(copy, 'concept')['design'] == 'concept'
    status, _out, err = run_cli(['replay', str(copy), '--plot', str(tmp_path / 'p.png')], capsys)
    assert status == 0 and 'does not say its design' in err
