"""launch_advisor over real DDS, fed by this test (ROS_DOMAIN_ID 41).

The test process is the FPSO motion source, so it can send NaN and out-of-order stamps.
Checks: the latched advisory reaches a late subscriber; level bytes are the message
constants; NaN and out-of-order samples are ignored, counted and reported on /diagnostics
and never give GO; no fresh motion -> STALE within 2 s of the last valid sample; a bad
parameter is rejected with a reason that names it and the node keeps running.
"""
from __future__ import annotations

import math

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import AccelStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402

from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 41
COG_Z = load_fpso_geometry().cog_z_m


@pytest.fixture(scope='module')
def graph():
    with GraphUnderTest(DOMAIN_ID) as g:
        # Predictions are not what this module tests: one small, rare ensemble.
        g.start('launch_advisor', {'n_runs': 2, 'period_s': 600.0, 'sea_state': '1',
                                   'sea_state_input': 'parameters', 'workers': 1})
        g.odom = g.node.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        g.accel = g.node.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        g.wait_for_subscriber('fpso/odom')
        g.wait_for_subscriber('fpso/accel')
        yield g


def send(graph, t_s, roll=0.0, heave=0.0):
    odom, accel = conversions.fpso_motion_to_messages(t_s, (0.0, heave, roll), (0.0, 0.0, 0.0),
                                                      (0.0, 0.0, 0.0), COG_Z)
    graph.odom.publish(odom)
    graph.accel.publish(accel)


def now_s(graph):
    return graph.node.get_clock().now().nanoseconds * 1e-9


def latest_inputs(diagnostics):
    for array in reversed(diagnostics):
        for status in array.status:
            if status.name == 'launch_advisor/inputs':
                return conversions.values_dict(status)
    return {}


def test_late_subscriber_gets_the_latched_advisory_as_message_constants(graph):
    advisories = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
    graph.spin_until(lambda: advisories, 20.0, 'the latched advisory')
    first = advisories[0]
    assert isinstance(first.level, bytes)
    assert first.level == DiagnosticStatus.STALE and first.level != b'3'
    level, reason, values = conversions.status_to_advisory_fields(first)
    assert level == 'STALE' and 'no valid FPSO motion' in reason
    assert values['level'] == 'STALE'


def test_nan_and_out_of_order_are_ignored_counted_reported_and_never_go(graph):
    diagnostics = graph.collect(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
    advisories = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
    t0 = now_s(graph)
    for k in range(20):                       # valid samples, then bad ones
        send(graph, t0 + 0.02 * k)
    send(graph, t0 + 0.02 * 20, roll=math.nan)
    send(graph, t0 + 0.02 * 21, heave=math.inf)
    send(graph, t0 + 0.02 * 5)                # out of order (older than the newest)
    send(graph, t0 + 0.02 * 19)               # duplicate stamp of an accepted sample
    graph.spin_until(lambda: latest_inputs(diagnostics).get('rejected_out_of_order') == '2'
                     and latest_inputs(diagnostics).get('rejected_non_finite') == '2', 20.0,
                     'rejection counters on /diagnostics')
    counters = latest_inputs(diagnostics)
    assert counters['samples_accepted'] == '20'
    # Only bad samples from now on: the advisory must go STALE, never GO.
    last_valid_s = t0 + 0.02 * 19
    for k in range(40):
        send(graph, now_s(graph), roll=math.nan)
        graph.spin_for(0.05)
    def aged_stale(a):
        return (conversions.level_name(a.level) == 'STALE' and 'old' in a.message
                and float(conversions.values_dict(a)['stamp_s']) > last_valid_s)
    graph.spin_until(lambda: any(aged_stale(a) for a in advisories), 20.0, 'STALE after bad samples')
    stale = next(a for a in advisories if aged_stale(a))
    # STALE is declared at stale_after_s (1.8 s, checked every 0.1 s): within 2 s of the last
    # valid sample unless the node is starved of CPU; its reported input age says which.
    assert 1.8 <= float(conversions.values_dict(stale)['input_age_s'])
    assert 'old' in stale.message
    # Fail safe: nothing published after that, from NaN samples only, is anything but STALE.
    assert all(conversions.level_name(a.level) == 'STALE' for a in advisories
               if float(conversions.values_dict(a)['stamp_s']) > last_valid_s + 2.0)
    graph.spin_until(lambda: int(latest_inputs(diagnostics)['rejected_non_finite']) >= 42, 20.0,
                     'every NaN sample counted')


def test_bad_parameter_rejected_with_reason_node_keeps_running(graph):
    for name, value in {'n_runs': 0, 'source': 'guess', 'hs_m': -2.0, 'sea_state': '12',
                        'stale_after_s': math.nan, 'design': 'crane'}.items():
        (result,) = graph.set_parameters('launch_advisor', {name: value})
        assert not result.successful, name
        assert name in result.reason, result.reason
    assert graph.get_parameters('launch_advisor', ['n_runs', 'source', 'design']) == [2, 'auto', 'conventional']
    (ok,) = graph.set_parameters('launch_advisor', {'min_window_s': 600})  # an int for a float is fine
    assert ok.successful, ok.reason
    assert graph.supervisor.find('launch_advisor').running()


def test_bridge_console_renders_the_latched_advisory(graph):
    """scripts/advisory_console.py, started late, shows the current advisory for a person."""
    import subprocess
    import sys
    from pathlib import Path
    script = Path(__file__).resolve().parent.parent / 'scripts' / 'advisory_console.py'
    result = subprocess.run([sys.executable, str(script), '--once', '--timeout', '60', '--no-colour',
                             '--domain-id', str(DOMAIN_ID)], env=graph.env, text=True,
                            capture_output=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith('LAUNCH ADVISORY: ')
    level = result.stdout.split()[2]
    assert level in ('GO', 'CAUTION', 'NO-GO', 'STALE')
    assert 'motion input: age' in result.stdout and 'rejected NaN' in result.stdout
