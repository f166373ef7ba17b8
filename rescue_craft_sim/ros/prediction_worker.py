"""The worker process of a node's slow work: the advisor's Monte-Carlo ensemble, the launch
window's search.

A :class:`PredictionWorker` is one ``spawn`` process (it starts clean, without the node's DDS
threads) that imports the core and the compiled kernels once, runs at a lower priority than
the motion chain, and dies with its node however the node ends. ``launch_advisor`` and
``launch_window`` each own one.
"""
from __future__ import annotations

import mmap
import multiprocessing
import os
import signal
import tempfile
import threading
from concurrent.futures import Future, ProcessPoolExecutor
from typing import Any, Callable, Optional, Tuple

import numpy as np

from rescue_craft_sim.decision.advisory import Advisory, LaunchAdvisor
from rescue_craft_sim.supervisor.graph import set_parent_death_signal


WORKER_NICENESS = 10  # the ensemble yields the CPU to the motion chain (real-time first)
FOLLOW_UP_NICENESS = 15
"""The launch's follow-ups (the lee advice, the recovery advisory, the lift window's searches)
yield the CPU to the launch advisory's prediction and the launch window: in the graph a lift
window search took as much CPU as the advisory's prediction (docs/recovery.md)."""


def _die_with_parent() -> None:
    """Linux: the kernel kills this worker when the node process ends, however it ends."""
    set_parent_death_signal(signal.SIGKILL)


def warm_up_worker(niceness: int = WORKER_NICENESS) -> int:
    """In the worker, before the first prediction: tie its life to the node's, lower its
    priority (by ``niceness``), load the core and the compiled kernels. Returns the worker's pid."""
    _die_with_parent()
    try:
        os.nice(niceness)
    except OSError:
        pass
    from rescue_craft_sim.craft import simulation  # noqa: F401 - the core and its compiled kernels
    return os.getpid()


class ProgressSlot:
    """How far the worker's prediction has got, in one 64-bit word of memory the node and its
    worker share: a small file (under /dev/shm where there is one) that each maps, passed to
    the spawned worker by its path, a plain string. (A multiprocessing.Array's lock is a
    named semaphore the node's exit removes, so a worker still starting when a node quits at
    start-up died unpickling it, with a traceback.) The worker unlinks the path once it has
    mapped it; the node unlinks it on close if the worker never did. One aligned 64-bit
    store or load is whole, so no lock: the word packs the prediction's id and both counts."""

    COUNT_BITS = 21   # runs done and runs: AdvisorSettings.n_runs <= 100 000 < 2**21
    _MASK = (1 << COUNT_BITS) - 1
    _ID_MASK = (1 << (64 - 1 - 2 * COUNT_BITS)) - 1   # the sign bit stays clear

    def __init__(self, path: str, fd: int, create: bool) -> None:
        """Map the open file ``fd`` (closed here) at ``path``; :meth:`create` or :meth:`attach`."""
        self.path = path
        try:
            if create:
                os.ftruncate(fd, mmap.PAGESIZE)
            self._map = mmap.mmap(fd, mmap.PAGESIZE)
        finally:
            os.close(fd)
        self._word = np.frombuffer(self._map, dtype=np.int64, count=1)
        if create:
            self._word[0] = -1   # no prediction yet

    @classmethod
    def create(cls) -> 'ProgressSlot':
        """A new slot (the node's), in a new file readable by this user only."""
        folder = '/dev/shm' if os.path.isdir('/dev/shm') and os.access('/dev/shm', os.W_OK) else None
        fd, path = tempfile.mkstemp(prefix='rescue_craft_sim_progress_', dir=folder)
        return cls(path, fd, create=True)

    @classmethod
    def attach(cls, path: str) -> 'ProgressSlot':
        """The slot at ``path`` (the worker's); OSError when it is gone."""
        return cls(path, os.open(path, os.O_RDWR), create=False)

    def write(self, prediction_id: int, runs_done: int, runs: int) -> None:
        self._word[0] = ((int(prediction_id) & self._ID_MASK) << (2 * self.COUNT_BITS)
                         | (int(runs_done) & self._MASK) << self.COUNT_BITS | (int(runs) & self._MASK))

    def read(self, prediction_id: int) -> Optional[Tuple[int, int]]:
        """(runs done, runs) last written for ``prediction_id``, or None."""
        word = int(self._word[0])
        if word < 0 or word >> (2 * self.COUNT_BITS) != int(prediction_id) & self._ID_MASK:
            return None
        return (word >> self.COUNT_BITS) & self._MASK, word & self._MASK

    def unlink(self) -> None:
        try:
            os.unlink(self.path)
        except FileNotFoundError:
            pass


_progress_slot: Optional[ProgressSlot] = None
"""In the worker: where :func:`predict_in_worker` writes the progress (None: not reported)."""


def _attach_progress_slot(path: str) -> None:
    """The worker's initializer: map the node's progress slot, then unlink its path (the two
    mappings are all that is needed). A node already gone: the predictions go unreported."""
    global _progress_slot
    try:
        _progress_slot = ProgressSlot.attach(path)
    except OSError:
        _progress_slot = None
        return
    _progress_slot.unlink()


def predict_in_worker(advisor: LaunchAdvisor, now_s: float, prediction_id: int = 0) -> Advisory:
    """Runs in the worker process: the prediction of ``advisor`` (a snapshot) at ``now_s``;
    its progress goes to the shared slot under ``prediction_id`` (a store, no call back)."""
    slot = _progress_slot

    def report(runs_done: int, runs: int) -> None:
        assert slot is not None
        slot.write(prediction_id, runs_done, runs)

    return advisor.predict(now_s, progress=report if slot is not None else None)


class PredictionWorker:
    """One worker process: the Monte-Carlo ensemble runs there, so it never holds this
    node's GIL and motion callbacks keep flowing (a thread would starve them for seconds).
    'spawn': the worker starts clean, without this process's DDS threads. The worker's pid
    comes from its own warm-up call (no private pool attributes). A running prediction's
    progress is in shared memory (:meth:`progress`): reading it costs the worker nothing.
    ``niceness``: how far below the node it runs (the advisor's lee worker runs below its
    prediction worker)."""

    def __init__(self, niceness: int = WORKER_NICENESS) -> None:
        self._progress = ProgressSlot.create()
        self._pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context('spawn'),
                                         initializer=_attach_progress_slot, initargs=(self._progress.path,))
        self._pid: Future = self._pool.submit(warm_up_worker, niceness)  # import the core and the kernels now

    def submit(self, fn: Callable[..., Any], *args: Any) -> Future:
        """Run ``fn(*args)`` in the worker (a prediction, a window search)."""
        return self._pool.submit(fn, *args)

    def progress(self, prediction_id: int) -> Optional[Tuple[int, int]]:
        """(runs done, runs) the worker last reported for prediction ``prediction_id``, or None."""
        return self._progress.read(prediction_id)

    def kill(self) -> None:
        """End the worker at once (it holds no state worth keeping) and let the pool tidy up
        (left running, its thread trips over closed pipes at exit), never waiting long."""
        if self._pid.done() and not self._pid.cancelled() and self._pid.exception() is None:
            try:
                os.kill(self._pid.result(), signal.SIGKILL)
            except ProcessLookupError:
                pass
        closer = threading.Thread(target=self._pool.shutdown, kwargs={'wait': True, 'cancel_futures': True},
                                  daemon=True)
        closer.start()
        closer.join(timeout=2.0)
        self._progress.unlink()   # if the worker never started to unlink it
