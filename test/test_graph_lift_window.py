"""``graph --windows --lift-window``: the lift window is a second launch_window process under its
own node name (``lift_window``) with ``operation: recovery``, beside the launch window; checked
on the command lines the graph would start (no process is started here, no DDS)."""
from __future__ import annotations

from typing import List

import pytest

pytest.importorskip('rclpy')

from rescue_craft_sim import cli  # noqa: E402
from rescue_craft_sim.cli.commands import graph as graph_command  # noqa: E402
from rescue_craft_sim.ros.nodes.graph_driver import STATUS_LABELS  # noqa: E402
from rescue_craft_sim.settings import topics  # noqa: E402


def _commands(*options: str):
    args = cli.build_parser().parse_args(['graph', *options])
    graph_command._check(args)
    nodes = graph_command._graph_nodes(args)
    return args, nodes, graph_command._commands(args, nodes)


def _parameters(command: List[str]) -> List[str]:
    return [command[i + 1] for i in range(len(command) - 1) if command[i] == '-p']


def test_the_lift_window_runs_launch_windows_module_renamed_with_operation_recovery():
    args, nodes, commands = _commands('--windows', '--lift-window', '--sea-state', '4', '--seed', '7',
                                      '--launch-side', 'starboard', '--timed-entry')
    assert nodes.index('lift_window') == nodes.index('launch_window') + 1   # beside the launch window
    lift, launch = commands['lift_window'], commands['launch_window']
    # the same module, its own node name (its topic, and its status names lift_window/...)
    assert lift[0] == launch[0] and lift[lift.index('--ros-args') + 1:][:2] == ['-r', '__node:=lift_window']
    assert '__node:=launch_window' not in ' '.join(launch)
    lift_params, launch_params = _parameters(lift), _parameters(launch)
    assert "operation:='recovery'" in lift_params and not any(p.startswith('operation') for p in launch_params)
    # the same sea, seed, design and side; the timed entry is the launch's alone (the lift window refuses it)
    for wanted in ("sea_state:='4'", 'seed:=7', "design:='conventional'", "launch_side:='starboard'"):
        assert wanted in lift_params and wanted in launch_params
    assert 'timed_entry:=true' in launch_params and not any(p.startswith('timed_entry') for p in lift_params)
    # it holds the clock like every node on sim time, it is restarted and addressed like the others
    assert 'lift_window' in graph_command.RESPAWNED and 'lift_window' in graph_command.NODE_PARAM_NODES
    graph_command._preflight(commands, args)   # the launch_window node's own checks pass


def test_without_the_option_no_lift_window_and_the_option_needs_the_windows():
    _args, nodes, _commands_ = _commands('--windows')
    assert 'lift_window' not in nodes
    with pytest.raises(ValueError, match='--lift-window needs --windows'):
        _commands('--lift-window')


def test_a_lift_window_parameter_the_node_refuses_is_one_line_naming_the_option():
    args, _nodes, commands = _commands('--windows', '--lift-window', '--node-param', 'lift_window:horizon_s:=-5.0')
    with pytest.raises(ValueError, match=r'^--node-param lift_window:horizon_s:=-5.0: lift_window parameter '
                                         r'horizon_s'):
        graph_command._preflight(commands, args)


def test_graph_driver_prints_the_lift_window_as_lift():
    assert (topics.LIFT_WINDOW, 'LIFT') in STATUS_LABELS and (topics.LAUNCH_WINDOW, 'WINDOW') in STATUS_LABELS


def test_the_lift_window_gets_the_seas_directions_as_the_launch_window():
    _args, _nodes, commands = _commands('--windows', '--lift-window', '--wave-dir', '60', '--spreading', '4')
    directions = [p for p in _parameters(commands['launch_window']) if p.startswith(('direction', 'spreading'))]
    assert directions and set(directions) <= set(_parameters(commands['lift_window']))
