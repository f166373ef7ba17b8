"""Public entry to the launch dynamics: one launch, an ensemble, or a live session.

>>> config = load_launch_config('conventional')
>>> result = simulate_launch(config, sea_state_by_number(5), seed=1, output_rate_hz=20)
>>> result.peaks.splash_accel_z_up_max_g

Times reported in :class:`LaunchPeaks` (``time_to_water_s``, ``release_time_s``) are from
winch start (MODEL.md §5); ``winch_start_time_s`` and the time series carry model time
(the time base of ``sequence.winch_start_s`` offline, the motion stamps live).

Spec v4 (MODEL.md header): added mass, the concept's prescribed tip motion, sail-away,
the PI constant-tension winch, swing restraints, and launches at any time of a running sea.
"""
from __future__ import annotations

import math
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any, Callable, Dict, List, NamedTuple, Optional, Sequence, Tuple, cast

import numpy as np
from scipy.special import ndtri

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.dynamics.integrator import (CAPSIZED, DIVERGED, FENDER_LIMIT, HOOK_ABOVE_DAVIT,
                                  NO_WATER_CONTACT, NOT_RECOVERED, RECOVERED, RELEASED, RUNNING, advance,
                                  advance_ensemble)
from rescue_craft_sim.craft.recovery import (RecoveryOutcome, mean_wind_force_n, recovery_initial_state,
                                             recovery_outcome, recovery_run_start_s, set_recovery_parameters)
from rescue_craft_sim.vessel.fpso_motion import AnyRao, FpsoResponse, RigidMotion, fpso_rao_for, smooth_ramp
from rescue_craft_sim.vessel.near_field import CraftWave, craft_wave, near_field_table
from rescue_craft_sim.vessel.rao import RaoTable
from rescue_craft_sim.craft.parameters import LaunchConfig, load_launch_config  # noqa: F401 - load_launch_config re-exported
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.settings.seeding import rng_streams
from rescue_craft_sim.sea.waves import GRAVITY_M_S2, WaveField, realise_waves
from rescue_craft_sim.craft.dynamics.equations import (luff_geometry, luff_table, luff_unstretched_static_m, wave_at,
                                                       wave_cache_size,
                                                       no_luff_table)
from rescue_craft_sim.craft.dynamics.statics import (parameter_vector, static_hang_tension_n, static_wire_elongation_m,
                                                     tackle_mbl_n)
from rescue_craft_sim.craft.timed_entry import descent_time_s, entry_plan, hold_height_m
from rescue_craft_sim.craft.dynamics.forces import luff_elastic_energy_j, wire_elastic_energy_j

SERIES_COLUMNS = ('time_s', 'phase') + L.DIAG_NAMES
FORE_AFT_COLUMNS = ('nock_ax_m_s2', 'fore_aft_swing_m')
"""Series columns computed beside the kernel (MODEL.md §12.3, out of the plane; not judged)."""
_HORIZON_CHUNK_S = 80.0    # FPSO motion is synthesised in chunks until every run has ended
ProgressCallback = Callable[[int, int], None]
"""``progress(runs_done, runs)`` of :func:`simulate_ensemble`: how many of the ensemble's
runs have ended (cheap and thread-safe: it is called from a watching thread too)."""
PROGRESS_PERIOD_S = 0.25
"""Wall seconds between two looks of a reporting ensemble at its runs while the kernel runs."""


class DivergedError(RuntimeError):
    """A run produced NaN/inf or left physical bounds; its numbers must not be used."""


@dataclass(frozen=True)
class LaunchPeaks:
    """Peaks of one launch (MODEL.md §8). Accelerations are magnitudes in g of the craft
    CoG's inertial acceleration; NaN means "never happened" (e.g. no water contact)."""

    design: str
    seed: int
    status: str
    failure_reason: str
    time_to_water_s: float
    release_time_s: float
    release_keel_height_m: float
    release_timed_out: bool
    launch_accel_y_max_g: float
    launch_accel_z_up_max_g: float
    launch_accel_z_down_max_g: float
    splash_accel_y_max_g: float
    splash_accel_z_up_max_g: float
    splash_accel_z_down_max_g: float
    wire_tension_max_n: float
    wire_tension_mbl_ratio: float
    collision_count: int                 # hull contacts before release ...
    collision_force_max_n: float
    collision_indentation_max_m: float
    released_accel_y_max_g: float        # ... and after release (the craft motors clear, v4)
    released_collision_count: int
    released_collision_force_max_n: float
    released_indentation_max_m: float
    hull_clearance_min_m: float
    slack_events: int
    snap_events: int
    constant_tension_saturated_s: float
    boom_reached_time_s: float
    craft_winch_start_s: float
    luff_tension_max_n: float
    luff_tension_mbl_ratio: float        # peak over the luffing tackle's MBL (parts × rope MBL)
    painter_tension_max_n: float
    winch_start_time_s: float            # model time of the winch start (the swing-out for the concept)
    simulated_s: float

    @property
    def valid(self) -> bool:
        """False when the numbers must not be used (a diverged or unfinished run). A run
        stopped at the fender's abort limit ('fender_limit') is valid: a judged outcome."""
        return self.status not in ('diverged', 'incomplete')

    def to_dict(self) -> Dict[str, Any]:
        return asdict(self)


@dataclass
class LaunchResult:
    peaks: LaunchPeaks
    series: Optional[Dict[str, np.ndarray]] = None
    wall_time_s: float = 0.0
    recovery: Optional[RecoveryOutcome] = None   # a recovery run's own outcome (MODEL.md §13.2)
    final_state: Optional[np.ndarray] = None     # the kernel's state where the run ended ...
    end_time_s: float = math.nan                 # ... at this model time (a launch hands it to its recovery)


# ---------------------------------------------------------------------------------------
# initial state (the parameter vector: craft/dynamics/statics.py)
# ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class LaunchTiming:
    """When a run starts, when its winch (the concept: its swing-out) starts, and whether
    the FPSO motion and wind ramp in from rest (model time, s; MODEL.md §5 step 2)."""

    run_start_s: float
    winch_start_s: float
    ramp_on: bool


def launch_timing(config: LaunchConfig, winch_start_s: Optional[float] = None) -> LaunchTiming:
    """``winch_start_s`` (default ``sequence.winch_start_s``) <= ramp_s: a launch from rest
    (the reference study's set-up). Beyond the ramp: a launch in the running sea, no ramp,
    the conventional craft hanging free from ``hang_s`` before, the concept's craft secured
    to its boom until the swing-out starts (so its run starts then)."""
    seq = config.sequence
    start = seq.winch_start_s if winch_start_s is None else float(winch_start_s)
    ramp_on = start <= seq.ramp_s + 1e-9
    if config.design == 'concept':
        run_start = start
    else:
        run_start = start - seq.hang_s
        if ramp_on:
            run_start = max(run_start, 0.0)
    return LaunchTiming(run_start, start, ramp_on)


