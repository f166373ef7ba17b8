"""``graph`` starts the scene node unless ``--no-scene``: its parameters are checked with the
graph's other nodes before any process starts (no process is started here)."""
from __future__ import annotations

import pytest

pytest.importorskip('rclpy')

from rescue_craft_sim import cli  # noqa: E402
from rescue_craft_sim.cli.commands import graph as graph_command  # noqa: E402


def test_graph_checks_the_scene_node_before_it_starts(capsys):
    status = cli.main(['graph', '--domain-id', '55', '--node-param', 'scene:publish_rate_hz:=100.0'],
                      use_worker=False)
    err = capsys.readouterr()
    assert status == 2 and 'started' not in err.out
    assert 'scene' in err.err and 'publish_rate_hz' in err.err and len(err.err.strip().splitlines()) == 1


def test_no_scene_leaves_it_out_and_the_scene_gets_the_graphs_design_and_side():
    parser = cli.build_parser()
    args = parser.parse_args(['graph', '--design', 'concept', '--launch-side', 'starboard'])
    params = graph_command._node_params(args)
    assert params['scene'] == {'design': 'concept', 'launch_side': 'starboard'}
    assert 'scene' in graph_command.RESPAWNED and 'scene' in graph_command.NODE_PARAM_NODES
    assert args.scene is True
    assert parser.parse_args(['graph', '--no-scene']).scene is False
