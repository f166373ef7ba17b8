"""Timed water entry in a live session (docs/launch_windows.md §6; the launch_dynamics node).

Physics and fail safe, without middleware:
- a LaunchSession with ``sequence.timed_entry`` holds and resumes as the offline ensemble
  does (the same helper sets the hold controls): fed in pieces, it gives the offline run;
- the entry time set late (during the hold) gives the run set up front, bit for bit;
- DynamicsStage (what the node wraps): a fresh window's entry lowers the craft into the water
  after it; a newer window moves it only if its candidates reach back to it (a timed search's
  start a lowering after its stamp: otherwise every new window would push the entry later);
  a window that goes STALE before its entry never does — the craft holds at the
  hold height until the longest hold (``sequence.max_hold_s``), then enters and says
  "entered without a fresh launch window"; a window whose validity ran out counts as STALE;
  a window whose best entry the craft can no longer make (a search that finished late) is not
  taken: the craft holds for the next window instead of reaching the water at a moment
  nobody judged.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.vessel.fpso_motion import FpsoResponse
from rescue_craft_sim.vessel.rao import load_rao_table
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.craft.simulation import LaunchSession, load_launch_config, simulate_launch
from rescue_craft_sim.live.stages import ENTERED_WITHOUT_WINDOW, DynamicsStage, EventOutput
from rescue_craft_sim.craft.timed_entry import EntryWindow, hold_height_m
from rescue_craft_sim.sea.waves import realise_waves
from session_feed import feed_in_pieces

SEA = sea_state_by_number(5)     # hold 3.5 m (3 σ): the keel stays clear of the waves while it holds
SEED = 7
START_S = 40.0                   # live: the craft hangs free from here, the winch starts hang_s later
ENTRY_S = 140.0                  # well after the hold is reached (~78 s), well before max_hold_s runs out


def timed_config(**sequence):
    return load_launch_config('conventional', overrides={'sequence': {'timed_entry': True, **sequence}})


def motion_record(config, t_from_s=30.0, t_to_s=330.0):
    waves = realise_waves(SEA, SEED, config.waves)
    return FpsoResponse(waves, load_rao_table(config.fpso.rao_path())).motion(np.arange(t_from_s, t_to_s, 0.02))


def _keel(samples):
    return np.array([s['time_s'] for s in samples]), np.array([s['keel_above_water_m'] for s in samples]), \
        np.array([s['winch_speed_m_s'] for s in samples])


def test_a_live_timed_session_fed_in_pieces_is_the_offline_timed_launch():
    config = timed_config()
    hang = config.sequence.hang_s
    offline_config = timed_config(winch_start_s=START_S + hang, entry_time_s=ENTRY_S)
    motion = motion_record(config)
    offline = simulate_launch(offline_config, SEA, SEED, base_motion=motion, output_rate_hz=20.0)
    session = LaunchSession(config, SEA, SEED, START_S, entry_time_s=ENTRY_S)
    samples = feed_in_pieces(session, motion, advance_every=5)
    live, off = session.peaks(), offline.peaks
    assert live.status == off.status == 'released'
    for name in ('time_to_water_s', 'release_time_s', 'splash_accel_z_up_max_g', 'launch_accel_y_max_g',
                 'wire_tension_max_n'):
        # time kept relative to the session's start: equal to rounding (as untimed, test_dynamics)
        assert getattr(live, name) == pytest.approx(getattr(off, name), rel=1e-9, abs=1e-12), name
    # it held, and entered at the chosen time: contact within a second after the entry
    # (the nominal descent reaches the still waterline at ENTRY_S; the wave moves the surface)
    kinds = [kind for _, kind, _ in session.events]
    assert kinds.index('hold') < kinds.index('resume') < kinds.index('water_contact')
    resume = next(t for t, kind, _ in session.events if kind == 'resume')
    assert resume == pytest.approx(ENTRY_S - session.descent_s, abs=0.01)
    contact = START_S + hang + live.time_to_water_s
    assert abs(contact - ENTRY_S) < 2.0
    t, keel, speed = _keel(samples)
    held = (t > session.hold_reached_s + 5.0) & (t < resume)
    assert held.sum() > 500 and np.all(np.abs(speed[held]) < 1e-6)
    height = hold_height_m(config, SEA)
    assert np.median(keel[held]) == pytest.approx(height, abs=0.5)   # keel over the waves at ~3.5 m
    assert np.all(keel[held] > 0.0)                                  # clear of the water while it holds


def test_the_entry_time_set_during_the_hold_gives_the_run_set_up_front_bit_for_bit():
    config = timed_config()
    motion = motion_record(config)
    up_front = LaunchSession(config, SEA, SEED, START_S, entry_time_s=ENTRY_S)
    reference = feed_in_pieces(up_front, motion, advance_every=7)
    late = LaunchSession(config, SEA, SEED, START_S, entry_time_s=math.inf)   # hold until told
    samples = []
    told = False
    for i in range(motion.time_s.size):
        late.push_motion(motion.time_s[i], motion.displacement[:, i], motion.velocity[:, i],
                         motion.acceleration[:, i])
        if not told and late.hold_reached_s is not None and motion.time_s[i] > late.hold_reached_s + 20.0:
            late.set_entry_time(ENTRY_S)     # 20 s into the hold, long before its resume
            told = True
        if i % 7 == 0:
            samples += late.advance()
        if late.finished:
            break
    samples += late.advance()
    assert told
    assert samples == reference
    assert late.peaks() == up_front.peaks()
    assert late.events == up_front.events
    with pytest.raises(ValueError, match='too late'):
        late.set_entry_time(ENTRY_S + 10.0)


def test_set_entry_time_refuses_an_untimed_launch_and_nan():
    untimed = LaunchSession(load_launch_config('conventional'), SEA, SEED, START_S)
    assert untimed.entry_plan is None
    with pytest.raises(ValueError, match='no timed entry'):
        untimed.set_entry_time(100.0)
    with pytest.raises(ValueError, match='needs sequence.timed_entry'):
        LaunchSession(load_launch_config('conventional'), SEA, SEED, START_S, entry_time_s=100.0)
    with pytest.raises(ValueError, match='NaN'):
        LaunchSession(timed_config(), SEA, SEED, START_S).set_entry_time(math.nan)


# ----------------------------------------------------------------------------- the live rule

def run_stage(config, motion, windows):
    """A DynamicsStage fed ``motion`` sample by sample; ``windows``: {time_s: EntryWindow}
    handed in when the motion reaches that time. Returns (stage, events)."""
    stage = DynamicsStage(config)
    pending = sorted(windows.items())
    events = []
    stage.motion(motion.time_s[0], motion.displacement[:, 0], motion.velocity[:, 0], motion.acceleration[:, 0])
    started, message = stage.start(SEA, SEED)
    assert started, message
    for i in range(1, motion.time_s.size):
        t = motion.time_s[i]
        while pending and pending[0][0] <= t:
            stage.window(pending.pop(0)[1])
        for output in stage.motion(t, motion.displacement[:, i], motion.velocity[:, i], motion.acceleration[:, i]):
            if isinstance(output, EventOutput):
                events.append(output)
        if stage.session.finished:
            break
    return stage, events


def window(stamp_s, entry_s, fresh=True, valid_for_s=60.0, first_entry_s=None):
    """A launch_window message as launch_dynamics reads it; a timed search's candidates start
    a lowering (~31 s here) after its stamp."""
    return EntryWindow(fresh, entry_s if fresh else None, stamp_s + valid_for_s if fresh else math.nan, stamp_s,
                       (stamp_s + 31.0 if first_entry_s is None else first_entry_s) if fresh else None)


def contact_time(stage):
    return next(t for t, kind, _ in stage.session.events if kind == 'water_contact')


def test_a_fresh_window_lowers_the_craft_into_the_water_after_its_entry():
    config = timed_config()
    motion = motion_record(config, START_S)
    stage, events = run_stage(config, motion, {100.0: window(100.0, ENTRY_S)})
    assert stage.entry_source == 'window' and not stage.entered_without_window
    assert any(e.kind == 'entry_time' and 'launch window' in e.detail for e in events)
    assert abs(contact_time(stage) - ENTRY_S) < 2.0
    assert stage.session.peaks().status == 'released'
    level, _message, values = stage.status()
    assert level == 'OK' and values['entry_source'] == 'window'


def test_a_window_gone_stale_never_releases_the_craft_and_the_longest_hold_ends_it():
    config = timed_config()
    motion = motion_record(config, START_S)
    # fresh at 100 s with an entry at 140 s, STALE from 110 s on: no entry at 140 s
    stage, events = run_stage(config, motion, {100.0: window(100.0, ENTRY_S),
                                               110.0: window(110.0, None, fresh=False)})
    held_from = stage.session.hold_reached_s
    max_hold = config.sequence.max_hold_s
    contact = contact_time(stage)
    assert contact > held_from + max_hold       # held the longest hold, not entered at 140 s
    assert contact < held_from + max_hold + stage.session.descent_s + 3.0
    assert stage.entry_source == 'max_hold' and stage.entered_without_window
    assert any(e.kind == 'entry_time' and 'holding' in e.detail for e in events)
    assert any(ENTERED_WITHOUT_WINDOW in e.detail for e in events)
    level, message, values = stage.status()
    assert level == 'WARN' and ENTERED_WITHOUT_WINDOW in message
    assert values['entry_source'] == 'max_hold'


def test_no_window_at_all_holds_and_a_window_past_its_validity_counts_as_none():
    config = timed_config(max_hold_s=30.0)
    motion = motion_record(config, START_S)
    # a window valid until 105 s only (its node died and left it latched): not used at 140 s
    stage, _ = run_stage(config, motion, {100.0: window(100.0, ENTRY_S, valid_for_s=5.0)})
    held_from = stage.session.hold_reached_s
    assert contact_time(stage) > held_from + 30.0
    assert stage.entered_without_window
    none_stage, _ = run_stage(config, motion, {})
    assert contact_time(none_stage) == pytest.approx(contact_time(stage), abs=1e-9)
    assert none_stage.session.peaks().status == 'released'


def test_a_newer_window_moves_the_entry_only_if_its_candidates_reach_back_to_it():
    config = timed_config()
    motion = motion_record(config, START_S)
    # the window of 120 s starts its candidates at 151 s: it could not judge 140 s, which stays
    kept, _ = run_stage(config, motion, {100.0: window(100.0, ENTRY_S), 120.0: window(120.0, 160.0)})
    assert abs(contact_time(kept) - ENTRY_S) < 2.0
    # one whose candidates start at 135 s judged 140 s and prefers 150 s: the entry moves
    moved, events = run_stage(config, motion, {100.0: window(100.0, ENTRY_S),
                                               120.0: window(120.0, 150.0, first_entry_s=135.0)})
    assert abs(contact_time(moved) - 150.0) < 2.0
    assert [e.detail.split(' (')[0] for e in events if e.kind == 'entry_time'] == \
        ['entry at t = 140.000 s', 'entry at t = 150.000 s']


def test_a_window_too_late_for_its_own_best_entry_is_not_taken_and_the_next_one_is():
    config = timed_config()
    motion = motion_record(config, START_S)
    # held from ~78 s; the window of 100 s came late: its best entry, 105 s, is less than the
    # descent from the hold (~8 s) away. Taken, it would put the keel in the water at ~108 s,
    # after the entry judged. Handed in twice (a heartbeat), then the next window's entry.
    late = window(100.0, 105.0, first_entry_s=100.5)
    stage, events = run_stage(config, motion, {100.0: late, 101.0: late,
                                               120.0: window(120.0, 150.0, first_entry_s=135.0)})
    descent = stage.session.descent_s
    assert 105.0 - descent < 100.0 and stage.session.hold_reached_s < 100.0   # the premise: too late
    details = [e.detail for e in events if e.kind == 'entry_time']
    assert len(details) == 2 and 'came too late' in details[0] and 't = 105.000 s' in details[0]
    assert details[1].startswith('entry at t = 150.000 s')
    assert abs(contact_time(stage) - 150.0) < 2.0 and stage.entry_source == 'window'
    # the same late window alone: the craft holds (no entry at ~108 s), then the longest hold
    alone, _ = run_stage(config, motion, {100.0: late})
    assert contact_time(alone) > alone.session.hold_reached_s + config.sequence.max_hold_s


def test_a_launch_started_after_its_windows_best_entry_can_be_made_holds_for_the_next():
    config = timed_config()
    motion = motion_record(config, START_S)
    stage = DynamicsStage(config)
    stage.motion(motion.time_s[0], motion.displacement[:, 0], motion.velocity[:, 0], motion.acceleration[:, 0])
    stage.window(window(35.0, 60.0, first_entry_s=59.0))   # the hold is only reached at ~78 s
    started, message = stage.start(SEA, SEED)
    assert started and 'came too late' in message, message
    assert stage.entry_source == '' and math.isinf(stage.session.entry_plan.resume_s)


def test_a_hold_higher_than_the_craft_hangs_refuses_the_launch_with_its_reason():
    # the concept in sea state 6: 3 σ = 7.64 m, above the keel at the start of the lowering
    stage = DynamicsStage(load_launch_config('concept', overrides={'sequence': {'timed_entry': True}}))
    stage.motion(100.0, np.zeros(3), np.zeros(3), np.zeros(3))
    started, message = stage.start(sea_state_by_number(6), 1)
    assert not started and stage.session is None
    assert message.startswith('cannot start the launch: timed entry: a hold height of 7.64 m')


# ----------------------------------------------------------------------------- the window's side

def timed_window(stamp_s=1.8e9 + 0.25, first_in_s=33.4, best_in_s=48.4, predictable_s=120.0):
    """A timed-entry LaunchWindow as search_window makes it (the winch starts at its stamp),
    at wall-clock magnitude: its entries must survive the message at full precision."""
    from types import SimpleNamespace

    from rescue_craft_sim.windows.launch_window import NOMINAL_KEYS, Candidate, LaunchWindow
    nominal = SimpleNamespace(**{**{key: 0.0 for key in NOMINAL_KEYS}, 'status': 'released'})
    entries = [stamp_s + first_in_s + 5.0 * k for k in range(4)]
    candidates = tuple(Candidate(stamp_s, nominal, 'GO', 0.5, True, entry_s=e) for e in entries)
    best = stamp_s + best_in_s
    return LaunchWindow(stamp_s, 'radar', 'conventional', stamp_s, 0.0, 0.4, 'GO', 'NO-GO', predictable_s,
                        candidates, min(best + 5.0, stamp_s + predictable_s), 'launch now, hold, ...',
                        best_entry_s=best, hold_height_m=0.72)


def test_a_timed_window_is_stale_once_its_entry_passed_and_reads_back_at_full_precision():
    from types import SimpleNamespace

    from rescue_craft_sim.windows.launch_window import window_status
    from rescue_craft_sim.live.message_fields import entry_window
    from rescue_craft_sim.live.stages import WindowOutput
    window = timed_window()
    stamp, best = window.stamp_s, window.best_entry_s
    # its start is its stamp, "now": it stays a window until the entry (not 5 s after the start)
    status = window_status(window, stamp + 30.0, stamp + 29.0, 7.5)
    assert not status.stale and status.message == 'launch now, hold, enter the water in 18 s'
    assert window_status(window, best + 4.9, best + 4.0, 7.5).stale is False
    passed = window_status(window, best + 5.1, best + 5.0, 7.5)
    assert passed.stale and 'best water entry' in passed.reason
    # the published values carry the entry, the first candidate and the validity to the µs
    output = WindowOutput(window, '', stamp + 30.0, 'radar')
    assert output.message == 'launch now, hold, enter the water in 18 s'
    values = output.values()
    message = SimpleNamespace(level=0, values=[SimpleNamespace(key=k, value=str(v)) for k, v in values.items()])
    read = entry_window(message)
    assert read.fresh and read.best_entry_s == pytest.approx(best, abs=1e-6)
    assert read.first_entry_s == pytest.approx(window.candidates[0].entry_s, abs=1e-6)
    assert read.valid_until_s == pytest.approx(window.valid_until_s, abs=1e-6)
    assert read.usable_at(best) and not read.usable_at(window.valid_until_s + 0.01)
    stale = SimpleNamespace(level=3, values=[SimpleNamespace(key='level', value='STALE')])
    assert not entry_window(stale).fresh and entry_window(stale).best_entry_s is None
    untimed = SimpleNamespace(level=0, values=[SimpleNamespace(key='best_start_s', value='620')])
    assert not entry_window(untimed).usable_at(0.0)   # an untimed window gives no entry