def initial_state(config: LaunchConfig, p: np.ndarray, timing: Optional[LaunchTiming] = None
                  ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The state at the run's start: hanging at ``l0`` below the nock (or the boom tip at
    its start angle). The kernel settles it into the equilibrium with the nock's motion at
    its first step."""
    timing = timing or launch_timing(config)
    x = np.zeros(L.N_STATE)
    x[L.X_U] = static_wire_elongation_m(p, static_hang_tension_n(config), config.wire.initial_length_m)
    if config.design == 'concept':
        x[L.X_BETA] = p[L.P_BETA0]
    ctl = np.zeros(L.N_CONTROL)
    for name in ('t_contact', 't_release', 't_boom_reached', 't_craft_winch', 't_brake', 't_swing',
                 'painter_length0', 'ct_t0', 'hold_payout', 'hold_resume', 't_hold', 't_resume',
                 'stride_anchor_t', 't_winch_stopped', 't_luff_in'):
        ctl[L.CONTROL_NAMES.index(name)] = math.nan
    ctl[L.C_WAS_TAUT] = 1.0
    ctl[L.C_DONE_STEP] = -1.0
    ctl[L.C_RUN_START] = timing.run_start_s
    ctl[L.C_WINCH_START] = timing.winch_start_s
    ctl[L.C_RAMP_ON] = 1.0 if timing.ramp_on else 0.0
    ctl[L.C_NEXT_OUTPUT] = timing.run_start_s
    ctl[L.C_FALL_ACCEL_LIMIT] = config.winch.accel_m_s2
    peaks = np.zeros(L.N_PEAKS)
    peaks[L.K_HULL_CLEARANCE_MIN] = math.inf
    peaks[L.K_RELEASE_KEEL_HEIGHT] = math.nan
    return x, ctl, peaks


def set_hold_controls(ctl: np.ndarray, config: LaunchConfig, sea: SeaState, winch_start_s: float,
                      entry_time_s: Optional[float], height_m: float, time_origin_s: float = 0.0) -> Any:
    """The timed water entry's controls of one run (sequence.timed_entry; rescue_craft_sim/craft/timed_entry.py):
    the hold pay-out and the resume time (kernel time: model time − ``time_origin_s``) of the
    launch whose winch starts at ``winch_start_s`` (model time) and whose keel is to reach the
    water at ``entry_time_s`` (None: ``sequence.entry_time_s``; ``inf``: hold until told).
    The one place both :func:`simulate_ensemble` and :class:`LaunchSession` set them, so an
    offline run and a live session hold and resume alike. Returns the
    :class:`~rescue_craft_sim.craft.timed_entry.EntryPlan`."""
    plan = entry_plan(config, sea, winch_start_s, entry_time_s, height_m=height_m)
    ctl[L.C_HOLD_PAYOUT] = plan.hold_payout_m
    ctl[L.C_HOLD_RESUME] = plan.resume_s - time_origin_s
    return plan


def last_step(ctl: np.ndarray, p: np.ndarray, t_end_s: float) -> int:
    """The integer step count k of the last grid time run_start + k dt <= t_end_s. A time
    within a thousandth of a step of a grid time counts as on it, so stamps carrying float
    rounding (about 0.24 µs at wall-clock magnitudes) never lose their last step."""
    return int(math.floor((t_end_s - ctl[L.C_RUN_START]) / p[L.P_DT] + 1e-3))


_SPLITMIX_GAMMA = np.uint64(0x9E3779B97F4A7C15)


def _splitmix64(values: np.ndarray) -> np.ndarray:
    z = values + _SPLITMIX_GAMMA
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


def wind_gusts_m_s(sea: SeaState, seed: int, config: LaunchConfig, t_from_s: float = 0.0,
                   t_to_s: Optional[float] = None) -> Tuple[int, np.ndarray]:
    """Gust speeds (m/s) at the model times i·gust_interval_s covering [t_from_s, t_to_s]
    (default: the run's max duration): ``(first index i0, speeds)``.

    Each gust is a normal draw (mean, std of the sea state; negative draws clipped to calm)
    that is a function of the seed and of its absolute index i alone (a counter-based
    generator: splitmix64 of a key from the seed's 'wind' stream, then the inverse normal
    CDF), so one realisation has the same wind whenever a launch starts (MODEL.md §5, v4)
    and a live session at wall-clock times needs no draws from t = 0.
    """
    interval = config.environment.gust_interval_s
    t_to = t_from_s + config.sequence.max_duration_s if t_to_s is None else t_to_s
    first = int(math.floor(t_from_s / interval)) - 1
    count = int(math.ceil((t_to - t_from_s) / interval)) + 4
    key = np.uint64(rng_streams(seed)['wind'].integers(0, 2**63, dtype=np.uint64))
    index = (np.arange(count, dtype=np.int64) + first).astype(np.uint64)
    with np.errstate(over='ignore'):
        bits = _splitmix64(_splitmix64(index ^ key))
    uniform = ((bits >> np.uint64(11)).astype(float) + 0.5) * 2.0**-53
    draws = sea.wind_mean_m_s + config.environment.gust_std_factor * sea.wind_std_m_s * ndtri(uniform)
    return first, np.maximum(draws, 0.0)


def _peaks_from(config: LaunchConfig, seed: int, peaks: np.ndarray, ctl: np.ndarray,
                time_origin_s: float = 0.0) -> LaunchPeaks:
    status = {RUNNING: 'incomplete', RELEASED: 'released', CAPSIZED: 'capsized',
              DIVERGED: 'diverged', NO_WATER_CONTACT: 'no_water_contact',
              FENDER_LIMIT: 'fender_limit', HOOK_ABOVE_DAVIT: 'hook_above_davit',
              RECOVERED: 'recovered', NOT_RECOVERED: 'not_recovered'}[int(ctl[L.C_STATUS])]
    winch_start = ctl[L.C_WINCH_START]
    failure = L.FAILURES[int(ctl[L.C_FAILURE])]
    if status != 'diverged' and ctl[L.C_RELEASE_TIMED_OUT] > 0.5:
        failure = L.FAILURES[4]
    if status == 'incomplete':
        failure = 'the FPSO motion record ended before the launch did'
    if status == 'not_recovered':
        failure = 'the craft was not stowed within recovery.max_duration_s'

    def k(name: str) -> float:
        return float(peaks[L.PEAK_NAMES.index(name)])

    def since_winch(value: float) -> float:
        return float(value - winch_start) if math.isfinite(value) else math.nan

    return LaunchPeaks(
        design=config.design, seed=int(seed), status=status, failure_reason=failure,
        time_to_water_s=since_winch(ctl[L.C_T_CONTACT]),
        release_time_s=since_winch(ctl[L.C_T_RELEASE]),
        release_keel_height_m=k('release_keel_height'),
        release_timed_out=bool(ctl[L.C_RELEASE_TIMED_OUT] > 0.5),
        launch_accel_y_max_g=k('launch_accel_y_max'),
        launch_accel_z_up_max_g=k('launch_accel_z_up_max'),
        launch_accel_z_down_max_g=k('launch_accel_z_down_max'),
        splash_accel_y_max_g=k('splash_accel_y_max'),
        splash_accel_z_up_max_g=k('splash_accel_z_up_max'),
        splash_accel_z_down_max_g=k('splash_accel_z_down_max'),
        wire_tension_max_n=k('wire_tension_max'),
        wire_tension_mbl_ratio=k('wire_tension_max') / config.wire.mbl_n,
        collision_count=int(k('collision_count')), collision_force_max_n=k('collision_force_max'),
        collision_indentation_max_m=k('indentation_max'),
        released_accel_y_max_g=k('released_accel_y_max'),
        released_collision_count=int(k('released_collision_count')),
        released_collision_force_max_n=k('released_collision_force_max'),
        released_indentation_max_m=k('released_indentation_max'),
        hull_clearance_min_m=k('hull_clearance_min'),
        slack_events=int(k('slack_events')), snap_events=int(k('snap_events')),
        constant_tension_saturated_s=k('ct_saturated_s'),
        boom_reached_time_s=since_winch(ctl[L.C_T_BOOM_REACHED]),
        craft_winch_start_s=since_winch(ctl[L.C_T_CRAFT_WINCH]),
        luff_tension_max_n=k('luff_tension_max'),
        luff_tension_mbl_ratio=k('luff_tension_max') / tackle_mbl_n(config),
        painter_tension_max_n=k('painter_tension_max'),
        winch_start_time_s=float(winch_start + time_origin_s),
        simulated_s=k('steps') * config.numerics.time_step_s,
    )


# ---------------------------------------------------------------------------------------
# offline runs
# ---------------------------------------------------------------------------------------

def launch_rao(config: LaunchConfig, waves_list: Sequence[WaveField]) -> AnyRao:
    """The FPSO's RAO table for these realisations (vessel.fpso_motion.fpso_rao_for): the v4 beam
    table when every component of every one comes from 90°, else the six-DoF table."""
    other = next((w for w in waves_list if not w.is_beam), None)
    if other is None or not isinstance(config.rao, RaoTable):
        return config.rao   # read with the configuration: the beam table, or a six-DoF rao_file
    return fpso_rao_for(config.fpso, other if other is not None else (waves_list[0] if waves_list else None),
                        config.folder)


def craft_waves(config: LaunchConfig, waves_list: Sequence[WaveField], n: Optional[int] = None) -> List[CraftWave]:
    """The kernel's wave at the craft for each realisation (vessel.near_field): the incident wave
    at the davit station, or the hull's near field with ``waves.near_field: bem``."""
    table = None
    if config.waves.near_field == 'bem':
        path = Path(config.waves.near_field_file)
        table = near_field_table(path if path.is_absolute() else config.folder / path)
    n = max(w.omega_rad_s.size for w in waves_list) if n is None else n
    return [craft_wave(w, config.fpso.davit_station_m, table, 0.5 * config.fpso.beam_m, n) for w in waves_list]


def _motion_samples(config: LaunchConfig, response: Optional[FpsoResponse],
                    base_motion: Optional[RigidMotion], t_from: float, t_to: float) -> RigidMotion:
    if base_motion is not None:
        return base_motion
    dt = config.numerics.motion_sample_interval_s
    t = np.arange(t_from, t_to + 0.5 * dt, dt)
    assert response is not None, 'a response is needed when no base motion is given'
    return response.motion(t)


class _KernelWaves(NamedTuple):
    """The kernel's wave arrays at the craft, one row per run (equations.wave_at)."""

    omega: np.ndarray
    k: np.ndarray
    amp: np.ndarray
    phase: np.ndarray

    def rows(self, runs: np.ndarray) -> '_KernelWaves':
        return _KernelWaves(self.omega[runs], self.k[runs], self.amp[runs], self.phase[runs])


def _wave_arrays(config: LaunchConfig, waves_list: Sequence[WaveField]) -> Tuple[_KernelWaves, float]:
    """The kernel's wave arrays, one row per run, and the wave bound."""
    rows = craft_waves(config, waves_list)
    return (_KernelWaves(np.stack([r.omega_rad_s for r in rows]), np.stack([r.k_table for r in rows]),
                         np.stack([r.amplitude_m for r in rows]), np.stack([r.phase_rad for r in rows])),
            max(r.elevation_bound_m for r in rows))


def _ensemble_timings(config: LaunchConfig, n_runs: int, operation: str,
                      winch_starts_s: Optional[Sequence[float]], entry_times_s: Optional[Sequence[float]],
                      initial_states: Optional[Sequence[np.ndarray]]) -> Tuple[LaunchConfig, List[LaunchTiming]]:
    """Each run's timing after the arguments' checks, and the configuration it runs with (a
    recovery's: its own run start and duration)."""
    starts: List[Optional[float]] = [None] * n_runs if winch_starts_s is None else list(winch_starts_s)
    if len(starts) != n_runs:
        raise ValueError(f'winch_starts_s has {len(starts)} entries for {n_runs} seeds')
    if operation not in ('launch', 'recovery'):
        raise ValueError(f'operation {operation!r} is not launch or recovery')
    recovery = operation == 'recovery'
    if recovery and (entry_times_s is not None or config.sequence.timed_entry):
        raise ValueError('a recovery takes no timed entry')
    if initial_states is not None and (not recovery or len(initial_states) != n_runs):
        raise ValueError('initial_states: one state per seed, for a recovery only')
    if recovery:   # a recovery's winch start is its hook-on (default recovery.hook_on_s)
        sequence = replace(config.sequence, max_duration_s=config.recovery.max_duration_s)
        hook_ons = [config.recovery.hook_on_s if start is None else float(start) for start in starts]
        return (replace(config, sequence=sequence),
                [LaunchTiming(*_recovery_start(config, hook_on)) for hook_on in hook_ons])
    if entry_times_s is not None and not config.sequence.timed_entry:
        raise ValueError('entry_times_s needs sequence.timed_entry')
    return config, [launch_timing(config, start) for start in starts]


def _recovery_start(config: LaunchConfig, hook_on_s: float) -> Tuple[float, float, bool]:
    run_start, ramp_on = recovery_run_start_s(config, hook_on_s)
    return run_start, hook_on_s, ramp_on


def _initial_states(config: LaunchConfig, p: np.ndarray, timings: Sequence[LaunchTiming], recovery: bool,
                    handed_over: Optional[Sequence[np.ndarray]]) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every run's state, controls and peaks at its start, one row each (a recovery's state
    ``handed_over``, if given)."""
    n_runs = len(timings)
    xs = np.zeros((n_runs, L.N_STATE))
    ctls = np.zeros((n_runs, L.N_CONTROL))
    peaks = np.zeros((n_runs, L.N_PEAKS))
    for r, timing in enumerate(timings):
        if recovery:
            xs[r], ctls[r], peaks[r] = recovery_initial_state(config, p, timing.run_start_s, timing.ramp_on,
                                                             timing.winch_start_s)
            if handed_over is not None:   # handed over: the kernel must not place it afloat
                xs[r] = handed_over[r]
                ctls[r, L.C_EQUILIBRATED] = 1.0
        else:
            xs[r], ctls[r], peaks[r] = initial_state(config, p, timing)
    return xs, ctls, peaks


def _set_timed_entries(ctls: np.ndarray, config: LaunchConfig, sea: SeaState, rao: AnyRao,
                       timings: Sequence[LaunchTiming], entry_times_s: Optional[Sequence[float]]) -> None:
    """Every run's hold controls for the timed water entry (sequence.timed_entry)."""
    height = hold_height_m(config, sea, rao)
    entries: List[Optional[float]] = [None] * len(timings) if entry_times_s is None else list(entry_times_s)
    if len(entries) != len(timings):
        raise ValueError(f'entry_times_s has {len(entries)} entries for {len(timings)} seeds')
    for r, timing in enumerate(timings):
        set_hold_controls(ctls[r], config, sea, timing.winch_start_s, entries[r], height)


