"""``rescue-craft-sim graph``: start the node set, print the advisory as it changes, stop cleanly.

The node set: fpso_motion, launch_dynamics, limit_monitor, launch_advisor; wave_radar and
launch_window with ``--windows``; the ``scene`` node (MarkerArray for RViz / Foxglove) unless
``--no-scene``; bag_recorder with ``--record``.

Every node runs as its own process with its config/nodes/<name>.yaml params file, on
loopback only (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST), in ROS domain ``--domain-id``,
with the Fast DDS profile config/fastdds_localhost.xml. The ``graph_driver`` node runs the
session: the /clock (``--sim-time``), the launch trigger, the printing, the duration; with
``--record`` it starts the session only once the recorder's topics have all matched a
publisher (at most ``--record-timeout`` s, ros/recorder_ready.py). The launch waits for the
first GO / CAUTION / NO-GO advisory, and under ``--sim-time`` the clock crawls until it comes,
so that a loaded machine delays the advisor's first prediction in wall time, not in the
session (at most ``--advisory-timeout`` s, then a plain warning: ros/nodes/graph_driver.py).
Ctrl-C (or SIGTERM) is forwarded to every child by PID: SIGINT, then SIGTERM after a
timeout, then SIGKILL.

Supervision: a node that dies is restarted from its recorded command line, at most
``--max-respawns`` times (default 3) after an exponential backoff (``--respawn-backoff``
1 s, doubling, at most 16 s), and the graph says so on its output; the other nodes keep
running (meanwhile the advisor's rules make the advisory STALE). A node that has used up
its respawns, or whose start-up refused a parameter (status 2), ends the graph with a
message naming it and status 1. graph_driver (the session clock) is not restarted: its death
ends the graph. bag_recorder is restarted into a new bag folder, ``DIR.restart1``, ... (it
never overwrites a bag; the killed one is complete up to its last checkpoint).

``--lift-window`` (with ``--windows``) adds ``lift_window``: a second launch_window process under
its own node name with ``operation: recovery`` (MODEL.md §13.3), publishing the lift window on
``lift_window`` beside the launch window (printed as LIFT, recorded with ``--record``). Its
searches run beside the launch window's on the same cores (docs/recovery.md: what it costs).

``--alerts HOST:PORT`` adds ``bridge_alerts`` (restarted like the others): the advisory, the
launch window and the ship sensors' status as IEC 61162-1 bridge alerts over UDP.
"""
from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import time
from pathlib import Path
from typing import Dict, List, Tuple

from rescue_craft_sim.settings.choices import DESIGNS
from rescue_craft_sim.supervisor.graph import (ALERTS_NODE, GRAPH_NODES, LIFT_WINDOW_NODE, VIEW_NODES, WINDOW_NODES,
                                               RespawnPolicy,
                                               RespawnWatch, Supervisor, alerts_destination, graph_environment,
                                               namespace_args, next_bag_folder, node_command, node_module,
                                               node_module_exists, with_parameter)
from rescue_craft_sim.vessel.ship_frame import LAUNCH_SIDES
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.cli.commands.common import (DIRECTION_OPTIONS, SEA_STATE_HELP, add_direction_arguments,
                                                  direction_overrides, shipped_default)
from rescue_craft_sim.craft.kernel_cache import announce_compilation
from rescue_craft_sim.cli.commands.options import CommandOptions, SettingType
from rescue_craft_sim.settings.config_io import ros_parameter_value

