"""What every node's core shares: the clock it reads, the timers it declares, its parameter groups (pure core).

A core never asks the operating system the time: it is given a :class:`Clock` with two
readings, ``now_s`` (the ROS time: simulated under ``use_sim_time``, 0 before the first
``/clock``) and ``steady_s`` (monotonic seconds; what paces republishing and heartbeats and
judges staleness when ``/clock`` stops). A node gives it its ROS clock and
``time.monotonic`` (``ros/runtime.NodeClock``); the offline replay harness and the tests a
:class:`ManualClock` they set themselves.

A core also says which timers it needs (:class:`TimerSpec`: period and the method to call);
the node makes them ROS timers, the harness ticks them on simulated time. Neither keeps a
list of its own. And it names the groups of the node's ROS parameters
(:class:`ParameterSchema`): the settings classes whose schemas make the parameter specs.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Optional, Protocol, Tuple

from rescue_craft_sim.settings.config_io import schema


class Clock(Protocol):
    """What a core reads the time from (module doc)."""

    def now_s(self) -> float:
        """ROS time, s."""

    def steady_s(self) -> float:
        """Steady (monotonic) time, s."""


class ManualClock:
    """A clock set by hand (the replay harness, tests). ``steady_s`` follows ``now_s`` (ideal
    simulated time: the ROS clock never stops) unless ``steady`` is set apart."""

    def __init__(self, now: float = 0.0, steady: Optional[float] = None) -> None:
        self.now = float(now)
        self.steady = steady

    def set(self, now: float, steady: Optional[float] = None) -> None:
        self.now = float(now)
        if steady is not None:
            self.steady = float(steady)

    def now_s(self) -> float:
        return self.now

    def steady_s(self) -> float:
        return self.now if self.steady is None else self.steady


@dataclass(frozen=True)
class TimerSpec:
    """A timer a core needs: every ``period_s`` call ``callback`` (no arguments; it reads the
    core's clock and returns what to publish). ``steady_too``: the node also runs it on a
    steady-clock timer, so a stopped ``/clock`` cannot stop it (a safety check)."""
    name: str
    period_s: float
    callback: Callable[[], object]
    steady_too: bool = False


@dataclass(frozen=True)
class ParameterSchema:
    """One group of a node's ROS parameters: the settings class whose schema makes their
    specs, the defaults (``base``), where the defaults come from, and whether the whole
    group is read-only at run time."""
    cls: type
    base: Any
    source: str
    read_only: bool = False

    @property
    def names(self) -> Tuple[str, ...]:
        return schema_names(self.cls)


def schema_names(cls: type) -> Tuple[str, ...]:
    """The setting names of a settings class (its schema's order)."""
    return tuple(item.name for item in schema(cls))
