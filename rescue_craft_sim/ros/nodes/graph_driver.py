"""``graph_driver``: the session clock and script of ``rescue-craft-sim graph``.

One small node (run as ``python -m rescue_craft_sim.ros.nodes.graph_driver``) that
- with ``sim_time``: publishes ``/clock`` (rosgraph_msgs/Clock) running up to ``rate_factor``
  times faster than the wall clock, once every node with ``use_sim_time`` subscribes to it,
  and never more than ``max_lead_s`` ahead of the slowest node's ``/sim_progress``
  (:mod:`rescue_craft_sim.supervisor.sim_clock`: on a loaded machine the run slows down rather than
  losing samples); at the end it prints the rate achieved and which nodes held the clock;
- with ``wait_for_recorder`` (``graph --record``): once the rest of the graph is up, holds the
  start (under sim time publishing ``/clock`` at its start value, so the nodes see a time)
  until ``bag_recorder`` reports every recorded topic matched (ros/recorder_ready.py), at
  most ``recorder_timeout_s`` of wall time; then it starts anyway and warns naming the
  unmatched topics. The hold's length is in the ``graph started`` line;
- with ``wait_for_advisory`` (``graph``): under sim time runs the clock at
  ``first_advisory_rate_factor`` (x0.25) until the first GO / CAUTION / NO-GO advisory (the
  advisor's first completed prediction), at most ``advisory_timeout_s`` of wall time, then at
  ``rate_factor``. Not a full hold: the advisor judges staleness on the steady clock too (a
  stopped /clock is STALE within 2 s), so a held clock would make its data stale and the
  finished prediction be discarded (the outage rule); at x0.25 the motion stays fresh on
  both clocks and the motion chain takes a sixteenth of the CPU it takes at x4. A loaded
  machine thus delays the first advisory in simulated time by a quarter of the
  prediction's wall time, not four times it;
- triggers the launch (``launch/start``, std_srvs/Trigger) at ``trigger_at_s`` of graph time;
  with ``wait_for_advisory`` only once the newest advisory is GO, CAUTION or NO-GO, or, after
  ``advisory_timeout_s`` of wall time, saying plainly that it launches while STALE;
- prints each advisory (and launch window, lift window, lee advice and recovery advisory) when its level
  or reason changes, each launch phase, and the timed water entry's events (hold, entry time,
  resume); a malformed advisory or window (a level not 0..3) is printed as STALE with the reason, and while two advisory
  publishers are matched every advisory is STALE (which one is current cannot be told);
- exits (status 0) after ``duration_s`` of graph (simulated or wall) time.
It never uses ``use_sim_time`` itself: it is the clock.
"""
from __future__ import annotations

import json
import sys
import time
from typing import Any, Dict, Optional, Sequence, Tuple

import rclpy
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header, String
from std_srvs.srv import Trigger

from rescue_craft_sim.decision.levels import LEVELS
from rescue_craft_sim.supervisor.sim_clock import DEFAULT_MAX_LEAD_S, DEFAULT_REPORT_TIMEOUT_S, ClockGovernor
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.recorder_ready import READY_TOPIC, RecorderReadiness
from rescue_craft_sim.ros.sim_progress import SIM_PROGRESS_TOPIC
from rescue_craft_sim.settings.topics import LAUNCH_WINDOW, LEE_ADVICE, LIFT_WINDOW, RECOVERY_ADVISORY
from rescue_craft_sim.ros.runtime import (ParamSpec, ValidatedParameters, at_least, boolean, greater_than, guarded,
                                          in_range, integer_at_least, run_node)

WALL_TICK_HZ = 20.0
"""Ticks per second on wall time: the launch trigger and the end of the session are due
within 50 ms of their time (``clock_hz`` is the /clock rate under sim time)."""
TIMED_ENTRY_EVENTS = ('hold', 'entry_time', 'resume')   # launch events printed (graph --timed-entry)
CLOCK_START_S = 1.0  # sim time starts here (0 means "no clock yet" to an rclpy node)
STATUS_LABELS = ((LAUNCH_WINDOW, 'WINDOW'), (LIFT_WINDOW, 'LIFT'), (LEE_ADVICE, 'LEE'),
                 (RECOVERY_ADVISORY, 'RECOVERY'))
"""The statuses printed beside the advisory, each under its label (``[t = ...] LIFT  GO  haul in now``)."""
COMPLETED_LEVELS = tuple(level for level in LEVELS if level != 'STALE')
"""The levels of a completed prediction's advisory; STALE (and anything else) is not one."""