def _ensemble_span_s(config: LaunchConfig, timings: Sequence[LaunchTiming]) -> Tuple[float, float]:
    """Model time from the earliest run start to the latest run's end at its max duration."""
    return (min(t.run_start_s for t in timings),
            max(t.run_start_s for t in timings) + config.sequence.max_duration_s)


def _ensemble_gusts(config: LaunchConfig, sea: SeaState, seeds: Sequence[int], timings: Sequence[LaunchTiming]
                    ) -> Tuple[int, np.ndarray]:
    """Every run's gusts over the ensemble's span on one absolute grid: (first index, one row per run)."""
    first_start, last_end = _ensemble_span_s(config, timings)
    gust_sets = [wind_gusts_m_s(sea, s, config, first_start, last_end) for s in seeds]
    return gust_sets[0][0], np.stack([values for _, values in gust_sets])


class _MotionRecord:
    """The FPSO motion the kernel reads, one row per held run: a given record (``base_motions``,
    used once, to its end) or each run's response on the fixed absolute grid j·dt_motion, from
    just before the earliest run start, extended in chunks for the runs still running."""

    def __init__(self, config: LaunchConfig, responses: Sequence[FpsoResponse],
                 base_motions: Optional[Sequence[RigidMotion]], first_start_s: float) -> None:
        self.responses, self.base_motions = responses, base_motions
        self.dt_s = config.numerics.motion_sample_interval_s
        self.j_next = int(math.floor(first_start_s / self.dt_s)) - 2
        self.held = np.arange(len(responses))
        self.times: np.ndarray = np.zeros(0)
        self.parts: List[np.ndarray] = []    # displacements, velocities, accelerations

    def extend(self, t_next_s: float, last_end_s: float, running: np.ndarray) -> float:
        """Hold the motion to just past ``t_next_s`` (a given record: to its end) for the runs
        ``running``; returns the time the runs may advance to."""
        if self.base_motions is not None:
            self.times = self.base_motions[0].time_s
            self.parts = [np.stack([m.displacement for m in self.base_motions]),
                          np.stack([m.velocity for m in self.base_motions]),
                          np.stack([m.acceleration for m in self.base_motions])]
            return min(last_end_s, float(self.base_motions[0].time_s[-1]))
        j_new = int(math.ceil(t_next_s / self.dt_s)) + 2    # two samples past t_next
        grid = np.arange(self.j_next, j_new) * self.dt_s
        if self.parts:   # an extension: only for the runs still running (a few)
            keep = np.searchsorted(self.held, running)
            self.parts, self.held = [part[keep] for part in self.parts], running
        segments = _map_runs(lambda r: self.responses[r].motion(grid), self.held.tolist())
        new = [np.stack([m.displacement for m in segments]), np.stack([m.velocity for m in segments]),
               np.stack([m.acceleration for m in segments])]
        if self.parts:
            self.times = np.concatenate([self.times, grid])
            self.parts = [np.concatenate([old, part], axis=2) for old, part in zip(self.parts, new)]
        else:
            self.times, self.parts = grid, new
        self.j_next = j_new
        return t_next_s

    def rows(self, running: np.ndarray) -> List[np.ndarray]:
        """Displacements, velocities and accelerations of the runs ``running`` (all held)."""
        motion_rows = np.searchsorted(self.held, running)
        if motion_rows.size == self.held.size:      # every held run is running: the arrays as they are
            return self.parts
        return [part[motion_rows] for part in self.parts]


