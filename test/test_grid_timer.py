"""Producers publish each sample when the clock reaches its grid stamp (ros/grid_timer.py).

fpso_motion in-process under ``use_sim_time``, its ROS clock driven step by step (what the
/clock subscription does), through a clock reset and a forward jump; and a GridTimer on
wall time. ROS_DOMAIN_ID 180-181 (this module); nothing is published to other processes.
"""
from __future__ import annotations

import sys
import time
from fractions import Fraction

import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.time import Time  # noqa: E402

from rescue_craft_sim.live.sample_grid import grid_due_ns, grid_index, grid_stamp_ns  # noqa: E402
from rescue_craft_sim.ros.grid_timer import GridTimer  # noqa: E402
from rescue_craft_sim.ros.testing import write_test_rao  # noqa: E402

MS = 1_000_000
PERIOD_NS = 20 * MS   # 50 Hz


@pytest.fixture
def ros(monkeypatch):
    """The default rclpy context on a domain of this module; yields a function that sets sys.argv."""
    def start(domain_id: int, argv):
        monkeypatch.setenv('ROS_DOMAIN_ID', str(domain_id))
        monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
        monkeypatch.delenv('ROS_LOCALHOST_ONLY', raising=False)
        monkeypatch.setattr(sys, 'argv', list(argv))
        rclpy.init(args=sys.argv)
    yield start
    rclpy.try_shutdown()


def test_grid_arithmetic_is_exact_for_periods_that_are_not_whole_nanoseconds():
    third = Fraction(1, 30)                       # 33 333 333.3 ns
    assert grid_stamp_ns(3, third) == 100_000_000 and grid_due_ns(3, third) == 100_000_000
    assert grid_stamp_ns(1, third) == 33_333_333 and grid_due_ns(1, third) == 33_333_334
    assert grid_index(33_333_333, third) == 0 and grid_index(33_333_334, third) == 1
    # the stamps the node publishes are the old ones: k x period rounded down
    assert [grid_stamp_ns(k, Fraction(1, 50)) for k in (0, 1, 50)] == [0, 20 * MS, 1_000_000_000]


def test_fpso_motion_publishes_each_sample_at_its_stamp_under_sim_time_through_a_reset(ros, tmp_path):
    from rescue_craft_sim.ros.nodes.fpso_motion import FpsoMotionNode
    rao = write_test_rao(tmp_path)
    ros(180, ['fpso_motion', '--ros-args', '-p', 'use_sim_time:=true', '-p', f'rao_file:={rao}',
              '-p', 'rate_hz:=50.0'])
    node = FpsoMotionNode()
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    published = []   # (clock ns when published, stamps ns)
    original = node.publish_sample

    def recording(stamps_ns, sample):
        published.append((node.get_clock().now().nanoseconds, list(stamps_ns)))
        original(stamps_ns, sample)
    node.publish_sample = recording   # type: ignore[method-assign]

    def clock_to(t_ns: int) -> None:
        """What a /clock message does: set the ROS time, then let the executor run what is due."""
        node.get_clock().set_ros_time_override(Time(nanoseconds=t_ns))
        for _ in range(3):
            executor.spin_once(timeout_sec=0.0)

    def steps(first_ns: int, last_ns: int, step_ns: int = 5 * MS) -> None:
        for t_ns in range(first_ns, last_ns + 1, step_ns):
            clock_to(t_ns)

    try:
        timer = node._timer
        assert isinstance(timer, GridTimer)
        # 1. The clock from 1 s in 5 ms steps (x1 of graph_driver's 200 Hz clock): each
        # sample goes out at the step that reaches its stamp, and only then.
        steps(1_000 * MS, 2_000 * MS)
        assert [stamps for _, stamps in published] == [[t] for t in range(1_000 * MS, 2_000 * MS + 1, PERIOD_NS)]
        assert all(clock == stamps[0] for clock, stamps in published)
        assert timer.calls == 51   # no idle call at the three steps between two samples
        # 2. The clock reset to 1.013 s: the grid restarts at once from the newest sample
        # before it, and every sample goes out at the first clock step after its stamp.
        published.clear()
        steps(1_013 * MS, 1_500 * MS)
        assert published[0] == (1_013 * MS, [1_000 * MS])
        stamps = [s for _, batch in published for s in batch]
        assert stamps == list(range(1_000 * MS, 1_500 * MS, PERIOD_NS))
        assert all(len(batch) == 1 and 0 <= clock - batch[0] < 5 * MS for clock, batch in published[1:])
        # 3. A forward jump of 3 s: one batch of every sample in between, then the grid again.
        published.clear()
        clock_to(4_498 * MS)
        steps(4_503 * MS, 4_600 * MS)
        assert published[0][1] == list(range(1_500 * MS, 4_498 * MS, PERIOD_NS))
        assert [b for _, b in published[1:]] == [[t] for t in range(4_500 * MS, 4_600 * MS, PERIOD_NS)]
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()


def test_a_grid_timer_on_wall_time_calls_once_per_grid_point_and_stays_aligned(ros):
    ros(181, ['grid_timer_test'])
    node = rclpy.create_node('grid_timer_test')
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    seen = []
    timer = GridTimer(node, Fraction(1, 50), lambda: seen.append(node.get_clock().now().nanoseconds))
    try:
        deadline = time.monotonic() + 1.0
        while time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        assert len(seen) >= 10, 'the timer must run'
        indices = [grid_index(t, Fraction(1, 50)) for t in seen]
        # every call finds a new grid point due (none early, none idle); a late call
        # (a busy machine) covers the points it passed, and the rcl timer keeps its phase
        assert all(b > a for a, b in zip(indices, indices[1:]))
        assert timer.rearms == 0
    finally:
        timer.destroy()
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
