"""The live lift window over real DDS (ROS_DOMAIN_ID 213): a ``launch_window`` node with
``operation: recovery`` on simulated time publishes "haul in ..." on ``lift_window`` (not on
``launch_window``), then STALE when the radar stops, and STALE last on shutdown. Its searches
run at the launch's follow-ups' priority (below the launch window's).

The node runs in this process (its worker process searches); a probe drives ``/clock`` and
sends the radar scans of test_live_lift_window.py's short radar (sea state 3, r_min 20 m,
R 800 m, a scan a second, 60 s fit history), each scan after the node's clock reached its
stamp and the next once the node took the last (a paced trace: nothing is dropped or timed).
The history fills faster than real time; then simulated time runs at a fifth of real time
(a scan every 5 s of wall time keeps the radar fresh on the steady clock too), so a search of
several wall seconds on a loaded machine (its worker at a lower priority) ends before its best
haul-in has passed by the 5 s grace (which would make the window STALE at once). One ensemble
run per candidate: the search is the test's cost.
"""
from __future__ import annotations

import json
import os
from typing import Any, List

from trace_session import WindowProbe, node_session, paced_until, sim_time_argv, spin_until, wait_matched

DOMAIN_ID = 213
PARAMETERS = {'seed': 5, 'period_s': 2.0, 'horizon_s': 5.0, 'ensemble_runs': 1, 'ensemble_candidates': 0,
              'history_s': 60.0, 'sea_state_input': 'parameters', 'operation': 'recovery'}
RADAR = {'scan_period_s': 1.0, 'r_min_m': 20.0, 'range_m': 800.0}
FULL_HISTORY_S = 61          # scans 1..61 s: a 60 s history at one a second
SLOW_PACE_S = 5.0            # wall s per simulated s once the history is full (< radar_stale_after_s 7.5 s)


def test_lift_window_on_its_own_topic_then_stale_when_the_radar_stops_and_on_shutdown(monkeypatch):
    argv = sim_time_argv('launch_window', {'sea_state': '"3"', **PARAMETERS})
    with node_session(monkeypatch, DOMAIN_ID, argv) as rclpy:
        from diagnostic_msgs.msg import DiagnosticStatus

        from rescue_craft_sim.live.message_fields import status_fields
        from rescue_craft_sim.ros import qos
        from rescue_craft_sim.sea.sea_states import sea_state_by_number
        from rescue_craft_sim.sea.wave_radar import WaveRadar, load_radar_settings
        from rescue_craft_sim.sea.waves import load_wave_settings, realise_waves

        radar = WaveRadar(realise_waves(sea_state_by_number('3'), 5, load_wave_settings()),
                          load_radar_settings(overrides=RADAR), seed=5)
        lift: List[Any] = []
        launch: List[Any] = []

        def subscribe(probe: Any) -> None:
            probe.create_subscription(DiagnosticStatus, 'lift_window',
                                      lambda m: lift.append(status_fields(m, 'launch_window')), qos.LATCHED)
            probe.create_subscription(DiagnosticStatus, 'launch_window', launch.append, qos.LATCHED)

        session = WindowProbe(rclpy, 'lift_window_probe', radar, subscribe)
        node, executor, set_clock, send_scan = session.node, session.executor, session.set_clock, session.send_scan
        try:
            from rescue_craft_sim.ros.prediction_worker import FOLLOW_UP_NICENESS
            worker_pid = node._searches.pool._pid.result(timeout=120)
            own = os.getpriority(os.PRIO_PROCESS, 0)
            assert os.getpriority(os.PRIO_PROCESS, worker_pid) == min(19, own + FOLLOW_UP_NICENESS)
            wait_matched(executor, (session.clock_pub, session.scan_pub))

            for k in range(1, FULL_HISTORY_S + 1):
                send_scan(k)
            assert node.core.planner.accepted == FULL_HISTORY_S        # none refused
            k = paced_until(executor, lambda: any(level != 'STALE' for level, _m, _v in lift), send_scan,
                            FULL_HISTORY_S, SLOW_PACE_S, 'a lift window')
            # STALE while the history filled, then the lift window: its own words and values
            assert lift[0][0] == 'STALE'
            level, message, values = next(item for item in lift if item[0] != 'STALE')
            assert message.startswith(('haul in now', 'haul in in', 'no lift window in the next')), message
            assert values['operation'] == 'recovery' and values['source'] == 'radar'
            candidates = json.loads(values['candidates'])
            assert len(candidates) == 2 and all({'recontacts', 'snaps'} <= set(c) for c in candidates)
            assert not launch                                            # nothing on the launch window's topic
            # the radar stops (simulated time runs on): STALE on the stale radar input
            count = len(lift)
            t = float(k)
            while not any(item[0] == 'STALE' and 'radar input' in item[1] for item in lift[count:]):
                t += 0.5
                assert t < k + 30.0, 'no STALE after the radar stopped'
                set_clock(t)
                for _ in range(5):
                    executor.spin_once(timeout_sec=0.01)
            count = len(lift)
            node.close()                                                 # STALE last on shutdown
            spin_until(executor, lambda: len(lift) > count, 'the STALE of the shutdown')
            assert lift[-1][0] == 'STALE' and lift[-1][2]['operation'] == 'recovery'
        finally:
            session.close()                                              # stops its worker process
