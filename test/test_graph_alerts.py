"""``rescue-craft-sim graph --alerts HOST:PORT`` (ROS_DOMAIN_ID 193): the graph starts bridge_alerts,
whose heartbeat and advisory alert reach a UDP socket on 127.0.0.1 and parse in pynmea2."""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys

import pytest

pytest.importorskip('rclpy')

from nmea_reference import parse_strictly  # noqa: E402
from rescue_craft_sim.nmea.sentences import split_datagram  # noqa: E402
from rescue_craft_sim.supervisor.graph import graph_environment  # noqa: E402

DOMAIN_ID = 193


def test_graph_alerts_sends_the_advisory_as_bridge_alerts():
    bridge = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    bridge.bind(('127.0.0.1', 0))
    port = int(bridge.getsockname()[1])
    command = [sys.executable, '-m', 'rescue_craft_sim.cli', 'graph', '--sim-time', '--rate-factor', '10',
               '--duration', '30', '--trigger-at', '-1', '--sea-state', '3', '--domain-id', str(DOMAIN_ID),
               '--node-param', 'launch_advisor:n_runs:=4', '--node-param', 'launch_advisor:workers:=1',
               '--alerts', f'127.0.0.1:{port}', '--node-param', 'bridge_alerts:listen_port:=0']
    process = subprocess.Popen(command, env=graph_environment(DOMAIN_ID), text=True, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, start_new_session=True)
    sentences = []
    bridge.settimeout(0.5)
    try:
        while process.poll() is None:
            try:
                payload, _sender = bridge.recvfrom(65535)
            except socket.timeout:
                continue
            sentences += [parse_strictly(line + '\r\n') for _tags, line in split_datagram(payload)[1]]
        out, err = process.communicate(timeout=240)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
        bridge.close()
    assert process.returncode == 0, out + err
    assert 'started bridge_alerts' in out, out
    assert 'Traceback' not in err, err
    kinds = {s.sentence_type for s in sentences}
    assert {'HBT', 'ALC', 'ALF'} <= kinds, kinds
    advisory_alerts = [s for s in sentences if s.sentence_type == 'ALF' and s.alert_id == '10001' and s.number == '1']
    assert advisory_alerts, 'no advisory alert'
    # STALE before the first prediction: a warning; every later one follows the advisory's level
    assert advisory_alerts[0].priority == 'W' and advisory_alerts[0].text == 'Launch STALE'
