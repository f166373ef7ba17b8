"""The chaos run's pure core: the seeded fault schedule, the trace an outside probe records,
and the invariants judged on it (no rclpy; scripts/chaos.py runs the graph and the probe).

Times: ``wall`` is ``time.monotonic()`` (one clock for every process of this machine), ``sim``
the graph's ROS time (``/clock`` under ``--sim-time``), s.

The invariants (:func:`evaluate`), each one row of the table:

- *no GO on old motion*: every advisory that allows a launch (GO, CAUTION) was sent while the
  newest FPSO motion sample that existed then was at most ``MAX_MOTION_AGE_S`` old (sim);
- *STALE on motion loss*: after the motion source stops (a fault on fpso_motion, or any gap in
  the motion stamps beyond ``MAX_MOTION_AGE_S``), the advisory is STALE within
  ``MAX_MOTION_AGE_S`` (sim) of the last sample;
- *fresh advisory after recovery*: after each fault's recovery (restart or SIGCONT) a
  non-STALE advisory from a prediction started after it arrives;
- *bags verify after recorder kills*: every bag folder a killed recorder left passes
  ``bag-verify`` (and so does every other one at the end);
- *malformed motion brings no node down*: each burst of malformed FPSO motion (non-finite
  values from a second publisher) was sent and no node died in the ``MALFORMED_QUIET_S`` after it;
- *flat memory*: no node's RSS (its processes together) rises from the middle to the last
  third of the run by more than ``max(FLAT_MEMORY_MB, FLAT_MEMORY_FRACTION`` x its middle-third
  peak); no process outlives its node.
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.settings.node_names import GRAPH_NODES, WINDOW_NODES

MAX_MOTION_AGE_S = 2.0
"""The fail-safe promise: no GO on motion older than this, STALE within it of losing the motion (sim s)."""
ARRIVAL_GRACE_WALL_S = 0.5
"""A motion sample counts as existing when an advisory was sent if the probe received it at most
this long (wall) after the advisory: the probe's own scheduling must not fake an old motion."""
FLAT_MEMORY_MB = 25.0
FLAT_MEMORY_FRACTION = 0.10
"""The rise allowed between the middle and the last third: memory that comes and goes with a
prediction or a search is no leak (one copy of the advisor's full motion window is 7.2 MB, a
prediction worker grew 116 -> 296 MB as its ensembles started, docs/ros_interface.md "Soak").
A chaos run lasts minutes; a slow leak is the soak's to find (scripts/soak.py), not this row's."""

CHAOS_TARGETS = GRAPH_NODES + WINDOW_NODES + ('bag_recorder', 'bridge_display', 'bridge_alerts', 'ship_sensors')
"""bridge_alerts runs under the graph (``--alerts``), which restarts it; the chaos script
starts and restarts the display and ship_sensors (fed HDT lines over UDP) itself."""
CHAOS_NODES: Dict[str, str] = {node.rsplit('_', 1)[1]: node for node in CHAOS_TARGETS}
"""The chaos run's targets by their short names (the last word: motion, advisor, recorder, ...)."""
ACTIONS = ('kill', 'stop')
"""SIGKILL (the graph, or for the display the chaos script, restarts it), or SIGSTOP then SIGCONT."""
MALFORMED = ('fpso_motion', 'malformed')
"""The third kind of fault: a burst of malformed FPSO motion (non-finite values), from a second
publisher that the probe creates for it and removes again."""
MALFORMED_QUIET_S = 10.0
"""No node may die within this long (wall) after a malformed burst."""
KILL_RESTART_S = 60.0
"""A restart this long (wall) after a kill of the same node is that kill's (the graph's backoff
grows to 16 s; a loaded machine starts a node slowly)."""
LAUNCH_LEVELS = (Level.GO, Level.CAUTION)
"""Advisory levels under which a crew may launch."""


# ----------------------------------------------------------------------------- the schedule

@dataclass(frozen=True)
class Fault:
    at_s: float          # wall s after the run's start
    node: str            # node name (fpso_motion, ...)
    action: str          # 'kill' or 'stop'
    stop_s: float = 0.0  # how long a stopped node stays stopped, wall s


