"""Shared by the bag and replay tests: ROS child processes on loopback in this suite's domains (60-79).

Every child gets the parent's environment (the ros-wheels bootstrapper needs it), plus
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and the test's own ROS_DOMAIN_ID; only the PIDs
started here are ever signalled.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import List, Optional, Sequence

REPO = Path(__file__).resolve().parents[1]
PYTHON = sys.executable

# A tiny publisher: AccelStamped on /bagtest/accel at RATE Hz whose linear.y is the message
# index, and a latched DiagnosticStatus on /bagtest/latched published once, before anyone listens.
PUBLISHER_SCRIPT = r'''
import sys, rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy, HistoryPolicy
from geometry_msgs.msg import AccelStamped
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
rate_hz = float(sys.argv[1])
rclpy.init()
node = rclpy.create_node('bagtest_publisher')
sensor = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=50, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)
latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
pub = node.create_publisher(AccelStamped, '/bagtest/accel', sensor)
adv = node.create_publisher(DiagnosticStatus, '/bagtest/latched', latched)
adv.publish(DiagnosticStatus(level=DiagnosticStatus.WARN, name='bagtest', message='latched before recording',
                             values=[KeyValue(key='p', value='0.25')]))
count = [0]
def tick():
    msg = AccelStamped()
    msg.header.stamp = node.get_clock().now().to_msg()
    msg.header.frame_id = 'world'
    msg.accel.linear.y = float(count[0])
    pub.publish(msg)
    count[0] += 1
node.create_timer(1.0 / rate_hz, tick)
print('publishing', flush=True)
try:
    rclpy.spin(node)
except BaseException:
    pass
'''


def ros_env(domain_id: int) -> dict:
    assert 60 <= domain_id <= 89, 'the bag tests own ROS_DOMAIN_ID 60-79 and 80-89'
    env = dict(os.environ)
    env.pop('ROS_LOCALHOST_ONLY', None)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['PYTHONUNBUFFERED'] = '1'
    profile = REPO / 'config' / 'fastdds_localhost.xml'
    if profile.exists() and 'FASTRTPS_DEFAULT_PROFILES_FILE' not in env:
        env['FASTRTPS_DEFAULT_PROFILES_FILE'] = str(profile)
    return env


def start(args: Sequence[str], domain_id: int, log_path: Path) -> subprocess.Popen:
    """A child process whose stdout+stderr go to ``log_path``."""
    log = open(log_path, 'w')
    return subprocess.Popen(list(args), env=ros_env(domain_id), stdout=log, stderr=subprocess.STDOUT,
                            cwd=str(REPO))


def start_publisher(domain_id: int, log_path: Path, rate_hz: float = 100.0) -> subprocess.Popen:
    return start([PYTHON, '-c', PUBLISHER_SCRIPT, str(rate_hz)], domain_id, log_path)


def recorder_command(output: Path, *params: str) -> List[str]:
    args = [PYTHON, '-m', 'rescue_craft_sim.ros.nodes.bag_recorder', '--ros-args',
            '--params-file', str(REPO / 'config' / 'nodes' / 'bag_recorder.yaml'),
            '-p', f'output:={output}', '--log-level', 'bag_recorder:=debug']
    for param in params:
        args += ['-p', param]
    return args


def wait_for_text(log_path: Path, predicate, timeout_s: float = 60.0,
                  process: Optional[subprocess.Popen] = None) -> str:
    """Poll a child's log until ``predicate(text)`` holds (a generous guard, not a timing assertion)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        text = log_path.read_text() if log_path.exists() else ''
        if predicate(text):
            return text
        if process is not None and process.poll() is not None:
            raise AssertionError(f'{process.args[:3]} exited with {process.returncode}:\n{text}')
        time.sleep(0.05)
    raise AssertionError(f'timed out waiting in {log_path}:\n{log_path.read_text()}')


def stop(process: subprocess.Popen, sig: int = signal.SIGINT, timeout_s: float = 30.0) -> int:
    """Signal one child we started and wait for it (SIGKILL if it hangs)."""
    if process.poll() is None:
        process.send_signal(sig)
        try:
            process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    return process.returncode
