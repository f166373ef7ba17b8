"""The directional fit's model of its own error, drawn by the window's ensemble members
(MODEL.md §12.6, windows/directional_fit.py FitEstimator): the fit of a sea the radar could
see, subtracted from that sea. Pure core, no DDS."""
from __future__ import annotations

import dataclasses
import functools

import numpy as np

from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.wave_radar import RadarSettings, WaveRadar
from rescue_craft_sim.sea.waves import WaveField, WaveSettings, realise_waves
from rescue_craft_sim.windows.directional_fit import polar_forecast
from rescue_craft_sim.windows.wave_prediction import PredictionSettings, WaveForecast, combine_fields, fit_scans

SEA = sea_state_by_number('3')
POLAR = RadarSettings(scan='polar')
SHORT_CRESTED = WaveSettings(spreading_n=4.0)
TAU_S = np.arange(0.0, 60.0, 0.5)


def rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(values))))


def wave_at_fpso(field: WaveField) -> np.ndarray:
    return field.elevation(0.0, 600.0 + TAU_S)


@functools.lru_cache(maxsize=None)
def scans_and_truth(seed: int, spreading_n: float | None):
    truth = realise_waves(SEA, seed, WaveSettings(spreading_n=spreading_n))
    return WaveRadar(truth, POLAR, seed=seed).polar_history(600.0, 120.0, 90.0), truth


@functools.lru_cache(maxsize=None)
def forecast_of(seed: int, spreading_n: float | None = 4.0, step_deg: float = 10.0) -> WaveForecast:
    scans, _ = scans_and_truth(seed, spreading_n)
    return polar_forecast(scans, POLAR, SEA, PredictionSettings(direction_step_deg=step_deg),
                          WaveSettings(spreading_n=spreading_n))


def member(forecast: WaveForecast, sea: WaveField, rng_seed: int) -> WaveField:
    """One ensemble member's field as the window draws it (zone not applied)."""
    assert forecast.member_error is not None
    corrected = forecast.member_error.member_field(forecast.field, sea, np.random.default_rng(rng_seed))
    return combine_fields([corrected, sea])


def member_spread_m(forecast: WaveForecast, spreading_n: float | None, draws: int = 10) -> float:
    """RMS over 0-60 s of the members' std of the wave at the FPSO (the same seas for every fit)."""
    seas = [realise_waves(SEA, 100 + m, WaveSettings(spreading_n=spreading_n)) for m in range(draws)]
    return rms(np.std([wave_at_fpso(member(forecast, s, m)) for m, s in enumerate(seas)], axis=0))


def forecast_error_m(forecast: WaveForecast, seed: int, spreading_n: float | None = 4.0) -> float:
    return rms(wave_at_fpso(forecast.field) - wave_at_fpso(scans_and_truth(seed, spreading_n)[1]))


def test_error_of_a_sea_grows_with_its_offset_from_the_bins():
    """The fit's error on one sea (its every component moved onto the nearest 10° bin, then
    off it by δ): smallest on the bins, growing with δ as the phase error k r sin(α - θ) δ
    over the aperture grows (measured, ÷ the sea's std: 0.38 on the bins (the frequency grid,
    the prior's shrinkage), 0.68 at 1°, 0.88 at 2.5°, 0.98 at 5°: half a bin off, a wave is
    lost to the fit altogether)."""
    forecast = forecast_of(2)
    sea = realise_waves(SEA, 7, SHORT_CRESTED)
    on_bins = 90.0 + 10.0 * np.clip(np.round((sea.direction_deg - 90.0) / 10.0), -5, 5)
    std = rms(wave_at_fpso(sea))
    errors = []
    for offset_deg in (0.0, 1.0, 2.5, 5.0):
        moved = dataclasses.replace(sea, direction_deg=on_bins + offset_deg)
        errors.append(rms(wave_at_fpso(member(forecast, moved, 1)) - wave_at_fpso(forecast.field)) / std)
    assert errors == sorted(errors)
    assert errors[0] < 0.5
    assert errors[-1] > 2.0 * errors[0]


def test_members_spread_as_the_forecast_errs_and_more_with_wider_bins():
    """cos^4, seed 2: the members' spread of the wave at the FPSO is the size of the forecast's
    real error (measured 0.17 m against 0.18 m with 10° bins, 0.19 m against 0.22 m with 20°),
    grows with the bin width as the error does, and is about twice the least-squares
    covariance's (0.09 m, the draws before the fit's own error model)."""
    ten, twenty = forecast_of(2), forecast_of(2, step_deg=20.0)
    spread_ten, spread_twenty = member_spread_m(ten, 4.0), member_spread_m(twenty, 4.0)
    error_ten, error_twenty = forecast_error_m(ten, 2), forecast_error_m(twenty, 2)
    assert spread_twenty > spread_ten and error_twenty > error_ten
    assert 0.75 < spread_ten / error_ten < 1.33
    assert 0.75 < spread_twenty / error_twenty < 1.33
    rng = np.random.default_rng(3)
    covariance = rms(np.std([wave_at_fpso(ten.perturbed(rng)) for _ in range(10)], axis=0))
    assert covariance < 0.6 * spread_ten


def test_long_crested_sea_on_its_bin_spreads_little_and_the_line_fit_is_unchanged():
    """A long-crested beam sea: the directional fit has the one 90° bin and every component
    of a random sea lies on it, so the members spread little (measured 0.07 m against its
    error 0.07 m; cos^4: 0.17 m). The line fit (v4) and the long-crested fit of polar scans
    keep their covariance draws: no model of their own."""
    forecast = forecast_of(2, None)
    assert forecast.direction_bins_deg.tolist() == [90.0]
    spread = member_spread_m(forecast, None)
    assert spread < 0.5 * member_spread_m(forecast_of(2), 4.0)
    assert 0.5 < spread / forecast_error_m(forecast, 2, None) < 2.0
    scans, truth = scans_and_truth(2, None)
    assert fit_scans([s.line() for s in scans], POLAR).member_error is None
    long_crested = polar_forecast(scans, POLAR, SEA, PredictionSettings(fit='long-crested'), WaveSettings())
    assert long_crested.member_error is None and long_crested.covariance_factor is not None
