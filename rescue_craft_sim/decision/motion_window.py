"""The advisor's rolling window of FPSO CoG motion: buffer, validity, staleness, gaps (pure core).

:class:`MotionWindow` accepts a sample only when it is finite, physically plausible
(:class:`rescue_craft_sim.vessel.plausibility.MotionBounds`: config/plausibility.yaml), not ahead
of the receiving clock by more than ``future_tolerance_s`` and after the last accepted one;
everything else is rejected and
counted by cause. A gap longer than ``max_gap_s`` restarts the window. Staleness
(:meth:`MotionWindow.stale_reason`) is judged against ``stale_after_s`` twice: the newest
valid stamp against the receiving (ROS) clock, and, with an injected ``steady_clock``
(a node's monotonic clock), the steady time since a valid sample last arrived, so that a
stopped or frozen /clock cannot hold the data fresh (:mod:`rescue_craft_sim.settings.freshness`);
and an input fault the wrapper reports (e.g. a second publisher on a motion topic).

The samples live in one preallocated ``(capacity, 10)`` float array used as a ring buffer
(t, displacement, velocity, acceleration per row): sized for ``max_window_s`` at the nominal
motion rate, so a full window costs 7.2 MB (1800 s at 50 Hz) and no memory per sample, and
a snapshot for a prediction is one compact array copy. A faster source doubles it once.

The counters are published as advisory values (:meth:`MotionWindow.input_values`), built
once here for every advisory (prediction, STALE, placeholder, heartbeat).
"""
from __future__ import annotations

import copy
import math
from typing import Dict, Optional, Sequence, Tuple

import numpy as np

from rescue_craft_sim.settings.freshness import SteadyClock, SteadyFreshness, future_stamp_problem
from rescue_craft_sim.vessel.plausibility import MotionBounds, load_motion_bounds

REJECTION_CAUSES = ('non_finite', 'out_of_order', 'future_stamp', 'implausible')
ROW_FIELDS = 10
"""A sample row: t_s, displacement (3), velocity (3), acceleration (3)."""
NOMINAL_RATE_HZ = 50.0
"""The motion rate the ring buffer is sized for (fpso_motion's ``rate_hz``); a faster source
grows it (doubling), a slower one leaves part of it unused."""


def ring_capacity(max_window_s: float, rate_hz: float = NOMINAL_RATE_HZ) -> int:
    """Rows that hold ``max_window_s`` at ``rate_hz``, both ends included, plus 1 % slack."""
    if not math.isfinite(max_window_s):
        return 1024
    return int(math.ceil(max(max_window_s, 0.0) * rate_hz * 1.01)) + 2


