"""One set of rules for launch_advisor: the same event trace fed to its core in process and
to the live node over DDS (ROS_DOMAIN_ID 120) gives the same advisories.

The trace: a ``sea_state`` message while no motion has come, FPSO motion for a while, then
none. Fed to :class:`rescue_craft_sim.live.advisor.AdvisorCore` (check timer every
``check_period_s``, predictions inline) and, at the same offsets on wall time, to a
``LaunchAdvisorNode`` (its own timers and worker process). Compared: the sequence of
advisories (level, reason with its numbers blanked, the sea state predicted; heartbeats
and progress left out) and the times of the STALE transitions. The sea-state rule is
exercised both ways (``sea_state_input`` topic and parameters), the rule the harness once
re-created by hand.
"""
from __future__ import annotations

import re
import sys
import time
from typing import List, Tuple

import numpy as np
import pytest

from rescue_craft_sim.decision.advisory import load_advisor_settings
from rescue_craft_sim.live.advisor import AdvisorCore, load_advisor_node_settings
from rescue_craft_sim.live.clock import ManualClock
from rescue_craft_sim.live.stages import FRESH_REASON, is_fresh_reason
from rescue_craft_sim.sea.sea_states import sea_state_by_number

DOMAIN_ID = '120'
PARAMETERS = {'n_runs': 2, 'workers': 1, 'period_s': 600.0}
TOPIC_SEA = '4'           # the sea_state message's; the node's sea_state parameter stays at 5
SEA_AT_S = 0.5
MOTION_FROM_S, MOTION_UNTIL_S, RATE_HZ = 1.0, 14.0, 10.0
END_S = 16.5
TIME_TOLERANCE_S = 0.5    # a STALE transition's time: the node's timers run on a loaded machine

Event = Tuple[float, str]
Seen = Tuple[float, str, str, str]   # time, level, reason (numbers blanked), sea state


def trace() -> List[Event]:
    events = [(SEA_AT_S, 'sea_state')]
    n = int(round((MOTION_UNTIL_S - MOTION_FROM_S) * RATE_HZ))
    events += [(MOTION_FROM_S + k / RATE_HZ, 'motion') for k in range(n + 1)]
    return events


def shape(t_s: float, level: str, reason: str, values: dict) -> Seen:
    reason = FRESH_REASON if is_fresh_reason(reason) else re.sub(r'\d+(\.\d+)?', '#', reason)
    return (t_s, level, reason, values.get('sea_state', ''))


def distinct(seen: List[Seen]) -> List[Seen]:
    """Consecutive repeats (a grown age, a republished reason) counted once."""
    out: List[Seen] = []
    for item in seen:
        if not out or out[-1][1:] != item[1:]:
            out.append(item)
    return out


def run_core(sea_state_input: str) -> List[Seen]:
    """The trace fed to the core on a :class:`ManualClock`, its timers ticked as the node's
    (the timers it declares), predictions inline."""
    settings = load_advisor_settings(overrides=PARAMETERS)
    node_settings = load_advisor_node_settings(overrides={'sea_state_input': sea_state_input})
    clock = ManualClock()
    core = AdvisorCore(settings, node_settings, sea_state_by_number('5'), clock)
    seen: List[Seen] = []

    def take(step):
        seen.extend(shape(clock.now, s.advisory.level, s.advisory.reason, s.advisory.values)
                    for s in step.sent if not s.heartbeat)

    take(core.on_start())
    ticks = [(k * spec.period_s, 'timer', spec.callback) for spec in core.timers()
             for k in range(1, int(END_S / spec.period_s) + 1)]
    merged = sorted(ticks + [(t, kind, None) for t, kind in trace()], key=lambda e: (e[0], e[1] != 'timer'))
    for t_s, kind, callback in merged:
        clock.set(t_s)
        if kind == 'timer':
            take(callback())
        elif kind == 'sea_state':
            take(core.on_sea_state(sea_state_by_number(TOPIC_SEA)))
        else:
            core.on_motion(t_s, np.zeros(3), np.zeros(3), np.zeros(3))
    return seen


