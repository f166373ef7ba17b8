"""launch_window's fail-safe contract over real DDS: the advisory's QoS (deadline, liveliness),
a 1 Hz heartbeat, a read-only check period, STALE on an orderly shutdown; each finished search
reported on /diagnostics (the newest radar scan it rested on, its wall time, whether it changed
the window message); malformed radar scans refused and counted while the node keeps running
and publishing windows; after a radar outage no window from the scans before it; a window from
the radar, then STALE when the radar stops (MODEL.md §11; ARCHITECTURE.md fail safe).

ROS_DOMAIN_ID 210 and 211 (this module). A short radar (r_min 20 m, R 400 m, a scan every
0.5 s) and a 20 s fit history (> the 10 s hang + 1 s + r_min / c_g,min), so that "now" is inside
the predictable zone and a window comes after ~20 s instead of 120 s.

The radar tests share one graph (domain 211, :func:`radar_graph`), started once for the module:
each waits for what it needs from the start of the graph (a fresh graph gives it the same), and
they run in this file's order, the one that reads every search report before the outage, the
one that stops the radar last. One start-up and first window instead of four (each ~20 s).
"""
from __future__ import annotations

import json
import os
import signal
from dataclasses import dataclass, field
from typing import Any, Dict, Iterator, List

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from rclpy.event_handler import SubscriptionEventCallbacks  # noqa: E402
from sensor_msgs.msg import PointCloud2  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.nodes.bag_recorder import offered_qos, subscription_qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402
from rescue_craft_sim.live.stages import WINDOW_SHUTDOWN_REASON  # noqa: E402

CONTRACT_DOMAIN_ID = 210
RADAR_DOMAIN_ID = 211
RADAR_STALE_AFTER_S = 7.5   # config/launch_window.yaml radar_stale_after_s
SCAN_PERIOD_S = 0.5
RADAR = {'sea_state': '3', 'seed': 5, 'scan_period_s': SCAN_PERIOD_S, 'r_min_m': 20.0, 'range_m': 400.0}
WINDOW = {'sea_state': '3', 'seed': 5, 'period_s': 2.0, 'horizon_s': 5.0, 'ensemble_runs': 2,
          'ensemble_candidates': 0, 'history_s': 20.0}


def level(message) -> str:
    return conversions.level_name(message.level)


def test_the_window_keeps_the_advisory_contract_and_publishes_stale_on_shutdown():
    with GraphUnderTest(CONTRACT_DOMAIN_ID) as graph:
        process = graph.start('launch_window', WINDOW)            # no radar: STALE all along
        missed = []
        events = SubscriptionEventCallbacks(deadline=lambda info: missed.append(info.total_count))
        windows = []
        graph.node.create_subscription(DiagnosticStatus, 'launch_window', windows.append, qos.window_qos(),
                                       event_callbacks=events)
        latched = graph.collect(DiagnosticStatus, 'launch_window', qos.LATCHED)   # the old readers still match
        graph.spin_until(lambda: windows and latched, 30.0, 'the latched window')
        (info,) = graph.node.get_publishers_info_by_topic('launch_window')
        offered = info.qos_profile
        assert offered.deadline.nanoseconds == int(qos.WINDOW_DEADLINE_S * 1e9)
        assert offered.liveliness_lease_duration.nanoseconds == int(qos.WINDOW_LEASE_S * 1e9)
        # the bag recorder subscribes reliable + transient-local and stores the offer as it is
        recorded = subscription_qos([offered])
        assert recorded.durability == qos.LATCHED.durability and recorded.reliability == qos.LATCHED.reliability
        stored = offered_qos(offered).deadline
        assert stored.sec * 1_000_000_000 + stored.nsec == int(qos.WINDOW_DEADLINE_S * 1e9)
        start = len(windows)
        graph.spin_for(4.5)
        beats = [m for m in windows[start:] if 'heartbeat_s' in conversions.values_dict(m)]
        assert len(beats) >= 3 and all(level(m) == 'STALE' for m in beats)
        stamps = [float(conversions.values_dict(m)['heartbeat_s']) for m in beats]
        assert all(0.5 < b - a < 1.6 for a, b in zip(stamps, stamps[1:]))
        assert not missed, 'the deadline holds while the node lives'
        (result,) = graph.set_parameters('launch_window', {'check_period_s': 0.9})   # a safety setting
        assert not result.successful and 'read-only at run time' in result.reason
        assert graph.get_parameters('launch_window', ['check_period_s']) == [0.5]
        assert graph.supervisor.stop(process) == 0
        graph.spin_until(lambda: windows[-1].message == WINDOW_SHUTDOWN_REASON, 10.0, 'STALE on shutdown')
        assert level(windows[-1]) == 'STALE'


def bad_clouds(now_s: float):
    ranges = 20.0 + 7.5 * np.arange(51)
    good = 0.3 * np.sin(0.05 * ranges)
    cloud = conversions.radar_scan_to_cloud
    short = cloud(now_s, ranges, good)
    short.data = bytes(short.data)[:-5]                         # not a multiple of 16 bytes
    huge = np.arange(1_000_000) * 0.5
    yield 'malformed', short
    yield 'ranges', cloud(now_s, ranges[::-1], good)            # reversed
    yield 'ranges', cloud(now_s, np.r_[np.nan, ranges[1:]], good)
    yield 'cells', cloud(now_s, ranges[:3], good[:3])
    yield 'malformed', cloud(now_s, huge, np.zeros(huge.size))  # a million points
    yield 'implausible', cloud(now_s, ranges, np.full(ranges.size, 1e6))
    yield 'future_stamp', cloud(now_s + 3600.0, ranges, good)
    yield 'too_old', cloud(now_s - 100.0, ranges, good)


