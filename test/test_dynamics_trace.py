"""One set of rules for launch_dynamics: the same FPSO motion trace fed to its core in process
and to the live node over DDS (ROS_DOMAIN_ID 123) gives the same craft samples and events.

The trace: a ``sea_state`` message (sea state 5, seed 7: what fpso_motion says it runs; the
node's own parameters name sea state 3, seed 1, and ``sea_state_input`` is topic), then FPSO
CoG motion at 20 Hz (``fpso/odom`` + ``fpso/accel``) from an FpsoResponse of that sea, a
``launch/start`` call after 1 s of it, and motion until the craft is released. The node's
reply names the start stamp; :class:`rescue_craft_sim.live.stages.DynamicsStage`, fed the same
messages through the node's own conversions in lockstep, is started at that stamp (and must
name the same stamp, sea and seed). Paced, not timed: each batch of motion goes out once the
node has integrated the last and the probe holds every message the core made of it.

Compared, message for message: craft/odom (stamp, position y and z) and wire/tension (stamp,
tension) exactly, not to round-off: the node and the core run the same float64 code on the
same inputs in one process (the messages carry float64 unchanged), so any difference is a
rule of its own in the node; and the sequences of launch/phase and launch/events.
"""
from __future__ import annotations

import re
from typing import Any, Dict, List, Tuple

import numpy as np

from trace_session import node_session, spin_until, wait_matched
from rescue_craft_sim.live.stages import DynamicsStage, dynamics_launch_config
from rescue_craft_sim.sea.sea_states import sea_state_by_number

DOMAIN_ID = 123
TOPIC_SEA, TOPIC_SEED = '5', 7
PARAMETERS = {'sea_state': '3', 'seed': 1, 'sea_state_input': 'topic', 'output_rate_hz': 20.0}
RATE_HZ = 20.0
T0_S = 30.0
START_AFTER = 20          # motion samples before launch/start (1 s)
BATCH = 20                # motion samples per paced batch
MAX_SAMPLES = 2400        # 120 s of motion: the launch is released well before
OUTPUT_TOPICS = ('craft/odom', 'wire/tension', 'launch/phase', 'launch/events')


def motion_messages() -> List[Tuple[Any, Any]]:
    """(Odometry, AccelStamped) of each FPSO CoG sample, as fpso_motion publishes them."""
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.ros import conversions
    from rescue_craft_sim.sea.waves import realise_waves
    from rescue_craft_sim.vessel.fpso_motion import FpsoResponse, load_fpso_geometry
    from rescue_craft_sim.vessel.rao import load_rao_table
    config = load_launch_config('conventional')
    waves = realise_waves(sea_state_by_number(TOPIC_SEA), TOPIC_SEED, config.waves)
    stamps_ns = [int(T0_S * 1e9) + k * int(1e9 / RATE_HZ) for k in range(MAX_SAMPLES)]
    motion = FpsoResponse(waves, load_rao_table(config.fpso.rao_path())).motion(np.array(stamps_ns) * 1e-9)
    cog_z = load_fpso_geometry().cog_z_m
    return [conversions.fpso_motion_to_messages(t_ns, motion.displacement[:, i], motion.velocity[:, i],
                                                motion.acceleration[:, i], cog_z)
            for i, t_ns in enumerate(stamps_ns)]


def node_parameters() -> Dict[str, Any]:
    """Every launch_dynamics parameter: its default, or this test's value."""
    from rescue_craft_sim.ros.nodes.launch_dynamics import PARAMETERS as SPECS
    return {**{spec.name: spec.default for spec in SPECS}, **PARAMETERS}


def comparable(topic: str, msg: Any) -> Tuple[Any, ...]:
    """What is compared of one output message."""
    from rescue_craft_sim.ros import conversions
    if topic == 'craft/odom':
        return (conversions.stamp_to_ns(msg.header.stamp), msg.pose.pose.position.y, msg.pose.pose.position.z)
    if topic == 'wire/tension':
        return (conversions.stamp_to_ns(msg.header.stamp), conversions.wrench_to_tension(msg)[1])
    return (msg.data,)


class CoreInLockstep:
    """DynamicsStage fed what the node gets, through the node's conversions; its outputs as messages."""

    def __init__(self, parameters: Dict[str, Any]) -> None:
        from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
        self.parameters = parameters
        self.stage = DynamicsStage(dynamics_launch_config(parameters))
        self.cog_z = load_fpso_geometry().cog_z_m
        self.out: Dict[str, List[Tuple[Any, ...]]] = {topic: [] for topic in OUTPUT_TOPICS}
        self._take(self.stage.set_phase('stowed', 0.0))   # the node's first phase, at start-up

    def _take(self, outputs: Any) -> None:
        from rescue_craft_sim.ros import conversions
        for output in outputs:
            for topic, msg in conversions.dynamics_output_messages(output, self.parameters['launch_side']):
                if topic in self.out:
                    self.out[topic].append(comparable(topic, msg))

    def sea_state(self, msg: Any) -> None:
        from rescue_craft_sim.ros import conversions
        self.stage.sea_state(*conversions.status_to_sea_state(msg))

    def motion(self, odom: Any, accel: Any) -> None:
        from rescue_craft_sim.ros import conversions
        self._take(self.stage.motion(*conversions.messages_to_fpso_motion(odom, accel, self.cog_z,
                                                                          self.parameters['launch_side'])))

    def start(self) -> Tuple[bool, str, Any, int]:
        sea, seed = self.stage.launch_sea(self.parameters)
        return (*self.stage.start(sea, seed), sea, seed)


