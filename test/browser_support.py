"""Headless Chromium for the bridge page's browser tests, in one place.

Debian's ``chromium`` and ``chromium-driver`` driven by Selenium against the system browser
and driver: nothing is downloaded (``SE_OFFLINE``: Selenium Manager never fetches a driver).
Importing this module skips the importing test module when the browser, its driver or
Selenium is missing (``scripts/install_browser.sh`` installs the browser as root).
"""
from __future__ import annotations

import os
import shutil
import time
from contextlib import contextmanager
from typing import Any, Callable, Iterator, Sequence

import pytest

CHROMIUM = shutil.which('chromium') or '/usr/bin/chromium'
CHROMEDRIVER = shutil.which('chromedriver') or '/usr/bin/chromedriver'
if not (os.access(CHROMIUM, os.X_OK) and os.access(CHROMEDRIVER, os.X_OK)):
    pytest.skip('Chromium and its driver are not installed (Debian packages chromium, chromium-driver; '
                'scripts/install_browser.sh installs them as root)', allow_module_level=True)
webdriver = pytest.importorskip('selenium.webdriver', reason='selenium is not installed (requirements.txt)')

from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402,F401 - re-exported for the tests

WAIT_S = 60.0
"""Generous: the browser shares the machine with other work, and nothing is timed."""
QUIET_ARGS = ('--headless=new', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run',
              '--disable-extensions', '--disable-background-networking', '--disable-component-update',
              '--disable-sync', '--hide-scrollbars')


@contextmanager
def chromium(window_size: str = '1400,1000', extra_args: Sequence[str] = (),
             page_load_timeout_s: float = 60.0) -> Iterator[Any]:
    """A headless Chromium WebDriver (``window_size`` 'W,H' px), quit on leaving."""
    os.environ['SE_OFFLINE'] = 'true'  # never let Selenium Manager fetch a driver
    options = Options()
    options.binary_location = CHROMIUM
    for arg in QUIET_ARGS + (f'--window-size={window_size}',) + tuple(extra_args):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(page_load_timeout_s)
    try:
        yield driver
    finally:
        driver.quit()


@contextmanager
def served(snapshot: Callable[[], Any], update_period_s: float = 0.25) -> Iterator[int]:
    """The page's own server (display/web_server.py) on 127.0.0.1, any free port, fed by
    ``snapshot`` (what the node would send: a BridgeView's): its port, stopped on leaving."""
    from rescue_craft_sim.display.web_server import WebServer
    server = WebServer('127.0.0.1', 0, snapshot, lambda: update_period_s)
    port = server.start()
    try:
        yield port
    finally:
        server.stop()


def wait_for(condition: Callable[[], Any], what: str, timeout_s: float = WAIT_S,
             pump: Callable[[], None] = lambda: None, poll_s: float = 0.1) -> Any:
    """``condition()``'s first truthy value, polled (``pump()`` before each poll: what a test
    must do meanwhile); AssertionError naming ``what`` after ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    while True:
        pump()
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f'timed out after {timeout_s} s waiting for {what}')
        time.sleep(poll_s)
