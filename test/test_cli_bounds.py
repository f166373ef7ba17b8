"""Every numeric option of every subcommand is checked against its setting's schema before the
command does any work: NaN, inf, 1e308, 1e-300, negative numbers and zero where they mean
nothing end the command with one line on stderr naming the option and why, exit status 2,
nothing on stdout (so never a GO), no traceback.

In process through ``cli.main``. The commands' ``run`` is replaced by a tripwire, so a value
that gets past the parser fails the test at once instead of running a prediction, a node
graph or a background worker. The rules checked when the command runs (the node graph's
parameters, a record too long to hold) have tripwires one step further in: no process is
started, no wave is synthesised. A few cases run the installed command as a user would.
"""
from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

from rescue_craft_sim import cli
from rescue_craft_sim.supervisor.graph import graph_environment
from test_cli import assert_one_line_error, run_cli

DOMAIN_ID = 230   # graph started as a process (it must refuse before starting any node)


@pytest.fixture
def tripwire(monkeypatch):
    """Each command's ``run`` fails the test: only the parser may answer."""
    def ran(args):
        pytest.fail(f'{args.command} ran with a bad value')
    for name in cli.SUBCOMMANDS:
        monkeypatch.setattr(importlib.import_module(f'rescue_craft_sim.cli.commands.{name}'), 'run', ran)


def cases(command, base, option, values):
    return [pytest.param([command, *base, option, value], command, option, id=f'{command} {option} {value}')
            for value in values]


NOT_FINITE = ['nan', 'inf', '1e308']   # ('-inf' is an unknown option to argparse)
SEA = ['--sea-state', '3']
HS_TP = ['--hs', '2', '--tp', '8']
BAG = ['/nonexistent/bag']

PARSED = [
    # the sea state: one schema (sea_states.SeaState) for every command
    *cases('predict', ['--tp', '8'], '--hs', NOT_FINITE + ['-1', '31']),
    *cases('predict', ['--hs', '2'], '--tp', NOT_FINITE + ['1e-300', '0', '-1', '0.5', '31']),
    *cases('predict', HS_TP, '--gamma', NOT_FINITE + ['0.5', '11', '-1']),
    *cases('predict', HS_TP, '--wind-kn', NOT_FINITE + ['-1', '1000']),
    *cases('predict', HS_TP, '--wind-std-kn', NOT_FINITE + ['-1', '1000']),
    *cases('motion', ['--hs', '2'], '--tp', ['1e308', '1e-300']),
    *cases('simulate', ['--tp', '8'], '--hs', ['1e308']),
    *cases('window', ['--hs', '2'], '--tp', ['1e-300']),
    *cases('workability', [], '--wind-kn', ['nan', '1e308', '-1']),
    # predict
    *cases('predict', SEA, '--runs', ['0', '-1', '1e308', '100001']),
    *cases('predict', SEA, '--seed', ['-1', '1e308', 'nan']),
    *cases('predict', SEA + ['--scheduler', 'local'], '--workers', ['0', '-1', '100000']),
    # simulate
    *cases('simulate', SEA, '--rate', NOT_FINITE + ['1e-300', '0', '-5']),
    *cases('simulate', SEA, '--dt', NOT_FINITE + ['1e-300', '0', '-1']),
    *cases('simulate', SEA, '--seed', ['-1', 'nan']),
    # motion
    *cases('motion', SEA, '--duration', NOT_FINITE + ['1e-300', '0', '-1']),
    *cases('motion', SEA, '--rate', NOT_FINITE + ['1e-300', '0', '-1']),
    *cases('motion', SEA, '--seed', ['-1']),
    # window
    *cases('window', SEA, '--at', NOT_FINITE + ['-1']),
    *cases('window', SEA, '--horizon', NOT_FINITE + ['-1']),
    *cases('window', SEA, '--step', NOT_FINITE + ['1e-300', '0', '-1']),
    *cases('window', SEA, '--runs', ['0', '-1', '1000000']),
    *cases('window', SEA, '--range', NOT_FINITE + ['0', '-1']),
    *cases('window', SEA, '--seed', ['-1']),
    # workability
    *cases('workability', [], '--runs', ['0', '-1', '1e308']),
    *cases('workability', [], '--seed', ['-1']),
    *cases('workability', [], '--workers', ['0', '-1', '100000']),
    *cases('workability', ['--study', 'constant_tension'], '--ct-speed-m-min', NOT_FINITE + ['1e-300', '0', '-1']),
    *cases('workability', ['--tp-grid', '8'], '--hs-grid', ['1,1e308', 'nan', '-1', '1,a']),
    *cases('workability', ['--hs-grid', '2'], '--tp-grid', ['8,1e-300', '0', 'inf']),
    # graph: the options that no node checks
    *cases('graph', [], '--domain-id', ['-1', '233', '1e308']),
    *cases('graph', [], '--max-respawns', ['-1', '101']),
    *cases('graph', [], '--respawn-backoff', NOT_FINITE + ['-1']),
    # replay, record, worker
    *cases('replay', BAG, '--rate', NOT_FINITE + ['1e-300', '0', '-1']),
    *cases('replay', BAG, '--clock-hz', NOT_FINITE + ['1e-300', '0', '-1']),
    *cases('replay', BAG, '--clock-subscribers', ['-1', '1e308']),
    *cases('replay', BAG, '--wait-timeout', NOT_FINITE + ['-1']),
    *cases('replay', BAG, '--hold', NOT_FINITE + ['-1']),
    *cases('replay', BAG, '--domain-id', ['-1', '233']),
    *cases('record', ['out'], '--max-file-size-mb', NOT_FINITE + ['-1']),
    *cases('record', ['out'], '--max-file-duration-s', NOT_FINITE + ['-1']),
    *cases('record', ['out'], '--domain-id', ['-1', '233']),
    *cases('worker', ['start'], '--idle-timeout', NOT_FINITE + ['1e-300', '0', '-1']),
]


