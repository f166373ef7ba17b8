"""``rescue-craft-sim graph --windows --timed-entry`` (ROS_DOMAIN_ID 154): the live timed water entry.

- the option reaches both nodes (launch_window searches entry times, launch_dynamics holds for
  them), needs --windows, and the ROS launch file has the same argument;
- over real DDS on simulated time: the craft, launched before any window exists, is lowered
  to its hold height and held there (no window: no entry; with model 0.3.0's faster searches
  the first window may come before the hold height is reached); the newest fresh window's
  ``best_entry_s`` sets the entry; the winch pays out again one nominal descent before it
  and the craft reaches the water at about that time, not before nor after (a window that
  came too late for its own best entry, a search slowed by a loaded machine, is not taken).

A near radar (r_min 20 m, a scan every 0.5 s) and a 20 s fit history, as in
test_nodes_launch_window_contract.py, so that windows come within ~25 s of simulated time, but out
to 1000 m: a timed entry needs its launch known up to 20 s after the entry, ~50 s ahead
(R 400 m predicts ~20 s); small ensembles keep the searches short.

Nothing is timed: the graph runs on simulated time long enough (``--duration``) for a later
window to set the entry when a loaded machine makes a search finish after its best entry, and
is stopped (SIGINT) once the craft is in the water; the waits are hang guards (minutes).
"""
from __future__ import annotations

import argparse
import ast
import json
import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rescue_craft_sim.cli.commands import graph as graph_command

DOMAIN_ID = 154
REPO = Path(__file__).resolve().parents[1]


def parse(argv):
    parser = argparse.ArgumentParser()
    graph_command.add_arguments(parser)
    return parser.parse_args(argv)


def test_timed_entry_goes_to_both_nodes_and_needs_windows():
    params = graph_command._node_params(parse(['--windows', '--timed-entry']))
    assert params['launch_window']['timed_entry'] is True
    assert params['launch_dynamics']['timed_entry'] is True
    plain = graph_command._node_params(parse(['--windows']))
    assert 'timed_entry' not in plain['launch_window'] and 'timed_entry' not in plain['launch_dynamics']
    with pytest.raises(ValueError, match='--timed-entry needs --windows'):
        graph_command._check(parse(['--timed-entry']))


def test_the_launch_file_has_the_same_timed_entry_argument_for_both_nodes():
    tree = ast.parse((REPO / 'launch' / 'rescue_craft_sim.launch.py').read_text(encoding='utf-8'))
    declared, passed = {}, {}
    for call in ast.walk(tree):
        if not isinstance(call, ast.Call):
            continue
        name = getattr(call.func, 'id', '')
        keywords = {k.arg: k.value for k in call.keywords}
        if name == 'DeclareLaunchArgument' and ast.literal_eval(call.args[0]) == 'timed_entry':
            declared = {k: ast.literal_eval(v) for k, v in keywords.items() if k in ('default_value', 'choices')}
        if name == 'Node':
            keys = {ast.literal_eval(k) for p in keywords['parameters'].elts if isinstance(p, ast.Dict)
                    for k in p.keys if k is not None}
            passed[ast.literal_eval(keywords['name'])] = 'timed_entry' in keys   # by node: two run launch_window
    assert declared == {'default_value': 'false', 'choices': ['true', 'false']}
    # the lift window (a launch_window named lift_window) has no timed entry: it refuses one
    assert {node for node, has in passed.items() if has} == {'launch_dynamics', 'launch_window'}
    assert passed['lift_window'] is False


# ----------------------------------------------------------------------------- over DDS

HANG_GUARD_S = 900.0
GRAPH_ARGS = ['--windows', '--timed-entry', '--sim-time', '--rate-factor', '4', '--duration', '600',
              '--trigger-at', '3', '--sea-state', '3', '--seed', '5', '--log-level', 'error',
              '--node-param', 'launch_advisor:n_runs:=4', '--node-param', 'launch_advisor:workers:=1']
for _node, _name, _value in (('wave_radar', 'scan_period_s', '0.5'), ('wave_radar', 'r_min_m', '20.0'),
                             ('wave_radar', 'range_m', '1000.0'), ('launch_window', 'history_s', '20.0'),
                             ('launch_window', 'period_s', '5.0'), ('launch_window', 'horizon_s', '20.0'),
                             ('launch_window', 'ensemble_runs', '2'),
                             ('launch_window', 'ensemble_candidates', '1')):
    GRAPH_ARGS += ['--node-param', f'{_node}:{_name}:={_value}']


