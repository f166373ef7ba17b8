#!/usr/bin/env bash
# The README's main-job command: idempotent set-up (scripts/bootstrap.sh), then the default
# scenario: sea state 5 for 120 s of simulated time through the ROS 2 node set, printing the
# launch phases and every change of the advisory. Extra arguments go to `rescue-craft-sim graph`.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/scripts/environment.sh"
# 200 launches per prediction (the 95 % Wilson bound of 0/200 is 1.3 %) at 4x real time: a
# 200-run prediction takes ~7 s of CPU since the kernel's wave gate (README, benchmarks), so
# it fits the advisor's 30 s period (7.5 s of wall time at x4) on the cores the graph leaves free
exec "$ROOT/.venv/bin/rescue-craft-sim" graph --sea-state 5 --duration 120 --sim-time \
    --rate-factor 4 --runs 200 "$@"
