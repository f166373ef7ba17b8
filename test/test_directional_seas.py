"""Directional seas (MODEL.md §12.1-12.5, checks of §12.8): wave systems with spreading, the
six-DoF FPSO motion at the davit station, the hull's near field at the craft, the wind's
direction and the lee; and v4 as their special case, bit for bit."""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.dynamics.equations import wave_at, wave_cache_size
from rescue_craft_sim.craft.dynamics.statics import parameter_vector
from rescue_craft_sim.craft.simulation import craft_waves, load_launch_config, simulate_ensemble, simulate_launch
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.spectra import spectrum_of
from rescue_craft_sim.sea.waves import (GRAVITY_M_S2, WaveField, WaveSettings, realise_waves, spreading_density,
                                        spreading_quantile)
from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.settings.seeding import rng_streams
from rescue_craft_sim.vessel.fpso_motion import FpsoGeometry, FpsoResponse, fpso_rao_for
from rescue_craft_sim.vessel.rao import DirectionalRaoTable, RaoTable, load_directional_rao_table, load_rao_table

SEA5 = sea_state_by_number(5)
V4_EXPLICIT = {'waves': {'direction_deg': 90.0, 'spreading_n': None, 'swell_hs_m': 0.0, 'near_field': 'incident',
                         'wind_direction_deg': 90.0},
               'fpso': {'rao_file': 'rao/generic_fpso_beam_seas.rao'}}


def _same(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a):
        return math.isnan(b)
    return a == b


# --- v4 as the special case ------------------------------------------------------------

def test_a_long_crested_beam_sea_is_the_v4_realisation_bit_for_bit() -> None:
    """MODEL.md §12.2: v4's draws (bin offsets, then phases, from the 'waves' stream) and
    v4's kernel arrays: k_y = k, the velocity projection 1.0, the station's x-phase nothing."""
    settings = WaveSettings()
    waves = realise_waves(SEA5, 7, settings)
    rng = rng_streams(7)['waves']
    n = settings.n_components
    offsets = rng.uniform(0.0, 1.0, n)
    phases = rng.uniform(0.0, 2.0 * math.pi, n)
    np.testing.assert_array_equal(waves.phase_rad, phases)
    assert np.all(np.diff(waves.omega_rad_s) > 0) and offsets.size == n
    assert waves.is_beam and np.all(waves.direction_deg == 90.0)
    kernel = craft_waves(load_launch_config('conventional'), [waves])[0]
    np.testing.assert_array_equal(kernel.phase_rad, waves.phase_rad)
    np.testing.assert_array_equal(kernel.k_table[:n], waves.wavenumber_rad_m)
    np.testing.assert_array_equal(kernel.k_table[n:], np.ones(n))
    assert kernel.elevation_bound_m == waves.max_elevation_bound_m
    assert isinstance(fpso_rao_for(FpsoGeometry(), waves), RaoTable)   # the v4 beam table drives it


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_v4_settings_named_explicitly_give_the_default_peaks_bit_for_bit(design: str) -> None:
    """The defaults are v4's case (docs/directional_seas.md); naming every v5 setting at its v4
    value (the wind's direction too: it goes through the lee factor) changes no bit."""
    seeds = list(range(4))
    default = simulate_ensemble(load_launch_config(design), SEA5, seeds)
    explicit = simulate_ensemble(load_launch_config(design, overrides=V4_EXPLICIT), SEA5, seeds)
    for a, b in zip(default, explicit):
        da, db = a.to_dict(), b.to_dict()
        assert not [k for k in da if not _same(da[k], db[k])], a.seed


def test_the_six_dof_table_at_90_deg_drives_the_fpso_as_the_beam_table_does() -> None:
    """The 90° column of the six-DoF table against the beam table (one BEM run, one roll
    tuning): the planar motion at the station within 1 % rms; pitch and yaw vanish in beam
    seas on the fore-aft symmetric box, so the station moves as the CoG section does."""
    waves = realise_waves(SEA5, 3)
    t = np.arange(0.0, 1200.0, 0.5)
    beam = FpsoResponse(waves, load_rao_table()).motion(t).displacement
    six = FpsoResponse(waves, load_directional_rao_table()).motion(t).displacement
    for j in range(3):
        assert np.sqrt(np.mean((six[j] - beam[j]) ** 2)) < 0.01 * np.sqrt(np.mean(beam[j] ** 2)), j


