"""The heading and the wave direction from topics, in process (no DDS; MODEL.md §12.1, §12.7).

A sea from 300° true on a port davit's FPSO heading 0° comes from 60° relative (bow quartering
on the launch side: test_lee_live's case); turned to 30° it is beam-on (90°). The advisor,
fed motion on a manual clock, takes the relative direction from ``fpso/heading`` and
``wave_direction``, says STALE naming a missing or old one (the advisory too: it rests on
them), refuses and counts what it cannot use, and after a turn by more than
``direction_change_deg`` publishes STALE for the advisory (never a GO on the old relative
direction) and judges it and the lee advice again.
"""
from __future__ import annotations

import math

import pytest

from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.live.direction_input import (DirectionInput, TrueDirections, angle_change_deg, relative_waves,
                                                   same_directions)
from rescue_craft_sim.vessel.ship_frame import (relative_direction_deg, scenario_true_directions_deg,
                                                true_direction_deg)
from test_lee_live import Fed

NAN = float('nan')
TOPICS = {'davits': 'port,starboard', 'wave_direction_input': 'topic', 'heading_input': 'topic'}


@pytest.mark.parametrize('true_deg, heading_deg, side, relative_deg', [
    (270.0, 0.0, 'port', 90.0),          # from the west, heading north: the port beam
    (270.0, 0.0, 'starboard', 270.0),    # ... the far side of a starboard davit
    (0.0, 0.0, 'port', 0.0),             # head sea
    (180.0, 0.0, 'starboard', 180.0),    # following
    (300.0, 0.0, 'port', 60.0),          # port bow quartering
    (300.0, 30.0, 'port', 90.0),         # turned 30° to starboard: beam-on
    (90.0, 45.0, 'starboard', 45.0),     # from the east, heading north-east: starboard bow
    (10.0, 350.0, 'starboard', 20.0),    # across north
])
def test_true_and_relative_directions_convert_both_ways(true_deg, heading_deg, side, relative_deg) -> None:
    assert relative_direction_deg(true_deg, heading_deg, side) == pytest.approx(relative_deg)
    assert true_direction_deg(relative_deg, heading_deg, side) == pytest.approx(true_deg)


def test_a_scenarios_true_directions_are_its_relative_ones_on_its_heading() -> None:
    # fpso_motion's wave_direction: heading 30, port davit, wind sea on the beam (90), swell
    # from ahead (0), the wind with the sea; no swell: NaN
    sea, swell, wind = scenario_true_directions_deg(90.0, 0.0, None, 30.0, 'port')
    assert (sea, swell) == (pytest.approx(300.0), pytest.approx(30.0)) and math.isnan(wind)
    assert relative_direction_deg(sea, 30.0, 'port') == pytest.approx(90.0)
    sea, swell, wind = scenario_true_directions_deg(90.0, None, 90.0, 30.0, 'starboard')
    assert sea == wind == pytest.approx(120.0) and math.isnan(swell)


def test_the_conversion_round_trips_on_a_grid() -> None:
    for side in ('port', 'starboard'):
        for heading_deg in range(0, 360, 35):
            for true_deg in range(0, 360, 25):
                relative = relative_direction_deg(true_deg, heading_deg, side)
                assert 0.0 <= relative < 360.0
                assert angle_change_deg(true_direction_deg(relative, heading_deg, side), true_deg) < 1e-9
    # a turn to starboard moves a port davit's sea towards the beam, a starboard davit's away
    assert relative_direction_deg(300.0, 10.0, 'port') == pytest.approx(70.0)
    assert relative_direction_deg(60.0, 10.0, 'starboard') == pytest.approx(50.0)


def inputs(**overrides) -> DirectionInput:
    settings = dict(heading_input='topic', heading_deg=0.0, heading_stale_after_s=5.0, wave_direction_input='topic',
                    wave_direction_stale_after_s=180.0, direction_change_deg=10.0)
    settings.update(overrides)
    return DirectionInput(**settings)