NAME = 'graph'
HELP = 'run the ROS 2 node graph (motion, dynamics, limits, advisor) and print the advisory'
KERNELS = False  # its nodes compile the kernels: run() says so once every node's parameters are checked


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--sea-state', default='5', metavar='N',
                        help=SEA_STATE_HELP + ' (default 5)')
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
                        help='ensemble size of each prediction (default: '
                             f'{shipped_default("advisor.yaml", "n_runs")}, unless config/nodes/launch_advisor.yaml '
                             'sets n_runs; at least 25 for a GO to be possible)')
    parser.add_argument('--domain-id', type=SettingType(CommandOptions, 'domain_id'), default=None, metavar='ID',
                        help='ROS_DOMAIN_ID of the graph, 0 to 232 (default: $ROS_DOMAIN_ID or 0)')
    parser.add_argument('--record', metavar='DIR', help='also record a bag into DIR (bag_recorder); the '
                        'session starts once every recorded topic has matched a publisher')
    parser.add_argument('--record-timeout', type=float, default=20.0, metavar='S',
                        help='with --record: longest wait, wall s, for the recorder\'s topics to match after '
                             'the graph is up; then the session starts anyway with a warning naming the '
                             'unmatched topics (default 20)')
    parser.add_argument('--advisory-timeout', type=float, default=300.0, metavar='S',
                        help='longest wait, wall s, for the first GO / CAUTION / NO-GO advisory: until it '
                             'comes the launch trigger waits and, with --sim-time, the clock crawls '
                             '(graph_driver\'s first_advisory_rate_factor); then each goes on with a plain '
                             'warning (default 300)')
    parser.add_argument('--log-level', default='warn', choices=('debug', 'info', 'warn', 'error'),
                        help='log level of the nodes (default warn)')
    parser.add_argument('--node-param', action='append', default=[], metavar='NODE:NAME:=VALUE',
                        help='extra parameter for one node, e.g. launch_advisor:n_runs:=20 (repeatable)')
    parser.add_argument('--windows', action='store_true',
                        help='also run wave_radar and launch_window (launch windows, MODEL.md §11; a '
                             'window needs 120 s of radar scans before its first search)')
    parser.add_argument('--lift-window', action='store_true',
                        help='with --windows: also run the lift window (MODEL.md §13.3), a second launch_window '
                             'named lift_window with operation: recovery, on lift_window: "haul in now" / '
                             '"haul in in N s", printed as LIFT')
    parser.add_argument('--no-scene', dest='scene', action='store_false',
                        help='do not start the scene node (visualization_msgs/MarkerArray on scene, for RViz and '
                             'Foxglove: config/rviz/, config/foxglove/; started by default and recorded with '
                             '--record)')
    parser.add_argument('--timed-entry', action='store_true',
                        help='with --windows: the timed water entry (MODEL.md §11): launch_window searches '
                             'water-entry times, launch_dynamics holds the craft at its hold height and enters '
                             'at the newest fresh window\'s best entry (timed_entry:=true on both nodes)')
    parser.add_argument('--alerts', metavar='HOST:PORT', default=None,
                        help='also run bridge_alerts: the advisory, the launch window and the ship sensors as '
                             'IEC 61162-1 bridge alerts (ALF, ALC, HBT) sent over UDP to HOST:PORT, ACN '
                             'commands taken on its listen_port (docs/bridge_alerts.md)')
    parser.add_argument('--max-respawns', type=SettingType(RespawnPolicy, 'max_respawns'), default=3, metavar='N',
                        help='restarts of a node that died, per node, 0 to 100 (default 3; 0: a death ends the '
                             'graph)')
    add_direction_arguments(parser)
    lee = parser.add_argument_group('the lee advice (MODEL.md §12.7; docs/directional_seas.md)')
    lee.add_argument('--davits', type=davits_option, default=None, metavar='SIDE,SIDE',
                     help='launch_advisor also judges these davits after each advisory, e.g. port,starboard '
                          '(must include the launch side): lee_advice, printed as LEE')
    lee.add_argument('--heading-control', type=heading_control_option, default=None, metavar='N|none',
                     help='launch_advisor also judges the heading offsets every 15 deg within +-N deg '
                          '(e.g. 30: -30, -15, +15, +30) on each davit judged')
    parser.add_argument('--recovery-advisory', action='store_true',
                        help='launch_advisor also judges a recovery after each advisory (MODEL.md §13.3; the same '
                             'sea, seeds and policy): recovery_advisory, printed as RECOVERY')
    parser.add_argument('--launch-side', choices=LAUNCH_SIDES, default=None,
                        help="the davit's side (default: config/fpso.yaml, port); frames stay REP-103")
    parser.add_argument('--namespace', default='', metavar='NS',
                        help='ROS namespace of every node of the graph, e.g. port (topics /NS/..., '
                             'status names NS/<node>, its own /NS/clock); default: none')
    parser.add_argument('--respawn-backoff', type=SettingType(RespawnPolicy, 'backoff_initial_s'), default=2.0,
                        metavar='S', help='wait before the first restart of a node, s, 0 to 600; doubles per '
                        'restart, at most 16 s (default 2: past the 2 s within which the advisory goes STALE)')