def fault_schedule(seed: int, duration_s: float, period_min_s: float, period_max_s: float,
                   nodes: Sequence[str] = tuple(CHAOS_NODES.values()), must: Sequence[Tuple[str, str]] = (),
                   first_at_s: Optional[float] = None, quiet_end_s: Optional[float] = None,
                   stop_range_s: Tuple[float, float] = (3.0, 10.0)) -> List[Fault]:
    """Faults every ``period_min_s``..``period_max_s`` (uniform, seeded), none in the last
    ``quiet_end_s`` (default: ``period_min_s``, at least 30 s) so that the last recovery is
    seen. Targets are dealt from a shuffled deck of every (node, action) pair and
    :data:`MALFORMED`, ``must`` pairs first (in a shuffled order), so that a short run still
    covers what it must."""
    if not 0 < period_min_s <= period_max_s:
        raise ValueError(f'period {period_min_s}..{period_max_s} s: need 0 < min <= max')
    rng = random.Random(seed)
    quiet = max(period_min_s, 30.0) if quiet_end_s is None else quiet_end_s
    musts = list(must)
    for node, action in musts:
        if (node, action) != MALFORMED and (node not in nodes or action not in ACTIONS):
            raise ValueError(f'{node}:{action}: not a chaos target (nodes {", ".join(nodes)}; actions kill, stop)')
    rng.shuffle(musts)
    deck: List[Tuple[str, str]] = []
    faults: List[Fault] = []
    t = rng.uniform(period_min_s, period_max_s) if first_at_s is None else first_at_s
    while t <= duration_s - quiet:
        if musts:
            node, action = musts.pop(0)
        else:
            if not deck:
                deck = [(n, a) for n in nodes for a in ACTIONS] + ([MALFORMED] if MALFORMED[0] in nodes else [])
                rng.shuffle(deck)
            node, action = deck.pop()
        stop_s = rng.uniform(*stop_range_s) if action == 'stop' else 0.0
        faults.append(Fault(round(t, 3), node, action, round(stop_s, 3)))
        t += rng.uniform(period_min_s, period_max_s)
    return faults


# ----------------------------------------------------------------------------- the trace

@dataclass
class AdvisorySeen:
    wall_s: float              # received by the probe
    sim_s: float               # the probe's ROS time then
    level: Level
    message: str
    stamp_s: float = math.nan          # the prediction's time (values stamp_s), sim
    heartbeat_s: float = math.nan      # when a heartbeat copy was sent, sim

    @property
    def sent_sim_s(self) -> float:
        """When it was sent, sim: the heartbeat's own time, else when the probe got it (later,
        so an age judged from it errs towards a violation)."""
        return self.heartbeat_s if math.isfinite(self.heartbeat_s) else self.sim_s

    @property
    def decided_sim_s(self) -> float:
        """When the advisor decided it, sim: a STALE's own ``stamp_s`` (the advisor stamps a
        STALE with its time of judging; ARCHITECTURE.md's 2 s is ``stale_after_s +
        check_period_s``, the advisor's decision, the delivery to a consumer being the QoS
        deadline's), else :attr:`sent_sim_s`. Never later than the probe's receipt."""
        if self.level == Level.STALE and math.isfinite(self.stamp_s) and self.stamp_s > 0.0:
            return min(self.stamp_s, self.sim_s)
        return self.sent_sim_s


@dataclass
class FaultRecord:
    node: str
    action: str
    wall_s: float                        # signal sent
    recovered_wall_s: float = math.nan   # restarted (new pid seen) or SIGCONT sent
    bag: str = ''                        # a killed recorder's bag folder
    bag_verdict: str = ''                # bag-verify's summary line
    bag_ok: Optional[bool] = None


@dataclass
class Trace:
    motion_stamp_s: np.ndarray            # sim, in the order received
    motion_wall_s: np.ndarray             # received, wall
    advisories: List[AdvisorySeen]
    clock: np.ndarray                     # (n, 2): wall, sim samples
    faults: List[FaultRecord]
    end_wall_s: float
    bags: Dict[str, Tuple[bool, str]] = field(default_factory=dict)   # folder -> (ok, summary) at the end
    rss_mb: Dict[str, List[Tuple[float, float]]] = field(default_factory=dict)   # node -> (wall, MB)
    orphans: List[str] = field(default_factory=list)   # processes left after their node died
    restarts: List[Tuple[float, str]] = field(default_factory=list)   # (wall, node) the graph restarted
    malformed_seen: List[Tuple[float, int]] = field(default_factory=list)   # (wall, messages) the probe sent

    def sim_at(self, wall_s: float) -> float:
        if len(self.clock) == 0:
            return math.nan
        return float(np.interp(wall_s, self.clock[:, 0], self.clock[:, 1]))


@dataclass(frozen=True)
class Row:
    invariant: str
    held: bool
    checked: int
    detail: str


