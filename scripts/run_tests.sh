#!/usr/bin/env bash
# The README's test command: idempotent set-up (scripts/bootstrap.sh), then the whole test
# suite. Extra arguments go to pytest (e.g. `scripts/run_tests.sh -k spectra -x`); test
# files or folders among them replace the whole suite (`scripts/run_tests.sh test/test_waves.py`).
# The 25 slowest tests are listed at the end: the suite should stay well under 10 minutes.
# The whole suite runs on RESCUE_CRAFT_SIM_TEST_WORKERS pytest-xdist workers (default 2, one per
# core; 0 runs it in this process), the DDS tests in two groups that share no ROS_DOMAIN_ID, one
# per worker (test/domain_ids.py; RESCUE_CRAFT_SIM_TEST_DDS_GROUPS=1 runs them all on one worker);
# a chosen file or folder runs in this process unless that variable is set.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/scripts/environment.sh"
cd "$ROOT"
targets=(test)
workers="${RESCUE_CRAFT_SIM_TEST_WORKERS:-2}"
for arg in "$@"; do
    case "$arg" in
        -*) ;;
        *) if [ -e "${arg%%::*}" ]; then targets=(); workers="${RESCUE_CRAFT_SIM_TEST_WORKERS:-0}"; break; fi ;;
    esac
done
parallel=()
if [ "$workers" != 0 ]; then parallel=(-n "$workers" --dist loadgroup); fi
exec "$ROOT/.venv/bin/python" -m pytest -q --durations=25 "${parallel[@]}" "${targets[@]}" "$@"