@dataclass
class _EnsembleRuns:
    """The ensemble's kernel state, one row per run: state, controls, peaks, output rows and how
    many of those are filled."""

    xs: np.ndarray
    ctls: np.ndarray
    peaks: np.ndarray
    outs: np.ndarray
    filled: np.ndarray

    def running(self) -> np.ndarray:
        return np.flatnonzero(self.ctls[:, L.C_STATUS] == RUNNING)

    def advance(self, running: np.ndarray, t_next_s: float, p: np.ndarray, motion: _MotionRecord,
                waves: _KernelWaves, gusts: np.ndarray, luff_tab: np.ndarray,
                progress: Optional[ProgressCallback]) -> None:
        """Advance the runs ``running`` to ``t_next_s``, each continuing its output where it stopped."""
        disps, vels, accs = motion.rows(running)
        k_ends = np.array([last_step(self.ctls[r], p, t_next_s) for r in running], dtype=np.int64)
        sub_x, sub_ctl, sub_peaks = self.xs[running], self.ctls[running], self.peaks[running]
        sub_out = self.outs[running]
        n_runs, wave = self.xs.shape[0], waves.rows(running)
        with _RunWatch(progress, sub_ctl, n_runs - running.size, n_runs):
            got = _advance_many(sub_x, sub_ctl, sub_peaks, k_ends, p, motion.times, disps, vels, accs,
                                wave.omega, wave.k, wave.amp, wave.phase, gusts[running], sub_out,
                                self.filled[running], luff_tab)
        self.xs[running], self.ctls[running], self.peaks[running] = sub_x, sub_ctl, sub_peaks
        self.outs[running], self.filled[running] = sub_out, got


def _run_to_end(runs: _EnsembleRuns, p: np.ndarray, motion: _MotionRecord,
                waves: _KernelWaves, gusts: np.ndarray, luff_tab: np.ndarray, span_s: Tuple[float, float],
                progress: Optional[ProgressCallback]) -> None:
    """Advance the runs chunk by chunk of FPSO motion until every one has ended (a given record:
    once, to its end)."""
    t_end, last_end = span_s
    while t_end < last_end and np.any(runs.ctls[:, L.C_STATUS] == RUNNING):
        running = runs.running()
        t_next = motion.extend(min(t_end + _HORIZON_CHUNK_S, last_end), last_end, running)
        runs.advance(running, t_next, p, motion, waves, gusts, luff_tab, progress)
        t_end = t_next
        if motion.base_motions is not None:   # a given record is used once, to its end
            break


def _ensemble_result(config: LaunchConfig, sea: SeaState, seed: int, r: int, runs: _EnsembleRuns,
                     p: np.ndarray, waves: _KernelWaves, response: FpsoResponse, timing: LaunchTiming,
                     rao: AnyRao, return_series: bool, recovery: bool, wall_per_run_s: float
                     ) -> LaunchPeaks | LaunchResult:
    """Run ``r``'s peaks, or its :class:`LaunchResult` (with the series when ``return_series``,
    a recovery's outcome for a recovery)."""
    run_ctl = runs.ctls[r]
    if recovery:   # its 'release' slot only switched the engine's thrust on: no release to report
        run_ctl = run_ctl.copy()
        run_ctl[L.C_T_RELEASE] = math.nan
    peak = _peaks_from(config, seed, runs.peaks[r], run_ctl)
    if not return_series and not recovery:
        return peak
    result = LaunchResult(peak, None, wall_per_run_s, final_state=runs.xs[r].copy(),
                          end_time_s=float(runs.ctls[r, L.C_RUN_START] + runs.peaks[r, L.K_STEPS] * p[L.P_DT]))
    if return_series:
        series: Dict[str, np.ndarray] = {name: runs.outs[r, :runs.filled[r], j].copy()
                                         for j, name in enumerate(SERIES_COLUMNS)}
        on_wire = (series['phase'] < 3) | (series['phase'] > 4)   # neither released nor alongside
        series['slack'] = (series['wire_tension_n'] <= 0.0) & on_wire
        fill_wave_at_craft(series, waves.omega[r], waves.k[r], waves.amp[r], waves.phase[r])
        series.update(fore_aft_series(config, response, series, timing))
        result.series = series
    if recovery:
        result.recovery = recovery_outcome(config, sea, p, runs.ctls[r], runs.peaks[r], rao)
    return result


def simulate_ensemble(config: LaunchConfig, sea: SeaState, seeds: Sequence[int], *,
                      base_motions: Optional[Sequence[RigidMotion]] = None,
                      waves: Optional[Sequence[WaveField]] = None,
                      output_rate_hz: Optional[float] = None,
                      return_series: bool = False,
                      winch_starts_s: Optional[Sequence[float]] = None,
                      entry_times_s: Optional[Sequence[float]] = None,
                      progress: Optional[ProgressCallback] = None,
                      operation: str = 'launch',
                      initial_states: Optional[Sequence[np.ndarray]] = None) -> List[Any]:
    """Run one launch per seed (in parallel over the cores). Returns a list of
    :class:`LaunchPeaks`, or of :class:`LaunchResult` when ``return_series``.

    ``base_motions`` (one per seed, same absolute time grid) drive the FPSO instead of the
    RAO response; ``waves`` set the wave at the craft (default: each seed's realisation).
    ``winch_starts_s`` (one per seed, model time) start each run's winch at its own time
    (default ``sequence.winch_start_s``): a window search runs its candidates in one call.
    ``entry_times_s`` (one per seed, model time; needs ``sequence.timed_entry``): each run's
    timed water entry (default ``sequence.entry_time_s``; rescue_craft_sim/craft/timed_entry.py).
    ``operation='recovery'`` runs the recovery of MODEL.md §13 instead (config/recovery.yaml;
    craft/recovery.py; no timed entry; ``winch_starts_s`` are then each run's hook-on,
    default ``recovery.hook_on_s``, as a lift window's candidates): each result is then a
    :class:`LaunchResult` whose ``recovery`` holds the recovery's own outcome.
    ``initial_states`` (recovery only, one kernel state per seed): each recovery starts from
    it, the craft handed over as it is (a launch's end, :func:`simulate_launch_recovery`),
    instead of placed afloat at rest at its static draft.
    ``progress(runs_done, runs)`` (:data:`ProgressCallback`) is called at the start, every
    :data:`PROGRESS_PERIOD_S` while the kernel runs (when the count changed; from a watching
    thread, :class:`_RunWatch`) and at the end; it changes no result.
    """
    started = time.perf_counter()
    seeds = [int(s) for s in seeds]
    if not seeds:
        return []
    if progress is not None:
        progress(0, len(seeds))
    if output_rate_hz is not None:
        config = replace(config, numerics=replace(config.numerics, output_rate_hz=output_rate_hz))
    n_runs, recovery = len(seeds), operation == 'recovery'
    config, timings = _ensemble_timings(config, n_runs, operation, winch_starts_s, entry_times_s, initial_states)
    field_list = _map_runs(lambda r: waves[r] if waves is not None else realise_waves(sea, seeds[r], config.waves),
                           range(n_runs))
    rao = launch_rao(config, field_list)   # once per ensemble, not per run
    responses = _map_runs(lambda r: FpsoResponse(field_list[r], rao, config.fpso), range(n_runs))
    kernel_waves, wave_bound = _wave_arrays(config, field_list)
    p = parameter_vector(config, wave_bound)
    if recovery:
        set_recovery_parameters(p, config, sea, rao)
    xs, ctls, peaks = _initial_states(config, p, timings, recovery, initial_states)
    if config.sequence.timed_entry:   # off (the default): the hold controls stay NaN
        _set_timed_entries(ctls, config, sea, rao, timings, entry_times_s)
    p[L.P_GUST_FIRST_INDEX], gusts = _ensemble_gusts(config, sea, seeds, timings)
    luff_tab = no_luff_table() if recovery else _shared_luff_table(config, p, timings)
    rows = int(config.sequence.max_duration_s * config.numerics.output_rate_hz) + 2 if output_rate_hz else 0
    runs = _EnsembleRuns(xs, ctls, peaks, np.zeros((n_runs, rows, 2 + L.N_DIAG)), np.zeros(n_runs, dtype=np.int64))
    span_s = _ensemble_span_s(config, timings)
    _run_to_end(runs, p, _MotionRecord(config, responses, base_motions, span_s[0]), kernel_waves, gusts,
                luff_tab, span_s, progress)
    if progress is not None:
        progress(n_runs, n_runs)
    wall = time.perf_counter() - started
    return [_ensemble_result(config, sea, seed, r, runs, p, kernel_waves, responses[r], timings[r], rao,
                             return_series, recovery, wall / n_runs) for r, seed in enumerate(seeds)]