PARAMETERS = (
    ParamSpec('sim_time', False, 'publish /clock and run simulated time', boolean),
    ParamSpec('rate_factor', 10.0, 'simulated seconds per wall second', in_range(0.01, 1000.0)),
    ParamSpec('clock_hz', 200.0, '/clock messages per wall second', in_range(1.0, 2000.0)),
    ParamSpec('duration_s', 120.0, 'graph time to run, s', greater_than(0.0)),
    ParamSpec('trigger_at_s', 20.0, 'graph time of the launch trigger, s (< 0: never)'),
    ParamSpec('expected_clock_subscribers', 4, 'nodes to wait for on /clock before starting it',
              integer_at_least(0)),
    ParamSpec('max_lead_s', DEFAULT_MAX_LEAD_S, 'sim time: most simulated seconds the clock may run '
              'ahead of the slowest node (supervisor/sim_clock.py)', in_range(0.05, 60.0)),
    ParamSpec('progress_timeout_s', DEFAULT_REPORT_TIMEOUT_S, 'sim time: wall seconds after its last '
              'progress report that a node stops holding the clock', in_range(0.1, 60.0)),
    ParamSpec('start_timeout_s', 60.0, 'longest wait for the graph to come up, wall s', at_least(0.0)),
    ParamSpec('wait_for_recorder', False, 'hold the start until bag_recorder reports every recorded topic '
              'matched (graph --record)', boolean),
    ParamSpec('recorder_timeout_s', 20.0, 'longest hold for the recorder after the graph is up, wall s; '
              'then the clock starts anyway (WARN naming the unmatched topics)', at_least(0.0)),
    ParamSpec('wait_for_advisory', False, 'the launch waits for a GO, CAUTION or NO-GO advisory; under sim '
              'time the clock runs at first_advisory_rate_factor until the first one (graph)', boolean),
    ParamSpec('advisory_timeout_s', 300.0, 'longest wait for that advisory, wall s (the clock from the start, '
              'the launch from its trigger time); then each goes on with a plain warning',
              in_range(0.0, 86400.0)),
    ParamSpec('first_advisory_rate_factor', 0.25, 'sim time, with wait_for_advisory: simulated s per wall s '
              'until the first advisory (at most rate_factor)', in_range(0.01, 1000.0)),
)


