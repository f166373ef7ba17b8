"""``rescue-craft-sim replay BAG``: publish a bag into ROS with its original QoS and a /clock.

The clock starts at the bag's first timestamp and runs ``--rate`` times faster than the
wall clock; each message is published (as the recorded CDR bytes, not re-encoded) when the
clock reaches its bag timestamp, so nodes started with ``use_sim_time:=true`` run on the
recorded motion. Each topic is published with the QoS its recorded publishers offered
(reliability, durability; a transient-local topic such as ``advisory`` stays latched for
late subscribers). DDS does not tell a subscriber the publisher's history depth, so a
recorded depth of 0 becomes 1 for latched topics (the current value) and
:data:`VOLATILE_DEPTH` otherwise.

The publishing itself (rclpy) is :mod:`rescue_craft_sim.ros.bag_player`; this module stays ROS-free.
"""
from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any, Dict, Sequence

import yaml

from rescue_craft_sim.craft.kernel_cache import announce_compilation
from rescue_craft_sim.settings import topics
from rescue_craft_sim.settings.choices import DESIGNS
from rescue_craft_sim.cli.commands.options import CommandOptions, SettingType
from rescue_craft_sim.cli.commands.common import print_json

if TYPE_CHECKING:  # rosbags loads when the command runs, not with the parser
    from rescue_craft_sim.bags.reader import Qos

NAME = 'replay'
HELP = 'publish a recorded bag into ROS with its original QoS and a /clock at a chosen rate'
VOLATILE_DEPTH = 100
CLOCK_TOPIC = topics.CLOCK


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('bag', metavar='BAG', help='rosbag2 bag folder (mcap or sqlite3)')
    parser.add_argument('--rate', type=SettingType(CommandOptions, 'replay_rate'), default=1.0, metavar='X',
                        help='clock rate factor: simulated seconds per wall second, 0.01 to 1000 (default 1)')
    parser.add_argument('--clock-hz', type=SettingType(CommandOptions, 'clock_hz'), default=100.0, metavar='HZ',
                        help='/clock messages per wall second, 1 to 2000 (default 100)')
    parser.add_argument('--topics', nargs='+', metavar='TOPIC', help='replay only these topics')
    parser.add_argument('--exclude-topics', nargs='+', default=[], metavar='TOPIC',
                        help='do not replay these topics (e.g. outputs the live nodes will recompute)')
    parser.add_argument('--no-clock', action='store_true', help='do not publish /clock')
    parser.add_argument('--clock-subscribers', type=SettingType(CommandOptions, 'clock_subscribers'), default=0,
                        metavar='N',
                        help='wait (up to --wait-timeout) until N nodes subscribe to /clock')
    parser.add_argument('--wait-for-topic', action='append', default=[], metavar='TOPIC[=N]',
                        help='wait (up to --wait-timeout) until TOPIC has N subscribers (default 1; '
                             'repeatable)')
    parser.add_argument('--wait-timeout', type=SettingType(CommandOptions, 'wait_timeout_s'), default=30.0,
                        metavar='S',
                        help='longest wait for subscribers, wall s (default 30)')
    parser.add_argument('--hold', type=SettingType(CommandOptions, 'hold_s'), default=0.0, metavar='S',
                        help='keep publishing /clock for S simulated seconds after the last message')
    parser.add_argument('--domain-id', type=SettingType(CommandOptions, 'domain_id'), metavar='N',
                        help='ROS_DOMAIN_ID, 0 to 232 (default: environment)')
    parser.add_argument('--verify', action=argparse.BooleanOptionalAction, default=True,
                        help='refuse a bag that fails bag-verify (CRCs, records, counts; default on); '
                             '--no-verify replays it anyway')
    parser.add_argument('--plot', metavar='OUT.png',
                        help='no ROS: draw the recorded launch (craft/accel, wire/tension, launch/phase, '
                             'craft/odom and fpso/odom for the hull clearance) into this new PNG against the '
                             'limit policy, and exit (docs/plots_and_scene.md)')
    parser.add_argument('--limits', metavar='NAME|FILE', help='with --plot: the limit policy whose levels are '
                        'drawn (default: the shipped v4)')
    offline = parser.add_argument_group('offline (no ROS): the replay harness drives the core objects')
    offline.add_argument('--offline', action='store_true',
                         help='replay through the offline harness and compare with the recorded advisories')
    offline.add_argument('--schedule', choices=('auto', 'recorded', 'timer'), default='auto',
                         help='when advisories are predicted (default: as recorded, else the node timers)')
    offline.add_argument('--design', choices=DESIGNS, help='re-run as this design')
    offline.add_argument('--set', action='append', default=[], metavar='SECTION.KEY=VALUE',
                         help='a changed model parameter, e.g. winch.payout_speed_m_s=0.5 (repeatable)')
    offline.add_argument('--advisor', action='append', default=[], metavar='KEY=VALUE',
                         help='a changed advisor setting, e.g. n_runs=50, or one of launch_advisor\'s own, '
                              'e.g. davits=port,starboard (a live bag does not carry them; repeatable)')
    offline.add_argument('--namespace', metavar='NS',
                         help='the graph to replay from a bag of `graph --namespace NS` topics '
                              '(default: the bag\'s only graph)')
    offline.add_argument('--json', action='store_true', help='print one JSON object')


