"""The radar in two dimensions (MODEL.md §12.6, §12.8): the polar scan, the directional fit,
zones per direction, systems outside the sector. Pure core, no DDS."""
from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.wave_radar import (RadarSettings, SeaDirection, WaveRadar, load_radar_settings,
                                             system_directions, uses_polar_scan)
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveField, WaveSettings, realise_waves
from rescue_craft_sim.windows.directional_fit import (direction_grid_deg, polar_forecast,
                                                      system_coverage, uncovered_components)
from rescue_craft_sim.windows.wave_prediction import PredictionSettings, fit_scans, load_prediction_settings

SEA = sea_state_by_number('3')
POLAR = RadarSettings(scan='polar')


def wave_correlation(forecast, truth, leads_s=(0.0, 60.0)) -> float:
    """Correlation of the predicted and true wave at the FPSO CoG over the leads inside the zone."""
    tau = np.arange(leads_s[0], leads_s[1], 0.5)
    tau = tau[forecast.zone('wave').contains(tau)]
    t = forecast.fit_time_s + tau
    return float(np.corrcoef(forecast.field.elevation(0.0, t), truth.elevation(0.0, t))[0, 1])


def test_shipped_settings():
    assert load_radar_settings() == RadarSettings()
    assert load_prediction_settings() == PredictionSettings()


def test_polar_geometry_and_the_v4_line():
    """61 azimuths ±60° every 2°; the full circle once; the ray along a long-crested sea's
    direction is the v4 line scan; auto keeps the line for a v4 sea."""
    assert RadarSettings().azimuths_deg(90.0).tolist() == list(np.arange(30.0, 151.0, 2.0))
    circle = RadarSettings(sector_half_width_deg=180.0).azimuths_deg(0.0)
    assert circle.size == 180 and circle[0] == -180.0 and circle[-1] == 178.0
    truth = realise_waves(SEA, 3)
    radar = WaveRadar(truth, RadarSettings(noise_fraction=0.0), seed=3)
    polar = radar.polar_scan(40, 90.0)
    assert polar.elevation_m.shape == (61, radar.settings.ranges_m.size)
    np.testing.assert_allclose(polar.line().elevation_m, radar.scan(40).elevation_m, atol=1e-9)
    # the ray at 30° off a beam sea sees its waves stretched by 1/cos 30°
    head = WaveRadar(dataclasses.replace(truth, direction_deg=np.full(truth.omega_rad_s.size, 60.0)),
                     RadarSettings(noise_fraction=0.0), seed=3)
    np.testing.assert_allclose(head.polar_scan(40, 90.0).line(60.0).elevation_m, polar.line().elevation_m,
                               atol=1e-9)
    v4 = system_directions(SEA, WaveSettings())
    assert not uses_polar_scan(RadarSettings(), v4)
    assert uses_polar_scan(RadarSettings(), system_directions(SEA, WaveSettings(spreading_n=4.0)))
    assert uses_polar_scan(RadarSettings(), system_directions(SEA, WaveSettings(swell_hs_m=1.0,
                                                                                swell_spreading_n=None,
                                                                                swell_direction_deg=120.0)))


def test_direction_grid_spans_the_spreading_inside_the_sector():
    wind = SeaDirection('wind sea', 1.0, 90.0, 4.0)
    assert direction_grid_deg([wind], 90.0, 60.0, 10.0).tolist() == list(np.arange(40.0, 141.0, 10.0))
    narrow = SeaDirection('swell', 1.0, 90.0, 10.0)   # cos^10: its central 99 % within ±43°
    assert direction_grid_deg([narrow], 90.0, 60.0, 10.0).tolist() == list(np.arange(50.0, 131.0, 10.0))
    outside = SeaDirection('swell', 1.0, 250.0, None)
    assert direction_grid_deg([wind, outside], 90.0, 60.0, 10.0).size == 11


