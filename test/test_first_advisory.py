"""The session waits for the advisor's first prediction (ROS_DOMAIN_ID 160, 161 and 162).

- graph_driver (160, 161), with a probe standing in for the advisor and the launch service:
  under sim time the clock crawls (``first_advisory_rate_factor``, x0.25) while the advisory
  is STALE, and the launch due meanwhile waits; the first NO-GO releases both: the clock
  runs at its rate and the launch is triggered after that advisory. An advisory that stays
  STALE holds neither for longer than ``advisory_timeout_s``: each goes on with a plain
  warning ("launching while the advisory is STALE: ..."), on wall time too;
- launch_advisor (162), on wall time beside fpso_motion: while its first prediction runs,
  the STALE advisory says how far it has got in tenths of the ensemble ("prediction running:
  N/400 launches"), the count never falling, then the prediction's advisory comes;
- ``graph --advisory-timeout`` out of [0, 86400] s is a one-line error, status 2.
"""
from __future__ import annotations

import re
import subprocess
import sys
import time

import pytest

pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from rescue_craft_sim.decision.advisory import Advisory  # noqa: E402
from rescue_craft_sim.supervisor.graph import graph_environment  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402
from rescue_craft_sim.live.stages import FRESH_REASON  # noqa: E402

SIM_DOMAIN, WALL_DOMAIN, ADVISOR_DOMAIN = 160, 161, 162
CLOCK_START_S = 1.0   # graph_driver's CLOCK_START_S
CRAWL = 0.25          # graph_driver's default first_advisory_rate_factor


def _status(level: str, reason: str) -> DiagnosticStatus:
    return conversions.advisory_to_status(Advisory(level, reason, {'level': level}, 0.0), 'probe', 'conventional')


class Probe:
    """The advisor's topic and the launch service, as the driver sees them."""

    def __init__(self, g: GraphUnderTest) -> None:
        self.g = g
        self.advisory = g.node.create_publisher(DiagnosticStatus, 'advisory', qos.LATCHED)
        self.calls: list = []   # (wall time, newest /clock s) of each launch/start call
        self.clock_s = 0.0
        g.node.create_subscription(Clock, '/clock', self._on_clock, 10)
        g.node.create_service(Trigger, 'launch/start', self._on_start)

    def _on_clock(self, msg: Clock) -> None:
        self.clock_s = conversions.stamp_to_s(msg.clock)

    def _on_start(self, _request, response):
        self.calls.append((time.monotonic(), self.clock_s))
        response.success, response.message = True, 'launch 1 started (probe)'
        return response

    def publish(self, level: str, reason: str) -> None:
        self.advisory.publish(_status(level, reason))


def _driver(g: GraphUnderTest, **params):
    base = {'rate_factor': 10.0, 'expected_clock_subscribers': 0, 'wait_for_advisory': True}
    return g.start('graph_driver', {**base, **params})


def _wait_for_exit(g: GraphUnderTest, process, timeout_s: float = 60.0) -> str:
    g.spin_until(lambda: process.popen.poll() is not None, timeout_s, 'graph_driver to finish')
    log = g.log('graph_driver')
    assert process.popen.returncode == 0, log
    return log


def test_sim_time_crawls_until_the_first_advisory_and_the_launch_follows_it():
    with GraphUnderTest(SIM_DOMAIN) as g:
        probe = Probe(g)
        probe.publish('STALE', FRESH_REASON)
        driver = _driver(g, sim_time=True, duration_s=4.0, trigger_at_s=0.2, advisory_timeout_s=120.0)
        g.spin_until(lambda: 'graph started' in g.log('graph_driver'), 60.0, 'the session start')
        started = time.monotonic()
        g.spin_until(lambda: 'launch due: waiting for a non-STALE advisory' in g.log('graph_driver'), 30.0,
                     'the launch to wait')
        g.spin_for(max(0.0, 3.0 - (time.monotonic() - started)))
        crawled_s, waited_s = probe.clock_s - CLOCK_START_S, time.monotonic() - started
        # x10 would have run the whole 4 s session by now; the crawl is at most x0.25
        assert 0.0 < crawled_s <= CRAWL * waited_s + 0.2, (crawled_s, waited_s)
        assert not probe.calls and 'launch triggered' not in g.log('graph_driver')
        released_at = time.monotonic()
        probe.publish('NO-GO', 'NO-GO: accel_y_launch too high')
        log = _wait_for_exit(g, driver)
    assert len(probe.calls) == 1 and probe.calls[0][0] > released_at, (probe.calls, log)
    lines = log.splitlines()
    first = next(i for i, line in enumerate(lines) if 'ADVISORY NO-GO' in line)
    triggered = next(i for i, line in enumerate(lines) if 'launch triggered' in line)
    assert first < triggered, log
    assert re.search(r'first advisory after [0-9.]+ s of wall time: the clock runs at x10 from now', log), log
    assert 'launching while the advisory is STALE' not in log
    assert 'duration reached' in log and re.search(r'x0\.25 until the first advisory \([0-9.]+ s of wall time\)',
                                                   log), log