def test_a_beam_table_refuses_a_sea_from_another_direction() -> None:
    waves = realise_waves(SEA5, 3, WaveSettings(direction_deg=30.0))
    with pytest.raises(ParameterError, match='beam-sea table'):
        FpsoResponse(waves, load_rao_table())
    assert isinstance(fpso_rao_for(FpsoGeometry(), waves), DirectionalRaoTable)


# --- spreading and realisation ---------------------------------------------------------

@pytest.mark.parametrize('n', [2.0, 4.0, 10.0, 40.0])
def test_spreading_density_integrates_to_one(n: float) -> None:
    theta = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 20001)
    assert abs(np.trapezoid(spreading_density(theta, n), theta) - 1.0) < 1e-6
    q = spreading_quantile(np.array([0.0, 0.5, 1.0]), n)
    assert abs(q[1]) < 1e-9 and q[0] < 0.0 < q[2]


def test_directions_collapse_to_the_mean_as_n_grows() -> None:
    spread = [np.std(realise_waves(SEA5, 5, WaveSettings(direction_deg=40.0, spreading_n=n)).direction_deg)
              for n in (2.0, 10.0, 1000.0)]
    assert spread[0] > spread[1] > spread[2] and spread[2] < 3.0
    mean = np.mean(realise_waves(SEA5, 5, WaveSettings(direction_deg=40.0, spreading_n=1000.0)).direction_deg)
    assert abs(mean - 40.0) < 0.2


def test_spreading_changes_no_frequency_amplitude_or_phase_and_a_swell_leaves_the_wind_sea_alone() -> None:
    long_crested = realise_waves(SEA5, 9)
    spread = realise_waves(SEA5, 9, WaveSettings(spreading_n=4.0))
    with_swell = realise_waves(SEA5, 9, WaveSettings(spreading_n=4.0, swell_hs_m=1.5, swell_direction_deg=200.0))
    n = long_crested.omega_rad_s.size
    for name in ('omega_rad_s', 'amplitude_m', 'phase_rad'):
        np.testing.assert_array_equal(getattr(spread, name), getattr(long_crested, name))
        np.testing.assert_array_equal(getattr(with_swell, name)[:n], getattr(long_crested, name))
    np.testing.assert_array_equal(with_swell.direction_deg[:n], spread.direction_deg)
    assert with_swell.omega_rad_s.size == 2 * n
    again = realise_waves(SEA5, 9, WaveSettings(spreading_n=4.0, swell_hs_m=1.5, swell_direction_deg=200.0))
    np.testing.assert_array_equal(again.direction_deg, with_swell.direction_deg)   # seeds reproduce
    np.testing.assert_array_equal(again.phase_rad, with_swell.phase_rad)
    other = realise_waves(SEA5, 10, WaveSettings(spreading_n=4.0))
    assert not np.array_equal(other.direction_deg, spread.direction_deg)


def test_elevation_variance_at_the_cog_is_the_sum_of_the_systems_m0() -> None:
    """Within 3 % of Σ m0 over a wind sea and a swell (3 h records, four seeds)."""
    settings = WaveSettings(direction_deg=20.0, spreading_n=4.0, swell_hs_m=2.0, swell_tp_s=14.0,
                            swell_direction_deg=250.0)
    t = np.arange(0.0, 3 * 3600.0, 0.5)
    variance = np.mean([np.var(realise_waves(SEA5, seed, settings).elevation(0.0, t)) for seed in range(4)])
    m0 = (SEA5.hs_m ** 2 + settings.swell_hs_m ** 2) / 16.0
    assert abs(variance / m0 - 1.0) < 0.03


# --- the FPSO in six degrees of freedom --------------------------------------------------

def _station_motion(direction_deg: float, spreading=None, seed: int = 4, t=None):
    waves = realise_waves(SEA5, seed, WaveSettings(direction_deg=direction_deg, spreading_n=spreading))
    t = np.arange(0.0, 600.0, 0.25) if t is None else t
    response = FpsoResponse(waves, load_directional_rao_table())
    return response.motion(t).displacement, response.fore_aft(t)[2]


