"""What the nodes and the offline replay harness share, beyond the models (pure core).

Each class holds the logic a node runs *around* its core model, with time injected, so
the live node and :mod:`rescue_craft_sim.bags.replay_harness` run the very same code:

- :class:`MotionPairer`: ``fpso/odom`` + ``fpso/accel`` paired by exact stamp
  (``ros/motion_input.py``);
- :class:`DynamicsStage`: a :class:`~rescue_craft_sim.craft.simulation.LaunchSession` started,
  fed and read out (``ros/nodes/launch_dynamics.py``);
- :class:`LimitReport`: a :class:`~rescue_craft_sim.decision.limits.LimitMonitor`'s phase handling
  and its summary (``ros/nodes/limit_monitor.py``);
- :class:`AdvisoryPublication`: *when* an advisory is published, the placeholder when data
  turn fresh (and the running prediction's progress in it), STALE (on stale data, an outage,
  a shutdown), the 1 Hz heartbeat, and which finished prediction may be published
  (``ros/nodes/launch_advisor.py``);
- :class:`WindowPublication`: when a launch-window search starts, which finished search
  counts, and what ``launch_window`` publishes (:class:`WindowOutput`: the window, or STALE
  with its reason; STALE on an outage and on shutdown, the 1 Hz heartbeat).

Outputs are core objects (:class:`CraftOutput`, :class:`EventOutput`, :class:`PhaseOutput`,
:class:`LimitSummary`, :class:`~rescue_craft_sim.decision.advisory.Advisory`); ``nodes/`` turns
them into messages.
"""
from __future__ import annotations

import json
import math
from collections import OrderedDict
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from rescue_craft_sim.decision.advisory import Advisory, stamp_text
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.live.message_fields import ACCEL, ODOM
from rescue_craft_sim.live.message_fields import entry_window as read_entry_window

if TYPE_CHECKING:   # annotations only: no import at run time
    from rescue_craft_sim.craft.parameters import LaunchConfig

Clock = Callable[[], float]   # seconds; the node's steady clock, or the harness's simulated time

HEARTBEAT_PERIOD_S = 1.0      # the advisory is re-published at least this often, with its age
REPUBLISH_PERIOD_S = 1.0      # a changed reason of the same level, at most this often
FRESH_REASON = 'STALE: FPSO motion is fresh; prediction running'
SHUTDOWN_REASON = 'STALE: launch_advisor is shutting down; no advisory until it restarts'
PROGRESS_KEYS = ('prediction_runs_done', 'prediction_runs')
"""The placeholder's values that say how far the running prediction has got."""


PROGRESS_STEPS = 10
"""The placeholder shows the runs done in whole tenths of the ensemble (:func:`progress_shown`)."""


