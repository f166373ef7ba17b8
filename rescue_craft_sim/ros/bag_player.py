"""Publishing side of ``rescue-craft-sim replay``: a bag's messages with their recorded QoS
and a ``/clock`` at a rate factor (the command in :mod:`rescue_craft_sim.cli.commands.replay`
reads the bag and plans the topics; this is the only part that needs rclpy)."""
from __future__ import annotations

import argparse
import sys
import time
from typing import Any, Dict, List

import rclpy
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message, serialize_message
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock

from rescue_craft_sim.bags.reader import BagMessage
from rescue_craft_sim.live.message_fields import planar_twist, roll_from_quaternion
from rescue_craft_sim.vessel.ship_frame import world_to_body_yz
from rescue_craft_sim.ros.message_types import message_class
from rescue_craft_sim.settings import topics


ODOMETRY = 'nav_msgs/msg/Odometry'


def world_twist_to_child_frame(raw: bytes) -> bytes:
    """An Odometry (CDR) whose twist was recorded in ``world`` (bags from before the child-frame
    convention) re-expressed in its child frame, rotated by the pose's roll, so that today's
    nodes read it right."""
    odom = deserialize_message(raw, Odometry)
    o = odom.pose.pose.orientation
    v_y, v_z, _rate = planar_twist(odom, 'world')
    odom.twist.twist.linear.y, odom.twist.twist.linear.z = world_to_body_yz(
        roll_from_quaternion(o.x, o.y, o.z, o.w), v_y, v_z)
    return serialize_message(odom)


def publish_bag(args: argparse.Namespace, plan: Dict[str, Any], messages: List[BagMessage],
                clock_topic: str = topics.CLOCK, twist_frame: str = 'child') -> int:
    """Publish ``messages`` (raw CDR, stamp order) on their topics with the planned QoS, and a
    /clock at ``args.rate`` times real time; ``args`` are the replay command's options.
    ``twist_frame`` 'world' (a bag from before the child-frame convention): its Odometry
    twists are converted to the child frame before they are published."""
    if twist_frame == 'world':
        odometry = {topic for topic, (type_name, _q) in plan.items() if type_name == ODOMETRY}
        messages = [BagMessage(m.topic, m.msgtype, m.timestamp_ns, world_twist_to_child_frame(m.raw), None)
                    if m.topic in odometry else m for m in messages]
        if odometry:
            print(f'replay: Odometry twists of {", ".join(sorted(odometry))} recorded in world (a bag from '
                  'before the child-frame convention): converted to the child frame', flush=True)
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)  # Ctrl-C: plain KeyboardInterrupt
    node = rclpy.create_node('bag_replay')
    try:
        publishers = {}
        for topic, (type_name, q) in plan.items():
            profile = QoSProfile(
                history=HistoryPolicy.KEEP_LAST, depth=q.depth,
                reliability=ReliabilityPolicy.RELIABLE if q.reliable else ReliabilityPolicy.BEST_EFFORT,
                durability=DurabilityPolicy.TRANSIENT_LOCAL if q.latched else DurabilityPolicy.VOLATILE)
            publishers[topic] = node.create_publisher(message_class(type_name), topic, profile)
        clock_pub = None if args.no_clock else node.create_publisher(Clock, clock_topic, 10)
        _wait_for_subscribers(node, args, clock_pub, publishers, clock_topic)

        start_ns = messages[0].timestamp_ns
        end_ns = messages[-1].timestamp_ns + int(args.hold * 1e9)
        wall0 = time.monotonic()
        clock_period_s = 1.0 / args.clock_hz
        index = 0
        print(f'replay: clock starts at {start_ns * 1e-9:.3f} s, rate x{args.rate:g}', flush=True)
        while True:
            sim_ns = start_ns + int((time.monotonic() - wall0) * args.rate * 1e9)
            if clock_pub is not None:  # the clock first: a node stamps what it receives with it
                clock = Clock()
                clock.clock.sec, clock.clock.nanosec = divmod(min(sim_ns, end_ns), 1_000_000_000)
                clock_pub.publish(clock)
            due = index < len(messages)
            while index < len(messages) and messages[index].timestamp_ns <= sim_ns:
                publishers[messages[index].topic].publish(messages[index].raw)
                index += 1
            if due and index >= len(messages):
                print(f'replay: all {index} messages published; holding the clock to '
                      f'{end_ns * 1e-9:.3f} s', flush=True)
            if index >= len(messages) and sim_ns >= end_ns:
                break
            time.sleep(clock_period_s)
        print(f'replayed {index} messages on {len(publishers)} topics, '
              f'{(end_ns - start_ns) * 1e-9:.1f} s of bag time at x{args.rate:g} '
              f'in {time.monotonic() - wall0:.1f} s wall', flush=True)
        _drain(publishers)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def _wait_for_subscribers(node, args: argparse.Namespace, clock_pub, publishers: Dict[str, Any],
                          clock_topic: str) -> None:
    """Bounded wait on matched subscriptions (discovery can take seconds), never a guess."""
    deadline = time.monotonic() + args.wait_timeout
    wanted = []
    for item in args.wait_for_topic:
        topic, _sep, count = item.partition('=')
        if topic not in publishers:
            raise ValueError(f'--wait-for-topic {item}: {topic} is not a replayed topic of the bag')
        if count and not count.isdigit():
            raise ValueError(f'--wait-for-topic {item}: N must be a whole number')
        wanted.append((publishers[topic], int(count or 1), topic))
    if clock_pub is not None and args.clock_subscribers:
        wanted.append((clock_pub, args.clock_subscribers, clock_topic))
    for publisher, count, topic in wanted:
        while publisher.get_subscription_count() < count:
            if time.monotonic() > deadline:
                print(f'replay: warning: {topic} has {publisher.get_subscription_count()} of {count} '
                      f'subscribers after {args.wait_timeout:g} s; starting anyway', file=sys.stderr)
                break
            time.sleep(0.02)


def _drain(publishers: Dict[str, Any]) -> None:
    """Give reliable writers a moment to deliver the last samples before the process ends."""
    for publisher in publishers.values():
        wait = getattr(publisher, 'wait_for_all_acked', None)
        if wait is not None:
            try:
                wait(Duration(seconds=2.0))
            except Exception:  # noqa: BLE001 - best effort at exit
                pass
