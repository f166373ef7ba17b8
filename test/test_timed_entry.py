"""Timed water entry (MODEL.md §11, an option): hold above the water, enter at a chosen time.

Physics: the hold height's σ (keel relative to the wave surface) from the spectrum and RAOs
matches the time-domain kinematics of one long realisation; in a calm the keel holds at
the hold height and enters the water at the chosen time; in sea state 5 a hold at 3 σ keeps
the keel out of the water for a 30 s hold where a fixed 2 m hold does not; off (the
default) every result is bit-identical; a perfect prediction's timed window replays to its
nominal peaks.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.vessel.fpso_motion import FpsoResponse, body_point_kinematics
from rescue_craft_sim.windows.launch_window import RadarForecast, WindowSettings, search_window
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.vessel.rao import load_rao_table
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number
from rescue_craft_sim.craft.simulation import load_launch_config, simulate_launch
from rescue_craft_sim.craft.timed_entry import (descent_time_s, entry_plan, keel_relative_sigma_m,
                                          suspension_body_point_m)
from rescue_craft_sim.windows.wave_prediction import WaveForecast
from rescue_craft_sim.sea.waves import realise_waves

CALM = SeaState(hs_m=0.0, tp_s=8.0, wind_mean_kn=0.0, wind_std_kn=0.0)
START_S = 600.0          # a launch in the running sea (beyond the ramp)


def timed(design='conventional', **sequence):
    return load_launch_config(design, overrides={'sequence': {'timed_entry': True, 'winch_start_s': START_S,
                                                              **sequence}})


def hold_mask(series):
    """Samples while the winch is stopped at the hold (lowering phase, after the start)."""
    return (series['phase'] == 1) & (np.abs(series['winch_speed_m_s']) < 1e-4) \
        & (series['time_s'] > START_S + 1.0) & (series['winch_payout_m'] > 1.0)


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_sigma_from_the_spectrum_matches_the_kinematics_of_a_long_record(design):
    # keel relative to the wave below it = suspension point's vertical motion (exact
    # kinematics, finite roll) minus the wave elevation at its y: 3 h of sea state 5
    config = load_launch_config(design)
    sea = sea_state_by_number(5)
    rao = load_rao_table(config.fpso.rao_path())
    sigma = keel_relative_sigma_m(config, sea, rao)
    waves = realise_waves(sea, 3, config.waves)
    t = np.arange(0.0, 10800.0, 0.5)
    point = suspension_body_point_m(config)
    z = body_point_kinematics(FpsoResponse(waves, rao).motion(t), point, config.fpso.cog_z_m).position_m[1]
    relative = z - waves.elevation(point[0], t)
    # sampling error of a 3 h record's std is ~2-3 %; the roll linearisation is far smaller
    assert np.std(relative) == pytest.approx(sigma, rel=0.06)
    assert 0.9 < sigma < 1.5          # MODEL.md §11: "in sea state 5 that σ is ~1.2 m"
    assert keel_relative_sigma_m(config, CALM) == 0.0


def test_in_a_calm_the_keel_holds_at_the_hold_height_and_enters_at_the_chosen_time():
    config = timed(hold_height_m=2.0, entry_time_s=660.0)
    result = simulate_launch(config, CALM, 1, output_rate_hz=20.0)
    assert result.peaks.status == 'released'
    entry_s = START_S + result.peaks.time_to_water_s
    assert entry_s == pytest.approx(660.0, abs=0.02)             # a few integration steps
    s = result.series
    hold = hold_mask(s)
    assert hold.sum() * 0.05 > 20.0                              # a real hold: > 20 s at rest
    steady = hold & (s['time_s'] > s['time_s'][hold][0] + 5.0)   # after the braking bounce
    assert np.max(np.abs(s['keel_above_water_m'][steady] - 2.0)) < 0.03
    plan = entry_plan(config, CALM, START_S, 660.0)
    assert s['time_s'][hold][-1] == pytest.approx(plan.resume_s, abs=0.06)
    assert plan.resume_s == pytest.approx(660.0 - descent_time_s(config, 2.0))


def test_the_concept_holds_below_its_boom_tip_too():
    config = timed('concept', hold_height_m=1.5, entry_time_s=720.0)
    result = simulate_launch(config, CALM, 1, output_rate_hz=20.0)
    assert START_S + result.peaks.time_to_water_s == pytest.approx(720.0, abs=0.05)
    hold = hold_mask(result.series)
    assert hold.sum() * 0.05 > 10.0
    assert np.all(result.series['keel_above_water_m'][hold] > 1.3)


def test_a_hold_at_three_sigma_clears_the_waves_where_a_fixed_two_metres_does_not():
    # sea state 5 (σ ≈ 1.2 m): a 30 s hold; MODEL.md §11: a fixed 2 m "would touch the water
    # about two times in three during a 30 s hold"
    sea = sea_state_by_number(5)
    designed, fixed, plans = [], [], {}
    for seed in range(1, 7):
        for height, sink in ((0.0, designed), (2.0, fixed)):
            config = timed(hold_height_m=height, hold_s=30.0)
            plan = plans[height] = entry_plan(config, sea, START_S)
            result = simulate_launch(config, sea, seed, output_rate_hz=20.0)
            s = result.series
            during = (s['time_s'] >= plan.hold_reached_s) & (s['time_s'] <= plan.resume_s)
            touched = START_S + result.peaks.time_to_water_s < plan.resume_s
            sink.append((touched, float(np.min(s['keel_above_water_m'][during]))))
    assert plans[0.0].hold_height_m == pytest.approx(3.0 * keel_relative_sigma_m(config, sea), rel=1e-9)
    assert plans[0.0].resume_s - plans[0.0].hold_reached_s == pytest.approx(30.0)
    assert not any(touched for touched, _ in designed)            # the 3 σ design case
    assert all(clearance > 0.0 for _, clearance in designed)
    assert sum(touched for touched, _ in fixed) >= 2              # 2 m is not enough here


def test_off_by_default_and_bit_identical():
    config = load_launch_config('conventional')
    assert config.sequence.timed_entry is False
    sea = sea_state_by_number(4)
    base = simulate_launch(config, sea, 5).peaks
    # the hold settings do nothing while the option is off
    other = simulate_launch(config.with_overrides({'sequence': {'hold_height_m': 3.0, 'entry_time_s': 90.0,
                                                                'hold_s': 5.0}}), sea, 5).peaks
    assert base.to_dict() == other.to_dict()
    with pytest.raises(ValueError, match='timed_entry'):
        from rescue_craft_sim.craft.simulation import simulate_ensemble
        simulate_ensemble(config, sea, [1], entry_times_s=[100.0])


def test_a_perfect_prediction_of_a_timed_window_replays_to_its_nominal_peaks():
    sea = sea_state_by_number(3)
    seed = 4
    config = load_launch_config('conventional')
    rao = load_rao_table(config.fpso.rao_path())
    now = 300.0
    forecast = RadarForecast(WaveForecast.perfect_from(realise_waves(sea, seed, config.waves), now), rao, sea,
                             config.waves, config.fpso)
    settings = WindowSettings(horizon_s=10.0, candidate_step_s=5.0, ensemble_runs=2, ensemble_candidates=1,
                              timed_entry=True)
    window = search_window(config, sea, forecast, now, load_limit_policy(), settings=settings, nominal_seed=seed)
    assert window.best_start_s == now and window.best_entry_s is not None
    entries = [c.entry_s for c in window.candidates]
    assert entries[1] - entries[0] == pytest.approx(5.0) and len(entries) == 3
    assert window.hold_height_m == pytest.approx(3.0 * keel_relative_sigma_m(config, sea, rao))
    assert window.message.startswith(('launch now, hold, enter the water in', 'no window'))
    for candidate in window.candidates:
        replay = simulate_launch(timed(entry_time_s=candidate.entry_s, winch_start_s=now), sea, seed).peaks
        assert replay.status == candidate.nominal.status
        # the entry happens where it was planned (± the wave at the craft, < 0.6 m here)
        assert now + replay.time_to_water_s == pytest.approx(candidate.entry_s, abs=1.0)
        for name in ('time_to_water_s', 'launch_accel_y_max_g', 'splash_accel_y_max_g',
                     'splash_accel_z_up_max_g', 'wire_tension_max_n', 'hull_clearance_min_m'):
            assert getattr(replay, name) == pytest.approx(getattr(candidate.nominal, name), rel=1e-6, abs=1e-9)


def test_the_commands_expose_it(capsys):
    assert cli.main(['window', '--sea-state', '3', '--seed', '2', '--at', '150', '--horizon', '5',
                     '--runs', '2', '--timed-entry', '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['timed_entry'] is True and out['best_entry_s'] > 150.0 and out['hold_height_m'] > 0.0
    assert 'sequence.timed_entry=true' in out['replay'] and 'sequence.entry_time_s=' in out['replay']
    assert cli.main(['simulate', '--sea-state', '3', '--seed', '2', '--json', '--set', 'sequence.timed_entry=true',
                     '--set', 'sequence.winch_start_s=600', '--set', 'sequence.entry_time_s=660']) == 0
    peaks = json.loads(capsys.readouterr().out)
    found = peaks.get('time_to_water_s', peaks.get('peaks', {}).get('time_to_water_s'))
    assert math.isfinite(found) and abs(600.0 + found - 660.0) < 1.0


def test_a_wave_that_reaches_the_keel_during_the_hold_starts_the_pay_out_at_once():
    # a 1.5 m hold in sea state 5 (sigma 1.17 m): a crest reaches the keel of seed 3 on the
    # stopped winch, long before the planned entry. The winch must pay out again at once and
    # on until the craft floats; held on the stopped winch it was lifted and dropped by the
    # waves until the release timed out 30 s later.
    config = timed(hold_height_m=1.5, entry_time_s=720.0)
    result = simulate_launch(config, sea_state_by_number(5), 3, output_rate_hz=20.0)
    contact_s = START_S + result.peaks.time_to_water_s
    plan = entry_plan(config, sea_state_by_number(5), START_S, 720.0)
    assert contact_s < plan.resume_s - 30.0                      # a wet hold, long before the entry
    s = result.series
    before = (s['time_s'] > contact_s - 1.0) & (s['time_s'] < contact_s)
    assert np.max(np.abs(s['winch_speed_m_s'][before])) < 1e-3  # the winch was stopped at the hold
    after = (s['time_s'] > contact_s) & (s['time_s'] <= contact_s + config.winch.payout_after_contact_s)
    assert np.max(s['winch_speed_m_s'][after]) > 0.25            # paying out (0.1 m/s² ramp)
    assert result.peaks.status == 'released' and not result.peaks.release_timed_out
    assert result.peaks.release_time_s - result.peaks.time_to_water_s < 10.0