@pytest.mark.parametrize('argv, command, option', PARSED)
def test_a_bad_number_is_refused_by_the_parser(argv, command, option, tripwire, capsys):
    status, out, err = run_cli(argv, capsys)
    assert_one_line_error(status, out, err, command, option)


@pytest.mark.parametrize('argv, named', [
    (['--hs', '2', '--tp', '31'], 'must be >= 1 and <= 30 s'),
    (['--hs', '31', '--tp', '8'], 'must be >= 0 and <= 30 m'),
    (['--hs', 'nan', '--tp', '8'], 'must be finite, got nan'),
    (['--hs', 'two', '--tp', '8'], "must be a number, got 'two'"),
    (['--sea-state', '3', '--runs', '2.5'], "must be an integer, got '2.5'"),
])
def test_the_reason_says_why(argv, named, tripwire, capsys):
    status, out, err = run_cli(['predict', *argv], capsys)
    assert_one_line_error(status, out, err, 'predict', named)


def test_help_gives_the_sea_state_ranges(capsys):
    status, out, _ = run_cli(['predict', '--help'], capsys)
    text = ' '.join(out.split())
    assert status == 0
    assert 'peak period, s, 1 to 30' in text and 'significant wave height, m, 0 to 30' in text


@pytest.fixture
def no_process(monkeypatch):
    """Starting any process of the node graph fails the test."""
    from rescue_craft_sim.supervisor import graph

    def start(self, name, command, stdout=None, stderr=None):
        pytest.fail(f'{name} was started')
    monkeypatch.setattr(graph.Supervisor, 'start', start)


@pytest.mark.parametrize('argv, named', [
    (['--rate-factor', '1e308', '--sim-time'], '--rate-factor'),
    (['--rate-factor', '0'], '--rate-factor'),
    (['--rate-factor', 'nan'], '--rate-factor'),
    (['--duration', 'inf'], '--duration'),
    (['--duration', '0'], '--duration'),
    (['--trigger-at', 'nan'], '--trigger-at'),
    (['--runs', '0'], '--runs'),
    (['--runs', '100001'], '--runs'),
    (['--seed', '-1'], '--seed'),
    (['--record-timeout', '-1'], '--record-timeout'),
    (['--record-timeout', 'nan'], '--record-timeout'),
    (['--node-param', 'launch_advisor:n_runs:=0'], 'launch_advisor:n_runs:=0'),
    (['--node-param', 'launch_advisor:period_s:=1e308'], 'period_s'),
    (['--node-param', 'fpso_motion:rate_hz:=nan'], 'rate_hz'),
    (['--node-param', 'limit_monitor:publish_rte_hz:=2.0'], "'publish_rte_hz'"),
])
def test_graph_checks_every_node_parameter_before_it_starts_a_process(argv, named, no_process, capsys):
    status, out, err = run_cli(['graph', *argv], capsys)
    assert_one_line_error(status, out, err, 'graph', named)


def test_motion_refuses_a_record_too_long_to_hold(monkeypatch, capsys):
    from rescue_craft_sim.sea import waves
    monkeypatch.setattr(waves, 'realise_waves', lambda *a, **k: pytest.fail('synthesised anyway'))
    status, out, err = run_cli(['motion', *SEA, '--duration', '86400', '--rate', '1000'], capsys)
    assert_one_line_error(status, out, err, 'motion', '--duration 86400 s at --rate 1000 Hz')


def test_predict_with_a_sea_of_no_waves_is_refused_not_go():
    done = subprocess.run([sys.executable, '-m', 'rescue_craft_sim.cli', 'predict', '--hs', '2', '--tp', '1e308',
                           '--runs', '30'], capture_output=True, text=True, timeout=300)
    assert done.returncode == 2, done.stdout + done.stderr
    assert 'GO' not in done.stdout and done.stdout == ''
    assert len(done.stderr.strip().splitlines()) == 1 and '--tp' in done.stderr, done.stderr


def test_graph_with_an_impossible_rate_starts_no_node():
    done = subprocess.run([sys.executable, '-m', 'rescue_craft_sim.cli', 'graph', '--sim-time',
                           '--rate-factor', '1e308', '--duration', '5', '--domain-id', str(DOMAIN_ID)],
                          env=graph_environment(DOMAIN_ID), capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stdout + done.stderr
    assert 'started' not in done.stdout, done.stdout
    assert len(done.stderr.strip().splitlines()) == 1 and '--rate-factor' in done.stderr, done.stderr
