"""``launch_dynamics`` node: a launch integrated live on the incoming FPSO motion.

Wraps :class:`rescue_craft_sim.craft.simulation.LaunchSession`. ``launch/start`` (std_srvs/Trigger)
starts a launch at the newest FPSO motion stamp; every FPSO CoG sample (``fpso/odom`` +
``fpso/accel``, paired by stamp) is pushed into the session, which integrates up to it
(interpolating between samples) and returns craft samples; each is published as
``craft/odom``, ``craft/accel``, ``craft/imu`` (as a real IMU reads, gravity included) and
``wire/tension``. The phase goes to ``launch/phase`` and events (water contact, collision,
slack/snap, release, the final peaks) to ``launch/events``, both latched.
``launch/start_recovery`` (std_srvs/Trigger) starts a recovery instead (MODEL.md §13): the
craft alongside from the newest stamp, hooked on ``recovery.alongside_s`` later, its phases
(alongside, hooked, lift_off, hoisting, the concept's stowing, stowed) and events (hook-on,
haul-in, lift-off, hoisting, the concept's luff-in, stowed, hull contact, snap after lift-off,
re-contact, finished with the peaks and the recovery's outcome) on the same topics; refused
while a launch or recovery runs.
``launch/start_launch_recovery``: a launch whose released craft holds station alongside, then
its recovery hooked on where the launch ended (``hand_over`` on ``launch/events``), as
``simulate --operation launch-recovery`` runs it offline.

The wave at the craft comes from the sea state and seed of the ``sea_state`` topic (the
ones fpso_motion runs on), so craft and FPSO see the same sea; the parameters stand in
until the topic speaks (``sea_state_input: parameters`` to use only them). The sea's directions
(``direction_deg``, ``spreading_n``, a swell, the wind, ``near_field``: MODEL.md §12) are
parameters, the same as fpso_motion's and launch_advisor's (``graph --wave-dir ...`` gives all
three the same); a change applies to the next launch.

``timed_entry: true`` (MODEL.md §11's timed water entry; the launch_window node with
``timed_entry`` too): the craft is lowered to its hold height and held; the water entry is
the ``best_entry_s`` of the newest ``launch_window`` message that is not STALE and within its
``valid_until_s``, until the winch pays out again. A STALE or absent window never lowers the
craft into the water: it holds, up to ``max_hold_s``, then enters anyway, and the
diagnostics and ``launch/events`` say "entered without a fresh launch window"
(stages.DynamicsStage; docs/ros_interface.md).
"""
from __future__ import annotations

import sys
import time
from typing import Any, Dict, Optional, Sequence, Set

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import AccelStamped, QuaternionStamped, Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from sensor_msgs.msg import Imu
from std_msgs.msg import String
from std_srvs.srv import Trigger

from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
from rescue_craft_sim.craft.simulation import LaunchSession
from rescue_craft_sim.craft.parameters import DESIGNS, load_launch_config
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.live.stages import (DYNAMICS_LAUNCH_KEYS, DynamicsOutput, DynamicsStage, EventOutput,
                                          dynamics_launch_config)
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.motion_input import FpsoMotionInput
from rescue_craft_sim.ros.runtime import (ParamSpec, ValidatedParameters, boolean, in_range, integer_at_least, one_of,
                                          run_node, status_name)
from rescue_craft_sim.ros.sea_parameters import (DIRECTION_PARAMETER_NAMES, DIRECTION_PARAMETERS, SEA_PARAMETERS,
                                                 launch_side_parameter, sea_from_parameters)
from rescue_craft_sim.ros.sim_progress import SimProgressReporter
from rescue_craft_sim.ros.ship_sensor_messages import true_directions
from rescue_craft_sim.live.direction_input import (HEADING_STALE_AFTER_S, HEADING_STALE_RANGE_S,
                                                   WAVE_DIRECTION_STALE_AFTER_S, WAVE_DIRECTION_STALE_RANGE_S,
                                                   topic_directions)
from rescue_craft_sim.settings import topics
from rescue_craft_sim.live.message_fields import fpso_heading_deg   # the replay harness's reader too

NAME = 'launch_dynamics'
_SEQUENCE = load_launch_config('conventional').sequence   # the timed-entry defaults