def fill_wave_at_craft(series: Dict[str, np.ndarray], w_omega: np.ndarray, w_k: np.ndarray, w_amp: np.ndarray,
                      w_phase: np.ndarray) -> None:
    """``zeta_at_craft_m`` (and ``keel_above_water_m``) at the output samples where the kernel did
    not evaluate the wave (a keel above any wave: the forces need none there, the reader does),
    from the kernel's own wave function at the craft's (y, t). Where it did, nothing changes."""
    skipped = np.flatnonzero((series['zeta_at_craft_m'] == 0.0) & (series['draft_m'] == 0.0))
    if skipped.size == 0:
        return
    cache = np.zeros(wave_cache_size(w_omega.size))
    out = np.zeros(7)
    zeta = series['zeta_at_craft_m']
    for i in skipped:
        wave_at(float(series['craft_y_m'][i]), float(series['time_s'][i]), w_omega, w_k, w_amp, w_phase, cache, out)
        zeta[i] = out[0]
    series['keel_above_water_m'][skipped] -= zeta[skipped]


def fore_aft_series(config: LaunchConfig, response: FpsoResponse, series: Dict[str, np.ndarray],
                    timing: LaunchTiming) -> Dict[str, np.ndarray]:
    """The nock's fore-aft acceleration and the fore-aft swing of the craft on a linear pendulum of
    the current wire length driven by it, until release (MODEL.md §12.3): ``ẍ + 2ζω₀ẋ + ω₀²x = −a``,
    ω₀² = g/ℓ(t), ζ the wire's swing damping ratio, RK4 on the output grid (a and ℓ linear within a
    step; the FPSO motion ramped in as the kernel ramps it). Zero with a v4 beam table."""
    t = np.asarray(series['time_s'], dtype=float)
    accel = np.zeros(t.size)
    swing = np.zeros(t.size)
    if t.size == 0:
        return {'nock_ax_m_s2': accel, 'fore_aft_swing_m': swing}
    x, v, a = response.fore_aft(t)
    if timing.ramp_on:
        r, dr, ddr = smooth_ramp(t, config.sequence.ramp_s)
        a = ddr * x + 2.0 * dr * v + r * a
    accel[:] = a
    g = config.environment.gravity_m_s2
    zeta_ratio = config.wire.swing_damping_ratio + config.restraints.davit_friction_damping_ratio
    length = np.maximum(np.asarray(series['wire_length_m'], dtype=float) + config.wire.hook_to_cog_m, 0.1)
    hanging = np.asarray(series['phase']) < 3
    state = np.zeros(2)

    def deriv(s: np.ndarray, acc: float, ell: float) -> np.ndarray:
        w0 = math.sqrt(g / ell)
        return np.array([s[1], -acc - 2.0 * zeta_ratio * w0 * s[1] - w0 * w0 * s[0]])
    for i in range(1, t.size):
        if not hanging[i]:
            break
        h = t[i] - t[i - 1]
        a0, a1 = accel[i - 1], accel[i]
        l0, l1 = length[i - 1], length[i]
        k1 = deriv(state, a0, l0)
        k2 = deriv(state + 0.5 * h * k1, 0.5 * (a0 + a1), 0.5 * (l0 + l1))
        k3 = deriv(state + 0.5 * h * k2, 0.5 * (a0 + a1), 0.5 * (l0 + l1))
        k4 = deriv(state + h * k3, a1, l1)
        state = state + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        swing[i] = state[0]
    return {'nock_ax_m_s2': accel, 'fore_aft_swing_m': swing}


def fore_aft_summary(series: Dict[str, np.ndarray]) -> Dict[str, Optional[float]]:
    """``simulate --json``'s ``fore_aft``: peak |nock acceleration| (m/s², g) and peak |swing| (m)
    until release; None without a series."""
    hanging = np.asarray(series['phase']) < 3
    if not np.any(hanging):
        return {'nock_accel_max_m_s2': None, 'nock_accel_max_g': None, 'swing_amplitude_max_m': None}
    accel = float(np.max(np.abs(series['nock_ax_m_s2'][hanging])))
    return {'nock_accel_max_m_s2': round(accel, 4), 'nock_accel_max_g': round(accel / GRAVITY_M_S2, 5),
            'swing_amplitude_max_m': round(float(np.max(np.abs(series['fore_aft_swing_m'][hanging]))), 4)}


_SETUP_THREADS_FROM = 16   # runs: below this the thread pool costs more than it saves


class _RunWatch:
    """While the compiled ensemble advances ``ctls`` (the copy the kernel writes, without the
    GIL), a thread counts every :data:`PROGRESS_PERIOD_S` the runs that have ended and
    reports them to ``progress``; the kernel itself is never interrupted, so the report costs
    it nothing. Reading a status while a kernel thread writes it is harmless: each is one
    float64, and an unfinished write only delays a count by a period."""

    def __init__(self, progress: Optional[ProgressCallback], ctls: np.ndarray, ended_before: int,
                 n_runs: int) -> None:
        self.progress, self.ctls, self.ended_before, self.n_runs = progress, ctls, ended_before, n_runs
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self._reported = -1

    def _report(self) -> None:
        assert self.progress is not None
        ended = self.ended_before + int(np.count_nonzero(self.ctls[:, L.C_STATUS] != RUNNING))
        if ended != self._reported:
            self._reported = ended
            self.progress(ended, self.n_runs)

    def _watch(self) -> None:
        while not self._stop.wait(PROGRESS_PERIOD_S):
            self._report()

    def __enter__(self) -> '_RunWatch':
        if self.progress is not None:
            self._thread = threading.Thread(target=self._watch, name='ensemble-progress', daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *_exc: Any) -> None:
        if self._thread is not None:
            self._stop.set()
            self._thread.join()
            self._report()   # the count at the kernel's return, exactly


def _map_runs(fn: Callable[[Any], Any], items: Sequence[Any]) -> List[Any]:
    """``[fn(item) for item in items]``, on a thread per core for a large ensemble: the
    per-run set-up (wave realisation, FPSO motion synthesis) is numpy work that releases
    the GIL, and it would otherwise run on one core while the others wait for the kernel.
    Each run's result is computed exactly as in a serial loop."""
    items = list(items)
    workers = min(os.cpu_count() or 1, 8)
    if len(items) < _SETUP_THREADS_FROM or workers < 2:
        return [fn(item) for item in items]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(fn, items))


def _shared_luff_table(config: LaunchConfig, p: np.ndarray, timings: Sequence[LaunchTiming]) -> np.ndarray:
    """The concept's prescribed tackle lengths, computed once for the runs that start like
    the first (a prediction: all of them) instead of once per run (the kernel checks the
    start and every time to the bit, so other runs compute their own, as before)."""
    if config.design != 'concept' or len(timings) < 2:
        return cast(np.ndarray, no_luff_table())   # the kernels are untyped
    return cast(np.ndarray, luff_table(p, timings[0].run_start_s, timings[0].winch_start_s))


