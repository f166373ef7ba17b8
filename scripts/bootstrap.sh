#!/usr/bin/env bash
# Idempotent set-up: a virtual environment in the checkout (.venv) with the pinned
# dependencies from PyPI and this package installed editable. Re-running it is cheap:
# it reinstalls only when requirements.txt, constraints.txt or setup.py changed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
PY="${PYTHON:-python3}"
STAMP="$VENV/.rescue_craft_sim_stamp"
WANT="$(cat "$ROOT/requirements.txt" "$ROOT/constraints.txt" "$ROOT/setup.py" | sha256sum | cut -d' ' -f1)"
if [ ! -x "$VENV/bin/python" ]; then
    echo "bootstrap: creating $VENV" >&2
    "$PY" -m venv "$VENV"
fi
if [ ! -f "$STAMP" ] || [ "$(cat "$STAMP")" != "$WANT" ]; then
    echo "bootstrap: installing pinned dependencies (about a minute on a fresh machine)" >&2
    "$VENV/bin/python" -m pip install -q -r "$ROOT/requirements.txt" -c "$ROOT/constraints.txt" >&2
    "$VENV/bin/python" -m pip install -q --no-deps -e "$ROOT" >&2
    echo "$WANT" > "$STAMP"
fi
# The bridge display's browser test needs Debian's chromium + chromium-driver (a no-op when present).
"$ROOT/scripts/install_browser.sh"