def davits_option(text: str) -> str:
    """``--davits``: sides out of port/starboard, comma separated (the launch side is checked
    against ``--launch-side`` by :func:`_check`)."""
    sides = [item.strip() for item in text.split(',') if item.strip()]
    bad = [side for side in sides if side not in LAUNCH_SIDES]
    if not sides or bad:
        raise argparse.ArgumentTypeError(f'{(bad or [text])[0]!r} is not a side: expected sides out of '
                                         f'{", ".join(LAUNCH_SIDES)}, e.g. port,starboard')
    return ','.join(sides)


def heading_control_option(text: str) -> str:
    """``--heading-control``: "none" or a reach in degrees (the advisor's own rule checks it)."""
    # lazy: the lee's module loads numpy, never with the parser (test/test_cli.py)
    from rescue_craft_sim.live.lee_advice import parse_heading_control
    try:
        parse_heading_control(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error).removeprefix('heading_control: ')) from None
    return text.strip()


def _directions(args: argparse.Namespace) -> Dict[str, object]:
    """The direction options given, as the nodes' parameters (``--spreading long-crested`` is the
    shipped default of the wind sea: nothing to pass; a ROS parameter cannot be set to null)."""
    directions: Dict[str, object] = {}
    for key, value in direction_overrides(args, {}).get('waves', {}).items():
        if value is None:
            if key != 'spreading_n':
                option = next(o for o, k, _m, _w in DIRECTION_OPTIONS if k == key)
                raise ValueError(f'{option} long-crested: not available in graph (a node parameter cannot be '
                                 'null); give a large exponent instead, e.g. 200')
            continue
        directions[key] = value
    return directions


def _check(args: argparse.Namespace) -> None:
    """The options no node checks (the nodes' own parameters: :func:`_preflight`)."""
    sea_state_by_number(args.sea_state)  # unknown numbers: a clear error naming it
    _respawn_policy(args)
    namespace_args(args.namespace)   # a bad name: a clear error
    if args.alerts is not None:
        alerts_destination(args.alerts)   # a clear error naming the option
    _directions(args)   # a direction option graph cannot pass: a clear error naming it
    # lazy: numpy loads when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
    launch_side = args.launch_side or load_fpso_geometry().launch_side
    if args.davits is not None and launch_side not in args.davits.split(','):
        raise ValueError(f'--davits {args.davits}: must include the launch side ({launch_side}, '
                         '--launch-side), where the advisory judges the launch')
    if args.timed_entry and not args.windows:
        raise ValueError('--timed-entry needs --windows (the entry time comes from the launch_window node)')
    if args.lift_window and not args.windows:
        raise ValueError('--lift-window needs --windows (the lift window reads wave_radar\'s scans, and runs '
                         'beside the launch window)')
    if args.record is not None:
        if not node_module_exists('bag_recorder'):
            raise ValueError('--record needs the bag_recorder node (rescue_craft_sim.ros.nodes.bag_recorder), '
                             'which is not installed in this build')
        if Path(args.record).exists():
            raise ValueError(f'--record {args.record}: already exists; the recorder never overwrites a bag')


