"""The bag recorder's core (rescue_craft_sim/bags/recording.py) and the node on one trace (domain 66).

The core's rules in-process: which topics, rosbag2's QoS adaptation, a refused type asked once,
the header stamp it reports as progress, the start-up's settle, the periodic work without
catch-up bursts. Then the node over DDS (a publisher of a sensor and a latched topic, the
recorder stopped with SIGINT) and the core fed the node's bag as a trace: the same topics,
types, offered QoS and raw messages in the same order, so the node adds nothing to the core.
"""
from __future__ import annotations

import pytest

from rescue_craft_sim.bags.reader import BagWriter, open_bag
from rescue_craft_sim.bags.recording import (PeriodicWork, RecordingCore, StartupSettle, header_stamp_ns,
                                             subscription_choice)
from rescue_craft_sim.bags.common import jazzy_typestore, qos_from_dict

DOMAIN_ID = 66
SENSOR = qos_from_dict({'history': 1, 'depth': 500, 'reliability': 1, 'durability': 2})
LATCHED = qos_from_dict({'history': 1, 'depth': 1, 'reliability': 1, 'durability': 1})
BEST_EFFORT = qos_from_dict({'history': 1, 'depth': 1, 'reliability': 2, 'durability': 2})


def accel_cdr(sec: int, nanosec: int) -> bytes:
    types = jazzy_typestore().types
    message = types['geometry_msgs/msg/AccelStamped'](
        header=types['std_msgs/msg/Header'](stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec),
                                            frame_id='world'),
        accel=types['geometry_msgs/msg/Accel'](linear=types['geometry_msgs/msg/Vector3'](x=0.0, y=1.0, z=0.0),
                                               angular=types['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)))
    return bytes(jazzy_typestore().serialize_cdr(message, 'geometry_msgs/msg/AccelStamped'))


def test_the_core_chooses_topics_and_qos_as_rosbag2_does(tmp_path):
    core = RecordingCore(BagWriter(tmp_path / 'b'), own={'/bag_recorder/ready'})
    assert not core.wants('/clock') and not core.wants('/rosout') and not core.wants('/sim_progress')
    assert not core.wants('/bag_recorder/ready') and core.wants('/fpso/odom')
    assert subscription_choice([SENSOR]) == (True, False)
    assert subscription_choice([LATCHED]) == (True, True)
    assert subscription_choice([LATCHED, SENSOR]) == (True, False)      # latched only if every one is
    assert subscription_choice([SENSOR, BEST_EFFORT]) == (False, False)   # reliable only if every one is
    assert subscription_choice([]) == (False, False)
    choice = core.add('/advisory', 'diagnostic_msgs/msg/DiagnosticStatus', [LATCHED], stamped=False)
    assert choice is not None and (choice.reliable, choice.latched) == (True, True)
    assert not core.wants('/advisory')   # subscribed once
    # a type the Jazzy typestore does not know: refused, said once, never asked again
    assert core.add('/odd', 'my_msgs/msg/Odd', [SENSOR], stamped=False) is None
    assert 'unknown message type' in core.skipped['/odd'] and not core.wants('/odd')
    core.writer.close()


def test_asked_topics_are_missing_until_subscribed_and_stamped_messages_give_their_stamp(tmp_path):
    core = RecordingCore(BagWriter(tmp_path / 'b'), wanted={'/a', '/clock'})
    assert core.wants('/clock') and not core.wants('/other')   # asked for: recorded, even the clock
    assert core.missing() == ['/a', '/clock']
    core.add('/a', 'geometry_msgs/msg/AccelStamped', [SENSOR], stamped=True)
    assert core.missing() == ['/clock']
    assert core.record('/a', 5, accel_cdr(12, 340)) == 12_000_000_340
    assert header_stamp_ns(accel_cdr(-1, 7)) == -1_000_000_000 + 7 and header_stamp_ns(b'\0\1') is None
    core.writer.close()
    with open_bag(tmp_path / 'b') as reader:
        assert [(m.topic, m.timestamp_ns) for m in reader.messages()] == [('/a', 5)]


def test_under_sim_time_messages_before_the_first_clock_are_held_and_dated_by_it(tmp_path):
    """A replay's first message can be taken before its first /clock: ROS time still reads 0.
    Held, then written in arrival order with the first clock reading (a message, or the
    checkpoint's ``clock_started``); under wall time a 0 is a time like any other."""
    core = RecordingCore(BagWriter(tmp_path / 'sim'), sim_time=True)
    core.add('/a', 'geometry_msgs/msg/AccelStamped', [SENSOR], stamped=True)
    core.add('/s', 'diagnostic_msgs/msg/DiagnosticStatus', [LATCHED], stamped=False)
    status = bytes(jazzy_typestore().serialize_cdr(jazzy_typestore().types['diagnostic_msgs/msg/DiagnosticStatus'](
        level=0, name='n', message='latched', hardware_id='', values=[]), 'diagnostic_msgs/msg/DiagnosticStatus'))
    assert core.record('/s', 0, status) is None
    assert core.record('/a', 0, accel_cdr(5, 0)) == 5_000_000_000   # progress is the header's, held or not
    core.clock_started(0)                                            # still no clock: still held
    assert len(core.held) == 2 and core.writer.message_count == 0
    core.record('/a', 5_100_000_000, accel_cdr(5, 100_000_000))
    core.record('/a', 0, accel_cdr(5, 200_000_000))                   # a later 0 (no clock again) is held too
    core.clock_started(5_300_000_000)
    core.record('/a', 0, accel_cdr(5, 400_000_000))
    core.close()                                                      # the clock never came back: stamped 0
    with open_bag(tmp_path / 'sim') as reader:
        written = sorted((m.topic, m.timestamp_ns) for m in reader.messages())
    assert written == sorted([('/s', 5_100_000_000), ('/a', 5_100_000_000), ('/a', 5_100_000_000),
                              ('/a', 5_300_000_000), ('/a', 0)]), written
    wall = RecordingCore(BagWriter(tmp_path / 'wall'))
    wall.add('/a', 'geometry_msgs/msg/AccelStamped', [SENSOR], stamped=True)
    wall.record('/a', 0, accel_cdr(1, 0))
    assert not wall.held
    wall.close()


def test_the_start_up_settles_after_a_steady_ready_and_a_moving_clock():
    settle = StartupSettle(1.0, clock_must_move=True)
    assert settle.update(True, 10.0, 100) is True          # first ready: logged once
    assert settle.update(True, 10.5, 100) is False and settle.starting
    settle.update(False, 10.8, 100)                        # lost a match: the settle starts again
    assert settle.update(True, 11.0, 100) is False         # ready again, not "first" again
    settle.update(True, 12.5, 100)
    assert settle.starting                                  # ready 1.5 s, but the clock is held
    settle.update(True, 12.6, 200)
    assert not settle.starting and settle.first_ready_s == 10.0
    wall = StartupSettle(1.0, clock_must_move=False)
    wall.update(True, 0.0, 0)
    wall.update(True, 1.0, 0)
    assert not wall.starting


def test_periodic_work_keeps_its_grid_and_makes_no_catch_up_burst():
    work = PeriodicWork()
    work.add('checkpoint', 0.5, 0.5)
    work.add('report', 0.05, 0.0)
    assert work.due(0.0) == ['report']
    assert work.due(0.5) == ['checkpoint', 'report']
    assert work.due(0.52) == []
    assert work.due(1.0) == ['checkpoint', 'report']       # on its grid: 1.0, not 1.02
    # two seconds late (a stalled process): each once, then a whole period of quiet
    assert work.due(3.0) == ['checkpoint', 'report']
    assert work.due(3.04) == [] and work.due(3.05) == ['report'] and work.due(3.4) == ['report']
    assert 'checkpoint' in work.due(3.5)
    # a checkpoint that took 0.7 s (longer than its 0.5 s period): next due 0.5 s after it ended
    work.ran('checkpoint', 4.2)
    assert 'checkpoint' not in work.due(4.21) and 'checkpoint' not in work.due(4.69)
    assert 'checkpoint' in work.due(4.7)
    work.ran('checkpoint', 4.71)   # a quick one keeps its grid: 5.2 (4.7 + 0.5), not 5.21
    assert 'checkpoint' not in work.due(5.19) and 'checkpoint' in work.due(5.2)
    with pytest.raises(ValueError, match='period_s must be > 0'):
        work.add('bad', 0.0, 0.0)


def test_the_node_records_what_its_core_records_from_the_same_trace(tmp_path):
    """Ground truth first (what the publisher sent, and the subscriptions the node made as seen
    from outside over DDS), then the core fed the node's bag as a trace gives the same bag."""
    pytest.importorskip('rclpy')
    from bag_helpers import start_publisher, stop, wait_for_text
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    from rescue_craft_sim.ros.testing import GraphUnderTest

    pub_log, bag = tmp_path / 'publisher.log', tmp_path / 'node'
    publisher = start_publisher(DOMAIN_ID, pub_log)
    try:
        wait_for_text(pub_log, lambda t: 'publishing' in t, process=publisher)
        with GraphUnderTest(DOMAIN_ID) as g:
            g.start('bag_recorder', {'output': str(bag), 'use_sim_time': False})
            seen = {}

            def subscribed() -> bool:
                for topic in ('/bagtest/accel', '/bagtest/latched'):
                    infos = [i for i in g.node.get_subscriptions_info_by_topic(topic) if i.node_name == 'bag_recorder']
                    if infos:
                        seen[topic] = infos[0].qos_profile
                return len(seen) == 2
            g.spin_until(subscribed, 30.0, "the recorder's two subscriptions")
            g.spin_for(2.0)   # about 200 accel samples recorded
    finally:
        stop(publisher)
    # rosbag2's adaptation, seen from outside: reliable both; transient-local only the latched topic
    assert seen['/bagtest/accel'].reliability == ReliabilityPolicy.RELIABLE
    assert seen['/bagtest/accel'].durability == DurabilityPolicy.VOLATILE
    assert seen['/bagtest/latched'].durability == DurabilityPolicy.TRANSIENT_LOCAL

    with open_bag(bag) as reader:
        topics = dict(reader.topics)
        trace = [(m.topic, m.timestamp_ns, m.raw) for m in reader.messages(decode=False)]
        sent = [m.message.accel.linear.y for m in reader.messages(['/bagtest/accel'])]
        latched = [m.message.message for m in reader.messages(['/bagtest/latched'])]
    # what the publisher sent: a gap-free count from the first sample recorded, the latched message
    # published before the recorder existed, the offered QoS as the publisher offered it
    assert len(sent) > 20 and sent == [sent[0] + k for k in range(len(sent))]
    assert latched == ['latched before recording']
    assert topics['/bagtest/latched'].latched and not topics['/bagtest/accel'].latched
    assert topics['/bagtest/accel'].qos[0].reliability.name == 'RELIABLE'

    core = RecordingCore(BagWriter(tmp_path / 'core'), own={'/bag_recorder/ready'})
    stamps = []
    for topic, info in topics.items():
        assert core.wants(topic)
        assert core.add(topic, info.msgtype, info.qos, stamped=info.msgtype == 'geometry_msgs/msg/AccelStamped') \
            is not None
    for topic, receive_ns, raw in trace:
        stamp_ns = core.record(topic, receive_ns, raw)
        if topic == '/bagtest/accel':
            stamps.append(stamp_ns)
    core.writer.close()
    assert all(stamp is not None for stamp in stamps) and stamps == sorted(stamps)
    with open_bag(tmp_path / 'core') as reader:
        again = [(m.topic, m.timestamp_ns, m.raw) for m in reader.messages(decode=False)]
        assert {t: (i.msgtype, i.count, i.latched, i.qos) for t, i in reader.topics.items()} == \
            {t: (i.msgtype, i.count, i.latched, i.qos) for t, i in topics.items()}
    assert again == trace
