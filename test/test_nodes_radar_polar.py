"""A launch window from polar radar scans over real DDS (ROS_DOMAIN_ID 204; MODEL.md §12.6).

The ``wave_radar`` and ``launch_window`` nodes run in this process on simulated time, both
given a short-crested sea from 60° (``direction_deg: 60``, ``spreading_n: 4``): the radar
publishes polar scans (its ``scan: auto`` resolved for that sea), the window node decodes
them, holds them and, once they span its fit history, searches with the directional fit in
its worker process. A probe drives ``/clock`` one second at a time, the next once the window
node took the radar's scan (a paced trace: nothing is dropped or timed). The short radar of
the lift window's test (sea state 3, r_min 20 m, R 800 m, a scan a second) with a 30 s fit
history; then a fifth of real time, as there, so a search of a few wall seconds ends before
its best start passed. One ensemble run per candidate: the search is the test's cost.

The fit and search time in the node (``launch_window/search`` on /diagnostics: ``fit_wall_s``,
``search_wall_s``) is printed, not asserted.
"""
from __future__ import annotations

from typing import Any, Dict, List

from trace_session import node_session, paced_until, spin_until, wait_matched

DOMAIN_ID = 204
SHARED = {'sea_state': '"3"', 'seed': 5, 'direction_deg': 60.0, 'spreading_n': 4.0, 'use_sim_time': 'true'}
RADAR = {'scan_period_s': 1.0, 'r_min_m': 20.0, 'range_m': 800.0}
WINDOW = {'period_s': 2.0, 'horizon_s': 5.0, 'ensemble_runs': 1, 'ensemble_candidates': 0, 'history_s': 30.0,
          'sea_state_input': 'parameters'}
FULL_HISTORY_S = 31          # scans 1..31 s: a 30 s history at one a second
SLOW_PACE_S = 5.0            # wall s per simulated s once the history is full (< radar_stale_after_s 7.5 s)


def test_a_window_from_the_radar_nodes_polar_scans(monkeypatch):
    argv = ['radar_polar', '--ros-args']
    for name, value in SHARED.items():
        argv += ['-p', f'{name}:={value}']
    for node, values in (('wave_radar', RADAR), ('launch_window', WINDOW)):
        for name, value in values.items():
            argv += ['-p', f'{node}:{name}:={value}']
    with node_session(monkeypatch, DOMAIN_ID, argv) as rclpy:
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
        from rclpy.executors import SingleThreadedExecutor
        from rosgraph_msgs.msg import Clock

        from rescue_craft_sim.live.message_fields import status_fields, values_dict
        from rescue_craft_sim.ros import qos
        from rescue_craft_sim.ros.nodes.launch_window import LaunchWindowNode
        from rescue_craft_sim.ros.nodes.wave_radar import WaveRadarNode
        from rescue_craft_sim.sea.wave_radar import PolarScan

        probe = rclpy.create_node('radar_polar_probe')
        windows: List[Any] = []
        reports: List[Dict[str, str]] = []
        probe.create_subscription(DiagnosticStatus, 'launch_window',
                                  lambda m: windows.append(status_fields(m, 'launch_window')), qos.LATCHED)
        probe.create_subscription(DiagnosticArray, '/diagnostics', lambda m: reports.extend(
            values_dict(s) for s in m.status if s.name.endswith('launch_window/search')), qos.DIAGNOSTICS)
        clock_pub = probe.create_publisher(Clock, '/clock', 10)
        executor = SingleThreadedExecutor()
        executor.add_node(probe)
        radar, node = WaveRadarNode(), LaunchWindowNode()
        executor.add_node(radar)
        executor.add_node(node)
        planner = lambda: node.core.planner   # noqa: E731 - a parameter change makes a new one
        try:
            wait_matched(executor, (clock_pub,))
            spin_until(executor, lambda: radar.count_subscribers('wave_radar/scan') >= 1, 'the scan subscriber')

            def advance(k: int) -> None:
                """The clock to k s: the radar publishes scan k, the window node takes it."""
                msg = Clock()
                msg.clock.sec = k
                taken = planner().accepted + sum(planner().rejected.values())
                clock_pub.publish(msg)
                spin_until(executor, lambda: planner().accepted + sum(planner().rejected.values()) > taken,
                           f'scan {k} taken')

            for k in range(1, FULL_HISTORY_S + 1):
                advance(k)
            held = planner().scans
            assert planner().accepted == FULL_HISTORY_S and not sum(planner().rejected.values())   # none refused
            assert all(isinstance(s, PolarScan) for s in held) and held[-1].elevation_m.shape == (61, 105)
            assert held[-1].centre_deg == 60.0 and planner().radar_settings.sector_half_width_deg == 60.0
            paced_until(executor, lambda: any(level != 'STALE' for level, _m, _v in windows), advance,
                        FULL_HISTORY_S, SLOW_PACE_S, 'a window')
            spin_until(executor, lambda: any(r.get('published') == 'True' for r in reports), 'the search report')
            assert windows[0][0] == 'STALE'                             # while the history filled
            level, message, values = next(item for item in windows if item[0] != 'STALE')
            assert message.startswith(('launch now', 'wait', 'no window in the next')), message
            assert values['source'] == 'radar' and float(values['predictable_s']) > 0.0
            report = next(r for r in reports if r.get('published') == 'True')
            assert 'fit_wall_s' in report
            print(f'\npolar scans 61 x 105 cells, directional fit, 30 s history: window {level} "{message}"; '
                  f'in the node: fit {report["fit_wall_s"]} s, fit + search {report["search_wall_s"]} s (wall)')
        finally:
            if not node.core.closing:
                node.close()                                             # stops its worker process
            executor.shutdown(timeout_sec=1.0)
            for each in (node, radar, probe):
                each.destroy_node()