def progress_shown(runs_done: int, runs: int) -> int:
    """The runs done as the placeholder shows them: rounded down to a tenth of the ensemble
    (all of them once all are done), so that a long prediction changes the reason about ten
    times, not once a second."""
    step = max(1, -(-int(runs) // PROGRESS_STEPS))
    return int(runs) if runs_done >= runs else int(runs_done) // step * step


def progress_reason(runs_done: int, runs: int) -> str:
    """The placeholder's reason with the running prediction's progress ('...: 120/200 launches')."""
    return f'{FRESH_REASON}: {int(runs_done)}/{int(runs)} launches'


def is_fresh_reason(reason: str) -> bool:
    """Whether ``reason`` is the fresh-data placeholder's, with or without its progress."""
    return reason == FRESH_REASON or reason.startswith(FRESH_REASON + ': ')


def progress_placeholder(values: Mapping[str, str], now_s: float, runs_done: int, runs: int) -> Advisory:
    """The STALE placeholder at ``now_s`` saying how far the running prediction has got:
    ``values`` (the advisor's placeholder values) plus :data:`PROGRESS_KEYS`. The progress is
    the worker's wall-clock pace, not a result: a replay copies it from the recording."""
    extra = dict(zip(PROGRESS_KEYS, (str(int(runs_done)), str(int(runs)))))
    return Advisory(Level.STALE, progress_reason(runs_done, runs), {**values, **extra}, now_s)


# ----------------------------------------------------------------------------- motion pairing

class MotionPairer:
    """Pairs the two halves (Odometry, AccelStamped) of each FPSO motion sample by exact
    stamp. A half that never finds its partner is dropped after ``max_pending`` newer
    halves of its kind and counted in ``unpaired``."""

    def __init__(self, max_pending: int = 100) -> None:
        self.max_pending = max_pending
        self._pending: Dict[str, 'OrderedDict[int, Any]'] = {ODOM: OrderedDict(), ACCEL: OrderedDict()}
        self.paired = 0
        self.unpaired = 0

    def add(self, kind: str, stamp_ns: int, half: Any) -> Optional[Tuple[Any, Any]]:
        """One half; (odom, accel) when it completes a sample, else None."""
        other = ACCEL if kind == ODOM else ODOM
        partner = self._pending[other].pop(stamp_ns, None)
        if partner is None:
            mine = self._pending[kind]
            mine[stamp_ns] = half
            while len(mine) > self.max_pending:
                mine.popitem(last=False)
                self.unpaired += 1
            return None
        self.paired += 1
        return (half, partner) if kind == ODOM else (partner, half)


# ----------------------------------------------------------------------------- dynamics

@dataclass(frozen=True)
class CraftOutput:
    """One craft sample as the node publishes it (craft/odom, craft/accel, craft/imu,
    wire/tension), every derived number worked out here, in the core:

    - the angle rate: the sample's ``theta_dot_rad_s`` if the model gives it, else the
      backward difference to the previous sample of the launch (0 for the first);
    - the wire angle φ from the vertical: the sample's ``wire_angle_rad``, else from the
      geometry (the hook sits ``hook_to_cog_m`` from the CoG along the craft's axis);
    - the wire force on the hook in ``world``, (0, -T sin φ, T cos φ), and its magnitude
      (what a load cell, and limit_monitor, reads);
    - the IMU's specific force ``a - g`` in the craft frame (``gravity_m_s2`` of the config).
    """
    t_s: float
    position_yz: Tuple[float, float]
    velocity_yz: Tuple[float, float]
    acceleration_yz: Tuple[float, float]
    angle_rad: float
    rate_rad_s: float
    force_yz: Tuple[float, float]
    specific_force_body: Tuple[float, float, float]

    @property
    def tension_n(self) -> float:
        return float(np.linalg.norm(np.array([0.0, self.force_yz[0], self.force_yz[1]], dtype=float)))


def craft_output(sample: Mapping[str, Any], previous: Optional[Mapping[str, Any]], hook_to_cog_m: float,
                 gravity_m_s2: float) -> CraftOutput:
    """The :class:`CraftOutput` of a ``rescue_craft_sim.craft.simulation.CraftSample``."""
    t_s = float(sample['time_s'])
    theta = float(sample['theta_rad'])
    if 'theta_dot_rad_s' in sample:
        rate = float(sample['theta_dot_rad_s'])
    elif previous is not None and t_s > float(previous['time_s']):
        rate = (theta - float(previous['theta_rad'])) / (t_s - float(previous['time_s']))
    else:
        rate = 0.0
    position = (float(sample['craft_y_m']), float(sample['craft_z_m']))
    acceleration = (float(sample['craft_ay_m_s2']), float(sample['craft_az_m_s2']))
    if 'wire_angle_rad' in sample:
        wire_angle = float(sample['wire_angle_rad'])
    else:
        hook = (position[0] - hook_to_cog_m * math.sin(theta), position[1] + hook_to_cog_m * math.cos(theta))
        wire = (float(sample['nock_y_m']) - hook[0], float(sample['nock_z_m']) - hook[1])
        wire_angle = math.atan2(-wire[0], wire[1]) if (wire[0] or wire[1]) else 0.0
    tension = float(sample['wire_tension_n'])
    force = (-tension * math.sin(wire_angle), tension * math.cos(wire_angle))
    return CraftOutput(t_s, position, (float(sample['craft_vy_m_s']), float(sample['craft_vz_m_s'])),
                       acceleration, theta, rate, force, specific_force_body(theta, acceleration, gravity_m_s2))


def specific_force_body(angle_rad: float, acceleration_yz: Tuple[float, float],
                        gravity_m_s2: float) -> Tuple[float, float, float]:
    """What an IMU on the craft reads: specific force ``f = a - g`` (``g`` = (0, 0, -g) in
    ``world``) in the craft frame, rotated by ``angle_rad`` about +x: a craft hanging still
    reads +g along its z axis, a free fall reads 0."""
    f_world = np.array([0.0, acceleration_yz[0], acceleration_yz[1] + gravity_m_s2])
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return (float(f_world[0]), float(c * f_world[1] + s * f_world[2]), float(-s * f_world[1] + c * f_world[2]))


@dataclass(frozen=True)
class EventOutput:
    t_s: float
    kind: str
    detail: Any


@dataclass(frozen=True)
class PhaseOutput:
    t_s: float
    phase: str


DynamicsOutput = Union[CraftOutput, EventOutput, PhaseOutput]


ENTERED_WITHOUT_WINDOW = 'entered without a fresh launch window'
ENTRY_REACH_SLACK_S = 0.05
"""How far (s) a window's best entry may lie before the earliest entry the craft can still make
and be taken: one motion sample at 20 Hz, the rule's own time step (it runs on the stamps)."""


DYNAMICS_LAUNCH_KEYS = frozenset({'design', 'output_rate_hz', 'timed_entry', 'max_hold_s'})
"""launch_dynamics parameters (with the sea's directions) that make the next launch's config."""


def dynamics_launch_config(parameters: Mapping[str, Any]) -> 'LaunchConfig':
    """The launch config launch_dynamics' parameters make (design, the sea's directions, the
    craft sample rate, the timed entry); the node and the trace tests build it here."""
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.live.sea_input import direction_overrides
    return load_launch_config(parameters['design'], overrides={
        **direction_overrides(parameters),
        'numerics': {'output_rate_hz': parameters['output_rate_hz']},
        'sequence': {'timed_entry': bool(parameters['timed_entry']), 'max_hold_s': parameters['max_hold_s']}})


class DynamicsStage:
    """A launch integrated on incoming FPSO motion: ``start`` at the newest motion stamp,
    ``motion`` per sample (returns what to publish, in order), the phase and events once.

    Timed water entry (``sequence.timed_entry`` of the config; docs/launch_windows.md §6):
    :meth:`window` hands in each ``launch_window`` message
    (:class:`~rescue_craft_sim.craft.timed_entry.EntryWindow`). Before every sample is integrated,
    until the winch pays out again from the hold, the entry is the newest window's best
    entry while that window is usable (not STALE, within its ``valid_until_s``); otherwise
    the craft holds (entry ∞): a STALE or absent window never lowers the craft into the
    water. One exception keeps the entry from running away: a timed-entry search starts its
    candidates a whole lowering after its own stamp (the winch starting then), so a newer
    window whose earliest candidate (``first_entry_s``) is later than the entry in force
    could not judge it; that entry stays while the window that set it is still usable.
    A window whose best entry the craft can no longer make (the winch would have had to pay
    out again before now, or before the hold is reached: a search that finished late) is not
    taken: the craft would reach the water after the entry the window judged, at a moment
    nobody judged; the entry in force stays, or the craft holds for the next window.
    A hold of ``sequence.max_hold_s`` ends it all the same: the craft enters at once, and
    without a usable window the event and the diagnostics say :data:`ENTERED_WITHOUT_WINDOW`.
    The rule runs on the motion stamps, so it is one sample (20-50 Hz) from the kernel's
    own step.
    """

    def __init__(self, config: LaunchConfig) -> None:
        self.config = config            # for the next launch
        self._session_config = config
        self.session: Any = None
        self.last_motion_s: Optional[float] = None
        self.phase: Optional[str] = None
        self.events_sent = 0
        self.launches = 0
        self.rejected_samples = 0
        self.last_rejection: Optional[str] = None
        self._previous: Optional[Mapping[str, Any]] = None
        self.entry_window: Any = None       # timed_entry.EntryWindow: the newest launch_window message
        self.entry_source = ''              # timed entry: 'window' | 'max_hold' | '' (holding)
        self.entered_without_window = False
        self._requested_entry_s = math.inf
        self._entry_from: Any = None        # the EntryWindow whose entry is in force
        self._unreachable_from: Any = None  # the newest EntryWindow refused as too late (said once)
        self._recover_after = False         # launch/start_launch_recovery: recover the released craft
        self.topic_sea: Optional[Tuple[Any, int]] = None   # the sea_state topic's (SeaState, seed)
        # wave_direction_input: topic: the heading and true directions heard (follow_directions)
        self.directions: Any = None   # live.direction_input.DirectionInput, None: the parameters' directions
        self.launch_side = 'port'

    @property
    def running(self) -> bool:
        return self.session is not None and not self.session.finished

    def follow_directions(self, directions: Any, launch_side: str) -> None:
        """Take the sea's directions from ``fpso/heading`` and ``wave_direction`` (a
        :class:`~rescue_craft_sim.live.direction_input.DirectionInput` the node feeds), made
        relative to the bow at each start, as the advisor does: after a turn in a fixed sea the
        wave and wind at the craft are those the hull sees. None: the parameters' directions."""
        self.directions, self.launch_side = directions, launch_side

    def directed_config(self, now_s: float, steady_s: float) -> Tuple[Optional[LaunchConfig], str]:
        """(the next launch's config, '') on the directions in force; (None, why) when they
        come from the topics and one is missing or old (a launch is never run on a guess)."""
        if self.directions is None:
            return self.config, ''
        from rescue_craft_sim.live.direction_input import relative_waves
        from rescue_craft_sim.live.sea_input import DIRECTION_PARAMETER_NAMES
        observed = self.directions.observed(now_s, steady_s)
        if observed is None:
            why = self.directions.missing(now_s, steady_s)
            return None, str(why).removeprefix('STALE: ')
        parameters = {name: getattr(self.config.waves, name) for name in DIRECTION_PARAMETER_NAMES}
        waves = relative_waves(observed, self.launch_side, parameters)
        return replace(self.config, waves=replace(self.config.waves, **waves)), ''

    def start(self, sea: Any, seed: int, operation: str = 'launch',
              steady_s: Optional[float] = None) -> Tuple[bool, str]:
        """``launch/start`` (``launch/start_recovery``: ``operation='recovery'``, MODEL.md §13):
        (started, why not / what started). ``steady_s``: the steady clock, which ages the
        heading when the directions come from the topics (:meth:`follow_directions`)."""
        from rescue_craft_sim.craft.simulation import LaunchSession
        if self.running:
            return False, f'a {self.session.operation} is running (phase {self.session.phase})'
        if self.last_motion_s is None:
            return False, f'no FPSO motion received yet: cannot start a {operation}'
        base, why = self.directed_config(self.last_motion_s, self.last_motion_s if steady_s is None else steady_s)
        if base is None:
            return False, f'{why}: cannot start a {operation}'
        if operation == 'recovery':
            return self._start_recovery(base, sea, seed)
        from rescue_craft_sim.craft.simulation import launch_alongside_config
        self._recover_after = operation == 'launch_recovery'
        config = launch_alongside_config(base, sea) if self._recover_after else base
        timed = bool(base.sequence.timed_entry)
        self.entry_source, self.entered_without_window = '', False
        self._requested_entry_s = math.inf
        self._entry_from = None
        if timed and self.entry_window is not None and self.entry_window.usable_at(self.last_motion_s):
            self._requested_entry_s, self.entry_source = float(self.entry_window.best_entry_s), 'window'
            self._entry_from = self.entry_window
        after_recovery = self.session is not None and self.session.operation == 'recovery'
        try:
            self.session = LaunchSession(config, sea, seed, self.last_motion_s,
                                         entry_time_s=self._requested_entry_s if timed else None)
        except ValueError as error:   # e.g. a hold height above the keel at the start of the lowering
            return False, f'cannot start the launch: {error}'
        self._begin(after_recovery)
        self._unreachable_from = None
        entry = ''
        if timed and self.entry_source == 'window' and not self._reachable(self._requested_entry_s, self.last_motion_s):
            entry = f'; timed entry: {self._too_late(self._entry_from)}'
            self.session.set_entry_time(math.inf)
            self._requested_entry_s, self.entry_source, self._entry_from = math.inf, '', None
        elif timed:
            entry = (f'; timed entry at t = {self._requested_entry_s:.3f} s (launch window)'
                     if self.entry_source == 'window' else '; timed entry: holding until a fresh launch window')
        then = ', then its recovery, hooked on where it ends' if self._recover_after else ''
        started = f'launch {self.launches} started at t = {self.last_motion_s:.3f} s'
        return True, f'{started}{entry}{then}{self._sea_from(base)}'

    def _sea_from(self, config: LaunchConfig) -> str:
        """Where the sea comes from, said when the topics gave it (else the parameters' direction)."""
        if self.directions is None:
            return ''
        return f'; the sea from {config.waves.direction_deg:.0f} deg off the bow (wave_direction, fpso/heading)'

    def _begin(self, after_recovery: bool) -> None:
        """A new session. After a recovery (it ends 'stowed') the next one's first phase is
        published even if it is 'stowed' too: limit_monitor sees a new operation begin."""
        self._session_config = self.session.config
        self.events_sent = 0
        self._previous = None
        if after_recovery:
            self.phase = None
        self.launches += 1

    def _start_recovery(self, base: LaunchConfig, sea: Any, seed: int) -> Tuple[bool, str]:
        """A recovery at the newest motion stamp: alongside from now, hooked on
        ``recovery.alongside_s`` later (the timed entry is a launch's: not used)."""
        from rescue_craft_sim.craft.simulation import LaunchSession
        config = replace(base, sequence=replace(base.sequence, timed_entry=False))
        assert self.last_motion_s is not None
        after_recovery = self.session is not None and self.session.operation == 'recovery'
        try:
            self.session = LaunchSession(config, sea, seed, self.last_motion_s, operation='recovery')
        except ValueError as error:
            return False, f'cannot start the recovery: {error}'
        self._begin(after_recovery)
        self._recover_after = False
        self.entry_source, self.entered_without_window = '', False
        return True, (f'recovery {self.launches} started at t = {self.last_motion_s:.3f} s: hook-on at '
                      f't = {self.last_motion_s + config.recovery.alongside_s:.3f} s{self._sea_from(config)}')

    def sea_state(self, sea: Any, seed: int) -> None:
        """The ``sea_state`` topic's sea state and seed (fpso_motion's running sea)."""
        self.topic_sea = (sea, int(seed))

    def launch_sea(self, parameters: Mapping[str, Any]) -> Tuple[Any, int]:
        """The sea state and seed the next launch runs on: the ``sea_state`` topic's once it
        spoke, with ``sea_state_input: topic``; else (and until then) the parameters'."""
        from rescue_craft_sim.live.sea_input import sea_from_parameters
        if parameters['sea_state_input'] == 'topic' and self.topic_sea is not None:
            return self.topic_sea
        return sea_from_parameters(parameters), int(parameters['seed'])

    def window(self, entry_window: Any) -> None:
        """The newest ``launch_window`` message (:class:`~rescue_craft_sim.craft.timed_entry.EntryWindow`)."""
        self.entry_window = entry_window

    def window_status(self, status: Any) -> Optional[str]:
        """A ``launch_window`` DiagnosticStatus as received: its window; a malformed one is no
        window (the craft holds, never enters on it). Returns why it was ignored, else None."""
        try:
            self.window(read_entry_window(status))
        except ValueError as error:
            self.window(None)
            return str(error)
        return None

    def _reachable(self, entry_s: float, t_s: float) -> bool:
        """Whether the keel can still reach the water at ``entry_s`` (model time, s) at ``t_s``:
        the winch pays out again one nominal descent before it, and that cannot be before now
        nor before the hold is reached (nominal, or as it was)."""
        session = self.session
        held = session.hold_reached_s
        hold_s = held if held is not None else session.entry_plan.hold_reached_s
        return bool(entry_s - session.descent_s >= max(t_s, hold_s) - ENTRY_REACH_SLACK_S)

    def _too_late(self, window: Any) -> str:
        return (f'the launch window of t = {window.stamp_s:.3f} s came too late: its best entry '
                f'(t = {float(window.best_entry_s):.3f} s) is less than the descent from the hold '
                f'({self.session.descent_s:.1f} s) away; holding until the next launch window')

    def _time_entry(self, t_s: float) -> List['DynamicsOutput']:
        """The timed entry's rule at ``t_s`` (class doc), before the session integrates to it."""
        session = self.session
        if session.entry_plan is None or session.resumed or self.entry_source == 'max_hold':
            return []   # untimed, committed, or already entering after the longest hold
        max_hold = float(self._session_config.sequence.max_hold_s)
        window = self.entry_window
        usable = window is not None and window.usable_at(t_s)
        held = session.hold_reached_s
        if held is not None and t_s - held >= max_hold - 1e-9:
            entry, source = t_s + session.descent_s, 'max_hold'   # resume now
            self.entered_without_window = not usable
            detail = (f'held {t_s - held:.1f} s (sequence.max_hold_s {max_hold:g} s): entering now'
                      + ('' if usable else f', {ENTERED_WITHOUT_WINDOW}'))
        elif usable:
            kept = self._entry_from
            if kept is not None and kept is not window and kept.usable_at(t_s) \
                    and window.first_entry_s is not None and window.first_entry_s > self._requested_entry_s:
                return []   # the newest window starts after the entry in force: it cannot judge it
            if not self._reachable(float(window.best_entry_s), t_s):
                if window == self._unreachable_from or (kept is not None and kept.usable_at(t_s)
                                                         and self._reachable(self._requested_entry_s, t_s)):
                    return []   # said once (a heartbeat repeats the window); or the entry in force stands
                self._unreachable_from = window
                if math.isfinite(self._requested_entry_s):
                    session.set_entry_time(math.inf)
                    self._requested_entry_s, self.entry_source, self._entry_from = math.inf, '', None
                return [EventOutput(t_s, 'entry_time', self._too_late(window))]
            entry, source = float(window.best_entry_s), 'window'
            self._entry_from = window
            detail = f'entry at t = {entry:.3f} s (launch window of t = {window.stamp_s:.3f} s)'
        else:
            entry, source = math.inf, ''
            self._entry_from = None
            detail = 'holding: no fresh launch window (STALE or none); not lowering into the water on stale data'
        if entry == self._requested_entry_s:
            return []
        session.set_entry_time(entry)
        self._requested_entry_s, self.entry_source = entry, source
        return [EventOutput(t_s, 'entry_time', detail)]

    def set_phase(self, phase: str, t_s: float) -> List[DynamicsOutput]:
        if phase == self.phase:
            return []
        self.phase = phase
        return [PhaseOutput(t_s, phase)]

    def motion(self, t_s: float, displacement: Any, velocity: Any, acceleration: Any) -> List[DynamicsOutput]:
        """One FPSO CoG sample; what it makes the node publish (in publication order)."""
        session = self.session
        if session is None or session.finished:
            self.last_motion_s = max(t_s, self.last_motion_s if self.last_motion_s is not None else t_s)
            return []
        try:
            session.push_motion(t_s, displacement, velocity, acceleration)
        except ValueError as error:   # NaN or out of order: the core refuses it, we count it
            self.rejected_samples += 1
            self.last_rejection = str(error)
            return []
        self.last_motion_s = t_s
        return self._time_entry(t_s) + self._advance(t_s)

    def _advance(self, t_s: float) -> List[DynamicsOutput]:
        """The session integrated to its newest sample: what that makes the node publish."""
        session = self.session
        outputs: List[DynamicsOutput] = []
        config = self._session_config
        for sample in session.advance():
            outputs.append(craft_output(sample, self._previous, config.wire.hook_to_cog_m,
                                        config.environment.gravity_m_s2))
            self._previous = sample
        for event_t, kind, detail in session.events[self.events_sent:]:
            outputs.append(EventOutput(event_t, kind, detail))
        self.events_sent = len(session.events)
        outputs += self.set_phase(session.phase, t_s)
        if session.finished:
            outputs.append(EventOutput(t_s, 'finished', session.summary()))
            if self._recover_after:
                outputs += self._hand_over(t_s)
        return outputs

    def _hand_over(self, t_s: float) -> List[DynamicsOutput]:
        """A launch then recovery: the released craft hooked on where the launch ended
        (LaunchSession.hand_over, as simulate_launch_recovery); it starts 'alongside'."""
        self._recover_after = False
        launch = self.session
        status = launch.peaks().status
        if status != 'released':
            return [EventOutput(t_s, 'hand_over', f'no recovery: the launch ended {status}')]
        # the launch's sea directions (from the topics, at its start), the next launch's config otherwise
        self.session = launch.hand_over(replace(self.config, waves=self._session_config.waves))
        self._begin(False)
        detail = f'recovery {self.launches}: hooked on at t = {self.session.start_time_s:.3f} s, where launch ' \
                 f'{self.launches - 1} ended'
        return [EventOutput(t_s, 'hand_over', detail), *self.set_phase('alongside', t_s), *self._advance(t_s)]

    def status(self) -> Tuple[str, str, Dict[str, Any]]:
        """(level, message, values) of the node's /diagnostics."""
        values: Dict[str, Any] = {'launches': self.launches, 'phase': self.phase,
                                  'rejected_samples': self.rejected_samples,
                                  'last_motion_s': 'none' if self.last_motion_s is None
                                  else f'{self.last_motion_s:.3f}'}
        session = self.session
        level, message = 'OK', 'idle' if session is None else f'{session.operation} {self.launches}: {self.phase}'
        if session is not None and session.entry_plan is not None:
            held = session.hold_reached_s
            values.update({'timed_entry': True, 'entry_source': self.entry_source or 'holding',
                           'entry_time_s': stamp_text(self._requested_entry_s),
                           'hold_height_m': f'{session.entry_plan.hold_height_m:.3f}',
                           'hold_reached_s': 'none' if held is None else f'{held:.3f}'})
            if self.entered_without_window:
                level, message = 'WARN', f'{message}: {ENTERED_WITHOUT_WINDOW} (held the longest hold, ' \
                                         f'{self._session_config.sequence.max_hold_s:g} s)'
        if session is not None and session.finished:
            status = session.peaks().status
            values['status'] = status
            if status == 'diverged':
                level, message = 'ERROR', f'{session.operation} {self.launches} diverged: its results must not be used'
        return level, message, values


# ----------------------------------------------------------------------------- limit report

@dataclass(frozen=True)
class LimitSummary:
    """What limit_monitor publishes once: a summary (level, message, counters) and the criteria."""
    t_s: float
    level: str
    message: str
    counters: Dict[str, Any]
    criteria: List[Any]          # rescue_craft_sim.decision.limits.CriterionStatus


class LimitReport:
    """A LimitMonitor's phase handling (a new launch clears the last one's peaks) and summary."""

    def __init__(self, monitor: Any, design: str, acceleration_source: str = 'accel') -> None:
        self.monitor = monitor
        self.design = design
        self.acceleration_source = acceleration_source
        self.phase: Optional[str] = None

    def replace_monitor(self, monitor: Any, design: str) -> None:
        self.monitor = monitor
        self.design = design
        if self.phase is not None:
            monitor.set_phase(self.phase)

    def set_phase(self, phase: str) -> None:
        """``launch/phase``; a ValueError (an unknown phase) leaves everything as it was. A new
        operation forgets the last one's peaks: a launch after a release or a recovery's end
        (launch_dynamics publishes each operation's first phase, 'stowed' again too), a
        recovery (it starts 'alongside') after anything."""
        new_launch = (self.phase == 'released' and phase in ('stowed', 'lowering')) \
            or phase == self.phase == 'stowed'
        new_recovery = phase == 'alongside' and self.phase not in (None, 'alongside')
        if new_launch or new_recovery:
            self.monitor.reset()
        self.monitor.set_phase(phase)
        self.phase = phase

    def summary(self, t_s: float) -> LimitSummary:
        from rescue_craft_sim.decision.limits import worst_outcome
        criteria = list(self.monitor.status())
        judged = [c.level for c in criteria if c.level != Level.STALE]
        level = worst_outcome(judged) if judged else Level.STALE
        counters = {'accepted_samples': self.monitor.accepted,
                    'rejected_non_finite': self.monitor.rejected['non_finite'],
                    'rejected_out_of_order': self.monitor.rejected['out_of_order'],
                    'phase': self.monitor.phase, 'design': self.design,
                    'acceleration_source': self.acceleration_source}
        worst = [c for c in criteria if c.level == level]
        message = worst[0].message if worst and level != Level.GO else (
            'all live criteria within limits' if level == Level.GO else 'no samples yet')
        return LimitSummary(t_s, level, message, counters, criteria)


# ----------------------------------------------------------------------------- advisory publication

@dataclass
class CheckResult:
    """What one staleness check asks of its wrapper: advisories to publish, in order, and
    whether to start a prediction now."""
    publish: List[Advisory] = field(default_factory=list)
    predict: bool = False


def heartbeat_advisory(advisory: Advisory, now_s: float) -> Advisory:
    """``advisory`` re-published at ``now_s``: the same level, reason and values, plus
    ``heartbeat_s`` (when) and ``age_s`` (how old the advisory is then)."""
    values = dict(advisory.values)
    values.setdefault('stamp_s', stamp_text(advisory.stamp_s))
    values['heartbeat_s'] = stamp_text(now_s)
    values['age_s'] = f'{now_s - advisory.stamp_s:.3f}'
    return replace(advisory, values=values)


class AdvisoryPublication:
    """When the advisor publishes, and what (the fail-safe contract, docs/ros_interface.md).

    - Published: a new prediction, a change of level, a changed reason of the same level
      at most once per ``republish_period_s`` (a STALE advisory's age grows), a heartbeat
      (the current advisory again, with ``age_s``) when nothing went out for
      ``heartbeat_period_s``.
    - Stale data → STALE; and a running or finished prediction no longer counts (it rests
      on pre-outage data). When the data turn fresh: a STALE placeholder (``FRESH_REASON``)
      and a new prediction; the advisory stays STALE until a prediction made after the
      data turned fresh completes (never the pre-outage GO again).
    - A prediction is published only if it was started for the current inputs (its
      generation) and the data are still fresh when it finishes.
    - :meth:`shutdown` gives the STALE advisory to publish on an orderly shutdown.

    ``clock`` (seconds) paces republishing and the heartbeat: the node's steady clock, the
    harness's simulated time.
    """

    def __init__(self, clock: Clock, republish_period_s: float = REPUBLISH_PERIOD_S,
                 heartbeat_period_s: float = HEARTBEAT_PERIOD_S) -> None:
        self.clock = clock
        self.republish_period_s = republish_period_s
        self.heartbeat_period_s = heartbeat_period_s
        self.generation = 0                 # bumped whenever a prediction in flight stops counting
        self.current: Optional[Advisory] = None
        self.completed: Optional[Advisory] = None   # the last prediction for the current inputs
        self.was_stale = True
        self.published = 0
        self.heartbeats = 0
        self._key: Optional[Tuple[str, str]] = None
        self._published_at = -float('inf')

    # -------------------------------------------------------------------- the rule
    def offer(self, advisory: Advisory, new_prediction: bool = False, force: bool = False) -> bool:
        """True (and it becomes the current advisory) when ``advisory`` is to be published."""
        key = (advisory.level, advisory.reason)
        previous_level = self._key[0] if self._key else None
        due = self.clock() - self._published_at >= self.republish_period_s
        if not (new_prediction or force or advisory.level != previous_level or (key != self._key and due)):
            return False
        self._key = key
        self._published_at = self.clock()
        self.current = advisory
        self.published += 1
        return True

    def invalidate(self) -> None:
        """The prediction inputs changed (sea state, design, an outage): what was predicted
        before no longer stands."""
        self.completed = None
        self.generation += 1

    # -------------------------------------------------------------------- events
    def check(self, stale: Optional[Advisory], placeholder: Callable[[], Advisory]) -> CheckResult:
        """A staleness check: ``stale`` the STALE advisory if the data are stale, else None;
        ``placeholder`` makes the advisory shown while the fresh data's prediction runs."""
        result = CheckResult()
        if stale is not None:
            if not self.was_stale:
                self.invalidate()    # an outage: nothing predicted before it may be published after
            self.was_stale = True
            if self.offer(stale):
                result.publish.append(stale)
            return result
        if self.was_stale:
            self.was_stale = False
            advisory = placeholder()
            self.offer(advisory, force=True)
            result.publish.append(advisory)
            result.predict = True
        return result

    def progress(self, placeholder: Advisory) -> bool:
        """The running prediction's progress (:func:`progress_placeholder`): True (and it is
        the current advisory) when it is to be published: only while the fresh data's STALE
        placeholder stands (never on stale data, never over a completed prediction), and a
        changed reason at most once per ``republish_period_s``."""
        current = self.current
        if self.was_stale or current is None or current.level != Level.STALE or not is_fresh_reason(current.reason):
            return False
        return self.offer(placeholder)

    def heartbeat(self, now_s: float) -> Optional[Advisory]:
        """The current advisory again, with its age at ``now_s``, if nothing went out for a
        heartbeat period (a consumer tells a quiet advisor from a dead one)."""
        current = self.current
        if current is None or self.clock() - self._published_at < self.heartbeat_period_s - 1e-9:
            return None
        beat = heartbeat_advisory(current, now_s)
        self._published_at = self.clock()
        self.heartbeats += 1
        return beat

    def prediction_done(self, advisory: Advisory, generation: int, stale: Optional[Advisory]) -> Optional[Advisory]:
        """A finished prediction started at ``generation``: what to publish (None: nothing),
        given ``stale``, the data's state now."""
        if generation != self.generation:
            return None       # made for inputs that have changed since; a new one is queued
        if advisory.level != Level.STALE:
            self.completed = advisory
        chosen = stale if stale is not None else advisory   # never a GO on data gone stale meanwhile
        return chosen if self.offer(chosen, new_prediction=True) else None

    def shutdown(self, values: Dict[str, str], now_s: float) -> Advisory:
        """The STALE advisory an orderly shutdown publishes last."""
        self.invalidate()
        advisory = Advisory(Level.STALE, SHUTDOWN_REASON, dict(values), now_s)
        self.offer(advisory, force=True)
        return advisory


# ----------------------------------------------------------------------------- launch window

WINDOW_SHUTDOWN_REASON = 'STALE: window node stopped; no launch window until it restarts'
OUTAGE_REASON = 'STALE: input outage: the window before it no longer counts; waiting for a search on fresh input'


@dataclass(frozen=True)
class WindowOutput:
    """One ``launch_window`` publication: the window (None: none to show) or the STALE
    reason, at ``now_s`` (``best_start_in_s`` is counted from it), the planner's source;
    ``heartbeat``: the unchanged output re-published (:class:`WindowPublication`)."""
    window: Any                 # launch_window.LaunchWindow or None
    reason: str                 # '' unless STALE
    now_s: float
    source: str
    heartbeat: bool = False
    operation: str = 'launch'   # 'recovery': a lift window (the planner's)

    @property
    def level(self) -> str:
        return Level.STALE if self.window is None or self.reason else str(self.window.level_best)

    @property
    def message(self) -> str:
        if self.window is None or self.reason:
            return self.reason or 'STALE: no window'
        from rescue_craft_sim.windows.launch_window import current_message
        return current_message(self.window, self.now_s)

    def values(self) -> Dict[str, Any]:
        """The message's key/values: the window's figures (``best_start_in_s`` from ``now_s``;
        ``candidates`` as JSON: start, ensemble P(exceed), level), or level, source, stamp.
        A timed-entry window adds ``timed_entry``, ``best_entry_s``, ``first_entry_s`` (its
        earliest candidate), ``best_entry_in_s``, ``hold_height_m`` and each candidate's
        ``entry_s``. A lift window (STALE too) adds ``operation`` (``recovery``) and each
        candidate's nominal ``recontacts`` and ``snaps`` after lift-off. Absolute times
        (``stamp_s``, ``best_start_s``, ``valid_until_s``, ``best_entry_s``, ``first_entry_s``,
        ``heartbeat_s``) are written exactly
        (:func:`stamp_text`): consumers act on them. A heartbeat adds ``heartbeat_s`` (now)
        and, for a window, ``age_s`` (how old its search is)."""
        window = self.window
        if self.level == Level.STALE:
            values: Dict[str, Any] = {'level': Level.STALE, 'source': self.source, 'stamp_s': stamp_text(self.now_s)}
        else:
            timed = window.best_entry_s is not None
            candidates = [{'start_s': c['start_s'], 'p_exceed': c['p_exceed'], 'level': c['level'],
                           **({'entry_s': c['entry_s']} if timed else {}), **lift_off_counts(c)}
                          for c in window.to_dict()['candidates']]
            values = {'level': window.level_best, 'source': window.source, 'stamp_s': stamp_text(window.stamp_s),
                      'best_start_s': stamp_text(window.best_start_s),
                      'best_start_in_s': window.best_start_s - self.now_s,
                      'p_exceed_best': window.p_exceed_best, 'p_exceed_now': window.p_exceed_now,
                      'level_now': window.level_now, 'predictable_s': window.predictable_s,
                      'valid_until_s': stamp_text(window.valid_until_s), 'candidates': json.dumps(candidates)}
            if timed:
                values.update({'timed_entry': 'true', 'best_entry_s': stamp_text(window.best_entry_s),
                               'first_entry_s': stamp_text(window.candidates[0].entry_s),
                               'best_entry_in_s': window.best_entry_s - self.now_s,
                               'hold_height_m': window.hold_height_m})
        if self.operation == 'recovery':   # a launch window's values stay as they were (the bags)
            values['operation'] = 'recovery'
        if self.heartbeat:
            values['heartbeat_s'] = stamp_text(self.now_s)
            if window is not None and self.level != Level.STALE:
                values['age_s'] = f'{self.now_s - window.stamp_s:.3f}'
        return values


def lift_off_counts(candidate: Dict[str, Any]) -> Dict[str, Any]:
    """A lift window candidate's nominal re-contacts and snaps after lift-off (``to_dict``'s
    ``recovery``); nothing for a launch window's."""
    recovery = candidate.get('recovery')
    if not recovery:
        return {}
    return {'recontacts': recovery['recontact_count'], 'snaps': recovery['liftoff_snap_count']}


class WindowPublication:
    """What ``launch_window`` runs around its :class:`~rescue_craft_sim.windows.launch_window.WindowPlanner`
    (the node, with a worker process; the harness, inline): the window's fail-safe contract,
    the advisory's (docs/ros_interface.md).

    - A search starts only on fresh input (:meth:`wants_search`; never on a radar history
      too short to fit: the STALE reason says how many scans are missing);
      :meth:`start_search` gives the search its generation, :meth:`search_done` takes its
      window (or the error that stops it) only if that generation still counts.
    - An input outage (fresh input turning stale, seen by any of these calls) drops the
      window and every search running: STALE, and after it STALE (:data:`OUTAGE_REASON`)
      until a search on the fresh input completes; the fresh input asks for that search at
      once (:attr:`search_wanted`). A search that started before the outage is discarded
      (counted in :attr:`discarded`), never published as valid.
    - :meth:`check` publishes the window or its STALE reason when level or message change
      (the window's own rule: STALE once its best start, zone or validity has passed), and
      the unchanged output again when nothing went out for ``heartbeat_period_s`` (a
      heartbeat, so a consumer tells a quiet window node from a dead one).
    - :meth:`shutdown` gives the STALE output an orderly shutdown publishes last.

    ``clock`` (seconds) paces the heartbeat: the node's steady clock, the harness's
    simulated time (default: the planner's clock). ``direction_fault`` (None: none) says why
    the sea's directions are not known now (the window node's ``wave_direction_input: topic``):
    an input fault like a silent radar, whose reason the STALE output gives.
    """

    def __init__(self, planner: Any, clock: Optional[Clock] = None,
                 heartbeat_period_s: float = HEARTBEAT_PERIOD_S,
                 direction_fault: Optional[Callable[[], Optional[str]]] = None) -> None:
        self.planner = planner
        self.clock: Clock = clock if clock is not None else planner.clock
        self.direction_fault = direction_fault
        self._direction_reason: Optional[str] = None
        self.heartbeat_period_s = heartbeat_period_s
        self.error = ''
        self.generation = 0              # bumped whenever a search in flight stops counting
        self.search_wanted = False       # fresh input after none or an outage: search at once
        self.discarded = 0
        self.published = 0
        self.heartbeats = 0
        self.current: Optional[WindowOutput] = None
        self._published: Optional[Tuple[str, str]] = None
        self._published_at = -math.inf
        self._input_stale = True         # no input yet
        self._searching = False
        self._outage = False             # a window or search was dropped by an outage

    # -------------------------------------------------------------------- inputs
    def _watch_input(self) -> Optional[str]:
        """The input's STALE reason now (None: fresh), with the outage rule (class doc)."""
        fault: Optional[str] = self.planner.input_fault()
        # the radar's or motion's own fault first; else the directions' (the reason then theirs)
        self._direction_reason = (self.direction_fault() if fault is None and self.direction_fault is not None
                                  else None)
        fault = fault or self._direction_reason
        if fault is not None and not self._input_stale:
            self._outage = self._searching or self.planner.keeper.window is not None
            self._invalidate()
        elif fault is None and self._input_stale:
            self.search_wanted = True
        self._input_stale = fault is not None
        return fault

    def _invalidate(self) -> None:
        self.generation += 1
        self.planner.set_window(None)
        self.error = ''

    # -------------------------------------------------------------------- searches
    def wants_search(self) -> bool:
        """Whether a search is worth starting now: fresh input, and radar scans enough. A
        refusal also answers :attr:`search_wanted` (the next fresh input asks again)."""
        planner = self.planner
        wanted = self._watch_input() is None and not (planner.keeper.window is None
                                                       and planner.history_shortfall())
        if not wanted:
            self.search_wanted = False
        return wanted

    def start_search(self) -> int:
        """A search starts (on a snapshot of the inputs now): its generation."""
        self.search_wanted = False
        self._searching = True
        return self.generation

    def search_done(self, window: Any = None, error: Optional[BaseException] = None,
                    generation: Optional[int] = None) -> bool:
        """A finished search of ``generation`` (None: the current one): its window, or the
        error that stopped it. False (discarded) when its generation no longer counts."""
        from rescue_craft_sim.windows.wave_prediction import RadarHistoryError
        self._searching = False
        self._watch_input()
        if generation is not None and generation != self.generation:
            self.discarded += 1
            return False
        self._outage = False
        if error is None:
            self.planner.set_window(window)
            self.error = ''
        else:
            self.planner.set_window(None)
            self.error = (f'STALE: {error}' if isinstance(error, RadarHistoryError)   # said plainly
                          else f'STALE: window search failed ({type(error).__name__}: {error})')
        return True

    def reset(self, planner: Any) -> None:
        """A new planner (changed parameters): a search running counts no more, a new one is
        wanted, and its state is published whatever was out before."""
        self.planner = planner
        self.generation += 1
        self.search_wanted = True
        self._published = None

    # -------------------------------------------------------------------- publication
    def check(self, now_s: float) -> Optional[WindowOutput]:
        """The output to publish at ``now_s``: on a change of level or message, or as a
        heartbeat; None when nothing is due."""
        fault = self._watch_input()
        planner = self.planner
        status = planner.status()
        if fault is not None:
            reason = self._direction_reason or status.reason
        elif self.error:
            reason = self.error
        elif self._outage and planner.keeper.window is None:
            reason = OUTAGE_REASON
        else:
            reason = status.reason if status.stale else ''
        output = WindowOutput(planner.keeper.window, reason, now_s, planner.source,
                              operation=planner.operation)
        key = (output.level, output.message)
        if key != self._published:
            return self._sent(output)
        if self.clock() - self._published_at >= self.heartbeat_period_s - 1e-9:
            self.heartbeats += 1
            return self._sent(replace(output, heartbeat=True))
        return None

    def shutdown(self, now_s: float) -> WindowOutput:
        """The STALE output an orderly shutdown publishes last (nothing running counts)."""
        self.generation += 1
        return self._sent(WindowOutput(None, WINDOW_SHUTDOWN_REASON, now_s, self.planner.source,
                                       operation=self.planner.operation))

    def _sent(self, output: WindowOutput) -> WindowOutput:
        self._published = (output.level, output.message)
        self._published_at = self.clock()
        self.current = output
        self.published += 1
        return output