def test_an_advisory_that_stays_stale_holds_clock_and_launch_only_until_the_timeout():
    with GraphUnderTest(SIM_DOMAIN) as g:
        probe = Probe(g)
        probe.publish('STALE', FRESH_REASON)
        driver = _driver(g, sim_time=True, duration_s=20.0, trigger_at_s=0.1, advisory_timeout_s=1.0)
        log = _wait_for_exit(g, driver)
    assert re.search(r'no GO, CAUTION or NO-GO advisory after 1 s of wall time: the clock runs at x10 from now',
                     log), log
    assert re.search(r'launching while the advisory is STALE: no GO, CAUTION or NO-GO advisory within 1 s of '
                     r'wall time \(' + re.escape(FRESH_REASON) + r'\)', log), log
    assert len(probe.calls) == 1 and 'duration reached' in log


def test_on_wall_time_the_launch_waits_for_a_non_stale_advisory():
    with GraphUnderTest(WALL_DOMAIN) as g:
        probe = Probe(g)
        probe.publish('STALE', FRESH_REASON)
        driver = _driver(g, sim_time=False, duration_s=6.0, trigger_at_s=0.5, advisory_timeout_s=60.0)
        g.spin_until(lambda: 'launch due: waiting for a non-STALE advisory' in g.log('graph_driver'), 60.0,
                     'the launch to wait')
        g.spin_for(1.0)
        assert not probe.calls
        released_at = time.monotonic()
        probe.publish('CAUTION', 'CAUTION: accel_z_up_launch near its level')
        log = _wait_for_exit(g, driver)
    assert len(probe.calls) == 1 and probe.calls[0][0] > released_at, (probe.calls, log)
    assert log.index('ADVISORY CAUTION') < log.index('launch triggered'), log
    assert 'launching while the advisory is STALE' not in log


def test_a_stale_advisory_says_how_far_the_first_prediction_has_got():
    progress = re.compile(re.escape(FRESH_REASON) + r': (\d+)/400 launches$')
    with GraphUnderTest(ADVISOR_DOMAIN) as g:
        advisories = g.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
        g.start('fpso_motion', {'sea_state': '3', 'seed': 2})
        g.start('launch_advisor', {'n_runs': 400, 'period_s': 600.0, 'sea_state': '3',
                                   'sea_state_input': 'parameters'})

        def fields():
            return [conversions.status_to_advisory_fields(a) for a in advisories]
        g.spin_until(lambda: any(level != 'STALE' for level, _r, _v in fields()), 300.0,
                     'the first prediction')
    seen = fields()
    first = next(i for i, (level, _r, _v) in enumerate(seen) if level != 'STALE')
    running = [(int(progress.match(reason).group(1)), values) for level, reason, values in seen[:first]
               if level == 'STALE' and progress.match(reason)]
    assert running, [reason for _l, reason, _v in seen[:first]]
    counts = [count for count, _values in running]
    # never falling; how many reports a prediction gets depends on how fast this machine runs it
    # (one progress report a republish period: an idle machine finishes 400 runs within one or
    # two); the count rising report by report is test_prediction_progress.py's, on its clock
    assert counts == sorted(counts) and counts[-1] <= 400, counts
    assert all(count > 0 and count % 40 == 0 for count in counts), counts   # in tenths of the ensemble
    assert all(values['prediction_runs'] == '400' and values['prediction_runs_done'] == str(count)
               for count, values in running)
    assert seen[first][2]['n_runs'] == '400'


@pytest.mark.parametrize('value', ['-1', 'nan', 'inf'])
def test_a_bad_advisory_timeout_is_one_line_and_status_2(value):
    result = subprocess.run([sys.executable, '-m', 'rescue_craft_sim.cli', 'graph', '--advisory-timeout', value],
                            env=graph_environment(WALL_DOMAIN), text=True, capture_output=True, timeout=120)
    assert result.returncode == 2, result.stdout + result.stderr
    # the schema's check of graph_driver's parameter, before any process starts
    assert result.stderr.startswith('rescue-craft-sim graph: error: --advisory-timeout: ') and \
        'advisory_timeout_s' in result.stderr and ('[0.0, 86400.0]' in result.stderr or 'finite' in result.stderr)
    assert 'Traceback' not in result.stderr and len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert 'started' not in result.stdout   # refused before any node
