#!/usr/bin/env python3
"""Benchmark of the node graph over real DDS on loopback (prints figures; not a test).

1. Real time, 50 Hz motion, one launch: latency from a nock sample's stamp to the
   arrival (here, in a probe process) of the craft acceleration the dynamics produced for
   that stamp: p50 / p99 / max; and, to separate the hops, the stamp-to-arrival delay of
   the FPSO CoG acceleration (the second message of the pair launch_dynamics integrates,
   published after fpso/odom) and of the nock sample. CPU per node from /proc/<pid>/stat
   over the same window; the load average before and after.
2. Simulated time: the graph under use_sim_time with graph_driver's /clock at a requested
   rate factor; the achieved real-time factor = simulated time covered by the craft
   samples (the end of the chain) per wall second, and whether the chain kept up.

    .venv/bin/python scripts/bench_graph.py [--domain-id 59] [--seconds 30] [--rate-factors 10 20 40]
        [--settle-s 5] [--dump FILE.npz] [--work] [--compose]

``--rate-factors`` with no value skips part 2; ``--dump`` saves the (stamp, arrival) pairs;
``--work`` first times the two nodes' own work per sample in this process (no DDS);
``--compose`` runs launch_dynamics and limit_monitor in one process on one executor (an
experiment: docs/ros_interface.md says what it measured).
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Any, Dict, List

import numpy as np

from geometry_msgs.msg import AccelStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from rescue_craft_sim.supervisor.graph import node_command
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.testing import GraphUnderTest

CLK_TCK = os.sysconf('SC_CLK_TCK')
# The advisor predicts rarely and small here: the benchmark is about the motion chain.
ADVISOR = {'n_runs': 30, 'period_s': 600.0, 'sea_state_input': 'topic'}


def cpu_seconds(pid: int) -> float:
    """utime + stime of a process, s (fields 14 and 15 of /proc/<pid>/stat)."""
    with open(f'/proc/{pid}/stat') as stream:
        fields = stream.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLK_TCK


def start_graph(g: GraphUnderTest, sea_state: str, use_sim_time: bool, compose: bool = False) -> None:
    g.start('fpso_motion', {'sea_state': sea_state, 'rate_hz': 50.0}, use_sim_time=use_sim_time)
    if compose:   # the experiment of --compose: both nodes in one process (this script, below)
        out = open(g.log_dir / 'dynamics+monitor.log', 'w')   # GraphUnderTest.log(name) reads it
        g.supervisor.start('dynamics+monitor', [sys.executable, __file__, '--composed-process', '--ros-args',
                                                '-p', f'use_sim_time:={str(use_sim_time).lower()}'],
                           stdout=out, stderr=out)
    else:
        g.start('launch_dynamics', {}, use_sim_time=use_sim_time)
        g.start('limit_monitor', {}, use_sim_time=use_sim_time)
    g.start('launch_advisor', ADVISOR, use_sim_time=use_sim_time)


def composed_process(ros_args: List[str]) -> int:
    """launch_dynamics and limit_monitor in one process on one SingleThreadedExecutor
    (``--compose``: an experiment, not a shipped entry point; their default parameters)."""
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    from rescue_craft_sim.ros.nodes.launch_dynamics import LaunchDynamicsNode
    from rescue_craft_sim.ros.nodes.limit_monitor import LimitMonitorNode
    rclpy.init(args=[sys.argv[0]] + ros_args)
    nodes = [LaunchDynamicsNode(), LimitMonitorNode()]
    executor = SingleThreadedExecutor()
    for node in nodes:
        executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


STREAMS = (('craft', AccelStamped, 'craft/accel'), ('fpso_accel', AccelStamped, 'fpso/accel'),
           ('nock', Odometry, 'nock/odom'))


def node_work_ms(samples: int = 1500, sea_state: str = '5') -> Dict[str, float]:
    """Median per-sample work of the two nodes on the latency path, in this process (no DDS,
    no executor): fpso_motion's synthesis and its four messages; launch_dynamics' pairing
    input conversion, the session's push and advance, and its output messages."""
    from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
    from rescue_craft_sim.ros.nodes.fpso_motion import resolve_rao_path
    from rescue_craft_sim.vessel.motion_source import MotionSource, make_response
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.sea.sea_states import sea_state_by_number
    from rescue_craft_sim.live.stages import DynamicsStage
    from rescue_craft_sim.sea.waves import load_wave_settings
    geometry = load_fpso_geometry()
    sea = sea_state_by_number(sea_state)
    source = MotionSource(make_response(sea, 1, resolve_rao_path('rao/generic_fpso_beam_seas.rao'),
                                        load_wave_settings()), geometry)
    stage = DynamicsStage(load_launch_config('conventional'))
    t0_ns = time.time_ns() // 20_000_000 * 20_000_000
    synth, build, dynamics = [], [], []
    for k in range(samples + 1):
        t_ns = t0_ns + k * 20_000_000
        a = time.perf_counter()
        motion = source.sample(np.array([t_ns * 1e-9]))
        b = time.perf_counter()
        cog, nock = motion.cog, motion.nock
        odom, accel = conversions.fpso_motion_to_messages(t_ns, cog.displacement[:, 0].tolist(),
                                                          cog.velocity[:, 0].tolist(),
                                                          cog.acceleration[:, 0].tolist(), geometry.cog_z_m)
        conversions.planar_state_to_messages(t_ns, nock.position_m[:, 0].tolist(), nock.velocity_m_s[:, 0].tolist(),
                                             nock.acceleration_m_s2[:, 0].tolist(), cog.displacement[2, 0],
                                             cog.velocity[2, 0], cog.acceleration[2, 0], 'davit_nock')
        c = time.perf_counter()
        outputs = stage.motion(*conversions.messages_to_fpso_motion(odom, accel, geometry.cog_z_m))
        for output in outputs:
            conversions.dynamics_output_messages(output)
        d = time.perf_counter()
        if k == 0:
            stage.start(sea, 1)   # the launch starts at the first sample (the kernels load here)
            continue
        synth.append(b - a)
        build.append(c - b)
        dynamics.append(d - c)
    return {name: 1e3 * float(np.median(v)) for name, v in
            (('synthesis', synth), ('messages', build), ('dynamics', dynamics))}


