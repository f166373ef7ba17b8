"""Which grid samples a stamped producer owes when its clock reads ``now`` (pure, no rclpy).

fpso_motion publishes sample k (stamp ``k / rate_hz``) and wave_radar scan k (stamp
``k · scan_period_s``) when their clock reaches the stamp
(:class:`~rescue_craft_sim.ros.grid_timer.GridTimer` wakes them). :class:`SampleSchedule`
is the rule both apply then: every sample since the last call, at most ``max_batch`` after
a forward jump of the clock (the oldest are skipped: nobody waits for them), and a clock
that went backwards restarts the grid at its new reading. Integer nanoseconds and exact
fractions throughout, so a stamp never drifts off the grid.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Optional

NS_PER_S = 1_000_000_000


def grid_index(now_ns: int, period_s: Fraction) -> int:
    """The newest grid point k with k · period <= ``now_ns`` (exact integer arithmetic)."""
    return now_ns * period_s.denominator // (period_s.numerator * NS_PER_S)


def grid_stamp_ns(k: int, period_s: Fraction) -> int:
    """Stamp of grid point k, integer ns (k · period rounded down: the stamps the nodes publish)."""
    return k * period_s.numerator * NS_PER_S // period_s.denominator


def grid_due_ns(k: int, period_s: Fraction) -> int:
    """The first integer-ns clock reading at which grid point k is due (k · period rounded up)."""
    return -(-k * period_s.numerator * NS_PER_S // period_s.denominator)


@dataclass(frozen=True)
class DueSamples:
    indices: range        # grid points to publish now, oldest first (may be empty)
    restarted: bool       # the clock went backwards: the grid restarted at its reading


class SampleSchedule:
    """The samples owed on the grid ``k · period_s``, one call per clock reading."""

    def __init__(self, period_s: Fraction, max_batch: int) -> None:
        if period_s <= 0:
            raise ValueError(f'SampleSchedule: period must be > 0 s, got {period_s}')
        if max_batch < 1:
            raise ValueError(f'SampleSchedule: max_batch must be >= 1, got {max_batch}')
        self.period_s = Fraction(period_s)
        self.max_batch = int(max_batch)
        self.next_index: Optional[int] = None   # the next grid point owed; None before the first call

    def due(self, now_ns: int) -> DueSamples:
        """The grid points due at ``now_ns`` that were not yet given out; marks them given."""
        last = grid_index(now_ns, self.period_s)
        restarted = self.next_index is not None and last < self.next_index - 1
        if self.next_index is None or restarted:
            self.next_index = last
        indices = range(max(self.next_index, last - self.max_batch + 1), last + 1)
        self.next_index = last + 1
        return DueSamples(indices, restarted)

    def stamp_ns(self, k: int) -> int:
        return grid_stamp_ns(k, self.period_s)

    def covered_until_ns(self) -> int:
        """Every sample stamped at or before this clock reading is out (for the sim-time
        clock's governor, which may run up to it without waiting for the producer)."""
        assert self.next_index is not None, 'due() has not been called yet'
        return grid_due_ns(self.next_index, self.period_s) - 1


MOTION_MAX_BATCH_S = 5.0
"""fpso_motion: at most this much motion is published per tick after a clock jump."""
RADAR_MAX_BATCH = 8
"""wave_radar: at most this many scans per tick after a clock jump (20 s of scans)."""


def rate_schedule(rate_hz: float, max_batch_s: float = MOTION_MAX_BATCH_S) -> SampleSchedule:
    """fpso_motion's grid ``k / rate_hz``: the period the exact fraction nearest ``1 / rate_hz``
    (denominator up to 10 000, so 50 Hz is exactly 1/50 s), up to ``max_batch_s`` of samples
    (plus one) per call."""
    period = Fraction(1.0 / rate_hz).limit_denominator(10_000)
    return SampleSchedule(period, max_batch=int(max_batch_s * rate_hz) + 1)


def period_schedule(period_s: float, max_batch: int = RADAR_MAX_BATCH) -> SampleSchedule:
    """wave_radar's grid ``k · period_s``, the period rounded to whole nanoseconds (scan k is
    stamped exactly k times it)."""
    return SampleSchedule(Fraction(int(round(period_s * NS_PER_S)), NS_PER_S), max_batch)


class PeriodicDue:
    """A status a producer sends every ``period_ns`` of its clock besides its samples (fpso_motion's
    heading and wave directions, once a second as a gyro or a radar would): due at the first
    reading, at the first reading more than ``period_ns`` after the last one sent, at once
    after :meth:`reset` (a changed value goes out at the next tick) and when the clock went
    backwards (a replay restarted)."""

    def __init__(self, period_ns: int) -> None:
        if period_ns <= 0:
            raise ValueError(f'period_ns must be > 0, got {period_ns}')
        self.period_ns = int(period_ns)
        self._next_ns: Optional[int] = None

    def reset(self) -> None:
        self._next_ns = None

    def due(self, now_ns: int) -> bool:
        """Whether to send at ``now_ns``; a True takes the send (the next is one period on)."""
        send = self._next_ns is None or not 0 <= self._next_ns - now_ns <= self.period_ns
        if send:
            self.sent(now_ns)
        return send

    def sent(self, now_ns: int) -> None:
        """A send at ``now_ns`` made for another reason (a second schedule on another clock that
        was due): the next is one period on, so two schedules do not send twice a period."""
        self._next_ns = now_ns + self.period_ns
