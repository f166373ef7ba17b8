"""The lee (MODEL.md §12.7): the same sea judged for the davit on each side and at other headings.

The side and heading transformation is one pure function (decision.lee.relative_directions);
the advice is ensembles judged by the policy, the same as ``predict`` run directly with the
transformed directions on the same seeds."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.craft.simulation import load_launch_config
from rescue_craft_sim.decision.advisory import Advisory, advisory_from_prediction
from rescue_craft_sim.decision.lee import (Alternative, LeeAdvice, config_for, held_alternative, judge, lee_advice,
                                           lee_side, other_side, relative_directions, wrap_deg)
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.limits import load_limit_policy
from rescue_craft_sim.decision.prediction import ensemble_seeds, predict_launch
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import WaveSettings, realise_waves

SEA4 = sea_state_by_number(4)


# --- the transformation ----------------------------------------------------------------

def test_the_launch_side_at_the_heading_held_is_the_settings_themselves() -> None:
    waves = WaveSettings(direction_deg=60.0, spreading_n=4.0)
    assert relative_directions(waves, 'port', 'port', 0.0) is waves
    config = load_launch_config('conventional')
    assert config_for(config, 'port', 0.0) is config


def test_the_other_side_sees_every_direction_mirrored() -> None:
    """MODEL.md §12.1: directions are positive towards the davit's own side, so the other davit
    sees μ as −μ: the v4 beam sea from the launch side is from the far side (270°) there."""
    waves = WaveSettings(direction_deg=90.0, swell_hs_m=1.0, swell_direction_deg=200.0, wind_direction_deg=30.0)
    far = relative_directions(waves, 'port', 'starboard')
    assert (far.direction_deg, far.swell_direction_deg, far.wind_direction_deg) == (270.0, 160.0, 330.0)
    assert far.directions_mirrored
    back = relative_directions(far, 'starboard', 'port')
    assert (back.direction_deg, back.swell_direction_deg, back.wind_direction_deg) == (90.0, 200.0, 30.0)
    assert not back.directions_mirrored
    following = relative_directions(WaveSettings(direction_deg=90.0), 'port', 'starboard')
    assert following.wind_direction_deg is None and following.wind_from_deg == 270.0   # the wind follows its sea


@pytest.mark.parametrize('launch_side, offset, expected', [
    ('port', 30.0, 120.0),       # bow to starboard: a port beam sea moves aft on the port side
    ('port', -30.0, 60.0),
    ('starboard', 30.0, 60.0),   # bow to starboard: a starboard beam sea moves forward
    ('starboard', -30.0, 120.0),
])
def test_a_heading_offset_is_a_true_heading_change_clockwise_positive(launch_side: str, offset: float,
                                                                      expected: float) -> None:
    """μ = Θ − ψ (MODEL.md §12.1) with ψ → ψ + δ; μ positive towards the davit's side."""
    waves = WaveSettings(direction_deg=90.0, swell_direction_deg=10.0, wind_direction_deg=350.0)
    turned = relative_directions(waves, launch_side, launch_side, offset)
    sign = 1.0 if launch_side == 'port' else -1.0
    assert turned.direction_deg == expected
    assert turned.swell_direction_deg == wrap_deg(10.0 + sign * offset)
    assert turned.wind_direction_deg == wrap_deg(350.0 + sign * offset)


def test_side_and_heading_compose_as_the_geometry_says() -> None:
    """A port beam sea, the ship turned 30° to starboard: the sea comes from 120° clockwise to
    port of the bow, which for the starboard davit is −120° = 240°, whichever way it is computed."""
    waves = WaveSettings(direction_deg=90.0)
    direct = relative_directions(waves, 'port', 'starboard', 30.0)
    via_starboard = relative_directions(relative_directions(waves, 'port', 'starboard'), 'starboard', 'starboard',
                                        30.0)
    assert direct.direction_deg == via_starboard.direction_deg == 240.0
    with pytest.raises(ValueError):
        relative_directions(waves, 'port', 'port', 200.0)
    with pytest.raises(ValueError):
        relative_directions(waves, 'port', 'aft')


