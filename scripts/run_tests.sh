#!/usr/bin/env bash
# The README's test command: idempotent set-up (scripts/bootstrap.sh), then the whole test
# suite. Extra arguments go to pytest (e.g. `scripts/run_tests.sh -k spectra -x`); test
# files or folders among them replace the whole suite (`scripts/run_tests.sh test/test_waves.py`).
# The 25 slowest tests are listed at the end: the suite should stay well under 10 minutes.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/scripts/environment.sh"
cd "$ROOT"
targets=(test)
for arg in "$@"; do
    case "$arg" in
        -*) ;;
        *) if [ -e "${arg%%::*}" ]; then targets=(); break; fi ;;
    esac
done
exec "$ROOT/.venv/bin/python" -m pytest -q --durations=25 "${targets[@]}" "$@"
