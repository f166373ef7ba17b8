"""The readers of ``advisory`` and ``launch_window`` under faulty publishers, over real DDS on
loopback (ROS_DOMAIN_ID 200-203): bridge_display (its page's JSON, /api/state), the console
and graph_driver (its printout), each its own process, fed by the test's own publishers.

- A level byte 4 on the latched ``advisory`` and 9 on ``launch_window`` leave every reader
  running, showing STALE with the reason, also a display restarted onto the latched message.
- A second ``advisory`` publisher makes every reader STALE until one is left.
- ``heartbeat_timeout_s`` of the display is read-only at run time and bounded at start-up.
- A window is shown valid only while its publisher is there, beats, and the advisory is not
  STALE; a SIGKILLed window publisher's last window is not kept. The lift window (``lift_window``)
  beside it is shown by its own publisher: its publisher gone, it alone is STALE.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from typing import Any, Callable, Dict, Optional

import pytest

rclpy = pytest.importorskip('rclpy')

from console_process import Console  # noqa: E402
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue  # noqa: E402

from rescue_craft_sim.ros import qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest, free_port, http_json  # noqa: E402

CONTRACT_QOS = qos.advisory_qos()   # what the advisor offers (and the window node will)


def status(level_byte: bytes, message: str, **values: str) -> DiagnosticStatus:
    return DiagnosticStatus(level=level_byte, name='stand_in', message=message,
                            values=[KeyValue(key=k, value=v) for k, v in values.items()])


def now_s(graph: GraphUnderTest) -> float:
    return graph.node.get_clock().now().nanoseconds * 1e-9


def go_advisory(graph: GraphUnderTest) -> DiagnosticStatus:
    return status(DiagnosticStatus.OK, 'GO: stand-in advisory', level='GO', stamp_s=f'{now_s(graph):.6f}')


def go_window(graph: GraphUnderTest) -> DiagnosticStatus:
    t = now_s(graph)
    return status(DiagnosticStatus.OK, 'wait 10 s', level='GO', source='radar', stamp_s=f'{t:.6f}',
                  best_start_s=f'{t + 10.0:.6f}', valid_until_s=f'{t + 15.0:.6f}')


def haul_in_now(graph: GraphUnderTest) -> DiagnosticStatus:
    t = now_s(graph)
    return status(DiagnosticStatus.OK, 'haul in now', level='GO', source='radar', operation='recovery',
                  stamp_s=f'{t:.6f}', best_start_s=f'{t:.6f}', valid_until_s=f'{t + 15.0:.6f}')


class Display:
    """bridge_display as a child process and its page's state."""

    def __init__(self, graph: GraphUnderTest, name: str = 'bridge_display', **parameters: Any) -> None:
        self.port = free_port()
        self.graph = graph
        self.process = graph.start(name, {'port': self.port, **parameters}, module='bridge_display')

    def state(self) -> Dict[str, Any]:
        return http_json(f'http://127.0.0.1:{self.port}/api/state') or {}

    def shown(self) -> tuple:
        state = self.state()
        return state.get('level'), state.get('stale_reason'), state.get('reason')

    def window(self, topic: str = 'launch_window') -> Optional[tuple]:
        window = self.state().get(topic)
        return None if window is None else (window['level'], window['stale_reason'])

    def stale_window(self) -> Optional[tuple]:
        window = self.window()
        return window if window is not None and window[0] == 'STALE' else None


def wait(graph: GraphUnderTest, condition: Callable[[], Any], timeout_s: float, what: str,
         pump: Optional[Callable[[], None]] = None) -> Any:
    """Spin the probe (and ``pump`` the stand-in publishers) until ``condition()`` is truthy."""
    deadline = time.monotonic() + timeout_s
    while True:
        if pump is not None:
            pump()
        graph.executor.spin_once(timeout_sec=0.05)
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            logs = {p.name: graph.log(p.name)[-1500:] for p in graph.supervisor.processes
                    if (graph.log_dir / f'{p.name}.log').is_file()}
            raise AssertionError(f'timed out after {timeout_s} s waiting for {what}; logs: {logs}')