def test_the_mirrored_realisation_is_the_same_sea_component_by_component() -> None:
    """The far davit's sea is the mirror image of the same draws: frequencies, amplitudes and
    phases unchanged, every component from −θ_i; a heading offset turns every θ_i by the same."""
    waves = WaveSettings(direction_deg=60.0, spreading_n=4.0, swell_hs_m=1.0, swell_direction_deg=200.0)
    held = realise_waves(SEA4, 7, waves)
    far = realise_waves(SEA4, 7, relative_directions(waves, 'port', 'starboard'))
    turned = realise_waves(SEA4, 7, relative_directions(waves, 'port', 'port', 15.0))
    assert held.direction_deg is not None and far.direction_deg is not None and turned.direction_deg is not None
    for other in (far, turned):
        np.testing.assert_array_equal(other.omega_rad_s, held.omega_rad_s)
        np.testing.assert_array_equal(other.amplitude_m, held.amplitude_m)
        np.testing.assert_array_equal(other.phase_rad, held.phase_rad)
    assert np.ptp(held.direction_deg[:256]) > 30.0   # spread: the mirror is not just the mean's
    np.testing.assert_allclose(np.mod(far.direction_deg + held.direction_deg + 1e-9, 360.0), 1e-9, atol=1e-9)
    np.testing.assert_allclose(np.mod(turned.direction_deg - held.direction_deg, 360.0), 15.0, atol=1e-9)


def test_the_lee_is_the_side_the_dominant_sea_does_not_come_from() -> None:
    assert lee_side(WaveSettings(direction_deg=90.0), 'port', SEA4.hs_m) == 'starboard'
    assert lee_side(WaveSettings(direction_deg=250.0), 'port', SEA4.hs_m) == 'port'
    assert lee_side(WaveSettings(direction_deg=0.0), 'port', SEA4.hs_m) is None
    assert lee_side(WaveSettings(direction_deg=180.0), 'starboard', SEA4.hs_m) is None
    swell = WaveSettings(direction_deg=90.0, swell_hs_m=3.0, swell_direction_deg=300.0)
    assert lee_side(swell, 'port', SEA4.hs_m) == 'port'      # the higher swell from the far side sets it
    assert other_side('port') == 'starboard' and other_side('starboard') == 'port'


# --- the advice is ensembles -------------------------------------------------------------

def test_the_advice_judges_each_side_and_heading_on_the_same_seeds() -> None:
    """A stand-in ensemble records what it was asked: the held launch is not run again, each
    (offset, side) is run once with relative_directions' sea and the side judged."""
    config = load_launch_config('conventional', overrides={'waves': {'direction_deg': 90.0}})
    policy = load_limit_policy()
    seeds = ensemble_seeds(1, 3)
    asked = []

    def stand_in(cfg, sea, seeds_, policy_, *, design, **kwargs):
        asked.append((cfg.fpso.launch_side, cfg.waves.direction_deg, tuple(seeds_), design))
        return predict_launch(cfg, sea, seeds_, policy_, design=design, simulate=lambda *a, **k: [])

    prediction = stand_in(config, SEA4, seeds, policy, design='conventional')
    held = held_alternative(config, prediction, advisory_from_prediction(prediction, policy, 0.0))
    asked.clear()
    advice = lee_advice(config, SEA4, seeds, policy, held, both_sides=True, heading_offsets_deg=(-30.0, 30.0),
                        predict=stand_in)
    assert asked == [('starboard', 270.0, seeds, 'conventional'),
                     ('port', 60.0, seeds, 'conventional'), ('starboard', 300.0, seeds, 'conventional'),
                     ('port', 120.0, seeds, 'conventional'), ('starboard', 240.0, seeds, 'conventional')]
    assert [a.side for a in advice.sides] == ['port', 'starboard'] and advice.lee == 'starboard'
    assert [(a.heading_offset_deg, a.side) for a in advice.headings] == [
        (-30.0, 'port'), (-30.0, 'starboard'), (30.0, 'port'), (30.0, 'starboard')]
    assert all(a.level == Level.NO_GO for a in advice.sides + advice.headings)   # no run: never GO
    assert advice.sentence() == 'NO-GO now on the port davit; no side or heading judged is better'


def _criteria_of(summary: dict) -> dict:
    return {name: (item['p_exceed'], item['p_upper'], item['caution_p_exceed'], item['caution_p_upper'])
            for name, item in summary['criteria'].items()}


