"""Directional FPSO tables (MODEL.md §12.3-12.4, checks of §12.8): the six-DoF RAO table per wave
direction, the near-field wave beside the side shell, and their reader.

Two parts. The reader, on small synthetic tables: interpolation on real and imaginary parts in ω
and μ, the mirror μ -> -μ, the v4 beam table read as 90° only, format errors naming file and line.
The shipped tables (made by scripts/make_rao_directional.py; no BEM run here): the 90° column
against the beam table, symmetry, long-wave limits and the near-field limits.
"""
from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from rescue_craft_sim.vessel.rao import (COLUMNS6, DOFS6, MIRROR_SIGNS6, NEAR_FIELD_COLUMNS, RaoFormatError,
                                  incident_phase_factor, load_directional_rao_table, load_near_field_table,
                                  load_rao_table)

G = 9.81
SWAY, HEAVE, ROLL, SURGE, PITCH, YAW = (DOFS6.index(d) for d in ('sway', 'heave', 'roll', 'surge', 'pitch', 'yaw'))


# --- synthetic six-DoF tables -------------------------------------------------------------------

def h_synthetic(omega: float, mu: float) -> np.ndarray:
    """A made-up complex RAO per dof (translations m/m, rotations rad/m) that turns in phase with μ;
    sway, roll and yaw vanish at 0° and 180°, as on any hull symmetric about its centreplane."""
    base = np.array([0.3, 0.8, 1.0, 0.02, 0.01, 0.004]) * (1.0 + omega)
    odd = np.array([1.0, math.sin(math.radians(mu)), 1.0, math.sin(math.radians(mu)), 1.0,
                    math.sin(2 * math.radians(mu))])
    return base * odd * np.exp(1j * (np.radians(mu) * np.arange(1, 7) + omega))


def rao6_row(omega: float, mu: float, h: np.ndarray) -> list:
    row: list = [omega, mu]
    for j, d in enumerate(DOFS6):
        scale = 180.0 / math.pi if d in ('roll', 'pitch', 'yaw') else 1.0
        row += [abs(h[j]) * scale, math.degrees(cmath.phase(h[j]))]
    return row


def write_table(tmp_path, name: str, header, rows) -> str:
    lines = ['# synthetic table written by a test', '# (units in the column names)', ' '.join(header)]
    lines += [' '.join(str(v) for v in row) for row in rows]
    path = tmp_path / name
    path.write_text('\n'.join(lines) + '\n', encoding='utf-8')
    return str(path)


OMEGAS = (0.2, 0.5, 1.0)


def half_circle_rows(mus=(0.0, 90.0, 180.0)) -> list:
    return [rao6_row(w, mu, h_synthetic(w, mu)) for mu in mus for w in OMEGAS]


@pytest.fixture
def half_table(tmp_path):
    return load_directional_rao_table(write_table(tmp_path, 'half.rao', COLUMNS6, half_circle_rows()))


def by_hand(omega: float, mu: float, corners) -> np.ndarray:
    """Bilinear interpolation of re and im between the corner values, by hand."""
    (w0, w1), (m0, m1), h = corners
    tw, tm = (omega - w0) / (w1 - w0), (mu - m0) / (m1 - m0)
    return ((1 - tm) * ((1 - tw) * h(w0, m0) + tw * h(w1, m0))
            + tm * ((1 - tw) * h(w0, m1) + tw * h(w1, m1)))


def test_interpolates_real_and_imaginary_parts_in_omega_and_mu(half_table):
    got = half_table.transfer([0.35, 0.8], [30.0, 150.0])
    expect = [by_hand(0.35, 30.0, ((0.2, 0.5), (0.0, 90.0), h_synthetic)),
              by_hand(0.8, 150.0, ((0.5, 1.0), (90.0, 180.0), h_synthetic))]
    np.testing.assert_allclose(got, np.array(expect).T, atol=1e-6)   # the file holds 6 digits
    # on the tabulated points it returns the table
    np.testing.assert_allclose(half_table.transfer([0.5], [90.0])[:, 0], h_synthetic(0.5, 90.0), rtol=1e-5)


