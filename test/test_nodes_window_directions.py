"""A launch_window node takes the sea's directions from topics over real DDS (ROS_DOMAIN_ID 223).

With ``wave_direction_input: topic`` (and ``direction_deg: 60`` in its parameters, never used)
the node is STALE naming the missing FPSO heading while the radar history fills, never a window
on the parameters' direction; once a stand-in gyro (``fpso/heading``, 0°) and wave radar
(``wave_direction``: the sea from 270° true) speak it searches on their relative direction, 90°
for a port davit (the radar's beam sea), and publishes a window.

The node runs in this process (its worker process searches) on simulated time; a probe drives
``/clock`` and sends the short radar of test_window_directions.py (sea state 3, r_min 20 m,
R 400 m, a scan every 0.5 s, a 20 s fit history), each scan once the node's clock reached its
stamp and the next once the node took the last (a paced trace: nothing dropped or timed). The
history fills faster than real time; then a scan every wall second, so that a search of a few
wall seconds on a loaded machine ends before its best start has passed. One ensemble run per
candidate: the search is the test's cost.
"""
from __future__ import annotations

import math
from typing import Any, List

from trace_session import WindowProbe, node_session, paced_until, sim_time_argv, spin_until, wait_matched

DOMAIN_ID = 223
PARAMETERS = {'sea_state': '"3"', 'seed': 5, 'period_s': 2.0, 'horizon_s': 5.0, 'ensemble_runs': 1,
              'ensemble_candidates': 0, 'history_s': 20.0, 'sea_state_input': 'parameters',
              'wave_direction_input': 'topic', 'direction_deg': 60.0, 'launch_side': 'port'}
RADAR = {'scan_period_s': 0.5, 'r_min_m': 20.0, 'range_m': 400.0}
FULL_HISTORY = 41            # scans 1..41 at 0.5 s: a 20 s history
PACE_S = 1.0                 # wall s per scan once the history is full (< radar_stale_after_s, heading 5 s)


def test_stale_without_the_heading_then_a_window_on_the_topics_direction(monkeypatch):
    with node_session(monkeypatch, DOMAIN_ID, sim_time_argv('launch_window', PARAMETERS)) as rclpy:
        from diagnostic_msgs.msg import DiagnosticStatus
        from geometry_msgs.msg import QuaternionStamped, Vector3Stamped

        from rescue_craft_sim.live.message_fields import status_fields
        from rescue_craft_sim.ros import qos
        from rescue_craft_sim.ros.ship_sensor_messages import true_directions_message, true_heading_message
        from rescue_craft_sim.sea.sea_states import sea_state_by_number
        from rescue_craft_sim.sea.wave_radar import WaveRadar, load_radar_settings
        from rescue_craft_sim.sea.waves import load_wave_settings, realise_waves
        from rescue_craft_sim.settings import topics
        from rescue_craft_sim.vessel.ship_frame import relative_direction_deg

        radar = WaveRadar(realise_waves(sea_state_by_number('3'), 5, load_wave_settings()),
                          load_radar_settings(overrides=RADAR), seed=5)
        windows: List[Any] = []

        def subscribe(probe: Any) -> None:
            probe.create_subscription(DiagnosticStatus, 'launch_window',
                                      lambda m: windows.append(status_fields(m, 'launch_window')), qos.LATCHED)

        session = WindowProbe(rclpy, 'window_directions_probe', radar, subscribe)
        node, executor = session.node, session.executor
        gyro_pub = session.probe.create_publisher(QuaternionStamped, topics.FPSO_HEADING, qos.SENSOR)
        sea_pub = session.probe.create_publisher(Vector3Stamped, topics.WAVE_DIRECTION, qos.LATCHED)
        try:
            wait_matched(executor, (session.clock_pub, session.scan_pub, gyro_pub, sea_pub))
            for k in range(1, FULL_HISTORY + 1):
                session.send_scan(k)
            assert node.core.planner.accepted == FULL_HISTORY        # none refused
            spin_until(executor, lambda: windows and 'no FPSO heading on fpso/heading' in windows[-1][1],
                       'STALE naming the missing heading')
            assert windows[-1][1] == ('STALE: no FPSO heading on fpso/heading (wave_direction_input: topic): '
                                      'the relative wave direction is not known')
            assert all(level == 'STALE' for level, _m, _v in windows)   # never a window on the 60 deg
            assert node.core.planner.keeper.window is None

            session.on_scan = lambda t_s: gyro_pub.publish(true_heading_message(t_s, 0.0))   # the gyro: 0 deg
            sea_pub.publish(true_directions_message(node.core.clock.now_s(), 270.0, math.nan, math.nan))
            paced_until(executor, lambda: any(level != 'STALE' for level, _m, _v in windows), session.send_scan,
                        FULL_HISTORY, PACE_S, 'a launch window on the topics\' direction')
            level, message, values = next(item for item in windows if item[0] != 'STALE')
            assert message.startswith(('launch now', 'wait', 'no window')), message
            assert node.core.directions['direction_deg'] == relative_direction_deg(270.0, 0.0, 'port') == 90.0
            assert node.core.inputs_values()['wave_direction_refused_future_stamp'] == 0
        finally:
            session.close()
