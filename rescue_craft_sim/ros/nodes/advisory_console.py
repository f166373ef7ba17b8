"""``rescue-craft-sim-console``: the bridge-side example consumer, a terminal view of the advisory.

Subscribes to ``advisory`` (diagnostic_msgs/DiagnosticStatus) with the advisory's contract
profile :func:`rescue_craft_sim.ros.qos.advisory_qos` — reliable, transient-local (the
current advisory at once, even when started late), 2 s deadline, AUTOMATIC liveliness
with a 2 s lease — and shows the level, the reason, the key probabilities and the age.

It shows **STALE** — never the last GO — when DDS says the advisory cannot be trusted:

- *liveliness lost*: no live publisher of ``advisory`` any more (the advisor was killed,
  hung, or its host is gone: detected within the 2 s lease);
- *deadline missed*: no advisory for longer than the deadline (the advisor re-publishes
  at 1 Hz, so a live one never misses it); cleared by the next advisory;
- *incompatible QoS*: the publisher does not offer the contract (e.g. an advisor without
  a deadline): nothing it sends would reach us, so there is nothing to show but STALE;
- *more than one publisher*: two matched writers of ``advisory`` (QoS matched event):
  which one is current cannot be told;
- *malformed advisory*: a level not 0..3 (``message_fields.read_status``) is shown as
  STALE with the reason, counted and logged; no message ends the console.

The last advisory received stays visible underneath, marked as not valid now.

    rescue-craft-sim-console [--domain-id N] [--once] [--timeout S] [--no-colour]
                             [--deadline-s S] [--lease-s S]

``--once`` prints the first advisory received and exits (status 0; 1 if none came within
``--timeout``, or at once if the publisher's QoS is incompatible). On a terminal the view
is redrawn every second; otherwise (a pipe, a log) a block is printed whenever what is
shown changes. It needs this package (its QoS profile
and message conversions); a bridge application can instead copy the ~20 lines of QoS and
event handling below (docs/ros_interface.md has the contract).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time
from typing import Dict, List, Optional, Tuple

import rclpy
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import qos_policy_name_from_kind

from rescue_craft_sim.decision.advisory import format_probability
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.runtime import guarded

COLOURS = {'GO': '\033[1;32m', 'CAUTION': '\033[1;33m', 'NO-GO': '\033[1;31m', 'STALE': '\033[1;35m'}
RESET = '\033[0m'


def key_probabilities(values: Dict[str, str], count: int = 3) -> List[str]:
    """The criteria with the highest NO-GO upper bounds, limiting criterion first."""
    names = sorted({key.split('.')[0] for key in values if key.endswith('.p_upper')})
    limiting = values.get('limiting_criterion')

    def upper(name: str) -> float:
        value = conversions.optional_float(values.get(f'{name}.p_upper'))
        return -1.0 if math.isnan(value) else value

    ranked = sorted(names, key=lambda n: (n != limiting, -upper(n)))[:count]
    def probability(key: str) -> str:   # per cent, as the advisory's reasons and the bridge page write it
        return format_probability(conversions.optional_float(values.get(key)))

    lines = []
    for name in ranked:
        unit = values.get(f'{name}.unit', '')
        lines.append(f'{name:<22} P = {probability(name + ".p_exceed"):>7}  upper '
                     f'{probability(name + ".p_upper"):>7}  threshold '
                     f'{values.get(name + ".threshold", "?")} {unit}  P90 {values.get(name + ".p90", "?")} {unit}')
    return lines


def render(status: Optional[DiagnosticStatus], now_s: float, colour: bool,
           link_problem: Optional[str] = None) -> str:
    """What the console shows: the advisory, or STALE with ``link_problem`` and the last
    advisory underneath, marked as not valid now."""
    def head(level: str) -> str:
        return f'{COLOURS[level]}{level}{RESET}' if colour else level

    if status is None:
        first = (f'LAUNCH ADVISORY: {head("STALE")}   {link_problem}' if link_problem
                 else f'LAUNCH ADVISORY: {head("STALE")}   waiting for the advisory (no advisory received yet)')
        return first
    level, reason, values = conversions.status_to_advisory_fields(status)
    stamp = conversions.optional_float(values.get('stamp_s'))
    age = 'unknown' if math.isnan(stamp) else f'{max(0.0, now_s - stamp):.1f} s'
    heartbeat_age = values.get('age_s')  # the advisor's heartbeat carries the prediction's age
    details = (f'(age {age}{"; prediction age " + heartbeat_age + " s" if heartbeat_age else ""}; '
               f'design {values.get("design", "?")}, {values.get("sea_state", "?")}, '
               f'source {values.get("source", "n/a")}, {values.get("n_valid", "?")}/{values.get("n_runs", "?")} runs)')
    lines: List[str] = []
    if link_problem:
        lines += [f'LAUNCH ADVISORY: {head("STALE")}   {link_problem}',
                  f'  last advisory received (NOT VALID NOW): {level} {details}', f'    {reason}']
        return '\n'.join(lines)
    lines += [f'LAUNCH ADVISORY: {head(level)}   {details}', f'  {reason}']
    probabilities = key_probabilities(values)
    if probabilities:
        lines.append('  key probabilities of reaching the NO-GO level:')
        lines += ['    ' + line for line in probabilities]
    lines.append(f'  motion input: age {values.get("input_age_s", "?")} s, window {values.get("window_s", "?")} s, '
                 f'rejected NaN {values.get("rejected_non_finite", "?")} samples, '
                 f'out of order {values.get("rejected_out_of_order", "?")} samples')
    return '\n'.join(lines)


class AdvisoryConsole(Node):
    """Holds the latest advisory and what DDS says about its publisher."""

    def __init__(self, deadline_s: float = qos.ADVISORY_DEADLINE_S,
                 lease_s: float = qos.ADVISORY_LEASE_S, topic: str = 'advisory') -> None:
        super().__init__('advisory_console')
        self.latest: Optional[DiagnosticStatus] = None
        self.received = 0
        self.alive_publishers: Optional[int] = None  # None: no liveliness news yet
        self.deadline_missed = False
        self.incompatible: Optional[str] = None
        self.awaiting_fresh = False  # liveliness was lost: only an advisory sent after it counts
        self.matched_publishers: Optional[int] = None
        self.malformed = 0
        self.unusable: Optional[str] = None   # why the last message could not be handled
        events = SubscriptionEventCallbacks(deadline=self._on_deadline, liveliness=self._on_liveliness,
                                            incompatible_qos=self._on_incompatible, matched=self._on_matched)
        self.create_subscription(DiagnosticStatus, topic,
                                 guarded(self, 'advisory', self._on_advisory, self._on_unusable),
                                 qos.advisory_qos(deadline_s, lease_s), event_callbacks=events)
        self._deadline_s = deadline_s

    # callbacks: a new advisory clears a missed deadline; liveliness is DDS's own word
    def _on_advisory(self, msg: DiagnosticStatus) -> None:
        problem = conversions.read_status(msg).problem
        if problem:   # shown as STALE by render() / shown(), which read it the same way
            self.malformed += 1
            self.get_logger().warning(f'advisory: {problem}: shown as STALE', throttle_duration_sec=10.0)
        self.latest = msg
        self.received += 1
        self.deadline_missed = False
        self.incompatible = None
        self.awaiting_fresh = False
        self.unusable = None

    def _on_unusable(self, reason: str) -> None:
        self.malformed += 1
        self.unusable = reason

    def _on_matched(self, info) -> None:
        self.matched_publishers = int(info.current_count)

    def _on_deadline(self, info) -> None:
        self.deadline_missed = True

    def _on_liveliness(self, info) -> None:
        self.alive_publishers = int(info.alive_count)
        if self.alive_publishers == 0:
            # A returning (restarted) advisor is alive before its first advisory arrives:
            # until then the last one is still the dead advisor's, not to be shown as valid.
            self.awaiting_fresh = True

    def _on_incompatible(self, info) -> None:
        self.incompatible = qos_policy_name_from_kind(info.last_policy_kind)

    def link_problem(self) -> Optional[str]:
        """Why the advisory cannot be trusted now (None: it can)."""
        if self.alive_publishers == 0:
            return 'STALE: advisor liveliness lost (no live publisher of advisory)'
        several = conversions.several_writers(self.matched_publishers, 'advisory')
        if several:
            return f'STALE: {several}'
        if self.unusable is not None:
            return f'STALE: {self.unusable}'
        if self.incompatible is not None:
            return (f'STALE: the advisory publisher offers an incompatible QoS ({self.incompatible}); '
                    'nothing it sends reaches this console')
        if self.deadline_missed:
            return f'STALE: advisory deadline missed (nothing received for more than {self._deadline_s:g} s)'
        if self.awaiting_fresh:
            return 'STALE: advisor alive again; waiting for its first advisory'
        return None

    def shown(self) -> Tuple[str, str]:
        """(level, reason) of what is shown: STALE on a link problem, else the advisory's."""
        problem = self.link_problem()
        if problem is not None:
            return 'STALE', problem
        if self.latest is None:
            return 'STALE', 'waiting for the advisory'
        level, reason, _values = conversions.status_to_advisory_fields(self.latest)
        return level, reason

    def now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog='rescue-craft-sim-console',
                                     description='Terminal view of the launch advisory; STALE when the '
                                                 'advisor is gone (liveliness) or silent (deadline).')
    parser.add_argument('--domain-id', type=int, default=None, help='ROS_DOMAIN_ID (default: $ROS_DOMAIN_ID)')
    parser.add_argument('--once', action='store_true', help='print the first advisory and exit')
    parser.add_argument('--timeout', type=float, default=30.0, help='with --once: longest wait, s')
    parser.add_argument('--no-colour', action='store_true', help='plain text')
    parser.add_argument('--deadline-s', type=float, default=qos.ADVISORY_DEADLINE_S,
                        help='requested deadline, s (>= the advisor\'s 2 s offer, or no match)')
    parser.add_argument('--lease-s', type=float, default=qos.ADVISORY_LEASE_S,
                        help='requested liveliness lease, s (>= the advisor\'s 2 s offer)')
    args, ros_args = parser.parse_known_args(argv)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    domain = args.domain_id if args.domain_id is not None else int(os.environ.get('ROS_DOMAIN_ID', '0'))
    rclpy.init(args=[sys.argv[0]] + ros_args, domain_id=domain)
    node = AdvisoryConsole(args.deadline_s, args.lease_s)
    tty = sys.stdout.isatty()
    colour = tty and not args.no_colour
    status = 0
    try:
        deadline = time.monotonic() + args.timeout
        shown_at = 0.0
        shown_key: Optional[Tuple[str, str]] = None
        while rclpy.ok():
            rclpy.spin_once(node, timeout_sec=0.1)
            if args.once:
                if node.latest is not None:
                    print(render(node.latest, node.now_s(), colour, node.link_problem()), flush=True)
                    break
                if node.incompatible is not None:  # nothing will ever arrive: say so now
                    print(render(None, node.now_s(), colour, node.link_problem()), flush=True)
                    status = 1
                    break
                if time.monotonic() > deadline:
                    print(f'no advisory within {args.timeout:g} s', file=sys.stderr)
                    status = 1
                    break
                continue
            key = node.shown()
            if tty and time.monotonic() - shown_at >= 1.0:
                shown_at = time.monotonic()
                print('\033[2J\033[H' + render(node.latest, node.now_s(), colour, node.link_problem()),
                      flush=True)
            elif not tty and key != shown_key:
                # A pipe or a log: one block per change of what is shown (not per heartbeat).
                print(render(node.latest, node.now_s(), colour, node.link_problem()) + '\n', flush=True)
            shown_key = key
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == '__main__':
    sys.exit(main())