def test_mirror_minus_mu_equal_surge_heave_pitch_opposite_sway_roll_yaw(half_table):
    omega = np.array([0.3, 0.5, 0.9, 0.9])
    mu = np.array([20.0, 90.0, 135.0, 180.0])
    np.testing.assert_allclose(half_table.transfer(omega, -mu),
                               MIRROR_SIGNS6[:, None] * half_table.transfer(omega, mu), atol=1e-15)
    np.testing.assert_allclose(half_table.transfer(omega, 360.0 - mu), half_table.transfer(omega, -mu))
    # between 180 and its mirror neighbours the interpolation runs over the mirrored half
    h200 = half_table.transfer([0.5], [200.0])[:, 0]
    h90m = MIRROR_SIGNS6 * h_synthetic(0.5, 90.0)   # the value at 270
    np.testing.assert_allclose(h200, (70 * h_synthetic(0.5, 180.0) + 20 * h90m) / 90, atol=1e-6)


def test_one_frequency_many_directions_and_bad_queries(half_table):
    np.testing.assert_array_equal(half_table.transfer(0.5, [0.0, 90.0]),
                                  half_table.transfer([0.5, 0.5], [0.0, 90.0]))
    with pytest.raises(ValueError, match='omega_rad_s and mu_deg must be finite'):
        half_table.transfer([0.5], [float('nan')])


def test_full_circle_table_is_used_as_given_and_periodic(tmp_path):
    mus = (0.0, 120.0, 240.0)
    table = load_directional_rao_table(write_table(tmp_path, 'full.rao', COLUMNS6, half_circle_rows(mus)))
    assert table.coverage == 'full'
    got = table.transfer([0.5, 0.5], [300.0, -60.0])
    expect = 0.5 * (h_synthetic(0.5, 240.0) + h_synthetic(0.5, 0.0))   # not a mirror of 60 deg
    np.testing.assert_allclose(got[:, 0], expect, atol=1e-6)
    np.testing.assert_allclose(got[:, 1], expect, atol=1e-6)


def test_zero_outside_the_frequencies_unless_extrapolate(tmp_path):
    path = write_table(tmp_path, 'half.rao', COLUMNS6, half_circle_rows())
    assert np.all(load_directional_rao_table(path).transfer([0.1, 1.5], [45.0, 45.0]) == 0.0)
    held = load_directional_rao_table(path, extrapolate=True).transfer([0.1, 1.5], [90.0, 90.0])
    np.testing.assert_allclose(held[:, 0], h_synthetic(0.2, 90.0), rtol=1e-5)
    np.testing.assert_allclose(held[:, 1], h_synthetic(1.0, 90.0), rtol=1e-5)


def test_beam_table_reads_as_90_degrees_only_and_exactly_as_before():
    beam = load_rao_table()
    table = load_directional_rao_table(beam.source)
    omega = np.linspace(0.05, 3.5, 301)
    h = table.transfer(omega, 90.0)
    np.testing.assert_array_equal(h[[SWAY, HEAVE, ROLL]], beam.transfer(omega))   # bit-identical
    assert np.all(h[[SURGE, PITCH, YAW]] == 0.0)
    np.testing.assert_array_equal(table.transfer(omega, 270.0), MIRROR_SIGNS6[:, None] * h)
    assert table.directions_deg == (90.0, 270.0)
    with pytest.raises(ValueError, match=r'generic_fpso_beam_seas.rao: wave direction mu = 45 deg is not in '
                                         r'the table, which holds only mu = 90, 270 deg'):
        table.transfer(omega, 45.0)


# --- malformed six-DoF tables: the error names the file and the line ------------------------------

def test_missing_direction_column_is_named(tmp_path):
    header = [c for c in COLUMNS6 if c != 'mu_deg']
    path = write_table(tmp_path, 'bad.rao', header, [r[:1] + r[2:] for r in half_circle_rows()])
    with pytest.raises(RaoFormatError, match=rf"{path}:3: header lacks column 'mu_deg'"):
        load_directional_rao_table(path)


def test_repeated_and_missing_rows_are_named(tmp_path):
    rows = half_circle_rows()
    path = write_table(tmp_path, 'dup.rao', COLUMNS6, rows + [rows[4]])
    with pytest.raises(RaoFormatError, match=rf'{path}:13: repeats the RAO row of line 8 \(mu_deg=90.0, '
                                             r'omega_rad_s=0.5\)'):
        load_directional_rao_table(path)
    path = write_table(tmp_path, 'gap.rao', COLUMNS6, rows[:4] + rows[5:])
    with pytest.raises(RaoFormatError, match=rf'{path}: no row for mu_deg=90.0, omega_rad_s=0.5'):
        load_directional_rao_table(path)


