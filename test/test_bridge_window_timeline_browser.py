"""The bridge page's window timeline in a real browser: headless Chromium (test/browser_support.py)
on the page's own server (display/web_server.py on 127.0.0.1, no ROS), fed by a real
BridgeView that receives the advisory's and the launch window's 1 Hz heartbeats from the test.

The drawn best start must sit where the published ``best_start_s`` lies on the axis from now
over the search horizon, and move when a new window moves it; the window's validity is drawn
as a band up to ``valid_until_s``. A STALE window (the window node says so; or the advisory
goes STALE beside a valid window) greys the timeline and never labels the best start as one
to act on. The waits are generous and nothing is timed.
"""
from __future__ import annotations

import json
import threading
import time
from typing import Optional

import pytest

from browser_support import By, chromium, served, wait_for  # noqa: E402 - skips without a browser
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.display.bridge_view import BridgeView  # noqa: E402

ROS_NOW_S = 1000.0       # the ROS time every snapshot is taken at (the page draws s from now)
HORIZON_S = 90.0


class Feed:
    """The advisor's and the window node's heartbeats, as the node hands them to the view."""

    def __init__(self) -> None:
        self.view = BridgeView(load_limit_policy(), heartbeat_timeout_s=2.0, steady=time.monotonic,
                               window_horizon_s=HORIZON_S)
        self.view.on_advisor_matched(1)
        self.view.on_window_matched(1)
        self.lock = threading.Lock()
        self.advisory_beats = True
        self.window_level = 'GO'
        self.best_in_s = 20.0
        self.valid_in_s = 25.0
        self.lift_level: Optional[str] = None   # the lift window (None: not published)
        self.lift_in_s = 10.0

    def window_values(self) -> dict:
        times = {'stamp_s': f'{ROS_NOW_S - 2.0:.6f}', 'best_start_s': f'{ROS_NOW_S + self.best_in_s:.6f}',
                 'valid_until_s': f'{ROS_NOW_S + self.valid_in_s:.6f}'}
        candidates = [{'start_s': ROS_NOW_S + k * 5.0, 'p_exceed': 0.01, 'level': 'GO' if k % 3 else 'CAUTION'}
                      for k in range(19)]
        if self.window_level == 'STALE':   # what the window node publishes then: no window figures
            return {'level': 'STALE', 'source': 'radar', 'stamp_s': times['stamp_s']}
        return {'level': self.window_level, 'source': 'radar', **times, 'candidates': json.dumps(candidates)}

    def lift_message_and_values(self) -> tuple:
        """The lift window node's status (operation: recovery): a haul-in time, or STALE."""
        stamp = f'{ROS_NOW_S - 1.0:.6f}'
        if self.lift_level == 'STALE':
            return 'STALE: best haul-in 990.0 s has passed', {'level': 'STALE', 'source': 'radar', 'stamp_s': stamp,
                                                               'operation': 'recovery'}
        candidates = [{'start_s': ROS_NOW_S + k * 5.0, 'p_exceed': 0.0, 'level': 'GO'} for k in range(7)]
        return f'haul in in {self.lift_in_s:.0f} s', {
            'level': self.lift_level, 'source': 'radar', 'stamp_s': stamp, 'operation': 'recovery',
            'best_start_s': f'{ROS_NOW_S + self.lift_in_s:.6f}', 'valid_until_s': f'{ROS_NOW_S + 15.0:.6f}',
            'candidates': json.dumps(candidates)}

    def snapshot(self):
        with self.lock:
            if self.advisory_beats:
                self.view.on_advisory('GO', 'GO: stand-in', {'level': 'GO', 'stamp_s': f'{ROS_NOW_S:.6f}'})
            message = 'STALE: not enough radar scans' if self.window_level == 'STALE' \
                else f'wait {self.best_in_s:.0f} s'
            self.view.on_launch_window(self.window_level, message, self.window_values())
            if self.lift_level is not None:
                self.view.on_lift_window(self.lift_level, *self.lift_message_and_values())
            state = self.view.snapshot(ROS_NOW_S)
        state['display'] = {'node': '/bridge_display', 'served_at_s': time.time(), 'update_period_s': 0.25}
        return state


@pytest.fixture
def opened():
    """The feed, and the browser on the page it serves."""
    feed = Feed()
    with served(feed.snapshot) as port, chromium('1400,1000') as browser:
        browser.get(f'http://127.0.0.1:{port}/')
        yield feed, browser


def drawn_best(driver, prefix: str = ''):
    """(s from now the drawn best start says, its x, the x the axis puts that time at, label) or None;
    ``prefix`` 'lift-' for the lift window's timeline."""
    return driver.execute_script(
        'const p = arguments[0];'
        'const b = document.getElementById(p + "timeline-best"); if (!b) { return null; }'
        'const svg = document.getElementById(p + "window-timeline"); const d = svg.dataset;'
        'const s = Number(b.dataset.inS);'
        'const x = Number(d.x0) + (Number(d.x1) - Number(d.x0)) * Math.max(0, s) / Number(d.horizonS);'
        'const label = document.getElementById(p + "timeline-best-label");'
        'return [s, Number(b.getAttribute("x1")), x, label ? label.textContent : null];', prefix)


