"""One set of rules for the stamped producers: the same /clock trace fed to fpso_motion and
wave_radar (ROS_DOMAIN_ID 124 and 125) over DDS, under ``use_sim_time``, and to their cores in
process gives the same samples, stamp for stamp and value for value.

The trace (this test publishes /clock): the clock starts, creeps between grid points, stalls
(the same reading three times), jumps forward by less and by more than a batch (the oldest
samples past :data:`~rescue_craft_sim.live.sample_grid.RADAR_MAX_BATCH` scans or
``MOTION_MAX_BATCH_S`` of motion are skipped), then jumps back (the grid restarts at the new
reading) and runs on. The core: the node's :class:`~rescue_craft_sim.live.sample_grid.SampleSchedule`
(``rate_schedule`` / ``period_schedule``) asked at every reading, the model the node's
parameters make (``response_from_parameters`` + MotionSource; ``radar_from_parameters``) and the
node's own message conversions. Paced, not timed: the next reading goes out once the node's
clock holds the last and the probe has every sample the core made of it.

Compared: the stamps (which samples exist) and the messages' numbers exactly: the same float64
code on the same stamps in one process, so a difference would be a rule of the node's own.
"""
from __future__ import annotations

from typing import Any, Callable, Dict, List, Tuple

import numpy as np
import pytest

from trace_session import node_session, spin_until, wait_matched

FPSO_CLOCK_S = (1.0, 1.03, 1.05, 1.05, 1.05, 1.07, 3.0, 12.0, 12.01, 6.0, 6.04, 6.1, 6.2)
RADAR_CLOCK_S = (1.0, 1.2, 1.5, 1.5, 1.5, 2.2, 4.0, 9.0, 9.1, 4.0, 4.6, 5.0)
CASES = {
    # node: (domain, parameters, clock trace, the topic compared)
    'fpso_motion': (124, {'rate_hz': 20.0, 'seed': 3}, FPSO_CLOCK_S, 'fpso/odom'),
    'wave_radar': (125, {'scan_period_s': 0.5, 'seed': 3}, RADAR_CLOCK_S, 'wave_radar/scan'),
}


def comparable(msg: Any) -> Tuple[Any, ...]:
    """Stamp and numbers of one fpso/odom, nock/odom or wave_radar/scan message."""
    from rescue_craft_sim.ros import conversions
    stamp = conversions.stamp_to_ns(msg.header.stamp)
    if hasattr(msg, 'pose'):
        p, t = msg.pose.pose, msg.twist.twist
        return (stamp, p.position.y, p.position.z, p.orientation.x, p.orientation.w, t.linear.y, t.linear.z,
                t.angular.x)
    return (stamp, bytes(msg.data))


def fpso_core(values: Dict[str, Any]) -> Tuple[Any, Callable[[range], Dict[str, List[Any]]]]:
    from rescue_craft_sim.live.sample_grid import rate_schedule
    from rescue_craft_sim.ros.nodes.fpso_motion import response_from_parameters, sample_messages
    from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
    from rescue_craft_sim.vessel.motion_source import MotionSource
    geometry = load_fpso_geometry()
    source = MotionSource(response_from_parameters(values, geometry)[2], geometry)
    schedule = rate_schedule(float(values['rate_hz']))

    def samples(indices: range) -> Dict[str, List[Any]]:
        stamps = [schedule.stamp_ns(k) for k in indices]
        if not stamps:
            return {'fpso/odom': [], 'nock/odom': []}
        messages = sample_messages(stamps, source.sample(np.array(stamps, dtype=float) * 1e-9), geometry.cog_z_m,
                                   values['launch_side'])
        return {'fpso/odom': [m[0] for m in messages], 'nock/odom': [m[2] for m in messages]}
    return schedule, samples


