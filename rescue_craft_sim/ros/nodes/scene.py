"""``scene`` node: the launch as a picture for RViz and Foxglove (visualization_msgs/MarkerArray).

Thin wrapper over :class:`rescue_craft_sim.live.scene.SceneBuilder` (every geometric rule lives
there). Subscribes ``fpso/odom``, ``nock/odom``, ``craft/odom``, ``wire/tension`` (SENSOR),
``launch/phase`` (EVENTS) and ``sea_state`` (LATCHED); publishes ``scene``
(visualization_msgs/MarkerArray, frame ``world``, reliable, volatile, depth 1: a viewer wants
the newest picture only) at ``publish_rate_hz`` once the hull and the davit head are known.
A message that cannot be read is logged and counted, never ends the node.
"""
from __future__ import annotations

import sys
from typing import Any, Dict, Optional, Sequence, Set

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Point, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from visualization_msgs.msg import Marker, MarkerArray

from rescue_craft_sim.craft.parameters import DESIGNS, load_launch_config
from rescue_craft_sim.live.scene import DEFAULT_DECK_HEIGHT_M, WORLD_FRAME, MarkerSpec, SceneBuilder, scene_geometry
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.runtime import ParamSpec, ValidatedParameters, guarded, in_range, one_of, run_node
from rescue_craft_sim.ros.sea_parameters import launch_side_parameter

NAME = 'scene'
SCENE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)
KINDS = {'cube': Marker.CUBE, 'sphere': Marker.SPHERE, 'line_strip': Marker.LINE_STRIP,
         'triangle_list': Marker.TRIANGLE_LIST, 'text': Marker.TEXT_VIEW_FACING}
ACTIONS = {'add': Marker.ADD, 'delete': Marker.DELETE}

PARAMETERS = (
    ParamSpec('design', 'conventional', 'davit design drawn: conventional (davit and nock) | concept (boom)',
              one_of(DESIGNS)),
    launch_side_parameter(),
    ParamSpec('publish_rate_hz', 10.0, 'Hz, scene publications', in_range(0.1, 50.0)),
    ParamSpec('deck_height_m', DEFAULT_DECK_HEIGHT_M, 'm above the still waterline of the deck the davit stands '
              'on (ASSUMPTION: the nock height 26 m less the davit datasheet height 3 m)', in_range(0.1, 100.0)),
    ParamSpec('sea_extent_m', 40.0, 'm of sea surface drawn outboard of the side shell', in_range(1.0, 1000.0)),
)


def marker_message(spec: MarkerSpec, stamp: Any, frame: str = WORLD_FRAME) -> Marker:
    """One :class:`MarkerSpec` as a visualization_msgs/Marker (fields copied, nothing computed)."""
    marker = Marker()
    marker.header.stamp, marker.header.frame_id = stamp, frame
    marker.ns, marker.id = spec.ns, spec.id
    marker.type, marker.action = KINDS[spec.kind], ACTIONS[spec.action]
    p = marker.pose.position
    p.x, p.y, p.z = (float(v) for v in spec.position)
    qx, qy, qz, qw = conversions.roll_quaternion(spec.roll_rad)
    o = marker.pose.orientation
    o.x, o.y, o.z, o.w = qx, qy, qz, qw
    marker.scale.x, marker.scale.y, marker.scale.z = (float(v) for v in spec.scale)
    c = marker.color
    c.r, c.g, c.b, c.a = (float(v) for v in spec.rgba)
    marker.points = [Point(x=float(x), y=float(y), z=float(z)) for x, y, z in spec.points]
    marker.text = spec.text
    marker.frame_locked = False
    return marker


class SceneNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._builder: Optional[SceneBuilder] = None
        self._timer: Any = None
        self._pub = self.create_publisher(MarkerArray, 'scene', SCENE_QOS)
        self.params = ValidatedParameters(self, PARAMETERS, self._apply)

        def on(what: str, take):
            return guarded(self, what, take)
        self.create_subscription(Odometry, 'fpso/odom', on('fpso/odom', lambda m: self.builder.take_fpso(m)),
                                 qos.SENSOR)
        self.create_subscription(Odometry, 'nock/odom', on('nock/odom', lambda m: self.builder.take_nock(m)),
                                 qos.SENSOR)
        self.create_subscription(Odometry, 'craft/odom', on('craft/odom', lambda m: self.builder.take_craft(m)),
                                 qos.SENSOR)
        self.create_subscription(WrenchStamped, 'wire/tension',
                                 on('wire/tension', lambda m: self.builder.take_tension(m)), qos.SENSOR)
        self.create_subscription(String, 'launch/phase', on('launch/phase', lambda m: self.builder.take_phase(m.data)),
                                 qos.EVENTS)
        self.create_subscription(DiagnosticStatus, 'sea_state',
                                 on('sea_state', lambda m: self.builder.take_sea_state(m)), qos.LATCHED)

    @property
    def builder(self) -> SceneBuilder:
        assert self._builder is not None, 'parameters are applied in __init__'
        return self._builder

    def _apply(self, values: Dict[str, Any], changed: Set[str]) -> None:
        if changed & {'design', 'launch_side', 'deck_height_m', 'sea_extent_m'}:
            geometry = scene_geometry(load_launch_config(values['design']), values['launch_side'],
                                      values['deck_height_m'], values['sea_extent_m'])
            # a changed geometry keeps what has been received
            self._builder = SceneBuilder(geometry) if self._builder is None else self._builder.with_geometry(geometry)
        if 'publish_rate_hz' in changed:
            if self._timer is not None:
                self.destroy_timer(self._timer)
            self._timer = self.create_timer(1.0 / values['publish_rate_hz'], self._publish)

    def _publish(self) -> None:
        specs = self.builder.markers()
        if not specs:
            return
        stamp = conversions.s_to_stamp(self.builder.stamp_s)
        self._pub.publish(MarkerArray(markers=[marker_message(spec, stamp) for spec in specs]))


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(SceneNode, args)


if __name__ == '__main__':
    sys.exit(main())
