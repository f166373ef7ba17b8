"""The recorder keeps up with the x10 graph (domain 80): every published sample is recorded.

``graph --sim-time`` at x10 publishes about 5k messages/s (8 sensor topics at 50 Hz x 10)
in bursts: ``fpso_motion`` publishes what is due at each tick. A publisher here does the
same with the graph's sensor QoS (reliable, keep-last 50): 8 topics, 50 numbered messages
per topic every 0.1 s for 5 s. The recorder must record exactly what was published.
With rclpy's SingleThreadedExecutor the recorder lost samples here
(``RESCUE_CRAFT_SIM_RECORDER_EXECUTOR=single``), as ``graph --record`` did.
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

BURST_PUBLISHER = r'''
import sys, time, rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy, HistoryPolicy
from geometry_msgs.msg import AccelStamped
n_topics, burst, ticks = (int(a) for a in sys.argv[1:4])
TICK_S = float(sys.argv[4])
rclpy.init()
node = rclpy.create_node('burst_publisher')
sensor = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=50, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)
pubs = [node.create_publisher(AccelStamped, f'/burst/t{k}', sensor) for k in range(n_topics)]
print('waiting for the recorder', flush=True)
while not all(p.get_subscription_count() for p in pubs):
    time.sleep(0.05)
time.sleep(0.5)
count = 0
start = time.monotonic()
for tick in range(ticks):
    for i in range(burst):
        for p in pubs:
            msg = AccelStamped()
            msg.header.frame_id = 'world'
            msg.accel.linear.y = float(count // n_topics)
            p.publish(msg)
            count += 1
    time.sleep(max(0.0, start + TICK_S * (tick + 1) - time.monotonic()))
print(f'published {count} in {time.monotonic() - start:.2f} s', flush=True)
time.sleep(3.0)
'''


def test_a_burst_at_x10_rates_is_recorded_completely(tmp_path):
    bag, rec_log, pub_log = tmp_path / 'bag', tmp_path / 'recorder.log', tmp_path / 'publisher.log'
    recorder = start(recorder_command(bag), DOMAIN, rec_log)
    try:
        publisher = start([PYTHON, '-c', BURST_PUBLISHER, str(TOPICS), str(BURST), str(TICKS), str(TICK_S)],
                          DOMAIN, pub_log)
        try:
            text = wait_for_text(pub_log, lambda t: 'published' in t, timeout_s=120, process=publisher)
            published = int(re.search(r'published (\d+)', text).group(1))
            assert published == TOPICS * BURST * TICKS
            # the recorder has everything once a checkpoint logs the full count
            wait_for_text(rec_log, lambda t: any(int(n) >= published for n in
                                                 re.findall(r'checkpoint: (\d+) messages', t)),
                          timeout_s=30, process=recorder)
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
