"""The kernel driven directly with the FPSO at rest and no waves or wind (MODEL.md §10, §13.4):
a launch's or a recovery's parameters and sequence, the state a test sets up, and the
textbook answers those set-ups are checked against (test_dynamics.py, test_recovery.py)."""
from __future__ import annotations

import math

import numpy as np

from rescue_craft_sim.craft.dynamics import layout as L
from rescue_craft_sim.craft.dynamics.equations import no_luff_table
from rescue_craft_sim.craft.dynamics.integrator import advance, evaluate
from rescue_craft_sim.craft.dynamics.statics import parameter_vector
from rescue_craft_sim.craft.recovery import recovery_initial_state, set_recovery_parameters
from rescue_craft_sim.craft.simulation import LaunchTiming, initial_state, last_step, load_launch_config
from rescue_craft_sim.sea.sea_states import SeaState

CALM = SeaState(hs_m=0.0, tp_s=8.0)
NO_DISSIPATION = {'wire': {'wire_damping_ratio': 0.0, 'arm_damping_ratio': 0.0,
                           'swing_damping_ratio': 0.0, 'hook_joint_damping_ratio': 0.0},
                  'concept': {'luff_damping_ratio': 0.0, 'boom_rest_damping_ratio': 0.0}}
HOLD = {'sequence': {'max_duration_s': 2.0e4, 'ramp_s': 0.0}}
NEVER = LaunchTiming(run_start_s=0.0, winch_start_s=1.0e9, ramp_on=False)   # the winch never starts


def merge(*overrides: dict) -> dict:
    out: dict = {}
    for override in overrides:
        for section, values in override.items():
            out.setdefault(section, {}).update(values)
    return out


class StillRun:
    """Drive the kernel directly with the FPSO at rest and no waves or wind. ``operation``
    'recovery': the recovery's parameter vector and start state (craft/recovery.py), whose
    phase and controls the test then sets."""

    def __init__(self, design: str, overrides: dict, operation: str = 'launch') -> None:
        self.config = load_launch_config(design, overrides=overrides)
        self.p = parameter_vector(self.config, 0.0)
        if operation == 'recovery':
            set_recovery_parameters(self.p, self.config, CALM)
            self.x, self.ctl, self.peaks = recovery_initial_state(self.config, self.p, 0.0, False)
        else:
            self.x, self.ctl, self.peaks = initial_state(self.config, self.p, NEVER)
        self.ctl[L.C_EQUILIBRATED] = 1.0     # keep the state a test sets up
        self.times = np.array([0.0, 1.0e5])
        self.still = np.zeros((3, 2))
        self.none = np.zeros(1)
        self.gusts = np.zeros(4)

    def run(self, t_end_s: float, rate_hz: float = 0.0) -> np.ndarray:
        rows = int(t_end_s * rate_hz) + 2 if rate_hz else 0
        if rate_hz:
            self.p[L.P_OUTPUT_INTERVAL] = 1.0 / rate_hz
        out = np.zeros((rows, 2 + L.N_DIAG))
        filled = advance(self.x, self.ctl, self.peaks, last_step(self.ctl, self.p, t_end_s), self.p, self.times,
                         self.still, self.still, self.still, self.none, self.none, self.none, self.none,
                         self.gusts, out, 0, no_luff_table())
        return out[:filled]

    def diag(self) -> np.ndarray:
        _, diag = evaluate(0.0, self.x, self.ctl, self.p, self.times, self.still, self.still,
                           self.still, self.none, self.none, self.none, self.none, self.gusts)
        return diag

    def column(self, out: np.ndarray, name: str) -> np.ndarray:
        return out[:, 2 + L.DIAG_NAMES.index(name)]


def drop_on_slack_wire(run: StillRun, drop_m: float, t_end_s: float = 1.5) -> np.ndarray:
    """Hold the craft ``drop_m`` above the point where its wire goes taut (u = −Δ), at rest,
    and let it fall onto the wire: the output at 2 kHz (every step)."""
    run.x[L.X_U] = -drop_m
    return run.run(t_end_s, rate_hz=2000.0)


def linear_spring_snap(run: StillRun, drop_m: float) -> tuple:
    """(peak tension N, stiffness N/m, mass kg) of the craft and hook, mass M, falling ``Δ``
    onto a linear spring K, the wire EA/L in series with the davit arm (absorber off), from
    energy: K x²/2 = M g (Δ + x), so T_max = K x = M g (1 + √(1 + 2 K Δ / (M g)))
    (= W + √(W² + K M v²) with v² = 2 g Δ)."""
    config = run.config
    unstretched_m = config.wire.initial_length_m + float(run.x[L.X_S])
    stiffness = 1.0 / (unstretched_m / config.wire.axial_stiffness_n + 1.0 / config.wire.arm_stiffness_n_m)
    mass = config.craft.mass_kg + config.wire.hook_mass_kg
    weight = mass * config.environment.gravity_m_s2
    return weight * (1.0 + math.sqrt(1.0 + 2.0 * stiffness * drop_m / weight)), stiffness, mass