def timeline_stale(driver, prefix: str = '') -> str:
    return driver.find_element(By.ID, prefix + 'timeline-box').get_attribute('data-stale')


def test_the_timeline_draws_the_published_best_start_and_greys_when_stale(opened):
    feed, browser = opened
    wait_for(lambda: browser.find_element(By.ID, 'window').text == 'GO: wait 20 s', 'the window on the page')
    first = wait_for(lambda: drawn_best(browser), 'the best start drawn')
    assert first[0] == pytest.approx(20.0, abs=1e-3)           # as published: best_start_s - ROS now
    assert first[1] == pytest.approx(first[2], abs=0.05)       # drawn where the axis puts it
    assert first[3] == 'best start in 20.0 s'
    assert timeline_stale(browser) == 'false'
    # valid from its search (2 s ago: from now on the axis) to valid_until_s; read in one go (redrawn each update)
    left, right, x0, x1 = browser.execute_script(
        'const b = document.getElementById("timeline-valid");'
        'const d = document.getElementById("window-timeline").dataset;'
        'const x = Number(b.getAttribute("x"));'
        'return [x, x + Number(b.getAttribute("width")), Number(d.x0), Number(d.x1)];')
    assert left == pytest.approx(x0, abs=0.05)
    assert right == pytest.approx(x0 + (x1 - x0) * 25.0 / HORIZON_S, abs=0.05)
    assert browser.execute_script('return document.querySelectorAll("#timeline-drawing circle").length') == 19

    # a new window moves the best start: the drawing follows
    with feed.lock:
        feed.best_in_s, feed.valid_in_s = 55.0, 60.0
    moved = wait_for(lambda: (lambda b: b if b and abs(b[0] - 55.0) < 1e-3 else None)(drawn_best(browser)),
                     'the drawn best start to move')
    assert moved[1] == pytest.approx(moved[2], abs=0.05) and moved[1] > first[1]
    assert moved[3] == 'best start in 55.0 s'

    # the advisory goes STALE beside the valid window: the window and its timeline are greyed
    with feed.lock:
        feed.advisory_beats = False
    wait_for(lambda: timeline_stale(browser) == 'true', 'the timeline greyed (advisory STALE)')
    assert browser.find_element(By.ID, 'window').text == 'STALE: advisory STALE'
    assert 'advisory STALE' in browser.find_element(By.ID, 'timeline-stale').text
    assert drawn_best(browser)[3] == 'last best start (not valid now)'
    grey = browser.execute_script('return getComputedStyle(document.getElementById("window-timeline")).filter')
    assert 'grayscale' in grey, grey

    # the advisory back, then the window node says STALE: greyed again, no best start to act on
    with feed.lock:
        feed.advisory_beats = True
    wait_for(lambda: timeline_stale(browser) == 'false', 'the timeline live again')
    with feed.lock:
        feed.window_level = 'STALE'
    wait_for(lambda: timeline_stale(browser) == 'true', 'the timeline greyed (window STALE)')
    assert browser.find_element(By.ID, 'window').text == 'STALE: not enough radar scans'
    assert drawn_best(browser) is None          # a STALE window gives no best start to draw
    axis = browser.execute_script('return document.getElementById("timeline-drawing").textContent')
    assert axis.startswith('now') and '+90 s' in axis   # the axis is still drawn


def test_the_lift_window_has_its_own_timeline_of_haul_ins(opened):
    """The lift window (MODEL.md §13.3) on its own axis: its best haul-in where the message puts
    it, worded as a haul-in; greyed with no haul-in to act on when it goes STALE; the launch
    window's timeline is not touched."""
    feed, browser = opened
    assert not browser.find_element(By.ID, 'lift-card').is_displayed()   # none published yet
    with feed.lock:
        feed.lift_level = 'GO'
    wait_for(lambda: browser.find_element(By.ID, 'lift').text == 'GO: haul in in 10 s', 'the lift window')
    lift = wait_for(lambda: drawn_best(browser, 'lift-'), 'the best haul-in drawn')
    assert lift[0] == pytest.approx(10.0, abs=1e-3) and lift[1] == pytest.approx(lift[2], abs=0.05)
    assert lift[3] == 'best haul-in in 10.0 s'
    assert timeline_stale(browser, 'lift-') == 'false'
    assert browser.execute_script('return document.querySelectorAll("#lift-timeline-drawing circle").length') == 7
    launch = drawn_best(browser)
    assert launch[0] == pytest.approx(20.0, abs=1e-3) and launch[3] == 'best start in 20.0 s'
    with feed.lock:
        feed.lift_level = 'STALE'
    wait_for(lambda: timeline_stale(browser, 'lift-') == 'true', 'the lift timeline greyed')
    assert drawn_best(browser, 'lift-') is None
    assert 'has passed' in browser.find_element(By.ID, 'lift-timeline-stale').text
    assert timeline_stale(browser) == 'false' and drawn_best(browser)[3] == 'best start in 20.0 s'
