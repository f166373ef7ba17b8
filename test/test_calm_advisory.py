"""A flat calm is GO for both designs: derived from the physics, not forced.

Why it must be GO: with no waves and no wind the only loads beyond the craft's weight are
the lowering itself and the water entry. The winch ramps at 0.1 m/s² (0.01 g), the concept's
boom tip at 0.1 m/s² on a jerk-limited profile (its swing-out moves the craft at ~0.01 g),
and the water entry at 0.8 m/s decelerates the craft by 0.276 g (conventional) / 0.263 g
(concept) with the v4 added mass (MODEL.md §6 quotes 0.276 g from an independent
implementation). The hanging craft clears the hull by 0.55 m and nothing pushes it there,
so there is no contact. The fall wire carries its static 36.7 kN (MBL/6 = 49.7 kN) and the
concept's 6-part tackle its static 230 kN (MBL/6 = 298 kN). Every judged peak is therefore
below its CAUTION level (vertical 0.65 g, horizontal 0.20 g under the v4 policy), in every
run of the ensemble (the runs differ only in their seeds, which a calm sea ignores), and 0
of 50 gives a 95 % upper bound of 5.13 % < the 10 % trigger: GO.

Under the v3 policy (vertical CAUTION from 0.275 g) the conventional davit's 0.276 g entry
is a CAUTION: the test shows that too, so it would fail if the entry peak were not what the
physics gives.
"""
from __future__ import annotations

import json

import pytest

from rescue_craft_sim import cli


def _predict(capsys, design: str, limits: str) -> dict:
    status = cli.main(['predict', '--design', design, '--hs', '0', '--tp', '8', '--runs', '50',
                       '--limits', limits, '--json'])
    assert status == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_a_flat_calm_is_go_for_both_designs(capsys, design):
    result = _predict(capsys, design, 'v4')
    assert result['level'] == 'GO', result['reason']
    assert result['n_valid'] == 50
    entry = result['criteria']['accel_z_up_splash']
    assert 0.25 < entry['p50'] < 0.29           # the water-entry peak, g
    assert all(item['n_exceed'] == 0 for item in result['criteria'].values())


def test_the_v3_reading_makes_the_calm_conventional_entry_a_caution(capsys):
    result = _predict(capsys, 'conventional', 'v3')
    assert result['level'] == 'CAUTION'
    assert 'accel_z_up_splash' in result['reason']
