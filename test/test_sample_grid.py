"""The sample schedule of the stamped producers (rescue_craft_sim.live.sample_grid, pure):
every grid point once, at most a batch after a jump forward, a restart after a jump back."""
from __future__ import annotations

import random
from fractions import Fraction

import pytest

from rescue_craft_sim.live.sample_grid import PeriodicDue, SampleSchedule

MS = 1_000_000


def test_the_first_reading_starts_the_grid_at_the_clock():
    schedule = SampleSchedule(Fraction(1, 50), max_batch=1000)
    assert list(schedule.due(1_000 * MS).indices) == [50]      # no backlog before the start


def test_every_sample_is_given_out_once_in_order_whatever_the_clock_readings():
    schedule = SampleSchedule(Fraction(1, 50), max_batch=1000)
    given = []
    for now_ns in (5 * MS, 20 * MS, 20 * MS, 61 * MS, 199 * MS, 200 * MS, 1_000 * MS):
        given += list(schedule.due(now_ns).indices)
    assert given == list(range(0, 51))            # 0 .. 50: stamps 0 .. 1000 ms, none twice
    assert schedule.covered_until_ns() == 1_020 * MS - 1


def test_a_jump_forward_gives_out_only_the_newest_batch():
    schedule = SampleSchedule(Fraction(1, 50), max_batch=251)   # fpso_motion: 5 s at 50 Hz, + 1
    assert list(schedule.due(0).indices) == [0]
    due = schedule.due(3_600_000 * MS)            # an hour later
    assert list(due.indices) == list(range(180_000 - 250, 180_001)) and not due.restarted


def test_a_clock_that_goes_back_restarts_the_grid_at_its_reading():
    schedule = SampleSchedule(Fraction(2, 1), max_batch=8)      # wave_radar: a scan every 2 s
    assert list(schedule.due(10_000 * MS).indices) == [5]
    assert list(schedule.due(10_500 * MS).indices) == []        # same grid point: nothing new
    due = schedule.due(4_100 * MS)
    assert due.restarted and list(due.indices) == [2]
    assert list(schedule.due(6_000 * MS).indices) == [3]
    assert schedule.stamp_ns(3) == 6_000 * MS


def test_stamps_stay_on_a_period_that_is_not_a_whole_number_of_ns():
    schedule = SampleSchedule(Fraction(1, 30), max_batch=100)
    assert list(schedule.due(0).indices) == [0]
    assert list(schedule.due(100 * MS).indices) == [1, 2, 3]
    assert [schedule.stamp_ns(k) for k in range(4)] == [0, 33_333_333, 66_666_666, 100_000_000]
    assert schedule.covered_until_ns() == 133_333_334 - 1


@pytest.mark.parametrize('period, batch', [(Fraction(0), 1), (Fraction(-1, 2), 1), (Fraction(1, 50), 0)])
def test_nonsense_settings_are_refused(period, batch):
    with pytest.raises(ValueError):
        SampleSchedule(period, batch)


def test_each_producer_runs_on_its_own_exact_grid():
    from rescue_craft_sim.live.sample_grid import period_schedule, rate_schedule
    motion = rate_schedule(50.0)                  # fpso_motion: 5 s of samples per call, + 1
    assert motion.period_s == Fraction(1, 50) and motion.max_batch == 251
    assert rate_schedule(30.0).period_s == Fraction(1, 30)   # not the float nearest 1/30
    radar = period_schedule(2.5)                  # wave_radar: 8 scans per call, stamped k x 2.5 s
    assert radar.period_s == Fraction(5, 2) and radar.max_batch == 8
    assert radar.stamp_ns(3) == 7_500_000_000
    assert period_schedule(1 / 3).stamp_ns(3) == 999_999_999   # the period rounded to whole ns, kept exact


def test_a_periodic_status_goes_out_once_a_period_at_once_on_a_change_and_after_a_clock_jump_back():
    second = 1_000_000_000
    status = PeriodicDue(second)
    sent = [t for t in (0, 300, second, second + 1, 2 * second, 2 * second + 2) if status.due(t)]
    assert sent == [0, second + 1, 2 * second + 2]   # the first reading past a period since the last
    status.reset()                       # a turn: out at the next tick
    assert status.due(2 * second + 5) and not status.due(2 * second + 6)
    assert status.due(second // 2)       # the clock went back (a replay restarted)
    assert not status.due(second // 2 + 1)
    assert status.due(50 * second)       # a forward jump
    with pytest.raises(ValueError, match='period_ns'):
        PeriodicDue(0)



def _sends(sim_of_wall, rearm: bool = True):
    """The wall times a heading goes out at, on a 20 Hz tick over 10 wall s (fpso_motion's rule);
    the wall clock read within ±3 ms of the tick (seeded jitter: the two readings are not one instant)."""
    second = 1_000_000_000
    on_sim, on_wall = PeriodicDue(second), PeriodicDue(second)
    jitter = random.Random(1)
    sends = []
    for tick_ns in range(0, 10 * second, second // 20):
        wall_ns = tick_ns + int(jitter.uniform(-3e6, 3e6))
        sim_ns = sim_of_wall(tick_ns)
        if on_sim.due(sim_ns) | on_wall.due(wall_ns):
            if rearm:
                on_sim.sent(sim_ns)
                on_wall.sent(wall_ns)
            sends.append(wall_ns)
    return sends


def test_two_schedules_on_two_clocks_send_once_a_period_when_each_send_serves_both():
    """fpso_motion's heading goes out once a second of its clock and at least once a wall second;
    in real time the two clocks run together, but once a reading's jitter puts their sends on two
    ticks they stay there; a send for one re-arms the other, so the heading goes out once a
    second, not twice."""
    second = 1_000_000_000
    real_time = _sends(lambda wall_ns: wall_ns)
    assert all(b - a > second for a, b in zip(real_time, real_time[1:])) and len(real_time) >= 9
    unarmed = _sends(lambda wall_ns: wall_ns, rearm=False)
    assert min(b - a for a, b in zip(unarmed, unarmed[1:])) < second   # without: twice a second
    slow = _sends(lambda wall_ns: wall_ns // 10)          # a sim clock at a tenth of the wall's
    assert 9 <= len(slow) <= 10                           # the wall schedule keeps it once a wall second
    fast = _sends(lambda wall_ns: 10 * wall_ns)           # at x10: by sim time (a 0.5 s sim tick: 1.5 s apart)
    assert len(fast) > 5 * len(real_time)
