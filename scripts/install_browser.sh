#!/usr/bin/env bash
# Headless Chromium and its WebDriver from Debian's packages, for the bridge display's browser
# test (test/test_bridge_display_browser.py). Idempotent: does nothing when both are there.
# Needs root and apt-get; otherwise it says why and leaves it to the test to skip.
# RESCUE_CRAFT_SIM_NO_BROWSER=1 skips it (the browser test then skips too).
set -euo pipefail
if [ "${RESCUE_CRAFT_SIM_NO_BROWSER:-0}" = "1" ]; then
    exit 0
fi
if command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1; then
    exit 0
fi
if [ "$(id -u)" != "0" ] || ! command -v apt-get >/dev/null 2>&1; then
    echo "install_browser: chromium/chromium-driver missing and not root with apt-get: the browser test will skip" >&2
    exit 0
fi
echo "install_browser: installing chromium and chromium-driver (Debian packages, ~1 min)" >&2
export DEBIAN_FRONTEND=noninteractive
apt_get() { apt-get -q -y -o DPkg::Lock::Timeout=600 "$@"; }
if ! apt_get install --no-install-recommends chromium chromium-driver >/tmp/rescue_craft_sim_browser_install.log 2>&1; then
    # a fresh machine may have no package lists yet
    apt_get update >>/tmp/rescue_craft_sim_browser_install.log 2>&1 || true
    if ! apt_get install --no-install-recommends chromium chromium-driver >>/tmp/rescue_craft_sim_browser_install.log 2>&1; then
        echo "install_browser: apt-get could not install chromium (see /tmp/rescue_craft_sim_browser_install.log):" \
             "the browser test will skip" >&2
        exit 0
    fi
fi
