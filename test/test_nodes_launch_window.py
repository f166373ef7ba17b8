"""wave_radar + launch_window over real DDS: before its history is full, launch_window says
which scans it lacks (MODEL.md §11; ARCHITECTURE.md fail safe). A window from the radar, then
STALE when the radar stops: test/test_nodes_launch_window_contract.py, on the graph its other
radar tests share.

ROS_DOMAIN_ID 130 (this module). A short radar (r_min 20 m, R 400 m, a scan every 0.5 s).
"""
from __future__ import annotations

import re

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

EARLY_DOMAIN_ID = 130
RADAR = {'sea_state': '3', 'seed': 5, 'scan_period_s': 0.5, 'r_min_m': 20.0, 'range_m': 400.0}


def test_an_early_search_is_stale_with_the_scans_it_lacks():
    # the default 120 s history with a scan every 0.5 s: 241 scans needed; the first window
    # messages say so (not a numpy error from a search on a few scans)
    with GraphUnderTest(EARLY_DOMAIN_ID) as graph:
        graph.start('wave_radar', RADAR)
        graph.start('launch_window', {'sea_state': '3', 'seed': 5, 'period_s': 1.0, 'horizon_s': 5.0,
                                      'ensemble_runs': 2, 'ensemble_candidates': 0})
        windows = graph.collect(DiagnosticStatus, 'launch_window', qos.LATCHED)
        graph.spin_until(lambda: any('not enough radar scans' in m.message for m in windows), 30.0,
                         'STALE: not enough radar scans')
        graph.spin_until(lambda: sum('not enough' in m.message for m in windows) >= 3, 10.0,
                         'the count of the scans held growing')
        early = [m for m in windows if 'not enough radar scans' in m.message]
        held = [int(re.search(r'have (\d+),', m.message).group(1)) for m in early]
        assert held == sorted(held) and held[-1] > held[0]
        assert all(m.level == DiagnosticStatus.STALE for m in windows)   # never a window meanwhile
        # the period is read from the scans' stamps: from the second scan on, 0.5 s
        assert all('need 241 for a 120 s history' in m.message for m, n in zip(early, held) if n >= 2)
        assert 'numpy' not in ' '.join(m.message for m in windows) and \
            'reshape' not in ' '.join(m.message for m in windows)
        assert conversions.values_dict(early[-1])['level'] == 'STALE'