def test_the_node_and_its_core_publish_the_same_launch_for_one_motion_trace(monkeypatch):
    from rescue_craft_sim.ros import conversions
    parameters = node_parameters()
    argv = ['launch_dynamics', '--ros-args'] + [arg for name, value in PARAMETERS.items()
                                                for arg in ('-p', f'{name}:={value}' if name != 'sea_state'
                                                            else f'{name}:="{value}"')]
    core = CoreInLockstep(parameters)
    node_out: Dict[str, List[Tuple[Any, ...]]] = {topic: [] for topic in OUTPUT_TOPICS}
    samples = motion_messages()
    with node_session(monkeypatch, DOMAIN_ID, argv) as rclpy:
        from diagnostic_msgs.msg import DiagnosticStatus
        from geometry_msgs.msg import AccelStamped, WrenchStamped
        from nav_msgs.msg import Odometry
        from rclpy.executors import SingleThreadedExecutor
        from std_msgs.msg import String
        from std_srvs.srv import Trigger

        from rescue_craft_sim.ros import qos
        from rescue_craft_sim.ros.nodes.launch_dynamics import LaunchDynamicsNode
        probe = rclpy.create_node('dynamics_trace_probe')
        for topic, kind, profile in (('craft/odom', Odometry, qos.SENSOR), ('wire/tension', WrenchStamped, qos.SENSOR),
                                     ('launch/phase', String, qos.EVENTS), ('launch/events', String, qos.EVENTS)):
            probe.create_subscription(kind, topic, lambda msg, t=topic: node_out[t].append(comparable(t, msg)),
                                      profile)
        odom_pub = probe.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        accel_pub = probe.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        sea_pub = probe.create_publisher(DiagnosticStatus, 'sea_state', qos.LATCHED)
        client = probe.create_client(Trigger, 'launch/start')
        executor = SingleThreadedExecutor()
        executor.add_node(probe)
        node = LaunchDynamicsNode()
        executor.add_node(node)
        assert node.params.values == parameters, 'the core runs on the parameters the node holds'
        wait_matched(executor, (odom_pub, accel_pub, sea_pub))
        spin_until(executor, client.service_is_ready, 'launch/start')

        def caught_up() -> bool:
            return (node.stage.topic_sea is not None and node.stage.last_motion_s == core.stage.last_motion_s
                    and all(len(node_out[t]) >= len(core.out[t]) for t in OUTPUT_TOPICS))

        sea_msg = conversions.sea_state_to_status(sea_state_by_number(TOPIC_SEA), TOPIC_SEED)
        sea_pub.publish(sea_msg)
        core.sea_state(sea_msg)
        reply, sent, start_ns = None, 0, -1
        while sent < len(samples) and not (core.stage.launches and not core.stage.running):   # until it ends
            if sent == START_AFTER:
                future = client.call_async(Trigger.Request())
                spin_until(executor, future.done, 'the launch/start reply')
                reply = future.result()
                started, message, sea, seed = core.start()
                # the stamp the node names is the core's: the newest motion stamp both hold
                stamp = float(re.search(r'started at t = ([\d.]+) s', reply.message).group(1))
                assert reply.success and started, (reply.message, message)
                assert stamp == round(core.stage.last_motion_s, 3), (reply.message, message)
                start_ns = int(round(stamp * 1e9))   # on the 50 ms grid: the 3 decimals are exact
                assert reply.message == f'{message}: conventional davit, {sea.name}, seed {seed}'
                topic_sea = sea_state_by_number(TOPIC_SEA)   # (the topic carries no table probability)
                assert seed == TOPIC_SEED and (sea.name, sea.hs_m, sea.tp_s) == (topic_sea.name, topic_sea.hs_m,
                                                                               topic_sea.tp_s)
            for odom, accel in samples[sent:sent + (START_AFTER if sent < START_AFTER else BATCH)]:
                odom_pub.publish(odom)
                accel_pub.publish(accel)
                core.motion(odom, accel)
                sent += 1
            spin_until(executor, caught_up, f'the node caught up with motion sample {sent}')
        for _ in range(20):   # anything the node published beyond the core's would arrive now
            executor.spin_once(timeout_sec=0.01)
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        probe.destroy_node()
    assert reply is not None
    # the rules themselves ran: a launch into the water and a release, one craft sample per motion sample
    phases = [p for (p,) in core.out['launch/phase']]
    assert phases[0] == 'stowed' and 'lowering' in phases and 'released' in phases, phases
    kinds = [re.search(r'"kind": "(\w+)"', e).group(1) for (e,) in core.out['launch/events']]
    assert 'water_contact' in kinds and 'release' in kinds, kinds
    stamps = [item[0] for item in core.out['craft/odom']]
    step_ns = int(1e9 / RATE_HZ)
    assert stamps == list(range(stamps[0], stamps[0] + step_ns * len(stamps), step_ns)) and len(stamps) > 500
    assert stamps[0] == start_ns, 'the first craft sample is at the start stamp'
    for topic in OUTPUT_TOPICS:
        assert node_out[topic] == core.out[topic], topic
