"""One set of rules for launch_window: the same radar trace fed to its core in process and to
the live node over DDS (ROS_DOMAIN_ID 122) gives the same launch_window messages.

A short radar (sea state 3, r_min 20 m, R 400 m, a scan every 0.5 s) and a 20 s fit history
(test_nodes_launch_window_contract.py's), scans for 36 s, then none. Fed to
:class:`rescue_craft_sim.live.window.WindowCore` (its timers on a ManualClock, searches
inline) and, at the same offsets on wall time, to a ``LaunchWindowNode`` (its timers, its
worker process). Compared: the sequence of messages, STALE reasons with their numbers
blanked and each window as one item (its figures rest on the moment its search ran: the
node's search timer has a phase of its own, up to one 2 s period off) up to the first
window, the final STALE, the keys and source
of the first window, and the times: the first window within one search period before and
one period plus 15 s of search (a worker on a loaded machine) after the core's (a search
that outlasts the time to its own best start gives STALE, "best start has passed", not that
window: the node's first outcome may be that); the STALE
of the stopped radar within 1 s (a 0.5 s check period on the node's own phase, plus
delivery and executor latency). Between the first window and the last STALE a window may
age past its best start before the next is out, as the searches' moments fall.
"""
from __future__ import annotations

import re
import time
from typing import Any, Dict, List, Tuple

from trace_session import distinct, node_session, play, run_core_trace, wait_matched
from rescue_craft_sim.live.clock import ManualClock
from rescue_craft_sim.live.window import WindowCore, load_window_node_settings
from rescue_craft_sim.sea.sea_states import sea_state_by_number

DOMAIN_ID = 122
PARAMETERS = {'seed': 5, 'period_s': 2.0, 'horizon_s': 5.0, 'ensemble_runs': 2, 'ensemble_candidates': 0,
              'history_s': 20.0, 'sea_state_input': 'parameters'}
SEA = '3'
RADAR = {'scan_period_s': 0.5, 'r_min_m': 20.0, 'range_m': 400.0}
SCANS_UNTIL_S = 36.0   # the first window comes at 22 s; a node's search may take 10 s more
END_S = 46.0
PERIOD_S = PARAMETERS['period_s']
SEARCH_BUDGET_S = 15.0
STALE_TOLERANCE_S = 1.0

Seen = Tuple[float, str, str, Dict[str, str]]   # time, level, message shape, values


def scans() -> List[Tuple[float, str, Any]]:
    from rescue_craft_sim.sea.wave_radar import WaveRadar, load_radar_settings
    from rescue_craft_sim.sea.waves import load_wave_settings, realise_waves
    radar = WaveRadar(realise_waves(sea_state_by_number(SEA), PARAMETERS['seed'], load_wave_settings()),
                      load_radar_settings(overrides=RADAR), seed=PARAMETERS['seed'])
    period = RADAR['scan_period_s']
    return [(k * period, 'scan', radar.scan(k)) for k in range(1, int(SCANS_UNTIL_S / period) + 1)]


def shape(t_s: float, level: str, message: str, values: Dict[str, str]) -> Seen:
    if level == 'STALE':
        return (t_s, level, re.sub(r'-?\d+(\.\d+)?', '#', message), values)
    return (t_s, 'window', '', values)   # the search's figures: when it ran (module doc)


def run_core() -> List[Seen]:
    from rescue_craft_sim.live.message_fields import status_fields
    from rescue_craft_sim.ros import conversions
    clock = ManualClock()
    core = WindowCore(load_window_node_settings(PARAMETERS), sea_state_by_number(SEA), clock)
    seen: List[Seen] = []

    def take(step: Any) -> None:
        for output in step.outputs if step is not None else ():
            if not output.heartbeat:
                seen.append(shape(clock.now, *status_fields(conversions.window_to_status(output), 'launch_window')))
    take(core.on_start())
    run_core_trace(clock, core.timers(), scans(), END_S, lambda _kind, scan: core.on_scan(scan) and None, take)
    return seen


def run_node(monkeypatch) -> List[Seen]:
    argv = ['launch_window', '--ros-args', '-p', f'sea_state:="{SEA}"']
    for name, value in PARAMETERS.items():
        argv += ['-p', f'{name}:={value}']
    seen: List[Seen] = []
    with node_session(monkeypatch, DOMAIN_ID, argv) as rclpy:
        from diagnostic_msgs.msg import DiagnosticStatus
        from rclpy.executors import SingleThreadedExecutor
        from sensor_msgs.msg import PointCloud2

        from rescue_craft_sim.live.message_fields import status_fields
        from rescue_craft_sim.ros import conversions, qos
        from rescue_craft_sim.ros.nodes.launch_window import LaunchWindowNode
        probe = rclpy.create_node('window_trace_probe')
        t0 = [time.monotonic()]

        def on_window(msg: Any) -> None:
            level, message, values = status_fields(msg, 'launch_window')
            if 'heartbeat_s' not in values:
                seen.append(shape(time.monotonic() - t0[0], level, message, values))
        probe.create_subscription(DiagnosticStatus, 'launch_window', on_window, qos.LATCHED)
        pub = probe.create_publisher(PointCloud2, 'wave_radar/scan', qos.SENSOR)
        executor = SingleThreadedExecutor()
        executor.add_node(probe)
        node = LaunchWindowNode()
        executor.add_node(node)
        wait_matched(executor, (pub,))
        t0[0] = time.monotonic()
        ros0 = node.get_clock().now().nanoseconds * 1e-9

        def publish(offset_s: float, _kind: str, scan: Any) -> None:
            pub.publish(conversions.radar_scan_to_cloud(ros0 + offset_s, scan.range_m, scan.elevation_m))
        play(executor, scans(), END_S, publish, t0[0])
        node.close()
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        probe.destroy_node()
    return seen


def test_the_node_and_its_core_publish_the_same_launch_window_messages_for_one_trace(monkeypatch):
    core = distinct(run_core(), key=lambda item: item[1:3])
    node = distinct(run_node(monkeypatch), key=lambda item: item[1:3])
    kinds = [item[1:3] for item in core]
    # the rules: STALE while the history fills (the scans it lacks), a window, STALE once the radar stops
    assert any('not enough radar scans' in k[1] for k in kinds) and ('window', '') in kinds, kinds
    assert kinds[-1][0] == 'STALE' and kinds.index(('window', '')) < len(kinds) - 1, kinds
    # message for message until the first search's outcome: a window, or (the node's search
    # took longer than the time to its best start, as on a loaded machine) STALE because that
    # best start has passed, never a window already past; then a window may age past its best
    # start before the next is out (which one is out rests on when each search ran); the same
    # STALE last
    node_kinds = [item[1:3] for item in node]
    first_search = next((i for i, k in enumerate(node_kinds) if k == ('window', '') or 'has passed' in k[1]),
                        len(node_kinds))
    until_window = kinds[:kinds.index(('window', ''))]
    assert node_kinds[:first_search] == until_window, (node_kinds, kinds)
    assert node[-1][1:3] == core[-1][1:3] and 'radar input' in core[-1][2], (node[-3:], core[-3:])
    first_core = next(item for item in core if item[1] == 'window')
    first_node = next(item for item in node if item[1] == 'window')
    assert first_core[0] - PERIOD_S <= first_node[0] <= first_core[0] + PERIOD_S + SEARCH_BUDGET_S
    assert set(first_node[3]) == set(first_core[3]) and first_node[3]['source'] == first_core[3]['source'] == 'radar'
    assert abs(node[-1][0] - core[-1][0]) < STALE_TOLERANCE_S, (node[-1][:3], core[-1][:3])