class MotionWindow:
    """Contiguous window of valid FPSO CoG samples with its counters (see the module doc).
    ``steady_clock`` (s, monotonic): None judges staleness by the samples' stamps alone
    (offline replays)."""

    def __init__(self, max_window_s: float, max_gap_s: float, stale_after_s: float,
                 future_tolerance_s: float = math.inf, bounds: Optional[MotionBounds] = None,
                 steady_clock: Optional[SteadyClock] = None) -> None:
        self.max_window_s = max_window_s
        self.max_gap_s = max_gap_s
        self.stale_after_s = stale_after_s
        self.future_tolerance_s = future_tolerance_s
        self.bounds = bounds if bounds is not None else load_motion_bounds()
        self._ring: np.ndarray = np.empty((ring_capacity(max_window_s), ROW_FIELDS))
        self._first = 0                               # row index of the oldest sample
        self._count = 0                               # samples held
        self.accepted = 0
        self.rejected: Dict[str, int] = {cause: 0 for cause in REJECTION_CAUSES}
        self.window_restarts = 0
        self.last_valid_stamp_s: Optional[float] = None
        self.last_rejection: Optional[str] = None     # why the newest rejected sample was rejected
        self.input_fault: Optional[str] = None        # set by the wrapper (e.g. two publishers)
        self._rejections_at_valid = 0                 # rejections counted when the last sample was accepted
        self.steady = SteadyFreshness(steady_clock)   # when a valid sample last arrived, steady time

    # -------------------------------------------------------------------- samples
    def _reject(self, cause: str, why: str) -> bool:
        self.rejected[cause] += 1
        self.last_rejection = why
        return False

    def add(self, t_s: float, displacement: 'Sequence[float] | np.ndarray', velocity: 'Sequence[float] | np.ndarray',
            acceleration: 'Sequence[float] | np.ndarray', now_s: Optional[float] = None) -> bool:
        """One sample; ``now_s`` the receiving clock (None: no clock to compare with yet).
        False (counted by cause) when it is rejected."""
        try:
            row = np.concatenate([[float(t_s)], np.asarray(displacement, dtype=float).reshape(3),
                                  np.asarray(velocity, dtype=float).reshape(3),
                                  np.asarray(acceleration, dtype=float).reshape(3)])
        except (TypeError, ValueError):
            return self._reject('non_finite', 'malformed sample')
        if not np.all(np.isfinite(row)):
            return self._reject('non_finite', 'non-finite value')
        t = float(row[0])
        future = future_stamp_problem(t, now_s, self.future_tolerance_s)
        if future is not None:
            return self._reject('future_stamp', future)
        implausible = self.bounds.violation(row.tolist())
        if implausible is not None:
            return self._reject('implausible', f'implausible: {implausible}')
        if self.last_valid_stamp_s is not None:
            if t <= self.last_valid_stamp_s:
                return self._reject('out_of_order', 'stamp not after the last accepted one')
            if t - self.last_valid_stamp_s > self.max_gap_s:
                self._count = 0  # a gap breaks the record: start a new window
                self._first = 0
                self.window_restarts += 1
        self._append(row)
        self.last_valid_stamp_s = t
        self._drop_older_than(t)
        self.accepted += 1
        self._rejections_at_valid = sum(self.rejected.values())
        self.steady.note()
        return True

    # -------------------------------------------------------------------- the ring buffer
    def _row(self, k: int) -> np.ndarray:
        """The k-th held sample, oldest first (a view)."""
        row: np.ndarray = self._ring[(self._first + k) % len(self._ring)]
        return row

    def _append(self, row: np.ndarray) -> None:
        if self._count == len(self._ring):   # a source faster than the buffer was sized for
            self._ring = np.concatenate([self.rows(), np.empty((max(len(self._ring), 16), ROW_FIELDS))])
            self._first = 0
        self._ring[(self._first + self._count) % len(self._ring)] = row
        self._count += 1

    def _drop_older_than(self, newest_s: float) -> None:
        """Drop the samples more than ``max_window_s`` older than ``newest_s``."""
        while self._count and newest_s - self._row(0)[0] > self.max_window_s:
            self._first = (self._first + 1) % len(self._ring)
            self._count -= 1

    def rows(self) -> np.ndarray:
        """The held samples oldest first, a (n, 10) copy (t_s, displacement, velocity, acceleration)."""
        end = self._first + self._count
        if end <= len(self._ring):
            return self._ring[self._first:end].copy()
        return np.concatenate([self._ring[self._first:], self._ring[:end - len(self._ring)]])

    @property
    def samples_held(self) -> int:
        return self._count

    @property
    def buffer_bytes(self) -> int:
        """Bytes of the preallocated ring buffer (constant while the source keeps its rate)."""
        return int(self._ring.nbytes)

    def resize(self, max_window_s: float) -> None:
        """A new ``max_window_s``: the buffer is re-sized to it, every held sample kept (the
        next sample trims the window, as before the change)."""
        self.max_window_s = max_window_s
        held = self.rows()
        self._ring = np.empty((max(ring_capacity(max_window_s), len(held)), ROW_FIELDS))
        self._ring[:len(held)] = held
        self._first, self._count = 0, len(held)

    @property
    def window_s(self) -> float:
        """Length of the contiguous window held (s)."""
        return float(self._row(self._count - 1)[0] - self._row(0)[0]) if self._count > 1 else 0.0

    def arrays(self) -> Tuple[np.ndarray, np.ndarray]:
        """(time_s (n,), displacement (3, n)) of the window held."""
        data = self.rows()
        return data[:, 0], data[:, 1:4].T

    def snapshot(self) -> 'MotionWindow':
        """A copy that later samples do not change (for a prediction in another process),
        judged by its stamps alone: the prediction runs at the ROS time it was started for,
        and its wrapper checks the steady clock again when it finishes."""
        clone = copy.copy(self)
        clone._ring, clone._first = self.rows(), 0   # compact: only the held rows travel to the worker
        clone.rejected = dict(self.rejected)
        clone.steady = self.steady.without_clock()
        return clone

    # -------------------------------------------------------------------- staleness
    def stale_reason(self, now_s: float) -> Optional[str]:
        """Why the data are not fresh at ``now_s`` (a STALE advisory's reason), else None."""
        if self.input_fault is not None:
            return f'STALE: {self.input_fault}'
        if self.last_valid_stamp_s is None:
            reason = 'STALE: no valid FPSO motion received yet'
        else:
            age = now_s - self.last_valid_stamp_s
            if math.isfinite(now_s) and abs(age) <= self.stale_after_s:
                steady = self.steady.stale_reason(self.stale_after_s, 'valid FPSO motion')
                if steady is None:
                    return None
                reason = f'STALE: {steady}'
            else:
                reason = (f'STALE: last valid FPSO motion sample is {age:.1f} s old '
                          f'(limit {self.stale_after_s:g} s)')
        if self.last_rejection is not None and sum(self.rejected.values()) > self._rejections_at_valid:
            reason += f'; newest samples rejected: {self.last_rejection}'
        return reason

    # -------------------------------------------------------------------- values
    def input_values(self, now_s: float, between: Optional[Dict[str, str]] = None) -> Dict[str, str]:
        """The input counters as advisory values (strings), the same in every advisory;
        ``between`` goes after ``window_s`` (the advisor's ``min_window_s``)."""
        age = math.nan if self.last_valid_stamp_s is None else now_s - self.last_valid_stamp_s
        values = {'input_age_s': f'{age:.3f}', 'window_s': f'{self.window_s:.1f}'}
        values.update(between or {})
        values.update({'samples_accepted': str(self.accepted),
                       'rejected_non_finite': str(self.rejected['non_finite']),
                       'rejected_out_of_order': str(self.rejected['out_of_order']),
                       'window_restarts': str(self.window_restarts)})
        for cause in ('future_stamp', 'implausible'):   # only once it happened (older bags lack them)
            if self.rejected[cause]:
                values[f'rejected_{cause}'] = str(self.rejected[cause])
        if self.input_fault is not None:
            values['input_fault'] = self.input_fault
        return values