class Beats:
    """Publishes each publisher's message once a second (its heartbeat) while pumped."""

    def __init__(self) -> None:
        self.sources: Dict[Any, Callable[[], DiagnosticStatus]] = {}
        self._last: Dict[Any, float] = {}

    def __call__(self) -> None:
        now = time.monotonic()
        for publisher, make in list(self.sources.items()):
            if now - self._last.get(publisher, 0.0) >= 1.0:
                publisher.publish(make())
                self._last[publisher] = now


def running(graph: GraphUnderTest, *names: str) -> bool:
    return all(graph.supervisor.find(name).running() for name in names)


def test_malformed_levels_leave_every_reader_running_and_showing_stale(tmp_path):
    with GraphUnderTest(200, log_dir=tmp_path) as graph:
        advisory = graph.node.create_publisher(DiagnosticStatus, 'advisory', CONTRACT_QOS)
        window = graph.node.create_publisher(DiagnosticStatus, 'launch_window', CONTRACT_QOS)
        # published before any reader starts: transient-local hands it to each on arrival
        advisory.publish(status(b'\x04', 'GO: launch now', level='GO', stamp_s=f'{now_s(graph):.6f}'))
        window.publish(status(b'\x09', 'launch now', level='GO', stamp_s=f'{now_s(graph):.6f}'))
        display = Display(graph)
        console = Console(graph)
        graph.start('graph_driver', {'trigger_at_s': -1.0, 'duration_s': 600.0})

        wait(graph, lambda: display.shown()[2] == 'STALE: unknown advisory level 4', 60.0,
             'the display to read level 4 as STALE')
        assert display.shown()[0] == 'STALE'
        wait(graph, lambda: display.window() == ('STALE', 'unknown launch_window level 9'), 20.0,
             'the display to read the window level 9 as STALE')
        assert display.state()['malformed'] == {'advisory': 1, 'launch_window': 1}
        console.wait_for('STALE: unknown advisory level 4', 30.0)
        assert 'GO' not in console.levels_after(0.0), console.text()
        wait(graph, lambda: 'ADVISORY STALE   STALE: unknown advisory level 4' in graph.log('graph_driver')
             and 'WINDOW   STALE   STALE: unknown launch_window level 9' in graph.log('graph_driver'), 30.0,
             'graph_driver to print both as STALE')
        assert running(graph, 'bridge_display', 'console', 'graph_driver')

        # a display restarted onto the latched malformed advisory reads it again, and lives
        assert graph.supervisor.stop(display.process) == 0, graph.log('bridge_display')
        again = Display(graph, name='bridge_display_again')
        wait(graph, lambda: again.shown()[2] == 'STALE: unknown advisory level 4', 60.0,
             'the restarted display to read level 4 as STALE')
        # a good advisory afterwards is shown as it is: nothing of the malformed one sticks
        advisory.publish(go_advisory(graph))
        console.wait_for('LAUNCH ADVISORY: GO', 30.0)
        wait(graph, lambda: again.shown()[0] == 'GO', 20.0, 'GO after a good advisory')
        assert running(graph, 'bridge_display_again', 'console', 'graph_driver')
        for log in ('bridge_display', 'bridge_display_again', 'graph_driver'):
            assert 'Traceback' not in graph.log(log), graph.log(log)
        assert 'Traceback' not in console.text()


