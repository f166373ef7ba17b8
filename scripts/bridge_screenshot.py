#!/usr/bin/env python3
"""The bridge page's screenshot for docs/bridge_display.md, from a recorded launch.

Replays a scenario bag into a :class:`rescue_craft_sim.display.bridge_view.BridgeView` (its
steady clock is the bag's clock, so nothing in it turns STALE) up to ``--after-s`` seconds
into the launch phase ``--phase``, serves the page with the display's own web server on
127.0.0.1 and saves what headless Chromium (Debian's chromium + chromium-driver, as the
browser tests use) shows:

    .venv/bin/python scripts/bridge_screenshot.py --bag bags/ss5_conventional --phase lowering \\
        --after-s 12 --out docs/bridge_display.png

It prints the level, the side view's detail line and the advisory's limiting text shown.
"""
from __future__ import annotations

import argparse
import os
import shutil
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402

from rescue_craft_sim.bags.reader import open_bag  # noqa: E402
from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.display.bridge_view import BridgeView  # noqa: E402
from rescue_craft_sim.display.web_server import WebServer  # noqa: E402
from rescue_craft_sim.live.message_fields import read_status  # noqa: E402
from rescue_craft_sim.live.scene import DEFAULT_DECK_HEIGHT_M, scene_geometry  # noqa: E402
from rescue_craft_sim.ros import conversions  # noqa: E402

FEED = {'/fpso/odom': 'on_fpso_odom', '/nock/odom': 'on_nock_odom', '/craft/odom': 'on_craft_odom',
        '/wire/tension': 'on_wire_tension', '/sea_state': 'on_sea_state'}


def replayed_view(bag: Path, phase: str, after_s: float) -> tuple:
    """(view, bag time s) once ``after_s`` of ``phase`` have been replayed."""
    clock = [0.0]
    view = BridgeView(load_limit_policy(), heartbeat_timeout_s=2.0, steady=lambda: clock[0],
                      scene_geometries={d: scene_geometry(load_launch_config(d), 'port', DEFAULT_DECK_HEIGHT_M)
                                        for d in ('conventional', 'concept')})
    view.on_advisor_matched(1)
    view.on_advisor_liveliness(True)
    phase_at = None
    with open_bag(bag) as reader:
        for m in reader.messages():
            clock[0] = m.timestamp_ns * 1e-9
            if phase_at is not None and clock[0] > phase_at + after_s:
                break
            if m.topic == '/launch/phase':
                view.on_phase(m.message.data)
                if m.message.data == phase:
                    phase_at = clock[0]
            elif m.topic == '/advisory':
                level, reason, values, problem = read_status(m.message)
                view.on_advisory(level, reason, values, malformed=bool(problem))
            elif m.topic == '/craft/accel':
                view.on_craft_accel(*conversions.accel_to_yz(m.message))
            elif m.topic in FEED:
                getattr(view, FEED[m.topic])(m.message)
    if phase_at is None:
        raise SystemExit(f'{bag}: no launch phase {phase!r}')
    return view, clock[0]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--bag', type=Path, default=Path('bags/ss5_conventional'))
    parser.add_argument('--phase', default='lowering')
    parser.add_argument('--after-s', type=float, default=12.0)
    parser.add_argument('--out', type=Path, default=Path('docs/bridge_display.png'))
    args = parser.parse_args()
    view, now_s = replayed_view(args.bag, args.phase, args.after_s)

    def snapshot():
        state = view.snapshot(now_s)
        state['display'] = {'node': '/bridge_display', 'served_at_s': time.time(), 'update_period_s': 0.25}
        return state
    server = WebServer('127.0.0.1', 0, snapshot, lambda: 0.25)
    port = server.start()
    os.environ['SE_OFFLINE'] = 'true'   # never let Selenium Manager fetch a driver
    options = Options()
    options.binary_location = shutil.which('chromium') or '/usr/bin/chromium'
    for arg in ('--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run',
                '--window-size=1400,1420', '--hide-scrollbars'):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(executable_path=shutil.which('chromedriver') or '/usr/bin/chromedriver'),
                              options=options)
    try:
        driver.get(f'http://127.0.0.1:{port}/')
        deadline = time.monotonic() + 60.0
        while not driver.execute_script('return document.getElementById("side-craft") !== null'):
            if time.monotonic() > deadline:
                raise SystemExit('the page drew no craft within 60 s')
            time.sleep(0.2)
        time.sleep(1.0)   # a few updates: the plot filled
        driver.save_screenshot(str(args.out))
        print(f'{args.bag} at {now_s:.2f} s ({args.after_s:g} s into {args.phase}): '
              f'{driver.find_element(By.ID, "level").text}; {driver.find_element(By.ID, "side-detail").text}; '
              f'{driver.find_element(By.ID, "limiting-text").text} -> {args.out}')
    finally:
        server.stop()   # first: the page's feed closes before the browser goes
        driver.quit()
    return 0


if __name__ == '__main__':
    sys.exit(main())
