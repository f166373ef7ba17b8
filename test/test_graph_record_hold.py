"""The recording's start-up hold (ros/recorder_ready.py), ROS_DOMAIN_ID 187 and 188.

``graph --record`` must not start the session before the recorder's subscriptions have
matched their publishers (a fresh-clone CI bag began /fpso/odom 0.94 s and /wire/tension
5.8 s of simulated time after the launch's first sample). Here each end on its own:

- graph_driver (187), with a probe standing in for the recorder: under sim time it publishes
  /clock at its start value, and only that, while the recorder reports unmatched topics;
  a ready report starts the clock and the driver's start line gives the hold; a recorder
  that never gets ready holds it only ``recorder_timeout_s``, then a warning names the
  unmatched topics and the clock starts anyway;
- bag_recorder (188): its report names a listed topic without a publisher as unmatched, and
  says ready once a publisher of it has appeared and matched.
"""
from __future__ import annotations

import re
import time

import pytest

pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import AccelStamped  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from rescue_craft_sim.ros import qos  # noqa: E402
from rescue_craft_sim.ros.recorder_ready import READY_TOPIC, RecorderReadiness, readiness  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DRIVER_DOMAIN, RECORDER_DOMAIN = 187, 188
CLOCK_START_NS = 1_000_000_000   # graph_driver's CLOCK_START_S


def test_readiness_needs_every_topic_matched():
    assert not readiness([], []).ready                        # nothing recorded yet
    assert readiness([('/a', 1), ('/b', 2)], []).ready
    state = readiness([('/a', 1), ('/b', 0)], ['/c'])
    assert not state.ready and state.unmatched == ['/b', '/c'] and state.recording == ['/a', '/b']
    # the message round trip; a malformed report never reads as ready
    assert RecorderReadiness.from_message(state.to_message()) == state
    assert not RecorderReadiness.from_message(String(data='{"ready": 1}')).ready
    assert not RecorderReadiness.from_message(String(data='not json')).ready


def _start_driver(g: GraphUnderTest, timeout_s: float):
    return g.start('graph_driver', {'sim_time': True, 'rate_factor': 10.0, 'duration_s': 3.0,
                                    'trigger_at_s': -1.0, 'expected_clock_subscribers': 0,
                                    'wait_for_recorder': True, 'recorder_timeout_s': timeout_s})


def _clock_ns(messages) -> list:
    return [m.clock.sec * 1_000_000_000 + m.clock.nanosec for m in messages]


def test_the_driver_holds_the_clock_until_the_recorder_is_ready():
    with GraphUnderTest(DRIVER_DOMAIN) as g:
        # the driver waits for an advisor; the probe offers the topic
        g.node.create_publisher(DiagnosticStatus, 'advisory', qos.LATCHED)
        report = g.node.create_publisher(String, READY_TOPIC, qos.LATCHED)
        clock = g.collect(Clock, '/clock', 10)
        driver = _start_driver(g, timeout_s=60.0)
        waiting = RecorderReadiness(False, ['/fpso/odom'], ['/fpso/odom'])
        g.spin_until(lambda: bool(clock), 60.0, 'the held /clock')
        held_from = time.monotonic()
        while time.monotonic() - held_from < 1.5:   # 15 s of sim time at x10, had it run
            report.publish(waiting.to_message())
            g.spin_for(0.05)
        assert set(_clock_ns(clock)) == {CLOCK_START_NS}, _clock_ns(clock)[-5:]
        assert 'graph started' not in g.log('graph_driver')
        ready = RecorderReadiness(True, ['/fpso/odom'], [])
        deadline = time.monotonic() + 60.0
        while driver.popen.poll() is None and time.monotonic() < deadline:   # the recorder reports on
            report.publish(ready.to_message())
            g.spin_for(0.05)
        log = g.log('graph_driver')
        assert driver.popen.returncode == 0, log
        hold = re.search(r'graph started .*; recorder ready after a ([0-9.]+) s hold \(1 topics matched\)', log)
        assert hold and float(hold.group(1)) >= 1.5, log
        g.spin_for(0.5)   # what the driver published before it ended, delivered
        # then it ran (its 3 s: the last ticks before the driver ended may still be in flight, so
        # only most of them are asked for; the held value alone would be 1 s)
        assert max(_clock_ns(clock)) >= CLOCK_START_NS + 2_500_000_000


def test_a_recorder_that_never_gets_ready_holds_the_clock_only_until_the_timeout():
    with GraphUnderTest(DRIVER_DOMAIN) as g:
        g.node.create_publisher(DiagnosticStatus, 'advisory', qos.LATCHED)
        report = g.node.create_publisher(String, READY_TOPIC, qos.LATCHED)
        clock = g.collect(Clock, '/clock', 10)
        waiting = RecorderReadiness(False, ['/fpso/odom', '/wire/tension'], ['/wire/tension'])
        driver = _start_driver(g, timeout_s=1.0)
        deadline = time.monotonic() + 60.0
        while driver.popen.poll() is None and time.monotonic() < deadline:
            report.publish(waiting.to_message())
            g.spin_for(0.05)
        g.spin_for(1.0)   # the last /clock messages, sent just before the driver ended (CI: 3.94 s seen)
        log = g.log('graph_driver')
        assert driver.popen.returncode == 0, log
        assert 'bag_recorder not ready after 1 s (unmatched: /wire/tension): starting the session anyway' in log, log
        hold = re.search(r'graph started .*; recorder NOT ready after a ([0-9.]+) s hold '
                         r'\(unmatched: /wire/tension\)', log)
        assert hold and 1.0 <= float(hold.group(1)) < 5.0, log
        assert max(_clock_ns(clock)) >= CLOCK_START_NS + 3_000_000_000


def test_the_recorder_reports_ready_once_its_topic_has_matched(tmp_path):
    topic = '/holdtest/accel'
    with GraphUnderTest(RECORDER_DOMAIN) as g:
        reports = g.collect(String, READY_TOPIC, qos.LATCHED)
        params = tmp_path / 'recorder.yaml'   # a list parameter goes in a params file
        params.write_text(f'/**:\n  ros__parameters:\n    topics: ["{topic}"]\n')
        recorder = g.start('bag_recorder', {'output': str(tmp_path / 'bag')}, params_file=params)
        latest = lambda: RecorderReadiness.from_message(reports[-1])  # noqa: E731
        g.spin_until(lambda: bool(reports), 60.0, 'a report of the recorder')
        g.spin_for(0.5)   # ten more reports: none ready while the topic has no publisher
        assert all(not RecorderReadiness.from_message(m).ready for m in reports)
        assert latest().unmatched == [topic] and latest().recording == []
        g.node.create_publisher(AccelStamped, topic, qos.SENSOR)
        g.spin_until(lambda: latest().ready, 30.0, 'a ready report')
        assert latest().recording == [topic] and latest().unmatched == []
        assert recorder.running()
    assert 'all 1 recorded topics matched a publisher' in g.log('bag_recorder')