def test_a_second_advisory_publisher_makes_every_reader_stale_until_one_is_left(tmp_path):
    with GraphUnderTest(201, log_dir=tmp_path) as graph:
        beats = Beats()
        first = graph.node.create_publisher(DiagnosticStatus, 'advisory', CONTRACT_QOS)
        beats.sources[first] = lambda: go_advisory(graph)
        display = Display(graph)
        console = Console(graph)
        graph.start('graph_driver', {'trigger_at_s': -1.0, 'duration_s': 600.0})
        wait(graph, lambda: display.shown()[0] == 'GO', 60.0, 'GO from one publisher', beats)
        wait(graph, lambda: 'ADVISORY GO' in graph.log('graph_driver'), 30.0, 'the driver to print GO', beats)
        console.wait_for('LAUNCH ADVISORY: GO', 30.0)

        # The second writer is a participant of its own, as a stale copy of the advisor would be:
        # Fast DDS counts two AUTOMATIC-liveliness writers of one participant as one liveliness
        # entry, and removing one of them once left the reader at alive_count 0 (the console then
        # showed "liveliness lost" while the first kept publishing).
        other = rclpy.Context()
        rclpy.init(context=other, domain_id=graph.domain_id)
        other_node = rclpy.create_node('second_advisor', context=other)
        second = other_node.create_publisher(DiagnosticStatus, 'advisory', CONTRACT_QOS)
        flip = {'n': 0}

        def alternate() -> DiagnosticStatus:   # GO and STALE in turn, as a stale copy of the advisor would
            flip['n'] += 1
            return go_advisory(graph) if flip['n'] % 2 else status(DiagnosticStatus.STALE, 'STALE: other copy')
        beats.sources[second] = alternate
        two = 'two advisory publishers: cannot tell which is current'
        wait(graph, lambda: display.shown()[:2] == ('STALE', two), 20.0, 'the display STALE with two', beats)
        two_at = console.wait_for(f'STALE: {two}', 20.0)
        wait(graph, lambda: f'ADVISORY STALE   STALE: {two}' in graph.log('graph_driver'), 20.0,
             'the driver to print STALE with two', beats)
        samples = []
        for _ in range(12):                    # each publisher's GO keeps arriving: never shown
            beats()
            graph.spin_for(0.25)
            samples.append(display.shown()[0])
        assert samples == ['STALE'] * 12, samples
        assert 'GO' not in console.levels_after(two_at), console.text()

        removed_at = time.monotonic()   # before: the console may print GO while the participant closes
        del beats.sources[second]
        other_node.destroy_node()
        rclpy.shutdown(context=other)
        wait(graph, lambda: display.shown()[0] == 'GO', 20.0, 'GO once one publisher is left', beats)
        console.wait_for('LAUNCH ADVISORY: GO', 20.0, after=removed_at)

        def go_printed_again() -> bool:
            driver = graph.log('graph_driver')
            return driver.rfind('ADVISORY GO') > driver.find(f'STALE: {two}')
        wait(graph, go_printed_again, 20.0, 'the driver to print GO again', beats)
        assert running(graph, 'bridge_display', 'console', 'graph_driver')


def test_the_displays_heartbeat_timeout_is_bounded_and_read_only(tmp_path):
    with GraphUnderTest(202, log_dir=tmp_path) as graph:
        display = Display(graph)
        wait(graph, lambda: display.state(), 60.0, 'the page to be served')
        for value in (0.0, 1.5, 60.0):
            (result,) = graph.set_parameters('bridge_display', {'heartbeat_timeout_s': value})
            assert not result.successful, value
            assert result.reason == 'heartbeat_timeout_s is a safety setting: read-only at run time', result.reason
        assert graph.get_parameters('bridge_display', ['heartbeat_timeout_s']) == [2.0]
        assert display.state()['heartbeat_timeout_s'] == 2.0
        (result,) = graph.set_parameters('bridge_display', {'update_rate_hz': 2.0})   # others stay settable
        assert result.successful, result.reason
        assert graph.supervisor.stop(display.process) == 0

        for k, value in enumerate((0.0, 1.0, 5.0)):
            name = f'bridge_display_{k}'
            process = graph.start(name, {'port': free_port(), 'heartbeat_timeout_s': value},
                                  module='bridge_display')
            assert process.popen.wait(timeout=60) == 2, graph.log(name)
            lines = graph.log(name).strip().splitlines()
            assert len(lines) == 1, lines
            assert 'heartbeat_timeout_s' in lines[0] and 'must be in (1, 2] s' in lines[0], lines[0]


