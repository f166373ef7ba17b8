"""Strides (numerics.dry_stride, docs/dynamics.md "Strides"): where the craft hangs dry,
clear of the hull and the water, one RK4 step spans up to 4 time steps (2 while the wire is
short), and 2 where it floats released clear of the hull; the skipped step starts are
taken on RK4's continuous extension. A model
change, so it must keep the physics: every peak of 20 seeds within 0.5 % of single steps,
the same outcomes, events at the same steps, every step start still judged and
written, and a run fed in pieces still equal to the run in one go.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number
from rescue_craft_sim.craft.simulation import simulate_ensemble, simulate_launch

SEEDS = list(range(1, 21))
SINGLE = {'numerics': {'dry_stride': 1}}
EVENT_TIMES = ('winch_start_time_s', 'boom_reached_time_s', 'craft_winch_start_s')


def _differences(fine: list, coarse: list) -> tuple:
    """(largest relative change of any float peak, its name, whether any peak changed)."""
    worst, worst_name, changed = 0.0, '', False
    for a, b in zip(fine, coarse):
        da, db = a.to_dict(), b.to_dict()
        assert da['status'] == db['status'], a.seed
        for name, value in da.items():
            if isinstance(value, bool) or not isinstance(value, float) or not math.isfinite(value):
                assert value == db[name] or (value != value and db[name] != db[name]), (a.seed, name)
                continue
            change = abs(db[name] - value)
            changed = changed or change > 0.0
            relative = 0.0 if change <= 1e-9 else change / abs(value)
            if relative > worst:
                worst, worst_name = relative, f'{name} (seed {a.seed})'
    return worst, worst_name, changed


@pytest.mark.parametrize('sea_state', [3, 5])
@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_every_peak_of_20_seeds_stays_within_half_a_percent_of_single_steps(design: str, sea_state: int) -> None:
    """Measured (docs/dynamics.md): 0.15 % at most, the launch-phase vertical accelerations;
    the splash-zone and released peaks 0.05 %. (Sea state 7's hull impacts are chaotic: a 1e-4 change
    before the water moves single seeds' contact peaks by tens of percent, as halving the
    step does; there the ensemble statistics are compared, test below.)"""
    sea = sea_state_by_number(sea_state)
    fine = simulate_ensemble(load_launch_config(design, overrides=SINGLE), sea, SEEDS)
    coarse = simulate_ensemble(load_launch_config(design), sea, SEEDS)
    worst, name, changed = _differences(fine, coarse)
    assert changed, 'no stride was taken'
    assert worst <= 5e-3, name


def test_in_a_chaotic_sea_the_ensemble_statistics_stay() -> None:
    """Conventional davit, sea state 7, 60 seeds, about 19 hull impacts a run: single seeds'
    contact peaks move with the stride as they do when the step is halved, while what the
    decision reads does not: the share of runs above 1 g and 2 g horizontally and the
    impacts per run (docs/dynamics.md: 80 seeds, the same shares with 5 ms, 2.5 ms and
    strides)."""
    sea = sea_state_by_number(7)
    seeds = list(range(1, 61))
    shares = []
    for overrides in (SINGLE, None):
        runs = [r.to_dict() for r in simulate_ensemble(load_launch_config('conventional', overrides=overrides),
                                                       sea, seeds)]
        horizontal = np.array([max(r['launch_accel_y_max_g'], r['splash_accel_y_max_g']) for r in runs])
        impacts = np.mean([r['collision_count'] for r in runs])
        shares.append((np.mean(horizontal > 1.0), np.mean(horizontal > 2.0), impacts,
                       [r['status'] for r in runs]))
    (above_1, above_2, impacts, statuses), (above_1_s, above_2_s, impacts_s, statuses_s) = shares
    assert impacts > 10.0
    assert abs(above_1_s - above_1) <= 1.0 / 60 and abs(above_2_s - above_2) <= 2.0 / 60
    assert impacts_s == pytest.approx(impacts, rel=0.02)
    assert statuses_s == statuses


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_in_a_calm_the_events_fall_on_the_same_steps(design: str) -> None:
    """Events inside a stride take it back (the single steps find them): the winch start,
    the boom's arrival and the craft winch's start fall on the very same step, the water
    entry within one step, and the calm peaks stay within 0.1 %."""
    calm = SeaState(hs_m=0.0, tp_s=8.0, name='calm')
    fine = simulate_launch(load_launch_config(design, overrides=SINGLE), calm, 1).peaks.to_dict()
    coarse = simulate_launch(load_launch_config(design), calm, 1).peaks.to_dict()
    for name in EVENT_TIMES:
        assert coarse[name] == fine[name] or (math.isnan(fine[name]) and math.isnan(coarse[name])), name
    assert abs(coarse['time_to_water_s'] - fine['time_to_water_s']) <= 0.005 + 1e-9
    for name in ('splash_accel_z_up_max_g', 'splash_accel_z_down_max_g', 'wire_tension_max_n',
                 'launch_accel_y_max_g'):
        assert coarse[name] == pytest.approx(fine[name], rel=1e-3), name


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_every_step_start_is_still_written_and_the_series_match(design: str) -> None:
    """A 200 Hz series (a row at every 5 ms step start, skipped ones included) has every row,
    on the grid, and its craft acceleration stays within 1 mg of the single steps'."""
    sea = sea_state_by_number(5)
    fine = simulate_launch(load_launch_config(design, overrides=SINGLE), sea, 4, output_rate_hz=200.0).series
    coarse = simulate_launch(load_launch_config(design), sea, 4, output_rate_hz=200.0).series
    assert fine is not None and coarse is not None
    n = min(fine['time_s'].size, coarse['time_s'].size)
    assert abs(fine['time_s'].size - coarse['time_s'].size) <= 1
    np.testing.assert_allclose(np.diff(coarse['time_s']), 0.005, atol=1e-9)
    np.testing.assert_array_equal(coarse['time_s'][:n], fine['time_s'][:n])
    dry = (fine['phase'][:n] < 2) & (coarse['phase'][:n] < 2)
    assert np.max(np.abs(coarse['craft_az_m_s2'][:n][dry] - fine['craft_az_m_s2'][:n][dry])) < 1e-3 * 9.81


