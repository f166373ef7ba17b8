#!/usr/bin/env python3
"""What the bridge page's side view costs the display node: the time of one
``BridgeView.side_view`` and of one whole ``snapshot`` (the page's JSON, made
``update_rate_hz`` times a second), and their JSON sizes, on a recorded launch replayed to
12 s into lowering (scripts/bridge_screenshot.py's moment).

    .venv/bin/python scripts/bench_side_view.py [--repeat 200]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bridge_screenshot import replayed_view  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    bags = Path(__file__).resolve().parent.parent / 'bags'
    parser.add_argument('--bag', type=Path, default=bags / 'ss5_conventional')
    parser.add_argument('--repeat', type=int, default=200)
    args = parser.parse_args()
    view, now_s = replayed_view(args.bag, 'lowering', 12.0)
    for label, run in (('side_view', lambda: view.side_view('GO')), ('snapshot', lambda: view.snapshot(now_s))):
        start = time.perf_counter()
        for _ in range(args.repeat):
            run()
        print(f'{label}: {(time.perf_counter() - start) / args.repeat * 1e3:.2f} ms each ({args.repeat} runs)')
    print(f'JSON: side view {len(json.dumps(view.side_view("GO")))} bytes of a '
          f'{len(json.dumps(view.snapshot(now_s)))}-byte snapshot')
    return 0


if __name__ == '__main__':
    sys.exit(main())