@pytest.mark.parametrize('mus, pattern', [
    ((0.0, 90.0), 'directions within 0-180 deg must include 0 and 180'),
    ((90.0, 180.0, 270.0), 'a full-circle table must include mu_deg = 0'),
])
def test_direction_coverage_errors(tmp_path, mus, pattern):
    path = write_table(tmp_path, 'cover.rao', COLUMNS6, half_circle_rows(mus))
    with pytest.raises(RaoFormatError, match=rf'{path}: {pattern}'):
        load_directional_rao_table(path)


@pytest.mark.parametrize('column, value, pattern', [
    (1, 400.0, r':5: mu_deg must be in \[0, 360\), got 400'),
    (1, -15.0, r':5: mu_deg must be in \[0, 360\), got -15'),
    (6, -0.1, r':5: heave_amp_m_per_m must be >= 0'),
    (0, 0.0, r':5: omega_rad_s must be > 0'),
    (9, 'nan', r":5: column 'roll_phase_deg': 'nan' is not finite"),
])
def test_row_errors_name_the_line(tmp_path, column, value, pattern):
    rows = half_circle_rows()
    rows[1][column] = value   # line 5
    path = write_table(tmp_path, 'row.rao', COLUMNS6, rows)
    with pytest.raises(RaoFormatError, match=str(path) + pattern):
        load_directional_rao_table(path)


# --- synthetic near-field tables -----------------------------------------------------------------

X_D, HALF_BEAM = -100.0, 29.0


def t_local(omega: float, mu: float, side: str, d: float) -> tuple[complex, complex]:
    """A made-up wave relative to the incident wave at the point, bilinear in ω and μ between the
    tabulated directions 0, 90 and 180° and mirror-consistent (the sides see the same elevation and
    opposite velocities in head and following seas)."""
    s = 1.0 if side == 'launch' else -1.0
    tri = min(mu, 180.0 - mu) / 90.0
    e = 1.0 + 0.3 * omega + 0.2j * s * tri * d
    v = -omega * tri + 0.01j * d * s
    return e, v


def near_rows(mus=(0.0, 90.0, 180.0), local=t_local, distances=(1.0, 6.0)) -> list:
    rows = []
    for mu in mus:
        for side, s in (('launch', 1.0), ('far', -1.0)):
            for d in distances:
                y = s * (HALF_BEAM + d)
                for w in OMEGAS:
                    e, v = local(w, mu, side, d)
                    f = complex(incident_phase_factor(np.array(w), np.array(mu), X_D, y))
                    rows.append([w, mu, side, d, X_D, y, (e * f).real, (e * f).imag, (v * f).real, (v * f).imag])
    return rows


def test_near_field_interpolates_the_part_relative_to_the_wave_at_the_point(tmp_path):
    """T relative to the CoG turns by k x_d (cos μ1 - cos μ2) between directions (~2 rad at
    0.5 rad/s here); the reader interpolates the local part and restores that phase exactly."""
    table = load_near_field_table(write_table(tmp_path, 'nf.tf', NEAR_FIELD_COLUMNS, near_rows()))
    omega, mu = np.array([0.35, 0.8]), np.array([40.0, 120.0])
    for side, s in (('launch', 1.0), ('far', -1.0)):
        elevation, velocity = table.transfer(omega, mu, side, 6.0)
        factor = incident_phase_factor(omega, mu, X_D, s * (HALF_BEAM + 6.0))
        expect = np.array([t_local(w, m, side, 6.0) for w, m in zip(omega, mu)])
        np.testing.assert_allclose(elevation, expect[:, 0] * factor, atol=1e-5)
        np.testing.assert_allclose(velocity, expect[:, 1] * factor, atol=1e-5)
    # linear in the distance between the tabulated points
    e1, _ = table.transfer_local(omega, mu, 'launch', 1.0)
    e6, _ = table.transfer_local(omega, mu, 'launch', 6.0)
    e3, _ = table.transfer_local(omega, mu, 'launch', 3.0)
    np.testing.assert_allclose(e3, 0.6 * e1 + 0.4 * e6, atol=1e-12)
    with pytest.raises(ValueError, match=r'distance from the side shell 12 m is outside the table \(1-6 m\)'):
        table.transfer(omega, mu, 'launch', 12.0)


