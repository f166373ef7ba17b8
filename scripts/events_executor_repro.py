#!/usr/bin/env python3
"""Minimal reproduction: rclpy's experimental EventsExecutor ``spin()`` runs no timers.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_DOMAIN_ID=172 .venv/bin/python scripts/events_executor_repro.py

One node, one 200 Hz timer counting its calls, spun for 2 s three ways. With rclpy 7.1.6
(ros-jazzy-rclpy from PyPI) this printed:

    spin():            0 timer calls in 2 s; spin() had not returned 3 s after rclpy.shutdown()
    spin_once() loop:  ~390 timer calls in 2 s
    SingleThreadedExecutor.spin(): ~390 timer calls in 2 s

So a timer-driven node under ``EventsExecutor.spin()`` (fpso_motion) publishes nothing and
ignores Ctrl-C. ``rescue_craft_sim.ros.runtime.SteppedEventsExecutor`` steps it with
``spin_once`` instead. Each variant runs in its own process (a hung spin() is killed).
"""
from __future__ import annotations

import subprocess
import sys

CHILD = r'''
import sys, threading, time, rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
variant = sys.argv[1]
rclpy.init()
node = rclpy.create_node('events_executor_repro')
calls = [0]
node.create_timer(1 / 200, lambda: calls.__setitem__(0, calls[0] + 1))
executor = SingleThreadedExecutor() if variant == 'single' else EventsExecutor()
executor.add_node(node)
def stop():
    print(f'{calls[0]} timer calls in 2 s', flush=True)
    rclpy.shutdown()
threading.Timer(2.0, stop).start()
if variant == 'spin_once':
    try:
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
    except Exception:   # ExternalShutdownException once rclpy.shutdown() ran
        pass
else:
    try:
        executor.spin()
    except Exception:
        pass
print('returned', flush=True)
'''


def main() -> int:
    for label, variant in (('EventsExecutor.spin()', 'spin'), ('EventsExecutor.spin_once() loop', 'spin_once'),
                           ('SingleThreadedExecutor.spin()', 'single')):
        try:
            out = subprocess.run([sys.executable, '-c', CHILD, variant], capture_output=True, text=True,
                                 timeout=5.0).stdout
            returned = 'returned' in out
        except subprocess.TimeoutExpired as expired:
            raw = expired.stdout or b''
            out = raw.decode() if isinstance(raw, bytes) else raw
            returned = False
        first = out.splitlines()[0] if out.strip() else 'no output'
        print(f'{label:34s} {first}; {"returned" if returned else "did NOT return after rclpy.shutdown()"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
