"""``mru_adapter`` node: a real FPSO's motion reference unit in, ``fpso/odom`` + ``fpso/accel`` out.

Lets the graph run on the ship's own sensors instead of ``fpso_motion`` (start this node
and not that one). Wraps :class:`rescue_craft_sim.vessel.mru.MruToFpso` (the kinematics and the
pairing live there). Inputs, both **best effort** so that they match a driver publishing
best effort (most IMU/MRU drivers) or reliable:

- ``mru/imu`` (sensor_msgs/Imu): orientation (roll about +x), angular velocity x (roll
  rate), linear acceleration = specific force in the MRU frame (gravity included). A sample
  whose orientation, angular-velocity or linear-acceleration covariance has -1 in element 0
  ("no estimate", per the message definition) is disregarded and counted (``rejected``);
- ``mru/odom`` (nav_msgs/Odometry): the MRU point's heave and sway, i.e. its displacement
  from its rest position (pose position y, z) and their rates (twist linear y, z, in the
  message's child frame as nav_msgs/Odometry defines it: rotated back by the pose's roll;
  a driver that leaves the orientation at identity gives them in ``world``), with the same
  stamps as the IMU samples.

Everything is in REP-103 (x forward, y to port, z up) whatever the davit's side: the
output is the CoG motion in the ship's frame, and the nodes that read it mirror it for a
starboard davit (their ``launch_side``), so this node has no side of its own.

Outputs (SENSOR QoS, as ``fpso_motion``): ``fpso/odom`` and ``fpso/accel`` of the CoG
(docs/ros_interface.md), one MRU sample late (the roll acceleration is a central difference).
Parameters: ``lever_arm_y_m``, ``lever_arm_z_m`` (MRU position from the CoG in body
coordinates, m; y to port), ``cog_z_m`` (CoG height above the still waterline, config/fpso.yaml by
default), ``max_gap_s``; the safety settings, read-only at run time: ``future_tolerance_s``
and ``frozen_after_s``. A ``sea_state`` for the advisor and the dynamics must then come from
elsewhere (a wave radar, or their parameters with ``sea_state_input: parameters``).

Faults (the core's rules, :mod:`rescue_craft_sim.vessel.mru`), each counted and logged with its
reason (at most every 5 s per cause): an orientation that is not a unit quaternion; a
sample stamped more than ``future_tolerance_s`` ahead of this node's clock (dropped, the
stream goes on); a frozen MRU (one stream's values bit-identical for ``frozen_after_s`` of
stamps): nothing is published, so the advisor goes STALE, until the values move again
(logged when it starts and ends).
"""
from __future__ import annotations

import sys
import time
from typing import Any, Dict, Optional, Sequence

from geometry_msgs.msg import AccelStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu

from rescue_craft_sim.settings.freshness import FUTURE_TOLERANCE_S, MAX_FUTURE_TOLERANCE_S
from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
from rescue_craft_sim.vessel.mru import FROZEN_AFTER_S, MruToFpso
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.runtime import ParamSpec, ValidatedParameters, in_range, run_node

NAME = 'mru_adapter'
INPUT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=qos.SENSOR_DEPTH,
                       reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE)

PARAMETERS = (
    ParamSpec('lever_arm_y_m', 0.0, 'm, MRU position from the CoG, body y (to port, REP-103)', in_range(-500.0, 500.0)),
    ParamSpec('lever_arm_z_m', 0.0, 'm, MRU position from the CoG, body z (up)', in_range(-500.0, 500.0)),
    ParamSpec('cog_z_m', float(load_fpso_geometry().cog_z_m), 'm, CoG height above the still waterline',
              in_range(-100.0, 100.0)),
    ParamSpec('max_gap_s', 1.0, 's, a longer gap between MRU samples restarts the roll-rate difference',
              in_range(0.001, 60.0)),
    ParamSpec('future_tolerance_s', FUTURE_TOLERANCE_S, 's, a sample stamped further ahead of this node\'s '
              'clock is dropped', in_range(0.0, MAX_FUTURE_TOLERANCE_S), read_only=True,
              minimum=0.0, maximum=MAX_FUTURE_TOLERANCE_S),
    ParamSpec('frozen_after_s', FROZEN_AFTER_S, 's of stamps with bit-identical values after which the '
              'MRU counts as frozen (nothing published)', in_range(0.1, 10.0), read_only=True,
              minimum=0.1, maximum=10.0),
)
CORE_PARAMETERS = ('lever_arm_y_m', 'lever_arm_z_m', 'max_gap_s', 'future_tolerance_s', 'frozen_after_s')
REJECTION_LOG_PERIOD_S = 5.0   # a rejection cause is logged at most this often (steady s)


class MruAdapterNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._core: Optional[MruToFpso] = None
        self._logged_at: Dict[str, float] = {}    # rejection cause -> when last logged (steady s)
        self._was_frozen: Optional[str] = None
        self.params = ValidatedParameters(self, PARAMETERS, self._apply)
        self._pub_odom = self.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        self._pub_accel = self.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        self.create_subscription(Imu, 'mru/imu', self._on_imu, INPUT_QOS)
        self.create_subscription(Odometry, 'mru/odom', self._on_odom, INPUT_QOS)

    def _apply(self, values: Dict[str, Any], changed: set) -> None:
        if changed & set(CORE_PARAMETERS):
            self._core = MruToFpso((values['lever_arm_y_m'], values['lever_arm_z_m']), values['max_gap_s'],
                                   future_tolerance_s=values['future_tolerance_s'],
                                   frozen_after_s=values['frozen_after_s'])

    def _converter(self) -> MruToFpso:
        assert self._core is not None   # made by the first parameter callback
        return self._core

    def _on_imu(self, msg: Imu) -> None:
        missing = [name for name in ('orientation', 'angular_velocity', 'linear_acceleration')
                   if conversions.covariance_unavailable(getattr(msg, f'{name}_covariance'))]
        if missing:   # the CoG motion needs all three estimates
            self._converter().rejected['no_estimate'] += 1
            self.get_logger().warning(f'mru/imu sample ignored: no {", ".join(missing)} estimate '
                                      '(covariance element 0 is -1)', throttle_duration_sec=5.0)
            return
        o = msg.orientation
        f = msg.linear_acceleration
        core = self._converter()
        rejected = sum(core.rejected.values())
        self._emit(core.push_imu_orientation(conversions.stamp_to_ns(msg.header.stamp), (o.x, o.y, o.z, o.w),
                                             msg.angular_velocity.x, (f.y, f.z), self._now_ns()), 'mru/imu',
                   rejected)

    def _on_odom(self, msg: Odometry) -> None:
        p = msg.pose.pose.position
        v_y, v_z, _rate = conversions.planar_twist(msg)   # the twist is in the child frame
        core = self._converter()
        rejected = sum(core.rejected.values())
        self._emit(core.push_heave_sway(conversions.stamp_to_ns(msg.header.stamp), (p.y, p.z), (v_y, v_z),
                                        self._now_ns()), 'mru/odom', rejected)

    def _now_ns(self) -> Optional[int]:
        """This node's clock (None under sim time before the first /clock: nothing to compare)."""
        now_ns = self.get_clock().now().nanoseconds
        return now_ns if now_ns > 0 else None

    def _report(self, topic: str, rejected_before: int) -> None:
        """Log a rejection by the core (each cause at most every REJECTION_LOG_PERIOD_S) and
        the start and end of a frozen spell."""
        core = self._converter()
        if core.frozen != self._was_frozen:
            if core.frozen is not None:
                self.get_logger().warning(f'MRU stale, nothing published: {core.frozen}')
            else:
                self.get_logger().info('MRU values move again: publishing')
            self._was_frozen = core.frozen
        if sum(core.rejected.values()) > rejected_before and core.last_cause != 'frozen':
            cause = core.last_cause or ''
            now = time.monotonic()
            if now - self._logged_at.get(cause, -float('inf')) >= REJECTION_LOG_PERIOD_S:
                self._logged_at[cause] = now
                self.get_logger().warning(f'{topic} sample rejected: {core.last_rejection} '
                                          f'({core.rejected[cause]} so far)')

    def _emit(self, sample: Any, topic: str, rejected_before: int) -> None:
        self._report(topic, rejected_before)
        if sample is None:
            return
        odom, accel = conversions.fpso_motion_to_messages(sample.t_ns, sample.displacement, sample.velocity,
                                                          sample.acceleration, self.params['cog_z_m'])
        self._pub_odom.publish(odom)
        self._pub_accel.publish(accel)


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(MruAdapterNode, args)


if __name__ == '__main__':
    sys.exit(main())
