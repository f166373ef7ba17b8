"""Staleness is also judged on a steady clock (rescue_craft_sim.settings.freshness, motion_window).

Under simulated time the ROS clock is whatever /clock says: stopped or frozen at one value,
it must not hold an advisory fresh. The advisor's window takes an injected steady clock:
with ROS time frozen and steady time advancing, the check (every ``check_period_s``) gives
STALE within ``stale_after_s + check_period_s`` of steady time after the last valid sample,
naming the steady clock. Without a steady clock (the offline harness, a prediction's
snapshot) the rule is the ROS-time one alone, so replays stay deterministic.
"""
from __future__ import annotations

import pickle

import pytest

from rescue_craft_sim.decision.advisory import LaunchAdvisor, load_advisor_settings
from rescue_craft_sim.settings.freshness import SteadyFreshness
from rescue_craft_sim.decision.motion_window import MotionWindow
from rescue_craft_sim.sea.sea_states import sea_state_by_number

ZERO = (0.0, 0.0, 0.0)


class FakeSteady:
    """A steady clock a test moves by hand (s)."""

    def __init__(self, t_s: float = 500.0) -> None:
        self.t_s = t_s

    def __call__(self) -> float:
        return self.t_s


def no_runs(*_args, **_kwargs):
    return []


def fed_advisor(steady: FakeSteady, ros_start_s: float = 50.0, samples: int = 50):
    """An advisor fed ``samples`` at 50 Hz on both clocks; returns it and the ROS time reached."""
    settings = load_advisor_settings(overrides={'n_runs': 5})
    advisor = LaunchAdvisor(settings, sea_state_by_number(3), 'conventional', simulate=no_runs,
                            steady_clock=steady)
    ros_now = ros_start_s
    for _ in range(samples):
        assert advisor.add_motion(ros_now, ZERO, ZERO, ZERO, now_s=ros_now)
        ros_now += 0.02
        steady.t_s += 0.02
    return advisor, ros_now - 0.02


@pytest.mark.parametrize('clock_after', ['stopped', 'frozen'])
def test_ros_time_frozen_and_steady_time_running_give_stale_within_the_fail_safe_bound(clock_after):
    steady = FakeSteady()
    advisor, ros_now = fed_advisor(steady)
    settings = advisor.settings
    assert advisor.check_stale(ros_now) is None
    last_sample_steady = steady.t_s
    # /clock stops (or repeats one value): ROS time stays; the steady check timer runs on
    stale = None
    while stale is None:
        steady.t_s += settings.check_period_s
        if clock_after == 'frozen':     # a frozen sensor's copies carry the frozen stamp: rejected
            advisor.add_motion(ros_now, ZERO, ZERO, ZERO, now_s=ros_now)
        stale = advisor.check_stale(ros_now)
        assert steady.t_s - last_sample_steady <= settings.stale_after_s + settings.check_period_s + 1e-9
    assert stale.level == 'STALE'
    assert 'steady clock' in stale.reason and '/clock' in stale.reason, stale.reason
    assert steady.t_s - last_sample_steady > settings.stale_after_s
    assert advisor.predict(ros_now).level == 'STALE'        # nothing predicted from it either
    # the clock and the samples run again: fresh at once
    steady.t_s += 0.02
    assert advisor.add_motion(ros_now + 0.02, ZERO, ZERO, ZERO, now_s=ros_now + 0.02)
    assert advisor.check_stale(ros_now + 0.02) is None


def test_the_ros_time_rule_still_names_the_age_when_both_clocks_run():
    steady = FakeSteady()
    advisor, ros_now = fed_advisor(steady)
    steady.t_s += 5.0
    stale = advisor.check_stale(ros_now + 5.0)
    assert stale is not None and 'last valid FPSO motion sample is 5.0 s old' in stale.reason


def test_a_window_without_a_steady_clock_judges_by_ros_time_alone():
    window = MotionWindow(1800.0, 1.0, 1.8, future_tolerance_s=1.0)
    assert window.add(10.0, ZERO, ZERO, ZERO, now_s=10.0)
    assert window.stale_reason(11.0) is None and window.stale_reason(12.0) is not None


def test_a_snapshot_for_the_prediction_worker_carries_no_steady_clock():
    """A prediction judges its snapshot at the ROS time it was started for; the node checks
    the steady clock again when the prediction finishes (the worker may have been busy)."""
    steady = FakeSteady()
    advisor, ros_now = fed_advisor(steady)
    snapshot = pickle.loads(pickle.dumps(advisor.snapshot()))
    steady.t_s += 60.0
    assert advisor.check_stale(ros_now) is not None
    assert snapshot.check_stale(ros_now) is None


def test_steady_freshness_rule():
    steady = FakeSteady(10.0)
    fresh = SteadyFreshness(steady)
    assert fresh.stale_reason(1.8, 'valid FPSO motion') is None      # nothing yet: the ROS rule says so
    fresh.note()
    steady.t_s += 1.75
    assert fresh.stale_reason(1.8, 'valid FPSO motion') is None
    steady.t_s += 0.15
    reason = fresh.stale_reason(1.8, 'valid FPSO motion')
    assert reason == 'no valid FPSO motion for 1.9 s (steady clock, limit 1.8 s); /clock stopped?'
    assert SteadyFreshness(None).stale_reason(1.8, 'x') is None