WINDOW_PUBLISHER = '''
import sys, time
import rclpy
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from rescue_craft_sim.ros import qos
rclpy.init()
node = rclpy.create_node('window_stand_in')
pub = node.create_publisher(DiagnosticStatus, 'launch_window', qos.advisory_qos())
print('publishing', flush=True)
while True:
    t = node.get_clock().now().nanoseconds * 1e-9
    values = {'level': 'GO', 'source': 'radar', 'stamp_s': f'{t:.6f}', 'best_start_s': f'{t + 10:.6f}',
              'valid_until_s': f'{t + 15:.6f}'}
    pub.publish(DiagnosticStatus(level=DiagnosticStatus.OK, name='window_stand_in', message='wait 10 s',
                                 values=[KeyValue(key=k, value=v) for k, v in values.items()]))
    rclpy.spin_once(node, timeout_sec=1.0)
'''


def test_a_window_is_shown_only_while_its_publisher_beats_and_the_advisory_is_not_stale(tmp_path):
    with GraphUnderTest(203, log_dir=tmp_path) as graph:
        beats = Beats()
        advisory = graph.node.create_publisher(DiagnosticStatus, 'advisory', CONTRACT_QOS)
        window = graph.node.create_publisher(DiagnosticStatus, 'launch_window', CONTRACT_QOS)
        beats.sources[advisory] = lambda: go_advisory(graph)
        beats.sources[window] = lambda: go_window(graph)
        display = Display(graph)
        wait(graph, lambda: display.window() == ('GO', ''), 60.0, 'the window shown GO', beats)
        assert display.state()['launch_window']['message'] == 'wait 10 s'

        lift = graph.node.create_publisher(DiagnosticStatus, 'lift_window', CONTRACT_QOS)   # the lift window
        beats.sources[lift] = lambda: haul_in_now(graph)
        wait(graph, lambda: display.window('lift_window') == ('GO', ''), 20.0, 'the lift window shown GO', beats)
        assert display.state()['lift_window']['message'] == 'haul in now'
        graph.node.destroy_publisher(lift)                           # its writer goes: the lift window alone STALE
        del beats.sources[lift]
        gone = ('STALE', 'lift window publisher gone (QoS matched count 0)')
        wait(graph, lambda: display.window('lift_window') == gone, 20.0, 'the lift window STALE', beats)
        assert display.window() == ('GO', '')

        del beats.sources[window]                                    # the window node stops beating
        _, why = wait(graph, display.stale_window, 20.0, 'the silent window STALE', beats)
        assert why.startswith('window heartbeat missing'), why
        beats.sources[window] = lambda: go_window(graph)
        wait(graph, lambda: display.window() == ('GO', ''), 20.0, 'the window back', beats)

        del beats.sources[advisory]                                  # the advisory's heartbeat stops
        wait(graph, lambda: display.window() == ('STALE', 'advisory STALE'), 20.0,
             'the window STALE beside a STALE advisory', beats)
        assert display.shown()[0] == 'STALE'
        beats.sources[advisory] = lambda: go_advisory(graph)
        wait(graph, lambda: display.window() == ('GO', ''), 20.0, 'the window back with the advisory', beats)

        graph.node.destroy_publisher(window)                         # the window's writer goes
        del beats.sources[window]
        wait(graph, lambda: display.window() == ('STALE', 'window publisher gone (QoS matched count 0)'), 20.0,
             'the window STALE when its publisher went', beats)

        # a window publisher in a process of its own, SIGKILLed: its last window is not kept
        stand_in = graph.supervisor.start('window_stand_in', [sys.executable, '-c', WINDOW_PUBLISHER],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wait(graph, lambda: display.window() == ('GO', ''), 60.0, 'the stand-in window shown GO', beats)
        os.kill(stand_in.pid, signal.SIGKILL)
        _, why = wait(graph, display.stale_window, 20.0, 'the killed publisher window STALE', beats)
        assert why.startswith(('window heartbeat missing', 'window publisher lost', 'window publisher gone')), why
        samples = []
        for _ in range(8):
            graph.spin_for(0.25)
            beats()
            samples.append(display.window()[0])
        assert samples == ['STALE'] * 8, samples
        assert display.shown()[0] == 'GO'                           # the advisory itself is unaffected
        assert running(graph, 'bridge_display')
