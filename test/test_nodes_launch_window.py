"""wave_radar + launch_window over real DDS: a window from the radar, then STALE when the
radar stops (MODEL.md §11; ARCHITECTURE.md fail safe).

ROS_DOMAIN_ID 48 (this module). A short radar (r_min 20 m, R 400 m, a scan every 0.5 s) so
that "now" is inside the predictable zone after ~8 s instead of 120 s.
"""
from __future__ import annotations

import json

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from rescue_craft_sim.nodes import conversions, qos  # noqa: E402
from rescue_craft_sim.nodes.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 48
RADAR = {'sea_state': '3', 'seed': 5, 'scan_period_s': 0.5, 'r_min_m': 20.0, 'range_m': 400.0}


def test_window_from_radar_scans_then_stale_when_the_radar_stops():
    with GraphUnderTest(DOMAIN_ID) as graph:
        radar = graph.start('wave_radar', RADAR)
        graph.start('launch_window', {'sea_state': '3', 'seed': 5, 'period_s': 2.0, 'horizon_s': 5.0,
                                      'ensemble_runs': 2, 'ensemble_candidates': 0})
        windows = graph.collect(DiagnosticStatus, 'launch_window', qos.LATCHED)
        graph.spin_until(lambda: any(m.level != DiagnosticStatus.STALE for m in windows), 60.0,
                         'a launch window that is not STALE')
        assert conversions.level_name(windows[0].level) == 'STALE'        # before any window
        good = next(m for m in windows if m.level != DiagnosticStatus.STALE)
        values = conversions.values_dict(good)
        for key in ('best_start_in_s', 'best_start_s', 'p_exceed_best', 'p_exceed_now',
                    'predictable_s', 'source', 'candidates'):
            assert key in values
        assert values['source'] == 'radar' and float(values['predictable_s']) > 0.0
        assert len(json.loads(values['candidates'])) == 2
        assert good.message.startswith(('launch now', 'wait', 'no window'))
        graph.supervisor.stop(radar)
        count = len(windows)
        graph.spin_until(lambda: any(m.level == DiagnosticStatus.STALE for m in windows[count:]), 20.0,
                         'STALE after the radar stopped')
        stale = next(m for m in windows[count:] if m.level == DiagnosticStatus.STALE)
        assert 'STALE' in stale.message
