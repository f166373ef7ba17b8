"""Freshness of an input: on a steady clock whatever the ROS clock does, and stamps from the future (pure core).

Under ``use_sim_time`` a node's ROS clock is what ``/clock`` says; stopped, or repeating
one value, it would hold the newest input "fresh" for ever, and a timer on it never
fires. :class:`SteadyFreshness` notes the steady (monotonic, wall) time of each valid
input and says when none came for longer than a limit: the second, clock-independent
half of a staleness rule whose first half compares stamps with the ROS clock. Without a
clock (``None``: the offline harness, a prediction's snapshot) it never speaks, so replays
stay deterministic.

:func:`future_stamp_problem` is the other clock rule every input shares (the advisor's
window, the MRU adapter): a sample stamped further ahead of the receiving clock than a
tolerance is rejected, not kept (kept, it would make every later sample "out of order").
"""
from __future__ import annotations

import re
from typing import Callable, Optional

SteadyClock = Callable[[], float]   # seconds, monotonic (time.monotonic in a node)

FUTURE_TOLERANCE_S = 1.0       # default: how far ahead of the receiving clock a stamp may be, s
MAX_FUTURE_TOLERANCE_S = 5.0   # the bound a node's setting may not exceed, s


def future_stamp_problem(stamp_s: float, now_s: Optional[float], tolerance_s: float) -> Optional[str]:
    """Why a sample stamped ``stamp_s`` is rejected at ``now_s`` of the receiving clock (ahead
    by more than ``tolerance_s``), else None; ``now_s`` None: no clock yet, no check."""
    if now_s is None or stamp_s - now_s <= tolerance_s:
        return None
    return f'stamped {stamp_s - now_s:.1f} s ahead of the clock (tolerance {tolerance_s:g} s)'


class SteadyFreshness:
    """Steady time since the last valid input; ``clock`` None: off."""

    def __init__(self, clock: Optional[SteadyClock] = None) -> None:
        self.clock = clock
        self.last_s: Optional[float] = None   # steady time of the last valid input

    def note(self) -> None:
        """A valid input arrived now."""
        if self.clock is not None:
            self.last_s = self.clock()

    def age_s(self) -> Optional[float]:
        """Steady seconds since the last valid input (None: off, or none yet)."""
        if self.clock is None or self.last_s is None:
            return None
        return self.clock() - self.last_s

    def stale_reason(self, limit_s: float, what: str) -> Optional[str]:
        """Why ``what`` is stale by the steady clock (no valid input for more than
        ``limit_s`` s), else None. None too before the first input: the ROS-time rule
        already says "none received yet"."""
        age = self.age_s()
        if age is None or age <= limit_s:
            return None
        return f'no {what} for {age:.1f} s (steady clock, limit {limit_s:g} s); /clock stopped?'

    def without_clock(self) -> 'SteadyFreshness':
        """A copy that never speaks (for data judged at a fixed time elsewhere)."""
        return SteadyFreshness(None)


_STEADY_REASON = re.compile(r'no .+ for (?P<age>\d+(?:\.\d+)?) s \(steady clock, limit ')


def steady_age_in_reason(reason: str) -> Optional[float]:
    """The steady age (s) a :meth:`SteadyFreshness.stale_reason` names in ``reason``, None
    when it names none: a replay sets its steady clock apart by it to make that STALE again."""
    found = _STEADY_REASON.search(reason)
    return float(found.group('age')) if found else None
