"""Random-phase wave realisation (MODEL.md §2): discretisation, seeding, variance, kinematics."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number
from rescue_craft_sim.settings.seeding import STREAMS, rng_streams
from rescue_craft_sim.sea.spectra import tail_fraction
from rescue_craft_sim.sea.waves import (GRAVITY_M_S2, WaveField, WaveSettings, _band, harmonic_sum,
                                    load_wave_settings, realise_waves)

SPECTRA = [('ittc', 3.3), ('jonswap', 1.0), ('jonswap', 3.3), ('jonswap', 7.0)]


def sea(hs_m: float = 3.25, tp_s: float = 9.7, spectrum: str = 'ittc', gamma: float = 3.3):
    return SeaState(hs_m=hs_m, tp_s=tp_s, spectrum=spectrum, gamma=gamma)


def one_wave(omega_rad_s: float, amplitude_m: float = 1.0, phase_rad: float = 0.0) -> WaveField:
    omega = np.array([omega_rad_s])
    return WaveField(omega, omega**2 / GRAVITY_M_S2, np.array([amplitude_m]),
                     np.array([phase_rad]), 0.0)


# --- discretisation -------------------------------------------------------------------------

@pytest.mark.parametrize('spectrum, gamma', SPECTRA)
@pytest.mark.parametrize('tp_s', [5.0, 9.7, 15.0, 20.0])
def test_realised_m0_is_hs2_over_16_within_1_percent(spectrum, gamma, tp_s):
    """Σ a_i²/2, the variance the components carry, for several seeds (random bin offsets)."""
    for seed in range(4):
        field = realise_waves(sea(3.25, tp_s, spectrum, gamma), seed)
        assert np.sum(field.amplitude_m**2) / 2 == pytest.approx(3.25**2 / 16, rel=0.01)


@pytest.mark.parametrize('spectrum, gamma', [('ittc', 3.3), ('jonswap', 7.0)])
def test_band_widens_for_short_periods_to_keep_tails_below_1_percent(spectrum, gamma):
    short = sea(2.0, 5.0, spectrum, gamma)
    settings = WaveSettings()
    assert tail_fraction(short, settings.omega_min_rad_s, settings.omega_max_rad_s) > 0.01
    low, high = _band(short, settings)
    assert high > 3.0 and low == settings.omega_min_rad_s
    assert tail_fraction(short, low, high) < 0.01
    field = realise_waves(short, 3, settings)
    assert field.omega_rad_s.max() > 3.0
    assert field.bin_width_rad_s == pytest.approx((high - low) / settings.n_components)


def test_band_widens_downwards_too_and_keeps_a_wide_enough_default():
    long_sea = sea(7.5, 15.0)
    default = WaveSettings()
    assert _band(long_sea, default) == (default.omega_min_rad_s, default.omega_max_rad_s)
    narrow = WaveSettings(omega_min_rad_s=0.5)  # would cut the low-frequency flank at Tp 15 s
    assert tail_fraction(long_sea, 0.5, 3.0) > 0.01
    low, high = _band(long_sea, narrow)
    assert low < 0.5 and tail_fraction(long_sea, low, high) < 0.01


def test_bin_frequencies_are_randomised_inside_their_bins():
    settings = WaveSettings()
    the_sea = sea_state_by_number(5)
    low, _high = _band(the_sea, settings)
    field = realise_waves(the_sea, 11, settings)
    position = (field.omega_rad_s - low) / field.bin_width_rad_s - np.arange(settings.n_components)
    assert np.all((position >= 0.0) & (position < 1.0))  # each component inside its own bin
    # uniformly spread inside the bins, not at their centres
    assert stats.kstest(position, 'uniform').pvalue > 1e-3
    assert np.std(position) == pytest.approx(1 / math.sqrt(12), rel=0.15)
    other = realise_waves(the_sea, 12, settings)
    assert not np.allclose(other.omega_rad_s, field.omega_rad_s)


def test_regular_and_calm_seas():
    regular = realise_waves(SeaState(hs_m=2.0, tp_s=8.0, spectrum='regular'), 1)
    assert regular.omega_rad_s == pytest.approx([2 * math.pi / 8.0])
    assert regular.amplitude_m == pytest.approx([1.0])
    calm = realise_waves(SeaState(hs_m=0.0, tp_s=8.0), 1)
    assert np.all(calm.amplitude_m == 0.0)
    assert np.all(calm.elevation(0.0, np.linspace(0, 100, 11)) == 0.0)


# --- seeding --------------------------------------------------------------------------------

def test_same_seed_same_realisation_different_seed_differs():
    the_sea = sea_state_by_number(5)
    t = np.arange(0.0, 300.0, 0.5)
    first, again, other = (realise_waves(the_sea, seed) for seed in (7, 7, 8))
    for name in ('omega_rad_s', 'wavenumber_rad_m', 'amplitude_m', 'phase_rad'):
        assert np.array_equal(getattr(first, name), getattr(again, name))
    assert np.array_equal(first.elevation(0.0, t), again.elevation(0.0, t))
    assert not np.array_equal(first.phase_rad, other.phase_rad)
    assert not np.allclose(first.elevation(0.0, t), other.elevation(0.0, t))


def test_seed_gives_the_same_numbers_on_every_machine():
    """PCG64 + SeedSequence are stable across platforms and NumPy releases; pinned here so a
    change of draw order (offsets, then phases, from the 'waves' stream) is noticed."""
    field = realise_waves(sea_state_by_number(5), 1)
    assert field.phase_rad[:3] == pytest.approx([2.91930817, 1.1359987, 0.32091351], abs=1e-8)
    assert field.omega_rad_s[:3] == pytest.approx([0.20764569, 0.21284429, 0.22893098], abs=1e-8)


def test_streams_are_independent_and_reproducible():
    first, again = rng_streams(5), rng_streams(5)
    draws = {name: first[name].uniform(size=4) for name in STREAMS}
    for name in STREAMS:
        assert np.array_equal(draws[name], again[name].uniform(size=4))
    assert len({tuple(d) for d in draws.values()}) == len(STREAMS)


@pytest.mark.parametrize('seed', [-1, 1.5, True, '3'])
def test_bad_seed_is_rejected(seed):
    with pytest.raises(ValueError, match='seed'):
        rng_streams(seed)


# --- the realisation's variance -------------------------------------------------------------

def test_sampling_error_formula_matches_monte_carlo(sample_variance_stats):
    """The tolerance used below, checked against an ensemble of random phases."""
    rng = np.random.default_rng(2024)
    omega = np.sort(rng.uniform(0.3, 1.5, 48))
    amplitude = rng.uniform(0.1, 0.5, 48)
    t = np.arange(400) * 0.5
    variances = [np.var(harmonic_sum(t, omega, amplitude * np.exp(1j * rng.uniform(0, 2 * np.pi, 48))))
                 for _ in range(600)]
    mean, std = sample_variance_stats(amplitude, omega, t)
    assert np.std(variances) == pytest.approx(std, rel=0.15)  # 600 draws: ±3 % (1σ) on the std
    assert np.mean(variances) == pytest.approx(mean, abs=4 * std / math.sqrt(600))


@pytest.mark.parametrize('spectrum, gamma, tp_s', [('ittc', 3.3, 9.7), ('jonswap', 3.3, 9.7),
                                                   ('jonswap', 7.0, 15.0), ('ittc', 3.3, 5.0)])
@pytest.mark.parametrize('seed', [1, 2])
def test_realisation_variance_within_sampling_error_of_m0(spectrum, gamma, tp_s, seed,
                                                          sample_variance_stats, sampling_sigmas):
    the_sea = sea(3.25, tp_s, spectrum, gamma)
    field = realise_waves(the_sea, seed)
    t = np.arange(0.0, 1800.0, 0.25)
    zeta = field.elevation(0.0, t)
    expected, std = sample_variance_stats(field.amplitude_m, field.omega_rad_s, t)
    assert std < 0.1 * expected  # the check has teeth: amplitudes off by √2 (variance × 2) fail it
    assert expected == pytest.approx(3.25**2 / 16, rel=0.01)
    assert abs(np.var(zeta) - expected) <= sampling_sigmas * std


# --- kinematics of the surface ---------------------------------------------------------------

def test_monochromatic_wave_travels_towards_minus_y_with_deep_water_dispersion():
    omega, amplitude, phase = 0.8, 1.3, 0.4
    field = one_wave(omega, amplitude, phase)
    k = omega**2 / GRAVITY_M_S2
    t = np.linspace(0.0, 40.0, 401)
    y = 17.0
    assert field.elevation(y, t) == pytest.approx(amplitude * np.cos(omega * t + k * y + phase))
    celerity = GRAVITY_M_S2 / omega
    tau = 3.0  # the pattern seen at y at time t is seen at y - cτ at t + τ: travel towards -y
    np.testing.assert_allclose(field.elevation(y - celerity * tau, t + tau),
                               field.elevation(y, t), atol=1e-9)


def test_surface_rates_slope_and_particle_velocity():
    field = realise_waves(sea(3.25, 9.7), 4, WaveSettings(n_components=64))
    t = np.linspace(0.0, 200.0, 2001)
    y, h = 12.0, 1e-4
    surface = field.surface(y, t)
    dzeta_dt = (field.elevation(y, t + h) - field.elevation(y, t - h)) / (2 * h)
    dzeta_dy = (field.elevation(y + h, t) - field.elevation(y - h, t)) / (2 * h)
    np.testing.assert_allclose(surface['zeta_dot_m_s'], dzeta_dt, atol=1e-7)
    np.testing.assert_allclose(surface['slope_rad'], dzeta_dy, atol=1e-7)
    np.testing.assert_allclose(surface['v_z_m_s'], surface['zeta_dot_m_s'])
    # linear deep-water surface particle velocity, horizontal: Σ -a ω cos(θ) (along -y under a crest)
    single = one_wave(0.9, 1.0, 0.0).surface(0.0, np.array([0.0]))
    assert single['v_y_m_s'] == pytest.approx([-0.9])
    # an array of positions (one per time) gives the same as point-by-point evaluation
    y_track = np.linspace(-5.0, 5.0, t.size)
    along = field.surface(y_track, t)['zeta_m']
    pointwise = [field.elevation(float(yy), np.array([tt]))[0] for yy, tt in zip(y_track[::200], t[::200])]
    np.testing.assert_allclose(along[::200], pointwise, atol=1e-12)


@pytest.mark.parametrize('t', [np.arange(0.0, 300.0, 0.02),            # uniform, many chunks
                               1e5 + np.arange(0.0, 3.0, 0.02),          # uniform, one short chunk
                               np.array([12.3]),                         # one sample
                               np.sort(np.random.default_rng(1).uniform(0, 300, 9000))])
def test_harmonic_sum_equals_the_direct_sum(t):
    rng = np.random.default_rng(3)
    omega = rng.uniform(0.2, 3.0, 40)
    coefficients = rng.normal(size=(40, 2)) + 1j * rng.normal(size=(40, 2))
    spatial = rng.uniform(0, 2 * np.pi, 40)
    direct = np.real(np.exp(1j * (np.multiply.outer(t, omega) + spatial)) @ coefficients)
    np.testing.assert_allclose(harmonic_sum(t, omega, coefficients, spatial), direct, atol=1e-10)
    np.testing.assert_allclose(harmonic_sum(t, omega, coefficients[:, 0]), np.real(
        np.exp(1j * np.multiply.outer(t, omega)) @ coefficients[:, 0]), atol=1e-10)


def test_a_grid_at_wall_clock_times_takes_the_fast_path_and_stays_accurate():
    # the simulation's motion grid j·Δt at wall-clock stamps (~1.8e9 s): float64 resolves
    # ~0.24 µs there, so the grid is not uniform to 1 ns, yet it must take the fast path
    # (the per-sample path made each live window search 4-5x slower)
    from rescue_craft_sim.sea.waves import _uniform_step_s
    t = np.arange(89_879_550_000, 89_879_550_000 + 1500) * 0.02
    assert _uniform_step_s(t) == pytest.approx(0.02, rel=1e-9)
    assert _uniform_step_s(np.arange(0.0, 30.0, 0.02) + np.r_[0.0, 2e-9, np.zeros(1498)]) is None  # 1 ns still
    rng = np.random.default_rng(3)
    omega = rng.uniform(0.2, 3.0, 40)
    coefficients = rng.normal(size=40) + 1j * rng.normal(size=40)
    direct = np.real(np.exp(1j * np.multiply.outer(t, omega)) @ coefficients)
    # both carry the phase error of ω·t rounded at 1.8e9 s (~1e-7 rad per component)
    np.testing.assert_allclose(harmonic_sum(t, omega, coefficients), direct, atol=2e-5)


# --- settings -------------------------------------------------------------------------------

def test_shipped_wave_settings_load():
    settings = load_wave_settings()
    assert settings.n_components == 256
    assert (settings.omega_min_rad_s, settings.omega_max_rad_s) == (0.2, 3.0)


@pytest.mark.parametrize('text, named', [
    ('n_components: 256\nomega_max: 3.0\n', 'omega_max'),  # unknown key
    ('omega_min_rad_s: .nan\n', 'omega_min_rad_s'),
    ('n_components: 0\n', 'n_components'),
    ('n_components: 12.5\n', 'n_components'),
    ('spectrum: pm\n', 'spectrum'),
    ('max_tail_fraction: fast\n', 'max_tail_fraction'),
])
def test_bad_wave_settings_name_file_and_key(tmp_path, text, named):
    path = tmp_path / 'waves.yaml'
    path.write_text(text)
    with pytest.raises(ParameterError, match=named) as error:
        load_wave_settings(path)
    assert str(path) in str(error.value)


def test_band_edges_must_be_ordered():
    with pytest.raises(ParameterError, match='omega_max_rad_s'):
        WaveSettings(omega_min_rad_s=3.0, omega_max_rad_s=2.0)
