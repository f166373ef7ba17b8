"""launch_window reports each finished search on /diagnostics: the newest radar scan it
rested on (the radar-to-window latency is measured from it, scripts/bench_window.py
--graph), the search's wall time, and whether it changed the window message.

ROS_DOMAIN_ID 182 (this module). The short radar and 20 s history of
test_nodes_launch_window.py, so that a window comes after ~20 s.
"""
from __future__ import annotations

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from sensor_msgs.msg import PointCloud2  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 182
SCAN_PERIOD_S = 0.5
RADAR = {'sea_state': '3', 'seed': 5, 'scan_period_s': SCAN_PERIOD_S, 'r_min_m': 20.0, 'range_m': 400.0}


def test_each_search_names_the_newest_scan_it_used_and_whether_it_changed_the_window():
    with GraphUnderTest(DOMAIN_ID) as graph:
        graph.start('wave_radar', RADAR)
        graph.start('launch_window', {'sea_state': '3', 'seed': 5, 'period_s': 2.0, 'horizon_s': 5.0,
                                      'ensemble_runs': 2, 'ensemble_candidates': 0, 'history_s': 20.0})
        scans = graph.collect(PointCloud2, 'wave_radar/scan', qos.SENSOR)
        windows = graph.collect(DiagnosticStatus, 'launch_window', qos.LATCHED)
        reports = []
        graph.node.create_subscription(DiagnosticArray, '/diagnostics', lambda m: reports.extend(
            conversions.values_dict(s) | {'_ok': s.level == DiagnosticStatus.OK}
            for s in m.status if s.name == 'launch_window/search'), qos.DIAGNOSTICS)
        graph.spin_until(lambda: len(reports) >= 3 and any(m.level != DiagnosticStatus.STALE for m in windows),
                         90.0, 'three searches and a window')
    scan_stamps = {conversions.stamp_to_ns(m.header.stamp) for m in scans}
    for report in reports:
        assert report['_ok'] and report['source'] == 'radar'
        stamp_s, scan_s = float(report['stamp_s']), float(report['radar_scan_stamp_s'])
        # a scan the radar published, the newest the node held when the search started:
        # not after it, and at most one scan period (plus delivery) before it
        assert round(scan_s * 1e9) in scan_stamps
        assert 0.0 <= stamp_s - scan_s < 2 * SCAN_PERIOD_S
        assert float(report['search_wall_s']) > 0.0
        assert len(report['stamp_s'].split('.')[1]) == 6     # microseconds, not 6 digits of ~1.8e9 s
    assert [int(r['searches']) for r in reports] == list(range(1, len(reports) + 1))
    changed = [r for r in reports if r['published'] == 'True']
    assert changed, 'the first window is a change of the window message'
    assert len(changed) <= len(windows)
