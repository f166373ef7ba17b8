"""Wave prediction from radar scans, predictable zones, statistical fallback, AR motion
prediction (MODEL.md §11)."""
from __future__ import annotations


import numpy as np
import pytest

from rescue_craft_sim.vessel.fpso_motion import FpsoResponse
from rescue_craft_sim.windows.motion_prediction import (MotionPredictionSettings, fit_ar,
                                                fit_motion_forecaster, load_motion_prediction_settings)
from rescue_craft_sim.vessel.rao import load_rao_table
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.windows.wave_prediction import (PredictionSettings, WaveForecast, fit_scans,
                                              load_prediction_settings, predicted_quantity,
                                              shifted_field)
from rescue_craft_sim.sea.wave_radar import RadarSettings, WaveRadar
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveField, realise_waves


def field_of(omega, amplitude, phase) -> WaveField:
    w = np.asarray(omega, dtype=float)
    return WaveField(w, w**2 / GRAVITY_M_S2, np.asarray(amplitude, dtype=float),
                     np.asarray(phase, dtype=float), 0.01)


@pytest.fixture(scope='module')
def rao():
    return load_rao_table()


def nrmse(prediction, truth) -> float:
    return float(np.sqrt(np.mean((prediction - truth) ** 2)) / np.sqrt(np.mean(truth**2)))


def test_shipped_settings():
    assert load_prediction_settings() == PredictionSettings()
    assert load_motion_prediction_settings() == MotionPredictionSettings()


def test_two_component_sea_is_predicted_at_the_fpso_within_5_percent_in_the_zone():
    truth = field_of([0.63, 0.91], [0.5, 0.3], [0.4, 2.0])       # off the fit grid
    radar = RadarSettings()                                       # with the default 10 % noise
    fit = fit_scans(WaveRadar(truth, radar, seed=5).history(300.0, 120.0), radar)
    zone = fit.zone('wave')
    assert zone.start_s < 0.0 < 90.0 < zone.end_s                 # now and the horizon inside
    tau = np.arange(0.0, 90.0, 0.25)                              # the window search's horizon
    t = fit.fit_time_s + tau
    assert nrmse(fit.field.elevation(0.0, t), truth.elevation(0.0, t)) < 0.05


def test_zone_shrinks_with_range_and_outside_it_prediction_falls_back_to_statistics(rao):
    sea = sea_state_by_number(4)
    truth = realise_waves(sea, 2)
    radar = RadarSettings()
    scans = WaveRadar(truth, radar, seed=2).history(400.0, 120.0)
    full = fit_scans(scans, radar)
    short = fit_scans(scans, radar, range_m=700.0)
    for quantity in ('wave', 'roll', 'nock'):
        z_full, z_short = full.zone(quantity, rao), short.zone(quantity, rao)
        assert z_short.end_s < z_full.end_s
        assert z_full.end_s == pytest.approx(2 * 1500.0 * z_full.omega_low_rad_s / GRAVITY_M_S2)
        assert z_full.start_s == pytest.approx(2 * 200.0 * z_full.omega_high_rad_s / GRAVITY_M_S2 - 120.0)
    z = short.zone('nock', rao)
    t = short.fit_time_s + np.array([0.0, 0.5 * z.end_s, z.end_s + 5.0, z.end_s + 60.0])
    out = short.predict('nock', t, rao)
    assert out['inside'].tolist() == [True, True, False, False]
    assert np.all(out['value'][2:] == 0.0)                       # the mean, outside the zone
    expected_std = np.std(predicted_quantity(truth, 'nock', np.arange(0, 3600, 0.5), rao))
    assert out['std'][3] == pytest.approx(expected_std, rel=0.25)
    assert out['value'][1] != 0.0


def test_single_scan_zone_starts_70_to_80_s_ahead_in_sea_state_4():
    truth = realise_waves(sea_state_by_number(4), 3)
    radar = RadarSettings()
    fit = fit_scans(WaveRadar(truth, radar, seed=3).history(400.0, 0.0), radar,
                    PredictionSettings(history_s=0.0))
    assert fit.n_scans == 1 and fit.history_s == 0.0
    assert 60.0 < fit.zone('wave').start_s < 85.0                # MODEL.md §11: some 70-80 s


def test_perfect_forecast_and_shifted_field():
    truth = realise_waves(sea_state_by_number(3), 4)
    perfect = WaveForecast.perfect_from(truth, 100.0)
    assert perfect.zone('wave').contains(1e6) and perfect.known_mask(-1e5, 1e5).all()
    later = shifted_field(truth, 35.0)
    t = np.arange(0.0, 20.0, 0.5)
    np.testing.assert_allclose(later.elevation(0.0, t), truth.elevation(0.0, t + 35.0), atol=1e-9)


def test_fit_error_draws_scatter_around_the_fit():
    truth = field_of([0.7], [1.0], [0.0])
    radar = RadarSettings()
    fit = fit_scans(WaveRadar(truth, radar, seed=1).history(300.0, 120.0), radar)
    rng = np.random.default_rng(0)
    t = fit.fit_time_s + np.arange(0.0, 60.0, 0.5)
    draws = np.array([fit.perturbed(rng).elevation(0.0, t) for _ in range(20)])
    spread = np.std(draws - fit.field.elevation(0.0, t), axis=0).mean()
    assert 0.0 < spread < 0.05                                    # m, for a 1 m wave, 10 % noise


def test_ar_model_recovers_an_ar2_process():
    rng = np.random.default_rng(1)
    x = np.zeros(4000)
    for i in range(2, x.size):
        x[i] = 1.6 * x[i - 1] - 0.8 * x[i - 2] + rng.normal()
    model = fit_ar(x, 1.0, 10)
    assert model.coefficients[:2] == pytest.approx([1.6, -0.8], abs=0.05)
    assert model.innovation_std == pytest.approx(1.0, rel=0.05)


def test_motion_only_horizon_is_estimated_on_held_out_data(rao):
    truth = realise_waves(sea_state_by_number(3), 7)
    motion = FpsoResponse(truth, rao).motion(np.arange(0.0, 600.0 + 1e-9, 0.05))
    forecaster = fit_motion_forecaster(motion)
    for name in ('sway', 'heave', 'roll'):
        h = forecaster.horizons_s[name]
        assert 2.0 <= h < 60.0                       # seconds ahead, not minutes
        skill = forecaster.skill[name]
        at = int(np.argmin(np.abs(skill['lead_s'] - h)))
        assert skill['correlation'][at] >= 0.8 > skill['correlation'][at + 1]
    assert forecaster.horizons_s['roll'] >= forecaster.horizons_s['sway']   # roll: narrow band
    # the forecast from "now" tracks the truth inside the roll horizon
    steps = int(forecaster.horizons_s['roll'] / forecaster.settings.step_s)
    mean = forecaster.forecast(steps)[2]
    future = FpsoResponse(truth, rao).motion(600.0 + 0.5 * np.arange(1, steps + 1)).displacement[2]
    assert np.corrcoef(mean, future)[0, 1] > 0.8
