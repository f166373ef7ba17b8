"""wave_radar + launch_window over real DDS: a window from the radar, then STALE when the
radar stops (MODEL.md §11; ARCHITECTURE.md fail safe).

ROS_DOMAIN_ID 48 and 130 (this module). A short radar (r_min 20 m, R 400 m, a scan every
0.5 s) and a 20 s fit history (> the 10 s hang + 1 s + r_min / c_g,min), so that "now" is inside
the predictable zone after ~20 s instead of 120 s.
"""
from __future__ import annotations

import json
import re

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 48
EARLY_DOMAIN_ID = 130
RADAR = {'sea_state': '3', 'seed': 5, 'scan_period_s': 0.5, 'r_min_m': 20.0, 'range_m': 400.0}


def test_window_from_radar_scans_then_stale_when_the_radar_stops():
    with GraphUnderTest(DOMAIN_ID) as graph:
        radar = graph.start('wave_radar', RADAR)
        graph.start('launch_window', {'sea_state': '3', 'seed': 5, 'period_s': 2.0, 'horizon_s': 5.0,
                                      'ensemble_runs': 2, 'ensemble_candidates': 0, 'history_s': 20.0})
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
