"""The chaos run's pure core (rescue_craft_sim/supervisor/chaos.py; scripts/chaos.py runs it).

- the fault schedule is seeded, deals the required faults first and leaves a quiet end;
- the checker's rows fail on traces that break them (a GO on old motion, a late STALE, no
  fresh advisory after a recovery, a recorder bag that does not verify, a node that died of a
  malformed burst, a growing node) and hold on a clean one: the inverted cases;
- the probe's trace lines are read back, a torn last line skipped.

No DDS here: a full chaos run needs the whole graph warm (kernels, a first ensemble, a first
launch window: minutes of wall time on a loaded machine) before its first fault, too long for a
test; test/test_chaos_graph.py runs the motion chain alone (``--core``) for a minute, and
docs/ros_interface.md "Chaos run" gives measured runs and their commands.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.supervisor.chaos import (ACTIONS, CHAOS_NODES, MALFORMED, AdvisorySeen, FaultRecord, Trace,
                                               check_bags, check_flat_memory, check_fresh_after_recovery,
                                               check_malformed_refused, check_no_go_on_old_motion,
                                               check_stale_on_motion_loss, evaluate, fault_schedule, format_table,
                                               motion_losses, read_trace_lines, settled)


def test_the_schedule_is_seeded_deals_what_it_must_first_and_keeps_a_quiet_end():
    must = [('fpso_motion', 'kill'), ('bag_recorder', 'kill')]
    one = fault_schedule(3, 1800.0, 60.0, 180.0, must=must)
    assert one == fault_schedule(3, 1800.0, 60.0, 180.0, must=must)
    assert one != fault_schedule(4, 1800.0, 60.0, 180.0, must=must)
    assert {(f.node, f.action) for f in one[:2]} == set(must)
    gaps = np.diff([0.0] + [f.at_s for f in one])
    assert np.all((gaps >= 60.0 - 1e-6) & (gaps <= 180.0 + 1e-6))
    assert one[-1].at_s <= 1800.0 - 60.0
    assert all(3.0 <= f.stop_s <= 10.0 for f in one if f.action == 'stop')
    # the deck: every node killed and stopped, and the malformed burst, before any repeats
    deck_size = len(CHAOS_NODES) * len(ACTIONS) + 1
    assert deck_size == 21   # ten targets (bridge_alerts and ship_sensors among them), two actions, the burst
    deck = fault_schedule(5, 10000.0, 10.0, 10.0, first_at_s=10.0)
    pairs = [(f.node, f.action) for f in deck[:deck_size]]
    assert len(set(pairs)) == deck_size and MALFORMED in pairs
    assert {'bridge_alerts', 'ship_sensors'} <= {node for node, _ in pairs}
    with pytest.raises(ValueError, match='not a chaos target'):
        fault_schedule(1, 100.0, 10.0, 20.0, must=[('graph_driver', 'kill')])


def _clean_trace(go_at_s=(), stale_after_loss_s=0.5, fresh=True, bag_ok=True, rss_rise_mb=0.0,
                 burst_sent=20, died_after_burst=()) -> Trace:
    """Motion at 50 Hz (sim = 4 x wall) from t = 1 s, lost 40-50 s (a motion kill at wall 10 s,
    restarted at wall 12.5 s = sim 50 s; a malformed burst at wall 16 s, over at 19 s; a
    recorder kill at wall 20 s, restarted at wall 22 s = sim 88 s); GO heartbeats every 1 s
    except around the loss, fresh predictions (stamps 52 and 89 s) after each recovery."""
    sim = np.arange(1.0, 100.0, 0.02)
    sim = sim[(sim < 40.0) | (sim >= 50.0)]
    wall = sim / 4.0 + 0.01
    advisories = []
    for t in np.arange(2.0, 100.0, 1.0):
        if 40.0 < t < 56.0:
            continue
        # heartbeats carry the stamp of the prediction they repeat
        prediction_s = (89.0 if t >= 92.0 else 52.0) if (fresh and t >= 56.0) else 1.5
        advisories.append(AdvisorySeen(t / 4.0 + 0.02, t, 'GO', 'GO: fine', stamp_s=prediction_s, heartbeat_s=t))
    advisories.append(AdvisorySeen((39.98 + stale_after_loss_s) / 4.0, 39.98 + stale_after_loss_s, 'STALE', 'STALE'))
    for t in go_at_s:
        advisories.append(AdvisorySeen(t / 4.0 + 0.02, t, 'GO', 'GO: old', stamp_s=1.5, heartbeat_s=t))
    advisories.sort(key=lambda a: a.sent_sim_s)
    clock = np.column_stack([np.arange(0.0, 25.0, 0.1), 4.0 * np.arange(0.0, 25.0, 0.1)])
    faults = [FaultRecord('fpso_motion', 'kill', 10.0, 12.5), FaultRecord(*MALFORMED, 16.0, 19.0),
              FaultRecord('bag_recorder', 'kill', 20.0, 22.0, bag='b', bag_verdict='sound' if bag_ok else 'damaged',
                          bag_ok=bag_ok)]
    rss = {'launch_advisor': [(t, 300.0 + (rss_rise_mb if t > 17 else 0.0)) for t in np.arange(0.0, 25.0, 1.0)]}
    restarts = [(12.5, 'fpso_motion'), (22.0, 'bag_recorder')] + [(17.0, node) for node in died_after_burst]
    return Trace(sim, wall, advisories, clock, faults, 25.0, {'b': (bag_ok, 'sound' if bag_ok else 'damaged')}, rss,
                 restarts=sorted(restarts), malformed_seen=[(16.3, burst_sent)])


def test_every_row_holds_on_a_clean_trace():
    rows = evaluate(_clean_trace(), 0.0)
    assert all(row.held for row in rows), format_table(rows)


def test_the_checker_fails_a_go_on_old_motion():
    row = check_no_go_on_old_motion(_clean_trace(go_at_s=(45.0,)))   # 5 s after the last sample
    assert not row.held and 'on motion 5.02 s old' in row.detail, row
    # a GO heartbeat 1.9 s after the last sample is within the promise
    assert check_no_go_on_old_motion(_clean_trace(go_at_s=(41.88,))).held


def test_the_checker_fails_a_late_stale_and_a_missing_fresh_advisory():
    late = check_stale_on_motion_loss(_clean_trace(stale_after_loss_s=2.5))
    assert not late.held and 'STALE after 2.5' in late.detail, late
    assert check_stale_on_motion_loss(_clean_trace(stale_after_loss_s=1.9)).held
    stale_free = _clean_trace()
    stale_free.advisories = [a for a in stale_free.advisories if a.level != 'STALE']
    assert not check_stale_on_motion_loss(stale_free).held
    missing = check_fresh_after_recovery(_clean_trace(fresh=False))
    assert not missing.held and 'no fresh advisory after its recovery' in missing.detail, missing


def test_samples_still_on_their_way_at_the_kill_date_the_loss():
    """The last samples the source sent may reach the probe after the kill's signal (a loaded
    machine): the loss dates from the newest of them, not from the last one received before the
    signal, which would charge the delivery to the advisor."""
    trace = _clean_trace(stale_after_loss_s=1.9)
    trace.faults[0].wall_s = 9.9   # the signal 0.1 s wall (0.4 s sim) before the last sample's arrival
    (last_s, _wall, cause), = motion_losses(trace)
    assert last_s == pytest.approx(39.98) and cause == 'kill fpso_motion'
    assert check_stale_on_motion_loss(trace).held
    # and a STALE that really came late still fails
    late = _clean_trace(stale_after_loss_s=2.3)
    late.faults[0].wall_s = 9.9
    assert not check_stale_on_motion_loss(late).held


def test_a_run_is_settled_once_every_recovery_has_its_fresh_advisory_and_the_bursts_are_quiet():
    assert settled(_clean_trace(), now_wall_s=30.0)
    assert not settled(_clean_trace(), now_wall_s=25.0)          # the burst at 16 s is quiet from 26 s
    assert not settled(_clean_trace(fresh=False), now_wall_s=30.0)
    unrecovered = _clean_trace()
    unrecovered.faults[0].recovered_wall_s = math.nan
    assert not settled(unrecovered, now_wall_s=30.0)


def test_the_checker_fails_a_node_that_died_of_a_malformed_burst_and_a_burst_never_sent():
    assert check_malformed_refused(_clean_trace()).held
    died = check_malformed_refused(_clean_trace(died_after_burst=('limit_monitor',)))
    assert not died.held and 'limit_monitor died' in died.detail, died
    unsent = check_malformed_refused(_clean_trace(burst_sent=0))
    assert not unsent.held and 'not published' in unsent.detail, unsent
    # a burst is no loss of the motion: the one loss is the kill's
    assert check_stale_on_motion_loss(_clean_trace()).checked == 1


def test_the_checker_fails_a_damaged_bag_and_a_growing_node():
    assert not check_bags(_clean_trace(bag_ok=False)).held
    assert not check_flat_memory(_clean_trace(rss_rise_mb=40.0), 0.0).held
    assert check_flat_memory(_clean_trace(rss_rise_mb=10.0), 0.0).held


def test_the_probe_lines_are_read_and_a_torn_last_line_is_skipped():
    lines = ['c 10.0 0.0\n', 'c 10.1 1.0\n', 'm 1.000000 10.10\n',
             'a 10.2 1.4 GO 1.200000 nan GO: highest risk x\n', 'l 10.3 0\n', 'd 10.4\n', 'x 10.5 20\n', 'm 1.02']
    stamps, walls, advisories, clock, links, malformed = read_trace_lines(lines)
    assert stamps.tolist() == [1.0] and walls.tolist() == [10.1]
    assert advisories[0].level == 'GO' and advisories[0].message == 'GO: highest risk x'
    assert math.isnan(advisories[0].heartbeat_s) and advisories[0].sent_sim_s == 1.4
    assert clock.tolist() == [[10.1, 1.0]] and len(links) == 2 and malformed == [(10.5, 20)]


def test_a_stale_is_dated_by_the_advisors_decision_not_by_its_delivery_to_the_probe():
    """ARCHITECTURE.md's 2 s is the advisor's rule (stale_after_s + check_period_s): a STALE the
    advisor stamped 1.9 s after the last sample meets it though the probe got it 2.05 s after
    (at x2 a 75 ms delivery); one the advisor itself stamped 2.05 s after fails, however it
    was delivered."""
    def trace_with(decided_after_s: float, received_after_s: float):
        trace = _clean_trace()
        trace.advisories = [a for a in trace.advisories if a.level != 'STALE']
        trace.advisories.append(AdvisorySeen((39.98 + received_after_s) / 4.0, 39.98 + received_after_s, 'STALE',
                                             'STALE: no valid FPSO motion for 1.9 s', stamp_s=39.98 + decided_after_s))
        trace.advisories.sort(key=lambda a: a.sent_sim_s)
        return trace
    delivered_late = check_stale_on_motion_loss(trace_with(1.9, 2.05))
    assert delivered_late.held and 'received after at most 2.05 s sim' in delivered_late.detail, delivered_late
    decided_late = check_stale_on_motion_loss(trace_with(2.05, 2.1))
    assert not decided_late.held and 'STALE after 2.05 s' in decided_late.detail, decided_late
    # a stamp later than the receipt (another clock) never dates it later than the receipt
    assert check_stale_on_motion_loss(trace_with(5.0, 1.9)).held
