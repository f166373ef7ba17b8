"""The recorder keeps up with the x10 graph (domain 80): every published sample is recorded.

``graph --sim-time`` at x10 publishes about 5k messages/s (8 sensor topics at 50 Hz x 10)
in bursts: ``fpso_motion`` publishes what is due at each tick. A publisher here does the
same with the graph's sensor QoS (``ros/qos.SENSOR``) and the graph's clock rule: 8 topics,
50 stamped, numbered messages per topic every 0.05 s wall (0.5 s sim) for 3 s, and ``/clock``
is moved on to the next tick only while it leads what the recorder reports on
``/sim_progress`` by at most ``max_lead_s`` (as ``graph_driver``'s governor holds it); the
writers stay until every message is acknowledged (no fixed sleep). On a
quiet machine that never waits (the x10 rate); on a loaded one the burst slows down, as the
graph does, instead of outrunning a recorder that gets little CPU. The recorder must record
exactly what was published. With rclpy's SingleThreadedExecutor the recorder lost samples
here (``RESCUE_CRAFT_SIM_RECORDER_EXECUTOR=single``), as ``graph --record`` did.
"""
from __future__ import annotations

import re
import signal

from bag_helpers import PYTHON, recorder_command, start, stop, wait_for_text
from rescue_craft_sim.bags.reader import open_bag
from rescue_craft_sim.bags.verify import verify_bag

DOMAIN = 80
TOPICS = 8
BURST = 50           # per topic and tick: the graph's SENSOR depth
TICKS = 60
TICK_S = 0.05        # 3 s wall, 8000 messages/s: the x10 graph's rate with margin
SAMPLE_S = 0.01      # sim s between two messages of a topic: a tick is 0.5 s sim, x10

BURST_PUBLISHER = r'''
import sys, time, rclpy
from geometry_msgs.msg import AccelStamped
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header, String
from rescue_craft_sim.ros import qos
from rescue_craft_sim.ros.recorder_ready import READY_TOPIC, RecorderReadiness
from rescue_craft_sim.ros.conversions import s_to_stamp
from rescue_craft_sim.supervisor.sim_clock import DEFAULT_MAX_LEAD_S
n_topics, burst, ticks = (int(a) for a in sys.argv[1:4])
TICK_S, SAMPLE_S = float(sys.argv[4]), float(sys.argv[5])
rclpy.init()
node = rclpy.create_node('burst_publisher')
pubs = [node.create_publisher(AccelStamped, f'/burst/t{k}', qos.SENSOR) for k in range(n_topics)]
clock = node.create_publisher(Clock, '/clock', 10)
progress = [None]   # the newest stamp the recorder has written, s sim
def on_progress(msg):
    if msg.frame_id == '/bag_recorder':
        progress[0] = msg.stamp.sec + msg.stamp.nanosec * 1e-9
node.create_subscription(Header, '/sim_progress', on_progress, qos.PROGRESS)
ready = [False]
def on_ready(msg):
    report = RecorderReadiness.from_message(msg)
    ready[0] = report.ready and len(report.recording) == n_topics
node.create_subscription(String, '/' + READY_TOPIC, on_ready, qos.LATCHED)
print('waiting for the recorder', flush=True)
# as graph_driver holds the session: the clock at its start value until the recorder says it
# has matched every topic (not a fixed sleep: its discovery is slow on a loaded machine)
while not (ready[0] and all(p.get_subscription_count() for p in pubs) and clock.get_subscription_count()):
    clock.publish(Clock(clock=s_to_stamp(0.0)))
    rclpy.spin_once(node, timeout_sec=0.05)
count, held_s = 0, 0.0
start = time.monotonic()
for tick in range(ticks):
    clock_s, tick_end_s = tick * burst * SAMPLE_S, (tick + 1) * burst * SAMPLE_S
    # the governed clock: it moves on while it leads the recorder by at most max_lead_s
    waited = time.monotonic()
    while tick and (progress[0] is None or clock_s - progress[0] > DEFAULT_MAX_LEAD_S):
        rclpy.spin_once(node, timeout_sec=0.01)
        if time.monotonic() - waited > 60.0:
            sys.exit(f'the recorder reported no progress past {progress[0]} s for 60 s')
    held_s += time.monotonic() - waited
    clock.publish(Clock(clock=s_to_stamp(tick_end_s)))
    for i in range(burst):
        for p in pubs:
            msg = AccelStamped()
            msg.header.stamp = s_to_stamp((tick * burst + i) * SAMPLE_S)
            msg.header.frame_id = 'world'
            msg.accel.linear.y = float(count // n_topics)
            p.publish(msg)
            count += 1
    rclpy.spin_once(node, timeout_sec=max(0.0, start + TICK_S * (tick + 1) - time.monotonic()))
print(f'published {count} in {time.monotonic() - start:.2f} s (held {held_s:.2f} s by the recorder)', flush=True)
acked = all([p.wait_for_all_acked(Duration(seconds=60)) for p in pubs])   # not a fixed sleep
print(f'acknowledged: {acked}', flush=True)
time.sleep(60.0)   # the writers stay until the test stops this process
'''


def test_a_burst_at_x10_rates_is_recorded_completely(tmp_path):
    bag, rec_log, pub_log = tmp_path / 'bag', tmp_path / 'recorder.log', tmp_path / 'publisher.log'
    recorder = start(recorder_command(bag, 'use_sim_time:=true'), DOMAIN, rec_log)
    try:
        publisher = start([PYTHON, '-c', BURST_PUBLISHER, str(TOPICS), str(BURST), str(TICKS), str(TICK_S),
                           str(SAMPLE_S)],
                          DOMAIN, pub_log)
        try:
            text = wait_for_text(pub_log, lambda t: 'acknowledged:' in t, timeout_s=180, process=publisher)
            published = int(re.search(r'published (\d+)', text).group(1))
            assert published == TOPICS * BURST * TICKS
            assert 'acknowledged: True' in text, text
            # the recorder has everything once a checkpoint logs the full count
            wait_for_text(rec_log, lambda t: any(int(n) >= published for n in
                                                 re.findall(r'checkpoint: (\d+) messages', t)),
                          timeout_s=60, process=recorder)
        finally:
            stop(publisher)
    finally:
        status = stop(recorder, signal.SIGINT)
    assert status == 0, rec_log.read_text()
    with open_bag(bag) as reader:
        counts = {name: info.count for name, info in reader.topics.items() if name.startswith('/burst/')}
        numbers = {}
        for message in reader.messages(sorted(counts)):
            numbers.setdefault(message.topic, []).append(message.message.accel.linear.y)
    assert counts == {f'/burst/t{k}': BURST * TICKS for k in range(TOPICS)}
    for topic, values in numbers.items():   # gap-free and in order
        assert values == [float(i) for i in range(BURST * TICKS)], topic
    assert verify_bag(bag).ok