def test_the_advice_equals_predict_run_directly_with_the_transformed_directions(capsys) -> None:
    """`predict --sides both --heading-offsets 30`: the starboard davit at +30° is the ensemble that
    `predict` gives for that davit with the directions relative_directions names (same seeds)."""
    common = ['predict', '--sea-state', '4', '--runs', '4', '--seed', '3', '--spreading', '4', '--swell-hs', '0.8',
              '--swell-dir', '200', '--wind-dir', '60', '--json']
    assert cli.main(common + ['--sides', 'both', '--heading-offsets', '30']) == 0
    advice = json.loads(capsys.readouterr().out)
    entry = next(e for e in advice['heading_advice'] if e['side'] == 'starboard' and e['heading_offset_deg'] == 30.0)
    waves = relative_directions(load_launch_config('conventional', overrides={'waves': {
        'spreading_n': 4.0, 'swell_hs_m': 0.8, 'swell_direction_deg': 200.0, 'wind_direction_deg': 60.0}}).waves,
        'port', 'starboard', 30.0)
    assert (entry['wave_dir_deg'], entry['swell_dir_deg'], entry['wind_dir_deg']) == (240.0, 130.0, 270.0)
    assert (waves.direction_deg, waves.swell_direction_deg, waves.wind_direction_deg) == (240.0, 130.0, 270.0)
    direct = ['predict', '--sea-state', '4', '--runs', '4', '--seed', '3', '--spreading', '4', '--swell-hs', '0.8',
              '--wave-dir', '240', '--swell-dir', '130', '--wind-dir', '270', '--set', 'fpso.launch_side=starboard',
              '--set', 'waves.directions_mirrored=true', '--json']
    assert cli.main(direct) == 0
    alone = json.loads(capsys.readouterr().out)
    assert entry['level'] == alone['level'] and entry['reason'] == alone['reason']
    assert entry['limiting_criterion'] == alone['limiting_criterion']
    assert {n: tuple(v[k] for k in ('p_exceed', 'p_upper', 'caution_p_exceed', 'caution_p_upper'))
            for n, v in entry['criteria'].items()} == _criteria_of(alone)
    held = advice['sides'][0]
    assert held['side'] == 'port' and held['level'] == advice['level'] and held['reason'] == advice['reason']


def test_the_cli_reads_negative_offset_lists_and_refuses_bad_ones(capsys) -> None:
    assert cli.attach_number_lists(['predict', '--heading-offsets', '-30,-15,15,30']) == [
        'predict', '--heading-offsets=-30,-15,15,30']
    args = cli.build_parser().parse_args(cli.attach_number_lists(['predict', '--heading-offsets', '-30,15']))
    assert args.heading_offsets == (-30.0, 15.0)
    for bad in ('-30,abc', '200'):
        assert cli.main(['predict', '--heading-offsets', bad]) == 2
        assert '--heading-offsets' in capsys.readouterr().err


def test_in_a_beam_sea_the_far_side_is_the_lee_and_not_worse() -> None:
    """The physics: a long-crested beam sea from the launch side, sea state 4, the conventional
    davit, the hull's near field at the craft: the weather side is NO-GO, and the far side (lee)
    is no worse, criterion by criterion in the share of runs reaching NO-GO (same seeds)."""
    config = load_launch_config('conventional', overrides={'waves': {'near_field': 'bem'}})
    policy = load_limit_policy()
    seeds = ensemble_seeds(1, 20)
    weather = judge(config, SEA4, seeds, policy, 'port')
    lee = judge(config, SEA4, seeds, policy, 'starboard')
    assert lee_side(config.waves, 'port', SEA4.hs_m) == 'starboard'
    assert weather.level in (Level.CAUTION, Level.NO_GO)
    assert lee.level.severity <= weather.level.severity
    limiting = weather.limiting_criterion
    assert lee.prediction.criteria[limiting].p_exceed <= weather.prediction.criteria[limiting].p_exceed
    assert math.isfinite(lee.prediction.criteria[limiting].p50)


def test_the_advice_line_names_the_best_alternatives_only() -> None:
    """MODEL.md §12.7's form: "NO-GO now; GO on the starboard davit; or GO at heading +30°"."""
    def alternative(side: str, offset: float, level: Level) -> Alternative:
        return Alternative(side, offset, WaveSettings(), None, Advisory(level, f'{level}: ...', {}, 0.0))  # type: ignore[arg-type]

    held = alternative('port', 0.0, Level.NO_GO)
    sides = [held, alternative('starboard', 0.0, Level.GO)]
    headings = [alternative('port', -30.0, Level.CAUTION), alternative('port', 30.0, Level.GO),
                alternative('starboard', 30.0, Level.GO)]
    assert LeeAdvice(held, sides, headings, 'starboard').sentence() == (
        'NO-GO now on the port davit; GO on the starboard davit; or GO at heading +30°; '
        'or GO at heading +30° on the starboard davit')
    assert LeeAdvice(held, sides[:1], headings[:1], 'starboard').sentence() == (
        'NO-GO now on the port davit; CAUTION at heading -30°')
    go = alternative('port', 0.0, Level.GO)
    assert LeeAdvice(go, [go, sides[1]], [], 'starboard').sentence() == 'GO now on the port davit'
