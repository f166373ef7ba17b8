"""A launch_advisor core (:class:`~rescue_craft_sim.live.advisor.AdvisorCore`) on a manual clock,
fed still FPSO motion at 10 Hz, keeping what it publishes in the order the node would: the
driver of the in-process tests of what follows the advisory (the lee advice, the recovery
advisory). No DDS."""
from __future__ import annotations

from typing import Any, Dict, List, Optional

import numpy as np

from rescue_craft_sim.decision.advisory import Advisory, load_advisor_settings
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.live.advisor import AdvisorCore, load_advisor_node_settings
from rescue_craft_sim.live.clock import ManualClock
from rescue_craft_sim.sea.sea_states import SeaState


class AdvisorFeed:
    """``published``: (kind, Advisory) with kind ``advisory``, ``heartbeat`` (only with
    ``heartbeats``; otherwise a heartbeat copy is not kept), ``lee`` or ``recovery``."""

    def __init__(self, n_runs: int, node: Dict[str, Any], sea: SeaState, *, seed: int, sea_state_input: str,
                 heartbeats: bool = False, **core_options: Any) -> None:
        settings = load_advisor_settings(overrides={'n_runs': n_runs, 'seed': seed, 'period_s': 600.0,
                                                    'source': 'sea_state'})
        node_settings = load_advisor_node_settings(overrides={'sea_state_input': sea_state_input, **node})
        self.clock = ManualClock(1.0)
        self.heartbeats = heartbeats
        self.core = AdvisorCore(settings, node_settings, sea, self.clock, **core_options)
        self.published: List[tuple] = []
        self.take(self.core.on_start())

    def take(self, step: Any) -> None:
        self.published += [('heartbeat' if s.heartbeat else 'advisory', s.advisory) for s in step.sent
                           if self.heartbeats or not s.heartbeat]
        self.published += [('lee', status) for status in step.lee]
        self.published += [('recovery', status) for status in step.recovery]

    def run(self, until_s: float, motion: Optional[float] = 0.0) -> None:
        """Step the clock by 0.1 s to ``until_s``, each step a motion sample of ``motion`` (m, m/s,
        m/s² in every component; None: no sample, the motion stops) and a check."""
        while self.clock.now < until_s:
            self.clock.set(self.clock.now + 0.1)
            if motion is not None:
                self.core.on_motion(self.clock.now, np.full(3, motion), np.zeros(3), np.zeros(3))
            self.take(self.core.on_check())

    def last(self, kind: str) -> Advisory:
        return [a for k, a in self.published if k == kind][-1]

    def kinds(self, start: int = 0) -> List[str]:
        return [kind for kind, _ in self.published[start:]]

    def follow_up_when_the_motion_stops(self, kind: str) -> Advisory:
        """Stop the motion for 3 s: the advisory goes STALE, and the follow-up ``kind`` (``lee``
        or ``recovery``, one rule: live/follow_up.py) must go STALE in the same step, right after
        it, saying why; returns that follow-up."""
        before = len(self.published)
        self.run(self.clock.now + 3.0, motion=None)
        after = self.published[before:]
        stale_at = next(i for i, (k, a) in enumerate(after) if k == 'advisory' and a.level == Level.STALE)
        follow_kind, follow_up = after[stale_at + 1]
        assert follow_kind == kind and follow_up.level == Level.STALE, (follow_kind, follow_up)
        assert follow_up.reason.startswith('STALE: the advisory is STALE ('), follow_up.reason
        assert self.last(kind).level == Level.STALE
        return follow_up