@dataclass(frozen=True)
class ReplayQos:
    """What a replay publisher uses for one topic (plain values, converted to rclpy by nodes.bag_player)."""
    reliable: bool
    latched: bool
    depth: int


def replay_qos(offered: Sequence[Qos]) -> ReplayQos:
    """The publisher QoS that reproduces what the recorded publishers offered."""
    # lazy: rosbags loads when the command runs, never with the parser (test/test_cli.py)
    from rosbags.interfaces import QosHistory, QosReliability

    from rescue_craft_sim.bags.reader import qos_is_latched
    latched = qos_is_latched(offered)
    reliable = not offered or all(p.reliability == QosReliability.RELIABLE for p in offered)
    depths = [p.depth for p in offered if p.history == QosHistory.KEEP_LAST and p.depth > 0]
    depth = max(depths) if depths else (1 if latched else VOLATILE_DEPTH)
    return ReplayQos(reliable=reliable, latched=latched, depth=depth)


def _assignments(items: Sequence[str], option: str, nested: bool) -> Dict[str, Any]:
    """``KEY=VALUE`` (or ``SECTION.KEY=VALUE``) items -> dict; values parsed as YAML scalars."""
    result: Dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition('=')
        if not sep or not key:
            raise ValueError(f'{option} {item!r}: expected KEY=VALUE')
        value = yaml.safe_load(text)
        if nested:
            section, dot, name = key.partition('.')
            if not dot or not name:
                raise ValueError(f'{option} {item!r}: expected SECTION.KEY=VALUE, e.g. winch.payout_speed_m_s=0.5')
            result.setdefault(section, {})[name] = value
        else:
            result[key] = value
    return result


def _offline(args: argparse.Namespace) -> int:
    # lazy: numpy and the core load when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.bags.replay_harness import (LEE_WALL_KEY, HarnessOptions, bag_lee_advice, compare_advisories,
                                                      replay_bag)
    from rescue_craft_sim.live.advisor import AdvisorNodeSettings   # lazy, as the harness above
    advisor = _assignments(args.advisor, '--advisor', False)
    # launch_advisor's own settings (davits, heading_control ...): a text one as written (30, not 30.0)
    texts = {f.name for f in fields(AdvisorNodeSettings) if f.type in (str, 'str')}
    names = {f.name for f in fields(AdvisorNodeSettings)}
    node = {key: (item.partition('=')[2] if key in texts else advisor[key])
            for key, item in ((i.partition('=')[0], i) for i in args.advisor) if key in names}
    advisor = {key: value for key, value in advisor.items() if key not in names}
    options = HarnessOptions(design=args.design, schedule=args.schedule,
                             launch_overrides=_assignments(args.set, '--set', True) or None,
                             advisor_overrides=advisor, advisor_node_overrides=node, namespace=args.namespace)
    announce_compilation(NAME)   # the harness runs the launch kernel
    result = replay_bag(args.bag, options)
    replayed = result.advisory_records
    differences = compare_advisories(result.recorded_advisories, replayed) if result.recorded_advisories else []
    # the lee advice, where the bag has it: all but its one wall-clock figure (a live bag's)
    recorded_lee = bag_lee_advice(args.bag, args.namespace)
    lee_differences = compare_advisories(recorded_lee, result.lee_records, ignore=(LEE_WALL_KEY,))
    if args.json:
        print_json({'bag': str(args.bag), 'schedule': result.schedule, 'design': result.design,
                    'motion_samples': result.motion_samples,
                    'advisories': [{'stamp_s': r.stamp_s, 'level': r.level, 'reason': r.reason}
                                   for r in replayed],
                    'recorded': len(result.recorded_advisories),
                    'differences': [{'index': d.index, 'stamp_s': d.stamp_s, 'level': list(d.level),
                                     'reason': list(d.reason),
                                     'values': {k: list(v) for k, v in sorted(d.values.items())}}
                                    for d in differences],
                    'lee_recorded': len(recorded_lee), 'lee_differences': len(lee_differences),
                    'outputs': len(result.outputs)})
        return 0
    print(f'{args.bag}: {result.motion_samples} FPSO motion samples, {len(result.outputs)} outputs, '
          f'schedule {result.schedule}, design {result.design}')
    beats = 0
    for record in replayed:
        if record.heartbeat_s is not None:   # the 1 Hz re-publication of the same advisory
            beats += 1
            continue
        print(f'  {record.stamp_s:10.3f} s  {record.level:8s} {record.reason}')
    if beats:
        print(f'  (and {beats} heartbeats re-publishing them at 1 Hz)')
    if result.recorded_advisories:
        same = 'reproduced exactly' if not differences else f'{len(differences)} differ'
        print(f'recorded advisories (heartbeats included): {len(result.recorded_advisories)}, {same}')
        for difference in differences[:20]:
            print('  ' + difference.describe())
    if recorded_lee:
        same = 'reproduced exactly' if not lee_differences else f'{len(lee_differences)} differ'
        print(f'recorded lee advice: {len(recorded_lee)}, {same} ({LEE_WALL_KEY} aside)')
        for difference in lee_differences[:20]:
            print('  ' + difference.describe())
    return 0