def _advance_many(xs: np.ndarray, ctls: np.ndarray, peaks: np.ndarray, k_ends: np.ndarray, p: np.ndarray,
                  times: np.ndarray, disps: np.ndarray, vels: np.ndarray, accs: np.ndarray, w_omega: np.ndarray,
                  w_k: np.ndarray, w_amp: np.ndarray, w_phase: np.ndarray, gusts: np.ndarray, outs: np.ndarray,
                  filled: np.ndarray, luff_tab: np.ndarray) -> np.ndarray:
    """Advance every run to its step k_end, keeping each run's output rows (``filled`` already used)."""
    if outs.shape[1] == 0:
        return cast(np.ndarray, advance_ensemble(xs, ctls, peaks, k_ends, p, times, disps, vels, accs,
                                                 w_omega, w_k, w_amp, w_phase, gusts, outs, luff_tab))
    got = np.zeros(xs.shape[0], dtype=np.int64)
    for r in range(xs.shape[0]):   # runs with time series: few, keep it simple
        got[r] = advance(xs[r], ctls[r], peaks[r], int(k_ends[r]), p, times, disps[r], vels[r], accs[r],
                         w_omega[r], w_k[r], w_amp[r], w_phase[r], gusts[r], outs[r], filled[r], luff_tab)
    return got


def simulate_launch(config: LaunchConfig, sea: SeaState, seed: int, *,
                    base_motion: Optional[RigidMotion] = None, waves: Optional[WaveField] = None,
                    output_rate_hz: Optional[float] = None) -> LaunchResult:
    """One launch from stowed to 5 s after release. ``output_rate_hz`` adds time series."""
    started = time.perf_counter()
    results = simulate_ensemble(config, sea, [seed],
                                base_motions=None if base_motion is None else [base_motion],
                                waves=None if waves is None else [waves],
                                output_rate_hz=output_rate_hz, return_series=True)
    result = results[0]
    if output_rate_hz is None:
        result.series = None
    result.wall_time_s = time.perf_counter() - started
    return cast(LaunchResult, result)


def simulate_recovery(config: LaunchConfig, sea: SeaState, seed: int, *,
                      output_rate_hz: Optional[float] = None) -> LaunchResult:
    """One recovery (MODEL.md §13): alongside, hook-on at ``recovery.hook_on_s``, lift-off,
    hoisting, stowed. ``output_rate_hz`` adds time series. ``result.recovery`` holds its own
    outcome (lift-off time, snap and re-contact counts, the DNV cross-check)."""
    started = time.perf_counter()
    result = cast(LaunchResult, simulate_ensemble(config, sea, [seed], output_rate_hz=output_rate_hz,
                                                  return_series=output_rate_hz is not None,
                                                  operation='recovery')[0])
    result.wall_time_s = time.perf_counter() - started
    return result


@dataclass
class LaunchRecoveryResult:
    """A launch and the recovery of the same craft in the same sea (:func:`simulate_launch_recovery`)."""

    launch: LaunchResult
    recovery: Optional[LaunchResult]   # None: the launch ended otherwise than released
    hook_on_s: float                   # model time: the launch's end, where its state was handed over


def launch_alongside_config(config: LaunchConfig, sea: SeaState) -> LaunchConfig:
    """A launch whose released craft, to be hooked on again, holds station alongside instead of
    motoring clear (:func:`simulate_launch_recovery`): the sail-away thrust is the engine's hold
    against the mean wind (``recovery.engine_hold``), else none."""
    hold_n = -mean_wind_force_n(config, parameter_vector(config, 0.0), sea) if config.recovery.engine_hold else 0.0
    return replace(config, sequence=replace(config.sequence, sail_thrust_n=max(hold_n, 0.0)))


def simulate_launch_recovery(config: LaunchConfig, sea: SeaState, seed: int, *,
                             output_rate_hz: Optional[float] = None,
                             base_motion: Optional[RigidMotion] = None) -> LaunchRecoveryResult:
    """A launch, then the recovery of the same craft in the same sea (MODEL.md §13.4): one wave
    realisation and the seed's FPSO motion and gusts (both functions of absolute model time)
    for both runs. The launch runs to its end (``sequence.run_after_release_s`` after the
    release); there the recovery hooks on (``recovery.hook_on_s`` is that moment, no time
    alongside), starting from the launch's final state as it is, so the craft's position and
    velocity go on without a jump (docs/recovery.md). ``base_motion`` drives the FPSO of both
    runs instead of the RAO response (a live session's test). The released craft, to be hooked on
    again, does not motor clear: it lies alongside as a recovery's does (MODEL.md §13.1 step 1,
    ``recovery.engine_hold``: the launch's sail-away thrust is the thrust that holds station
    against the mean wind, else none). A launch that ends otherwise than released has no
    recovery."""
    started = time.perf_counter()
    field = realise_waves(sea, seed, config.waves)
    launch = simulate_launch(launch_alongside_config(config, sea), sea, seed, waves=field,
                             output_rate_hz=output_rate_hz, base_motion=base_motion)
    hook_on = launch.end_time_s
    if launch.peaks.status != 'released' or launch.final_state is None:
        return LaunchRecoveryResult(launch, None, hook_on)
    handed = replace(config, recovery=replace(config.recovery, hook_on_s=hook_on, alongside_s=0.0))
    recovery = cast(LaunchResult, simulate_ensemble(
        handed, sea, [seed], waves=[field], output_rate_hz=output_rate_hz,
        return_series=output_rate_hz is not None, operation='recovery',
        initial_states=[launch.final_state], base_motions=None if base_motion is None else [base_motion])[0])
    recovery.wall_time_s = time.perf_counter() - started - launch.wall_time_s
    return LaunchRecoveryResult(launch, recovery, hook_on)


def mechanical_energy_j(config: LaunchConfig, p: np.ndarray, x: np.ndarray) -> float:
    """Kinetic + gravitational + elastic energy of a state with the FPSO at rest (for the
    energy-conservation check of MODEL.md §10; written independently of the kernel's
    Jacobians, from positions and velocities only)."""
    g = config.environment.gravity_m_s2
    beta, u, phi, theta = x[L.X_BETA], x[L.X_U], x[L.X_PHI], x[L.X_THETA]
    beta_d, u_d, phi_d, theta_d = x[L.X_BETA_DOT], x[L.X_U_DOT], x[L.X_PHI_DOT], x[L.X_THETA_DOT]
    s, s_d = x[L.X_S], x[L.X_S_DOT]
    fp = config.fpso
    energy = 0.0
    if config.design == 'concept':
        lb = config.concept.boom_length_m
        hinge_y, hinge_z = fp.hinge_body_m[0], fp.hinge_body_m[1] + fp.cog_z_m
        base = np.array([hinge_y + lb * math.sin(beta), hinge_z + lb * math.cos(beta)])
        base_v = lb * beta_d * np.array([math.cos(beta), -math.sin(beta)])
        m_b = config.concept.boom_mass_kg
        energy += 0.5 * m_b * base_v @ base_v + m_b * g * base[1]
        luff_len, _ = luff_geometry(p, beta)
        luff_unstretched = luff_unstretched_static_m(p, p[L.P_BETA0])   # the swing-out not started
        energy += luff_elastic_energy_j(p, luff_len - luff_unstretched, luff_unstretched)
        overlap = max(p[L.P_BOOM_REST_RAD] - beta, 0.0)          # the boom rest's spring
        energy += 0.5 * p[L.P_BOOM_STOP_STIFFNESS] * overlap**2
    else:
        base = np.array([fp.nock_body_m[0], fp.nock_body_m[1] + fp.cog_z_m])
        base_v = np.zeros(2)
    unstretched = config.wire.initial_length_m + s
    length = unstretched + u
    e_phi = np.array([math.sin(phi), -math.cos(phi)])
    n_phi = np.array([math.cos(phi), math.sin(phi)])
    hook = base + length * e_phi
    hook_v = base_v + (s_d + u_d) * e_phi + length * phi_d * n_phi
    l_rc = config.wire.hook_to_cog_m
    craft = hook + l_rc * np.array([math.sin(theta), -math.cos(theta)])
    craft_v = hook_v + l_rc * theta_d * np.array([math.cos(theta), math.sin(theta)])
    m_l, m_c = config.wire.hook_mass_kg, config.craft.mass_kg
    energy += 0.5 * m_l * hook_v @ hook_v + 0.5 * m_c * craft_v @ craft_v \
        + 0.5 * config.craft.roll_inertia_kg_m2 * theta_d**2
    energy += g * (m_l * hook[1] + m_c * craft[1])
    energy += wire_elastic_energy_j(p, u, unstretched)
    return float(energy)


