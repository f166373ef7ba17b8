"""launch_advisor's fail-safe contract over real DDS (ROS_DOMAIN_ID 90).

Start-up: a bad value (range, type, the 2 s fail-safe sum), a params-file typo, a missing
params file each end the node with status 2 and one line naming the file or key.
Run time: the fail-safe settings are read-only, a wrong type is rejected with its name.
Inputs: a far-future stamp is rejected and counted without blocking real samples, and
only far-future samples give STALE naming the reason; a second publisher on fpso/odom
gives STALE with that reason and WARN on /diagnostics; never GO meanwhile. ``sea_state``
accepts 5 as "5". Shutdown: SIGINT publishes STALE last.
"""
from __future__ import annotations

import subprocess

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import AccelStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402

from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry  # noqa: E402
from rescue_craft_sim.supervisor.graph import graph_environment, node_command  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 90
COG_Z = load_fpso_geometry().cog_z_m
QUICK = {'n_runs': 2, 'period_s': 600.0, 'sea_state_input': 'parameters', 'workers': 1}


def start_up(tmp_path, parameters=None, params_file=None):
    command = node_command('launch_advisor', parameters, params_file=params_file)
    return subprocess.run(command, env=graph_environment(DOMAIN_ID), text=True, capture_output=True,
                          timeout=120)


@pytest.mark.parametrize('parameters, named', [
    ({'stale_after_s': 3600.0}, 'stale_after_s'),
    ({'n_runs': 2.5}, 'n_runs'),
    ({'check_period_s': 0.5}, 'stale_after_s + check_period_s'),
    ({'stale_afer_s': 1.0}, "'stale_afer_s'"),
])
def test_a_bad_start_up_parameter_ends_the_node_with_one_line(tmp_path, parameters, named):
    result = start_up(tmp_path, parameters)
    assert result.returncode == 2, result.stderr
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and named in lines[0], result.stderr


def test_a_params_file_typo_or_a_missing_file_ends_the_node_naming_it(tmp_path):
    typo = tmp_path / 'advisor.yaml'
    typo.write_text('/**:\n  ros__parameters:\n    stale_afer_s: 1.0\n')
    result = start_up(tmp_path, params_file=typo)
    assert result.returncode == 2 and str(typo) in result.stderr and "'stale_afer_s'" in result.stderr
    assert "did you mean 'stale_after_s'" in result.stderr
    wrong_type = tmp_path / 'wrong.yaml'
    wrong_type.write_text('launch_advisor:\n  ros__parameters:\n    n_runs: 2.5\n')
    result = start_up(tmp_path, params_file=wrong_type)
    assert result.returncode == 2 and str(wrong_type) in result.stderr and 'n_runs' in result.stderr
    missing = tmp_path / 'missing.yaml'
    missing.write_text('')
    missing.unlink()
    command = node_command('launch_advisor') + ['--params-file', str(missing)]
    result = subprocess.run(command, env=graph_environment(DOMAIN_ID), text=True, capture_output=True,
                            timeout=120)
    assert result.returncode == 2 and 'file not found' in result.stderr
    assert len([line for line in result.stderr.splitlines() if line.strip()]) == 1, result.stderr


@pytest.fixture(scope='module')
def graph():
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('launch_advisor', dict(QUICK, sea_state=1))   # an integer, as a shell leaves it
        g.odom = g.node.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        g.accel = g.node.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        g.wait_for_subscriber('fpso/odom')
        g.wait_for_subscriber('fpso/accel')
        yield g


def send(graph, t_s, heave=0.0):
    odom, accel = conversions.fpso_motion_to_messages(t_s, (0.0, heave, 0.0), (0.0, 0.0, 0.0),
                                                      (0.0, 0.0, 0.0), COG_Z)
    graph.odom.publish(odom)
    graph.accel.publish(accel)


def now_s(graph):
    return graph.node.get_clock().now().nanoseconds * 1e-9