def _newest_motion_before(trace: Trace, sent_sim_s: float, received_wall_s: float) -> float:
    """The newest motion stamp <= ``sent_sim_s`` among the samples the probe had received by
    ``received_wall_s`` + the grace (-inf: none)."""
    stamps, walls = trace.motion_stamp_s, trace.motion_wall_s
    known = stamps[walls <= received_wall_s + ARRIVAL_GRACE_WALL_S]
    known = known[known <= sent_sim_s]
    return float(known.max()) if len(known) else -math.inf


def check_no_go_on_old_motion(trace: Trace) -> Row:
    worst, bad, checked, n_go = 0.0, [], 0, 0
    for advisory in trace.advisories:
        if advisory.level not in LAUNCH_LEVELS:
            continue
        checked += 1
        n_go += advisory.level == Level.GO
        age = advisory.sent_sim_s - _newest_motion_before(trace, advisory.sent_sim_s, advisory.wall_s)
        worst = max(worst, age)
        if age > MAX_MOTION_AGE_S:
            bad.append(f'{advisory.level} at t = {advisory.sent_sim_s:.2f} s on motion {age:.2f} s old')
    detail = (f'{checked} launch advisories ({n_go} GO), oldest motion under one {worst:.2f} s '
              f'(limit {MAX_MOTION_AGE_S:g} s)')
    if bad:
        detail += '; ' + '; '.join(bad[:3]) + (f' (+{len(bad) - 3})' if len(bad) > 3 else '')
    return Row(f'no GO on motion older than {MAX_MOTION_AGE_S:g} s', not bad, checked, detail)


def motion_losses(trace: Trace) -> List[Tuple[float, float, str]]:
    """(last sample stamp sim, loss wall, cause) of each loss of the motion: a fault on
    fpso_motion, or a gap in the motion stamps beyond the limit that no such fault explains.

    A fault's last sample is the newest the source sent before the signal: samples already on
    their way may reach the probe up to ``ARRIVAL_GRACE_WALL_S`` after it (a loaded machine
    delivers late), and taking only those received before the signal would date the loss
    early and charge the delivery to the advisor (a restarted source or a resumed one speaks
    only after the graph's backoff or the stop, both longer than the grace)."""
    stamps, walls = trace.motion_stamp_s, trace.motion_wall_s
    losses: List[Tuple[float, float, str]] = []
    for fault in trace.faults:
        if fault.node != 'fpso_motion' or fault.action not in ACTIONS:
            continue
        before = stamps[walls <= fault.wall_s + ARRIVAL_GRACE_WALL_S]
        if len(before):
            losses.append((float(before.max()), fault.wall_s, f'{fault.action} fpso_motion'))
    order = np.argsort(stamps, kind='stable')
    sorted_stamps = stamps[order]
    for i in np.nonzero(np.diff(sorted_stamps) > MAX_MOTION_AGE_S)[0]:
        last = float(sorted_stamps[i])
        if not any(abs(last - known) <= MAX_MOTION_AGE_S + 1.0 for known, _w, _c in losses):
            losses.append((last, float(trace.motion_wall_s[order][i]), 'gap in the motion stamps'))
    return sorted(losses)


def check_stale_on_motion_loss(trace: Trace) -> Row:
    """STALE within :data:`MAX_MOTION_AGE_S` of each loss, dated by the advisor's decision
    (:attr:`AdvisorySeen.decided_sim_s`); the probe's receipt is reported beside it (at x2 a
    50 ms wall delivery is 0.1 s of sim time, the whole margin of the 1.8 s + 0.1 s rule)."""
    losses = motion_losses(trace)
    bad, delays_sim, delays_wall, received_sim = [], [], [], []
    for last_s, loss_wall_s, cause in losses:
        before = [a for a in trace.advisories if a.sent_sim_s <= last_s]
        if before and before[-1].level == Level.STALE:
            delays_sim.append(0.0)
            delays_wall.append(0.0)
            continue
        stale = next((a for a in trace.advisories if a.sent_sim_s > last_s and a.level == Level.STALE), None)
        launch_first = next((a for a in trace.advisories if a.sent_sim_s > last_s), None)
        if stale is None:
            bad.append(f'{cause} at t = {last_s:.2f} s: no STALE followed')
            continue
        delay = stale.decided_sim_s - last_s
        delays_sim.append(delay)
        received_sim.append(stale.sent_sim_s - last_s)
        delays_wall.append(max(0.0, stale.wall_s - loss_wall_s))
        if delay > MAX_MOTION_AGE_S or (launch_first is not None and launch_first is not stale
                                        and launch_first.level in LAUNCH_LEVELS
                                        and launch_first.sent_sim_s - last_s > MAX_MOTION_AGE_S):
            bad.append(f'{cause} at t = {last_s:.2f} s: STALE after {delay:.2f} s')
    detail = (f'{len(losses)} motion losses; STALE after at most {max(delays_sim, default=0.0):.2f} s sim '
              f'(received after at most {max(received_sim, default=0.0):.2f} s sim, '
              f'{max(delays_wall, default=0.0):.2f} s wall)')
    if bad:
        detail += '; ' + '; '.join(bad[:3])
    return Row(f'STALE within {MAX_MOTION_AGE_S:g} s of losing the motion', not bad and bool(losses),
               len(losses), detail if losses else detail + ': not exercised')