def test_long_crested_sea_recovered_as_in_v4():
    """A long-crested beam sea scanned in polar and fitted on a spread direction grid (the fit
    told n = 4): its variance lands in the 90° bin and the wave at the FPSO is predicted as
    nearly as well as v4's line fit predicts it (measured on seed 5: 93 % of the variance in the
    90° bin; correlation 0.92 against the line fit's 0.97, the directional fit's frequency
    step being 2.5 times coarser)."""
    truth = realise_waves(SEA, 5)
    radar = WaveRadar(truth, POLAR, seed=5)
    scans = radar.polar_history(600.0, 120.0, 90.0)
    fit = polar_forecast(scans, POLAR, SEA, PredictionSettings(), WaveSettings(spreading_n=4.0))
    variance = fit.field.amplitude_m**2
    assert np.sum(variance[fit.field.direction_deg == 90.0]) / np.sum(variance) > 0.85
    line = fit_scans(radar.history(600.0, 120.0), POLAR)
    assert wave_correlation(line, truth) > 0.95
    assert wave_correlation(fit, truth) > 0.85
    assert wave_correlation(fit, truth) > wave_correlation(line, truth) - 0.1


def test_short_crested_sea_on_the_grid_is_recovered_and_the_line_fit_is_not():
    """A short-crested sea whose components come from the fit's direction bins: the directional
    fit predicts its wave at the FPSO (measured 0.95), the long-crested fit of the same scans
    cannot (measured 0.56)."""
    sea_settings = WaveSettings(spreading_n=4.0)
    truth = realise_waves(SEA, 2, sea_settings)
    on_grid = dataclasses.replace(truth, direction_deg=90.0 + 10.0 * np.clip(
        np.round((truth.direction_deg - 90.0) / 10.0), -5, 5))
    scans = WaveRadar(on_grid, POLAR, seed=2).polar_history(600.0, 120.0, 90.0)
    directional = polar_forecast(scans, POLAR, SEA, PredictionSettings(), sea_settings)
    long_crested = polar_forecast(scans, POLAR, SEA, PredictionSettings(fit='long-crested'), sea_settings)
    assert wave_correlation(directional, on_grid) > 0.85
    assert wave_correlation(long_crested, on_grid) < wave_correlation(directional, on_grid) - 0.25


def test_short_crested_sea_n4_stated_correlation():
    """cos^4 spreading, the realised directions as drawn (seeds 1 and 2 pooled): the wave at the
    FPSO over the first 60 s inside the zone correlates with the truth at 0.56 with the
    directional fit, 0.22 with the long-crested fit (measured; scripts/radar_2d_report.py
    gives it against lead over more seeds)."""
    sea_settings = WaveSettings(spreading_n=4.0)
    pooled = {'directional': ([], []), 'long-crested': ([], [])}
    for seed in (1, 2):
        truth = realise_waves(SEA, seed, sea_settings)
        scans = WaveRadar(truth, POLAR, seed=seed).polar_history(600.0, 120.0, 90.0)
        for fit, (pred, true) in pooled.items():
            forecast = polar_forecast(scans, POLAR, SEA, PredictionSettings(fit=fit), sea_settings)
            tau = np.arange(0.0, 60.0, 0.5)
            tau = tau[forecast.zone('wave').contains(tau)]
            pred.append(forecast.field.elevation(0.0, 600.0 + tau))
            true.append(truth.elevation(0.0, 600.0 + tau))
    corr = {fit: float(np.corrcoef(np.concatenate(p), np.concatenate(t))[0, 1]) for fit, (p, t) in pooled.items()}
    assert corr['directional'] > 0.45
    assert corr['long-crested'] < corr['directional'] - 0.15