# ---------------------------------------------------------------------------------------
# live stepping (the launch_dynamics node and the replay harness)
# ---------------------------------------------------------------------------------------

class CraftSample(Dict[str, Any]):
    """One output sample: ``time_s``, ``phase`` (a name from PHASES) and every diagnostic of
    :data:`rescue_craft_sim.craft.dynamics.layout.DIAG_NAMES` (SI units, names carry them);
    ``slack`` is True while the wire is slack before release. Keys are also attributes."""

    __getattr__ = dict.__getitem__


EVENT_KINDS = ('winch_start', 'boom_reached', 'craft_winch_start', 'hold', 'resume', 'water_contact',
               'brake', 'release', 'collision', 'slack', 'snap', 'end',
               'hook_on', 'haul_in', 'lift_off', 'hoist', 'stowed', 'recontact')   # the last: a recovery's


class LaunchSession:
    """A launch integrated as FPSO CoG motion samples arrive (stamp order).

    The same kernel, parameters and fixed time grid as :func:`simulate_launch`: fed the same
    samples, in one piece or many, it gives bit-identical results. A live launch starts in
    the running sea (MODEL.md §5, v4: no ramp): the craft hangs free from ``start_time_s``
    and the winch starts ``sequence.hang_s`` later (the concept: its swing-out starts at
    ``start_time_s``). Waves at the craft come from ``sea`` and ``seed`` with their phases
    referred to t = 0 of the clock the samples are stamped with, and so do the wind gusts.

    Inside, time is kept relative to ``start_time_s`` (the kernel's time origin) and the
    integrator counts integer steps, so wall-clock stamps (~1.8e9 s, resolved to ~0.24 µs
    in float64) never lose a step to rounding: every sample is answered by the craft
    sample at its own stamp.

    With ``sequence.timed_entry`` the session holds and resumes as :func:`simulate_ensemble`
    does (:func:`set_hold_controls`): the keel is to reach the water at ``entry_time_s``
    (None: ``sequence.entry_time_s``; ``math.inf``: hold until :meth:`set_entry_time` says
    when). The entry can be changed until the winch pays out again from the hold (a live
    graph takes it from the newest fresh launch window); set before the session's time
    reaches the new resume time, the run is the one set up front, bit for bit.

    ``operation='recovery'`` integrates the recovery of MODEL.md §13 instead, on the same
    stepping: the craft floats alongside from ``start_time_s`` and is hooked on
    ``recovery.alongside_s`` later, as the offline recovery with ``recovery.hook_on_s`` that
    moment (:func:`simulate_ensemble`'s ``operation='recovery'``) does; its events are
    hook-on, haul-in, lift-off, hoisting, stowed, hull contacts, snaps after lift-off and
    re-contacts, and :meth:`recovery_outcome` is the offline ``result.recovery``.
    ``initial_state_x`` (a recovery only): the kernel state it starts from, the craft handed
    over as it is (a released launch's :attr:`state`, as :func:`simulate_launch_recovery`).
    """

    def __init__(self, config: LaunchConfig, sea: SeaState, seed: int, start_time_s: float,
                 waves: Optional[WaveField] = None, entry_time_s: Optional[float] = None,
                 operation: str = 'launch', initial_state_x: Optional[np.ndarray] = None) -> None:
        if operation not in ('launch', 'recovery'):
            raise ValueError(f'operation {operation!r} is not launch or recovery')
        self.operation = operation
        recovery = operation == 'recovery'
        if recovery and (entry_time_s is not None or config.sequence.timed_entry):
            raise ValueError('a recovery takes no timed entry (it hooks on recovery.alongside_s after its start)')
        if initial_state_x is not None and not recovery:
            raise ValueError('initial_state_x: a recovery only (the craft handed over by a launch)')
        if recovery:   # as simulate_ensemble: the recovery's own longest run
            config = replace(config, sequence=replace(config.sequence,
                                                      max_duration_s=config.recovery.max_duration_s))
        self.config = config
        self.sea = sea
        self.seed = int(seed)
        self.start_time_s = float(start_time_s)
        self.waves = waves if waves is not None else realise_waves(sea, seed, config.waves)
        self._craft_wave = craft_waves(config, [self.waves])[0]
        self._p = parameter_vector(config, self._craft_wave.elevation_bound_m)
        self._p[L.P_TIME_ORIGIN] = self.start_time_s
        self._rao: Optional[AnyRao] = None
        if recovery:
            self._rao = launch_rao(config, [self.waves])
            set_recovery_parameters(self._p, config, sea, self._rao)
            # the offline recovery hooked on at start_time_s + alongside_s, in the session's time
            self._x, self._ctl, self._peaks = recovery_initial_state(config, self._p, 0.0, False)
            self._ctl[L.C_WINCH_START] = config.recovery.alongside_s
            if initial_state_x is not None:   # handed over: the kernel must not place it afloat
                self._x = np.array(initial_state_x, dtype=float)
                self._ctl[L.C_EQUILIBRATED] = 1.0
        else:
            hang = 0.0 if config.design == 'concept' else config.sequence.hang_s
            timing = LaunchTiming(run_start_s=0.0, winch_start_s=hang, ramp_on=False)
            self._x, self._ctl, self._peaks = initial_state(config, self._p, timing)
        self.entry_plan: Any = None      # timed_entry.EntryPlan (model time) with sequence.timed_entry
        if entry_time_s is not None and not config.sequence.timed_entry:
            raise ValueError('entry_time_s needs sequence.timed_entry')
        if config.sequence.timed_entry:
            self._hold_height_m = hold_height_m(config, sea)
            self.entry_plan = set_hold_controls(self._ctl, config, sea, self.start_time_s + hang, entry_time_s,
                                                self._hold_height_m, self.start_time_s)
        first, self._gusts = wind_gusts_m_s(sea, seed, config, self.start_time_s)
        self._luff_table = no_luff_table()   # one run: nothing to share
        self._p[L.P_GUST_FIRST_INDEX] = first
        self._times = np.empty(1024)            # relative to start_time_s
        self._motion = np.empty((3, 3, 1024))   # (displacement/velocity/acceleration, dof, sample)
        self._n = 0
        self.events: List[Tuple[float, str, str]] = []   # (time s, kind, detail)
        self.rejected_samples = 0

    # -- input --------------------------------------------------------------------------
    def push_motion(self, t_s: float, displacement: Sequence[float], velocity: Sequence[float],
                    acceleration: Sequence[float]) -> None:
        """Add one FPSO CoG sample: (sway m, heave m, roll rad) and its two derivatives.
        Raises ValueError for a non-finite value or a stamp not after the previous one."""
        values = np.array([displacement, velocity, acceleration], dtype=float).reshape(3, 3)
        if not (math.isfinite(t_s) and np.all(np.isfinite(values))):
            self.rejected_samples += 1
            raise ValueError(f'motion sample at t = {t_s}: not finite')
        relative = float(t_s) - self.start_time_s
        if self._n and relative <= self._times[self._n - 1]:
            self.rejected_samples += 1
            raise ValueError(f'motion sample at t = {t_s} s is not after the previous one '
                             f'({self._times[self._n - 1] + self.start_time_s} s)')
        if self._n == self._times.size:
            self._times = np.concatenate([self._times, np.empty(self._times.size)])
            self._motion = np.concatenate([self._motion, np.empty_like(self._motion)], axis=2)
        self._times[self._n] = relative
        self._motion[:, :, self._n] = values
        self._n += 1

    # -- timed water entry --------------------------------------------------------------
    def set_entry_time(self, entry_time_s: float) -> Any:
        """Change when the keel is to reach the water (model time; ``math.inf``: hold until told
        again); returns the new :class:`~rescue_craft_sim.craft.timed_entry.EntryPlan`. An entry the
        hold no longer allows resumes at the next step. ValueError without a timed entry, once
        the winch has paid out again from the hold (the entry is committed), or for NaN."""
        if self.entry_plan is None:
            raise ValueError('set_entry_time: this launch has no timed entry (sequence.timed_entry is false)')
        if math.isnan(entry_time_s):
            raise ValueError('set_entry_time: the entry time is NaN')
        if self.resumed:
            raise ValueError(f'set_entry_time: too late, the winch paid out again from the hold at '
                             f't = {self._ctl[L.C_T_RESUME] + self.start_time_s:.3f} s')
        hang = 0.0 if self.config.design == 'concept' else self.config.sequence.hang_s
        self.entry_plan = set_hold_controls(self._ctl, self.config, self.sea, self.start_time_s + hang,
                                            float(entry_time_s), self._hold_height_m, self.start_time_s)
        return self.entry_plan

    @property
    def hold_reached_s(self) -> Optional[float]:
        """Model time the winch was braked for the hold (None: not yet, or no timed entry)."""
        t = self._ctl[L.C_T_HOLD]
        return None if math.isnan(t) else float(t) + self.start_time_s

    @property
    def resumed(self) -> bool:
        """True once the winch paid out again from the hold (the timed entry is committed)."""
        return not math.isnan(self._ctl[L.C_T_RESUME])

    @property
    def descent_s(self) -> float:
        """Nominal time from the hold to the keel at the still waterline (0 without a timed entry)."""
        if self.entry_plan is None:
            return 0.0
        return descent_time_s(self.config, self.entry_plan.hold_height_m)

    # -- stepping -----------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return cast(float, self.start_time_s + self._peaks[L.K_STEPS] * self.config.numerics.time_step_s)

    @property
    def phase(self) -> str:
        return L.PHASES[int(self._ctl[L.C_PHASE])]

    @property
    def finished(self) -> bool:
        return int(self._ctl[L.C_STATUS]) != RUNNING

    @property
    def diverged(self) -> bool:
        return int(self._ctl[L.C_STATUS]) == DIVERGED

    def advance(self) -> List[CraftSample]:
        """Integrate up to the newest motion sample; return the output samples produced
        (at numerics.output_rate_hz, ``time_s`` in the samples' clock) and append any new
        events to :attr:`events`."""
        if self._n == 0 or self.finished:
            return []
        k_end = last_step(self._ctl, self._p, self._times[self._n - 1])
        now = self._peaks[L.K_STEPS] * self.config.numerics.time_step_s
        # only the samples around the current time are needed by the interpolation
        first = max(int(np.searchsorted(self._times[:self._n], now, side='right')) - 2, 0)
        times = self._times[first:self._n]
        motion = self._motion[:, :, first:self._n]
        rows = int((k_end - self._peaks[L.K_STEPS] + 1) * self.config.numerics.time_step_s
                   * self.config.numerics.output_rate_hz) + 2
        out = np.zeros((max(rows, 1), 2 + L.N_DIAG))
        before_ctl, before_peaks = self._ctl.copy(), self._peaks.copy()
        filled = advance(self._x, self._ctl, self._peaks, k_end, self._p, times,
                         np.ascontiguousarray(motion[0]), np.ascontiguousarray(motion[1]),
                         np.ascontiguousarray(motion[2]), self._craft_wave.omega_rad_s,
                         self._craft_wave.k_table, self._craft_wave.amplitude_m, self._craft_wave.phase_rad,
                         self._gusts, out, 0, self._luff_table)
        self._record_events(before_ctl, before_peaks)
        samples = []
        for row in out[:filled]:
            sample = CraftSample(zip(SERIES_COLUMNS, row.tolist()))
            sample['phase'] = L.PHASES[int(row[1])]
            sample['slack'] = bool(sample['wire_tension_n'] <= 0.0 and sample['phase'] != 'released')
            samples.append(sample)
        return samples

    def _record_events(self, before_ctl: np.ndarray, before_peaks: np.ndarray) -> None:
        now = self.time_s
        moments, counts = _RECOVERY_EVENTS if self.operation == 'recovery' else _LAUNCH_EVENTS
        for kind, index in moments:
            if math.isnan(before_ctl[index]) and not math.isnan(self._ctl[index]):
                self.events.append((float(self._ctl[index]) + self.start_time_s, kind, ''))
        for kind, index in counts:
            new = int(self._peaks[index] - before_peaks[index])
            if new > 0:
                self.events.append((now, kind, f'{new} new, {int(self._peaks[index])} in all'))
        if before_ctl[L.C_STATUS] == RUNNING and self.finished:
            peaks = self.peaks()
            self.events.append((now, 'end', f'{peaks.status} {peaks.failure_reason}'.strip()))

    def peaks(self) -> LaunchPeaks:
        ctl = self._ctl
        if self.operation == 'recovery':   # as simulate_ensemble: its 'release' slot only switched the engine on
            ctl = ctl.copy()
            ctl[L.C_T_RELEASE] = math.nan
        return _peaks_from(self.config, self.seed, self._peaks, ctl, self.start_time_s)

    def recovery_outcome(self) -> Optional[RecoveryOutcome]:
        """A recovery's own outcome (MODEL.md §13.2; times from hook-on), as the offline run's
        ``result.recovery``; None for a launch."""
        if self.operation != 'recovery':
            return None
        return recovery_outcome(self.config, self.sea, self._p, self._ctl, self._peaks, self._rao)

    @property
    def state(self) -> np.ndarray:
        """A copy of the kernel's state now (a released launch hands it to its recovery)."""
        return self._x.copy()

    def hand_over(self, config: LaunchConfig) -> 'LaunchSession':
        """The recovery of this released craft where it lies (MODEL.md §13.4, as
        :func:`simulate_launch_recovery`): hooked on at once at this session's end, from its
        state as it is, in the same sea and seed; it holds the motion samples this one has
        around its end, so it goes on with the next sample. ValueError unless released."""
        if self.operation != 'launch' or self.peaks().status != 'released':
            raise ValueError(f'hand_over: only a released launch is recovered (this one: {self.peaks().status})')
        handed = replace(config, recovery=replace(config.recovery, alongside_s=0.0))
        recovery = LaunchSession(handed, self.sea, self.seed, self.time_s, waves=self.waves, operation='recovery',
                                 initial_state_x=self._x)
        end = self.time_s - self.start_time_s
        first = max(int(np.searchsorted(self._times[:self._n], end, side='right')) - 2, 0)
        for i in range(first, self._n):
            recovery.push_motion(self._times[i] + self.start_time_s, *self._motion[:, :, i])
        return recovery

    def summary(self) -> Dict[str, Any]:
        """The run's peaks as a mapping (``launch/events``' 'finished'), and a recovery's own
        outcome under ``recovery``."""
        values = self.peaks().to_dict()
        outcome = self.recovery_outcome()
        if outcome is not None:
            values['operation'] = 'recovery'
            values['recovery'] = outcome.to_dict()
        return values


