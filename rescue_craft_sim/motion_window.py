"""The advisor's rolling window of FPSO CoG motion: buffer, validity, staleness, gaps (pure core).

:class:`MotionWindow` accepts a sample only when it is finite, physically plausible
(:class:`rescue_craft_sim.plausibility.MotionBounds`: config/plausibility.yaml), not ahead
of the receiving clock by more than ``future_tolerance_s`` and after the last accepted one;
everything else is rejected and
counted by cause. A gap longer than ``max_gap_s`` restarts the window. Staleness
(:meth:`MotionWindow.stale_reason`) is judged against ``stale_after_s`` and an input
fault the wrapper reports (e.g. a second publisher on a motion topic).

The counters are published as advisory values (:meth:`MotionWindow.input_values`), built
once here for every advisory (prediction, STALE, placeholder, heartbeat).
"""
from __future__ import annotations

import copy
import math
from collections import deque
from typing import Deque, Dict, Optional, Sequence, Tuple

import numpy as np

from .plausibility import MotionBounds, load_motion_bounds

REJECTION_CAUSES = ('non_finite', 'out_of_order', 'future_stamp', 'implausible')


class MotionWindow:
    """Contiguous window of valid FPSO CoG samples with its counters (see the module doc)."""

    def __init__(self, max_window_s: float, max_gap_s: float, stale_after_s: float,
                 future_tolerance_s: float = math.inf, bounds: Optional[MotionBounds] = None) -> None:
        self.max_window_s = max_window_s
        self.max_gap_s = max_gap_s
        self.stale_after_s = stale_after_s
        self.future_tolerance_s = future_tolerance_s
        self.bounds = bounds if bounds is not None else load_motion_bounds()
        self._samples: Deque[np.ndarray] = deque()
        self.accepted = 0
        self.rejected: Dict[str, int] = {cause: 0 for cause in REJECTION_CAUSES}
        self.window_restarts = 0
        self.last_valid_stamp_s: Optional[float] = None
        self.last_rejection: Optional[str] = None     # why the newest rejected sample was rejected
        self.input_fault: Optional[str] = None        # set by the wrapper (e.g. two publishers)
        self._rejections_at_valid = 0                 # rejections counted when the last sample was accepted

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
        if now_s is not None and t - now_s > self.future_tolerance_s:
            return self._reject('future_stamp', f'stamped {t - now_s:.1f} s ahead of the clock '
                                f'(tolerance {self.future_tolerance_s:g} s)')
        implausible = self.bounds.violation(row.tolist())
        if implausible is not None:
            return self._reject('implausible', f'implausible: {implausible}')
        if self.last_valid_stamp_s is not None:
            if t <= self.last_valid_stamp_s:
                return self._reject('out_of_order', 'stamp not after the last accepted one')
            if t - self.last_valid_stamp_s > self.max_gap_s:
                self._samples.clear()  # a gap breaks the record: start a new window
                self.window_restarts += 1
        self._samples.append(row)
        self.last_valid_stamp_s = t
        while self._samples and t - self._samples[0][0] > self.max_window_s:
            self._samples.popleft()
        self.accepted += 1
        self._rejections_at_valid = sum(self.rejected.values())
        return True

    @property
    def window_s(self) -> float:
        """Length of the contiguous window held (s)."""
        return float(self._samples[-1][0] - self._samples[0][0]) if len(self._samples) > 1 else 0.0

    def arrays(self) -> Tuple[np.ndarray, np.ndarray]:
        """(time_s (n,), displacement (3, n)) of the window held."""
        data = np.array(self._samples) if self._samples else np.empty((0, 10))
        return data[:, 0], data[:, 1:4].T

    def snapshot(self) -> 'MotionWindow':
        """A copy that later samples do not change (for a prediction in another process)."""
        clone = copy.copy(self)
        clone._samples = copy.copy(self._samples)
        clone.rejected = dict(self.rejected)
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
                return None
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