@pytest.mark.parametrize('directions, kind', [
    (TrueDirections(NAN, NAN, NAN, 10.0), 'non_finite'),
    (TrueDirections(math.inf, NAN, NAN, 10.0), 'non_finite'),
    (TrueDirections(200.0, -math.inf, NAN, 10.0), 'non_finite'),
    (TrueDirections(360.0, NAN, NAN, 10.0), 'out_of_range'),
    (TrueDirections(-5.0, NAN, NAN, 10.0), 'out_of_range'),
    (TrueDirections(200.0, 400.0, NAN, 10.0), 'out_of_range'),
    (TrueDirections(200.0, NAN, NAN, 0.0), 'unstamped'),
    (TrueDirections(200.0, NAN, NAN, 50.0), 'future_stamp'),
])
def test_a_wave_direction_that_cannot_be_used_is_refused_and_counted(directions, kind) -> None:
    held = inputs()
    assert held.on_wave_direction(directions, now_s=10.0, steady_s=10.0) == kind
    assert held.refused[kind] == 1 and sum(held.refused.values()) == 1
    assert held.wave is None   # never used
    assert held.wave_missing(10.0, 10.0) == 'STALE: no wave direction on wave_direction (wave_direction_input: topic)'


def test_a_wave_direction_goes_old_by_its_stamp_or_its_arrival() -> None:
    held = inputs()
    assert held.on_wave_direction(TrueDirections(300.0, NAN, NAN, 100.0), now_s=110.0, steady_s=110.0) is None
    assert held.wave_missing(200.0, 200.0) is None
    assert held.wave_missing(281.0, 200.0) == ('STALE: wave direction on wave_direction is 181.0 s old '
                                               '(wave_direction_stale_after_s 180 s)')   # by its stamp
    assert 'is 191.0 s old' in held.wave_missing(200.0, 301.0)   # a stopped /clock cannot hold it fresh
    assert held.on_heading(NAN, 1.0) is False and held.heading_refused == 1 and held.heading is None


def test_a_turn_is_more_than_the_threshold_from_what_was_derived() -> None:
    held = inputs()
    reference = (0.0, TrueDirections(300.0, NAN, NAN, 1.0))
    assert held.moved(None, reference)
    assert not held.moved(reference, (9.0, TrueDirections(300.0, NAN, NAN, 2.0)))
    assert not held.moved(reference, (350.0, TrueDirections(309.0, NAN, NAN, 2.0)))   # across north
    assert held.moved(reference, (11.0, reference[1]))
    assert held.moved(reference, (0.0, TrueDirections(289.0, NAN, NAN, 2.0)))
    assert held.moved(reference, (0.0, TrueDirections(300.0, 200.0, NAN, 2.0)))   # a swell direction appears


def test_the_topics_directions_become_the_relative_parameters() -> None:
    parameters = {'direction_deg': 90.0, 'swell_direction_deg': 45.0, 'wind_direction_deg': 100.0}
    waves = relative_waves((30.0, TrueDirections(300.0, NAN, NAN, 1.0)), 'port', parameters)
    assert waves == {'direction_deg': 90.0, 'swell_direction_deg': 45.0, 'wind_direction_deg': None}
    waves = relative_waves((30.0, TrueDirections(300.0, 240.0, 330.0, 1.0)), 'starboard', parameters)
    assert waves == {'direction_deg': pytest.approx(270.0), 'swell_direction_deg': pytest.approx(210.0),
                     'wind_direction_deg': pytest.approx(300.0)}


def test_a_round_trip_is_the_same_sea() -> None:
    relative = relative_direction_deg(true_direction_deg(45.0, 33.3, 'port'), 33.3, 'port')
    assert same_directions({'direction_deg': 45.0, 'wind_direction_deg': None}, {'direction_deg': relative,
                                                                                  'wind_direction_deg': None})
    assert not same_directions({'direction_deg': 45.0}, {'direction_deg': 45.01})
    assert not same_directions({'direction_deg': 45.0, 'wind_direction_deg': None},
                               {'direction_deg': 45.0, 'wind_direction_deg': 45.0})