def radar_core(values: Dict[str, Any]) -> Tuple[Any, Callable[[range], Dict[str, List[Any]]]]:
    from rescue_craft_sim.live.sample_grid import period_schedule
    from rescue_craft_sim.ros.nodes.wave_radar import radar_from_parameters, scan_messages
    from rescue_craft_sim.sea.waves import load_wave_settings
    radar, settings, _sea = radar_from_parameters(values, load_wave_settings())
    schedule = period_schedule(settings.scan_period_s)

    def samples(indices: range) -> Dict[str, List[Any]]:
        return {'wave_radar/scan': [m for _, m in scan_messages(radar, indices, schedule.stamp_ns(1),
                                                                values['launch_side'])]}
    return schedule, samples


@pytest.mark.parametrize('name', sorted(CASES))
def test_the_node_and_its_core_publish_the_same_samples_for_one_clock_trace(name, monkeypatch):
    domain, parameters, clock_s, main_topic = CASES[name]
    argv = [name, '--ros-args', '-p', f'{name}:use_sim_time:=true']
    for key, value in parameters.items():
        argv += ['-p', f'{name}:{key}:={value}']
    with node_session(monkeypatch, domain, argv) as rclpy:
        from geometry_msgs.msg import AccelStamped  # noqa: F401 - the node's types, loaded before spinning
        from nav_msgs.msg import Odometry
        from rclpy.executors import SingleThreadedExecutor
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import PointCloud2

        from rescue_craft_sim.ros import conversions, qos
        if name == 'fpso_motion':
            from rescue_craft_sim.ros.nodes.fpso_motion import FpsoMotionNode as NodeClass
            topics, make_core = {'fpso/odom': Odometry, 'nock/odom': Odometry}, fpso_core
        else:
            from rescue_craft_sim.ros.nodes.wave_radar import WaveRadarNode as NodeClass
            topics, make_core = {'wave_radar/scan': PointCloud2}, radar_core
        probe = rclpy.create_node('grid_trace_probe')
        seen: Dict[str, List[Tuple[Any, ...]]] = {topic: [] for topic in topics}
        for topic, kind in topics.items():
            probe.create_subscription(kind, topic, lambda msg, t=topic: seen[t].append(comparable(msg)), qos.SENSOR)
        clock_pub = probe.create_publisher(Clock, '/clock', 10)
        executor = SingleThreadedExecutor()
        executor.add_node(probe)
        node = NodeClass()
        executor.add_node(node)
        assert node.get_parameter('use_sim_time').value and not probe.get_parameter('use_sim_time').value
        schedule, samples = make_core(dict(node.params.values))
        # the node's publishers of the compared topics matched with the probe, the probe's /clock with the node
        wait_matched(executor, [clock_pub] + [p for p in node.publishers if p.topic_name.lstrip('/') in topics])
        expected: Dict[str, List[Tuple[Any, ...]]] = {topic: [] for topic in topics}
        restarts = 0
        for reading_s in clock_s:
            now_ns = int(round(reading_s * 1e9))
            due = schedule.due(now_ns)
            restarts += due.restarted
            for topic, messages in samples(due.indices).items():
                expected[topic] += [comparable(m) for m in messages]
            clock_pub.publish(Clock(clock=conversions.ns_to_stamp(now_ns)))
            spin_until(executor, lambda: node.get_clock().now().nanoseconds == now_ns
                       and all(len(seen[t]) >= len(expected[t]) for t in topics), f'{name} at {reading_s} s')
        for _ in range(20):   # anything the node published beyond the core's would arrive now
            executor.spin_once(timeout_sec=0.01)
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        probe.destroy_node()
    stamps_s = [item[0] * 1e-9 for item in expected[main_topic]]
    # the rule itself: one sample at the start, a skipped run after the long jump, a restart
    assert restarts == 1 and stamps_s[0] == clock_s[0], stamps_s[:3]
    assert np.any(np.diff(stamps_s) < 0), 'the backward jump restarts the grid'
    assert np.any(np.diff(stamps_s) > 1.5 * float(schedule.period_s)), 'the long jump skips samples'
    for topic in topics:
        assert seen[topic] == expected[topic], (topic, [s[0] for s in seen[topic]][:5],
                                                [s[0] for s in expected[topic]][:5])
