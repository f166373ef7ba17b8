"""``bag_recorder/ready``: the recorder tells the graph's clock whether its recording can begin.

``rescue-craft-sim graph --record`` must not start the session before the recorder's
subscriptions have matched their publishers: a reliable, volatile sample published before
the match never reaches the recorder. The driver's count of nodes on /clock did not ensure
it: the recorder's /clock subscription exists before its topic subscriptions, which come
from discovery rounds 0.5 s of wall time apart, 5 s of simulated time at x10 (a fresh-clone
CI bag began /fpso/odom 0.94 s and /wire/tension 5.8 s of simulated time after the launch's
first sample; docs/bags.md has the race reproduced).

So ``bag_recorder`` publishes its state on ``~/ready`` (``/bag_recorder/ready``, under the
graph's namespace with ``--namespace``), every ``REPORT_PERIOD_S`` of wall time, as a
``std_msgs/String`` holding one JSON object: ``ready`` (bool: it records at least one
topic and every topic it records, or was told to record, has matched at least one
publisher), ``recording`` (topics subscribed) and ``unmatched`` (topics without a matched
publisher, or listed in ``topics`` but not published yet). ``graph_driver`` with
``wait_for_recorder`` holds the session's start (on sim time: ``/clock`` at its start
value) until a report that arrived after the rest of the graph was up says ``ready``, at
most ``recorder_timeout_s`` of wall time.

The report is not a ``/sim_progress`` header because the driver must also name the
unmatched topics when it gives up waiting, and it must not miss it: reliable,
transient-local (``qos.LATCHED``).
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import List, Sequence

from std_msgs.msg import String

from rescue_craft_sim.settings import topics

READY_TOPIC = topics.RECORDER_READY
"""The report's topic as the driver names it (relative: it follows ``--namespace``); the
recorder publishes on ``~/ready``, the same name for a node called ``bag_recorder``."""


@dataclass(frozen=True)
class RecorderReadiness:
    """One report of the recorder: whether every topic it records has matched a publisher."""

    ready: bool
    recording: List[str] = field(default_factory=list)
    unmatched: List[str] = field(default_factory=list)

    def to_message(self) -> String:
        return String(data=json.dumps({'ready': self.ready, 'recording': list(self.recording),
                                       'unmatched': list(self.unmatched)}))

    @classmethod
    def from_message(cls, msg: String) -> 'RecorderReadiness':
        """The report in ``msg``; a malformed one reads as not ready (never starts the clock early)."""
        try:
            data = json.loads(msg.data)
            return cls(data['ready'] is True, [str(t) for t in data.get('recording', [])],
                       [str(t) for t in data.get('unmatched', [])])
        except (ValueError, KeyError, TypeError, AttributeError):
            return cls(False, [], [f'(unreadable report {msg.data[:60]!r})'])


def readiness(matched_publishers: Sequence[tuple], missing: Sequence[str]) -> RecorderReadiness:
    """From ``(topic, matched publisher count)`` of every subscription and the ``missing``
    topics (to be recorded, not subscribed yet): ready when something is recorded, nothing
    is missing and every subscription has matched at least one publisher."""
    recording = sorted(topic for topic, _count in matched_publishers)
    unmatched = sorted({topic for topic, count in matched_publishers if count < 1} | set(missing))
    return RecorderReadiness(bool(recording) and not unmatched, recording, unmatched)
