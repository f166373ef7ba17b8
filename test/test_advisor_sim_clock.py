"""launch_advisor under use_sim_time when /clock stops or freezes (ROS_DOMAIN_ID 221).

The test is the simulated clock: it publishes /clock and FPSO motion stamped on it until
the advisor has a prediction (NO-GO: 2 runs are too few for a GO), then stops both (the
clock's publisher stopped), or keeps publishing one clock value and no motion (a frozen
clock). Either way the advisory must go STALE, naming the steady clock, within the 2 s
fail-safe bound of steady time: a check timer on ROS time alone never fires then. The
fail-safe settings are read-only at run time with the safety-setting reason.
"""
from __future__ import annotations

import time

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import AccelStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402

from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 221
COG_Z = load_fpso_geometry().cog_z_m
QUICK = {'n_runs': 2, 'period_s': 600.0, 'sea_state_input': 'parameters', 'sea_state': '3', 'workers': 1}
STEP_S = 0.02     # one clock tick and one motion sample, 50 Hz
FAIL_SAFE_S = 2.0


class SimClock:
    """The test's /clock and FPSO motion stamped on it."""

    def __init__(self, graph: GraphUnderTest, start_s: float = 1000.0) -> None:
        self.graph = graph
        self.t_s = start_s
        self.clock = graph.node.create_publisher(Clock, '/clock', 10)
        self.odom = graph.node.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        self.accel = graph.node.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        self.last_sample_wall_s = float('nan')

    def tick(self, mode: str) -> None:
        """One step: 'running' advances the clock and sends a sample, 'frozen' repeats the
        clock's value, 'stopped' publishes nothing."""
        if mode == 'running':
            self.t_s += STEP_S
        if mode in ('running', 'frozen'):
            self.clock.publish(Clock(clock=conversions.s_to_stamp(self.t_s)))
        if mode == 'running':
            odom, accel = conversions.fpso_motion_to_messages(self.t_s, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                                                              (0.0, 0.0, 0.0), COG_Z)
            self.odom.publish(odom)
            self.accel.publish(accel)
            self.last_sample_wall_s = time.monotonic()
        self.graph.spin_for(STEP_S)

    def run_until(self, mode: str, condition, timeout_s: float, what: str) -> None:
        deadline = time.monotonic() + timeout_s
        while not condition():
            assert time.monotonic() < deadline, f'timed out after {timeout_s} s waiting for {what}'
            self.tick(mode)


@pytest.fixture(scope='module')
def graph():
    with GraphUnderTest(DOMAIN_ID) as g:
        g.start('launch_advisor', QUICK, use_sim_time=True)
        g.sim = SimClock(g)
        for topic in ('/clock', 'fpso/odom', 'fpso/accel'):
            g.wait_for_subscriber(topic)
        g.advisories = []
        g.node.create_subscription(DiagnosticStatus, 'advisory',
                                   lambda m: g.advisories.append((time.monotonic(), m)), qos.advisory_qos())
        yield g


def level(message) -> str:
    return conversions.level_name(message.level)


@pytest.mark.parametrize('after', ['stopped', 'frozen'])
def test_a_stopped_or_frozen_clock_gives_stale_within_two_seconds_of_steady_time(graph, after):
    sim = graph.sim
    start = len(graph.advisories)
    sim.run_until('running', lambda: any(level(m) != 'STALE' for _, m in graph.advisories[start:]), 240.0,
                  'a prediction on the running clock')
    assert graph.supervisor.find('launch_advisor').running()
    stopped_at = len(graph.advisories)
    sim.run_until(after, lambda: any(level(m) == 'STALE' for _, m in graph.advisories[stopped_at:]),
                  10.0, f'STALE with the clock {after}')
    received_s, stale = next((t, m) for t, m in graph.advisories[stopped_at:] if level(m) == 'STALE')
    assert 'steady clock' in stale.message, stale.message
    assert received_s - sim.last_sample_wall_s <= FAIL_SAFE_S, \
        f'STALE came {received_s - sim.last_sample_wall_s:.2f} s after the last sample'
    assert not any(level(m) == 'GO' for t, m in graph.advisories[stopped_at:])


def test_the_fail_safe_settings_are_read_only_with_the_safety_reason(graph):
    for name, value in {'stale_after_s': 1.0, 'check_period_s': 0.5}.items():
        (result,) = graph.set_parameters('launch_advisor', {name: value})
        assert not result.successful and result.reason == f'{name} is a safety setting: read-only at run time'
    assert graph.get_parameters('launch_advisor', ['stale_after_s', 'check_period_s']) == [1.8, 0.1]
    assert graph.supervisor.find('launch_advisor').running()
