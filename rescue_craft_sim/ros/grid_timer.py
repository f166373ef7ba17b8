"""A timer that fires on a time grid ``k · period`` of the node's clock (ROS time).

A producer whose samples are stamped on a grid (fpso_motion: ``k / rate_hz``; wave_radar:
``k · scan_period_s``) should publish sample k when its clock reaches the stamp, not on
the next tick of a faster free-running timer (which adds a 0 .. tick phase to every
sample, and ticks idle in between).

rclpy cannot set a timer's absolute time, but rcl's timer arithmetic allows it (ros2/rcl
``timer.c``): a timer created at clock time t0 with period P fires at t0 + n·P, because
``rcl_timer_call`` moves the next call by exactly one period from the previous *due* time
(or by whole periods after a forward clock jump), never from "now"; and
``rcl_timer_exchange_period`` (rclpy's ``timer_period_ns`` setter) changes the period
without moving the next call. So the timer is armed with the time left to the next grid
point (``timer_period_ns = left; reset()`` sets the next call to now + left) and then
given the grid period: it fires on the grid from then on, each call a few microseconds
after its grid time (the clock read inside rcl comes after ours), never before it.

It is re-armed when that no longer holds: a period that is not a whole number of
nanoseconds drifting past ``ALIGN_TOLERANCE_NS`` (a call that comes before its grid point
re-arms without running the callback); and on a backward jump of the clock or a switch
between wall and simulated time (a jump callback, registered after the timer so that it
runs after rcl's own, which restarts the timer at now + P), when it calls at once: the
node restarts its grid at the clock's new reading, as the first tick of the old
free-running timer did. Under ``use_sim_time`` the clock is the governed /clock,
the timer fires on the /clock message that reaches its grid time (rcl triggers it on the
forward jump), and a run of grid points passed at once is one call: the callback
publishes every sample due up to the clock (its batch logic), as with the old tick.
"""
from __future__ import annotations

from fractions import Fraction
from typing import Callable

from rclpy.clock import ClockChange, JumpThreshold, TimeJump
from rclpy.duration import Duration
from rclpy.node import Node

from rescue_craft_sim.live.sample_grid import NS_PER_S, grid_due_ns, grid_index

ALIGN_TOLERANCE_NS = 200_000
"""How far (ns) the rcl timer's next call may lie after its grid point before it is
re-armed: well below the 20 ms sample period, well above the microseconds between our
clock read and rcl's."""


class GridTimer:
    """Calls ``callback()`` once the node's clock reaches each grid point ``k · period_s``.

    ``period_s`` is exact (a :class:`~fractions.Fraction` of seconds). The callback reads
    the clock itself and does what is due (several points after a clock jump). ``calls``
    and ``rearms`` count what happened (the node tests check the timer stays on the grid).
    """

    def __init__(self, node: Node, period_s: Fraction, callback: Callable[[], None]) -> None:
        if period_s <= 0:
            raise ValueError(f'GridTimer: period must be > 0 s, got {period_s}')
        self._node = node
        self._clock = node.get_clock()
        self._period_s = Fraction(period_s)
        # rounded up: a period that is not a whole number of ns lets the timer drift late
        # (re-armed past the tolerance), never early
        self._period_ns = max(1, -(-self._period_s.numerator * NS_PER_S // self._period_s.denominator))
        self._callback = callback
        self._due_ns = 0
        self.calls = 0
        self.rearms = 0
        now_ns = self._now_ns()
        self._due_ns = grid_due_ns(grid_index(now_ns, self._period_s) + 1, self._period_s)
        # Created with the time left to the first grid point, then given the grid period.
        self._timer = node.create_timer(max(self._due_ns - now_ns, 0) / NS_PER_S, self._fire)
        self._timer.timer_period_ns = self._period_ns
        self._jump_handle = self._clock.create_jump_callback(
            JumpThreshold(min_forward=None, min_backward=Duration(nanoseconds=-1), on_clock_change=True),
            post_callback=self._on_jump)

    @property
    def period_s(self) -> Fraction:
        return self._period_s

    def _now_ns(self) -> int:
        return self._clock.now().nanoseconds

    def _fire(self) -> None:
        now_ns = self._now_ns()
        if now_ns < self._due_ns:   # early (a drifted period): wait for the grid point itself
            self._arm(now_ns)
            return
        self.calls += 1
        self._callback()
        now_ns = self._now_ns()   # the callback took time: arm from the clock after it
        self._due_ns = grid_due_ns(grid_index(now_ns, self._period_s) + 1, self._period_s)
        # Is rcl's next call on that grid point? rcl reads its clock somewhere between our two
        # reads, so its next call lies in [before + remaining, after + remaining]: re-arm only
        # when all of that is off the grid point (on a loaded machine this thread can be
        # descheduled between the reads for longer than the tolerance: no evidence of drift).
        remaining_ns = self._timer.time_until_next_call()
        after_ns = self._now_ns()
        if remaining_ns is None:   # cancelled
            return
        earliest_ns, latest_ns = now_ns + remaining_ns, after_ns + remaining_ns
        if latest_ns < self._due_ns - ALIGN_TOLERANCE_NS or earliest_ns > self._due_ns + ALIGN_TOLERANCE_NS:
            self._arm(now_ns)

    def _on_jump(self, jump: TimeJump) -> None:
        """Backwards, or wall <-> simulated time: call at once (the grid restarts there)."""
        if jump.clock_change in (ClockChange.ROS_TIME_ACTIVATED, ClockChange.ROS_TIME_DEACTIVATED) \
                or jump.delta.nanoseconds < 0:
            now_ns = self._now_ns()
            self._due_ns = now_ns
            self._arm(now_ns)

    def _arm(self, now_ns: int) -> None:
        """Next call at ``_due_ns`` (now + the time left), then the grid period again."""
        self.rearms += 1
        self._timer.timer_period_ns = max(self._due_ns - now_ns, 0)
        self._timer.reset()
        self._timer.timer_period_ns = self._period_ns

    def destroy(self) -> None:
        self._jump_handle.unregister()
        self._node.destroy_timer(self._timer)
