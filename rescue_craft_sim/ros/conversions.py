"""The one place where ROS messages meet the core (every node converts through here).

One module per message family, re-exported here so a node imports one name:

- :mod:`.motion_messages`: stamps, Odometry / AccelStamped / WrenchStamped / Imu;
- :mod:`.diagnostic_messages`: levels, advisories, limit criteria and summaries, sea state;
- :mod:`.string_messages`: launch phase and events;
- :mod:`.radar_messages`: wave-radar scans (PointCloud2).

Reading messages (stamps, FPSO motion, levels, advisories, the sea state) is the pure
core's :mod:`rescue_craft_sim.live.message_fields` (it takes rclpy and rosbags messages alike,
so the replay harness decodes bags with it too); its names are re-exported here as well.
"""
from __future__ import annotations

from typing import List, Tuple

from rescue_craft_sim.live.message_fields import (LEVEL_ALIASES, SEA_STATE_KEYS, ConversionError,  # noqa: F401
                                                  StatusReading, entry_window, level_name, planar_twist, read_status,
                                                  roll_from_quaternion, several_writers, stamp_to_ns, stamp_to_s,
                                                  status_to_sea_state, values_dict)
from rescue_craft_sim.live.message_fields import fpso_motion as messages_to_fpso_motion  # noqa: F401
from rescue_craft_sim.live.message_fields import status_fields as status_to_advisory_fields  # noqa: F401
from rescue_craft_sim.live.stages import CraftOutput, DynamicsOutput, EventOutput, PhaseOutput
from rescue_craft_sim.ros.diagnostic_messages import (LEVEL_BYTES, advisory_to_status,  # noqa: F401
                                                      criterion_to_status, diagnostic_array, diagnostic_status,
                                                      format_value, key_values, level_bytes, limit_summary_to_array,
                                                      optional_float, sea_state_to_status, window_to_status)
from rescue_craft_sim.ros.motion_messages import (WORLD_FRAME, Vector3, accel_to_yz, as_stamp,  # noqa: F401
                              covariance_unavailable, craft_imu_message, craft_output_to_messages,
                              craft_sample_to_messages, fpso_motion_to_messages, imu_to_core, ns_to_stamp,
                              planar_state_to_messages, roll_quaternion, s_to_stamp, tension_wrench_message,
                              wrench_to_tension)
from rescue_craft_sim.ros.radar_messages import (POLAR_FIELDS, RADAR_FIELDS, cloud_to_radar_scan,  # noqa: F401
                                                polar_scan_to_cloud, radar_cloud_scan, radar_scan_to_cloud)
from rescue_craft_sim.ros.string_messages import event_message, string_message  # noqa: F401
from rescue_craft_sim.settings import topics


def dynamics_output_messages(output: DynamicsOutput, launch_side: str = 'port') -> List[Tuple[str, object]]:
    """(topic, message) pairs a launch_dynamics output is published as, in order (craft
    messages mirrored onto REP-103 for ``launch_side``)."""
    if isinstance(output, CraftOutput):
        odom, accel, imu, wrench = craft_output_to_messages(output, launch_side=launch_side)
        # craft/accel first: the latency the benchmark measures ends there
        return list(zip(topics.CRAFT_TOPICS, (accel, odom, imu, wrench)))
    if isinstance(output, EventOutput):
        return [(topics.LAUNCH_EVENTS, event_message(output.t_s, output.kind, output.detail))]
    if isinstance(output, PhaseOutput):
        return [(topics.LAUNCH_PHASE, string_message(output.phase))]
    raise TypeError(f'not a launch_dynamics output: {type(output).__name__}')


def harness_output_message(output, launch_side: str = 'port') -> object:
    """The message a node publishes for one :class:`rescue_craft_sim.bags.replay_harness.HarnessOutput`
    (the harness itself stays free of message packages); ``launch_side`` as the bag's."""
    payload = output.payload
    if output.topic == topics.ADVISORY:
        return advisory_to_status(payload, 'launch_advisor', payload.values.get('design', ''))
    if output.topic == topics.LEE_ADVICE:   # as launch_advisor names and tags its lee advice
        return advisory_to_status(payload, 'launch_advisor/lee', payload.values.get('davits', ''))
    if output.topic == topics.LIMIT_STATUS:
        return limit_summary_to_array(payload, 'limit_monitor')
    if output.topic in (topics.LAUNCH_WINDOW, topics.LIFT_WINDOW):   # the graph names the lift's node lift_window
        return window_to_status(payload, output.topic)
    for topic, message in dynamics_output_messages(payload, launch_side):
        if topic == output.topic:
            return message
    raise ValueError(f'{output.topic}: not a harness output topic')