PARAMETERS = SEA_PARAMETERS + DIRECTION_PARAMETERS + (
    ParamSpec('design', 'conventional', 'davit design: conventional | concept', one_of(DESIGNS)),
    ParamSpec('seed', 1, 'seed of the wave at the craft and of the wind gusts (before the '
              'sea_state topic speaks)', integer_at_least(0)),
    ParamSpec('sea_state_input', 'topic', 'topic: sea state and seed of the sea_state topic; '
              'parameters: the parameters only', one_of(('topic', 'parameters'))),
    ParamSpec('output_rate_hz', 50.0, 'craft sample rate, Hz (the motion rate gives one craft sample '
              'per motion sample)', in_range(0.1, 1000.0)),
    ParamSpec('diagnostics_period_s', 1.0, '/diagnostics period, s', in_range(0.05, 60.0)),
    ParamSpec('timed_entry', _SEQUENCE.timed_entry, 'timed water entry: hold at the hold height, enter at the '
              'newest fresh launch_window best_entry_s (config/launch_sequence.yaml)', boolean),
    ParamSpec('max_hold_s', _SEQUENCE.max_hold_s, 'timed entry: the longest hold without a fresh launch window '
              'before the craft enters anyway, s (config/launch_sequence.yaml)', in_range(0.0, 3600.0)),
    ParamSpec('wave_direction_input', 'parameters', "parameters: the direction parameters are the sea's, "
              'relative to the bow; topic: the true directions of wave_direction made relative with '
              'fpso/heading at each start, as the advisor does (a launch is refused while one is missing '
              'or old)', one_of(('parameters', 'topic')), read_only=True),
    ParamSpec('heading_stale_after_s', HEADING_STALE_AFTER_S, 'wave_direction_input topic: fpso/heading older '
              'than this (steady clock) is not used, s (the advisor\'s limit)', in_range(*HEADING_STALE_RANGE_S),
              read_only=True),
    ParamSpec('wave_direction_stale_after_s', WAVE_DIRECTION_STALE_AFTER_S, 'wave_direction_input topic: '
              'wave_direction older than this is not used, s (the advisor\'s limit)',
              in_range(*WAVE_DIRECTION_STALE_RANGE_S), read_only=True),
    launch_side_parameter(),
)
LAUNCH_KEYS = {*DYNAMICS_LAUNCH_KEYS, *DIRECTION_PARAMETER_NAMES}
"""A change makes the next launch's config (the sea's directions reach the wave and wind at the craft)."""


