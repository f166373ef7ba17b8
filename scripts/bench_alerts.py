#!/usr/bin/env python3
"""Alert latency: from an advisory change to the ALF datagram on the bridge's socket (prints figures).

    PYTHONPATH=. .venv/bin/python scripts/bench_alerts.py [--changes 40] [--domain-id 195]

1. The core alone: ``BridgeAlerts.update`` + ``frame`` of a level change (µs per change).
2. The node: ``bridge_alerts`` started as its own process (ROS_DOMAIN_ID ``--domain-id``,
   DDS on loopback); a probe publishes the advisory alternating STALE and GO every 0.3 s
   and a UDP socket on 127.0.0.1 receives the alert datagrams; the latency of each change
   is the time from ``publish()`` to the datagram carrying its ALF (median, 95th
   percentile, maximum, ms). Nothing is asserted: the figures depend on the machine's load.
"""
from __future__ import annotations

import argparse
import os
import socket
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from rescue_craft_sim.live.bridge_alerts import BridgeAlerts  # noqa: E402
from rescue_craft_sim.nmea.sentences import split_datagram  # noqa: E402


def core_cost_us(changes: int = 20000) -> float:
    alerts = BridgeAlerts()
    start = time.perf_counter()
    for k in range(changes):
        level = 'STALE' if k % 2 == 0 else 'GO'
        alerts.frame(alerts.update('advisory', level, f'{level}: bench', float(k)))
    return (time.perf_counter() - start) / changes * 1e6


def percentile(values, fraction):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(fraction * (len(ordered) - 1))))]


def node_latency_ms(changes: int, domain_id: int) -> list:
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    from diagnostic_msgs.msg import DiagnosticStatus

    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.testing import GraphUnderTest

    bridge = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    bridge.bind(('127.0.0.1', 0))
    bridge.setblocking(False)
    latencies = []
    with GraphUnderTest(domain_id) as graph:
        graph.start('bridge_alerts', {'destination_port': int(bridge.getsockname()[1]), 'listen_port': 0})
        publisher = graph.node.create_publisher(DiagnosticStatus, 'advisory', qos.LATCHED)
        graph.spin_until(lambda: publisher.get_subscription_count() >= 1, 60, 'bridge_alerts to subscribe')
        for k in range(changes + 1):
            state = 'U' if k % 2 == 0 else 'V'   # a warning rectified unacknowledged
            level = 'STALE' if state == 'U' else 'GO'
            sent = time.perf_counter()
            publisher.publish(conversions.diagnostic_status('launch_advisor', level, f'{level}: bench {k}', {}))
            got = None
            deadline = sent + 5.0
            while got is None and time.perf_counter() < deadline:
                try:
                    payload, _ = bridge.recvfrom(65535)
                except BlockingIOError:
                    graph.executor.spin_once(timeout_sec=0.0005)
                    continue
                for _tags, line in split_datagram(payload)[1]:
                    fields = line.split(',')
                    if fields[0].endswith('ALF') and fields[2] == '1' and fields[7] == state:
                        got = time.perf_counter()
            if got is not None and k > 0:   # the first change also waits for the first match
                latencies.append((got - sent) * 1e3)
            graph.spin_for(0.3)
    bridge.close()
    return latencies


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--changes', type=int, default=40)
    parser.add_argument('--domain-id', type=int, default=195)
    args = parser.parse_args()
    print(f'core: update + frame of one level change: {core_cost_us():.1f} µs')
    latencies = node_latency_ms(args.changes, args.domain_id)
    if not latencies:
        print('node: no ALF received')
        return 1
    print(f'node: advisory publish -> ALF datagram on 127.0.0.1, {len(latencies)} changes: '
          f'median {statistics.median(latencies):.2f} ms, p95 {percentile(latencies, 0.95):.2f} ms, '
          f'max {max(latencies):.2f} ms')
    return 0


if __name__ == '__main__':
    sys.exit(main())
