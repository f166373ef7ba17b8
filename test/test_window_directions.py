"""The window node's core takes the sea's directions from topics, in process (no DDS; MODEL.md
§12.1, §12.6).

With ``wave_direction_input: topic`` the launch_window core (launch and lift window alike)
takes the FPSO's true heading (``fpso/heading``) and the sea's true direction (``wave_direction``)
through the advisor's :class:`~rescue_craft_sim.live.direction_input.DirectionInput`: STALE
naming the missing or old input, never a window on the direction parameters; the relative
direction exactly ``relative_direction_deg`` of the topics'; a turn over ``direction_change_deg``
derives it again and searches again, jitter under it does not; refused messages counted on
``launch_window/inputs`` and never used. The default (``parameters``) ignores the topics.

The short radar of test_nodes_launch_window_contract.py (sea state 3 from the beam, r_min 20 m,
R 400 m, a scan every 0.5 s, a 20 s fit history) fed on a manual clock, searches inline.
"""
from __future__ import annotations

import math

import pytest

from rescue_craft_sim.live.clock import ManualClock
from rescue_craft_sim.live.direction_input import TrueDirections
from rescue_craft_sim.live.window import WindowCore, load_window_node_settings
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.wave_radar import WaveRadar, load_radar_settings
from rescue_craft_sim.sea.waves import load_wave_settings, realise_waves
from rescue_craft_sim.vessel.ship_frame import relative_direction_deg

SEA = sea_state_by_number('3')
SEED = 5
NAN = float('nan')
WINDOW = {'seed': SEED, 'period_s': 2.0, 'horizon_s': 5.0, 'ensemble_runs': 2, 'ensemble_candidates': 0,
          'history_s': 20.0, 'sea_state_input': 'parameters'}
TOPIC = {**WINDOW, 'wave_direction_input': 'topic'}
RADAR = {'scan_period_s': 0.5, 'r_min_m': 20.0, 'range_m': 400.0}
PARAMETER_DIRECTIONS = {'direction_deg': 60.0}   # what the parameters say: never used with the topics


@pytest.fixture(scope='module')
def radar() -> WaveRadar:
    return WaveRadar(realise_waves(SEA, SEED, load_wave_settings()), load_radar_settings(overrides=RADAR), seed=SEED)


def topic_core(clock: ManualClock, **changes) -> WindowCore:
    return WindowCore(load_window_node_settings({**TOPIC, **changes}), SEA, clock,
                      directions=PARAMETER_DIRECTIONS, launch_side='port')


def feed(core: WindowCore, clock: ManualClock, radar: WaveRadar, first: int, last: int,
         heading_deg: float = NAN) -> list:
    """Scans every 0.5 s (index k at k/2 s), the gyro with each scan when ``heading_deg`` is
    given, a search every 2 s and a check each second, as the node's timers; every output."""
    outputs = []
    for k in range(first, last + 1):
        clock.set(0.5 * k)
        assert core.on_scan(radar.scan(k))   # scan k: stamped k * 0.5 s
        if not math.isnan(heading_deg):
            core.on_heading(heading_deg)
        if k % 4 == 0:
            core.on_search_timer()
        if k % 2 == 0:
            outputs += core.on_check().outputs
    return outputs


def sea_from(true_deg: float, stamp_s: float) -> TrueDirections:
    return TrueDirections(true_deg, NAN, NAN, stamp_s)


def test_no_window_without_the_topics_then_one_on_their_relative_direction(radar) -> None:
    clock = ManualClock()
    core = topic_core(clock)
    outputs = feed(core, clock, radar, 1, 50)            # 25 s: the 20 s history is full
    assert outputs and all(o.level == 'STALE' for o in outputs)
    assert outputs[-1].message == ('STALE: no FPSO heading on fpso/heading (wave_direction_input: topic): '
                                   'the relative wave direction is not known')
    assert core.planner.keeper.window is None            # never searched on the parameters' 60 deg
    outputs = feed(core, clock, radar, 51, 54, heading_deg=0.0)
    assert outputs[-1].level == 'STALE'
    assert outputs[-1].message.startswith('STALE: no wave direction on wave_direction (wave_direction_input: topic)')
    # the sea from 270 deg true on heading 0: 90 deg relative for a port davit (the radar's beam sea)
    core.on_wave_direction(sea_from(270.0, clock.now_s()))
    assert core.directions['direction_deg'] == relative_direction_deg(270.0, 0.0, 'port') == 90.0
    assert core.config.waves.direction_deg == 90.0
    clock.set(27.5)
    assert core.on_scan(radar.scan(55))
    core.on_heading(0.0)
    outputs = core.on_check().outputs + core.on_check().outputs   # one search (inline), then its window
    window = outputs[-1]
    assert window.level != 'STALE', window.message
    assert window.message.startswith(('launch now', 'wait', 'no window'))
    assert core.inputs_values()['heading_refused_non_finite'] == 0
    # turned 30 deg to starboard: the window on 90 deg dropped, STALE saying why until a search on 120 deg
    core.on_heading(30.0)
    assert core.directions['direction_deg'] == relative_direction_deg(270.0, 30.0, 'port')
    assert core.planner.keeper.window is None and core.publication.search_wanted
    assert core.publication.check(clock.now_s()).message == (
        'STALE: the relative wave direction changed (90 -> 120 deg from the bow, from wave_direction and '
        'fpso/heading); search running')


