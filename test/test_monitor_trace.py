"""One set of rules for limit_monitor: the same event trace fed to its core in process and to
the live node over DDS (ROS_DOMAIN_ID 121) gives the same summaries.

The trace plays a craft: the launch phase, the CoG acceleration on ``craft/accel`` and a
craft IMU on ``craft/imu`` that disagree (the accelerometer sees 0.7 g up, the IMU a craft
hanging still), 60 kN of wire tension, then a new launch (released -> stowed clears the
peaks). Each state lasts 0.8 s, so every summary period (0.1 s) sees it. Fed to
:class:`rescue_craft_sim.live.monitor.MonitorCore` (its publish timer on a ManualClock) and,
at the same offsets on wall time, to a ``LimitMonitorNode``; the core gets exactly what the
node's conversions make of each message. Compared, for ``acceleration_source`` accel and imu:
the sequence of summaries (level, message) and each criterion's level and worst value at
the end; the time of each change within 0.5 s (the node's publish timer runs on its own
phase, up to one 0.1 s period off, plus delivery and executor latency on a loaded machine).
"""
from __future__ import annotations

import math
import time
from typing import Any, Dict, List, Tuple

import pytest

from trace_session import distinct, node_session, play, run_core_trace, wait_matched
from rescue_craft_sim.live.clock import ManualClock
from rescue_craft_sim.live.monitor import MonitorCore, MonitorNodeSettings

DOMAIN_ID = 121
RATE_HZ = 10.0
G = 9.81
END_S = 7.5
TIME_TOLERANCE_S = 0.5


def trace() -> List[Tuple[float, str, Any]]:
    """(offset s, topic, what): accel (a_y, a_z) m/s2; imu (angle rad, a_y, a_z) the craft's
    kinematic acceleration the IMU reads (plus gravity); tension N."""
    events: List[Tuple[float, str, Any]] = [(0.5, 'launch/phase', 'lowering')]
    for k in range(3):
        t = 1.0 + 0.05 * k
        events += [(t, 'craft/accel', (0.01 * G, 0.1 * G)), (t, 'craft/imu', (0.05, 0.0, 0.0))]
    events += [(1.8, 'craft/accel', (0.0, 0.7 * G)), (1.8, 'craft/imu', (0.05, 0.0, 0.0)),
               (2.6, 'wire/tension', 60_000.0),
               (3.4, 'launch/phase', 'released'), (4.2, 'launch/phase', 'stowed'),
               (5.0, 'launch/phase', 'lowering'),
               (5.8, 'craft/accel', (0.0, 0.2 * G)), (5.8, 'craft/imu', (0.05, 0.0, 0.0))]
    return events


def messages(offset_s: float, topic: str, what: Any) -> Any:
    """The message the node receives for one event (stamped with the offset: model time)."""
    from std_msgs.msg import String

    from rescue_craft_sim.ros import conversions
    from rescue_craft_sim.ros.motion_messages import craft_imu_message
    if topic == 'launch/phase':
        return String(data=what)
    if topic == 'craft/accel':
        from geometry_msgs.msg import AccelStamped
        msg = AccelStamped()
        msg.header.stamp = conversions.s_to_stamp(offset_s)
        msg.header.frame_id = 'world'
        msg.accel.linear.y, msg.accel.linear.z = what
        return msg
    if topic == 'craft/imu':
        angle, a_y, a_z = what
        return craft_imu_message(offset_s, angle, 0.0, (a_y, a_z), G)
    return conversions.tension_wrench_message(offset_s, what, 0.0)


def feed_core(core: MonitorCore, topic: str, msg: Any) -> None:
    """What the node does with each message, through the node's own conversions."""
    from rescue_craft_sim.ros import conversions
    if topic == 'launch/phase':
        core.on_phase(msg.data)
    elif topic == 'craft/accel':
        core.on_accel(*conversions.accel_to_yz(msg))
    elif topic == 'craft/imu':
        core.on_imu(*conversions.imu_to_core(msg))
    else:
        core.on_tension(*conversions.wrench_to_tension(msg))


Seen = Tuple[float, str, str]