def test_near_field_mirror_swaps_the_sides_and_flips_the_velocity(tmp_path):
    table = load_near_field_table(write_table(tmp_path, 'nf.tf', NEAR_FIELD_COLUMNS, near_rows()))
    omega, mu = np.array([0.3, 0.7, 0.9]), np.array([30.0, 90.0, 170.0])
    e_launch, v_launch = table.transfer(omega, mu, 'launch', 1.0)
    e_far, v_far = table.transfer(omega, -mu, 'far', 1.0)
    np.testing.assert_allclose(e_far, e_launch, atol=1e-12)
    np.testing.assert_allclose(v_far, -v_launch, atol=1e-12)


@pytest.mark.parametrize('column, value, pattern', [
    (2, 'port', r":5: column 'side': 'port' is not one of launch, far"),
    (5, 40.0, r':5: y_m 40 does not match side launch and d_m 1'),
    (5, -30.0, r':5: y_m -30 does not match side launch and d_m 1'),
    (4, -90.0, r':5: x_m -90 differs from the station -100 m of line 4'),
    (3, 0.0, r':5: d_m must be > 0'),
])
def test_near_field_row_errors_name_the_line(tmp_path, column, value, pattern):
    rows = near_rows()
    rows[1][column] = value   # line 5
    path = write_table(tmp_path, 'bad.tf', NEAR_FIELD_COLUMNS, rows)
    with pytest.raises(RaoFormatError, match=str(path) + pattern):
        load_near_field_table(path)


def test_near_field_missing_file_and_point_are_named(tmp_path):
    with pytest.raises(RaoFormatError, match='near-field file not found'):
        load_near_field_table(tmp_path / 'nothing.tf')
    rows = [r for r in near_rows() if not (r[1] == 90.0 and r[2] == 'far' and r[3] == 6.0 and r[0] == 1.0)]
    path = write_table(tmp_path, 'gap.tf', NEAR_FIELD_COLUMNS, rows)
    with pytest.raises(RaoFormatError, match=rf'{path}: no row for mu_deg=90.0, side=far, d_m=6.0, '
                                             r'omega_rad_s=1.0'):
        load_near_field_table(path)


# --- the shipped tables (scripts/make_rao_directional.py) ---------------------------------------

@pytest.fixture(scope='module')
def rao6():
    return load_directional_rao_table()   # config/rao/generic_fpso_6dof.rao


@pytest.fixture(scope='module')
def near():
    return load_near_field_table()        # config/rao/generic_fpso_near_field.tf


ALL_MU = np.arange(0.0, 360.0, 15.0)


def test_shipped_tables_cover_the_band_and_the_circle(rao6, near):
    assert rao6.coverage == 'mirror' and near.coverage == 'full'
    assert rao6.omega_rad_s[0] <= 0.2 and rao6.omega_rad_s[-1] >= 3.0
    np.testing.assert_array_equal(near.omega_rad_s, rao6.omega_rad_s)
    np.testing.assert_array_equal(rao6.mu_deg, np.arange(0.0, 181.0, 15.0))
    np.testing.assert_array_equal(near.mu_deg, ALL_MU)
    np.testing.assert_array_equal(near.distances_m, [1.0, 3.0, 6.0, 12.0])
    assert (near.station_x_m, near.half_beam_m) == (-100.0, 29.0)


def test_90_degree_column_agrees_with_the_beam_table(rao6):
    """Up to 1 rad/s both tables come from the same BEM mesh: only the weak mooring of the six-DoF
    table differs (the factor 1/(1 - (ω_n/ω)²) of a 300 s spring, 0.4 % in sway from 0.3 rad/s;
    without it the script finds 8e-6, the tables' six digits). Above, the mesh differs (mesh
    convergence: differences below 0.2 % of each dof's largest response)."""
    beam = load_rao_table()
    w = beam.omega_rad_s
    h_beam = beam.transfer(w)
    h = rao6.transfer(w, 90.0)[[SWAY, HEAVE, ROLL]]
    same_mesh = (w <= 1.0) & (w >= 0.3)
    np.testing.assert_allclose(h[:, same_mesh], h_beam[:, same_mesh], rtol=0.005)
    np.testing.assert_allclose(h[1, w <= 1.0], h_beam[1, w <= 1.0], rtol=2e-5)   # heave: no mooring
    above = w > 1.0
    for j in range(3):
        assert np.abs(h[j, above] - h_beam[j, above]).max() <= 0.005 * np.abs(h_beam[j]).max()


