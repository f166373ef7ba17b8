#!/usr/bin/env python3
"""A stand-in advisor for the consumer-side tests: publishes a GO on ``advisory`` at 1 Hz
with ``qos.advisory_qos()`` (the heartbeat of the contract), and on SIGINT publishes STALE
("advisor shutting down") and waits for it to be acknowledged before leaving — what
launch_advisor does once the publisher side of the contract (rules helper) lands.

    python test/advisory_standin.py [--pause-at-s T --pause-s D] [--no-stale-on-shutdown]

``--pause-at-s``: stop publishing for ``--pause-s`` seconds after T s (a hung advisor that
is still alive: the consumer must see the deadline missed, not liveliness lost).
"""
from __future__ import annotations

import argparse
import signal
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import rclpy  # noqa: E402
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue  # noqa: E402
from rclpy.duration import Duration  # noqa: E402
from rclpy.signals import SignalHandlerOptions  # noqa: E402

from rescue_craft_sim.ros import qos  # noqa: E402


def advisory(level: bytes, message: str, stamp_s: float, age_s: float) -> DiagnosticStatus:
    name = {DiagnosticStatus.OK: 'GO', DiagnosticStatus.STALE: 'STALE'}[level]
    values = {'level': name, 'stamp_s': f'{stamp_s:.3f}', 'age_s': f'{age_s:.1f}', 'design': 'conventional',
              'source': 'sea_state'}
    return DiagnosticStatus(level=level, name='launch_advisor', message=message, hardware_id='conventional',
                            values=[KeyValue(key=k, value=v) for k, v in values.items()])


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument('--pause-at-s', type=float, default=None)
    parser.add_argument('--pause-s', type=float, default=0.0)
    parser.add_argument('--no-stale-on-shutdown', action='store_true')
    args = parser.parse_args()
    # rclpy's own SIGINT handler shuts the context down before a last message can go out:
    # keep Python's (KeyboardInterrupt) so the STALE can be published on the way out.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('advisory_standin')
    publisher = node.create_publisher(DiagnosticStatus, 'advisory', qos.advisory_qos())
    started = time.monotonic()
    predicted_s = node.get_clock().now().nanoseconds * 1e-9
    next_at = started
    print('standin: publishing', flush=True)
    try:
        while True:
            rclpy.spin_once(node, timeout_sec=0.05)
            now = time.monotonic()
            paused = (args.pause_at_s is not None and
                      args.pause_at_s <= now - started < args.pause_at_s + args.pause_s)
            if now >= next_at:
                next_at += 1.0
                if not paused:
                    stamp_s = node.get_clock().now().nanoseconds * 1e-9
                    publisher.publish(advisory(DiagnosticStatus.OK, 'GO: stand-in advisory', stamp_s,
                                               stamp_s - predicted_s))
    except KeyboardInterrupt:
        if not args.no_stale_on_shutdown:
            stamp_s = node.get_clock().now().nanoseconds * 1e-9
            publisher.publish(advisory(DiagnosticStatus.STALE, 'STALE: advisor shutting down', stamp_s, 0.0))
            acked = publisher.wait_for_all_acked(Duration(seconds=2.0))
            print(f'standin: STALE published on shutdown (acknowledged: {acked})', flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