def summary_of(array: Any) -> Tuple[Seen, Dict[str, Tuple[str, str]]]:
    """(time, summary level, message) and each criterion's (level, value) of a limit_status array."""
    from rescue_craft_sim.ros import conversions
    summary, criteria = None, {}
    for status in array.status:
        level, values = conversions.level_name(status.level), conversions.values_dict(status)
        if status.name.endswith('/summary') or 'accepted_samples' in values:
            summary = (level, status.message)
        else:
            criteria[status.name.split('/')[-1]] = (level, values.get('value', ''))
    assert summary is not None, [s.name for s in array.status]
    return (0.0, *summary), criteria


def run_core(source: str) -> Tuple[List[Seen], Dict[str, Tuple[str, str]]]:
    from rescue_craft_sim.ros import conversions
    clock = ManualClock()
    core = MonitorCore(MonitorNodeSettings(acceleration_source=source, publish_rate_hz=RATE_HZ), clock)
    seen: List[Seen] = []
    last: Dict[str, Tuple[str, str]] = {}

    def take(summary: Any) -> None:
        nonlocal last
        if summary is None:
            return
        (_, level, message), last = summary_of(conversions.limit_summary_to_array(summary, 'limit_monitor'))
        seen.append((clock.now, level, message))

    events = [(t, topic, messages(t, topic, what)) for t, topic, what in trace()]
    run_core_trace(clock, core.timers(), events, END_S, lambda topic, msg: feed_core(core, topic, msg), take)
    return seen, last


def run_node(source: str, monkeypatch) -> Tuple[List[Seen], Dict[str, Tuple[str, str]]]:
    argv = ['limit_monitor', '--ros-args', '-p', f'acceleration_source:={source}', '-p',
            f'publish_rate_hz:={RATE_HZ}']
    seen: List[Seen] = []
    last: Dict[str, Tuple[str, str]] = {}
    with node_session(monkeypatch, DOMAIN_ID, argv) as rclpy:
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import AccelStamped, WrenchStamped
        from rclpy.executors import SingleThreadedExecutor
        from sensor_msgs.msg import Imu
        from std_msgs.msg import String

        from rescue_craft_sim.ros import qos
        from rescue_craft_sim.ros.nodes.limit_monitor import LimitMonitorNode
        probe = rclpy.create_node('monitor_trace_probe')
        t0 = [time.monotonic()]

        def on_status(array: Any) -> None:
            nonlocal last
            (_, level, message), last = summary_of(array)
            seen.append((time.monotonic() - t0[0], level, message))
        probe.create_subscription(DiagnosticArray, 'limit_status', on_status, qos.DIAGNOSTICS)
        pubs = {topic: probe.create_publisher(kind, topic, q) for topic, kind, q in (
            ('craft/accel', AccelStamped, qos.SENSOR), ('craft/imu', Imu, qos.SENSOR),
            ('wire/tension', WrenchStamped, qos.SENSOR), ('launch/phase', String, qos.EVENTS))}
        executor = SingleThreadedExecutor()
        executor.add_node(probe)
        node = LimitMonitorNode()
        executor.add_node(node)
        wait_matched(executor, pubs.values())
        t0[0] = time.monotonic()
        play(executor, trace(), END_S, lambda t, topic, what: pubs[topic].publish(messages(t, topic, what)), t0[0])
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        probe.destroy_node()
    return seen, last


@pytest.mark.parametrize('source', ['accel', 'imu'])
def test_the_node_and_its_core_publish_the_same_limit_status_for_one_trace(source, monkeypatch):
    core, core_last = run_core(source)
    node, node_last = run_node(source, monkeypatch)
    core_changes, node_changes = distinct(core), distinct(node)
    levels = [c[1] for c in core_changes]
    # the rules themselves: the accelerometer's 0.7 g up is CAUTION; the IMU's still craft is
    # not; 60 kN is NO-GO either way; a new launch clears the peaks
    assert levels[0] == 'STALE' and 'NO-GO' in levels, core_changes
    assert ('CAUTION' in levels) == (source == 'accel'), core_changes
    assert levels[levels.index('NO-GO') + 1] == 'STALE' and levels[-1] == 'GO', core_changes
    assert [c[1:] for c in node_changes] == [c[1:] for c in core_changes], (node_changes, core_changes)
    for (t_node, *_), (t_core, *_) in zip(node_changes[1:], core_changes[1:]):
        assert abs(t_node - t_core) < TIME_TOLERANCE_S, (t_node, t_core)
    assert node_last == core_last and not math.isnan(float(core_last['accel_z_up_launch'][1]))
