"""The launch as a picture (pure core of the ``scene`` node): marker descriptions in ``world``.

:class:`SceneBuilder` keeps the newest value of each live input, read from the messages the
graph publishes (rclpy or rosbags objects alike: only attributes are read) -- ``fpso/odom``
(the hull's pose), ``nock/odom`` (the davit head), ``craft/odom`` (the craft CoG and its
angle θ), ``wire/tension`` (the wire's direction and load), ``launch/phase`` and
``sea_state`` (the realisation whose surface is drawn beside the hull) -- and
:meth:`SceneBuilder.markers` turns them into :class:`MarkerSpec` descriptions, which the node
only copies into ``visualization_msgs/Marker`` fields.

Everything is drawn in frame ``world`` (REP-103: x forward, y to port, z up; origin on the
still waterline on the centreline), in the FPSO's transverse plane x = 0, so the published
poses appear unchanged: the craft box's centre is the published craft position (its CoG
sits at mid-height, MODEL.md §6 h_g = h/2, else the box is shifted along the craft's own
z), the davit's head and the wire's top are the published nock (conventional), and the
wire's lower end is the hook, ``l_rc`` above the CoG along the craft's axis (MODEL.md §5:
``r_rc = r_lock + l_rc e(θ)``).

Markers (namespace, id): ``hull`` 0 the hull section at the davit's station (the box B x T
of config/fpso.yaml up to the deck), rolled and moved with the FPSO's pose; ``davit`` 0 the
conventional davit (post on the deck edge, arm to the nock) or the concept's boom (hinge on
the side shell to the tip); ``davit`` 1 the head (nock or tip); ``wire`` 0 the fall wire
(dark when taut, orange when slack, deleted once the hook is released); ``wire`` 1 the
hook; ``craft`` 0 the craft (a box l x b x h); ``sea`` 0 the sea surface from the side
shell outboard (the still waterline while no ``sea_state`` has arrived); ``label`` 0 the
phase and the wire tension.

The concept's boom tip is not a published topic: it is drawn at the boom angle β (from the
hull's vertical, in the hull's frame) where the wire, drawn up from the hook along the
direction of ``wire/tension``, first meets the circle of the boom's length about the hinge,
where it meets it at a usable angle (:data:`WIRE_CROSSING_MIN`). Near β = 90 deg the wire
hangs along the circle's tangent and that crossing means nothing: the tip is then the point
at the wire length last found (the craft winch does not run during the swing-out). Once β
reaches β_max (config/davit_concept.yaml) the boom stays there for the rest of the launch:
the craft winch runs only from then on (MODEL.md §7). With a slack wire the last β is held;
β stays in [boom_start_deg, boom_max_deg]; :attr:`SceneBuilder.tip_source` says which.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

from rescue_craft_sim.live.message_fields import roll_from_quaternion, stamp_to_s, status_to_sea_state
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.sea.waves import WaveField, WaveSettings, realise_waves
from rescue_craft_sim.vessel.ship_frame import body_to_world_yz, outboard_sign, world_to_body_yz

WORLD_FRAME = 'world'
PHASES = ('stowed', 'lowering', 'splash_zone', 'released', 'alongside', 'hooked', 'lift_off', 'hoisting',
          'stowing')
OFF_THE_WIRE = ('released', 'alongside')   # the craft free of the wire: a launch's end, a recovery's start
Point = Tuple[float, float, float]
Rgba = Tuple[float, float, float, float]

HULL_RGBA: Rgba = (0.45, 0.47, 0.50, 1.0)
DAVIT_RGBA: Rgba = (0.95, 0.55, 0.10, 1.0)
WIRE_TAUT_RGBA: Rgba = (0.10, 0.10, 0.10, 1.0)
WIRE_SLACK_RGBA: Rgba = (1.0, 0.45, 0.0, 1.0)
CRAFT_RGBA: Rgba = (0.95, 0.35, 0.05, 1.0)
SEA_RGBA: Rgba = (0.10, 0.40, 0.85, 1.0)
LABEL_RGBA: Rgba = (1.0, 1.0, 1.0, 1.0)
WIRE_CROSSING_MIN = math.sin(math.radians(20.0))
"""The concept's tip is taken from the wire only where the wire meets the boom's circle at
20 deg or more from its tangent (below that the crossing slides along the arc with every
small change of the wire's direction)."""
DEFAULT_DECK_HEIGHT_M = 23.0
"""m above the still waterline of the deck the conventional davit stands on (ASSUMPTION: the
nock height 26 m of config/fpso.yaml less the davit datasheet height 3 m)."""
BOOM_AT_MAX_DEG = 0.5
"""A boom within this of its end stop β_max has reached it: it stays there for the rest of
the launch (the craft winch runs only once the boom is there, MODEL.md §7)."""


@dataclass(frozen=True)
class SceneGeometry:
    """What the picture needs besides the live inputs (m; from the launch configuration)."""

    design: str
    launch_side: str
    beam_m: float
    draft_m: float
    cog_z_m: float
    deck_height_m: float
    davit_outreach_m: float
    davit_nock_height_m: float
    boom_hinge_height_m: float
    boom_length_m: float
    craft_length_m: float
    craft_beam_m: float
    craft_height_m: float
    craft_cog_above_keel_m: float
    hook_to_cog_m: float
    boom_start_deg: float = 10.0
    boom_max_deg: float = 95.0
    sea_extent_m: float = 40.0
    sea_points: int = 81

    def __post_init__(self) -> None:
        outboard_sign(self.launch_side)   # a bad side: ValueError naming it
        if self.deck_height_m <= 0.0 or self.deck_height_m > self.davit_nock_height_m:
            raise ValueError(f'scene: deck_height_m = {self.deck_height_m} must be in (0, davit nock height '
                             f'{self.davit_nock_height_m}] m')
        if self.sea_extent_m <= 0.0 or self.sea_points < 2:
            raise ValueError('scene: sea_extent_m must be > 0 and sea_points >= 2')


def scene_geometry(config: Any, launch_side: str, deck_height_m: float, sea_extent_m: float = 40.0,
                   sea_points: int = 81) -> SceneGeometry:
    """The geometry of a :class:`rescue_craft_sim.craft.parameters.LaunchConfig` (its fpso, craft,
    wire and concept sections)."""
    fpso, craft = config.fpso, config.craft
    return SceneGeometry(config.design, launch_side, fpso.beam_m, fpso.draft_m, fpso.cog_z_m, deck_height_m,
                         fpso.davit_outreach_m, fpso.davit_nock_height_m, fpso.boom_hinge_height_m,
                         config.concept.boom_length_m, craft.length_m, craft.beam_m, craft.height_m,
                         craft.cog_above_keel_m, config.wire.hook_to_cog_m, config.concept.boom_start_deg,
                         config.concept.boom_max_deg, sea_extent_m, sea_points)


@dataclass(frozen=True)
class MarkerSpec:
    """One marker as visualization_msgs/Marker describes it (``kind``: cube, sphere,
    line_strip, triangle_list, text; ``action``: add or delete)."""

    ns: str
    id: int
    kind: str
    action: str = 'add'
    position: Point = (0.0, 0.0, 0.0)
    roll_rad: float = 0.0                 # orientation: a rotation about +x
    scale: Point = (1.0, 1.0, 1.0)
    rgba: Rgba = (1.0, 1.0, 1.0, 1.0)
    points: Tuple[Point, ...] = ()
    text: str = ''


@dataclass(frozen=True)
class Pose2:
    """A planar pose in ``world`` (REP-103): y, z (m), angle about +x (rad), stamp (s)."""

    t_s: float
    y_m: float
    z_m: float
    roll_rad: float


def odometry_pose(odom: Any) -> Pose2:
    """nav_msgs/Odometry -> :class:`Pose2` (a non-finite value: ValueError naming it)."""
    p, o = odom.pose.pose.position, odom.pose.pose.orientation
    pose = Pose2(stamp_to_s(odom.header.stamp), float(p.y), float(p.z), roll_from_quaternion(o.x, o.y, o.z, o.w))
    if not all(math.isfinite(v) for v in (pose.y_m, pose.z_m, pose.roll_rad)):
        raise ValueError(f'odometry {odom.child_frame_id!r}: pose is not finite')
    return pose


@dataclass
class SceneInputs:
    fpso: Optional[Pose2] = None
    nock: Optional[Pose2] = None
    craft: Optional[Pose2] = None
    tension_n: float = 0.0
    wire_direction_yz: Optional[Tuple[float, float]] = None   # unit, from the hook towards the top
    phase: str = 'stowed'
    sea: Optional[SeaState] = None
    seed: int = 0
    rejected: int = 0
    problems: List[str] = field(default_factory=list)


class SceneBuilder:
    """Newest inputs in, marker descriptions out (module docstring)."""

    def __init__(self, geometry: SceneGeometry, wave_settings: Optional[WaveSettings] = None) -> None:
        self.geometry = geometry
        self.sign = outboard_sign(geometry.launch_side)
        self.inputs = SceneInputs()
        self._wave_settings = wave_settings
        self._waves: Optional[WaveField] = None
        self._beta_deg: Optional[float] = None   # concept: the last boom angle from the hull's vertical
        self._wire_length_m: Optional[float] = None   # concept: hook to tip, where last found
        self._boom_at_max = False   # concept: the boom has reached its end stop in this launch
        self.tip_source = 'start'   # concept: 'wire', 'wire_length', 'boom_max', 'held' or 'start'

    def with_geometry(self, geometry: SceneGeometry) -> 'SceneBuilder':
        """A builder for ``geometry`` that keeps what this one has received."""
        fresh = SceneBuilder(geometry, self._wave_settings)
        fresh.inputs, fresh._waves = self.inputs, self._waves
        fresh._beta_deg, fresh._wire_length_m, fresh._boom_at_max = (self._beta_deg, self._wire_length_m,
                                                                     self._boom_at_max)
        return fresh

    # -- inputs (messages) ---------------------------------------------------------------
    def take_fpso(self, odom: Any) -> None:
        self._take('fpso', odom)

    def take_nock(self, odom: Any) -> None:
        self._take('nock', odom)

    def take_craft(self, odom: Any) -> None:
        self._take('craft', odom)

    def _take(self, name: str, odom: Any) -> None:
        try:
            setattr(self.inputs, name, odometry_pose(odom))
        except ValueError as error:
            self._reject(str(error))

    def take_tension(self, wrench: Any) -> None:
        """geometry_msgs/WrenchStamped: the force on the hook along the wire towards its top."""
        f = wrench.wrench.force
        fy, fz = float(f.y), float(f.z)
        magnitude = math.sqrt(float(f.x) ** 2 + fy ** 2 + fz ** 2)
        if not math.isfinite(magnitude):
            self._reject('wire/tension: not finite')
            return
        self.inputs.tension_n = magnitude
        planar = math.hypot(fy, fz)
        if planar > 1e-6:
            self.inputs.wire_direction_yz = (fy / planar, fz / planar)

    def take_phase(self, text: str) -> None:
        if text not in PHASES:
            self._reject(f'launch/phase: unknown phase {text!r}')
            return
        if text == 'stowed' and self.inputs.phase != 'stowed':   # a new launch: the boom starts again
            self._beta_deg, self._wire_length_m, self._boom_at_max = None, None, False
        self.inputs.phase = text

    def take_sea_state(self, status: Any) -> None:
        try:
            sea, seed = status_to_sea_state(status)
        except ValueError as error:
            self._reject(f'sea_state: {error}')
            return
        if (sea, seed) != (self.inputs.sea, self.inputs.seed):
            self.inputs.sea, self.inputs.seed = sea, seed
            self._waves = realise_waves(sea, seed, self._wave_settings)

    def _reject(self, problem: str) -> None:
        self.inputs.rejected += 1
        self.inputs.problems = (self.inputs.problems + [problem])[-5:]

    # -- geometry ------------------------------------------------------------------------
    @property
    def ready(self) -> bool:
        """True once the hull and the davit head are known (the picture has a frame)."""
        return self.inputs.fpso is not None and self.inputs.nock is not None

    @property
    def stamp_s(self) -> float:
        """The newest input stamp (the markers' header stamp)."""
        poses = [p for p in (self.inputs.fpso, self.inputs.nock, self.inputs.craft) if p is not None]
        return max(p.t_s for p in poses) if poses else 0.0

    def hull_point(self, body_outboard_m: float, height_m: float) -> Point:
        """A point fixed to the hull, ``body_outboard_m`` from the centreline towards the launch
        side and ``height_m`` above the still waterline at rest, where it is now."""
        fpso = self.inputs.fpso
        assert fpso is not None
        dy, dz = body_to_world_yz(fpso.roll_rad, self.sign * body_outboard_m, height_m - self.geometry.cog_z_m)
        return (0.0, fpso.y_m + dy, fpso.z_m + dz)

    def hook_point(self) -> Optional[Point]:
        """The hook, ``l_rc`` from the craft CoG along the craft's axis (towards the wire)."""
        craft = self.inputs.craft
        if craft is None:
            return None
        length = self.geometry.hook_to_cog_m
        return (0.0, craft.y_m - length * math.sin(craft.roll_rad), craft.z_m + length * math.cos(craft.roll_rad))

    def hull_clearance_m(self) -> Optional[float]:
        """m between the craft's inboard side and the hull's side shell at the craft CoG's
        height, horizontally (the model plane's contact rule, MODEL.md §5: the fender is in
        contact, indented by minus this, when it is <= 0); None until hull and craft are known.

        The side shell is the body line at B/2 rolled with the hull: at height z its outboard
        offset is η2 + (B/2)/cos η4 − tan η4 (z − z_G − η3), the closed form the dynamics use."""
        fpso, craft = self.inputs.fpso, self.inputs.craft
        if fpso is None or craft is None:
            return None
        roll_model = self.sign * fpso.roll_rad
        shell_outboard_m = (self.sign * fpso.y_m + 0.5 * self.geometry.beam_m / math.cos(roll_model)
                            - math.tan(roll_model) * (craft.z_m - fpso.z_m))
        return self.sign * craft.y_m - 0.5 * self.geometry.craft_beam_m - shell_outboard_m

    def boom_tip(self) -> Point:
        """The concept's boom tip (module docstring): from the boom angle β in the hull's frame."""
        g = self.geometry
        fpso = self.inputs.fpso
        assert fpso is not None
        hinge = self.hull_point(0.5 * g.beam_m, g.boom_hinge_height_m)
        found = None if self._boom_at_max else self._boom_angle_from_wire(hinge)
        if self._boom_at_max:
            beta, self.tip_source = g.boom_max_deg, 'boom_max'
        elif found is not None:
            beta, self.tip_source = found
        elif self._beta_deg is not None:
            beta, self.tip_source = self._beta_deg, 'held'
        else:
            beta, self.tip_source = g.boom_start_deg, 'start'
        self._beta_deg = min(max(beta, g.boom_start_deg), g.boom_max_deg)
        if self._beta_deg >= g.boom_max_deg - BOOM_AT_MAX_DEG:
            self._boom_at_max = True   # the end stop: the craft winch runs only from there (MODEL.md §7)
        rad = math.radians(self._beta_deg)
        dy, dz = body_to_world_yz(fpso.roll_rad, self.sign * g.boom_length_m * math.sin(rad),
                                  g.boom_length_m * math.cos(rad))
        return (0.0, hinge[1] + dy, hinge[2] + dz)

    def _boom_angle_from_wire(self, hinge: Point) -> Optional[Tuple[float, str]]:
        """(β deg, how) from the wire drawn up from the hook along the published wire force:
        where it first meets the boom's circle ('wire'), if at a usable angle; else the point
        at the wire length last found that way ('wire_length'); None without a taut wire."""
        g, fpso = self.geometry, self.inputs.fpso
        hook, direction = self.hook_point(), self.inputs.wire_direction_yz
        if fpso is None or hook is None or direction is None or self.inputs.tension_n <= 0.0:
            return None
        ry, rz = hook[1] - hinge[1], hook[2] - hinge[2]
        b = ry * direction[0] + rz * direction[1]
        c = ry * ry + rz * rz - g.boom_length_m ** 2
        disc = b * b - c
        roots = [] if disc < 0.0 else [r for r in (-b - math.sqrt(disc), -b + math.sqrt(disc)) if r > 0.0]
        how = 'wire'
        if roots:
            length = roots[0]
            tip_y, tip_z = ry + length * direction[0], rz + length * direction[1]
            # a wire along the circle's tangent (the boom near 90 deg) meets it anywhere along an arc
            if abs(tip_y * direction[0] + tip_z * direction[1]) >= WIRE_CROSSING_MIN * g.boom_length_m:
                self._wire_length_m = length
            else:
                roots = []
        if not roots:
            if self._wire_length_m is None:
                return None
            tip_y, tip_z = ry + self._wire_length_m * direction[0], rz + self._wire_length_m * direction[1]
            how = 'wire_length'
        by, bz = world_to_body_yz(fpso.roll_rad, tip_y, tip_z)
        return math.degrees(math.atan2(self.sign * by, bz)), how

    def sea_surface(self) -> Tuple[Point, ...]:
        """The surface from the side shell outboard, at the newest stamp (model plane y
        mirrored onto REP-103); the still waterline before any ``sea_state``."""
        g = self.geometry
        start = 0.5 * g.beam_m + (self.sign * self.inputs.fpso.y_m if self.inputs.fpso is not None else 0.0)
        y_model = np.linspace(start, start + g.sea_extent_m, g.sea_points)
        if self._waves is None:
            zeta = np.zeros_like(y_model)
        else:
            zeta = self._waves.elevation(y_model, np.full(y_model.size, self.stamp_s))
        return tuple((0.0, float(self.sign * y), float(z)) for y, z in zip(y_model, zeta))

    # -- the picture ---------------------------------------------------------------------
    def markers(self) -> List[MarkerSpec]:
        """The scene (module docstring); empty until :attr:`ready`."""
        if not self.ready:
            return []
        g, inputs = self.geometry, self.inputs
        half, keel = 0.5 * g.beam_m, -g.draft_m
        corners = [self.hull_point(-half, keel), self.hull_point(half, keel), self.hull_point(half, g.deck_height_m),
                   self.hull_point(-half, g.deck_height_m)]
        hull = MarkerSpec('hull', 0, 'triangle_list', scale=(1.0, 1.0, 1.0), rgba=HULL_RGBA,
                          points=(corners[0], corners[1], corners[2], corners[0], corners[2], corners[3]))
        nock = inputs.nock
        assert nock is not None
        if g.design == 'concept':
            head = self.boom_tip()
            arm: Sequence[Point] = (self.hull_point(half, g.boom_hinge_height_m), head)
        else:
            head = (0.0, nock.y_m, nock.z_m)
            arm = (self.hull_point(half - 0.5, g.deck_height_m), self.hull_point(half - 0.5, g.davit_nock_height_m),
                   head)
        out = [hull, MarkerSpec('davit', 0, 'line_strip', scale=(0.35, 0.0, 0.0), rgba=DAVIT_RGBA, points=tuple(arm)),
               MarkerSpec('davit', 1, 'sphere', position=head, scale=(0.6, 0.6, 0.6), rgba=DAVIT_RGBA)]
        hook = self.hook_point()
        if hook is not None and inputs.phase not in OFF_THE_WIRE:
            taut = inputs.tension_n > 0.0
            out += [MarkerSpec('wire', 0, 'line_strip', scale=(0.08, 0.0, 0.0),
                               rgba=WIRE_TAUT_RGBA if taut else WIRE_SLACK_RGBA, points=(head, hook)),
                    MarkerSpec('wire', 1, 'sphere', position=hook, scale=(0.3, 0.3, 0.3), rgba=WIRE_TAUT_RGBA)]
        else:
            out += [MarkerSpec('wire', 0, 'line_strip', action='delete'),
                    MarkerSpec('wire', 1, 'sphere', action='delete')]
        craft = inputs.craft
        if craft is not None:
            shift = 0.5 * g.craft_height_m - g.craft_cog_above_keel_m   # box centre above the CoG, craft axis
            centre = (0.0, craft.y_m - shift * math.sin(craft.roll_rad), craft.z_m + shift * math.cos(craft.roll_rad))
            out.append(MarkerSpec('craft', 0, 'cube', position=centre, roll_rad=craft.roll_rad,
                                  scale=(g.craft_length_m, g.craft_beam_m, g.craft_height_m), rgba=CRAFT_RGBA))
        out.append(MarkerSpec('sea', 0, 'line_strip', scale=(0.12, 0.0, 0.0), rgba=SEA_RGBA,
                              points=self.sea_surface()))
        label = inputs.phase.replace('_', ' ') + (f', wire {inputs.tension_n / 1000.0:.1f} kN'
                                                  if inputs.phase not in OFF_THE_WIRE else '')
        if inputs.sea is None:
            label += ' (still waterline: no sea_state yet)'
        out.append(MarkerSpec('label', 0, 'text', position=(0.0, head[1], head[2] + 3.0), scale=(0.0, 0.0, 1.2),
                              rgba=LABEL_RGBA, text=label))
        return out