def test_head_and_following_seas_give_no_sway_roll_yaw_and_beam_seas_no_surge_pitch_yaw(rao6):
    w = rao6.omega_rad_s
    largest = np.abs(np.stack([rao6.transfer(w, mu) for mu in ALL_MU])).max(axis=(0, 2))   # per dof
    for mu, dofs in ((0.0, (SWAY, ROLL, YAW)), (180.0, (SWAY, ROLL, YAW)), (90.0, (SURGE, PITCH, YAW))):
        h = np.abs(rao6.transfer(w, mu))
        for j in dofs:
            assert h[j].max() <= 1e-6 * largest[j], (mu, DOFS6[j])
    # and they do move in oblique seas: yaw at 45 deg is a tenth of its largest value or more
    assert np.abs(rao6.transfer(w, 45.0)[YAW]).max() >= 0.1 * largest[YAW]


def test_the_box_is_also_symmetric_fore_and_aft(rao6):
    """μ -> 180° - μ mirrors the box about x = 0 (through the CoG): surge, pitch and yaw change
    sign, sway, heave and roll stay. Not used by the reader: a check of the computed directions."""
    w = rao6.omega_rad_s
    largest = np.abs(np.stack([rao6.transfer(w, mu) for mu in ALL_MU])).max(axis=(0, 2))
    fore_aft = np.array([-1.0, 1.0, 1.0, 1.0, -1.0, -1.0])
    for mu in np.arange(0.0, 181.0, 15.0):
        diff = np.abs(rao6.transfer(w, 180.0 - mu) - fore_aft[:, None] * rao6.transfer(w, mu))
        assert np.all(diff.max(axis=1) <= 1e-4 * largest), mu


@pytest.mark.parametrize('mu', ALL_MU)
def test_long_wave_limits_follow_the_water(rao6, mu):
    """At 0.1 rad/s (λ = 6.2 km) the hull heaves with the surface, surges and sways with the
    particle orbit (displacement a n̂ sin(.) along the travel direction n̂ = -(cos μ, sin μ), i.e.
    +90° lead times (cos μ, sin μ)), rolls with the slope ∂ζ/∂y = k sin μ (+90°) and pitches bow
    down with -∂ζ/∂x = k cos μ (-90°). The weak mooring adds 4.6 % to surge and sway there."""
    w = 0.1
    k = w * w / G
    h = rao6.transfer(w, mu)[:, 0]
    c, s = math.cos(math.radians(mu)), math.sin(math.radians(mu))
    assert h[HEAVE] == pytest.approx(1.0, abs=0.01)
    assert h[SURGE] == pytest.approx(1j * c, abs=0.06)
    assert h[SWAY] == pytest.approx(1j * s, abs=0.06)
    assert h[ROLL] == pytest.approx(1j * k * s, abs=0.05 * k)
    assert h[PITCH] == pytest.approx(-1j * k * c, abs=0.05 * k)
    # yaw turns with the water's lateral displacement along the hull, ∂ξ_y/∂x = -k sin μ cos μ
    # (180° from the wave), by about 1.2 on this slender box
    if abs(s * c) > 0.2:
        ratio = h[YAW] / (-k * s * c)
        assert 1.0 < ratio.real < 1.4 and abs(ratio.imag) < 0.01


# --- the near field (§12.4) ----------------------------------------------------------------------

def local(near, omega, mu, side, d):
    return near.transfer_local(np.atleast_1d(omega), mu, side, d)


@pytest.mark.parametrize('side', ['launch', 'far'])
@pytest.mark.parametrize('d', [1.0, 3.0, 6.0, 12.0])
def test_near_field_long_waves_are_the_incident_wave_on_both_sides(near, side, d):
    """At 0.1 rad/s the hull is invisible: |T| -> 1, in phase with the incident wave at the point,
    and the water moves along y with the incident orbital velocity -ω sin μ."""
    w = 0.1
    elevation, velocity = local(near, np.full(ALL_MU.size, w), ALL_MU, side, d)
    np.testing.assert_allclose(elevation, 1.0, atol=0.05)
    np.testing.assert_allclose(velocity, -w * np.sin(np.radians(ALL_MU)), atol=0.05 * w)
    # the reader's transfer is relative to the CoG: the incident propagation phase is in it
    cog, _ = near.transfer(np.full(ALL_MU.size, w), ALL_MU, side, d)
    np.testing.assert_allclose(cog, elevation * incident_phase_factor(w, ALL_MU, -100.0,
                                                                      near.point_y_m(side, d)))


