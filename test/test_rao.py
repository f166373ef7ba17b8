"""RAO tables (MODEL.md §3): the plain-text format, interpolation and errors naming file and line.

The synthetic tables are written by the ``write_rao`` fixture: two comment lines, the header
on line 3, data rows from line 4.
"""
from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from rescue_craft_sim.vessel.rao import COLUMNS, DOFS, RaoFormatError, RaoTable, load_rao_table

OMEGA = (0.2, 0.4, 0.6, 0.8)
# sway phase wraps through ±180°; heave phase falls steadily through several branches
SWAY = ((1.0, 170.0), (0.8, -170.0), (0.6, -150.0), (0.4, 170.0))   # unwrapped 170 190 210 170
HEAVE = ((1.0, -100.0), (1.0, 160.0), (0.9, 60.0), (0.5, -40.0))    # unwrapped -100 -200 -300 -400
ROLL_DEG = ((0.5, 90.0), (2.0, 100.0), (1.0, 120.0), (0.2, 130.0))


def rows():
    return [(w, *s, *h, *r) for w, s, h, r in zip(OMEGA, SWAY, HEAVE, ROLL_DEG)]


def expected(omega: float, amp_phase_deg, unwrapped_deg) -> complex:
    """Linear interpolation of amplitude and unwrapped phase, by hand."""
    amplitude = np.interp(omega, OMEGA, [a for a, _ in amp_phase_deg])
    phase = np.interp(omega, OMEGA, unwrapped_deg)
    return amplitude * cmath.exp(1j * math.radians(phase))


@pytest.fixture
def table(write_rao) -> RaoTable:
    return load_rao_table(write_rao(rows()))


def test_loads_columns_units_and_unwraps_phase(table):
    np.testing.assert_array_equal(table.omega_rad_s, OMEGA)
    assert table.amplitude[DOFS.index('roll')] == pytest.approx(np.radians([a for a, _ in ROLL_DEG]))
    assert table.amplitude[DOFS.index('sway')] == pytest.approx([a for a, _ in SWAY])
    assert np.degrees(table.phase_rad[0]) == pytest.approx([170, 190, 210, 170])
    assert np.degrees(table.phase_rad[1]) == pytest.approx([-100, -200, -300, -400])
    assert table.peak_frequency_rad_s('roll') == 0.4


def test_columns_in_any_order(write_rao):
    header = ('roll_phase_deg', 'omega_rad_s', 'heave_amp_m_per_m', 'sway_amp_m_per_m',
              'sway_phase_deg', 'roll_amp_deg_per_m', 'heave_phase_deg')
    reordered = [(r[6], r[0], r[3], r[1], r[2], r[5], r[4]) for r in rows()]
    a = load_rao_table(write_rao(reordered, header=header, name='reordered.rao'))
    b = load_rao_table(write_rao(rows()))
    np.testing.assert_allclose(a.transfer(np.linspace(0.2, 0.8, 13)),
                               b.transfer(np.linspace(0.2, 0.8, 13)))


@pytest.mark.parametrize('omega', [0.3, 0.5, 0.7, 0.4, 0.25])
def test_interpolates_amplitude_and_unwrapped_phase(table, omega):
    h = table.transfer(np.array([omega]))[:, 0]
    assert h[0] == pytest.approx(expected(omega, SWAY, [170, 190, 210, 170]), abs=1e-12)
    assert h[1] == pytest.approx(expected(omega, HEAVE, [-100, -200, -300, -400]), abs=1e-12)
    roll_rad = [(math.radians(a), p) for a, p in ROLL_DEG]
    assert h[2] == pytest.approx(expected(omega, roll_rad, [p for _, p in ROLL_DEG]), abs=1e-12)


def test_wrapped_phase_is_not_averaged_across_the_cut(table):
    """Half-way between +170° and -170° the phase is 180°; naive interpolation would give 0°."""
    sway = table.transfer(np.array([0.3]))[0, 0]
    assert sway.real == pytest.approx(-0.9)
    assert abs(sway.imag) < 1e-12


def test_zero_outside_the_table_unless_extrapolate(write_rao):
    path = write_rao(rows())
    outside = np.array([0.05, 0.1999, 0.8001, 2.0])
    assert np.all(load_rao_table(path).transfer(outside) == 0.0)
    held = load_rao_table(path, extrapolate=True).transfer(outside)
    first, last = (load_rao_table(path).transfer(np.array([w]))[:, 0] for w in (0.2, 0.8))
    np.testing.assert_allclose(held[:, 0], first)
    np.testing.assert_allclose(held[:, 1], first)
    np.testing.assert_allclose(held[:, 2], last)
    np.testing.assert_allclose(held[:, 3], last)