def run_node(sea_state_input: str, monkeypatch) -> List[Seen]:
    rclpy = pytest.importorskip('rclpy')
    from diagnostic_msgs.msg import DiagnosticStatus
    from geometry_msgs.msg import AccelStamped
    from nav_msgs.msg import Odometry
    from rclpy.executors import SingleThreadedExecutor

    from rescue_craft_sim.live.message_fields import status_fields
    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.nodes.launch_advisor import LaunchAdvisorNode
    from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
    monkeypatch.setenv('ROS_DOMAIN_ID', DOMAIN_ID)
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.delenv('ROS_LOCALHOST_ONLY', raising=False)
    args = ['launch_advisor', '--ros-args', '-p', f'sea_state_input:={sea_state_input}']
    for name, value in PARAMETERS.items():
        args += ['-p', f'{name}:={value}']
    monkeypatch.setattr(sys, 'argv', args)
    rclpy.init(args=sys.argv)
    seen: List[Seen] = []
    try:
        probe = rclpy.create_node('trace_probe')
        t0 = [time.monotonic()]

        def on_advisory(msg):
            level, reason, values = status_fields(msg)
            if 'heartbeat_s' not in values:
                seen.append(shape(time.monotonic() - t0[0], level, reason, values))
        probe.create_subscription(DiagnosticStatus, 'advisory', on_advisory, qos.advisory_qos())
        odom = probe.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        accel = probe.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        sea_pub = probe.create_publisher(DiagnosticStatus, 'sea_state', qos.LATCHED)
        executor = SingleThreadedExecutor()
        executor.add_node(probe)
        t0[0] = time.monotonic()
        node = LaunchAdvisorNode()
        executor.add_node(node)
        cog_z = load_fpso_geometry().cog_z_m
        events = trace()
        while time.monotonic() - t0[0] < END_S:
            t_s = time.monotonic() - t0[0]
            while events and events[0][0] <= t_s:
                _, kind = events.pop(0)
                if kind == 'sea_state':
                    sea_pub.publish(conversions.sea_state_to_status(sea_state_by_number(TOPIC_SEA), 1))
                else:
                    stamp = node.get_clock().now().nanoseconds * 1e-9
                    o, a = conversions.fpso_motion_to_messages(stamp, (0.0,) * 3, (0.0,) * 3, (0.0,) * 3, cog_z)
                    odom.publish(o)
                    accel.publish(a)
            executor.spin_once(timeout_sec=0.01)
        node.close()
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        probe.destroy_node()
    finally:
        rclpy.try_shutdown()
    return seen


@pytest.mark.parametrize('sea_state_input, predicted_sea', [('topic', TOPIC_SEA), ('parameters', '5')])
def test_the_node_and_its_core_publish_the_same_advisories_for_one_trace(sea_state_input, predicted_sea,
                                                                         monkeypatch):
    core = distinct(run_core(sea_state_input))
    node = distinct(run_node(sea_state_input, monkeypatch))
    # what the core publishes: no data, the placeholder, the prediction, STALE once motion stops
    levels = [item[1] for item in core]
    assert levels[0] == 'STALE' and core[1][2] == FRESH_REASON and levels[-1] == 'STALE', core
    prediction = next(item for item in core if item[1] != 'STALE')
    assert prediction[3] == sea_state_by_number(predicted_sea).name, core
    assert [item[1:] for item in node] == [item[1:] for item in core], (node, core)
    for (t_node, level, reason, _), (t_core, *_rest) in zip(node, core):
        if level == 'STALE' and reason != FRESH_REASON and t_core > MOTION_UNTIL_S:
            assert abs(t_node - t_core) < TIME_TOLERANCE_S, (reason, t_node, t_core)
        if reason == FRESH_REASON:
            assert abs(t_node - t_core) < TIME_TOLERANCE_S, (reason, t_node, t_core)