def test_a_head_sea_gives_no_sway_or_roll_and_90_and_270_deg_mirror_each_other() -> None:
    head, head_fore_aft = _station_motion(0.0)
    assert np.max(np.abs(head[0])) < 1e-9 * np.max(np.abs(head[1])) + 1e-12   # sway + x_d yaw
    assert np.max(np.abs(head[2])) < 1e-12                                     # roll
    assert np.max(np.abs(head_fore_aft)) > 0.01                                # surge and pitch do move it
    launch_side, _ = _station_motion(90.0)
    far_side, _ = _station_motion(270.0)
    np.testing.assert_allclose(far_side[0], -launch_side[0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(far_side[1], launch_side[1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(far_side[2], -launch_side[2], rtol=0, atol=1e-15)


def test_spreading_reduces_the_transverse_response_in_beam_seas() -> None:
    t = np.arange(0.0, 1800.0, 0.5)
    long_crested = [np.var(_station_motion(90.0, None, seed, t)[0][2]) for seed in range(3)]
    spread = [np.var(_station_motion(90.0, 4.0, seed, t)[0][2]) for seed in range(3)]
    assert np.mean(spread) < 0.9 * np.mean(long_crested)


def test_nock_heave_variance_matches_the_spectral_integral() -> None:
    """MODEL.md §12.8: the nock's heave from the 6-DoF motion at the station within 5 % of
    ∫∫ |H_z,nock(ω, θ)|² S(ω) D(θ) dω dθ (a spread sea from 45°, 3 h records, four seeds)."""
    geometry = FpsoGeometry()
    b_y = geometry.nock_body_m[0]
    rao = load_directional_rao_table()
    settings = WaveSettings(direction_deg=45.0, spreading_n=4.0)
    t = np.arange(0.0, 3 * 3600.0, 0.5)
    variances = []
    for seed in range(4):
        d = FpsoResponse(realise_waves(SEA5, seed, settings), rao, geometry).motion(t).displacement
        variances.append(np.var(d[1] + b_y * d[2]))     # linear nock heave: station heave + b_y roll
    omega = np.linspace(0.2, 3.0, 700)
    theta = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 181)
    integrand = np.zeros((theta.size, omega.size))
    for a, th in enumerate(theta):
        h = rao.transfer(omega, np.full(omega.size, 45.0 + math.degrees(th)))
        nock = h[2] - geometry.davit_station_m * h[4] + b_y * h[3]
        integrand[a] = np.abs(nock) ** 2 * spectrum_of(SEA5, omega) * spreading_density(np.full(1, th), 4.0)[0]
    expected = np.trapezoid(np.trapezoid(integrand, omega, axis=1), theta)
    assert abs(np.mean(variances) / expected - 1.0) < 0.05


# --- the wave at the craft: near field --------------------------------------------------

def _amplitude_at_craft(omega: float, mu_deg: float, near_field: str, d_m: float = 1.0) -> float:
    """Amplitude of a unit regular wave at the craft d_m off the side shell (the kernel's own sum)."""
    waves = WaveField(np.array([omega]), np.array([omega ** 2 / GRAVITY_M_S2]), np.array([1.0]),
                      np.array([0.4]), 0.0, np.array([mu_deg]))
    config = load_launch_config('conventional', overrides={'waves': {'near_field': near_field}})
    kernel = craft_waves(config, [waves])[0]
    cache, out = np.zeros(wave_cache_size(1)), np.zeros(7)
    zeta = []
    for t in np.linspace(0.0, 2.0 * math.pi / omega, 720, endpoint=False):
        wave_at(0.5 * config.fpso.beam_m + d_m, t, kernel.omega_rad_s, kernel.k_table, kernel.amplitude_m,
                kernel.phase_rad, cache, out)
        zeta.append(out[0])
    return float(np.sqrt(2.0 * np.mean(np.square(zeta))))   # exact for a harmonic over one period


def test_near_field_limits_at_the_craft() -> None:
    """MODEL.md §12.4: short beam waves about double on the weather side and all but vanish in
    the lee; long waves pass unchanged on both sides; head seas alike on both sides."""
    assert 1.8 < _amplitude_at_craft(1.6, 90.0, 'bem') < 2.2
    assert _amplitude_at_craft(1.6, 270.0, 'bem') < 0.3
    for mu in (90.0, 270.0):
        assert abs(_amplitude_at_craft(0.2, mu, 'bem') - 1.0) < 0.05
        assert abs(_amplitude_at_craft(1.6, mu, 'incident') - 1.0) < 1e-9
    assert abs(_amplitude_at_craft(1.2, 0.0, 'bem') - 1.0) < 0.15
    assert abs(_amplitude_at_craft(1.6, 90.0, 'bem', 40.0) - 1.0) < 1e-9     # far out: the incident wave


def test_a_long_crested_head_sea_gives_no_transverse_swing_from_the_waves() -> None:
    """No sway or roll at the station, no slope or water velocity along y at the craft, no wind
    across it (the wind from the bow): before release the craft moves in z only. With the hull's
    near field the diffraction round the hull adds a little transverse flow: small against a
    beam sea's swing."""
    def swing(overrides):
        series = simulate_launch(load_launch_config('conventional', overrides=overrides), SEA5, 3,
                                 output_rate_hz=20.0).series
        hanging = series['phase'] < 3
        return np.ptp(series['craft_y_m'][hanging]), np.max(np.abs(series['theta_rad'][hanging]))
    incident = swing({'waves': {'direction_deg': 0.0}})
    assert incident[0] < 1e-9 and incident[1] < 1e-9
    beam = swing({})
    assert beam[0] > 0.5
    near_field = swing({'waves': {'direction_deg': 0.0, 'near_field': 'bem'}})
    assert near_field[0] < 0.02 * beam[0] and near_field[1] < 0.05 * beam[1]


def test_zeta_at_craft_is_the_wave_at_every_output_sample() -> None:
    """Through the dry phase too (where the kernel's gate skips the wave): the incident wave at the
    davit station, (x_d, y_craft), at every sample; the keel height follows it."""
    config = load_launch_config('conventional', overrides={'waves': {'direction_deg': 60.0}})
    result = simulate_launch(config, SEA5, 2, output_rate_hz=10.0)
    s = result.series
    waves = realise_waves(SEA5, 2, config.waves)
    expected = np.array([waves.elevation(y, np.array([t]), config.fpso.davit_station_m)[0]
                         for y, t in zip(s['craft_y_m'], s['time_s'])])
    np.testing.assert_allclose(s['zeta_at_craft_m'], expected, rtol=0, atol=1e-9)
    assert np.count_nonzero(s['zeta_at_craft_m'] == 0.0) == 0
    keel = s['craft_z_m'] - config.craft.cog_above_keel_m
    np.testing.assert_allclose(s['keel_above_water_m'], keel - s['zeta_at_craft_m'], rtol=0, atol=1e-9)


# --- the wind and the lee ------------------------------------------------------------------

def test_wind_from_the_far_side_pushes_off_the_hull_sheltered() -> None:
    def wind(direction):
        config = load_launch_config('conventional', overrides={'waves': {'wind_direction_deg': direction}})
        p = parameter_vector(config, 1.0)
        return p[L.P_WIND_Y], p[L.P_WIND_FORCE_FACTOR]
    assert wind(90.0) == (-1.0, 1.0)            # v4: towards the hull, unsheltered
    y, factor = wind(270.0)
    assert y == 1.0 and factor == 0.5           # off the hull, lee_wind_factor
    y, factor = wind(0.0)
    assert abs(y) == 0.0 and factor == 1.0      # from the bow: no transverse wind
    assert abs(wind(30.0)[0] + 0.5) < 1e-15


def test_fore_aft_is_reported_in_a_head_sea_and_nil_with_the_beam_table() -> None:
    head = simulate_launch(load_launch_config('conventional', overrides={'waves': {'direction_deg': 0.0}}),
                           SEA5, 3, output_rate_hz=20.0).series
    assert np.max(np.abs(head['nock_ax_m_s2'])) > 0.02 and np.max(np.abs(head['fore_aft_swing_m'])) > 0.05
    beam = simulate_launch(load_launch_config('conventional'), SEA5, 3, output_rate_hz=20.0).series
    assert not np.any(beam['nock_ax_m_s2']) and not np.any(beam['fore_aft_swing_m'])


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_the_wave_gate_changes_no_result_with_the_near_field(design: str) -> None:
    """The gate's bounds on the near field (|L| and its slope in y, first order only) never skip
    a wave that reaches the keel: the same peaks and series, bit for bit, with the gate on and off."""
    near = {'waves': {'direction_deg': 60.0, 'spreading_n': 4.0, 'near_field': 'bem'}}
    off = {'waves': near['waves'], 'numerics': {'wave_gating': False}}
    seeds = list(range(6))
    gated = simulate_ensemble(load_launch_config(design, overrides=near), SEA5, seeds)
    reference = simulate_ensemble(load_launch_config(design, overrides=off), SEA5, seeds)
    for a, b in zip(gated, reference):
        da, db = a.to_dict(), b.to_dict()
        assert not [k for k in da if not _same(da[k], db[k])], a.seed
    series = simulate_launch(load_launch_config(design, overrides=near), SEA5, 2, output_rate_hz=20.0).series
    series_off = simulate_launch(load_launch_config(design, overrides=off), SEA5, 2, output_rate_hz=20.0).series
    for name, values in series_off.items():
        np.testing.assert_array_equal(series[name], values, err_msg=name)