def _verify(bag: str) -> None:
    """Raise BagVerificationError (one line: the first problem) unless the bag is sound."""
    # lazy: rosbags loads when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.bags.common import BagVerificationError
    from rescue_craft_sim.bags.verify import verify_bag
    report = verify_bag(bag)
    if not report.ok:
        more = f' (and {len(report.damage) - 1} more)' if len(report.damage) > 1 else ''
        raise BagVerificationError(bag, f'fails verification: {report.damage[0].line()}{more}; '
                                   'see rescue-craft-sim bag-verify, or replay it anyway with --no-verify')


def _plot(args: argparse.Namespace) -> int:
    """``--plot``: the recorded launch as a picture (no ROS, no re-simulation)."""
    # lazy: numpy, rosbags and matplotlib load only when a plot is asked for
    from rescue_craft_sim.bags.launch_trace import read_launch_trace
    from rescue_craft_sim.cli.commands.common import check_new_file
    from rescue_craft_sim.decision.limits import load_limit_policy
    from rescue_craft_sim.studies.plots import optional_pyplot_available
    check_new_file(args.plot, '--plot')
    missing = optional_pyplot_available()
    if missing:
        raise ValueError(f'--plot: {missing}')
    policy = load_limit_policy(args.limits)
    # lazy: matplotlib loads only once the inputs are checked
    from rescue_craft_sim.studies.launch_plot import LaunchTrace, launch_plot_data, plot_launch
    reading = read_launch_trace(args.bag, args.design, args.namespace or '')
    trace = LaunchTrace(reading['time_s'], reading['phase'], reading['accel_y_m_s2'], reading['accel_z_m_s2'],
                        reading['wire_tension_n'], reading['hull_clearance_m'], reading['design'], str(args.bag))
    rate_hz = (trace.time_s.size - 1) / max(float(trace.time_s[-1] - trace.time_s[0]), 1e-9)
    data = launch_plot_data(trace, policy, f'{reading["design"]} launch recorded in {args.bag} '
                            f'({reading["launch_side"]} davit; from t = {reading["start_stamp_s"]:.2f} s)\n'
                            f'craft samples at {rate_hz:.0f} Hz: peaks between samples not shown')
    plot_launch(data, args.plot)
    if reading['design_source'] == 'assumed':
        print(f'rescue-craft-sim replay: note: {args.bag} does not say its design: drawn against the '
              'conventional davit\'s limits (--design concept to change)', file=sys.stderr)
    peaks = '; '.join(f'{phase}: |a_y| {v["accel_y_max_g"]:.3f} g, a_z up {v["accel_z_up_max_g"]:.3f} g, '
                      f'down {v["accel_z_down_max_g"]:.3f} g' for phase, v in data.peaks.items())
    print(f'{args.plot}: {trace.time_s.size} craft samples of {args.bag} ({rate_hz:.0f} Hz), {peaks}; '
          f'wire tension max {data.tension_max_kn:.1f} kN (NO-GO {data.tension_nogo_kn:.1f} kN)'
          + ('' if data.clearance_min_m is None else f', hull clearance min {data.clearance_min_m:.2f} m'))
    return 0


def run(args: argparse.Namespace) -> int:
    if getattr(args, 'verify', True):
        _verify(args.bag)
    if getattr(args, 'plot', None):
        return _plot(args)
    if args.offline:
        return _offline(args)
    # lazy: rosbags and numpy load when the command runs, never with the parser
    from rescue_craft_sim.bags.reader import open_bag
    from rescue_craft_sim.live.message_fields import LEGACY_CONVENTIONS, bag_conventions
    reader = open_bag(args.bag, require_topics=args.topics or ())
    with reader:
        topics = [t for t in (args.topics or sorted(reader.topics))
                  if t not in set(args.exclude_topics) and t != CLOCK_TOPIC]
        plan = {t: (reader.topics[t].msgtype, replay_qos(reader.topics[t].qos)) for t in topics}
        messages = list(reader.messages(topics, decode=False)) if topics else []
        _side, twist_frame = bag_conventions({**LEGACY_CONVENTIONS, **reader.custom_data})
    if not messages:
        raise ValueError(f'bag {args.bag}: no messages to replay on the chosen topics')
    if args.domain_id is not None:
        os.environ['ROS_DOMAIN_ID'] = str(args.domain_id)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    from rescue_craft_sim.ros.bag_player import publish_bag   # rclpy lives in ros/ only
    return publish_bag(args, plan, messages, CLOCK_TOPIC, twist_frame)
