"""The scene's geometry (live/scene.py) against the published poses: a recorded launch of each
design fed through the builder, as the ``scene`` node feeds it, and a starboard davit."""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from rescue_craft_sim.bags.reader import open_bag
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.live.message_fields import roll_from_quaternion, status_to_sea_state
from rescue_craft_sim.live.scene import SceneBuilder, scene_geometry
from rescue_craft_sim.sea.waves import realise_waves
from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry

from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

TAKE = {'/fpso/odom': 'take_fpso', '/nock/odom': 'take_nock', '/craft/odom': 'take_craft',
        '/wire/tension': 'take_tension', '/sea_state': 'take_sea_state'}


def by_key(specs):
    return {(s.ns, s.id): s for s in specs}


def replayed_scenes(design: str, every: int = 40):
    """(builder inputs' newest messages, markers) at every ``every``-th message of a scenario bag."""
    config = load_launch_config(design)
    builder = SceneBuilder(scene_geometry(config, 'port', 23.0))
    latest = {}
    count = 0
    with open_bag(REPO / 'bags' / f'ss5_{design}') as reader:
        for m in reader.messages():
            if m.topic == '/launch/phase':
                builder.take_phase(m.message.data)
            elif m.topic in TAKE:
                getattr(builder, TAKE[m.topic])(m.message)
                latest[m.topic] = m.message
            else:
                continue
            count += 1
            if count % every == 0 and builder.ready:
                yield config, builder, dict(latest), by_key(builder.markers())


def pose(odom):
    p, o = odom.pose.pose.position, odom.pose.pose.orientation
    return p.y, p.z, roll_from_quaternion(o.x, o.y, o.z, o.w)


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_markers_sit_on_the_published_craft_and_davit_head(design):
    seen = {'craft': 0, 'wire': 0, 'released': 0, 'boom_max': 0}
    for config, builder, latest, markers in replayed_scenes(design):
        assert all(s.points == () or all(math.isfinite(c) for p in s.points for c in p) for s in markers.values())
        if '/craft/odom' in latest:
            y, z, theta = pose(latest['/craft/odom'])
            box = markers[('craft', 0)]
            # h_g = h/2: the box's centre is the CoG, its roll the craft's angle, its size the craft's
            assert box.position == pytest.approx((0.0, y, z), abs=1e-12)
            assert box.roll_rad == pytest.approx(theta, abs=1e-12)
            assert box.scale == (config.craft.length_m, config.craft.beam_m, config.craft.height_m)
            seen['craft'] += 1
        head = markers[('davit', 1)].position
        if design == 'conventional':
            ny, nz, _ = pose(latest['/nock/odom'])
            assert head == pytest.approx((0.0, ny, nz), abs=1e-12)
            assert markers[('davit', 0)].points[-1] == head
        else:   # the tip is on the boom's circle about the hinge, between the boom's start and end stop
            hinge = markers[('davit', 0)].points[0]
            assert math.dist(hinge, head) == pytest.approx(config.concept.boom_length_m, rel=1e-9)
            _fy, _fz, roll = pose(latest['/fpso/odom'])
            dy, dz = head[1] - hinge[1], head[2] - hinge[2]
            beta = math.degrees(math.atan2(math.cos(roll) * dy + math.sin(roll) * dz,
                                           -math.sin(roll) * dy + math.cos(roll) * dz))
            assert config.concept.boom_start_deg - 1e-9 <= beta <= config.concept.boom_max_deg + 1e-9
            if builder.tip_source == 'boom_max':
                assert beta == pytest.approx(config.concept.boom_max_deg, abs=1e-9)
                seen['boom_max'] += 1
        wire = markers[('wire', 0)]
        if wire.action == 'delete':   # no craft yet, or the hook released
            assert builder.inputs.phase == 'released' or '/craft/odom' not in latest
            seen['released'] += 1
            continue
        top, hook = wire.points
        assert top == head
        y, z, theta = pose(latest['/craft/odom'])
        l_rc = config.wire.hook_to_cog_m
        assert hook == pytest.approx((0.0, y - l_rc * math.sin(theta), z + l_rc * math.cos(theta)), abs=1e-12)
        if design == 'concept' and top[2] - hook[2] > 5.0:   # paying out: the boom is at its end stop
            assert builder.tip_source == 'boom_max', builder.tip_source
        force = latest['/wire/tension'].wrench.force
        on_the_line = design == 'conventional' or (
            builder.tip_source == 'wire'
            and config.concept.boom_start_deg + 1e-6 < beta < config.concept.boom_max_deg - 1e-6)
        if on_the_line and math.hypot(force.y, force.z) > 1.0:
            # the drawn wire runs along the published wire force (from the hook towards the top);
            # conventional: the pose and the tension may be one sample apart; the concept's tip is
            # found on the line of the newest tension
            along = np.array([top[1] - hook[1], top[2] - hook[2]])
            cross = along[0] * force.z - along[1] * force.y
            tolerance = 0.05 if design == 'conventional' else 1e-9
            assert abs(cross) <= tolerance * np.linalg.norm(along) * math.hypot(force.y, force.z)
            seen['wire'] += 1
    assert seen['craft'] > 10 and seen['wire'] > 10 and seen['released'] > 0, seen
    if design == 'concept':
        assert seen['boom_max'] > 10, seen


