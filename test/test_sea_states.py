"""Sea states: the MODEL.md §2 table, direct input and the errors that name the field."""
from __future__ import annotations

import math

import pytest

from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.sea.sea_states import (KNOT_M_S, SeaState, load_sea_state_table,
                                         sea_state_by_number)

# MODEL.md §2: sea state -> (Hs mean m, Tp most probable s, wind mean kn, wind range kn, probability %)
MODEL_TABLE = {
    '2': (0.30, 7.5, 8.5, (7, 10), 7.2),
    '3': (0.88, 7.5, 13.5, (11, 16), 22.4),
    '4': (1.88, 8.8, 19.0, (17, 21), 28.7),
    '5': (3.25, 9.7, 24.5, (22, 27), 15.5),
    '6': (5.0, 12.4, 37.5, (28, 47), 18.7),
    '7': (7.5, 15.0, 51.5, (48, 55), 6.1),
    '8': (11.5, 16.4, 59.5, (56, 63), 1.2),
}


@pytest.mark.parametrize('number', sorted(MODEL_TABLE))
def test_table_rows_match_model(number):
    hs, tp, wind, (wind_low, wind_high), probability = MODEL_TABLE[number]
    sea = sea_state_by_number(number)
    assert (sea.hs_m, sea.tp_s, sea.wind_mean_kn) == (hs, tp, wind)
    # gust standard deviation: a quarter of the table's wind range (MODEL.md §5)
    assert sea.wind_std_kn == pytest.approx(0.25 * (wind_high - wind_low))
    assert sea.probability_pct == pytest.approx(probability)
    assert sea.spectrum == 'ittc'  # the reference study's default


def test_sea_state_0_1_uses_assumed_period_and_aliases():
    calm = sea_state_by_number(1)
    assert (calm.hs_m, calm.tp_s) == (0.05, 5.0)  # Tp 5 s is the documented assumption
    assert sea_state_by_number('0-1') == calm
    assert sea_state_by_number(0) == calm
    assert sea_state_by_number('>8') == sea_state_by_number(9)


def test_table_probabilities_cover_the_year():
    total = sum(sea.probability_pct for sea in load_sea_state_table().values())
    assert total == pytest.approx(99.85, abs=0.01)  # the source table's rounding


def test_spectrum_choice_and_units():
    sea = sea_state_by_number(5, spectrum='jonswap', gamma=7.0)
    assert (sea.spectrum, sea.gamma) == ('jonswap', 7.0)
    assert sea.omega_peak_rad_s == pytest.approx(2 * math.pi / 9.7)
    assert sea.wind_mean_m_s == pytest.approx(24.5 * KNOT_M_S)


def test_direct_input_and_calm_sea():
    sea = SeaState(hs_m=2.0, tp_s=8.0, wind_mean_kn=20.0, wind_std_kn=2.0)
    assert sea.with_changes(hs_m=0.0).hs_m == 0.0  # Hs = 0 is a valid calm sea
    assert sea.with_changes(hs_m=0.0).tp_s == 8.0


@pytest.mark.parametrize('fields, named', [
    ({'hs_m': -0.1}, 'hs_m'),
    ({'tp_s': 0.0}, 'tp_s'),
    ({'tp_s': -3.0}, 'tp_s'),
    ({'hs_m': math.nan}, 'hs_m'),
    ({'tp_s': math.nan}, 'tp_s'),
    ({'hs_m': math.inf}, 'hs_m'),
    ({'wind_mean_kn': math.nan}, 'wind_mean_kn'),
    ({'wind_mean_kn': -1.0}, 'wind_mean_kn'),
    ({'gamma': 0.5}, 'gamma'),
    ({'spectrum': 'pierson'}, 'spectrum'),
    # no sea the model means: Tp 1e308 s puts every wave outside the band (no waves: a GO),
    # Tp 1e-300 s overflows, an Hs or a wind of 1e308 overflows
    ({'tp_s': 1e308}, 'tp_s must be >= 1 and <= 30 s'),
    ({'tp_s': 1e-300}, 'tp_s must be >= 1 and <= 30 s'),
    ({'tp_s': 31.0}, 'tp_s'),
    ({'hs_m': 1e308}, 'hs_m must be >= 0 and <= 30 m'),
    ({'wind_mean_kn': 1e308}, 'wind_mean_kn'),
    ({'wind_std_kn': 1e308}, 'wind_std_kn'),
    ({'gamma': 1e308}, 'gamma'),
])
def test_bad_sea_state_names_the_field(fields, named):
    values = {'hs_m': 2.0, 'tp_s': 8.0, **fields}
    with pytest.raises(ParameterError, match=named):
        SeaState(**values)


@pytest.mark.parametrize('number', [10, '12', 'five', -1])
def test_unknown_sea_state_number(number):
    with pytest.raises(ParameterError, match=rf'unknown sea state .*{number}'):
        sea_state_by_number(number)


def test_table_file_with_missing_key_names_row_and_key(tmp_path):
    path = tmp_path / 'sea_states.yaml'
    path.write_text('sea_states:\n  "5": {hs_mean_m: 3.25, wind_range_kn: [22, 27], '
                    'wind_mean_kn: 24.5, probability_pct: 15.5}\n')
    with pytest.raises(ParameterError, match=r"sea_states\[5\].*tp_most_probable_s") as error:
        load_sea_state_table(path)
    assert str(path) in str(error.value)


def test_the_custom_sea_is_named_by_one_rule():
    from rescue_craft_sim.sea.sea_states import is_custom_sea
    assert all(is_custom_sea(name) for name in ('', ' ', 'custom', 'CUSTOM', ' Custom '))
    assert not any(is_custom_sea(name) for name in ('5', 'customs', None, 5))
