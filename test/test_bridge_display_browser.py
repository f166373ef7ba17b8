"""The bridge display in a real browser: headless Chromium (Debian's package, driven by
Selenium against the system browser and driver, nothing downloaded) on the page served by
the ``bridge_display`` node over real DDS (ROS_DOMAIN_ID 110).

A stand-in advisor in the test process publishes ``advisory`` with the QoS the advisor is
moving to (reliable, transient-local, depth 1, deadline 2 s, liveliness AUTOMATIC lease 2 s:
this also proves the display's reader matches it) at 1 Hz, plus ``launch/phase`` and
``craft/accel``, and a 1 Hz ``launch_window``. The page must show STALE before any
advisory, the advisory's level once it comes, STALE again when the heartbeat stops (the
publisher still there) with the window STALE beside it ("advisory STALE"), the level again
when it resumes, and STALE when the advisor's writer goes (QoS matched / liveliness). The
heartbeat timeout cannot be changed at run time. The node must end with status 0 on
SIGINT, and the page then shows advisory and window STALE by itself.

Run it as ``flock /tmp/rcs_dds.lock scripts/run_tests.sh test/test_bridge_display_browser.py``.
``RESCUE_CRAFT_SIM_BRIDGE_SCREENSHOT=docs/bridge_display.png`` keeps the CAUTION screenshot.
"""
from __future__ import annotations

import math
import os
import shutil
import time

import pytest

import browser_support  # noqa: E402 - skips without a browser
from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import AccelStamped  # noqa: E402
from rclpy.duration import Duration  # noqa: E402
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from browser_support import By, chromium  # noqa: E402

from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest, free_port, http_json  # noqa: E402

DOMAIN_ID = 110
HEARTBEAT_TIMEOUT_S = 2.0
# What ros/qos.advisory_qos() will offer (fail-safe helper); the display must match it.
ADVISOR_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL, deadline=Duration(seconds=2),
                         liveliness=LivelinessPolicy.AUTOMATIC, liveliness_lease_duration=Duration(seconds=2))


CRITERION = load_limit_policy().criterion('accel_z_up_splash')
CAUTION_LEVEL_G = CRITERION.levels[CRITERION.caution_above_level - 1]
NOGO_LEVEL_G = CRITERION.levels[CRITERION.nogo_above_level - 1]


def caution_values(stamp_s: float) -> dict:
    """What the advisor's values look like for a CAUTION on the upward splash acceleration."""
    name = CRITERION.name
    return {'level': 'CAUTION', 'stamp_s': f'{stamp_s:.6f}', 'design': 'conventional', 'source': 'sea_state',
            'sea_state': 'sea state 5', 'n_runs': '200', 'n_valid': '200', 'limiting_criterion': name,
            'confidence': '0.95', 'caution_probability': '0.1', 'nogo_probability': '0.1',
            f'{name}.p_exceed': '0.0100', f'{name}.p_upper': '0.0308', f'{name}.threshold': f'{NOGO_LEVEL_G:g}',
            f'{name}.caution_p_exceed': '0.0800', f'{name}.caution_p_upper': '0.1184',
            f'{name}.caution_threshold': f'{CAUTION_LEVEL_G:g}', f'{name}.unit': 'g', f'{name}.outcome': 'CAUTION'}


CAUTION_REASON = (f'CAUTION: accel_z_up_splash (upward vertical acceleration, splash zone) reaching '
                  f'{CAUTION_LEVEL_G:g} g in 16 of 200 runs: P = 8.0 %, upper bound 11.8 % at 95 % confidence '
                  '>= 10.0 % trigger')