# --- malformed files: the error names the file, the line and the column ----------------------

def test_missing_column_is_named(write_rao):
    header = ('omega_rad_s', 'sway_amp_m_per_m', 'sway_phase_deg', 'heave_amp_m_per_m',
              'heave_phase_deg', 'roll_amp_deg_per_m')
    path = write_rao([r[:6] for r in rows()], header=header)
    with pytest.raises(RaoFormatError, match=rf"{path}:3: header lacks column 'roll_phase_deg'"):
        load_rao_table(path)


def test_unknown_column_is_named(write_rao):
    path = write_rao([(*r, 0.0) for r in rows()], header=(*COLUMNS, 'pitch_amp_deg_per_m'))
    with pytest.raises(RaoFormatError, match=rf"{path}:3: .*'pitch_amp_deg_per_m'"):
        load_rao_table(path)


@pytest.mark.parametrize('frequencies, bad_line', [((0.2, 0.4, 0.4, 0.8), 6),
                                                   ((0.2, 0.4, 0.3, 0.8), 6),
                                                   ((0.2, 0.4, 0.6, 0.1), 7)])
def test_non_increasing_frequencies_name_the_line(write_rao, frequencies, bad_line):
    table_rows = [(w, *r[1:]) for w, r in zip(frequencies, rows())]
    path = write_rao(table_rows)
    with pytest.raises(RaoFormatError, match=rf'{path}:{bad_line}: omega_rad_s must be strictly increasing'):
        load_rao_table(path)


@pytest.mark.parametrize('token, message', [('0.8x', 'malformed number'), ('1,5', 'malformed number'),
                                            ('nan', 'not finite'), ('inf', 'not finite')])
def test_malformed_number_names_file_line_and_column(write_rao, token, message):
    table_rows = rows()
    table_rows[1] = (*table_rows[1][:2], token, *table_rows[1][3:])  # sway_phase_deg on line 5
    path = write_rao(table_rows)
    with pytest.raises(RaoFormatError, match=rf"{path}:5: column 'sway_phase_deg': .*{message}"):
        load_rao_table(path)


@pytest.mark.parametrize('mutate, pattern', [
    (lambda r: r[:2] + [r[2][:6]] + r[3:], r':6: 6 values, header has 7 columns'),
    (lambda r: [(0.0, *r[0][1:])] + r[1:], r':4: omega_rad_s must be > 0'),
    (lambda r: r[:3] + [(r[3][0], r[3][1], r[3][2], -0.5, *r[3][4:])], r':7: heave_amp_m_per_m must be >= 0'),
    (lambda r: r[:1], r':3: need at least two frequency rows'),
])
def test_other_row_errors_name_the_line(write_rao, mutate, pattern):
    path = write_rao(mutate(rows()))
    with pytest.raises(RaoFormatError, match=str(path) + pattern):
        load_rao_table(path)


def test_missing_or_empty_file(tmp_path):
    with pytest.raises(RaoFormatError, match='not found'):
        load_rao_table(tmp_path / 'nothing.rao')
    empty = tmp_path / 'empty.rao'
    empty.write_text('# only a comment\n\n')
    with pytest.raises(RaoFormatError, match=rf'{empty}: no header line'):
        load_rao_table(empty)


def test_format_error_is_a_value_error():
    """The command line turns ValueErrors into a one-line message and exit status 2."""
    assert issubclass(RaoFormatError, ValueError)


# --- the shipped default table (made by scripts/make_rao_table.py) ---------------------------

def test_default_table_loads_and_roll_peaks_at_0_48_rad_s():
    table = load_rao_table()  # config/rao/generic_fpso_beam_seas.rao
    assert table.omega_rad_s[0] <= 0.2 and table.omega_rad_s[-1] >= 3.0  # covers the default band
    fine = np.linspace(table.omega_rad_s[0], table.omega_rad_s[-1], 20_001)
    roll = np.abs(table.transfer(fine)[DOFS.index('roll')])
    assert fine[np.argmax(roll)] == pytest.approx(0.48, abs=0.01)
    assert table.peak_frequency_rad_s('roll') == pytest.approx(0.48, abs=0.01)
    # long waves lift the FPSO like a cork: heave RAO -> 1 m/m at the low-frequency end
    assert abs(table.transfer(table.omega_rad_s[:1])[DOFS.index('heave'), 0]) == pytest.approx(1.0, abs=0.1)
