"""``rescue-craft-sim graph``: start the node set, print the advisory as it changes, stop cleanly.

Every node runs as its own process with its config/nodes/<name>.yaml params file, on
loopback only (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST), in ROS domain ``--domain-id``,
with the Fast DDS profile config/fastdds_localhost.xml. The ``graph_driver`` node runs the
session: the /clock (``--sim-time``), the launch trigger, the printing, the duration.
Ctrl-C (or SIGTERM) is forwarded to every child by PID: SIGINT, then SIGTERM after a
timeout, then SIGKILL.
"""
from __future__ import annotations

import argparse
import os
import signal
import sys
import time
from pathlib import Path
from typing import Dict, List

from ..graph import GRAPH_NODES, Supervisor, graph_environment, node_command, node_module_exists
from ..sea_states import sea_state_by_number

NAME = 'graph'
HELP = 'run the ROS 2 node graph (motion, dynamics, limits, advisor) and print the advisory'
from ..parameters import DESIGNS  # noqa: E402 - one home


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--sea-state', default='5', metavar='N',
                        help='sea state number 1-9 of config/sea_states.yaml (default 5)')
    parser.add_argument('--design', choices=DESIGNS, default='conventional', help='davit design')
    parser.add_argument('--duration', type=float, default=120.0, metavar='S',
                        help='graph time to run, s (simulated with --sim-time; default 120)')
    parser.add_argument('--sim-time', action='store_true',
                        help='run on simulated time (/clock), faster than real time')
    parser.add_argument('--rate-factor', type=float, default=10.0, metavar='X',
                        help='simulated seconds per wall second with --sim-time (default 10)')
    parser.add_argument('--trigger-at', type=float, default=None, metavar='S',
                        help='graph time of the launch trigger, s (default: a third of --duration; '
                             '< 0: never)')
    parser.add_argument('--seed', type=int, default=1, metavar='K', help='wave seed (default 1)')
    parser.add_argument('--runs', type=int, default=None, metavar='N',
                        help='ensemble size of each prediction (default: config/nodes/launch_advisor.yaml, '
                             '200; at least 25 for a GO to be possible)')
    parser.add_argument('--domain-id', type=int, default=None, metavar='ID',
                        help='ROS_DOMAIN_ID of the graph (default: $ROS_DOMAIN_ID or 0)')
    parser.add_argument('--record', metavar='DIR', help='also record a bag into DIR (bag_recorder)')
    parser.add_argument('--log-level', default='warn', choices=('debug', 'info', 'warn', 'error'),
                        help='log level of the nodes (default warn)')
    parser.add_argument('--node-param', action='append', default=[], metavar='NODE:NAME:=VALUE',
                        help='extra parameter for one node, e.g. launch_advisor:n_runs:=20 (repeatable)')


def _check(args: argparse.Namespace) -> None:
    sea_state_by_number(args.sea_state)  # unknown numbers: a clear error naming it
    for name in ('duration', 'rate_factor'):
        value = getattr(args, name)
        if not (value > 0 and value < float('inf')):
            raise ValueError(f'--{name.replace("_", "-")} must be a finite number > 0, got {value}')
    if args.seed < 0:
        raise ValueError(f'--seed must be >= 0, got {args.seed}')
    if args.runs is not None and args.runs < 1:
        raise ValueError(f'--runs must be >= 1, got {args.runs}')
    if args.record is not None:
        if not node_module_exists('bag_recorder'):
            raise ValueError('--record needs the bag_recorder node (rescue_craft_sim.nodes.bag_recorder), '
                             'which is not installed in this build')
        if Path(args.record).exists():
            raise ValueError(f'--record {args.record}: already exists; the recorder never overwrites a bag')


def _node_params(args: argparse.Namespace) -> Dict[str, Dict[str, object]]:
    params: Dict[str, Dict[str, object]] = {
        'fpso_motion': {'sea_state': str(args.sea_state), 'seed': args.seed},
        'launch_dynamics': {'design': args.design, 'seed': args.seed},
        'limit_monitor': {'design': args.design},
        'launch_advisor': {'design': args.design, **({'n_runs': args.runs} if args.runs else {})},
        'bag_recorder': {},
    }
    for item in args.node_param:
        node, sep, assignment = item.partition(':')
        name, sep2, value = assignment.partition(':=')
        if not (sep and sep2 and node in params and name):
            raise ValueError(f'--node-param {item!r}: expected NODE:NAME:=VALUE with NODE one of '
                             f'{", ".join(params)}')
        params[node][name] = _yaml_scalar(value)
    if args.record is not None:
        params['bag_recorder'].setdefault('output', str(Path(args.record).resolve()))
    return params


def _yaml_scalar(text: str) -> object:
    import yaml
    return yaml.safe_load(text)


def run(args: argparse.Namespace) -> int:
    _check(args)
    domain_id = args.domain_id if args.domain_id is not None else int(os.environ.get('ROS_DOMAIN_ID', '0'))
    env = graph_environment(domain_id)
    params = _node_params(args)
    nodes: List[str] = list(GRAPH_NODES) + (['bag_recorder'] if args.record else [])
    trigger_at = args.trigger_at if args.trigger_at is not None else args.duration / 3.0
    supervisor = Supervisor(env)
    print(f'rescue-craft-sim graph: {args.design} design, sea state {args.sea_state}, seed {args.seed}, '
          f'ROS_DOMAIN_ID {domain_id}, {len(nodes)} nodes', flush=True)

    def _terminate(_signum, _frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, _terminate)
    status = 0
    try:
        for name in nodes:
            process = supervisor.start(name, node_command(name, params[name], use_sim_time=args.sim_time,
                                                          log_level=args.log_level))
            print(f'  started {name} (pid {process.pid})', flush=True)
        driver_params = {'sim_time': bool(args.sim_time), 'rate_factor': float(args.rate_factor),
                         'duration_s': float(args.duration), 'trigger_at_s': float(trigger_at),
                         'expected_clock_subscribers': len(nodes)}
        driver = supervisor.start('graph_driver', node_command(
            'graph_driver', driver_params, log_level=args.log_level, module_only=True))
        print(f'  started graph_driver (pid {driver.pid})', flush=True)
        while driver.running():
            crashed = [p for p in supervisor.exited() if p is not driver]
            if crashed:
                for process in crashed:
                    print(f'rescue-craft-sim graph: node {process.name} exited with status '
                          f'{process.popen.returncode}; stopping the graph', file=sys.stderr)
                status = 1
                break
            time.sleep(0.1)
        if driver.popen.poll() not in (None, 0):
            status = 1
    except KeyboardInterrupt:
        print('rescue-craft-sim graph: interrupted, stopping the nodes', file=sys.stderr, flush=True)
    finally:
        statuses = supervisor.stop_all()
        signal.signal(signal.SIGTERM, previous)
    unclean = {name: code for name, code in statuses.items() if code not in (0, None)}
    if unclean:
        print(f'rescue-craft-sim graph: exit statuses {unclean}', file=sys.stderr)
    print('rescue-craft-sim graph: all nodes stopped', flush=True)
    return status