class StandInAdvisor:
    """Publishes the advisory heartbeat (1 Hz), the launch phase and 20 Hz craft accelerations."""

    def __init__(self, graph: GraphUnderTest) -> None:
        self.graph = graph
        node = graph.node
        self.advisory = node.create_publisher(DiagnosticStatus, 'advisory', ADVISOR_QOS)
        self.phase = node.create_publisher(String, 'launch/phase', qos.EVENTS)
        self.accel = node.create_publisher(AccelStamped, 'craft/accel', qos.SENSOR)
        self.window = node.create_publisher(DiagnosticStatus, 'launch_window', ADVISOR_QOS)
        self.window_on = False
        self.last_window = 0.0
        self.level = None
        self.heartbeat = True
        self.last_beat = 0.0
        self._t0 = time.monotonic()
        self._next_accel = 0.0

    def now_s(self) -> float:
        return self.graph.node.get_clock().now().nanoseconds * 1e-9

    def pump(self) -> None:
        """Publish what is due now (called from every wait loop)."""
        now = time.monotonic()
        if self.level is not None and self.heartbeat and self.advisory is not None \
                and now - self.last_beat >= 1.0:
            stamp = self.now_s()
            reason = CAUTION_REASON if self.level == 'CAUTION' else f'{self.level}: stand-in advisor'
            values = caution_values(stamp)
            values['level'] = self.level
            self.advisory.publish(conversions.diagnostic_status('launch_advisor', self.level, reason, values))
            self.last_beat = now
        if self.window_on and now - self.last_window >= 1.0:
            t = self.now_s()
            times = {'stamp_s': f'{t:.6f}', 'best_start_s': f'{t + 10.0:.6f}', 'valid_until_s': f'{t + 15.0:.6f}'}
            self.window.publish(conversions.diagnostic_status('launch_window', 'GO', 'wait 10 s',
                                                              {'level': 'GO', 'source': 'radar', **times}))
            self.last_window = now
        while self._next_accel <= now - self._t0:
            t = self._next_accel
            msg = AccelStamped()
            msg.header.stamp = conversions.s_to_stamp(self.now_s())
            msg.header.frame_id = 'world'
            msg.accel.linear.y = 9.81 * 0.12 * math.sin(2 * math.pi * t / 8.0)
            msg.accel.linear.z = 9.81 * (0.18 * math.sin(2 * math.pi * t / 6.0) + 0.05 * math.sin(2 * math.pi * t))
            self.accel.publish(msg)
            self._next_accel += 0.05

    def set_level(self, level: str) -> None:
        self.level = level
        self.last_beat = 0.0
        self.pump()


def wait_for(condition, timeout_s: float, what: str, advisor: StandInAdvisor = None, graph=None):
    def pump() -> None:
        if advisor is not None:
            advisor.pump()
        if graph is not None:
            graph.executor.spin_once(timeout_sec=0.02)
            if graph.supervisor.exited():
                raise AssertionError(f'bridge_display exited while waiting for {what}: {graph.log("bridge_display")}')
    return browser_support.wait_for(condition, what, timeout_s, pump, poll_s=0.05)


def http_state(port: int):
    return http_json(f'http://127.0.0.1:{port}/api/state')


@pytest.fixture
def browser():
    with chromium('1280,1100', page_load_timeout_s=30) as driver:
        yield driver


def shown(driver) -> tuple:
    return (driver.find_element(By.ID, 'level').text, driver.find_element(By.ID, 'stale-reason').text)


def window_text(driver) -> str:
    return driver.find_element(By.ID, 'window').text


def window_beside_stale_advisory(driver) -> str:
    """The window's text while the advisory is STALE: never a GO, whatever its reason."""
    text = window_text(driver)
    assert not text.startswith(('GO', 'CAUTION')), f'window {text!r} beside a STALE advisory'
    return text


