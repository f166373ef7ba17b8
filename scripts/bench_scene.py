#!/usr/bin/env python3
"""Time one scene of the scene node's core (rescue_craft_sim/live/scene.py): a scenario bag's
messages fed to a SceneBuilder in bag order, a scene built every N messages (prints, asserts nothing).

    .venv/bin/python scripts/bench_scene.py [bags/ss5_conventional ...] [--every 50]
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from rescue_craft_sim.bags.reader import open_bag  # noqa: E402
from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.live.scene import SceneBuilder, scene_geometry  # noqa: E402

TAKE = {'/fpso/odom': 'take_fpso', '/nock/odom': 'take_nock', '/craft/odom': 'take_craft',
        '/wire/tension': 'take_tension', '/sea_state': 'take_sea_state'}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('bags', nargs='*', type=Path,
                        default=[REPO / 'bags/ss5_conventional', REPO / 'bags/ss5_concept'])
    parser.add_argument('--every', type=int, default=50)
    args = parser.parse_args()
    for bag in args.bags:
        with open_bag(bag) as reader:
            design = reader.custom_data.get('design', 'conventional')
            builder = SceneBuilder(scene_geometry(load_launch_config(design), 'port', 23.0))
            times, count = [], 0
            for m in reader.messages():
                if m.topic == '/launch/phase':
                    builder.take_phase(m.message.data)
                elif m.topic in TAKE:
                    getattr(builder, TAKE[m.topic])(m.message)
                else:
                    continue
                count += 1
                if count % args.every == 0 and builder.ready:
                    started = time.perf_counter()
                    builder.markers()
                    times.append(time.perf_counter() - started)
        times.sort()
        print(f'{bag.name} ({design}): {len(times)} scenes, median {1000 * times[len(times) // 2]:.2f} ms, '
              f'max {1000 * times[-1]:.2f} ms per scene (load average {os.getloadavg()[0]:.1f})')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