def test_the_live_graph_holds_the_craft_and_enters_at_the_windows_best_entry(tmp_path):
    rclpy = pytest.importorskip('rclpy')
    from diagnostic_msgs.msg import DiagnosticStatus
    from nav_msgs.msg import Odometry
    from std_msgs.msg import String

    from rescue_craft_sim.supervisor.graph import graph_environment
    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.testing import GraphUnderTest
    from rescue_craft_sim.craft.simulation import load_launch_config
    from rescue_craft_sim.craft.timed_entry import descent_time_s
    assert rclpy
    with GraphUnderTest(DOMAIN_ID) as probe:
        events, keel = [], []
        cog_above_keel = load_launch_config('conventional').craft.cog_above_keel_m
        probe.node.create_subscription(String, 'launch/events', lambda m: events.append(json.loads(m.data)),
                                       qos.EVENTS)
        probe.node.create_subscription(Odometry, 'craft/odom', lambda m: keel.append(
            (conversions.stamp_to_s(m.header.stamp), m.pose.pose.position.z - cog_above_keel)), qos.SENSOR)
        windows = probe.collect(DiagnosticStatus, 'launch_window', qos.LATCHED)
        # to a file, not a pipe: nothing reads a pipe while the graph runs, and a full one would block it
        log_path = tmp_path / 'graph.log'
        with open(log_path, 'w') as log:
            process = subprocess.Popen([sys.executable, '-m', 'rescue_craft_sim.cli', 'graph'] + GRAPH_ARGS
                                       + ['--domain-id', str(DOMAIN_ID)], env=graph_environment(DOMAIN_ID),
                                       text=True, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
            try:
                probe.spin_until(lambda: any(e['kind'] == 'water_contact' for e in events)
                                 or process.poll() is not None, HANG_GUARD_S, 'the craft in the water')
                if process.poll() is None:
                    process.send_signal(signal.SIGINT)   # graph stops its nodes and exits 0
                process.wait(timeout=HANG_GUARD_S)
            finally:
                if process.poll() is None:
                    os.killpg(process.pid, signal.SIGKILL)
                    process.wait()
    out = log_path.read_text()
    assert process.returncode == 0, out
    times = {e['kind']: float(e['t_s']) for e in reversed(events)}   # the first of each kind
    assert {'hold', 'entry_time', 'resume', 'water_contact'} <= set(times), \
        '\n'.join([json.dumps(e) for e in events] + [out])
    entry_events = [e for e in events if e['kind'] == 'entry_time']
    entry_s = float(re.search(r'entry at t = ([\d.]+) s', entry_events[-1]['detail']).group(1))
    # the entry is a fresh window's best entry, published at full precision
    fresh = [conversions.values_dict(m) for m in windows if conversions.level_name(m.level) != 'STALE']
    best = {round(float(v['best_entry_s']), 3) for v in fresh if 'best_entry_s' in v}
    assert round(entry_s, 3) in best, (entry_s, best)
    hold_height = float(next(v['hold_height_m'] for v in fresh if 'hold_height_m' in v))
    descent = descent_time_s(load_launch_config('conventional'), hold_height)
    # held, and for a while: until the window's entry, whether the window came before the
    # hold height was reached (a fast search) or after it (no window yet: no entry)
    assert times['hold'] < times['resume'] and times['resume'] - times['hold'] > 5.0
    # the winch paid out again one nominal descent before the entry (to a motion sample), not
    # earlier and not later: a window too late for that is not taken (the craft holds on)
    assert times['resume'] == pytest.approx(entry_s - descent, abs=0.06)
    assert float(entry_events[-1]['t_s']) <= times['resume'] + 0.06
    # and the keel reached the water at about the entry (the waves move the surface: SS3, ±1 s)
    assert abs(times['water_contact'] - entry_s) < 2.5
    samples = np.array(keel)
    held = samples[(samples[:, 0] > times['hold'] + 2.0) & (samples[:, 0] < times['resume'])]
    assert held.shape[0] > 100
    # the keel hangs at the hold height above the still water (moving with the nock's heave)
    assert np.mean(held[:, 1]) == pytest.approx(hold_height, abs=0.3)
    assert 'launch event hold' in out and 'launch event resume' in out
