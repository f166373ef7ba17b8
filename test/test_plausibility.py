"""Plausibility bounds on FPSO CoG motion (rescue_craft_sim.vessel.plausibility; pure core, no ROS).

- the shipped bounds are the documented derivation (10 x sea state 9 through the shipped RAOs);
- they are far beyond every sea state of the table, yet 1e6 m sway fails;
- a check names the bound a sample breaks and counts per bound; NaN breaks its bound;
- a bad bounds file is an error naming the file and the key.
"""
from __future__ import annotations

import math

import pytest

from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.vessel.plausibility import (BOUND_NAMES, MotionBounds, MotionPlausibility, derived_bounds,
                                           load_motion_bounds, round_up_2sf,
                                           significant_motion_amplitudes)
from rescue_craft_sim.sea.sea_states import load_sea_state_table

CALM = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


def test_shipped_bounds_are_the_documented_derivation():
    shipped = load_motion_bounds()
    assert {name: getattr(shipped, name) for name in shipped.names()} == derived_bounds(10.0)


def test_bounds_are_far_beyond_every_sea_state_of_the_table():
    shipped = load_motion_bounds()
    for number, sea in load_sea_state_table().items():
        for tp_s in (sea.tp_s, 0.8 * sea.tp_s, 1.2 * sea.tp_s):
            significant = significant_motion_amplitudes(sea.with_changes(tp_s=tp_s))
            for name, value in significant.items():
                # The 3-hour maximum is ~1.9 x the significant amplitude: keep >= 2.5 x that.
                assert getattr(shipped, name) >= 5.0 * value, (number, tp_s, name, value)


def test_a_sea_state_9_record_passes_and_absurd_values_fail():
    shipped = load_motion_bounds()
    significant = significant_motion_amplitudes()
    check = MotionPlausibility(shipped)
    extreme = [[2.0 * significant[BOUND_NAMES[(kind, dof)]] for dof in ('sway', 'heave', 'roll')]
               for kind in ('displacement', 'velocity', 'acceleration')]
    assert check.check(*extreme) == []
    found = check.check((1e6, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    assert [v.bound for v in found] == ['sway_m']
    assert 'sway_m' in found[0].reason and '1e+06' in found[0].reason and '54' in found[0].reason
    # Each bound, one at a time, is named by what breaks it.
    for (kind, dof), name in BOUND_NAMES.items():
        sample = [list(axis) for axis in CALM]
        sample[('displacement', 'velocity', 'acceleration').index(kind)][('sway', 'heave', 'roll').index(dof)] = \
            -1.01 * getattr(shipped, name)  # symmetric: a negative value breaks it too
        assert [v.bound for v in check.violations(*sample)] == [name]


def test_counts_per_bound_and_in_total():
    check = MotionPlausibility()
    assert check.is_plausible(*CALM)
    check.check((1e6, 1e3, 0.0), CALM[1], CALM[2])   # two bounds, one sample
    check.check((1e6, 0.0, 0.0), CALM[1], CALM[2])
    check.check(CALM[0], (0.0, 0.0, 10.0), CALM[2])
    assert check.checked == 4 and check.rejected == 3
    assert check.counts['sway_m'] == 2 and check.counts['heave_m'] == 1 and check.counts['roll_rate_rad_s'] == 1
    assert check.last_violation.bound == 'roll_rate_rad_s'
    counters = check.counters()
    assert counters['implausible_samples'] == 3 and counters['implausible.sway_m'] == 2
    assert sum(v for k, v in counters.items() if k.startswith('implausible.')) == 4


def test_non_finite_values_break_their_bound():
    check = MotionPlausibility()
    found = check.check((0.0, math.nan, 0.0), (0.0, 0.0, math.inf), CALM[2])
    assert [v.bound for v in found] == ['heave_m', 'roll_rate_rad_s']
    assert 'not finite' in found[0].reason
    with pytest.raises(ValueError, match='3 components'):
        check.check((0.0, 0.0), CALM[1], CALM[2])


def test_round_up_never_shrinks_a_bound():
    assert round_up_2sf(53.77) == 54.0
    assert round_up_2sf(1.421) == pytest.approx(1.5)
    assert round_up_2sf(0.6297) == pytest.approx(0.63)
    assert round_up_2sf(14.0) == pytest.approx(14.0)


@pytest.mark.parametrize('text, message', [
    ('bounds: {sway_m: 54.0}\n', "missing key 'heave_m'"),
    ('bounds: {sway_m: 54.0, swey_m: 1.0}\n', "unknown key 'swey_m'"),
    ('sway_m: 54.0\n', 'needs exactly one mapping "bounds"'),
])
def test_bad_bounds_file_names_file_and_key(tmp_path, text, message):
    path = tmp_path / 'bounds.yaml'
    path.write_text(text)
    with pytest.raises(ParameterError) as error:
        load_motion_bounds(path)
    assert message in str(error.value) and str(path) in str(error.value)


def test_non_positive_or_non_numeric_bound_is_rejected(tmp_path):
    good = {name: getattr(load_motion_bounds(), name) for name in load_motion_bounds().names()}
    for bad in (0.0, -1.0, '"big"', '.nan'):
        values = dict(good, heave_m=bad)
        path = tmp_path / 'bounds.yaml'
        path.write_text('bounds:\n' + ''.join(f'  {k}: {v}\n' for k, v in values.items()))
        with pytest.raises(ParameterError, match='heave_m'):
            load_motion_bounds(path)
    assert isinstance(load_motion_bounds(), MotionBounds)


def test_row_form_for_the_motion_window():
    """``MotionBounds.violation(row)`` takes the advisor window's (t, d3, v3, a3) rows."""
    bounds = load_motion_bounds()
    assert bounds.violation([12.5] + [0.0] * 9) is None
    reason = bounds.violation([12.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0])
    assert reason is not None and 'roll_accel_rad_s2' in reason
    assert 'sway_m' in bounds.violation([0.0, 1e6] + [0.0] * 8)