def test_swell_from_outside_the_sector_is_not_predictable():
    wind = SeaDirection('wind sea', 1.0, 90.0, 4.0)
    outside = SeaDirection('swell', 0.6, 250.0, 10.0)
    inside = SeaDirection('swell', 0.6, 110.0, 10.0)
    reasons = system_coverage([wind, outside], 90.0, 60.0)
    assert reasons[0] is None
    assert reasons[1] is not None and 'swell' in reasons[1] and 'not predictable' in reasons[1]
    assert system_coverage([wind, inside], 90.0, 60.0) == [None, None]
    assert system_coverage([wind, outside], 90.0, 180.0) == [None, None]   # the full circle sees it
    # a window's members draw that swell from statistics: every one of its components is uncovered
    settings = WaveSettings(spreading_n=4.0, swell_hs_m=0.6, swell_direction_deg=250.0)
    realisation = realise_waves(SEA, 4, settings)
    n = settings.n_components
    forecast = dataclasses.replace(_dummy_forecast(), sector_deg=(90.0, 60.0),
                                   direction_bins_deg=np.arange(40.0, 141.0, 10.0), direction_step_deg=10.0)
    uncovered = uncovered_components(forecast, realisation, SEA, settings)
    assert np.all(uncovered[n:])
    wind_dirs = realisation.direction_deg[:n]
    assert np.array_equal(uncovered[:n], np.abs(wind_dirs - 90.0) > 55.0 + 1e-9)


def _dummy_forecast():
    from rescue_craft_sim.windows.wave_prediction import WaveForecast
    w = np.array([1.0])
    return WaveForecast(WaveField(w, w**2 / GRAVITY_M_S2, w, w * 0, 0.01), 0.0, 200.0, 1500.0, 120.0)


def test_window_forecast_with_a_swell_from_another_direction():
    """The window command's forecast in a short-crested sea with a swell from the far side:
    polar scans, the directional fit through the six-DoF table, the swell named not predictable."""
    from rescue_craft_sim.cli.commands.window import build_forecast
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.vessel.rao import DirectionalRaoTable
    config = load_launch_config('conventional', None, {'waves': {
        'spreading_n': 4.0, 'swell_hs_m': 0.5, 'swell_tp_s': 12.0, 'swell_direction_deg': 270.0}})
    args = argparse.Namespace(seed=2, at=600.0, source='radar', range=None, fit=None)
    forecast, info = build_forecast(args, SEA, config, config.rao)
    assert info['scan'] == 'polar' and info['fit'] == 'directional'
    assert info['sector_deg'] == [30.0, 150.0]
    assert len(info['not_predictable']) == 1 and info['not_predictable'][0].startswith('swell')
    assert isinstance(forecast.rao, DirectionalRaoTable)
    zones = forecast.zones()
    assert zones['wave'].start_s < 0.0 < zones['wave'].end_s


def test_zone_is_the_intersection_over_the_bins_holding_the_variance():
    """Two direction bins with their own bands: the zone is the intersection of their zones; a
    third bin with 5 % of the variance (outside the 90 %) does not shorten it."""
    from rescue_craft_sim.windows.wave_prediction import WaveForecast
    omega = np.array([0.6, 0.8, 1.0, 1.2, 1.4, 0.3])
    amplitude = np.sqrt([1.0, 1.0, 0.0, 1.0, 1.0, 0.2])
    direction = np.array([80.0, 80.0, 90.0, 90.0, 90.0, 100.0])
    field = WaveField(omega, omega**2 / GRAVITY_M_S2, amplitude, np.zeros(6), 0.2, direction)
    forecast = WaveForecast(field, 0.0, 200.0, 1500.0, 120.0, zone_variance_fraction=0.9,
                            direction_bins_deg=np.array([80.0, 90.0, 100.0]), sector_deg=(90.0, 60.0),
                            direction_step_deg=10.0)
    zone = forecast.zone('wave')
    lone = {b: dataclasses.replace(forecast, field=WaveField(
        omega[direction == b], omega[direction == b]**2 / GRAVITY_M_S2, amplitude[direction == b],
        np.zeros(int(np.sum(direction == b))), 0.2), direction_bins_deg=None).zone('wave') for b in (80.0, 90.0)}
    assert zone.start_s == max(z.start_s for z in lone.values())
    assert zone.end_s == min(z.end_s for z in lone.values())
    assert zone.end_s > 2.0 * 1500.0 * 0.3 / GRAVITY_M_S2   # the 100° bin's long wave left out