class GraphDriver(Node):
    def __init__(self) -> None:
        super().__init__('graph_driver')
        self.params = ValidatedParameters(self, PARAMETERS, lambda values, changed: None)
        self._clock_pub = self.create_publisher(Clock, '/clock', 10)
        self.governor = ClockGovernor(self.params['rate_factor'], self.params['max_lead_s'],
                                      self.params['progress_timeout_s'])
        self.create_subscription(Header, SIM_PROGRESS_TOPIC, self._on_progress, qos.PROGRESS)
        self._trigger = self.create_client(Trigger, 'launch/start')
        # LATCHED matches an advisor with or without the deadline/liveliness contract; the
        # liveliness event still tells when no advisor is left (then the output says STALE).
        self.create_subscription(DiagnosticStatus, 'advisory',
                                 guarded(self, 'advisory', self._on_advisory, self._on_unusable_advisory),
                                 qos.LATCHED, event_callbacks=SubscriptionEventCallbacks(
                                     liveliness=self._on_liveliness, matched=self._on_matched))
        self._advisory_writers = 0
        self.create_subscription(String, 'launch/phase', self._on_phase, qos.EVENTS)
        # the timed water entry's events (graph --timed-entry): hold, entry time, resume
        self.create_subscription(String, 'launch/events', self._on_event, qos.EVENTS)
        # the launch window (graph --windows), the lift window (--lift-window), the lee advice (graph
        # --davits, --heading-control) and the recovery advisory (graph --recovery-advisory), each
        # printed like the advisory, when its level or reason changes
        self._last_shown: Dict[str, Tuple[str, str]] = {}
        for topic, label in STATUS_LABELS:
            self.create_subscription(DiagnosticStatus, topic, self._status_printer(topic, label), qos.LATCHED)
        # the recorder's start-up report and when it arrived (monotonic s)
        self._recorder: Optional[Tuple[float, RecorderReadiness]] = None
        if self.params['wait_for_recorder']:
            self.create_subscription(String, READY_TOPIC, self._on_recorder_ready, qos.LATCHED)
        self._graph_up_s: Optional[float] = None   # when every node was up (monotonic s)
        self._hold_note = ''
        self._wall_start: Optional[float] = None
        self._waiting_since = time.monotonic()
        self._triggered = False
        self._trigger_due_s: Optional[float] = None   # when the launch came due and waited (monotonic s)
        # sim time: the clock crawls until the first advisory (its wall s, once over)
        self._crawl_rate = min(self.params['first_advisory_rate_factor'], self.params['rate_factor'])
        self._crawling = bool(self.params['sim_time'] and self.params['wait_for_advisory'])
        self._crawled_s: Optional[float] = None
        if self._crawling:
            self.governor.rate_factor = self._crawl_rate
        self._last_advisory: Optional[Tuple[str, str]] = None
        self._last_phase = None
        self.finished = False
        # On wall time nothing is published per tick (only the trigger and the end are due):
        # 200 ticks a second cost 13 % of a core there (docs/ros_interface.md), 20 do as well.
        tick_hz = self.params['clock_hz'] if self.params['sim_time'] else min(self.params['clock_hz'], WALL_TICK_HZ)
        self.create_timer(1.0 / tick_hz, self._tick,
                          clock=rclpy.clock.Clock(clock_type=rclpy.clock.ClockType.STEADY_TIME))

    def graph_time_s(self) -> float:
        """Graph time since the start: simulated (sim_time) or wall seconds."""
        if self._wall_start is None:
            return 0.0
        return self.governor.clock_s if self.params['sim_time'] else time.monotonic() - self._wall_start

    def _on_progress(self, msg: Header) -> None:
        self.governor.report(msg.frame_id, conversions.stamp_to_s(msg.stamp) - CLOCK_START_S, time.monotonic())

    def _ready_to_start(self) -> bool:
        wanted = self.params['expected_clock_subscribers'] if self.params['sim_time'] else 0
        # Every node up: listening to /clock, the launch service there (if a launch is
        # wanted) and the advisor publishing; so simulated time starts for all at once.
        if (self._clock_pub.get_subscription_count() >= wanted
                and (self.params['trigger_at_s'] < 0 or self._trigger.service_is_ready())
                and self.count_publishers('advisory') >= 1):
            return True
        if time.monotonic() - self._waiting_since > self.params['start_timeout_s']:
            self.get_logger().warning(f'graph not complete after {self.params["start_timeout_s"]:g} s '
                                      f'({self._clock_pub.get_subscription_count()} of {wanted} nodes on '
                                      '/clock, or no launch/start, or no advisory): starting anyway')
            return True
        return False

    def _on_recorder_ready(self, msg: String) -> None:
        self._recorder = (time.monotonic(), RecorderReadiness.from_message(msg))

    def _recorder_ready(self, now_s: float) -> bool:
        """Whether the recording can begin: a report that came after the graph was up (an
        earlier one may predate a node's publishers) says ready, or the hold timed out."""
        if not self.params['wait_for_recorder']:
            return True
        assert self._graph_up_s is not None
        held_s = now_s - self._graph_up_s
        report = (self._recorder[1] if self._recorder is not None and self._recorder[0] >= self._graph_up_s
                  else None)
        if report is not None and report.ready:
            self._hold_note = f'; recorder ready after a {held_s:.2f} s hold ({len(report.recording)} topics matched)'
            return True
        if held_s <= self.params['recorder_timeout_s']:
            return False
        unmatched = (', '.join(report.unmatched) or 'none recorded yet') if report is not None \
            else f'no report on {self.resolve_topic_name(READY_TOPIC)}'
        self.get_logger().warning(f'bag_recorder not ready after {self.params["recorder_timeout_s"]:g} s '
                                  f'(unmatched: {unmatched}): starting the session anyway')
        self._hold_note = f'; recorder NOT ready after a {held_s:.2f} s hold (unmatched: {unmatched})'
        return True

    def _tick(self) -> None:
        if self.finished:
            return
        if self._wall_start is None:
            if self._graph_up_s is None:
                if not self._ready_to_start():
                    return
                self._graph_up_s = time.monotonic()
            if not self._recorder_ready(time.monotonic()):
                if self.params['sim_time']:   # held at its start: the nodes see a time, not 0
                    self._clock_pub.publish(Clock(clock=conversions.s_to_stamp(CLOCK_START_S)))
                return
            self._wall_start = time.monotonic()
            self.governor.step(self._wall_start)
            mode = (f'simulated time x{self.params["rate_factor"]:g}' if self.params['sim_time']
                    else 'wall time')
            crawl = (f'; x{self._crawl_rate:g} until the first advisory (at most '
                     f'{self.params["advisory_timeout_s"]:g} s of wall time)' if self._crawling else '')
            print(f'graph started ({mode}), running {self.params["duration_s"]:g} s{self._hold_note}{crawl}',
                  flush=True)
        if self.params['sim_time']:
            self._pace_first_advisory(time.monotonic())
            self.governor.step(time.monotonic())
        t = self.graph_time_s()
        if self.params['sim_time']:
            self._clock_pub.publish(Clock(clock=conversions.s_to_stamp(CLOCK_START_S + t)))
        trigger_at = self.params['trigger_at_s']
        if not self._triggered and 0 <= trigger_at <= t and self._launch_may_start(t, time.monotonic()):
            self._triggered = True
            if self._trigger.service_is_ready():
                self._trigger.call_async(Trigger.Request()).add_done_callback(self._on_triggered)
                print(f'[t = {t:7.1f} s] launch triggered', flush=True)
            else:
                print(f'[t = {t:7.1f} s] launch/start service not available: no launch', flush=True)
        if t >= self.params['duration_s']:
            self.finished = True
            if not self._triggered and self._trigger_due_s is not None:
                print(f'[t = {t:7.1f} s] no launch: the advisory stayed STALE ({self._advisory_reason()})',
                      flush=True)
            print(f'[t = {t:7.1f} s] duration reached', flush=True)
            if self.params['sim_time']:
                print(self.pace_summary(), flush=True)

    def _advisory_completed(self) -> bool:
        """Whether the newest advisory is a completed prediction's (GO, CAUTION or NO-GO)."""
        return self._last_advisory is not None and self._last_advisory[0] in COMPLETED_LEVELS

    def _advisory_reason(self) -> str:
        return self._last_advisory[1] if self._last_advisory is not None else 'no advisory received'

    def _pace_first_advisory(self, now_s: float) -> None:
        """Sim time: end the crawl at the first completed advisory, or after the timeout."""
        if not self._crawling:
            return
        assert self._wall_start is not None
        waited_s = now_s - self._wall_start
        t = self.graph_time_s()
        rate = self.params['rate_factor']
        if self._advisory_completed():
            print(f'[t = {t:7.1f} s] first advisory after {waited_s:.1f} s of wall time: the clock runs at '
                  f'x{rate:g} from now', flush=True)
        elif waited_s > self.params['advisory_timeout_s']:
            message = (f'no GO, CAUTION or NO-GO advisory after {self.params["advisory_timeout_s"]:g} s of wall '
                       f'time: the clock runs at x{rate:g} from now, the advisory STALE '
                       f'({self._advisory_reason()})')
            self.get_logger().warning(message)
            print(f'[t = {t:7.1f} s] {message}', flush=True)
        else:
            return
        self._crawling = False
        self._crawled_s = waited_s
        self.governor.rate_factor = rate

    def _launch_may_start(self, t: float, now_s: float) -> bool:
        """With ``wait_for_advisory`` the launch due waits for a completed advisory, at most
        ``advisory_timeout_s`` of wall time; then it starts, saying plainly that it is STALE."""
        if not self.params['wait_for_advisory'] or self._advisory_completed():
            return True
        timeout = self.params['advisory_timeout_s']
        if self._trigger_due_s is None:
            self._trigger_due_s = now_s
            print(f'[t = {t:7.1f} s] launch due: waiting for a non-STALE advisory (at most {timeout:g} s of '
                  'wall time)', flush=True)
        if now_s - self._trigger_due_s < timeout:
            return False
        message = (f'launching while the advisory is STALE: no GO, CAUTION or NO-GO advisory within {timeout:g} s '
                   f'of wall time ({self._advisory_reason()})')
        self.get_logger().warning(message)
        print(f'[t = {t:7.1f} s] {message}', flush=True)
        return True

    def pace_summary(self) -> str:
        """One line: the simulated rate achieved and which nodes held the clock back."""
        assert self._wall_start is not None
        wall_s = max(time.monotonic() - self._wall_start, 1e-9)
        held = ', '.join(f'{name} {seconds:.1f} s' for name, seconds in
                         sorted(self.governor.held_by.items(), key=lambda item: -item[1]))
        crawl = ''
        if self._crawled_s is not None or self._crawling:
            crawled_s = self._crawled_s if self._crawled_s is not None else wall_s
            crawl = f', x{self._crawl_rate:g} until the first advisory ({crawled_s:.1f} s of wall time)'
        return (f'simulated {self.governor.clock_s:.1f} s in {wall_s:.1f} s of wall time '
                f'(x{self.governor.clock_s / wall_s:.1f}, asked x{self.params["rate_factor"]:g}{crawl}); '
                f'clock held back by: {held or "nobody"}')

    def _on_triggered(self, future) -> None:
        reply = future.result()
        print(f'[t = {self.graph_time_s():7.1f} s] launch/start: '
              f'{"accepted" if reply.success else "refused"}: {reply.message}', flush=True)

    def _on_advisory(self, msg: DiagnosticStatus) -> None:
        level, reason, _values = conversions.status_to_advisory_fields(msg, 'advisory')
        several = conversions.several_writers(self._advisory_writers, 'advisory')
        self._print_advisory(('STALE', f'STALE: {several}') if several else (level, reason))

    def _print_advisory(self, shown: Tuple[str, str]) -> None:
        if shown != self._last_advisory:
            self._last_advisory = shown
            print(f'[t = {self.graph_time_s():7.1f} s] ADVISORY {shown[0]:<7} {shown[1]}', flush=True)

    def _on_unusable_advisory(self, why: str) -> None:
        self._print_advisory(('STALE', f'STALE: {why}'))

    def _on_matched(self, info) -> None:
        """Two advisory publishers: STALE until one is left, whose next advisory is printed."""
        were_several = conversions.several_writers(self._advisory_writers, 'advisory')
        self._advisory_writers = int(info.current_count)
        several = conversions.several_writers(self._advisory_writers, 'advisory')
        if several:
            self._print_advisory(('STALE', f'STALE: {several}'))
        elif were_several:
            self._last_advisory = None

    def _status_printer(self, topic: str, label: str) -> Any:
        """The subscription callback that prints ``topic``'s status as ``label`` (a malformed one STALE)."""
        def on_status(msg: DiagnosticStatus) -> None:
            level, reason, _values = conversions.status_to_advisory_fields(msg, topic)
            self._print_status(label, (level, reason))

        def on_error(why: str) -> None:
            self._print_status(label, ('STALE', f'STALE: {why}'))
        return guarded(self, topic, on_status, on_error)

    def _print_status(self, label: str, shown: Tuple[str, str]) -> None:
        if shown != self._last_shown.get(label):
            self._last_shown[label] = shown
            print(f'[t = {self.graph_time_s():7.1f} s] {label:<8} {shown[0]:<7} {shown[1]}', flush=True)

    def _on_liveliness(self, info) -> None:
        if info.alive_count == 0 and self._last_advisory is not None:
            self._last_advisory = None  # the next advisory (a restarted advisor's) is printed
            print(f'[t = {self.graph_time_s():7.1f} s] ADVISORY STALE   advisor gone: liveliness lost '
                  '(no live publisher of advisory)', flush=True)

    def _on_event(self, msg: String) -> None:
        event = json.loads(msg.data)
        if event.get('kind') in TIMED_ENTRY_EVENTS:
            detail = f': {event["detail"]}' if event.get('detail') else ''
            print(f'[t = {self.graph_time_s():7.1f} s] launch event {event["kind"]} at t = '
                  f'{float(event["t_s"]):.3f} s{detail}', flush=True)

    def _on_phase(self, msg: String) -> None:
        if msg.data != self._last_phase:
            self._last_phase = msg.data
            print(f'[t = {self.graph_time_s():7.1f} s] launch phase: {msg.data}', flush=True)


class _FiniteExecutor:
    """The executor for :func:`run_node`: a SingleThreadedExecutor that spins until the driver
    says it is done. It is made, emptied and shut down by run_node like every node's executor:
    one made and dropped inside the spin was shut down by no one, and its garbage collection
    after a Ctrl-C had shut the context down printed a traceback (``Executor.__del__``,
    InvalidHandle) on the graph's stderr."""

    def __init__(self) -> None:
        self._executor = rclpy.executors.SingleThreadedExecutor()
        self._node: Optional[GraphDriver] = None

    def add_node(self, node: GraphDriver) -> None:
        self._node = node
        self._executor.add_node(node)

    def remove_node(self, node: GraphDriver) -> None:
        self._executor.remove_node(node)
        self._node = None

    def spin(self) -> None:
        assert self._node is not None, 'add_node first'
        while rclpy.ok() and not self._node.finished:
            self._executor.spin_once(timeout_sec=0.1)

    def shutdown(self, timeout_sec: Optional[float] = None) -> bool:
        return self._executor.shutdown(timeout_sec=timeout_sec)


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(GraphDriver, args, executor_factory=_FiniteExecutor)


if __name__ == '__main__':
    sys.exit(main())
