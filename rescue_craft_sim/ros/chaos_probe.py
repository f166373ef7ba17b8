"""The chaos run's outside checker: its own rclpy process that records what a bridge would see.

    python -m rescue_craft_sim.ros.chaos_probe --out TRACE [--ros-args ...]

Subscribes, as any consumer would, to ``fpso/accel`` (SENSOR: the stamp of every FPSO motion
sample) and ``advisory`` (the contract's QoS, ``qos.advisory_qos()``), follows ``/clock``
(``use_sim_time`` true by default) and writes one line per event to TRACE, flushed every
0.2 s (``supervisor/chaos.read_trace_lines`` reads it)::

    m <stamp_s> <wall_s>                                      a motion sample
    a <wall_s> <sim_s> <level> <stamp_s> <heartbeat_s> <message>   an advisory
    c <wall_s> <sim_s>                                        the clock, 10 per wall second
    l <wall_s> <alive_count>                                  the advisory's liveliness changed
    d <wall_s>                                                the advisory's deadline missed
    x <wall_s> <messages>                                     a malformed burst it published

On SIGUSR1 it publishes a burst of malformed FPSO motion: ``MALFORMED_PAIRS`` odom and accel
messages stamped now with non-finite values, from publishers it creates for the burst (once
something other than itself subscribes to them, at most ``MATCH_TIMEOUT_S``) and removes
again, so that the graph sees a second motion source only for the burst. It records only
the finite motion samples it receives, so its own burst is not taken for motion.

``wall_s`` is ``time.monotonic()``, the clock the chaos script stamps its faults with. It judges
nothing itself: the invariants are computed afterwards from the file.
"""
from __future__ import annotations

import argparse
import math
import signal
import sys
import time
from typing import IO, Any, List, Optional, Sequence, Tuple

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import AccelStamped
from nav_msgs.msg import Odometry
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.parameter import Parameter

from rescue_craft_sim.live.message_fields import read_status, stamp_to_s
from rescue_craft_sim.ros import qos
from rescue_craft_sim.ros.runtime import run_node, steady_timer
from rescue_craft_sim.settings import topics

FLUSH_PERIOD_S = 0.2
CLOCK_SAMPLE_PERIOD_S = 0.1
MALFORMED_PAIRS = 10
MATCH_TIMEOUT_S = 5.0


def _number(text: Optional[str]) -> float:
    try:
        return float(text) if text is not None else math.nan
    except ValueError:
        return math.nan


class ChaosProbe(Node):
    def __init__(self, out: IO[str]) -> None:
        super().__init__('chaos_probe', parameter_overrides=[Parameter('use_sim_time', value=True)])
        self._out = out
        self._lines: List[str] = []
        self.create_subscription(AccelStamped, topics.FPSO_ACCEL, self._on_motion, qos.SENSOR)
        events = SubscriptionEventCallbacks(deadline=self._on_deadline, liveliness=self._on_liveliness)
        self.create_subscription(DiagnosticStatus, topics.ADVISORY, self._on_advisory, qos.advisory_qos(),
                                 event_callbacks=events)
        steady_timer(self, CLOCK_SAMPLE_PERIOD_S, self._on_clock_sample)
        steady_timer(self, FLUSH_PERIOD_S, self.flush)
        self._burst_asked = False
        self._burst: Optional[Tuple[float, Any, Any]] = None   # (asked at, odom publisher, accel publisher)
        signal.signal(signal.SIGUSR1, self._on_burst_signal)

    def _sim_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_motion(self, msg: AccelStamped) -> None:
        linear = msg.accel.linear
        if not all(math.isfinite(v) for v in (linear.x, linear.y, linear.z)):
            return   # a malformed sample (this probe's burst): not motion
        self._lines.append(f'm {stamp_to_s(msg.header.stamp):.6f} {time.monotonic():.6f}\n')

    def _on_advisory(self, msg: DiagnosticStatus) -> None:
        reading = read_status(msg)
        message = ' '.join(reading.reason.split())
        self._lines.append(f'a {time.monotonic():.6f} {self._sim_s():.6f} {reading.level} '
                           f'{_number(reading.values.get("stamp_s")):.6f} '
                           f'{_number(reading.values.get("heartbeat_s")):.6f} {message}\n')

    def _on_clock_sample(self) -> None:
        self._lines.append(f'c {time.monotonic():.6f} {self._sim_s():.6f}\n')
        self._step_burst()

    def _on_burst_signal(self, _signum: int, _frame: Any) -> None:
        self._burst_asked = True   # only noted: the burst is published from the timer

    def _step_burst(self) -> None:
        if self._burst_asked and self._burst is None:
            self._burst_asked = False
            self._burst = (time.monotonic(), self.create_publisher(Odometry, topics.FPSO_ODOM, qos.SENSOR),
                           self.create_publisher(AccelStamped, topics.FPSO_ACCEL, qos.SENSOR))
        if self._burst is None:
            return
        asked_at, odom_publisher, accel_publisher = self._burst
        # the probe's own accel subscription counts too
        matched = odom_publisher.get_subscription_count() >= 1 and accel_publisher.get_subscription_count() >= 2
        if not matched and time.monotonic() - asked_at < MATCH_TIMEOUT_S:
            return
        sent = 0
        if matched:
            for _ in range(MALFORMED_PAIRS):
                stamp = self.get_clock().now().to_msg()
                odom, accel = Odometry(), AccelStamped()
                odom.header.stamp = accel.header.stamp = stamp
                odom.pose.pose.position.z = odom.twist.twist.linear.z = math.nan
                accel.accel.linear.x = accel.accel.linear.y = accel.accel.linear.z = math.nan
                odom_publisher.publish(odom)
                accel_publisher.publish(accel)
                sent += 2
        self._lines.append(f'x {time.monotonic():.6f} {sent}\n')
        self.destroy_publisher(odom_publisher)
        self.destroy_publisher(accel_publisher)
        self._burst = None

    def _on_liveliness(self, info) -> None:
        self._lines.append(f'l {time.monotonic():.6f} {info.alive_count}\n')

    def _on_deadline(self, _info) -> None:
        self._lines.append(f'd {time.monotonic():.6f}\n')

    def flush(self) -> None:
        if self._lines:
            self._out.write(''.join(self._lines))
            self._out.flush()
            self._lines.clear()

    def close(self) -> None:
        self.flush()


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = list(sys.argv if argv is None else argv)
    ros_args = args[args.index('--ros-args'):] if '--ros-args' in args else []
    own = args[1:len(args) - len(ros_args)]
    parser = argparse.ArgumentParser(prog='chaos_probe', description=__doc__.splitlines()[0])
    parser.add_argument('--out', required=True, help='the trace file to write (appended to)')
    options = parser.parse_args(own)
    with open(options.out, 'a', encoding='utf-8') as out:
        return run_node(lambda: ChaosProbe(out), [args[0]] + ros_args, signals_after_close=True)


if __name__ == '__main__':
    sys.exit(main())
