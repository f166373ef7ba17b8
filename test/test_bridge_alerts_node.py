"""The bridge_alerts node over real DDS (ROS_DOMAIN_ID 190) and a real UDP socket on 127.0.0.1:
an advisory in, ALF out; ACN silence and acknowledge from the bridge move the alert through
its states, a refused one is answered with ARC; the heartbeat; a foreign source is ignored."""
from __future__ import annotations

import socket
import time

from nmea_reference import parse_strictly
from rescue_craft_sim.nmea.alert_sentences import acn_sentence
from rescue_craft_sim.nmea.sentences import split_datagram

DOMAIN_ID = 190


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(('127.0.0.1', 0))
        return int(probe.getsockname()[1])


class Bridge:
    """The bridge's end: receives the alert datagrams, sends ACN."""

    def __init__(self) -> None:
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.socket.bind(('127.0.0.1', 0))
        self.socket.settimeout(0.05)
        self.port = int(self.socket.getsockname()[1])
        self.received = []   # (monotonic s, pynmea2 sentence, tags)

    def poll(self) -> None:
        try:
            while True:
                payload, _sender = self.socket.recvfrom(65535)
                _is_450, items = split_datagram(payload)
                for tags, line in items:
                    self.received.append((time.monotonic(), parse_strictly(line + '\r\n'), tags))
        except socket.timeout:
            pass

    def of(self, kind: str):
        return [s for _t, s, _tags in self.received if s.sentence_type == kind]

    def last_alf(self, identifier: str = '10001'):
        alfs = [s for s in self.of('ALF') if s.number == '1' and s.alert_id == identifier]
        return alfs[-1] if alfs else None

    def close(self) -> None:
        self.socket.close()


def test_bridge_alerts_over_dds_and_udp(tmp_path):
    from diagnostic_msgs.msg import DiagnosticStatus

    from rescue_craft_sim.ros import conversions, qos
    from rescue_craft_sim.ros.testing import GraphUnderTest

    bridge = Bridge()
    listen_port = free_udp_port()
    commands = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    commands.bind(('127.0.0.1', 0))
    try:
        with GraphUnderTest(DOMAIN_ID, log_dir=tmp_path) as graph:
            graph.start('bridge_alerts', {'destination_port': bridge.port, 'listen_port': listen_port,
                                          'framing': 'iec61162-450', 'heartbeat_period_s': 0.5})
            publisher = graph.node.create_publisher(DiagnosticStatus, 'advisory', qos.LATCHED)

            def until(condition, what, timeout_s=30.0):
                def check():
                    bridge.poll()
                    return condition()
                graph.spin_until(check, timeout_s, what)

            graph.spin_until(lambda: publisher.get_subscription_count() >= 1, 30, 'bridge_alerts to subscribe')
            publisher.publish(conversions.diagnostic_status('launch_advisor', 'STALE',
                                                            'STALE: last valid FPSO motion sample is 2.0 s old', {}))
            until(lambda: bridge.last_alf() is not None and bridge.last_alf().state == 'U', 'the STALE warning')
            alf = bridge.last_alf()
            assert (alf.priority, alf.category, alf.text) == ('W', 'B', 'Launch STALE')

            def send(command):
                commands.sendto(acn_sentence('II', time.time(), 'RCS', 10001, 1, command).encode(),
                                ('127.0.0.1', listen_port))

            send('S')
            until(lambda: bridge.last_alf().state == 'S', 'active-silenced')
            send('A')
            until(lambda: bridge.last_alf().state == 'A', 'active-acknowledged')
            send('S')   # nothing left to silence
            until(lambda: bridge.of('ARC'), 'the refusal')
            assert bridge.of('ARC')[-1].command == 'S'
            publisher.publish(conversions.diagnostic_status('launch_advisor', 'GO', 'GO: p = 0.01', {}))
            until(lambda: bridge.last_alf().state == 'N', 'normal')
            # an ACN from an address not in acn_sources: ignored, no answer
            stranger = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            stranger.bind(('127.0.0.2', 0))
            publisher.publish(conversions.diagnostic_status('launch_advisor', 'STALE', 'STALE: again', {}))
            until(lambda: bridge.last_alf().state == 'U', 'the warning again')
            stranger.sendto(acn_sentence('II', time.time(), 'RCS', 10001, 1, 'A').encode(), ('127.0.0.1', listen_port))
            stranger.close()
            start = len(bridge.received)
            beats_before = len(bridge.of('HBT'))
            until(lambda: len(bridge.of('HBT')) >= beats_before + 3, 'three more heartbeats')
            assert bridge.last_alf().state == 'U'
            assert not [s for _t, s, _tags in bridge.received[start:] if s.sentence_type in ('ALF', 'ARC')]
    finally:
        commands.close()
        bridge.close()
    beats = [(t, s) for t, s, _tags in bridge.received if s.sentence_type == 'HBT']
    assert len(beats) >= 4
    assert all(s.interval == '0.5' and s.status == 'A' for _t, s in beats)
    sequences = [int(s.sequence) for _t, s in beats]
    assert all((b - a) % 10 == 1 for a, b in zip(sequences, sequences[1:]))
    assert bridge.of('ALC'), 'no cyclic alert list'
    # IEC 61162-450: every sentence behind a tag block with the source and a line count that counts on
    counts = [int(tags['n']) for _t, _s, tags in bridge.received]
    assert all(tags['s'] == 'II0001' for _t, _s, tags in bridge.received)
    assert all((b - a) % 999 == 1 for a, b in zip(counts, counts[1:]))


def test_a_port_in_use_or_a_bad_address_ends_the_node_with_one_line():
    import subprocess

    from rescue_craft_sim.supervisor.graph import graph_environment, node_command

    taken = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    taken.bind(('127.0.0.1', 0))
    try:
        for parameters, message in (({'listen_port': int(taken.getsockname()[1])}, 'cannot receive ACN on 127.0.0.1'),
                                    ({'destination_host': 'bridge.local'}, 'is not an IPv4 address')):
            result = subprocess.run(node_command('bridge_alerts', parameters), env=graph_environment(DOMAIN_ID),
                                    text=True, capture_output=True, timeout=120)
            assert result.returncode == 2, result.stdout + result.stderr
            assert message in result.stderr and 'Traceback' not in result.stderr, result.stderr
    finally:
        taken.close()
