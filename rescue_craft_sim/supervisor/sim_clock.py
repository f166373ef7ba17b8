"""The simulated clock of ``rescue-craft-sim graph --sim-time``, held back by the slowest node.

A graph run faster than real time (``--rate-factor``) is only honest if every node keeps up:
a motion publisher that falls more than a few seconds behind its clock skips samples (it
publishes at most ``sample_grid.MOTION_MAX_BATCH_S`` per tick after a clock jump), and a consumer that falls
more than the sensor QoS depth behind (500 samples, 10 s at 50 Hz) has samples overwritten
in its reader's history before it takes them. On two loaded cores both happened: a x10
recording lost 40 % of the motion samples in one run.

So the clock is governed, not free-running. Each node of a sim-time graph reports its
*progress* (the newest simulated time up to which it has done its work: the stamp of the
newest sample it published or processed, see ``ros/sim_progress.py``), and the clock
never leads the slowest *active* node by more than ``max_lead_s``. A node is active while
its reports keep coming (within ``report_timeout_s`` of wall time); one that is idle (no
input), stuck or dead stops reporting and stops holding the clock after that timeout, so
the fail-safe rules (STALE when motion stops) still see time pass. The clock runs at most
``rate_factor`` times the wall clock and never backwards; after a hold it does not race
to catch up (each step is at most ``rate_factor`` x the wall time since the last one).

Pure (no rclpy): ``ros/nodes/graph_driver.py`` calls it on every /clock tick.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, Optional, Tuple

DEFAULT_MAX_LEAD_S = 1.0
"""Simulated seconds the clock may lead the slowest active node. A node's lag behind the
clock is then at most this (its reports can only understate its progress), which keeps it
below the advisor's 1.8 s stale limit, so a slow machine slows the run down instead of
making the advisory STALE. A producer publishing on a grid (fpso_motion every 20 ms, the
wave radar every 2.5 s: ``ros/grid_timer.py``) reports progress up to its next grid
point, so its period does not hold the clock.
"""

DEFAULT_REPORT_TIMEOUT_S = 1.0
"""Wall seconds after its last report that a node stops holding the clock (idle, stuck or dead)."""


@dataclass
class ClockGovernor:
    """Next value of the simulated clock from the wall clock and the nodes' progress."""

    rate_factor: float
    max_lead_s: float = DEFAULT_MAX_LEAD_S
    report_timeout_s: float = DEFAULT_REPORT_TIMEOUT_S
    clock_s: float = 0.0
    """Simulated time since the start of the run, s (what the driver adds to its start offset)."""
    _progress: Dict[str, Tuple[float, float]] = field(default_factory=dict)  # node -> (sim s, wall s)
    _last_wall_s: Optional[float] = None
    holder: Optional[str] = None
    """The node holding the clock back at the last step, or None."""
    held_by: Dict[str, float] = field(default_factory=dict)
    """Wall seconds each node has held the clock back, s."""

    def __post_init__(self) -> None:
        for name in ('rate_factor', 'max_lead_s', 'report_timeout_s'):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and 0.0 < float(value) < float('inf')):
                raise ValueError(f'ClockGovernor: {name} must be a finite number > 0, got {value!r}')

    @property
    def held_wall_s(self) -> float:
        """Wall time during which a node held the clock below the rate factor, s."""
        return sum(self.held_by.values())

    def report(self, node: str, progress_s: float, wall_s: float) -> None:
        """Node ``node`` has done its work up to simulated time ``progress_s`` (run time, s)."""
        if progress_s != progress_s:   # NaN: ignore rather than hold the clock for ever
            return
        # the latest report wins, also a lower one: a respawned node starts from its new clock
        self._progress[node] = (float(progress_s), float(wall_s))

    def active(self, wall_s: float) -> Dict[str, float]:
        """{node: progress, s} of the nodes that reported within ``report_timeout_s``."""
        return {node: sim_s for node, (sim_s, seen_s) in self._progress.items()
                if wall_s - seen_s <= self.report_timeout_s}

    def step(self, wall_s: float) -> float:
        """Advance to wall time ``wall_s`` (monotonic, s); returns the new ``clock_s``."""
        if self._last_wall_s is None:
            self._last_wall_s = wall_s
            return self.clock_s
        dt_wall = max(0.0, wall_s - self._last_wall_s)
        self._last_wall_s = wall_s
        free = self.clock_s + self.rate_factor * dt_wall
        active = self.active(wall_s)
        self.holder = None
        target = free
        if active:
            slowest = min(active, key=active.__getitem__)
            bound = active[slowest] + self.max_lead_s
            if bound < free:
                target = bound
                self.holder = slowest
                self.held_by[slowest] = self.held_by.get(slowest, 0.0) + dt_wall
        self.clock_s = max(self.clock_s, target)
        return self.clock_s
