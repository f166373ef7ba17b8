"""``rescue-craft-sim graph --sim-time --rate-factor 10 --record`` loses no sample (domain 171).

A x10 recording lost motion and craft samples on a loaded machine (motion
publisher batches skipped after the clock ran ahead of it; reader queues overwritten). With
the governed clock (supervisor/sim_clock.py, /sim_progress) the run slows down instead. This runs the
whole graph with a launch and counts what was published against what was recorded:

- every motion topic begins at the clock's start (within one sample period: the graph holds
  /clock until the recorder's subscriptions have all matched, ros/recorder_ready.py) and is
  gap-free on the 50 Hz sample grid from there to its last stamp (fpso_motion publishes
  exactly one sample per grid point: a lost one is a missing stamp);
- launch_dynamics publishes one craft sample per FPSO motion sample of the launch: each craft
  topic begins at the launch's first sample (the stamp launch/start's reply names) and holds
  exactly the motion stamps from there to the launch's last craft sample, and the launch
  finished (its final event is in the bag);
- the launch's phases are all there, in order, and its final event;
- the bag verifies (chunk CRCs, summary counts = messages read).

All of it beside two CPU hogs (busy loops at normal priority, one per core, started here and
ended by PID): a loaded machine is when samples were lost, so the check is made under load,
never skipped or relaxed for it. The governed clock slows the run instead.
"""
from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip('rclpy')

from rescue_craft_sim.bags.reader import open_bag  # noqa: E402
from rescue_craft_sim.bags.verify import verify_bag  # noqa: E402
from rescue_craft_sim.supervisor.graph import graph_environment  # noqa: E402

DOMAIN_ID = 171
MOTION_TOPICS = ('/fpso/odom', '/fpso/accel', '/nock/odom', '/nock/accel')
CRAFT_TOPICS = ('/craft/odom', '/craft/accel', '/craft/imu', '/wire/tension')
PERIOD_NS = 20_000_000
CLOCK_START_NS = 1_000_000_000   # graph_driver's CLOCK_START_S
HOGS = 2                         # one per core of the 2-core machines this runs on
PHASES = ['lowering', 'splash_zone', 'released']   # a launch's phases after stowed, in order


def stamps_ns(bag: Path, topics) -> dict:
    found: dict = {topic: [] for topic in topics}
    with open_bag(bag) as reader:
        for message in reader.messages(list(topics)):
            stamp = message.message.header.stamp
            found[message.topic].append(stamp.sec * 1_000_000_000 + stamp.nanosec)
    return {topic: np.array(values, dtype=np.int64) for topic, values in found.items()}


def test_a_x10_recording_with_a_launch_is_complete(tmp_path):
    bag = tmp_path / 'session'
    command = [sys.executable, '-m', 'rescue_craft_sim.cli', 'graph', '--sim-time', '--rate-factor', '10',
               '--duration', '75', '--trigger-at', '5', '--sea-state', '3', '--record', str(bag),
               '--domain-id', str(DOMAIN_ID), '--node-param', 'launch_advisor:n_runs:=4',
               '--node-param', 'launch_advisor:workers:=1']
    hogs = [subprocess.Popen([sys.executable, '-c', 'while True: pass']) for _ in range(HOGS)]
    try:
        process = subprocess.Popen(command, env=graph_environment(DOMAIN_ID), text=True, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, start_new_session=True)
        try:
            out, _ = process.communicate(timeout=600)
        finally:
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGKILL)
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
    assert process.returncode == 0, out
    assert 'launch phase: released' in out, out
    assert 'clock held back by' in out, out   # the pace summary
    assert re.search(r'graph started .*; recorder ready after a [0-9.]+ s hold', out), out
    started = re.search(r'launch/start: accepted: launch 1 started at t = ([0-9.]+) s', out)
    assert started, out
    launch_first = round(float(started.group(1)) * 1e9)

    report = verify_bag(bag)
    assert report.ok, report

    motion = stamps_ns(bag, MOTION_TOPICS)
    for topic, stamps in motion.items():
        assert stamps.size > 50 * 60, (topic, stamps.size)
        assert CLOCK_START_NS <= stamps[0] <= CLOCK_START_NS + PERIOD_NS, \
            f'{topic} recorded from {stamps[0] * 1e-9} s, not from the clock start'
        assert np.all(stamps % PERIOD_NS == 0), topic
        gaps = np.flatnonzero(np.diff(stamps) != PERIOD_NS)
        assert gaps.size == 0, f'{topic}: {gaps.size} gaps, first after {stamps[gaps[:3]] * 1e-9} s'
    craft = stamps_ns(bag, CRAFT_TOPICS)
    cog = motion['/fpso/odom']
    last = craft['/craft/accel'][-1]
    expected = cog[(cog >= launch_first) & (cog <= last)]
    assert expected.size > 50 * 30   # the launch lasted more than 30 s of the recording
    for topic, stamps in craft.items():
        assert abs(int(stamps[0]) - launch_first) <= PERIOD_NS, \
            f'{topic} recorded from {stamps[0] * 1e-9} s, the launch began at {launch_first * 1e-9} s'
        assert np.array_equal(stamps, expected), (topic, stamps.size, expected.size)

    with open_bag(bag) as reader:
        events = [json.loads(m.message.data) for m in reader.messages(['/launch/events'])]
        phases = [m.message.data for m in reader.messages(['/launch/phase'])]
    assert any(event['kind'] == 'finished' for event in events), events
    assert [p for p in phases if p != 'stowed'] == PHASES, phases
