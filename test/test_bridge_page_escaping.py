"""Text from messages is shown as text on the bridge page, in a real browser: headless Chromium
(Debian's chromium + chromium-driver, driven by Selenium; nothing downloaded) on the page's
own server (display/web_server.py on 127.0.0.1, no ROS), fed by a real BridgeView that
received an advisory, a launch window, a lift window, a recovery advisory and a launch phase whose texts hold
``<script>`` and
an ``<img onerror>``. The page must show those texts literally, make no element of them and
run none of them; the inverted check (the same markup put through ``innerHTML`` by the test)
shows that the probe sees the elements such a page would make, and that the page's
Content-Security-Policy still keeps their inline handler from running.
"""
from __future__ import annotations

import time

import pytest

from browser_support import By, chromium, served, wait_for  # noqa: E402 - skips without a browser
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.display.bridge_view import BridgeView  # noqa: E402

REASON = 'CAUTION: <script>window.pwned = "reason"</script><img src=x onerror="window.pwned = \'img\'">'
PHASE = '<b onmouseover=alert(1)>lowering</b>'
WINDOW = 'wait 10 s <script>window.pwned = "window"</script>'
RECOVERY = 'NO-GO: <script>window.pwned = "recovery"</script>'
LIFT = 'haul in in 20 s <img src=x onerror="window.pwned = \'lift\'">'


@pytest.fixture
def browser():
    with chromium('1280,900', page_load_timeout_s=30) as driver:
        yield driver


@pytest.fixture
def page():
    view = BridgeView(load_limit_policy(), heartbeat_timeout_s=2.0, steady=time.monotonic)
    view.on_advisor_matched(1)
    view.on_window_matched(1)
    view.on_window_matched(1, 'lift_window')
    view.on_phase(PHASE)

    def beat() -> None:   # what the advisor's and the window node's 1 Hz heartbeats deliver
        view.on_advisory('CAUTION', REASON, {'level': 'CAUTION', 'stamp_s': '100.000000', 'design': '<i>x</i>',
                                             'sea_state': '<script>window.pwned = "sea"</script>'})
        view.on_launch_window('GO', WINDOW, {'level': 'GO', 'stamp_s': '100.0', 'best_start_s': '110.0',
                                             'valid_until_s': '115.0'})
        view.on_lift_window('GO', LIFT, {'level': 'GO', 'stamp_s': '100.0', 'best_start_s': '120.0',
                                         'valid_until_s': '125.0', 'operation': 'recovery'})
        view.on_recovery_advisory('NO-GO', RECOVERY, {'level': 'NO-GO', 'stamp_s': '100.0',
                                                      'recovery.runs_with_recontact': '<b>3</b>'})

    def snapshot():
        beat()
        state = view.snapshot(101.0)
        state['display'] = {'node': '/bridge_display', 'served_at_s': time.time(), 'update_period_s': 0.25}
        return state
    with served(snapshot) as port:
        yield port


def test_text_from_messages_is_shown_as_text_and_never_run(browser, page):
    browser.get(f'http://127.0.0.1:{page}/')
    wait_for(lambda: browser.find_element(By.ID, 'connection').text == 'live', 'the feed', 30)
    wait_for(lambda: browser.find_element(By.ID, 'reason').text == REASON, 'the reason, literally', 30)
    assert browser.find_element(By.ID, 'phase').text == PHASE
    assert browser.find_element(By.ID, 'sea').text == '<script>window.pwned = "sea"</script>'
    assert browser.find_element(By.ID, 'design').text == '<i>x</i>'
    assert WINDOW in browser.find_element(By.ID, 'window').text
    assert browser.find_element(By.ID, 'lift').text == 'GO: ' + LIFT
    assert browser.find_element(By.ID, 'recovery-reason').text == RECOVERY
    assert 're-contact in <b>3</b>' in browser.find_element(By.ID, 'recovery-detail').text
    for element_id in ('reason', 'phase', 'sea', 'design', 'window', 'lift', 'recovery-reason', 'recovery-detail'):
        children = browser.execute_script(f'return document.getElementById("{element_id}").children.length')
        assert children == 0, f'#{element_id} holds elements made from message text'
    time.sleep(1.0)   # several updates: an injected script would have run by now
    assert browser.execute_script('return window.pwned === undefined')
    assert browser.execute_script('return document.getElementsByTagName("img").length') == 0

    # inverted: what innerHTML would have done is seen by the same probe (elements made from the
    # text), and even then the page's Content-Security-Policy keeps the injected handler from running
    made = browser.execute_script('const box = document.getElementById("reason"); box.innerHTML = arguments[0];'
                                  'return [box.children.length, document.getElementsByTagName("img").length];',
                                  REASON)
    assert made == [2, 1], made   # the next update's textContent removes them again
    time.sleep(1.0)
    assert browser.execute_script('return window.pwned === undefined'), 'the CSP let an inline handler run'