@dataclass
class RadarGraph:
    """wave_radar + launch_window (RADAR, WINDOW) and what the probe received from their start."""
    graph: GraphUnderTest
    radar: Any
    window: Any
    scans: List[Any]
    windows: List[Any]           # the window QoS (deadline, liveliness): what a reader of the advisory gets
    latched: List[Any]           # reliable + transient local: from the first message on
    inputs: List[Dict[str, str]] = field(default_factory=list)     # launch_window/inputs
    searches: List[Dict[str, Any]] = field(default_factory=list)   # launch_window/search, '_ok': its level


@pytest.fixture(scope='module')
def radar_graph() -> Iterator[RadarGraph]:
    with GraphUnderTest(RADAR_DOMAIN_ID) as graph:
        radar = graph.start('wave_radar', RADAR)
        window = graph.start('launch_window', WINDOW)
        shared = RadarGraph(graph, radar, window, scans=graph.collect(PointCloud2, 'wave_radar/scan', qos.SENSOR),
                            windows=graph.collect(DiagnosticStatus, 'launch_window', qos.window_qos()),
                            latched=graph.collect(DiagnosticStatus, 'launch_window', qos.LATCHED))

        def on_diagnostics(message: DiagnosticArray) -> None:
            for status in message.status:
                if status.name == 'launch_window/inputs':
                    shared.inputs.append(conversions.values_dict(status))
                elif status.name == 'launch_window/search':
                    ok = status.level == DiagnosticStatus.OK
                    shared.searches.append(conversions.values_dict(status) | {'_ok': ok})
        graph.node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, qos.DIAGNOSTICS)
        yield shared


def test_each_search_names_the_newest_scan_it_used_and_whether_it_changed_the_window(radar_graph):
    # the first radar test: every search report so far, none of them from the outage below
    graph, windows = radar_graph.graph, radar_graph.latched
    graph.spin_until(lambda: len(radar_graph.searches) >= 3 and any(level(m) != 'STALE' for m in windows),
                     90.0, 'three searches and a window')
    reports, scans = list(radar_graph.searches), list(radar_graph.scans)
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


def test_malformed_scans_are_counted_and_the_node_keeps_publishing_windows(radar_graph):
    graph, windows, inputs = radar_graph.graph, radar_graph.windows, radar_graph.inputs
    intruder = graph.node.create_publisher(PointCloud2, 'wave_radar/scan', qos.SENSOR)
    graph.wait_for_publisher('launch_window')
    graph.spin_until(lambda: inputs and int(inputs[-1]['inputs_accepted']) > 0, 30.0, 'scans accepted')
    expected: Dict[str, int] = {}
    for cause, message in bad_clouds(graph.node.get_clock().now().nanoseconds * 1e-9):
        intruder.publish(message)
        expected[cause] = expected.get(cause, 0) + 1
        graph.spin_for(0.2)

    def counted() -> bool:
        return bool(inputs) and all(int(inputs[-1][f'rejected_{cause}']) >= n for cause, n in expected.items())
    graph.spin_until(counted, 30.0, f'the refused scans counted: {expected}')
    assert inputs[-1]['last_rejection'].startswith('wave radar scan:')
    count = len(windows)
    graph.spin_until(lambda: any(level(m) != 'STALE' for m in windows[count:]), 90.0,
                     'a window after the malformed scans')
    assert radar_graph.window.running()
    assert float(conversions.values_dict(windows[-1])['stamp_s']) > 1e9   # wall time, exactly
    graph.node.destroy_publisher(intruder)


def test_after_a_radar_outage_no_window_rests_on_the_scans_before_it(radar_graph):
    graph, windows, searches = radar_graph.graph, radar_graph.windows, radar_graph.searches
    graph.spin_until(lambda: any(level(m) != 'STALE' for m in windows), 90.0, 'a first window')
    os.kill(radar_graph.radar.pid, signal.SIGSTOP)           # the radar freezes (its process only)
    try:
        stopped = len(windows)
        graph.spin_until(lambda: any(level(m) == 'STALE' and 'old' in m.message for m in windows[stopped:]),
                         20.0, 'STALE while the radar is stopped')
        stale_at = len(windows)
        graph.spin_for(6.0)                                  # searches fall due meanwhile
    finally:
        os.kill(radar_graph.radar.pid, signal.SIGCONT)
    resumed_s = graph.node.get_clock().now().nanoseconds * 1e-9
    assert not any(level(m) != 'STALE' for m in windows[stale_at:]), 'no window while the radar is out'
    graph.spin_until(lambda: any(level(m) != 'STALE' for m in windows[stale_at:]), 90.0,
                     'a window after the radar resumed')
    after = next(m for m in windows[stale_at:] if level(m) != 'STALE')
    # from a search that started once the scans were fresh again, not an overdue one
    assert float(conversions.values_dict(after)['stamp_s']) >= resumed_s - 1.0
    published = [s for s in searches if s['published'] == 'True' and s['discarded'] == 'False']
    assert published and all(0.0 <= float(s['stamp_s']) - float(s['radar_scan_stamp_s']) <= RADAR_STALE_AFTER_S
                             for s in published), published


def test_window_from_radar_scans_then_stale_when_the_radar_stops(radar_graph):
    # the last radar test: it stops the radar
    graph, windows = radar_graph.graph, radar_graph.latched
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
    graph.supervisor.stop(radar_graph.radar)
    count = len(windows)
    graph.spin_until(lambda: any(m.level == DiagnosticStatus.STALE for m in windows[count:]), 20.0,
                     'STALE after the radar stopped')
    stale = next(m for m in windows[count:] if m.level == DiagnosticStatus.STALE)
    assert 'STALE' in stale.message
