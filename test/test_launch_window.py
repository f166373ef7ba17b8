"""Launch-window search and its fail-safe rules (MODEL.md §11)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.craft.simulation import load_launch_config, simulate_launch
from rescue_craft_sim.windows.launch_window import (LaunchWindow, RadarForecast, WindowKeeper,
                                            WindowSettings, load_window_settings,
                                            search_window, window_message, window_status)
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.vessel.rao import load_rao_table
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.windows.wave_prediction import WaveForecast
from rescue_craft_sim.sea.wave_radar import RadarScan, RadarSettings, WaveRadar
from rescue_craft_sim.sea.waves import realise_waves

PEAK_FIELDS = ('time_to_water_s', 'launch_accel_y_max_g', 'launch_accel_z_up_max_g',
               'splash_accel_y_max_g', 'splash_accel_z_up_max_g', 'splash_accel_z_down_max_g',
               'wire_tension_max_n', 'collision_force_max_n', 'hull_clearance_min_m')


def test_shipped_settings():
    assert load_window_settings() == WindowSettings()


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_advised_launch_replayed_has_the_predicted_nominal_peaks_when_the_prediction_is_perfect(design):
    # perfect prediction: the true WaveField as the "fit", no zone limit, no fit error; the
    # nominal runs use the scenario's seed, so the gusts (absolute time) are the replay's
    sea = sea_state_by_number(3)
    seed = 4
    config = load_launch_config(design)
    rao = load_rao_table(config.fpso.rao_path())
    truth = realise_waves(sea, seed, config.waves)
    now = 100.0
    forecast = RadarForecast(WaveForecast.perfect_from(truth, now), rao, sea, config.waves, config.fpso)
    settings = WindowSettings(horizon_s=10.0, candidate_step_s=5.0, ensemble_runs=3,
                              ensemble_candidates=1)
    window = search_window(config, sea, forecast, now, load_limit_policy(), settings=settings,
                           nominal_seed=seed)
    assert [c.start_s for c in window.candidates] == [now, now + 5.0, now + 10.0]
    assert window.best_start_s in [c.start_s for c in window.candidates]
    replayed = [c for c in window.candidates if c.start_s == window.best_start_s]
    if design == 'conventional':
        replayed = window.candidates          # every candidate, not only the advised one
    for candidate in replayed:
        replay = simulate_launch(config.with_overrides({'sequence': {'winch_start_s': candidate.start_s}}),
                                 sea, seed).peaks
        assert replay.status == candidate.nominal.status
        for name in PEAK_FIELDS:
            assert getattr(replay, name) == pytest.approx(getattr(candidate.nominal, name),
                                                          rel=1e-6, abs=1e-9), name
    # a perfect prediction's ensemble differs from the truth only by the gusts
    assert window.candidates[0].n_runs == 3


def test_window_needs_a_running_sea():
    config = load_launch_config('conventional')
    sea = sea_state_by_number(3)
    forecast = RadarForecast(WaveForecast.perfect_from(realise_waves(sea, 1), 5.0), load_rao_table(),
                             sea)
    with pytest.raises(ValueError, match='running sea'):
        search_window(config, sea, forecast, 15.0, load_limit_policy())


@pytest.fixture(scope='module')
def radar_window():
    sea = sea_state_by_number(3)
    config = load_launch_config('conventional')
    rao = load_rao_table(config.fpso.rao_path())
    truth = realise_waves(sea, 3, config.waves)
    radar = WaveRadar(truth, RadarSettings(), seed=3)
    from rescue_craft_sim.windows.wave_prediction import fit_scans
    fit = fit_scans(radar.history(300.0, 120.0), radar.settings)
    settings = WindowSettings(horizon_s=20.0, candidate_step_s=5.0, ensemble_runs=4,
                              ensemble_candidates=2)
    forecast = RadarForecast(fit, rao, sea, config.waves, config.fpso)
    return search_window(config, sea, forecast, 301.0, load_limit_policy(), settings=settings,
                         nominal_seed=99), fit


def test_radar_window_result(radar_window):
    window, fit = radar_window
    assert window.source == 'radar' and window.stamp_s == 301.0
    starts = [c.start_s for c in window.candidates]
    assert starts == [301.0, 306.0, 311.0, 316.0, 321.0]
    ensembles = [c for c in window.candidates if c.p_exceed is not None]
    assert len(ensembles) == 3 and window.candidates[0].p_exceed is not None   # now + 2 best
    best = min(ensembles, key=lambda c: (c.p_exceed, c.start_s))
    assert window.p_exceed_best == best.p_exceed <= window.p_exceed_now
    assert window.best_start_s in starts
    zone = fit.zone('wave')
    assert 0.0 < window.predictable_s <= zone.end_s - (301.0 - fit.fit_time_s) + 1e-9
    d = window.to_dict()
    for key in ('best_start_s', 'p_exceed_best', 'p_exceed_now', 'predictable_s', 'candidates'):
        assert key in d
    assert {'start_s', 'p_exceed', 'level', 'nominal'} <= set(d['candidates'][0])
    json.dumps(d, allow_nan=False)


def fake_window(stamp_s=100.0, best_start_s=120.0, predictable_s=60.0, level='GO') -> LaunchWindow:
    return LaunchWindow(stamp_s, 'radar', 'conventional', best_start_s, 0.0, 0.5, level, 'NO-GO',
                        predictable_s, (), min(best_start_s + 5.0, stamp_s + predictable_s),
                        window_message(best_start_s - stamp_s, level, 90.0))


def test_stale_rules():
    window = fake_window()
    fresh = window_status(window, 101.0, 100.0, 7.5)
    assert not fresh.stale and fresh.message == 'wait 19 s'
    assert window_status(None, 101.0, 100.0, 7.5).stale                      # none yet
    assert 'old' in window_status(window, 110.0, 100.0, 7.5).reason           # radar stopped
    assert 'has passed' in window_status(window, 126.0, 125.0, 7.5).reason    # best start passed
    aged = fake_window(best_start_s=100.0, predictable_s=20.0)
    assert not window_status(aged, 104.0, 104.0, 7.5).stale                   # "launch now" holds ...
    assert window_status(aged, 106.0, 105.0, 7.5).stale                       # ... only its grace
    long_wait = fake_window(best_start_s=150.0, predictable_s=30.0)
    assert 'predictable zone' in window_status(long_wait, 131.0, 130.0, 7.5).reason   # aged past its zone
    assert window_status(fake_window(predictable_s=0.0), 100.0, 100.0, 7.5).stale     # statistics only
    assert window_message(0.0, 'GO', 90.0) == 'launch now'
    assert window_message(10.0, 'NO-GO', 90.0) == 'no window in the next 90 s'


def test_window_keeper_goes_stale_on_nan_scans_and_a_stopped_radar():
    clock = {'t': 100.0}
    keeper = WindowKeeper(lambda: clock['t'], input_stale_after_s=7.5)
    assert keeper.status().stale                                              # nothing yet
    scan = RadarScan(100.0, np.array([200.0, 207.5]), np.array([0.1, 0.2]))
    assert keeper.note_input(scan.stamp_s, scan.elevation_m)
    keeper.set_window(fake_window())
    assert not keeper.status().stale
    for k in range(1, 5):                                                     # NaN scans only
        clock['t'] = 100.0 + 2.5 * k
        assert not keeper.note_input(clock['t'], np.array([np.nan, 0.2]))
    assert keeper.rejected_inputs == 4
    status = keeper.status()
    assert status.stale and 'old' in status.reason
    clock['t'] = 111.0
    assert keeper.note_input(111.0, np.array([0.0, 0.1]))
    assert not keeper.status().stale
    clock['t'] = 119.0                                                        # radar stopped
    assert keeper.status().stale


def test_window_command_json(capsys):
    code = cli.main(['window', '--sea-state', '3', '--seed', '2', '--at', '150', '--horizon', '5',
                     '--runs', '2', '--json'])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    for key in ('best_start_s', 'p_exceed_best', 'p_exceed_now', 'predictable_s', 'candidates'):
        assert key in out
    assert [c['start_s'] for c in out['candidates']] == [150.0, 155.0]
    assert 'sequence.winch_start_s=' in out['replay']


def test_window_command_rejects_bad_input(capsys):
    assert cli.main(['window', '--sea-state', '3', '--at', 'nan']) == 2
    assert 'at' in capsys.readouterr().err


def test_motion_source_follows_the_measured_motion_then_statistics():
    from rescue_craft_sim.vessel.fpso_motion import FpsoResponse
    from rescue_craft_sim.windows.launch_window import MotionForecast, record_grid_s
    from rescue_craft_sim.windows.motion_prediction import fit_motion_forecaster
    sea = sea_state_by_number(3)
    config = load_launch_config('conventional')
    rao = load_rao_table(config.fpso.rao_path())
    truth = realise_waves(sea, 6, config.waves)
    response = FpsoResponse(truth, rao)
    now = 600.0
    measured = response.motion(np.arange(0, 12001) * 0.05)
    forecast = MotionForecast(fit_motion_forecaster(measured, now), rao, sea, config.waves)
    settings = WindowSettings(horizon_s=5.0, ensemble_runs=2, ensemble_candidates=1)
    grid = record_grid_s(config, [now, now + 5.0], settings)
    motion, waves, known = forecast.inputs(grid, 0.0, now - 11.0, now + 60.0, None, 12345)
    assert not known and motion.time_s[0] < now - 11.0 and motion.time_s[-1] >= now + 135.0
    true = response.motion(grid)
    near = (grid >= now - 10.0) & (grid <= now + 3.0)     # the past and the first seconds
    roll_std = np.std(measured.displacement[2])
    assert np.max(np.abs(motion.displacement[2, near] - true.displacement[2, near])) < 0.1 * roll_std
    far = grid > now + forecast.forecaster.horizons_s['roll'] + settings.blend_s
    statistical = FpsoResponse(realise_waves(sea, 12345, config.waves), rao).motion(grid[far])
    np.testing.assert_allclose(motion.displacement[2, far], statistical.displacement[2], atol=1e-12)
    window = search_window(config, sea, forecast, now, load_limit_policy(), settings=settings,
                           nominal_seed=6)
    assert window.source == 'motion' and 0.0 < window.predictable_s < 60.0
    assert window.candidates[0].n_runs == 2


def test_planner_plans_from_scans_and_goes_stale_when_the_radar_stops():
    from rescue_craft_sim.windows.launch_window import WindowPlanner
    sea = sea_state_by_number(3)
    config = load_launch_config('conventional')
    truth = realise_waves(sea, 8, config.waves)
    radar = WaveRadar(truth, RadarSettings(), seed=8)
    clock = {'t': 0.0}
    planner = WindowPlanner(config, sea, lambda: clock['t'],
                            settings=WindowSettings(horizon_s=5.0, ensemble_runs=2, ensemble_candidates=1))
    for scan in radar.scans_between(0.0, 150.0):
        clock['t'] = scan.stamp_s
        assert planner.add_scan(scan)
    assert len(planner.scans) == 49                                  # the last 120 s
    bad = RadarScan(152.5, planner.scans[-1].range_m, np.full(planner.scans[-1].range_m.size, np.nan))
    assert not planner.add_scan(bad)
    window = planner.plan(150.0)
    planner.set_window(window)
    assert window.stamp_s == 150.0 and window.source == 'radar'
    clock['t'] = 151.0
    assert not planner.status().stale
    clock['t'] = 158.0                                               # 8 s without a valid scan
    assert planner.status().stale
    import pickle
    from rescue_craft_sim.windows.launch_window import plan_window
    snapshot = pickle.loads(pickle.dumps(planner.snapshot()))       # a snapshot can go to a worker
    assert plan_window(snapshot, 150.0).best_start_s == window.best_start_s


def test_an_early_search_says_how_many_radar_scans_it_lacks():
    # a planner that has seen 30 s of scans (the radar just started): a plain reason, not a
    # numpy reshape error from a fit with no component known over any launch
    from rescue_craft_sim.windows.launch_window import WindowPlanner
    from rescue_craft_sim.windows.wave_prediction import RadarHistoryError
    sea = sea_state_by_number(3)
    config = load_launch_config('conventional')
    radar = WaveRadar(realise_waves(sea, 2, config.waves), RadarSettings(), seed=2)
    clock = {'t': 0.0}
    planner = WindowPlanner(config, sea, lambda: clock['t'],
                            settings=WindowSettings(horizon_s=5.0, ensemble_runs=2, ensemble_candidates=0))
    assert planner.status().reason == 'STALE: no launch window computed yet'   # no scan yet
    for scan in radar.scans_between(100.0, 130.0):
        clock['t'] = scan.stamp_s
        planner.add_scan(scan)
    reason = 'not enough radar scans: have 13, need 49 for a 120 s history (one every 2.5 s)'
    assert planner.history_shortfall() == reason
    status = planner.status()
    assert status.stale and status.reason == f'STALE: {reason}'
    with pytest.raises(RadarHistoryError, match=r'^not enough radar scans: have 13, need 49'):
        planner.plan(130.0)
    for scan in radar.scans_between(132.5, 220.0):     # the history fills: 49 scans over 120 s
        planner.add_scan(scan)
    assert planner.history_shortfall() == ''
    # a NaN scan inside a full span is no reason to refuse; a gap at the old end is
    from rescue_craft_sim.windows.wave_prediction import check_radar_history
    scans = list(planner.scans)
    holed = scans[:10] + [RadarScan(scans[10].stamp_s, scans[10].range_m,
                                    np.full(scans[10].range_m.size, np.nan))] + scans[11:]
    check_radar_history(holed, 2.5, 120.0)
    with pytest.raises(RadarHistoryError, match='have 48, need 49'):
        check_radar_history(scans[1:], 2.5, 120.0)