PARAMETER_OPTIONS = {'sea_state': '--sea-state', 'seed': '--seed', 'design': '--design', 'n_runs': '--runs',
                     'timed_entry': '--timed-entry', 'launch_side': '--launch-side', 'output': '--record',
                     'sim_time': '--sim-time', 'rate_factor': '--rate-factor', 'duration_s': '--duration',
                     'trigger_at_s': '--trigger-at', 'recorder_timeout_s': '--record-timeout',
                     'advisory_timeout_s': '--advisory-timeout'}
"""The option that sets each node parameter the graph passes (its errors name the option)."""


def _preflight(commands: Dict[str, List[str]], args: argparse.Namespace) -> None:
    """Every node's start-up check of its parameters, run here on the very command line it
    will be started with (its params file and every ``-p``), before any process starts: a
    value a node would refuse is one line naming the option, not a graph that starts and
    then ends. The nodes' own rules (nodes/<name>.py PARAMETERS): no copy of them here."""

    # lazy: rclpy loads when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.ros.runtime import ParameterRejected, StartupError, check_node_arguments
    from_items = {(node, name): f'--node-param {item}' for node, name, _value, item in _node_param_items(args)}
    namespace = args.namespace.strip().strip('/')
    for name, command in commands.items():
        specs = getattr(importlib.import_module(f'rescue_craft_sim.ros.nodes.{node_module(name)}'), 'PARAMETERS',
                        None)
        if specs is None:   # bag_recorder checks its few parameters itself
            continue
        fqn = f'/{namespace}/{name}' if namespace else f'/{name}'
        try:
            check_node_arguments({spec.name: spec for spec in specs}, command, name, fqn)
        except ParameterRejected as error:
            option = from_items.get((name, error.name)) or PARAMETER_OPTIONS.get(error.name)
            raise ValueError(f'{option}: {name} {error.detail}' if option else f'{name}: {error}') from None
        except StartupError as error:
            raise ValueError(f'{name}: {error}') from None


def _node_param_items(args: argparse.Namespace) -> List[Tuple[str, str, object, str]]:
    """(node, name, value, item) of each ``--node-param NODE:NAME:=VALUE``."""
    items = []
    for item in args.node_param:
        node, sep, assignment = item.partition(':')
        name, sep2, value = assignment.partition(':=')
        if not (sep and sep2 and node in NODE_PARAM_NODES and name):
            raise ValueError(f'--node-param {item!r}: expected NODE:NAME:=VALUE with NODE one of '
                             f'{", ".join(NODE_PARAM_NODES)}')
        items.append((node, name, _yaml_scalar(value), item))
    return items