def check_fresh_after_recovery(trace: Trace) -> Row:
    bad, delays = [], []
    recovered = [f for f in trace.faults if math.isfinite(f.recovered_wall_s)]
    for fault in trace.faults:
        if not math.isfinite(fault.recovered_wall_s):
            bad.append(f'{fault.action} {fault.node} at {fault.wall_s:.0f} s: never recovered')
    for fault in recovered:
        recovered_sim = trace.sim_at(fault.recovered_wall_s)
        fresh = next((a for a in trace.advisories if a.wall_s >= fault.recovered_wall_s and a.level != Level.STALE
                      and math.isfinite(a.stamp_s) and a.stamp_s >= recovered_sim), None)
        if fresh is None:
            bad.append(f'{fault.action} {fault.node}: no fresh advisory after its recovery')
        else:
            delays.append(fresh.wall_s - fault.recovered_wall_s)
    detail = (f'{len(recovered)} recoveries; fresh advisory after at most {max(delays, default=0.0):.1f} s wall '
              f'(median {float(np.median(delays)) if delays else 0.0:.1f} s)')
    if bad:
        detail += '; ' + '; '.join(bad[:3])
    return Row('a fresh advisory after each recovery', not bad and bool(trace.faults), len(trace.faults), detail)


def check_bags(trace: Trace) -> Row:
    kills = [f for f in trace.faults if f.node == 'bag_recorder' and f.action == 'kill']
    bad = [f'{f.bag}: {f.bag_verdict}' for f in kills if not f.bag_ok]
    bad += [f'{bag}: {summary}' for bag, (ok, summary) in trace.bags.items() if not ok]
    detail = (f'{len(kills)} recorder kills, {sum(bool(f.bag_ok) for f in kills)} of their bags sound at the kill; '
              f'{sum(ok for ok, _ in trace.bags.values())} of {len(trace.bags)} bag folders sound at the end')
    if bad:
        detail += '; ' + '; '.join(bad[:3])
    return Row('bag-verify after each recorder kill', not bad and bool(kills), len(kills),
               detail if kills else detail + ': not exercised')


def memory_growth(points: Sequence[Tuple[float, float]], start_s: float, end_s: float) -> Tuple[float, float]:
    """(peak MB in the middle third, peak MB in the last third) of [start_s, end_s]."""
    third = (end_s - start_s) / 3.0
    middle = [mb for t, mb in points if start_s + third <= t < start_s + 2 * third]
    last = [mb for t, mb in points if t >= start_s + 2 * third]
    return (max(middle, default=math.nan), max(last, default=math.nan))


def check_flat_memory(trace: Trace, start_wall_s: float) -> Row:
    bad, parts = [], []
    for node, points in sorted(trace.rss_mb.items()):
        middle, last = memory_growth(points, start_wall_s, trace.end_wall_s)
        if not (math.isfinite(middle) and math.isfinite(last)):
            continue
        allowed = max(FLAT_MEMORY_MB, FLAT_MEMORY_FRACTION * middle)
        parts.append(f'{node} {middle:.0f}->{last:.0f}')
        if last - middle > allowed:
            bad.append(f'{node} rose {last - middle:.0f} MB (allowed {allowed:.0f})')
    bad += [f'orphan {o}' for o in trace.orphans]
    detail = 'peak RSS MB, middle -> last third: ' + ', '.join(parts)
    if bad:
        detail += '; ' + '; '.join(bad[:3])
    return Row('flat memory (RSS of every node)', not bad and bool(parts), len(parts), detail)