class LaunchDynamicsNode(Node):
    """Wraps :class:`rescue_craft_sim.live.stages.DynamicsStage` (the harness runs the same one)."""

    def __init__(self) -> None:
        super().__init__(NAME)
        self._stage: Optional[DynamicsStage] = None
        self._diag_timer: Any = None
        self._output_publishers = {
            'craft/odom': self.create_publisher(Odometry, 'craft/odom', qos.SENSOR),
            'craft/accel': self.create_publisher(AccelStamped, 'craft/accel', qos.SENSOR),
            'craft/imu': self.create_publisher(Imu, 'craft/imu', qos.SENSOR),
            'wire/tension': self.create_publisher(WrenchStamped, 'wire/tension', qos.SENSOR),
            'launch/phase': self.create_publisher(String, 'launch/phase', qos.EVENTS),
            'launch/events': self.create_publisher(String, 'launch/events', qos.EVENTS)}
        self._pub_diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
        self._prepared: Any = None   # the launch config a checked change brings
        self.params = ValidatedParameters(self, PARAMETERS, self._apply, self._validate)
        self.progress = SimProgressReporter(self)
        self._motion = FpsoMotionInput(self, load_fpso_geometry().cog_z_m, self._on_motion,
                                       progress=self.progress, launch_side=self.params['launch_side'])
        self.create_subscription(DiagnosticStatus, 'sea_state', self._on_sea_state, qos.LATCHED)
        self.create_subscription(DiagnosticStatus, 'launch_window', self._on_window, qos.LATCHED)
        if self.params['wave_direction_input'] == 'topic':
            self._directions = topic_directions(
                heading_stale_after_s=self.params['heading_stale_after_s'],
                wave_direction_stale_after_s=self.params['wave_direction_stale_after_s'])
            self.stage.follow_directions(self._directions, self.params['launch_side'])
            self.create_subscription(QuaternionStamped, topics.FPSO_HEADING, self._on_heading, qos.SENSOR)
            self.create_subscription(Vector3Stamped, topics.WAVE_DIRECTION, self._on_wave_direction, qos.LATCHED)
        self._warm_up()
        self.create_service(Trigger, 'launch/start', self._on_start)
        self.create_service(Trigger, 'launch/start_recovery', self._on_start_recovery)
        self.create_service(Trigger, 'launch/start_launch_recovery', self._on_start_launch_recovery)
        self._publish_outputs(self.stage.set_phase('stowed', self._now_s()))

    @property
    def stage(self) -> DynamicsStage:
        assert self._stage is not None, 'parameters are applied in __init__'
        return self._stage

    @property
    def launches(self) -> int:
        return self.stage.launches

    @property
    def rejected_samples(self) -> int:
        return self.stage.rejected_samples

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _warm_up(self) -> None:
        """Load (or compile) the integrator now, so the first launch starts at once rather
        than blocking the executor for seconds in its first motion callback."""
        session = LaunchSession(self.stage.config, SeaState(hs_m=0.0, tp_s=10.0), 0, 0.0)
        for k in range(3):
            session.push_motion(0.02 * k, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        session.advance()

    def _validate(self, values: Dict[str, Any], changed: Set[str]) -> None:
        """add_on_set_parameters_callback: the sea state as a whole, the launch model."""
        sea_from_parameters(values)
        if changed & LAUNCH_KEYS:
            self._prepared = dynamics_launch_config(values)

    def _apply(self, values: Dict[str, Any], changed: Set[str]) -> None:
        """add_post_set_parameters_callback (and at start-up): the side effects."""
        if changed & LAUNCH_KEYS and self._prepared is not None:
            config, self._prepared = self._prepared, None
            if self._stage is None:
                self._stage = DynamicsStage(config)
            else:
                self._stage.config = config   # for the next launch
        if 'diagnostics_period_s' in changed:
            if self._diag_timer is not None:
                self.destroy_timer(self._diag_timer)
            self._diag_timer = self.create_timer(values['diagnostics_period_s'], self._publish_diagnostics)

    def _on_sea_state(self, msg: DiagnosticStatus) -> None:
        try:
            self.stage.sea_state(*conversions.status_to_sea_state(msg))
        except ValueError as error:
            self.get_logger().warning(f'sea_state ignored: {error}')

    def _on_heading(self, msg: QuaternionStamped) -> None:
        self._directions.on_heading(fpso_heading_deg(msg), time.monotonic())

    def _on_wave_direction(self, msg: Vector3Stamped) -> None:
        refused = self._directions.on_wave_direction(true_directions(msg), self._now_s(), time.monotonic())
        if refused is not None:   # never used
            self.get_logger().warning(f'{topics.WAVE_DIRECTION} refused ({refused})', throttle_duration_sec=10.0)

    def _on_window(self, msg: DiagnosticStatus) -> None:
        """The newest launch window (its entry is used only with timed_entry, while fresh)."""
        error = self.stage.window_status(msg)   # a malformed window is no window: the craft holds
        if error is not None:
            self.get_logger().warning(f'launch_window ignored: {error}', throttle_duration_sec=5.0)

    # service -------------------------------------------------------------------------
    def _on_start(self, _request: Any, response: Any, operation: str = 'launch') -> Any:
        sea, seed = self.stage.launch_sea(self.params.values)
        started, message = self.stage.start(sea, seed, operation=operation, steady_s=time.monotonic())
        response.success = started
        response.message = (f'{message}: {self.params["design"]} davit, {sea.name}, seed {seed}'
                            if started else message)
        if started:
            self.get_logger().info(response.message)
        return response

    def _on_start_recovery(self, request: Any, response: Any) -> Any:
        return self._on_start(request, response, operation='recovery')

    def _on_start_launch_recovery(self, request: Any, response: Any) -> Any:
        return self._on_start(request, response, operation='launch_recovery')

    # motion --------------------------------------------------------------------------
    def _on_motion(self, t_s: float, displacement: Any, velocity: Any, acceleration: Any) -> None:
        rejected = self.stage.rejected_samples
        outputs = self.stage.motion(t_s, displacement, velocity, acceleration)
        if self.stage.rejected_samples != rejected:   # NaN or out of order: the core refused it
            self.get_logger().warning(f'FPSO motion sample at t = {t_s:.3f} s rejected: '
                                      f'{self.stage.last_rejection}', throttle_duration_sec=5.0)
        self._publish_outputs(outputs)

    def _publish_outputs(self, outputs: Sequence[DynamicsOutput]) -> None:
        for output in outputs:
            for topic, message in conversions.dynamics_output_messages(output, self.params['launch_side']):
                self._output_publishers[topic].publish(message)
            if isinstance(output, EventOutput) and output.kind == 'finished':
                operation = output.detail.get('operation', 'launch')
                self.get_logger().info(f'{operation} {self.launches} finished: {output.detail.get("status", "?")}')

    def _publish_diagnostics(self) -> None:
        level, message, values = self.stage.status()
        values.update({'design': self.params['design'], 'unpaired_messages': self._motion.unpaired})
        t_s = max(self._now_s(), 0.0)
        self._pub_diagnostics.publish(conversions.diagnostic_array(
            t_s, [conversions.diagnostic_status(status_name(self), level, message, values)]))


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(LaunchDynamicsNode, args)


if __name__ == '__main__':
    sys.exit(main())