def _node_params(args: argparse.Namespace) -> Dict[str, Dict[str, object]]:
    params: Dict[str, Dict[str, object]] = {
        'fpso_motion': {'sea_state': str(args.sea_state), 'seed': args.seed},
        'launch_dynamics': {'design': args.design, 'seed': args.seed},
        'limit_monitor': {'design': args.design},
        'launch_advisor': {'design': args.design, **({'n_runs': args.runs} if args.runs is not None else {})},
        'bag_recorder': {},
        'wave_radar': {'sea_state': str(args.sea_state), 'seed': args.seed},
        'launch_window': {'sea_state': str(args.sea_state), 'design': args.design, 'seed': args.seed},
        # the same search on the same radar, for the recovery (the timed entry is the launch's alone)
        LIFT_WINDOW_NODE: {'sea_state': str(args.sea_state), 'design': args.design, 'seed': args.seed,
                           'operation': 'recovery'},
        ALERTS_NODE: {},
        'scene': {'design': args.design},
    }
    if args.alerts is not None:
        host, port = alerts_destination(args.alerts)
        params[ALERTS_NODE].update({'destination_host': host, 'destination_port': port})
    if args.timed_entry:   # both ends: the window searches entries, the dynamics holds for them
        params['launch_window']['timed_entry'] = True
        params['launch_dynamics']['timed_entry'] = True
    # one sea, from the same directions (the radar scans polar and the window fits them when it is
    # short-crested or comes from more than one direction, MODEL.md §12.6)
    for node in ('fpso_motion', 'launch_dynamics', 'launch_advisor', 'wave_radar', 'launch_window', LIFT_WINDOW_NODE):
        params[node].update(_directions(args))
    if args.davits is not None or args.heading_control is not None:
        # fpso_motion publishes its scenario's true heading and wave direction (fpso/heading,
        # wave_direction) as a gyro and a wave radar would: the advisor follows them, a turn included
        params['launch_advisor'].update({'wave_direction_input': 'topic', 'heading_input': 'topic'})
        # the launch too: after a turn in a fixed sea the wave at the craft is the one the hull sees
        params['launch_dynamics']['wave_direction_input'] = 'topic'
        # and the launch and lift windows (with --windows): searched on the relative direction after a turn
        for node in ('launch_window', LIFT_WINDOW_NODE):
            params[node]['wave_direction_input'] = 'topic'
        if args.davits is not None:
            params['launch_advisor']['davits'] = args.davits
        if args.heading_control is not None:
            params['launch_advisor']['heading_control'] = args.heading_control
    if args.recovery_advisory:
        params['launch_advisor']['recovery_advisory'] = True
    if args.launch_side is not None:   # every node that maps motion messages onto the model plane
        # (bridge_display is not a graph node: give it the side yourself)
        for node in ('fpso_motion', 'launch_dynamics', 'launch_advisor', 'wave_radar', 'launch_window',
                     LIFT_WINDOW_NODE, 'bag_recorder', 'scene'):
            params[node]['launch_side'] = args.launch_side
    for node, name, value, _item in _node_param_items(args):
        params[node][name] = value
    if args.record is not None:
        params['bag_recorder'].setdefault('output', str(Path(args.record).resolve()))
    return params


def _respawn_policy(args: argparse.Namespace) -> RespawnPolicy:
    try:
        return RespawnPolicy(max_respawns=args.max_respawns, backoff_initial_s=args.respawn_backoff,
                             backoff_max_s=max(16.0, args.respawn_backoff))
    except ValueError as error:
        raise ValueError(f'--max-respawns / --respawn-backoff: {error}') from error


NODE_PARAM_NODES = (tuple(GRAPH_NODES) + tuple(WINDOW_NODES) + (LIFT_WINDOW_NODE, 'bag_recorder', ALERTS_NODE)
                    + tuple(VIEW_NODES))
"""The nodes ``--node-param`` can address."""

RESPAWNED = NODE_PARAM_NODES
"""The nodes the graph restarts (not graph_driver, the clock); bag_recorder into a new bag
folder (:func:`_recorder_restart_command`)."""


def _recorder_restart_command(first_bag: Path):
    """The restarted recorder's command: the same with ``output`` the next free
    ``<DIR>.restart<k>`` (the killed recorder's bag stays as its last checkpoint left it)."""
    def command(process) -> List[str]:
        return with_parameter(process.command, 'output', str(next_bag_folder(first_bag)))
    return command


def _yaml_scalar(text: str) -> object:
    """A ``--node-param`` value read as the node's rcl reads it (``1e308`` is a number)."""
    return ros_parameter_value(text)


def _driver_params(args: argparse.Namespace, nodes: List[str]) -> Dict[str, object]:
    trigger_at = args.trigger_at if args.trigger_at is not None else args.duration / 3.0
    return {'sim_time': bool(args.sim_time), 'rate_factor': float(args.rate_factor),
            'duration_s': float(args.duration), 'trigger_at_s': float(trigger_at),
            'expected_clock_subscribers': len(nodes),
            # the recording begins with every topic matched (ros/recorder_ready.py)
            'wait_for_recorder': bool(args.record), 'recorder_timeout_s': float(args.record_timeout),
            # the first advisory before the launch (and, on sim time, before the full rate)
            'wait_for_advisory': True, 'advisory_timeout_s': float(args.advisory_timeout)}


