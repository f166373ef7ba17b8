"""``fpso_motion`` node: synthesised FPSO CoG and davit-nock motion at a fixed rate.

Publishes (docs/ros_interface.md): ``fpso/odom`` + ``fpso/accel`` (CoG), ``nock/odom`` +
``nock/accel`` (the davit nock), each pair with the same stamp, on the sample grid
``k / rate_hz`` of the node's clock (ROS time, so ``use_sim_time`` works), each sample when
the clock reaches its stamp (:class:`~rescue_craft_sim.ros.grid_timer.GridTimer`); and the
running sea state, latched, on ``sea_state``. A change of the sea-state parameters, the seed or the
RAO file takes effect without restart, cross-faded over ``transition_s``. The sea's directions
(``direction_deg``, ``spreading_n``, a swell, MODEL.md §12) are parameters too: with a sea
from other than the beam the six-DoF table drives the FPSO and the published "CoG" motion is
the planar motion of the hull's section at the davit station (vessel.fpso_motion), what the
launch model integrates.

Like a gyro and a wave radar, it also publishes the scenario's true heading (``heading_deg``,
a parameter: set it to turn the FPSO) on ``fpso/heading`` (geometry_msgs/QuaternionStamped,
ENU) and the sea's true directions on ``wave_direction`` (geometry_msgs/Vector3Stamped: the
wind sea's, the swell's and the wind's, deg true, where each comes from; NaN when none),
once a second of its clock: the relative directions turned true with the heading
(:func:`~rescue_craft_sim.vessel.ship_frame.true_direction_deg`). With ``direction_reference:
bow`` (the default) the direction parameters are relative, and a new heading keeps them, so
the true ones turn with the ship. With ``north`` they are true: a new heading turns the ship
in a fixed sea, the relative directions move, and the motion is re-made for them (cross-faded
over ``transition_s``, as a sea-state change): the turn a heading advice asks for.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import AccelStamped, QuaternionStamped, Vector3Stamped
from nav_msgs.msg import Odometry
from rclpy.node import Node

from rescue_craft_sim.settings.config_io import config_dir
from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.live.sample_grid import PeriodicDue, SampleSchedule, rate_schedule
from rescue_craft_sim.live.sea_input import DIRECTION_REFERENCES, relative_to_bow
from rescue_craft_sim.ros.grid_timer import GridTimer
from rescue_craft_sim.vessel.motion_source import MotionSource, make_response
from rescue_craft_sim.ros.runtime import (ParamSpec, ValidatedParameters, any_string, boolean, in_range,
                                          integer_at_least, one_of, run_node)
from rescue_craft_sim.ros.sea_parameters import (DIRECTION_PARAMETER_NAMES, DIRECTION_PARAMETERS, SEA_PARAMETER_NAMES,
                                                 SEA_PARAMETERS, launch_side_parameter, sea_from_parameters,
                                                 wave_settings_from_parameters)
from rescue_craft_sim.ros.sim_progress import SimProgressReporter
from rescue_craft_sim.ros.ship_sensor_messages import true_directions_message, true_heading_message
from rescue_craft_sim.settings import topics
from rescue_craft_sim.vessel.ship_frame import scenario_true_directions_deg

DIRECTIONS_PERIOD_NS = 1_000_000_000   # the heading and the wave direction: once a second, as a gyro or radar

PARAMETERS = SEA_PARAMETERS + DIRECTION_PARAMETERS + (
    ParamSpec('seed', 1, 'wave realisation seed', integer_at_least(0)),
    ParamSpec('rao_file', 'rao/generic_fpso_beam_seas.rao',
              'RAO table, relative to config/ or absolute (format: docs/rao.md)', any_string),
    ParamSpec('rate_hz', 50.0, 'sample rate, Hz', in_range(0.1, 1000.0)),
    ParamSpec('transition_s', 10.0, 'cross-fade time of a sea-state change, s', in_range(0.0, 600.0)),
    ParamSpec('publish_directions', True, 'publish fpso/heading and wave_direction (false: a real gyro or wave '
              'radar publishes them: one source per topic)', boolean),
    ParamSpec('heading_deg', 0.0, "the scenario's true heading, deg clockwise from north (fpso/heading; "
              'with direction_reference bow the direction parameters stay relative to the bow, with north '
              'the sea stays where it is and the ship turns in it)', in_range(0.0, 359.999999)),
    ParamSpec('direction_reference', 'bow', 'what the direction parameters are measured from: bow (relative, '
              'the sea turns with the ship) or north (true, where each system comes from: a new heading '
              'turns the ship in a fixed sea)', one_of(DIRECTION_REFERENCES)),
    launch_side_parameter(),
)
SEA_KEYS = SEA_PARAMETER_NAMES + DIRECTION_PARAMETER_NAMES + ('seed', 'rao_file')


def resolve_rao_path(rao_file: str) -> Path:
    path = Path(rao_file)
    return path if path.is_absolute() else config_dir() / path


class FpsoMotionNode(Node):
    def __init__(self) -> None:
        super().__init__('fpso_motion')
        self._geometry = load_fpso_geometry()
        self._source: Optional[MotionSource] = None
        self._sea: Optional[SeaState] = None
        self._schedule: Optional[SampleSchedule] = None  # which samples k (t = k / rate) are owed
        self._timer: Optional[GridTimer] = None
        self._pub_fpso_odom = self.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        self._pub_fpso_accel = self.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        self._pub_nock_odom = self.create_publisher(Odometry, 'nock/odom', qos.SENSOR)
        self._pub_nock_accel = self.create_publisher(AccelStamped, 'nock/accel', qos.SENSOR)
        self._pub_sea = self.create_publisher(DiagnosticStatus, 'sea_state', qos.LATCHED)
        self._pub_heading = self.create_publisher(QuaternionStamped, topics.FPSO_HEADING, qos.SENSOR)
        self._pub_directions = self.create_publisher(Vector3Stamped, topics.WAVE_DIRECTION, qos.LATCHED)
        self._directions = PeriodicDue(DIRECTIONS_PERIOD_NS)
        # and once a wall second: a consumer ages the heading on its steady clock (a gyro's
        # rate is a wall rate), so a slow governed sim clock must not make it look silent
        self._directions_wall = PeriodicDue(DIRECTIONS_PERIOD_NS)
        self._prepared: Any = None   # (sea, RAO path, response) a checked change brings
        self.params = ValidatedParameters(self, PARAMETERS, self._apply, self._validate)
        self.progress = SimProgressReporter(self)

    # Parameters ------------------------------------------------------------------
    def _validate(self, values: Dict[str, Any], changed: set) -> None:
        """add_on_set_parameters_callback: the sea state, the RAO file and the response (in a
        fixed sea, ``direction_reference: north``, a turn re-makes it: the relative directions move)."""
        # a new reference changes what the parameters mean either way; a new heading only in a fixed sea
        turned = 'direction_reference' in changed or (values['direction_reference'] == 'north'
                                                      and 'heading_deg' in changed)
        if changed & set(SEA_KEYS) or turned or self._source is None:
            self._prepared = response_from_parameters(model_values(values), self._geometry)

    def _apply(self, values: Dict[str, Any], changed: set) -> None:
        """add_post_set_parameters_callback (and at start-up): the side effects."""
        if self._prepared is not None:
            (sea, rao_path, response), self._prepared = self._prepared, None
            now_s = self._now_s()
            if self._source is None:
                self._source = MotionSource(response, self._geometry)
            else:
                self._source.switch(response, now_s, values['transition_s'])
            self._sea = sea
            self._pub_sea.publish(conversions.sea_state_to_status(sea, values['seed']))
            self.get_logger().info(f'running {sea.name}: Hs {sea.hs_m} m, Tp {sea.tp_s} s, '
                                   f'seed {values["seed"]}, RAO {rao_path}')
        if changed & ({'heading_deg', 'launch_side', 'direction_reference'} | set(DIRECTION_PARAMETER_NAMES)):
            self._directions.reset()   # a turn (or a new sea direction) goes out at the next tick
            self._directions_wall.reset()
        if 'rate_hz' in changed:
            if self._timer is not None:
                self._timer.destroy()
            rate_hz = float(values['rate_hz'])
            self._schedule = rate_schedule(rate_hz)
            # Sample k goes out when the clock reaches its stamp k / rate: no phase between
            # the grid and a free-running timer (latency for the craft), no idle ticks.
            self._timer = GridTimer(self, self._schedule.period_s, self._tick)

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    @property
    def launch_side(self) -> str:
        return str(self.params['launch_side'])

    # Publishing --------------------------------------------------------------------
    def _tick(self) -> None:
        now_ns = self.get_clock().now().nanoseconds
        if now_ns <= 0:  # sim time before the first /clock message
            return
        assert self._schedule is not None and self._source is not None  # made by the parameters at start-up
        due = self._schedule.due(now_ns)
        if due.restarted:
            self.get_logger().warning('clock went backwards: restarting the sample grid')
        if due.indices:
            # Exact integer-ns stamps on the grid; the model time is the same instant in s.
            stamps_ns = [self._schedule.stamp_ns(k) for k in due.indices]
            sample = self._source.sample(np.array(stamps_ns, dtype=float) * 1e-9)
            self.publish_sample(stamps_ns, sample)
        wall_ns = time.monotonic_ns()
        sim_due, wall_due = self._directions.due(now_ns), self._directions_wall.due(wall_ns)
        if self.params['publish_directions'] and (sim_due or wall_due):
            self.publish_directions(now_ns)
            # one send serves both schedules: in real time they would otherwise each send once a second
            self._directions.sent(now_ns)
            self._directions_wall.sent(wall_ns)
        # Everything due before the next grid point is out (the sim-time clock's governor
        # may run up to it without waiting for this node).
        self.progress.note(self._schedule.covered_until_ns())

    def publish_directions(self, stamp_ns: int) -> None:
        """The scenario's true heading and the sea's true directions (module doc)."""
        values, side = self.params.values, self.launch_side
        heading_deg = float(values['heading_deg'])
        self._pub_heading.publish(true_heading_message(stamp_ns * 1e-9, heading_deg))
        waves = wave_settings_from_parameters(model_values(values))
        directions = scenario_true_directions_deg(
            waves.direction_deg, waves.swell_direction_deg if waves.swell_hs_m > 0.0 else None,
            waves.wind_direction_deg, heading_deg, side)
        self._pub_directions.publish(true_directions_message(stamp_ns * 1e-9, *directions))

    def publish_sample(self, stamps_ns: Sequence[int], sample: Any) -> None:
        # the model plane (launch side outboard) mirrored onto REP-103
        for odom, accel, n_odom, n_accel in sample_messages(stamps_ns, sample, self._geometry.cog_z_m,
                                                            self.launch_side):
            # CoG first: it is what launch_dynamics and launch_advisor integrate.
            self._pub_fpso_odom.publish(odom)
            self._pub_fpso_accel.publish(accel)
            self._pub_nock_odom.publish(n_odom)
            self._pub_nock_accel.publish(n_accel)


def model_values(values: Dict[str, Any]) -> Dict[str, Any]:
    """The parameters with the sea's directions relative to the bow, as the model takes them
    (``direction_reference: north``: the true directions turned by the heading)."""
    if values['direction_reference'] != 'north':
        return values
    return relative_to_bow(values, float(values['heading_deg']), str(values['launch_side']))


def response_from_parameters(values: Dict[str, Any], geometry: Any) -> Tuple[SeaState, Path, Any]:
    """(sea, RAO path, response) the node's parameters make (the trace test builds the same)."""
    sea = sea_from_parameters(values)
    rao_path = resolve_rao_path(values['rao_file'])
    settings = wave_settings_from_parameters(values)
    return sea, rao_path, make_response(sea, values['seed'], rao_path, settings, geometry)


def sample_messages(stamps_ns: Sequence[int], sample: Any, cog_z_m: float,
                    launch_side: str) -> List[Tuple[Odometry, AccelStamped, Odometry, AccelStamped]]:
    """(fpso/odom, fpso/accel, nock/odom, nock/accel) of each stamp of a MotionSource sample."""
    cog, nock = sample.cog, sample.nock
    out = []
    for i, t_ns in enumerate(stamps_ns):
        odom, accel = conversions.fpso_motion_to_messages(
            t_ns, cog.displacement[:, i], cog.velocity[:, i], cog.acceleration[:, i], cog_z_m,
            launch_side=launch_side)
        n_odom, n_accel = conversions.planar_state_to_messages(
            t_ns, nock.position_m[:, i], nock.velocity_m_s[:, i], nock.acceleration_m_s2[:, i],
            cog.displacement[2, i], cog.velocity[2, i], cog.acceleration[2, i], 'davit_nock',
            launch_side=launch_side)
        out.append((odom, accel, n_odom, n_accel))
    return out


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(FpsoMotionNode, args)


if __name__ == '__main__':
    sys.exit(main())
