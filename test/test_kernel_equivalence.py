"""The wave gate of the launch kernel (docs/dynamics.md, "Wave at the craft only where it
can matter") changes no result: the same peaks and time series, bit for bit, with the
gate on and off; and its bound on the wave is never below the wave itself.

The wave sum at the craft (256 components at every right-hand-side evaluation) was most of
the kernel's time; the gate skips it while the keel is provably above the surface, so a
skip must mean a dry craft exactly as the evaluated wave would give it.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from rescue_craft_sim.craft.dynamics.equations import (W_GATE_ON, WORK_SIZE, anchor_wave,
                                                 wave_at, wave_cache_size, wave_may_reach)
from rescue_craft_sim.craft.simulation import load_launch_config, simulate_ensemble, simulate_launch
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.waves import realise_waves
from session_feed import feed_in_pieces

SEEDS = list(range(20))
OFF = {'numerics': {'wave_gating': False}}


def _same(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a):
        return math.isnan(b)
    return a == b


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_gate_gives_the_same_peaks_bit_for_bit_in_sea_state_5(design: str) -> None:
    sea = sea_state_by_number(5)
    gated = simulate_ensemble(load_launch_config(design), sea, SEEDS)
    reference = simulate_ensemble(load_launch_config(design, overrides=OFF), sea, SEEDS)
    assert {p.status for p in gated} <= {'released', 'capsized', 'fender_limit', 'hook_above_davit'}
    for a, b in zip(gated, reference):
        da, db = a.to_dict(), b.to_dict()
        differing = [name for name in da if not _same(da[name], db[name])]
        assert not differing, f'seed {a.seed}: {differing}'


@pytest.mark.parametrize('design', ['conventional', 'concept'])
def test_gate_gives_the_same_time_series(design: str) -> None:
    """The series report the wave at the craft (elevation, keel height, heel from the slope):
    the gate is off at the steps that write them, so they do not change either."""
    sea = sea_state_by_number(6)
    gated = simulate_launch(load_launch_config(design), sea, 3, output_rate_hz=20.0)
    reference = simulate_launch(load_launch_config(design, overrides=OFF), sea, 3, output_rate_hz=20.0)
    assert gated.series is not None and reference.series is not None
    assert np.any(gated.series['zeta_at_craft_m'] != 0.0)   # the wave is in the series
    for name, values in reference.series.items():
        np.testing.assert_array_equal(gated.series[name], values, err_msg=name)


def _bound_check(y0: float, t0: float, points: np.ndarray) -> None:
    """At every (y, t) near an anchor, a keel exactly at the evaluated wave (or below it)
    must make the gate evaluate the wave: no false skip."""
    waves = realise_waves(sea_state_by_number(7), 11)
    args = (waves.omega_rad_s, waves.wavenumber_rad_m, waves.amplitude_m, waves.phase_rad)
    work = np.zeros(WORK_SIZE)
    work[W_GATE_ON] = 1.0
    cache = np.zeros(wave_cache_size(waves.omega_rad_s.size))
    out = np.zeros(7)
    wave_at(y0, t0, *args, cache, out)
    anchor_wave(y0, t0, out, work)
    skipped_above = 0
    for dy, dt in points:
        y, t = y0 + dy, t0 + dt
        wave_at(y, t, *args, cache, out)
        assert wave_may_reach(out[0], y, t, *args[:3], work), (dy, dt, out[0])
        assert wave_may_reach(out[0] - 0.5, y, t, *args[:3], work)
        skipped_above += not wave_may_reach(out[0] + 10.0, y, t, *args[:3], work)
    assert skipped_above > 0.5 * len(points)   # and it does skip a keel well clear of the crest


def test_bound_never_below_the_wave() -> None:
    rng = np.random.default_rng(5)
    points = np.column_stack([rng.uniform(-3.0, 3.0, 400), rng.uniform(-2.0, 2.0, 400)])
    points[:100] *= 1e-3      # the stages of one step: the second-order bound is tight there
    _bound_check(31.0, 123.4, points)


def test_bound_holds_at_wall_clock_times() -> None:
    """Live sessions run at stamps ~1.8e9 s, where ω t carries ~1e-6 rad of rounding."""
    rng = np.random.default_rng(6)
    points = np.column_stack([rng.uniform(-1.0, 1.0, 200), rng.uniform(-0.5, 0.5, 200)])
    _bound_check(30.0, 1.8e9 + 0.37, points)


def test_far_above_the_sea_the_gate_skips_at_once() -> None:
    """With no anchor yet, only the hard bound Σ|a_i| applies."""
    waves = realise_waves(sea_state_by_number(5), 1)
    work = np.zeros(WORK_SIZE)
    total = float(np.sum(np.abs(waves.amplitude_m)))
    args = (waves.omega_rad_s, waves.wavenumber_rad_m, waves.amplitude_m)
    assert not wave_may_reach(total + 0.01, 31.0, 50.0, *args, work)
    assert wave_may_reach(total - 0.01, 31.0, 50.0, *args, work)


def _live_gated_and_not(sequence: dict, entry_in_s: float | None, record_s: float) -> tuple:
    """A live session at stamps ~1.8e9 s fed in pieces, gate on and off: (peaks, samples) each."""
    from rescue_craft_sim.vessel.fpso_motion import FpsoResponse
    from rescue_craft_sim.vessel.rao import load_rao_table
    from rescue_craft_sim.craft.simulation import LaunchSession
    sea, start_s = sea_state_by_number(6), 1.8e9 + 3.3
    config = load_launch_config('conventional', overrides={'sequence': sequence})
    waves = realise_waves(sea, 7, config.waves)
    motion = FpsoResponse(waves, load_rao_table(config.fpso.rao_path())).motion(
        start_s - 1.0 + np.arange(0.0, record_s, 0.05))
    runs = []
    for cfg in (config, load_launch_config('conventional', overrides={**OFF, 'sequence': sequence})):
        session = LaunchSession(cfg, sea, 7, start_s, waves=waves,
                                entry_time_s=None if entry_in_s is None else start_s + entry_in_s)
        samples = feed_in_pieces(session, motion, advance_every=7)
        runs.append((session.peaks().to_dict(), samples, [kind for _, kind, _ in session.events]))
    return runs


@pytest.mark.parametrize('timed', [False, True], ids=['untimed', 'timed_entry'])
def test_gate_leaves_a_live_session_at_wall_clock_stamps_unchanged(timed: bool) -> None:
    """A live session (the launch_dynamics node) advances in pieces, each with fresh scratch
    and no anchor, at stamps ~1.8e9 s: the same craft samples and peaks with the gate on
    and off; with the timed entry too (a hold 6.5 m, 3 σ, above the water, entering 80 s
    after the start), where the gate skips the wave through the whole hold."""
    runs = _live_gated_and_not({'timed_entry': True} if timed else {}, 80.0 if timed else None,
                               120.0 if timed else 90.0)
    (gated_peaks, gated, kinds), (reference_peaks, reference, _) = runs
    assert reference_peaks['status'] == 'released'
    assert ('hold' in kinds and 'resume' in kinds) == timed
    assert [k for k in gated_peaks if not _same(gated_peaks[k], reference_peaks[k])] == []
    assert len(gated) == len(reference) > 900     # 20 Hz through the whole launch
    assert gated == reference


def test_the_shared_luff_table_holds_the_tackle_length_at_every_stage_time() -> None:
    """A concept ensemble computes the prescribed tackle length once per stage time and
    shares it (equations.luff_table): each entry is the very value luff_unstretched_m
    gives, and a time off the integrator's grid is not answered from the table."""
    from rescue_craft_sim.craft.dynamics import layout as L
    from rescue_craft_sim.craft.dynamics.equations import (luff_from_table, luff_table,
                                                     luff_unstretched_m, no_luff_table)
    from rescue_craft_sim.craft.dynamics.statics import parameter_vector
    from rescue_craft_sim.craft.simulation import launch_timing
    config = load_launch_config('concept')
    p = parameter_vector(config, 10.0)
    timing = launch_timing(config)
    table = luff_table(p, timing.run_start_s, timing.winch_start_s)
    t_swing, dt = table[0, 0], p[L.P_DT]
    ctl = np.zeros(L.N_CONTROL)
    ctl[L.C_SWING_ACTIVE], ctl[L.C_T_SWING] = 1.0, t_swing
    for k in (0, 1, 977, 8000):
        t = timing.run_start_s + float(k) * dt      # as the integrator forms a step's time
        for ts in (t, t + 0.5 * dt, t + dt):
            row = luff_from_table(table, t_swing, ts, dt)
            assert row >= 0 and table[row, 0] == ts
            assert (table[row, 1], table[row, 2]) == luff_unstretched_m(p, ctl, ts)
    assert luff_from_table(table, t_swing, t_swing + 1.0 + 1e-7, dt) == -1
    assert luff_from_table(table, t_swing + dt, t_swing + 1.0, dt) == -1   # another swing-out start
    assert luff_from_table(no_luff_table(), t_swing, t_swing, dt) == -1


def test_a_concept_ensemble_with_the_shared_table_equals_its_runs_alone() -> None:
    """Runs of an ensemble (the shared tackle-length table) give the same peaks, bit for
    bit, as each run on its own (a single run computes every length itself)."""
    sea, config = sea_state_by_number(5), load_launch_config('concept')
    seeds = [3, 4, 5]
    together = simulate_ensemble(config, sea, seeds)
    for peaks, seed in zip(together, seeds):
        alone = simulate_launch(config, sea, seed).peaks.to_dict()
        assert [k for k, v in peaks.to_dict().items() if not _same(v, alone[k])] == [], seed
