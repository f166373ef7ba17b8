#!/usr/bin/env python3
"""Draw the scene node's markers (rescue_craft_sim/live/scene.py) from a recorded launch, with
matplotlib, at a few moments: a picture of what RViz or Foxglove show, for the docs.

    .venv/bin/python scripts/scene_preview.py docs/scene_preview.png bags/ss5_conventional bags/ss5_concept \
        [--at 25 40 52]

The markers are built exactly as the node builds them (the bag's messages fed to a
SceneBuilder in bag order); only the drawing is matplotlib's (the y-z plane, seen from ahead).
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from rescue_craft_sim.bags.reader import open_bag  # noqa: E402
from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.live.scene import SceneBuilder, scene_geometry  # noqa: E402
from rescue_craft_sim.studies.plots import _pyplot  # noqa: E402

TAKE = {'/fpso/odom': 'take_fpso', '/nock/odom': 'take_nock', '/craft/odom': 'take_craft',
        '/wire/tension': 'take_tension', '/sea_state': 'take_sea_state'}


def scenes_at(bag: Path, times_s):
    wanted, out = sorted(times_s), []
    with open_bag(bag) as reader:
        design = reader.custom_data.get('design', 'conventional')
        builder = SceneBuilder(scene_geometry(load_launch_config(design), 'port', 23.0))
        for m in reader.messages():
            if m.topic == '/launch/phase':
                builder.take_phase(m.message.data)
            elif m.topic in TAKE:
                getattr(builder, TAKE[m.topic])(m.message)
            if wanted and builder.ready and m.timestamp_ns * 1e-9 >= wanted[0]:
                out.append((wanted.pop(0), builder.inputs.phase, builder.markers()))
    return out


def draw(ax, markers, title: str) -> None:
    for spec in markers:
        if spec.action != 'add':
            continue
        colour = spec.rgba[:3]
        if spec.kind == 'triangle_list':
            for i in range(0, len(spec.points), 3):
                tri = spec.points[i:i + 3]
                ax.fill([p[1] for p in tri], [p[2] for p in tri], color=colour, linewidth=0)
        elif spec.kind == 'line_strip':
            ax.plot([p[1] for p in spec.points], [p[2] for p in spec.points], color=colour,
                    linewidth=max(0.8, 8 * spec.scale[0]))
        elif spec.kind == 'sphere':
            ax.plot(spec.position[1], spec.position[2], 'o', color=colour, markersize=4)
        elif spec.kind == 'cube':
            b, h = spec.scale[1], spec.scale[2]
            c, s = math.cos(spec.roll_rad), math.sin(spec.roll_rad)
            corners = [(-b / 2, -h / 2), (b / 2, -h / 2), (b / 2, h / 2), (-b / 2, h / 2)]
            ax.fill([spec.position[1] + c * y - s * z for y, z in corners],
                    [spec.position[2] + s * y + c * z for y, z in corners], color=colour)
        elif spec.kind == 'text':
            ax.text(spec.position[1], spec.position[2], spec.text, fontsize=7, ha='center')
    ax.set_title(title, fontsize=9)
    ax.set_xlim(22.0, 52.0)
    ax.set_ylim(-4.0, 32.0)
    ax.set_aspect('equal')
    ax.set_xlabel('world y (m, to port)')
    ax.grid(True, alpha=0.3)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('png', type=Path)
    parser.add_argument('bags', type=Path, nargs='+', help='scenario bags (the design from their custom data)')
    parser.add_argument('--at', type=float, nargs='+', default=[25.0, 47.0, 52.0], metavar='S',
                        help='bag times of the pictures, s')
    args = parser.parse_args()
    plt = _pyplot()
    fig, axes = plt.subplots(len(args.bags), len(args.at), figsize=(4.0 * len(args.at), 5.0 * len(args.bags)),
                             squeeze=False)
    for row, bag in zip(axes, args.bags):
        for ax, (t_s, phase, markers) in zip(row, scenes_at(bag, args.at)):
            draw(ax, markers, f'{bag.name}, t = {t_s:g} s: {phase.replace("_", " ")}')
        row[0].set_ylabel('world z (m, up)')
    fig.suptitle('scene markers from scenario bags (as the scene node publishes them)', fontsize=10)
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
