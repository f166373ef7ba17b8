"""The bridge page's side view and alert in a real browser: headless Chromium (Debian's chromium +
chromium-driver, driven by Selenium; nothing downloaded) on the page's own server
(display/web_server.py on 127.0.0.1, no ROS), fed by a real BridgeView that receives the
scene's poses and the advisory's heartbeat from the test.

The drawn craft must move when the published craft position changes; a worsening level must
raise the visible alert (and ask for a beep); with the sound muted a further worsening is
still shown, level and alert, with no beep; the advisory going silent greys the side view.
The waits are generous and nothing is timed: the machine may be loaded.
"""
from __future__ import annotations

import math
import os
import shutil
import threading
import time
from types import SimpleNamespace

import pytest

from browser_support import By, chromium, served, wait_for  # noqa: E402 - skips without a browser
from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.display.bridge_view import BridgeView  # noqa: E402
from rescue_craft_sim.live.scene import DEFAULT_DECK_HEIGHT_M, scene_geometry  # noqa: E402

def odom(y: float, z: float, roll: float = 0.0):
    """What the builder reads of a nav_msgs/Odometry."""
    return SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=100, nanosec=0)), child_frame_id='c',
                           pose=SimpleNamespace(pose=SimpleNamespace(
                               position=SimpleNamespace(x=0.0, y=y, z=z),
                               orientation=SimpleNamespace(x=math.sin(roll / 2), y=0.0, z=0.0, w=math.cos(roll / 2)))))


class Feed:
    """The advisor's 1 Hz heartbeat and fpso_motion's / launch_dynamics' poses, as the node delivers them."""

    def __init__(self) -> None:
        geometries = {d: scene_geometry(load_launch_config(d), 'port', DEFAULT_DECK_HEIGHT_M)
                      for d in ('conventional', 'concept')}
        self.view = BridgeView(load_limit_policy(), heartbeat_timeout_s=2.0, steady=time.monotonic,
                               scene_geometries=geometries)
        self.view.on_advisor_matched(1)
        self.level = 'GO'
        self.beating = True
        self.craft_yz = (30.45, 15.0)
        self.lock = threading.Lock()
        self.last_beat = 0.0

    def snapshot(self):
        with self.lock:
            now = time.monotonic()
            if self.beating:
                if now - self.last_beat >= 0.5:
                    self.view.on_advisory(self.level, f'{self.level}: stand-in', {'level': self.level,
                                          'stamp_s': '100.000000', 'design': 'conventional'})
                    self.last_beat = now
                self.view.on_fpso_odom(odom(0.0, -5.0, 0.0))
                self.view.on_nock_odom(odom(31.0, 26.0, 0.0))
                self.view.on_craft_odom(odom(*self.craft_yz))
            state = self.view.snapshot(100.5)
        state['display'] = {'node': '/bridge_display', 'served_at_s': time.time(), 'update_period_s': 0.25}
        return state


@pytest.fixture
def browser():
    # the beep without a click on the page
    with chromium('1400,1000', ('--autoplay-policy=no-user-gesture-required',)) as driver:
        yield driver


@pytest.fixture
def page():
    feed = Feed()
    with served(feed.snapshot) as port:
        yield feed, port


def craft_drawn(driver):
    """(u, z) m of the drawn craft's CoG and its polygon's points, or None."""
    return driver.execute_script(
        'const c = document.getElementById("side-craft");'
        'return c ? [Number(c.dataset.u), Number(c.dataset.z), c.getAttribute("points")] : null;')


def level(driver) -> str:
    return driver.find_element(By.ID, 'level').text


def alert(driver):
    box = driver.find_element(By.ID, 'alert')
    return box.get_attribute('data-active'), box.text, int(box.get_attribute('data-beeps'))


def test_side_view_follows_the_craft_and_the_alert_survives_mute(browser, page, tmp_path, repo_root):
    feed, port = page
    browser.get(f'http://127.0.0.1:{port}/')
    wait_for(lambda: browser.find_element(By.ID, 'connection').text == 'live', 'the feed')
    wait_for(lambda: level(browser) == 'GO', 'GO on the page')
    first = wait_for(lambda: craft_drawn(browser), 'the craft drawn')
    assert first[:2] == pytest.approx(feed.craft_yz, abs=1e-3)
    assert browser.find_element(By.ID, 'side-card').get_attribute('data-stale') == 'false'
    assert browser.execute_script('return document.getElementById("side-wire") !== null')

    # the craft is lowered and swings out: the drawing follows the published position
    with feed.lock:
        feed.craft_yz = (31.2, 6.0)
    moved = wait_for(lambda: (lambda c: c if c and abs(c[1] - 6.0) < 1e-3 else None)(craft_drawn(browser)),
                     'the drawn craft to move')
    assert moved[0] == pytest.approx(31.2, abs=1e-3) and moved[2] != first[2]
    assert alert(browser)[0] == 'false'

    # GO -> CAUTION: the visible alert, and a beep asked for
    with feed.lock:
        feed.level = 'CAUTION'
    wait_for(lambda: level(browser) == 'CAUTION', 'CAUTION on the page')
    active, text, beeps = wait_for(lambda: (lambda a: a if a[0] == 'true' else None)(alert(browser)), 'the alert')
    assert 'GO \u2192 CAUTION' in text and beeps >= 1
    keep = os.environ.get('RESCUE_CRAFT_SIM_SIDE_VIEW_SCREENSHOT')
    if keep:
        browser.save_screenshot(str(tmp_path / 'side.png'))
        shutil.copy(tmp_path / 'side.png', repo_root / keep)

    # muted: CAUTION -> NO-GO is still shown, level and alert, with no beep
    browser.find_element(By.ID, 'mute').click()
    assert browser.find_element(By.ID, 'mute').get_attribute('data-muted') == 'true'
    beeps_before = alert(browser)[2]
    with feed.lock:
        feed.level = 'NO-GO'
    wait_for(lambda: level(browser) == 'NO-GO', 'NO-GO on the page while muted')
    wait_for(lambda: 'CAUTION \u2192 NO-GO' in alert(browser)[1], 'the alert for NO-GO while muted')
    assert alert(browser)[0] == 'true' and alert(browser)[2] == beeps_before
    assert browser.find_element(By.ID, 'level').is_displayed()
    assert browser.find_element(By.ID, 'advisory').get_attribute('class') == 'level-NO-GO'

    # the advisor goes silent: STALE, the side view greyed and saying why
    with feed.lock:
        feed.beating = False
    wait_for(lambda: level(browser) == 'STALE', 'STALE after the heartbeat stopped')
    wait_for(lambda: browser.find_element(By.ID, 'side-card').get_attribute('data-stale') == 'true',
             'the side view greyed')
    assert 'advisory STALE' in browser.find_element(By.ID, 'side-stale').text
    grey = browser.execute_script('return getComputedStyle(document.getElementById("side-view")).filter')
    assert 'grayscale' in grey, grey
    assert 'NO-GO \u2192 STALE' in alert(browser)[1]