def _graph_nodes(args: argparse.Namespace) -> List[str]:
    """The nodes the options ask for, in start order (graph_driver apart)."""
    return list(GRAPH_NODES) + (list(WINDOW_NODES) if args.windows else []) \
        + ([LIFT_WINDOW_NODE] if args.lift_window else []) \
        + ([ALERTS_NODE] if args.alerts else []) + (list(VIEW_NODES) if getattr(args, 'scene', True) else []) \
        + (['bag_recorder'] if args.record else [])


def _commands(args: argparse.Namespace, nodes: List[str]) -> Dict[str, List[str]]:
    """Each node's command line, graph_driver's last."""
    params = _node_params(args)
    ns_args = namespace_args(args.namespace)
    commands = {name: node_command(name, params[name], use_sim_time=args.sim_time, log_level=args.log_level,
                                   extra_ros_args=ns_args) for name in nodes}
    commands['graph_driver'] = node_command('graph_driver', _driver_params(args, nodes), log_level=args.log_level,
                                            module_only=True, extra_ros_args=ns_args)
    return commands


def run(args: argparse.Namespace) -> int:
    _check(args)
    domain_id = args.domain_id if args.domain_id is not None else int(os.environ.get('ROS_DOMAIN_ID', '0'))
    env = graph_environment(domain_id)
    nodes = _graph_nodes(args)
    ns_args = namespace_args(args.namespace)
    commands = _commands(args, nodes)
    _preflight(commands, args)   # before any process starts
    announce_compilation('graph')   # the nodes will compile the kernels on an empty cache
    supervisor = Supervisor(env)
    print(f'rescue-craft-sim graph: {args.design} design, sea state {args.sea_state}, seed {args.seed}, '
          f'ROS_DOMAIN_ID {domain_id}, {len(nodes)} nodes'
          + (f', namespace /{args.namespace.strip("/")}' if ns_args else '')
          + (f', {args.launch_side} davit' if args.launch_side else ''), flush=True)

    def _terminate(_signum, _frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, _terminate)
    # A shell starts background jobs with SIGINT ignored, and Python then keeps it ignored:
    # the supervisor must still hear Ctrl-C / SIGINT, or its nodes outlive it.
    previous_int = signal.signal(signal.SIGINT, signal.default_int_handler)
    status = 0
    try:
        for name in nodes:
            process = supervisor.start(name, commands[name])
            print(f'  started {name} (pid {process.pid})', flush=True)
        driver = supervisor.start('graph_driver', commands['graph_driver'])
        print(f'  started graph_driver (pid {driver.pid})', flush=True)
        restart_commands = ({'bag_recorder': _recorder_restart_command(Path(args.record).resolve())}
                            if args.record else {})
        watch = RespawnWatch(supervisor, RESPAWNED, _respawn_policy(args), restart_commands=restart_commands)
        while driver.running():
            for event in watch.poll():
                # On stdout with the advisories (what an operator watches), and on stderr.
                print(f'rescue-craft-sim graph: {event.message}', flush=True)
                if event.kind != 'restarted':
                    print(f'rescue-craft-sim graph: {event.message}', file=sys.stderr, flush=True)
            if watch.given_up:
                for why in watch.given_up.values():
                    print(f'rescue-craft-sim graph: {why}; stopping the graph', file=sys.stderr, flush=True)
                status = 1
                break
            unwatched = [p for p in supervisor.exited() if p is not driver and p.name not in RESPAWNED]
            if unwatched:
                for process in unwatched:
                    print(f'rescue-craft-sim graph: node {process.name} exited with status '
                          f'{process.popen.returncode} (not restarted); stopping the graph', file=sys.stderr)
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
        signal.signal(signal.SIGINT, previous_int)
    unclean = {name: code for name, code in statuses.items() if code not in (0, None)}
    if unclean:
        print(f'rescue-craft-sim graph: exit statuses {unclean}', file=sys.stderr)
    print('rescue-craft-sim graph: all nodes stopped', flush=True)
    return status