def latency_ms(pairs: List[tuple]) -> np.ndarray:
    """Arrival - stamp of (stamp ns, arrival ns) pairs, ms. Real time: a stamp is the ROS
    (system) time of the sample, so arrival - stamp is the latency."""
    array = np.array(pairs, dtype=float).reshape(-1, 2)
    return (array[:, 1] - array[:, 0]) * 1e-6


def latency_run(domain_id: int, seconds: float, sea_state: str, settle_s: float = 0.0,
                compose: bool = False) -> Dict[str, Any]:
    with GraphUnderTest(domain_id) as g:
        start_graph(g, sea_state, use_sim_time=False, compose=compose)
        arrivals: Dict[str, List[tuple]] = {name: [] for name, _type, _topic in STREAMS}

        def stamp_and_now(kind):
            def callback(msg):
                arrivals[kind].append((conversions.stamp_to_ns(msg.header.stamp), time.time_ns()))
            return callback
        for name, msg_type, topic in STREAMS:
            g.node.create_subscription(msg_type, topic, stamp_and_now(name), qos.SENSOR)
        g.wait_for_publisher('craft/accel', timeout_s=60.0)
        g.spin_until(lambda: len(arrivals['nock']) > 50, 60.0, 'motion flowing')
        reply = g.call(Trigger, 'launch/start', timeout_s=60.0)
        print(f'launch/start: {reply.message}')
        g.spin_until(lambda: len(arrivals['craft']) > 0, 60.0, 'first craft sample')
        # The first seconds of a launch hold one-off costs (the advisor's first prediction
        # starting its worker process beside the chain): --settle-s leaves them out.
        g.spin_for(settle_s)
        for stream in arrivals.values():
            stream.clear()
        pids = {p.name: p.pid for p in g.supervisor.processes}
        cpu0 = {name: cpu_seconds(pid) for name, pid in pids.items()}
        load0 = os.getloadavg()[0]
        wall0 = time.monotonic()
        g.spin_for(seconds)
        wall = time.monotonic() - wall0
        cpu = {name: 100.0 * (cpu_seconds(pid) - cpu0[name]) / wall for name, pid in pids.items()}
    result: Dict[str, Any] = {'window_s': wall, 'cpu_pct': cpu, 'load': (load0, os.getloadavg()[0]),
                              'arrivals': {k: np.array(v, dtype=np.int64).reshape(-1, 2) for k, v in arrivals.items()}}
    for name, pairs in arrivals.items():
        ms = latency_ms(pairs)
        result[f'{name}_samples'] = len(ms)
        result[f'{name}_latency_ms'] = np.percentile(ms, [50, 99, 100]) if len(ms) else np.full(3, np.nan)
        result[f'{name}_over_20ms'] = float(np.mean(ms > 20.0)) if len(ms) else float('nan')
    return result