def test_beam_seas_short_waves_reflect_on_the_weather_side_and_are_shadowed_in_the_lee(near):
    """Beam seas from the launch side, 1.2-2.0 rad/s (λ = 43-15 m, resolved by the mesh). On the
    weather side the wave is the standing wave of a reflecting wall: elevation 2|cos kd| (≈ 2 at
    the wall, a node at d = λ/4) and velocity across the wall 2ω|sin kd| (zero at the wall), to an
    rms 0.10-0.17 m/m (elevation) and 0.08 (velocity / ω) over these frequencies (the hull's ends
    50 m away and its motions make the rest). In the lee the wave is a small remainder."""
    w = near.omega_rad_s[(near.omega_rad_s >= 1.2) & (near.omega_rad_s <= 2.0)]
    k = w * w / G

    def rms(x):
        return float(np.sqrt(np.mean(np.square(x))))

    for d in (1.0, 3.0, 6.0, 12.0):
        elevation, velocity = local(near, w, 90.0, 'launch', d)
        assert rms(np.abs(elevation) - 2.0 * np.abs(np.cos(k * d))) < 0.2, d
        if d >= 3.0:   # 1 m off the wall is within a panel (1.9 m) of it: its velocity is the least accurate
            assert rms(np.abs(velocity) / w - 2.0 * np.abs(np.sin(k * d))) < 0.15, d
        lee = np.abs(local(near, w, 90.0, 'far', d)[0])
        assert lee.max() < 0.4 and np.median(lee) < 0.2, d
    weather, _ = local(near, w, 90.0, 'launch', 1.0)
    assert np.all(np.abs(weather) > 1.75)
    # the first node near d = λ/4 from the wall and the next antinode λ/2 out (d is measured outboard)
    w16 = 1.6
    assert np.pi / 2 / (w16 * w16 / G) == pytest.approx(6.0, abs=0.1)
    assert abs(local(near, w16, 90.0, 'launch', 6.0)[0][0]) < 0.3
    assert abs(local(near, w16, 90.0, 'launch', 12.0)[0][0]) > 1.8


def test_beam_seas_from_the_far_side_put_the_launch_side_in_the_lee(near):
    """μ = 270° was computed (not mirrored): the launch side sees what the far side saw at 90°."""
    w = near.omega_rad_s
    for d in (1.0, 6.0):
        e270, v270 = local(near, w, 270.0, 'launch', d)
        e90, v90 = local(near, w, 90.0, 'far', d)
        np.testing.assert_allclose(e270, e90, atol=1e-6)
        np.testing.assert_allclose(v270, -v90, atol=1e-6)
    short = (w >= 1.0) & (w <= 2.0)
    assert np.abs(local(near, w[short], 270.0, 'launch', 1.0)[0]).max() < 0.4


@pytest.mark.parametrize('mu', [0.0, 180.0])
def test_head_and_following_seas_give_both_sides_the_same_wave(near, mu):
    w = near.omega_rad_s
    for d in (1.0, 3.0, 6.0, 12.0):
        e_launch, v_launch = local(near, w, mu, 'launch', d)
        e_far, v_far = local(near, w, mu, 'far', d)
        np.testing.assert_allclose(e_far, e_launch, atol=1e-6)
        np.testing.assert_allclose(v_far, -v_launch, atol=1e-6)   # mirror images: velocity along y flips
    # and the wave passing along the side is within 20 % of the incident one where the mesh resolves
    # it, except at the heave resonance, whose radiated waves interfere (|T| = 0.69 at 0.50 rad/s in
    # following seas; the pitch radiation gives 0.81 at 0.72 rad/s in head seas, 100 m from the CoG)
    plain = (w <= 1.6) & ((w < 0.4) | (w > 0.6))
    np.testing.assert_allclose(np.abs(local(near, w[plain], mu, 'launch', 1.0)[0]), 1.0, atol=0.2)
