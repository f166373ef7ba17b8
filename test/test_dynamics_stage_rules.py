"""The rules launch_dynamics applies around its launch, held by its core (live/stages, pure):
the sea a launch runs on (the ``sea_state`` topic's with ``sea_state_input: topic`` once it
spoke, else the parameters'), the launch config its parameters make, and a malformed
``launch_window`` counts as no window."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from rescue_craft_sim.live.sea_input import DIRECTION_PARAMETER_NAMES
from rescue_craft_sim.live.stages import DynamicsStage, dynamics_launch_config
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number
from rescue_craft_sim.sea.waves import load_wave_settings

PARAMETERS = {'design': 'conventional', 'sea_state': '3', 'seed': 1, 'sea_state_input': 'topic',
              'hs_m': 3.25, 'tp_s': 9.7, 'wind_mean_kn': 24.5, 'wind_std_kn': 1.25, 'spectrum': 'jonswap',
              'gamma': 3.3, 'output_rate_hz': 20.0, 'timed_entry': True, 'max_hold_s': 90.0,
              # the sea's directions: config/waves.yaml's, the main sea from 30 deg
              **{name: getattr(load_wave_settings(), name) for name in DIRECTION_PARAMETER_NAMES},
              'direction_deg': 30.0}


@pytest.fixture(scope='module')
def config():
    return dynamics_launch_config(PARAMETERS)


def test_the_parameters_make_the_launch_config(config):
    assert config.numerics.output_rate_hz == 20.0
    assert config.sequence.timed_entry is True and config.sequence.max_hold_s == 90.0
    assert config.waves.direction_deg == 30.0


def test_the_topic_sea_is_used_once_it_spoke_and_only_with_sea_state_input_topic(config):
    stage = DynamicsStage(config)
    parameters_sea = sea_state_by_number('3', spectrum='jonswap', gamma=3.3)
    assert stage.launch_sea(PARAMETERS) == (parameters_sea, 1)            # the topic has not spoken
    topic_sea = SeaState(hs_m=4.0, tp_s=10.5, wind_mean_kn=20.0, wind_std_kn=1.0)
    stage.sea_state(topic_sea, 7)
    assert stage.launch_sea(PARAMETERS) == (topic_sea, 7)
    assert stage.launch_sea({**PARAMETERS, 'sea_state_input': 'parameters'}) == (parameters_sea, 1)
    custom = {**PARAMETERS, 'sea_state_input': 'parameters', 'sea_state': 'custom', 'seed': 4}
    sea, seed = stage.launch_sea(custom)
    assert (sea.hs_m, sea.tp_s, seed) == (3.25, 9.7, 4)


def _window_status(level: int, **values: str) -> SimpleNamespace:
    """A launch_window DiagnosticStatus as a bag decodes it (level an int)."""
    return SimpleNamespace(level=level, message='', values=[SimpleNamespace(key=k, value=v) for k, v in values.items()])


def test_a_malformed_launch_window_is_no_window(config):
    stage = DynamicsStage(config)
    good = _window_status(0, best_entry_s='140.0', valid_until_s='160.0', stamp_s='100.0', first_entry_s='131.0')
    assert stage.window_status(good) is None
    assert stage.entry_window.best_entry_s == 140.0 and stage.entry_window.usable_at(120.0)
    reason = stage.window_status(_window_status(0, best_entry_s='soon', valid_until_s='160.0', stamp_s='101.0'))
    assert reason is not None and 'malformed' in reason
    assert stage.entry_window is None   # the craft holds: the earlier window does not stand in


def _directions():
    from rescue_craft_sim.live.direction_input import DirectionInput
    return DirectionInput(heading_input='topic', heading_deg=0.0, heading_stale_after_s=5.0,
                          wave_direction_input='topic', wave_direction_stale_after_s=180.0, direction_change_deg=0.0)


def test_with_the_directions_from_the_topics_a_launch_runs_in_the_sea_the_hull_sees(config):
    """``wave_direction_input: topic``: refused while the heading or the wave direction is missing or
    old; started on the relative direction they give (a sea from 300 deg true on heading 0 is 60 deg
    for a port davit; turned to 30 deg, beam-on), not the parameters' 30 deg."""
    from rescue_craft_sim.live.direction_input import TrueDirections
    sea = sea_state_by_number('3')
    stage = DynamicsStage(config)
    directions = _directions()
    stage.follow_directions(directions, 'port')
    stage.motion(10.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    started, why = stage.start(sea, 1, steady_s=100.0)
    assert not started and why == 'no FPSO heading on fpso/heading (heading_input: topic): cannot start a launch'
    assert directions.on_wave_direction(TrueDirections(300.0, float('nan'), float('nan'), 10.0), 10.0, 100.0) is None
    directions.on_heading(0.0, 100.0)
    assert stage.start(sea, 1, steady_s=106.0)[1].startswith('FPSO heading on fpso/heading is 6.0 s old')
    config_now, _ = stage.directed_config(10.0, 100.5)
    assert config_now.waves.direction_deg == pytest.approx(60.0) and config_now.waves.wind_direction_deg is None
    directions.on_heading(30.0, 101.0)
    started, message = stage.start(sea, 1, steady_s=101.5)
    assert started and message.endswith('; the sea from 90 deg off the bow (wave_direction, fpso/heading)'), message
    assert stage.session.config.waves.direction_deg == pytest.approx(90.0)
    assert stage.config.waves.direction_deg == 30.0   # the parameters' config is kept for the next start