def inputs_of(diagnostics):
    for array in reversed(diagnostics):
        for status in array.status:
            if status.name == 'launch_advisor/inputs':
                return status
    return None


def test_sea_state_accepts_an_integer_and_fail_safe_settings_are_read_only(graph):
    assert graph.supervisor.find('launch_advisor').running()
    assert graph.get_parameters('launch_advisor', ['sea_state']) == [1]
    for name, value in {'stale_after_s': 3600.0, 'check_period_s': 0.5, 'sway_m': 1e6}.items():
        (result,) = graph.set_parameters('launch_advisor', {name: value})
        assert not result.successful and name in result.reason, result.reason
    (result,) = graph.set_parameters('launch_advisor', {'n_runs': 2.5})
    assert not result.successful and 'n_runs' in result.reason
    assert graph.get_parameters('launch_advisor', ['stale_after_s']) == [1.8]
    assert graph.supervisor.find('launch_advisor').running()


def test_a_far_future_stamp_is_rejected_and_only_such_samples_give_stale_never_go(graph):
    diagnostics = graph.collect(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
    advisories = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
    t0 = now_s(graph)
    send(graph, t0)
    send(graph, t0 + 60.0)                                 # one sample 60 s ahead
    for k in range(1, 30):                                 # real samples keep being accepted
        send(graph, now_s(graph))
        graph.spin_for(0.02)

    def counters():
        status = inputs_of(diagnostics)
        return {} if status is None else conversions.values_dict(status)
    graph.spin_until(lambda: counters().get('rejected_future_stamp') == '1'
                     and int(counters().get('samples_accepted', 0)) >= 25, 20.0, 'the future stamp counted')
    start = len(advisories)
    for k in range(60):                                    # only far-future samples from now on
        send(graph, now_s(graph) + 60.0 + k)
        graph.spin_for(0.05)

    def named(a):
        return conversions.level_name(a.level) == 'STALE' and 'ahead of the clock' in a.message
    graph.spin_until(lambda: any(named(a) for a in advisories[start:]), 20.0, 'STALE naming the future stamps')
    assert not any(conversions.level_name(a.level) == 'GO' for a in advisories[start:])


def test_a_second_publisher_gives_stale_with_that_reason_and_a_warning(graph):
    diagnostics = graph.collect(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
    advisories = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
    intruder = graph.node.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
    try:
        for k in range(100):                               # fresh, valid samples all along
            send(graph, now_s(graph))
            graph.spin_for(0.05)
            if any('2 publishers on /fpso/odom' in a.message for a in advisories):
                break
        graph.spin_until(lambda: any(conversions.level_name(a.level) == 'STALE'
                                     and '2 publishers on /fpso/odom' in a.message for a in advisories),
                         10.0, 'STALE naming the second publisher')
        def warned() -> bool:   # a WARN naming the publishers, in any inputs status since the intruder
            return any(status.name == 'launch_advisor/inputs' and status.level == DiagnosticStatus.WARN
                       and 'publishers' in status.message for array in diagnostics for status in array.status)
        graph.spin_until(warned, 10.0, 'a WARN in /diagnostics naming the publishers')
        assert not any(conversions.level_name(a.level) == 'GO' for a in advisories
                       if '2 publishers' in a.message or a is advisories[-1])
    finally:
        graph.node.destroy_publisher(intruder)


def test_an_orderly_shutdown_publishes_stale_last(graph):
    advisories = graph.collect(DiagnosticStatus, 'advisory', qos.LATCHED)
    graph.spin_until(lambda: advisories, 20.0, 'the latched advisory')
    process = graph.supervisor.find('launch_advisor')
    status = graph.supervisor.stop(process)
    assert status == 0
    graph.spin_until(lambda: 'shutting down' in advisories[-1].message, 10.0, 'STALE on shutdown')
    assert conversions.level_name(advisories[-1].level) == 'STALE'