def check_malformed_refused(trace: Trace) -> Row:
    """Each malformed burst reached the graph (the probe sent it to a matched subscriber) and
    no node died within :data:`MALFORMED_QUIET_S` after it (a restart not caused by a kill);
    the fresh advisory after it is :func:`check_fresh_after_recovery`'s."""
    bursts = [f for f in trace.faults if (f.node, f.action) == MALFORMED]
    kills = [f for f in trace.faults if f.action == 'kill']
    bad, sent = [], 0
    for burst in bursts:
        published = [n for wall, n in trace.malformed_seen if burst.wall_s <= wall <= burst.wall_s + MALFORMED_QUIET_S]
        sent += sum(published)
        if not sum(published):
            bad.append(f'burst at {burst.wall_s:.0f} s: not published')
        died = [name for wall, name in trace.restarts if burst.wall_s <= wall <= burst.wall_s + MALFORMED_QUIET_S
                and not any(k.node == name and 0.0 <= wall - k.wall_s <= KILL_RESTART_S for k in kills)]
        if died:
            bad.append(f'burst at {burst.wall_s:.0f} s: {", ".join(sorted(set(died)))} died')
    detail = f'{len(bursts)} bursts, {sent} malformed messages sent; no node died within {MALFORMED_QUIET_S:g} s'
    if bad:
        detail = f'{len(bursts)} bursts, {sent} malformed messages sent; ' + '; '.join(bad[:3])
    return Row('malformed motion brings no node down', not bad and bool(bursts), len(bursts),
               detail if bursts else detail + ': not exercised')


def settled(trace: Trace, now_wall_s: float) -> bool:
    """Whether waiting longer can change no row but memory: every fault recovered, a fresh
    advisory seen after each recovery, and each malformed burst's :data:`MALFORMED_QUIET_S`
    over (a run may then end its quiet end early)."""
    if not trace.faults or any(not math.isfinite(f.recovered_wall_s) for f in trace.faults):
        return False
    bursts = [f for f in trace.faults if (f.node, f.action) == MALFORMED]
    if any(now_wall_s - f.wall_s < MALFORMED_QUIET_S for f in bursts):
        return False
    return check_fresh_after_recovery(trace).held


def evaluate(trace: Trace, start_wall_s: float) -> List[Row]:
    return [check_no_go_on_old_motion(trace), check_stale_on_motion_loss(trace), check_fresh_after_recovery(trace),
            check_bags(trace), check_malformed_refused(trace), check_flat_memory(trace, start_wall_s)]


def format_table(rows: Sequence[Row]) -> str:
    width = max(len(r.invariant) for r in rows)
    lines = [f'{"invariant":<{width}}  held  checked  detail', '-' * (width + 24)]
    lines += [f'{r.invariant:<{width}}  {"yes" if r.held else "NO ":<4}  {r.checked:>7}  {r.detail}' for r in rows]
    return '\n'.join(lines)


TraceLines = Tuple[np.ndarray, np.ndarray, List[AdvisorySeen], np.ndarray, List[Tuple[float, str]],
                   List[Tuple[float, int]]]


def read_trace_lines(lines: Iterable[str]) -> TraceLines:
    """(motion stamps, their arrival walls, advisories, clock (n, 2), link events, malformed
    bursts (wall, messages)) from the lines ros/chaos_probe.py writes; a torn last line (the
    probe killed mid-write) is skipped."""
    stamps: List[float] = []
    walls: List[float] = []
    advisories: List[AdvisorySeen] = []
    clock: List[Tuple[float, float]] = []
    links: List[Tuple[float, str]] = []
    malformed: List[Tuple[float, int]] = []
    for line in lines:
        parts = line.rstrip('\n').split(' ', 6)
        try:
            kind = parts[0]
            if kind == 'm' and len(parts) == 3:
                stamps.append(float(parts[1]))
                walls.append(float(parts[2]))
            elif kind == 'a' and len(parts) >= 6:
                message = parts[6] if len(parts) > 6 else ''
                advisories.append(AdvisorySeen(float(parts[1]), float(parts[2]), Level.parse(parts[3]), message,
                                               float(parts[4]), float(parts[5])))
            elif kind == 'c' and len(parts) == 3:
                clock.append((float(parts[1]), float(parts[2])))
            elif kind == 'l' and len(parts) == 3:
                links.append((float(parts[1]), f'liveliness alive_count {parts[2]}'))
            elif kind == 'd' and len(parts) == 2:
                links.append((float(parts[1]), 'deadline missed'))
            elif kind == 'x' and len(parts) == 3:
                malformed.append((float(parts[1]), int(parts[2])))
        except ValueError:
            continue
    clock_array = np.array(clock, dtype=float).reshape(-1, 2)
    clock_array = clock_array[clock_array[:, 1] > 0] if len(clock_array) else clock_array  # before the first /clock
    return (np.array(stamps, dtype=float), np.array(walls, dtype=float), advisories, clock_array, links, malformed)
