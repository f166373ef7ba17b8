"""The advisor's motion window is a preallocated ring buffer that gives exactly the samples
the rolling deque gave (decision/motion_window.py)."""
from __future__ import annotations

from collections import deque

import numpy as np

from rescue_craft_sim.decision.motion_window import NOMINAL_RATE_HZ, MotionWindow, ring_capacity


class DequeWindow:
    """The previous storage: one row per sample in a deque, trimmed by the same rule."""

    def __init__(self, max_window_s: float, max_gap_s: float) -> None:
        self.max_window_s, self.max_gap_s = max_window_s, max_gap_s
        self.rows: deque = deque()
        self.last = None

    def add(self, row: np.ndarray) -> None:
        t = float(row[0])
        if self.last is not None:
            if t <= self.last:
                return
            if t - self.last > self.max_gap_s:
                self.rows.clear()
        self.rows.append(row)
        self.last = t
        while self.rows and t - self.rows[0][0] > self.max_window_s:
            self.rows.popleft()

    def arrays(self):
        data = np.array(self.rows) if self.rows else np.empty((0, 10))
        return data[:, 0], data[:, 1:4].T


def _sample(rng: np.random.Generator, t: float) -> np.ndarray:
    return np.concatenate([[t], rng.normal(0.0, 0.01, 9)])


def test_ring_buffer_gives_the_deque_windows_samples_through_wraps_gaps_and_a_faster_source():
    rng = np.random.default_rng(7)
    ring = MotionWindow(20.0, 1.0, 1.8)
    reference = DequeWindow(20.0, 1.0)
    t = 0.0
    for step in range(6000):
        if step == 2500:
            t += 3.0                      # a gap: both restart the window
        dt = 0.02 if step < 4000 else 0.005   # then a 200 Hz source: the ring grows
        t += dt
        row = _sample(rng, t)
        assert ring.add(row[0], row[1:4], row[4:7], row[7:10])
        reference.add(row)
        if step % 97 == 0 or step == 5999:
            t_ring, x_ring = ring.arrays()
            t_ref, x_ref = reference.arrays()
            assert np.array_equal(t_ring, t_ref) and np.array_equal(x_ring, x_ref)
            assert ring.window_s == (t_ref[-1] - t_ref[0] if len(t_ref) > 1 else 0.0)
    assert ring.window_restarts == 1
    snapshot = ring.snapshot()
    assert np.array_equal(snapshot.arrays()[0], reference.arrays()[0])
    assert snapshot.buffer_bytes == snapshot.samples_held * 10 * 8   # only the held rows travel


def test_the_buffer_is_allocated_once_for_the_full_window():
    window = MotionWindow(1800.0, 1.0, 1.8)
    allocated = window.buffer_bytes
    assert allocated == ring_capacity(1800.0) * 10 * 8 and allocated < 7.3e6   # 1800 s at 50 Hz
    rng = np.random.default_rng(1)
    for k in range(1, int(2000 * NOMINAL_RATE_HZ)):    # more than a full window at 50 Hz
        row = _sample(rng, k / NOMINAL_RATE_HZ)
        window.add(row[0], row[1:4], row[4:7], row[7:10])
    assert window.buffer_bytes == allocated
    assert 1799.9 < window.window_s <= 1800.0


def test_a_shorter_window_setting_keeps_the_samples_until_the_next_one_trims_them():
    window = MotionWindow(100.0, 1.0, 1.8)
    rng = np.random.default_rng(2)
    for k in range(1, 4000):
        row = _sample(rng, k * 0.02)
        window.add(row[0], row[1:4], row[4:7], row[7:10])
    held = window.samples_held
    window.resize(10.0)
    assert window.samples_held == held
    row = _sample(rng, 4000 * 0.02)
    window.add(row[0], row[1:4], row[4:7], row[7:10])
    assert window.window_s <= 10.0