def wave(fed: Fed, true_deg: float) -> None:
    step, refused = fed.core.on_wave_direction(TrueDirections(true_deg, NAN, NAN, fed.clock.now))
    assert refused is None
    fed.take(step)


def test_missing_inputs_name_their_topic_and_the_advisory_is_stale_until_they_speak() -> None:
    """With the directions from topics the advisory rests on them: until both are heard it is
    STALE naming the one missing (never a GO on the parameters' direction), then it is
    predicted on the relative direction they give."""
    fed = Fed(2, TOPICS, directions={'direction_deg': 90.0})
    fed.run(3.0)
    assert fed.last('advisory').reason == ('STALE: no FPSO heading on fpso/heading (heading_input: topic): '
                                           'the relative wave direction is not known')
    assert fed.last('lee').reason.startswith('STALE: the advisory is STALE (no FPSO heading on fpso/heading')
    fed.take(fed.core.on_heading(0.0))
    fed.run(fed.clock.now + 2.0)
    assert fed.last('advisory').reason == ('STALE: no wave direction on wave_direction (wave_direction_input: '
                                           'topic): the relative wave direction is not known')
    assert {a.level for k, a in fed.published if k == 'advisory'} == {Level.STALE}
    step, refused = fed.core.on_wave_direction(TrueDirections(NAN, NAN, NAN, fed.clock.now))
    assert refused == 'non_finite' and fed.core.counters()['wave_direction_refused_non_finite'] == 1
    predictions = fed.core.predictions
    wave(fed, 300.0)   # both heard: 60 deg relative, predicted once, at the next check
    fed.run(fed.clock.now + 0.2)
    assert fed.core.predictions == predictions + 1
    assert fed.core.advisor.launch_config.waves.direction_deg == pytest.approx(60.0)
    assert fed.last('advisory').level != Level.STALE, fed.last('advisory').reason


def test_a_silent_gyro_makes_the_advisory_stale_and_its_return_predicts_again() -> None:
    """The FPSO may turn while its gyro is silent: the advisory for the heading held does not
    stand on the last heading heard once it is older than heading_stale_after_s (5 s)."""
    fed = Fed(2, TOPICS, directions={'direction_deg': 90.0})
    wave(fed, 300.0)
    fed.take(fed.core.on_heading(0.0))
    fed.run(fed.clock.now + 1.0)
    assert fed.last('advisory').level != Level.STALE
    fed.run(fed.clock.now + 5.0)   # motion goes on, the gyro is silent
    stale = fed.last('advisory')
    assert stale.level == Level.STALE and stale.reason.startswith('STALE: FPSO heading on fpso/heading is ')
    assert stale.reason.endswith(' s old (heading_stale_after_s 5 s): the relative wave direction is not known')
    predictions = fed.core.predictions
    fed.take(fed.core.on_heading(0.0))   # back, the same heading: predicted again, not kept
    fed.run(fed.clock.now + 0.3)
    assert fed.core.predictions == predictions + 1 and fed.last('advisory').level != Level.STALE