def test_a_turn_derives_the_direction_again_and_jitter_does_not() -> None:
    clock = ManualClock(10.0)
    core = topic_core(clock)
    core.on_heading(0.0)
    core.on_wave_direction(sea_from(300.0, 10.0))
    assert core.directions['direction_deg'] == relative_direction_deg(300.0, 0.0, 'port')   # 60: port bow
    planner, generation = core.planner, core.publication.generation
    core.on_heading(7.0)                        # jitter under direction_change_deg (10): nothing moves
    core.on_wave_direction(sea_from(295.0, 10.5))
    assert core.planner is planner and core.publication.generation == generation
    assert core.directions['direction_deg'] == relative_direction_deg(300.0, 0.0, 'port')
    core.publication.search_wanted = False
    core.on_heading(30.0)                       # a turn: beam-on, searched again on it
    assert core.directions['direction_deg'] == relative_direction_deg(295.0, 30.0, 'port')
    assert core.config.waves.direction_deg == core.directions['direction_deg']
    assert core.planner is not planner and core.publication.generation > generation
    assert core.publication.search_wanted
    core.on_wave_direction(TrueDirections(295.0, 200.0, 250.0, 11.0))   # a swell and a wind given
    assert core.directions['swell_direction_deg'] == relative_direction_deg(200.0, 30.0, 'port')
    assert core.directions['wind_direction_deg'] == relative_direction_deg(250.0, 30.0, 'port')


def test_refused_messages_are_counted_and_never_used() -> None:
    clock = ManualClock(10.0)
    core = topic_core(clock)
    core.on_heading(0.0)
    core.on_wave_direction(sea_from(300.0, 10.0))
    before = dict(core.directions)
    refusals = [(sea_from(NAN, 10.0), 'non_finite'), (sea_from(400.0, 10.0), 'out_of_range'),
                (sea_from(200.0, 0.0), 'unstamped'), (sea_from(200.0, 20.0), 'future_stamp')]
    for message, kind in refusals:
        _step, refused = core.on_wave_direction(message)
        assert refused == kind
    core.on_heading(math.inf)
    assert core.directions == before
    values = core.inputs_values()
    assert values['heading_refused_non_finite'] == 1
    assert all(values[f'wave_direction_refused_{kind}'] == 1 for _m, kind in refusals)


def test_an_old_heading_or_wave_direction_is_stale_naming_it() -> None:
    clock = ManualClock(10.0)
    core = topic_core(clock)
    core.on_heading(0.0)
    core.on_wave_direction(sea_from(300.0, 10.0))
    assert core.direction_fault() is None
    clock.set(16.0)                             # the gyro silent for 6 s (heading_stale_after_s 5)
    assert core.direction_fault().startswith('STALE: FPSO heading on fpso/heading is 6.0 s old')
    core.on_heading(0.0)
    clock.set(200.0)
    core.on_heading(0.0)                        # the wave direction 190 s old (limit 180 s)
    assert core.direction_fault().startswith('STALE: wave direction on wave_direction is 190.0 s old')


def test_the_default_takes_the_parameters_and_ignores_the_topics() -> None:
    clock = ManualClock(10.0)
    core = WindowCore(load_window_node_settings(WINDOW), SEA, clock, directions=PARAMETER_DIRECTIONS,
                      launch_side='port')
    assert core.settings.wave_direction_input == 'parameters' and core.direction_fault() is None
    planner = core.planner
    core.on_heading(0.0)
    core.on_wave_direction(sea_from(200.0, 10.0))
    assert core.directions == PARAMETER_DIRECTIONS and core.planner is planner
    # switched to the topics at run time: what was heard is used at once
    core.on_parameters(load_window_node_settings(TOPIC), SEA, {'wave_direction_input'})
    assert core.directions['direction_deg'] == relative_direction_deg(200.0, 0.0, 'port')


def test_graph_gives_the_windows_the_topics_when_the_advisor_takes_them() -> None:
    # lazy: the command line loads with this test only
    from rescue_craft_sim import cli
    from rescue_craft_sim.cli.commands import graph as graph_command
    from rescue_craft_sim.supervisor.graph import LIFT_WINDOW_NODE
    args = cli.build_parser().parse_args(['graph', '--windows', '--lift-window', '--davits', 'port,starboard'])
    params = graph_command._node_params(args)
    assert params['launch_window']['wave_direction_input'] == 'topic'
    assert params[LIFT_WINDOW_NODE]['wave_direction_input'] == 'topic'
    plain = graph_command._node_params(cli.build_parser().parse_args(['graph', '--windows']))
    assert 'wave_direction_input' not in plain['launch_window']   # the default: the parameters