def test_hull_section_and_sea_surface_follow_the_fpso_and_the_sea_state():
    geometry = load_fpso_geometry()
    for config, builder, latest, markers in replayed_scenes('conventional', every=200):
        fy, fz, roll = pose(latest['/fpso/odom'])
        corners = {p for p in markers[('hull', 0)].points}
        assert len(corners) == 4
        # the launch side's deck edge: body (B/2, deck - z_G) from the CoG, rolled with the FPSO
        by, bz = 0.5 * geometry.beam_m, 23.0 - geometry.cog_z_m
        expected = (0.0, fy + math.cos(roll) * by - math.sin(roll) * bz, fz + math.sin(roll) * by + math.cos(roll) * bz)
        assert any(c == pytest.approx(expected, abs=1e-9) for c in corners)
        sea, seed = status_to_sea_state(latest['/sea_state'])
        waves = realise_waves(sea, seed)
        surface = markers[('sea', 0)].points
        assert surface[0][1] == pytest.approx(0.5 * geometry.beam_m + fy, abs=1e-9)   # starts at the shell
        t_s = builder.stamp_s
        for _, y, z in surface[::20]:
            assert z == pytest.approx(float(waves.elevation(np.array([y]), np.array([t_s]))[0]), abs=1e-9)


def _odom(t_s, y, z, roll, child):
    half = 0.5 * roll
    return SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=int(t_s), nanosec=0)),
                           child_frame_id=child,
                           pose=SimpleNamespace(pose=SimpleNamespace(
                               position=SimpleNamespace(x=0.0, y=y, z=z),
                               orientation=SimpleNamespace(x=math.sin(half), y=0.0, z=0.0, w=math.cos(half)))))


def test_a_starboard_davit_is_drawn_on_the_starboard_side():
    config = load_launch_config('conventional')
    builder = SceneBuilder(scene_geometry(config, 'starboard', 23.0))
    assert builder.markers() == []                        # nothing to draw before hull and nock
    builder.take_fpso(_odom(10, 0.0, config.fpso.cog_z_m, 0.0, 'fpso_cog'))
    nock_y = -(0.5 * config.fpso.beam_m + config.fpso.davit_outreach_m)
    builder.take_nock(_odom(10, nock_y, config.fpso.davit_nock_height_m, 0.0, 'davit_nock'))
    builder.take_craft(_odom(10, nock_y, 20.0, 0.0, 'craft_cog'))
    markers = by_key(builder.markers())
    assert all(p[1] < 0 for p in markers[('davit', 0)].points)
    assert all(p[1] <= -0.5 * config.fpso.beam_m for p in markers[('sea', 0)].points)
    assert markers[('wire', 0)].rgba != markers[('wire', 1)].rgba or builder.inputs.tension_n == 0.0
    assert 'no sea_state' in markers[('label', 0)].text
    # a non-finite pose is refused and counted, the last good one kept
    builder.take_craft(_odom(11, float('nan'), 20.0, 0.0, 'craft_cog'))
    assert builder.inputs.rejected == 1 and builder.inputs.craft.y_m == nock_y
    builder.take_phase('flying')
    assert builder.inputs.rejected == 2 and builder.inputs.phase == 'stowed'
