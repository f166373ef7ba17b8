"""``rescue-craft-sim record OUTPUT``: record topics of a running graph to a rosbag2 bag.

Runs the ``bag_recorder`` node in this process with the options as its parameters
(config/nodes/bag_recorder.yaml gives the defaults); Ctrl-C or SIGTERM closes the bag.
An existing OUTPUT is never overwritten.
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import List

from rescue_craft_sim.settings.config_io import config_dir
from rescue_craft_sim.cli.commands.options import CommandOptions, SettingType

NAME = 'record'
HELP = 'record topics of the running node graph to a rosbag2 bag (MCAP by default)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('output', metavar='OUTPUT', help='bag folder to create (never overwritten)')
    parser.add_argument('--storage', choices=('mcap', 'sqlite3'), default='mcap', help='default mcap')
    parser.add_argument('--topics', nargs='+', metavar='TOPIC',
                        help='topics to record (default: every topic the graph publishes)')
    parser.add_argument('--max-file-size-mb', type=SettingType(CommandOptions, 'max_file_size_mb'), default=0.0,
                        metavar='MB', help='start a new storage file beyond this size (0 = never)')
    parser.add_argument('--max-file-duration-s', type=SettingType(CommandOptions, 'max_file_duration_s'),
                        default=0.0, metavar='S',
                        help='start a new storage file after this much message time (0 = never)')
    parser.add_argument('--use-sim-time', action='store_true',
                        help='timestamp with /clock (a graph run with --sim-time, or a replay)')
    parser.add_argument('--domain-id', type=SettingType(CommandOptions, 'domain_id'), metavar='N',
                        help='ROS_DOMAIN_ID, 0 to 232 (default: environment)')


def recorder_arguments(args: argparse.Namespace) -> List[str]:
    """The bag_recorder command line (``--ros-args`` part) for these options."""
    output = Path(args.output).resolve()
    if output.exists():
        raise ValueError(f'bag {output}: exists already; refusing to overwrite a bag')
    ros_args = ['--ros-args', '--params-file', str(config_dir() / 'nodes' / 'bag_recorder.yaml'),
                '-p', f'output:={output}', '-p', f'storage:={args.storage}',
                '-p', f'max_file_size_mb:={float(args.max_file_size_mb)!r}',
                '-p', f'max_file_duration_s:={float(args.max_file_duration_s)!r}']
    if args.topics:
        ros_args += ['-p', 'topics:=[' + ', '.join(args.topics) + ']']
    if args.use_sim_time:
        ros_args += ['-p', 'use_sim_time:=true']
    return ros_args


def run(args: argparse.Namespace) -> int:
    ros_args = recorder_arguments(args)
    if args.domain_id is not None:
        os.environ['ROS_DOMAIN_ID'] = str(args.domain_id)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    # lazy: rclpy and rosbags load when the command runs, never with the parser
    from rescue_craft_sim.ros.nodes.bag_recorder import main as recorder_main
    return recorder_main(['bag_recorder'] + ros_args)