def test_timed_entry_runs_take_no_stride() -> None:
    """A timed hold brakes the winch at a pay-out reached mid-step: those runs keep single
    steps throughout, bit for bit."""
    sea = sea_state_by_number(3)
    timed = {'sequence': {'timed_entry': True}}
    fine = simulate_ensemble(load_launch_config('conventional', overrides={**timed, **SINGLE}), sea, [1, 2],
                             entry_times_s=[80.0, 90.0])
    coarse = simulate_ensemble(load_launch_config('conventional', overrides=timed), sea, [1, 2],
                               entry_times_s=[80.0, 90.0])
    assert [r.to_dict() for r in fine] == [r.to_dict() for r in coarse]


def test_a_live_session_gets_each_craft_sample_with_its_motion_sample() -> None:
    """launch_dynamics starts a session at a motion stamp and advances on every 50 Hz sample.
    Strides start on multiples of their length in absolute time, where the samples fall,
    so none waits for the next sample (the advisory's latency): at wall-clock stamps, each
    pushed sample returns the craft sample of its own stamp, with strides as without."""
    from rescue_craft_sim.vessel.fpso_motion import FpsoResponse
    from rescue_craft_sim.vessel.rao import load_rao_table
    from rescue_craft_sim.craft.simulation import LaunchSession
    from rescue_craft_sim.sea.waves import realise_waves
    sea, start_s = sea_state_by_number(5), 1.8e9 + 3.3
    peaks = []
    for overrides in (SINGLE, None):
        config = load_launch_config('conventional', overrides={'numerics': {'output_rate_hz': 50.0,
                                                                            **(overrides or {}).get('numerics', {})}})
        waves = realise_waves(sea, 7, config.waves)
        stamps = (np.round((start_s - 1.0) / 0.02) + np.arange(0, 3000)) * 0.02
        motion = FpsoResponse(waves, load_rao_table(config.fpso.rao_path())).motion(stamps)
        session = LaunchSession(config, sea, 7, start_s, waves=waves)
        checked = 0
        for i, stamp in enumerate(stamps):
            session.push_motion(stamp, motion.displacement[:, i], motion.velocity[:, i], motion.acceleration[:, i])
            got = session.advance()
            if session.finished:
                break
            if stamp >= start_s:
                assert got and abs(got[-1]['time_s'] - stamp) < 1e-6, stamp
                checked += 1
        assert checked > 2000
        peaks.append(session.peaks().to_dict())
    assert peaks[0]['status'] == peaks[1]['status'] == 'released'
    assert peaks[1]['launch_accel_z_down_max_g'] != peaks[0]['launch_accel_z_down_max_g']   # strides taken