def test_a_turn_makes_the_advisory_and_the_lee_advice_stale_then_judges_them_again() -> None:
    fed = Fed(2, TOPICS, directions={'direction_deg': 90.0})
    wave(fed, 300.0)
    fed.take(fed.core.on_heading(0.0))   # the first heading: 60° relative, not the parameters' 90°
    fed.run(fed.clock.now + 1.0)
    assert fed.core.advisor.launch_config.waves.direction_deg == pytest.approx(60.0)
    lee = fed.last('lee')
    assert lee.level != Level.STALE, lee.reason   # judged (inline: the harness runs the job at once)
    assert lee.values['side.port.wave_dir_deg'] == '60' and lee.values['side.starboard.wave_dir_deg'] == '300'
    assert fed.last('advisory').level != Level.STALE   # a prediction on 60°

    before = len(fed.published)
    fed.take(fed.core.on_heading(6.0))   # under direction_change_deg: nothing judged again
    assert not fed.published[before:] or all(a.level == lee.level for _, a in fed.published[before:])
    assert fed.core.advisor.launch_config.waves.direction_deg == pytest.approx(60.0)

    before = len(fed.published)
    fed.take(fed.core.on_heading(30.0))   # the turn: the sea is beam-on now
    after = fed.published[before:]
    first_advisory = next(a for k, a in after if k == 'advisory')
    assert first_advisory.level == Level.STALE and '(60 -> 90 deg from the bow' in first_advisory.reason
    first_lee = next(a for k, a in after if k == 'lee')
    assert first_lee.level == Level.STALE and '(60 -> 90 deg from the bow' in first_lee.reason
    lee = fed.last('lee')
    assert lee.values['side.port.wave_dir_deg'] == '90' and lee.values['side.starboard.wave_dir_deg'] == '270'
    assert lee.values['heading_deg'] == '30'
    assert fed.core.advisor.launch_config.waves.direction_deg == pytest.approx(90.0)


def test_a_wave_direction_turning_on_a_fixed_heading_is_a_turn_too() -> None:
    fed = Fed(2, {**TOPICS, 'heading_input': 'fixed', 'heading_deg': 0.0}, directions={'direction_deg': 90.0})
    wave(fed, 300.0)
    fed.run(1.6)
    assert fed.core.advisor.launch_config.waves.direction_deg == pytest.approx(60.0)
    assert fed.last('advisory').level != Level.STALE
    before = len(fed.published)
    wave(fed, 315.0)   # the sea veered 15°
    first = next(a for k, a in fed.published[before:] if k == 'advisory')
    assert first.level == Level.STALE and '(60 -> 45 deg from the bow' in first.reason
    assert fed.last('lee').values['side.port.wave_dir_deg'] == '45'


def test_graph_wires_the_advisor_to_the_topics_fpso_motion_publishes() -> None:
    # lazy: the command line loads with this test only
    from rescue_craft_sim import cli
    from rescue_craft_sim.cli.commands import graph as graph_command
    args = cli.build_parser().parse_args(['graph', '--davits', 'port,starboard', '--wave-dir', '60'])
    params = graph_command._node_params(args)
    assert params['launch_advisor']['wave_direction_input'] == 'topic'
    assert params['launch_dynamics']['wave_direction_input'] == 'topic'
    assert params['launch_advisor']['heading_input'] == 'topic'
    assert params['fpso_motion']['direction_deg'] == params['launch_advisor']['direction_deg'] == 60.0
    plain = graph_command._node_params(cli.build_parser().parse_args(['graph']))
    assert 'wave_direction_input' not in plain['launch_advisor']   # no lee advice asked: the default (none)


def test_true_direction_parameters_are_made_relative_by_the_heading() -> None:
    """fpso_motion's ``direction_reference: north``: a sea from 300° true, the swell from 0°, the
    wind with the sea; on heading 0° a port davit sees the sea at 60°, turned to 30° beam-on."""
    from rescue_craft_sim.live.sea_input import relative_to_bow
    true = {'direction_deg': 300.0, 'swell_direction_deg': 0.0, 'wind_direction_deg': None, 'spreading_n': 4.0}
    on_north = relative_to_bow(true, 0.0, 'port')
    assert on_north['direction_deg'] == pytest.approx(60.0) and on_north['swell_direction_deg'] == pytest.approx(0.0)
    assert on_north['wind_direction_deg'] is None and on_north['spreading_n'] == 4.0   # the rest untouched
    turned = relative_to_bow(true, 30.0, 'port')
    assert turned['direction_deg'] == pytest.approx(90.0) and turned['swell_direction_deg'] == pytest.approx(30.0)
    assert relative_to_bow(true, 30.0, 'starboard')['direction_deg'] == pytest.approx(270.0)
    assert true['direction_deg'] == 300.0   # a copy: the parameters are not changed