def sim_time_run(domain_id: int, rate_factor: float, sim_seconds: float, sea_state: str) -> Dict[str, float]:
    with GraphUnderTest(domain_id) as g:
        start_graph(g, sea_state, use_sim_time=True)
        craft: List[tuple] = []
        clock: List[tuple] = []
        g.node.create_subscription(AccelStamped, 'craft/accel',
                                   lambda m: craft.append((conversions.stamp_to_s(m.header.stamp),
                                                           time.monotonic())), qos.SENSOR)
        g.node.create_subscription(Clock, '/clock', lambda m: clock.append(
            (conversions.stamp_to_s(m.clock), time.monotonic())), 10)
        trigger_at = 3.0
        g.supervisor.start('graph_driver', node_command(
            'graph_driver', {'sim_time': True, 'rate_factor': rate_factor, 'duration_s': sim_seconds + trigger_at,
                             'trigger_at_s': trigger_at, 'expected_clock_subscribers': 5},
            module_only=True), stdout=open(g.log_dir / 'graph_driver.log', 'w'))
        driver = g.supervisor.find('graph_driver')
        g.spin_until(lambda: not driver.running(), 60.0 + 2 * sim_seconds / rate_factor, 'driver done')
        g.spin_for(1.0)  # let the chain drain
    if len(craft) < 2:
        return {'rate_factor': rate_factor, 'achieved': float('nan'), 'craft_samples': len(craft)}
    sim = np.array(craft)
    achieved = (sim[-1, 0] - sim[0, 0]) / (sim[-1, 1] - sim[0, 1])
    clk = np.array(clock)
    clock_factor = (clk[-1, 0] - clk[0, 0]) / (clk[-1, 1] - clk[0, 1]) if len(clk) > 1 else float('nan')
    # How far the chain's end lagged the clock when the clock stopped (simulated s).
    lag = clk[-1, 0] - sim[-1, 0] if len(clk) else float('nan')
    expected = (sim[-1, 0] - sim[0, 0]) * 50.0 + 1
    return {'rate_factor': rate_factor, 'clock_factor': clock_factor, 'achieved': achieved,
            'craft_samples': len(craft), 'expected_samples': expected, 'end_lag_sim_s': lag}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ['--composed-process']:
        return composed_process(argv[2:] if argv[1:2] == ['--ros-args'] else argv[1:])
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--domain-id', type=int, default=59)
    parser.add_argument('--seconds', type=float, default=30.0, help='latency window, wall s')
    parser.add_argument('--settle-s', type=float, default=0.0,
                        help='wall s after the first craft sample before the latency window opens')
    parser.add_argument('--sim-seconds', type=float, default=40.0, help='simulated s per rate factor')
    parser.add_argument('--rate-factors', type=float, nargs='*', default=[10.0, 20.0, 40.0])
    parser.add_argument('--sea-state', default='5')
    parser.add_argument('--dump', help='save the (stamp ns, arrival ns) pairs of each stream to this .npz')
    parser.add_argument('--compose', action='store_true',
                        help='run launch_dynamics and limit_monitor composed in one process (experiment)')
    parser.add_argument('--work', action='store_true',
                        help='first time the nodes\' own work per sample in this process (no DDS)')
    args = parser.parse_args(argv)
    print(f'bench_graph: sea state {args.sea_state}, 50 Hz motion, ROS_DOMAIN_ID {args.domain_id}, '
          f'{os.cpu_count()} cores, nice {os.nice(0)}')
    if args.work:
        work = node_work_ms(sea_state=args.sea_state)
        print(f'own work per sample, medians (load average {os.getloadavg()[0]:.2f}): fpso_motion synthesis '
              f'{work["synthesis"]:.3f} ms + 4 messages {work["messages"]:.3f} ms; launch_dynamics (input '
              f'conversion, push, advance, output messages) {work["dynamics"]:.3f} ms')
    result = latency_run(args.domain_id, args.seconds, args.sea_state, args.settle_s, args.compose)
    print(f'real time, {result["window_s"]:.1f} s window during a launch ({args.settle_s:g} s after its first '
          f'craft sample), load average {result["load"][0]:.2f} -> {result["load"][1]:.2f}: '
          f'{result["craft_samples"]} craft samples')
    for name, label in (('craft', 'nock stamp -> craft acceleration received'),
                        ('fpso_accel', '  hop: stamp -> fpso/accel received'),
                        ('nock', '  hop: stamp -> nock/odom received')):
        p50, p99, pmax = result[f'{name}_latency_ms']
        print(f'  {label + ":":<44} p50 {p50:.2f} ms, p99 {p99:.2f} ms, max {pmax:.2f} ms, '
              f'{100 * result[f"{name}_over_20ms"]:.1f} % over 20 ms')
    print('  CPU per node (% of one core): ' + ', '.join(f'{k} {v:.1f}' for k, v in result['cpu_pct'].items()))
    if args.dump:
        np.savez(args.dump, **result['arrivals'])
    for factor in args.rate_factors:
        r = sim_time_run(args.domain_id, factor, args.sim_seconds, args.sea_state)
        print(f'sim time x{factor:g}: /clock ran x{r.get("clock_factor", float("nan")):.1f}, craft samples '
              f'covered x{r["achieved"]:.1f} real time ({r["craft_samples"]} of ~{r.get("expected_samples", 0):.0f} '
              f'samples; end lag {r.get("end_lag_sim_s", float("nan")):.2f} simulated s)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