def test_page_follows_the_advisory_and_turns_stale_without_it(browser, tmp_path, repo_root):
    port = free_port()
    with GraphUnderTest(DOMAIN_ID, log_dir=tmp_path) as graph:
        display = graph.start('bridge_display', {'port': port, 'heartbeat_timeout_s': HEARTBEAT_TIMEOUT_S})
        advisor = StandInAdvisor(graph)
        wait_for(lambda: advisor.advisory.get_subscription_count() >= 1
                 and advisor.accel.get_subscription_count() >= 1
                 and advisor.phase.get_subscription_count() >= 1, 30, 'the display to subscribe', graph=graph)
        wait_for(lambda: http_state(port), 30, 'the page to be served', graph=graph)
        advisor.phase.publish(String(data='lowering'))

        browser.get(f'http://127.0.0.1:{port}/')
        wait_for(lambda: browser.find_element(By.ID, 'connection').text == 'live', 20, 'the feed', advisor, graph)
        level, why = shown(browser)
        assert level == 'STALE' and 'no advisory' in why

        advisor.set_level('CAUTION')
        wait_for(lambda: shown(browser)[0] == 'CAUTION', 20, 'CAUTION on the page', advisor, graph)
        advisor.window_on = True
        wait_for(lambda: window_text(browser) == 'GO: wait 10 s', 20, 'the window on the page', advisor, graph)
        assert 'accel_z_up_splash' in browser.find_element(By.ID, 'reason').text
        assert browser.find_element(By.ID, 'advisory').get_attribute('class') == 'level-CAUTION'
        limiting = browser.find_element(By.ID, 'limiting-text').text
        assert 'upper bound 11.8 %' in limiting and '10.0 % CAUTION trigger' in limiting, limiting
        wait_for(lambda: browser.find_element(By.ID, 'phase').text == 'lowering', 10, 'the phase', advisor, graph)
        wait_for(lambda: browser.find_element(By.ID, 'accel-latest').text.startswith('latest:'), 10,
                 'accelerations on the plot', advisor, graph)
        wait_for(lambda: (http_state(port) or {}).get('accel', {}).get('t_s', []).__len__() >= 40, 20,
                 'a few seconds of acceleration history', advisor, graph)
        keep = os.environ.get('RESCUE_CRAFT_SIM_BRIDGE_SCREENSHOT')
        if keep:  # a fuller plot for the docs
            wait_for(lambda: len((http_state(port) or {}).get('accel', {}).get('t_s', [])) >= 300, 60,
                     '30 s of acceleration history', advisor, graph)
        browser.save_screenshot(str(tmp_path / 'bridge_display.png'))
        if keep:
            shutil.copy(tmp_path / 'bridge_display.png', repo_root / keep)

        # the heartbeat stops, the advisor's writer is still there: STALE within the timeout
        advisor.heartbeat = False
        last_beat = advisor.last_beat
        wait_for(lambda: shown(browser)[0] == 'STALE', 20, 'STALE after the heartbeat stopped', advisor, graph)
        took = time.monotonic() - last_beat  # from the last advisory sent
        assert 'heartbeat missing' in shown(browser)[1]
        assert HEARTBEAT_TIMEOUT_S - 0.1 < took < HEARTBEAT_TIMEOUT_S + 6.0, took
        # the window node still beats: its window is not shown GO beside the STALE advisory
        wait_for(lambda: window_beside_stale_advisory(browser) == 'STALE: advisory STALE', 10, 'the window STALE',
                 advisor, graph)
        assert 'last window said GO (not valid now)' in browser.find_element(By.ID, 'window-detail').text

        # it resumes: the level comes back
        advisor.heartbeat = True
        advisor.set_level('GO')
        wait_for(lambda: shown(browser)[0] == 'GO', 20, 'GO after the heartbeat resumed', advisor, graph)

        wait_for(lambda: window_text(browser) == 'GO: wait 10 s', 20, 'the window back', advisor, graph)

        # the heartbeat rule is a safety setting: it cannot be turned off at run time
        results = graph.set_parameters('bridge_display', {'heartbeat_timeout_s': 0.0})
        assert not results[0].successful, results[0].reason
        assert results[0].reason == 'heartbeat_timeout_s is a safety setting: read-only at run time'

        # the advisor's writer goes: QoS tells (matched count 0, before the heartbeat rule would)
        graph.node.destroy_publisher(advisor.advisory)
        advisor.advisory = None
        wait_for(lambda: 'advisor gone' in shown(browser)[1] or 'liveliness' in shown(browser)[1], 20,
                 'STALE naming the advisor gone', advisor, graph)
        assert shown(browser)[0] == 'STALE'
        # (a wait: the stand-in's window beats only between the test's steps, and the blocking
        # set_parameters above may have kept it silent past the timeout: "window heartbeat missing")
        wait_for(lambda: window_beside_stale_advisory(browser) == 'STALE: advisory STALE', 10,
                 'the window STALE beside the advisor gone', advisor, graph)

        # the node goes: the page says so by itself, and the node exits cleanly
        status = graph.supervisor.stop(display)
        assert status == 0, graph.log('bridge_display')
        wait_for(lambda: 'display feed lost' in shown(browser)[1], 15, 'the page to notice the node is gone')
        assert shown(browser)[0] == 'STALE'
        assert window_text(browser).startswith('STALE: display feed lost'), window_text(browser)