_LAUNCH_EVENTS = ((('winch_start', L.C_T_CRAFT_WINCH), ('boom_reached', L.C_T_BOOM_REACHED),
                   ('hold', L.C_T_HOLD), ('resume', L.C_T_RESUME),   # NaN unless timed entry
                   ('water_contact', L.C_T_CONTACT), ('brake', L.C_T_BRAKE), ('release', L.C_T_RELEASE)),
                  (('collision', L.K_COLLISION_COUNT), ('slack', L.K_SLACK_EVENTS), ('snap', L.K_SNAP_EVENTS)))
"""(moments, counters) a launch session reports as events."""
_RECOVERY_EVENTS = ((('hook_on', L.C_T_HOOK_ON), ('haul_in', L.C_T_LIFT), ('lift_off', L.C_T_FIRST_LIFTOFF),
                     ('hoist', L.C_T_HOIST), ('luff_in', L.C_T_LUFF_IN), ('stowed', L.C_T_STOWED)),
                    (('collision', L.K_COLLISION_COUNT), ('snap', L.K_LIFTOFF_SNAP_COUNT),
                     ('recontact', L.K_RECONTACT_COUNT)))
"""A recovery's (MODEL.md §13.2): hull contacts from hook-on (the kernel counts nothing alongside),
snaps after lift-off (slack to taut), re-contacts (the keel wet again after the first lift-off)."""
