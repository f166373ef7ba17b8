"""What the bridge display shows, as a pure object (no rclpy, no web server).

:class:`BridgeView` is fed the messages' contents (already converted to plain values by the
node) with an injected steady clock, and :meth:`BridgeView.snapshot` returns one JSON-able
dict: exactly what the page draws. All the display's rules live here, so they are tested
without middleware or a browser:

- **Shown level.** The advisory's own level (GO / CAUTION / NO-GO / STALE), except that the
  page shows **STALE** whenever it cannot vouch for it: no advisory received yet; a
  malformed one (a level not 0..3: ``message_fields.read_status``); the last one received
  longer ago than ``heartbeat_timeout_s`` (the advisor re-publishes its advisory every
  second, so silence means it is gone or starved; bounded to (1 s, 2 s]: longer than one
  heartbeat, at most the advisory deadline, never off); the advisor gone or its liveliness
  lost (QoS events); more than one advisory writer matched (which one is current cannot be
  told); or the display's own data feed (the browser side applies the same rule to its
  connection). A GO is never held on screen by silence.
  Both QoS signals count: the reader's *matched* count dropping to 0 (the writer was
  deleted, or its participant's lease ran out) and the writers' *liveliness* lost.
- **Age.** ROS time now minus the advisory's ``stamp_s`` (the time it is for), falling back
  to the advisor's own ``age_s`` value plus the time since it arrived.
- **Limiting criterion.** Its name, the Wilson upper bound of its exceedance probability
  and the trigger that bound is compared with, as the decision uses them
  (``rescue_craft_sim.decision.advisory.decide``): the NO-GO bound against ``nogo_probability`` for
  a NO-GO, else the CAUTION bound against ``caution_probability`` when the criterion has a
  CAUTION level, else the NO-GO bound.
- **Craft accelerations.** A rolling record (``history_s``) of the craft CoG kinematic
  acceleration in g (horizontal y, vertical z up), sent as a min/max envelope per
  ``bin_s`` so that no peak is lost to decimation, with the CAUTION / NO-GO levels of the
  limit policy for the design and phase (downward levels as excess over free fall, as
  the policy judges them).
- **Launch phase**, with its age.
- **Launch window** (when one is published): shown with its own level only while its
  publisher is matched (one writer) and alive (QoS events), a window arrived within
  ``heartbeat_timeout_s`` (the window node beats at 1 Hz as the advisor does), its best
  start (a timed entry: its best water entry) plus ``window_start_grace_s`` and its
  ``valid_until_s`` have not passed (ROS time; the times must be written exactly, to 1 s or
  better), and the shown advisory is not STALE: otherwise STALE with the reason. A window
  is never shown as GO beside a STALE advisory.
- **Lift window** (when ``lift_window`` is published: a window node with ``operation:
  recovery``, ``graph --lift-window``): "haul in now" / "haul in in N s", shown by the launch
  window's rules word for word (its own publisher's QoS events and 1 Hz heartbeat, its best
  haul-in plus the grace and its validity not passed, the advisory shown not STALE): a stale
  lift window is never shown as "haul in now".
- **Window timeline** (:meth:`BridgeView.window_timeline`): a time axis from ROS now over the
  window search horizon (``window_horizon_s``, the window node's ``horizon_s``), with the
  window's best start (and, for a timed entry, its best water entry), its validity (from its
  search's ``stamp_s`` to ``valid_until_s``) and its candidates, all as seconds from now
  from the message's absolute times. It is ``stale`` (greyed, its best start never drawn
  as a valid "launch now") whenever the window shown is STALE, by the rules above.
- **Side view** of the launch (:meth:`BridgeView.side_view`): the picture the ``scene`` node
  draws (:class:`rescue_craft_sim.live.scene.SceneBuilder`, fed the same messages: hull,
  davit or boom, wire, craft, sea surface), as 2-D points (``u`` m outboard of the
  centreline at rest, towards the launch side; ``z`` m up from the still waterline), with
  the fender contact (the craft's clearance from the side shell,
  :meth:`SceneBuilder.hull_clearance_m`). It is greyed (``stale``) whenever the advisory
  shown is STALE, the hull's or the davit head's pose is older than ``heartbeat_timeout_s``
  (fpso_motion publishes both at the motion rate), or the craft's pose is while the craft is
  being lowered (``launch_dynamics`` publishes it at 50 Hz during a launch only).
- **Lee advice** (when ``lee_advice`` is published: the advisor's ``davits`` /
  ``heading_control``): the best level another davit or heading reaches, the advice's sentence,
  the lee side, and each side's and heading's level (with the true heading to steer); STALE with
  the reason whenever the advisory shown is STALE, the advice is silent for
  ``heartbeat_timeout_s`` (it is re-published with every advisory) or says STALE itself.
- **Recovery advisory** (when ``recovery_advisory`` is published: the advisor's
  ``recovery_advisory: true``): may the craft be recovered in the sea now, its level, reason
  and limiting criterion, with the re-contacts and snaps after lift-off its ensemble saw;
  STALE by the lee advice's rules (the advisory shown STALE, silent, or STALE itself): a
  recovery GO is never shown beside a STALE advisory.
- **Probabilities** are written once, in per cent with the decimals of the advisory's
  reasons (:func:`rescue_craft_sim.decision.advisory.format_probability`; the bounds'
  confidence level as the reasons write it, ``format_confidence``): the page shows the
  ``*_text`` fields as they are.
"""
from __future__ import annotations

import decimal
import json
import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Callable, Deque, Dict, List, Mapping, Optional, Tuple

from rescue_craft_sim.decision.advisory import FAIL_SAFE_S, format_confidence, format_probability
from rescue_craft_sim.windows.launch_window import WindowSettings
from rescue_craft_sim.decision.levels import LEVELS, Level
from rescue_craft_sim.sea.waves import GRAVITY_M_S2
from rescue_craft_sim.settings import topics
from rescue_craft_sim.decision.limits import SPLASH_PHASE_NAMES, LimitPolicy
from rescue_craft_sim.live.message_fields import several_writers
from rescue_craft_sim.live.scene import MarkerSpec, SceneBuilder, SceneGeometry
from rescue_craft_sim.vessel.ship_frame import body_to_world_yz
from rescue_craft_sim.live.stages import HEARTBEAT_PERIOD_S

HEARTBEAT_TIMEOUT_RANGE_S = (HEARTBEAT_PERIOD_S, FAIL_SAFE_S)
"""``heartbeat_timeout_s`` must be longer than the 1 s heartbeat (else every beat's jitter
shows STALE) and at most the advisory's 2 s deadline (ARCHITECTURE.md: STALE within 2 s)."""
DEFAULT_HEARTBEAT_TIMEOUT_S = FAIL_SAFE_S
"""Matches the advisory QoS deadline (2 s) with a 1 Hz heartbeat: one missed beat is tolerated."""
SIDE_VIEW_INBOARD_M = 12.0
"""m of the hull drawn inboard of its side shell on the side view (the rest is off the picture)."""
SIDE_VIEW_OUTBOARD_M = 20.0
"""m drawn outboard of the side shell: the conventional nock (2 m outreach), the concept's boom
tip (14.4 m boom) and the craft's swing."""
SIDE_VIEW_BELOW_M = 8.0
"""m drawn below the still waterline (the sea state 9 trough, a few m, and the craft's draft)."""
SIDE_VIEW_ABOVE_HEAD_M = 3.0
"""m drawn above the highest davit head (the nock, or the boom's reach above its hinge)."""
LOWERING_PHASES = ('lowering', 'splash_zone')
TIMELINE_MAX_CANDIDATES = 200
"""Candidates drawn at most (the shipped search has 19: 90 s every 5 s); more are left off."""
WINDOW_TIME_RESOLUTION_S = 1.0
"""A window's times written coarser than this (``'%.6g'`` of a wall-clock time: 10^4 s)
cannot be checked against the clock: the window is shown STALE."""
WINDOW_WORDS = {topics.LAUNCH_WINDOW: ('window', 'best start'), topics.LIFT_WINDOW: ('lift window', 'best haul-in')}
"""Each window topic's noun in its STALE reasons, and what its ``best_start_s`` is."""
RECOVERY_OUTCOME_KEYS = ('runs_with_recontact', 'runs_with_liftoff_snap', 'dnv_hoist_outruns_water')
"""The recovery advisory's outcome values (``recovery.<key>``) its card shows."""


def heartbeat_timeout_problem(value: Any) -> Optional[str]:
    """Why ``value`` is not a valid ``heartbeat_timeout_s`` (None: it is), as parameter checks
    word it (``= 0.0 must be ...``)."""
    low, high = HEARTBEAT_TIMEOUT_RANGE_S
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not low < float(value) <= high:
        return (f'= {value!r} must be in ({low:g}, {high:g}] s: longer than the {low:g} s heartbeat, '
                f'at most the {high:g} s advisory deadline')
    return None


def _float(text: Optional[str]) -> float:
    try:
        return float(text) if text is not None else math.nan
    except (TypeError, ValueError):
        return math.nan


def _finite_or_none(value: float) -> Optional[float]:
    return float(value) if value is not None and math.isfinite(value) else None


@dataclass(frozen=True)
class LimitLine:
    """One horizontal line on the acceleration plot: a level in g and what reaching it gives."""

    channel: str      # 'y' or 'z'
    value_g: float    # signed, as plotted (z down levels are negative)
    outcome: str      # CAUTION or NO-GO
    criterion: str

    def as_dict(self) -> Dict[str, object]:
        return {'channel': self.channel, 'value_g': self.value_g, 'outcome': self.outcome,
                'criterion': self.criterion}


def acceleration_limit_lines(policy: LimitPolicy, design: Optional[str], phase: Optional[str]
                             ) -> List[LimitLine]:
    """The CAUTION / NO-GO levels of the policy's acceleration criteria for ``design`` in the
    launch phase ``phase`` (splash-zone criteria in ``splash_zone``, launch-phase ones
    otherwise), as lines on the y and z plots. Horizontal levels are drawn at ±level (the
    criterion judges the magnitude); upward at +level; downward at -(1 + level) when the
    policy judges the excess over free fall, else at -level."""
    wanted = 'released' if phase == 'released' else 'splash' if phase in SPLASH_PHASE_NAMES else 'launch'
    lines: List[LimitLine] = []
    for criterion in policy.for_design(design):
        signal = criterion.info.signal
        if criterion.phase != wanted or signal not in ('accel_y', 'accel_z_up', 'accel_z_down'):
            continue
        for outcome, index in ((Level.CAUTION, criterion.caution_above_level),
                               (Level.NO_GO, criterion.nogo_above_level)):
            if index is None:
                continue
            level = float(criterion.levels[index - 1])
            if signal == 'accel_y':
                lines += [LimitLine('y', level, outcome, criterion.name),
                          LimitLine('y', -level, outcome, criterion.name)]
            elif signal == 'accel_z_up':
                lines.append(LimitLine('z', level, outcome, criterion.name))
            else:
                below = -(1.0 + level) if criterion.judges_excess_over_free_fall else -level
                lines.append(LimitLine('z', below, outcome, criterion.name))
    return lines


def limiting_probability(level: str, values: Mapping[str, str]) -> Optional[Dict[str, object]]:
    """The limiting criterion's bound against the trigger the decision compared it with."""
    name = values.get('limiting_criterion')
    if not name or name == 'none' or f'{name}.p_upper' not in values:
        return None
    has_caution = values.get(f'{name}.caution_threshold', 'none') not in ('none', 'nan', '')
    if level != Level.NO_GO and has_caution:
        kind, p, upper = (Level.CAUTION, _float(values.get(f'{name}.caution_p_exceed')),
                          _float(values.get(f'{name}.caution_p_upper')))
        trigger = _float(values.get('caution_probability'))
        threshold = _float(values.get(f'{name}.caution_threshold'))
    else:
        kind, p, upper = (Level.NO_GO, _float(values.get(f'{name}.p_exceed')),
                          _float(values.get(f'{name}.p_upper')))
        trigger = _float(values.get('nogo_probability'))
        threshold = _float(values.get(f'{name}.threshold'))
    return {'criterion': name, 'kind': kind, 'p': _finite_or_none(p), 'p_upper': _finite_or_none(upper),
            'trigger': _finite_or_none(trigger), 'threshold': _finite_or_none(threshold),
            'unit': values.get(f'{name}.unit', ''),
            'confidence': _finite_or_none(_float(values.get('confidence'))),
            'p_text': format_probability(p), 'p_upper_text': format_probability(upper),
            'trigger_text': format_probability(trigger),
            'confidence_text': format_confidence(_float(values.get('confidence'))),
            'triggered': bool(math.isfinite(upper) and math.isfinite(trigger) and upper >= trigger)}


def _window_time(values: Mapping[str, str], key: str) -> Tuple[float, str]:
    """(time s, '') of a window's value ``key``, or (nan, why it cannot be used): missing,
    not a finite number, or written coarser than :data:`WINDOW_TIME_RESOLUTION_S`."""
    text = values.get(key)
    if text is None:
        return math.nan, f'window without {key}'
    try:
        number = decimal.Decimal(str(text).strip())
    except decimal.InvalidOperation:
        number = decimal.Decimal('nan')
    if not number.is_finite():
        return math.nan, f'window {key} {text!r} is not a time'
    exponent = number.as_tuple().exponent
    if isinstance(exponent, int) and exponent > 0 and 10.0 ** exponent > WINDOW_TIME_RESOLUTION_S:
        return math.nan, f'window {key} {text!r} is not exact to {WINDOW_TIME_RESOLUTION_S:g} s'
    return float(number), ''


@dataclass
class _Received:
    level: str
    reason: str
    values: Dict[str, str]
    stamp_s: float
    received_steady_s: float


@dataclass
class _WindowFeed:
    """One window topic: its last message and its publishers' QoS state (None: no event yet)."""

    received: Optional[_Received] = None
    alive: Optional[bool] = None
    writers: Optional[int] = None


def _lee_judged(values: Mapping[str, str]) -> List[Dict[str, object]]:
    """Each davit and heading of a lee advice: ``side.port``, ``heading.+15.starboard`` ...
    with its level, the true heading to steer and whether it is the lee."""
    judged: List[Dict[str, object]] = []
    for key, level in values.items():
        if not (key.endswith('.level') and key.startswith(('side.', 'heading.'))):
            continue
        prefix = key[:-len('.level')]
        judged.append({'key': prefix, 'level': level, 'heading_deg': values.get(f'{prefix}.heading_deg'),
                       'lee': values.get(f'{prefix}.lee') == 'true'})
    return judged


def _strip_stale(reason: str) -> str:
    return reason[len('STALE: '):] if reason.startswith('STALE: ') else reason


@dataclass
class BridgeView:
    """The display's state. ``steady`` is a monotonic clock in seconds (injected for tests)."""

    policy: LimitPolicy
    design: str = 'conventional'
    heartbeat_timeout_s: float = DEFAULT_HEARTBEAT_TIMEOUT_S
    history_s: float = 60.0
    bin_s: float = 0.1
    steady: Callable[[], float] = field(default=lambda: 0.0)
    window_start_grace_s: float = WindowSettings.start_grace_s
    """s a window's best start may lie in the past (the window node's ``start_grace_s``)."""
    window_horizon_s: float = WindowSettings.horizon_s
    """s of the window timeline's axis from now (the window node's search ``horizon_s``)."""
    scene_geometries: Mapping[str, SceneGeometry] = field(default_factory=dict)
    """The side view's geometry per design (``scene.scene_geometry``); none: no side view."""
    _advisory: Optional[_Received] = None
    _advisor_alive: Optional[bool] = None
    _advisor_writers: Optional[int] = None
    _phase: Optional[str] = None
    _phase_steady_s: Optional[float] = None
    _windows: Dict[str, _WindowFeed] = field(default_factory=lambda: {topic: _WindowFeed() for topic in WINDOW_WORDS})
    _accel: Deque[Tuple[float, float, float]] = field(default_factory=deque)
    _rejected_accel: int = 0
    _malformed: Dict[str, int] = field(default_factory=lambda: {topics.ADVISORY: 0, topics.LAUNCH_WINDOW: 0})
    _lee: Optional[_Received] = None
    _recovery: Optional[_Received] = None
    _scene: Optional[SceneBuilder] = None
    _scene_received: Dict[str, float] = field(default_factory=dict)   # topic -> steady s of the last pose

    def __post_init__(self) -> None:
        bad = heartbeat_timeout_problem(self.heartbeat_timeout_s)
        if bad:
            raise ValueError(f'heartbeat_timeout_s {bad}')
        if not (self.window_start_grace_s >= 0 and math.isfinite(self.window_start_grace_s)):
            raise ValueError(f'window_start_grace_s = {self.window_start_grace_s} must be a finite number >= 0')
        if not (self.window_horizon_s > 0 and math.isfinite(self.window_horizon_s)):
            raise ValueError(f'window_horizon_s = {self.window_horizon_s} must be a finite number > 0')
        if not (self.history_s > 0 and math.isfinite(self.history_s)):
            raise ValueError(f'history_s = {self.history_s} must be a finite number > 0')
        if not (self.bin_s > 0 and math.isfinite(self.bin_s)):
            raise ValueError(f'bin_s = {self.bin_s} must be a finite number > 0')

    # inputs ------------------------------------------------------------------------------
    def _received(self, what: str, level: str, reason: str, values: Mapping[str, str],
                  malformed: bool) -> _Received:
        if level not in LEVELS:
            level, reason, malformed = Level.STALE, f'STALE: unknown {what} level {level!r}', True
        if malformed:
            self._malformed[what] = self._malformed.get(what, 0) + 1   # lee_advice's once one came
            level = Level.STALE
        return _Received(level, reason, dict(values), _float(values.get('stamp_s')), self.steady())

    def on_advisory(self, level: str, reason: str, values: Mapping[str, str], malformed: bool = False) -> None:
        """An advisory as read (``message_fields.read_status``); ``malformed``: it was not
        readable (its level is then STALE and its reason says why), counted."""
        self._advisory = self._received(topics.ADVISORY, level, reason, values, malformed)

    def on_advisor_liveliness(self, alive: bool) -> None:
        """QoS liveliness of the advisor's writer(s): any alive or none."""
        self._advisor_alive = bool(alive)

    def on_advisor_matched(self, writers: int) -> None:
        """How many advisory writers the display's reader is matched with (QoS matched event)."""
        self._advisor_writers = int(writers)

    def on_phase(self, phase: str) -> None:
        self._phase = phase
        self._phase_steady_s = self.steady()
        builder = self._scene_builder()
        if builder is not None:
            builder.take_phase(phase)

    # the side view's inputs: the messages themselves (only their attributes are read, as the
    # scene node's builder reads them; one that cannot be used is counted by the builder)
    def on_fpso_odom(self, odom: Any) -> None:
        """``fpso/odom`` (nav_msgs/Odometry): the hull's pose."""
        self._scene_pose(topics.FPSO_ODOM, 'take_fpso', odom)

    def on_nock_odom(self, odom: Any) -> None:
        """``nock/odom``: the davit head (the conventional davit's nock)."""
        self._scene_pose(topics.NOCK_ODOM, 'take_nock', odom)

    def on_craft_odom(self, odom: Any) -> None:
        """``craft/odom``: the craft CoG and its angle."""
        self._scene_pose(topics.CRAFT_ODOM, 'take_craft', odom)

    def on_wire_tension(self, wrench: Any) -> None:
        """``wire/tension`` (geometry_msgs/WrenchStamped): the wire's direction and load."""
        builder = self._scene_builder()
        if builder is not None:
            builder.take_tension(wrench)

    def on_sea_state(self, status: Any) -> None:
        """``sea_state`` (DiagnosticStatus): the realisation whose surface is drawn."""
        builder = self._scene_builder()
        if builder is not None:
            builder.take_sea_state(status)

    def _scene_pose(self, topic: str, take: str, odom: Any) -> None:
        builder = self._scene_builder()
        if builder is None:
            return
        rejected = builder.inputs.rejected
        getattr(builder, take)(odom)
        if builder.inputs.rejected == rejected:
            self._scene_received[topic] = self.steady()

    def _scene_builder(self) -> Optional[SceneBuilder]:
        """The builder for the design shown (the advisory's, else ``design``); None without a geometry."""
        values = self._advisory.values if self._advisory else {}
        geometry = self.scene_geometries.get(values.get('design') or self.design) \
            or self.scene_geometries.get(self.design)
        if geometry is None:
            return None
        if self._scene is None:
            self._scene = SceneBuilder(geometry)
        elif self._scene.geometry != geometry:   # another design named: keep what was received
            self._scene = self._scene.with_geometry(geometry)
        return self._scene

    def on_launch_window(self, level: str, message: str, values: Mapping[str, str],
                         malformed: bool = False) -> None:
        """A ``launch_window`` status as read (a heartbeat too); ``malformed`` as for advisories."""
        self.on_window(topics.LAUNCH_WINDOW, level, message, values, malformed)

    def on_lift_window(self, level: str, message: str, values: Mapping[str, str], malformed: bool = False) -> None:
        """A ``lift_window`` status as read (a heartbeat too); ``malformed`` as for advisories."""
        self.on_window(topics.LIFT_WINDOW, level, message, values, malformed)

    def on_window(self, topic: str, level: str, message: str, values: Mapping[str, str],
                  malformed: bool = False) -> None:
        """A status of the window topic ``topic`` (one of :data:`WINDOW_WORDS`)."""
        self._windows[topic].received = self._received(topic, level, message, values, malformed)

    def on_lee_advice(self, level: str, reason: str, values: Mapping[str, str], malformed: bool = False) -> None:
        """A ``lee_advice`` status as read; ``malformed`` as for advisories."""
        self._lee = self._received(topics.LEE_ADVICE, level, reason, values, malformed)

    def on_recovery_advisory(self, level: str, reason: str, values: Mapping[str, str],
                             malformed: bool = False) -> None:
        """A ``recovery_advisory`` status as read; ``malformed`` as for advisories."""
        self._recovery = self._received(topics.RECOVERY_ADVISORY, level, reason, values, malformed)

    def _follow_up_level(self, received: _Received, what: str) -> Tuple[str, str]:
        """(level, why STALE) of what follows the advisory (the lee advice, the recovery):
        STALE with the advisory shown, when silent for ``heartbeat_timeout_s`` (it is
        re-published with every advisory) or when it says STALE itself."""
        silent_s = self.steady() - received.received_steady_s
        if self.shown_level()[0] == Level.STALE:
            return Level.STALE, 'advisory STALE'
        if silent_s > self.heartbeat_timeout_s:
            return Level.STALE, f'{what} silent for {silent_s:.1f} s (> {self.heartbeat_timeout_s:g} s)'
        if received.level == Level.STALE:
            return Level.STALE, _strip_stale(received.reason)
        return received.level, ''

    def shown_recovery(self) -> Optional[Dict[str, object]]:
        """The recovery advisory on screen (module doc); None: none received."""
        recovery = self._recovery
        if recovery is None:
            return None
        level, why = self._follow_up_level(recovery, 'recovery advisory')
        values = recovery.values
        judged = level != Level.STALE
        return {'level': level, 'stale_reason': why, 'reason': recovery.reason if judged else '',
                'limiting': limiting_probability(level, values) if judged else None,
                'runs': (f'{values["n_valid"]}/{values["n_runs"]}' if judged and 'n_valid' in values
                         and 'n_runs' in values else None),
                **{key: values.get(f'recovery.{key}') if judged else None for key in RECOVERY_OUTCOME_KEYS}}

    def shown_lee(self) -> Optional[Dict[str, object]]:
        """The lee advice on screen (module doc); None: none received."""
        lee = self._lee
        if lee is None:
            return None
        level, why = self._follow_up_level(lee, 'lee advice')
        values = lee.values
        judged = [] if level == Level.STALE else _lee_judged(values)
        return {'level': level, 'stale_reason': why, 'advice': '' if level == Level.STALE else lee.reason,
                'lee': values.get('lee'), 'held_side': values.get('held_side'),
                'heading_deg': values.get('heading_deg'), 'judged': judged}

    def on_window_liveliness(self, alive: bool, topic: str = topics.LAUNCH_WINDOW) -> None:
        """QoS liveliness of the window's writer(s) on ``topic``: any alive or none."""
        self._windows[topic].alive = bool(alive)

    def on_window_matched(self, writers: int, topic: str = topics.LAUNCH_WINDOW) -> None:
        """How many writers of ``topic`` (``launch_window``, ``lift_window``) the display's reader matched."""
        self._windows[topic].writers = int(writers)

    def on_craft_accel(self, t_s: float, a_y: float, a_z: float) -> None:
        """One craft acceleration sample (m/s², kinematic: hanging still reads 0)."""
        if not all(math.isfinite(v) for v in (t_s, a_y, a_z)):
            self._rejected_accel += 1
            return
        if self._accel and t_s < self._accel[-1][0]:
            self._accel.clear()  # time went back (a replay or a restarted sim clock): start over
        self._accel.append((t_s, a_y / GRAVITY_M_S2, a_z / GRAVITY_M_S2))
        while self._accel and self._accel[0][0] < t_s - self.history_s:
            self._accel.popleft()

    def keep_received(self, other: 'BridgeView') -> None:
        """Take over what ``other`` received (a view rebuilt for new settings keeps its data)."""
        for name in ('_advisory', '_advisor_alive', '_advisor_writers', '_phase', '_phase_steady_s',
                     '_windows', '_accel', '_rejected_accel', '_malformed',
                     '_scene', '_scene_received', '_lee', '_recovery'):
            setattr(self, name, getattr(other, name))

    # output ------------------------------------------------------------------------------
    def shown_level(self) -> Tuple[str, str]:
        """(level on screen, why it is STALE when the display overrides the advisory, else '')."""
        advisory = self._advisory
        if advisory is None:
            return Level.STALE, 'no advisory received yet'
        why = self._not_current(advisory, self._advisor_writers, self._advisor_alive, topics.ADVISORY,
                                'advisor gone: no advisory publisher', 'advisor lost', topics.ADVISORY,   # the noun
                                'advisory heartbeat missing: nothing from the advisor')
        return (Level.STALE, why) if why else (advisory.level, '')

    def _not_current(self, received: _Received, writers: Optional[int], alive: Optional[bool], topic: str,
                     gone: str, lost: str, noun: str, silent: str) -> Optional[str]:
        """Why the last message of a publisher (advisor or window node) is not current, by the
        QoS matched and liveliness events and its heartbeat; None: it is."""
        if writers == 0:
            return f'{gone} (QoS matched count 0)'
        several = several_writers(writers, topic)
        if several:
            return several
        if alive is False:
            return f'{lost} (QoS liveliness): the last {noun} is not current'
        silent_s = self.steady() - received.received_steady_s
        if silent_s > self.heartbeat_timeout_s:
            return f'{silent} for {silent_s:.1f} s (> {self.heartbeat_timeout_s:g} s)'
        return None

    def shown_window(self, ros_now_s: float, topic: str = topics.LAUNCH_WINDOW) -> Optional[Tuple[str, str]]:
        """(window level on screen, why it is STALE) of the window on ``topic`` (the launch
        window, or the lift window) at ROS time ``ros_now_s``; None: no window received. STALE
        always comes with its reason."""
        feed = self._windows[topic]
        window = feed.received
        if window is None:
            return None
        noun, best_start = WINDOW_WORDS[topic]
        why = self._not_current(window, feed.writers, feed.alive, topic, f'{noun} publisher gone',
                                f'{noun} publisher lost', noun, f'{noun} heartbeat missing: nothing from {topic}')
        if why:
            return Level.STALE, why
        if window.level == Level.STALE:
            return Level.STALE, _strip_stale(window.reason) or 'the window node says STALE'
        if not math.isfinite(ros_now_s):
            return Level.STALE, f'no clock to check the window against (ROS time {ros_now_s})'
        timed = 'best_entry_s' in window.values   # the winch starts now; the water entry must not pass
        passing_key = 'best_entry_s' if timed else 'best_start_s'
        passing_s, bad = _window_time(window.values, passing_key)
        if bad:
            return Level.STALE, bad
        valid_until_s, bad = _window_time(window.values, 'valid_until_s')
        if bad:
            return Level.STALE, bad
        if ros_now_s > passing_s + self.window_start_grace_s:
            what = 'best water entry' if timed else best_start
            return Level.STALE, f'{what} {passing_s:.1f} s has passed (grace {self.window_start_grace_s:g} s)'
        if ros_now_s > valid_until_s:
            return Level.STALE, f'{noun} valid until {valid_until_s:.1f} s; now {ros_now_s:.1f} s'
        if self.shown_level()[0] == Level.STALE:
            return Level.STALE, 'advisory STALE'
        return window.level, ''

    def window_timeline(self, ros_now_s: float, shown: Tuple[str, str],
                        topic: str = topics.LAUNCH_WINDOW) -> Dict[str, object]:
        """The window on ``topic`` on a time axis from now (module docstring), ``shown`` the
        window's (level, STALE reason) on screen. Times are s from ``ros_now_s``; one the message
        does not give exactly (or no clock) is None, and the timeline is then stale anyway."""
        received = self._windows[topic].received
        assert received is not None
        values = received.values

        def in_s(key: str) -> Optional[float]:
            t_s, bad = _window_time(values, key)
            return None if bad or not math.isfinite(ros_now_s) else t_s - ros_now_s

        candidates: List[Dict[str, object]] = []
        timed = 'best_entry_s' in values
        try:
            listed = json.loads(values.get('candidates', '[]'))
        except ValueError:
            listed = []
        for item in listed if isinstance(listed, list) and math.isfinite(ros_now_s) else []:
            t_s = _float(str(item.get('entry_s' if timed else 'start_s'))) if isinstance(item, dict) else math.nan
            level = item.get('level') if isinstance(item, dict) else None
            if math.isfinite(t_s) and level in LEVELS and len(candidates) < TIMELINE_MAX_CANDIDATES:
                candidates.append({'in_s': t_s - ros_now_s, 'level': level})
        return {'horizon_s': self.window_horizon_s, 'stale': shown[0] == Level.STALE, 'stale_reason': shown[1],
                'level': shown[0], 'timed_entry': timed, 'best_start_in_s': in_s('best_start_s'),
                'best_entry_in_s': in_s('best_entry_s') if timed else None,
                'valid_from_in_s': in_s('stamp_s'), 'valid_until_in_s': in_s('valid_until_s'),
                'candidates': candidates}

    def _acceleration_envelope(self) -> Dict[str, List[Optional[float]]]:
        bins: Dict[int, List[float]] = {}
        order: List[int] = []
        for t_s, a_y, a_z in self._accel:
            key = int(math.floor(t_s / self.bin_s))
            slot = bins.get(key)
            if slot is None:
                bins[key] = [t_s, a_y, a_y, a_z, a_z]
                order.append(key)
            else:
                slot[1], slot[2] = min(slot[1], a_y), max(slot[2], a_y)
                slot[3], slot[4] = min(slot[3], a_z), max(slot[4], a_z)
        rows = [bins[k] for k in order]
        return {'t_s': [r[0] for r in rows], 'y_min': [r[1] for r in rows], 'y_max': [r[2] for r in rows],
                'z_min': [r[3] for r in rows], 'z_max': [r[4] for r in rows]}

    def side_view(self, shown_level: str) -> Optional[Dict[str, object]]:
        """The launch as 2-D points for the page (module docstring), or None without a geometry.
        ``shown_level``: the advisory level on screen (a STALE one greys the picture)."""
        builder = self._scene_builder()
        if builder is None:
            return None
        g = builder.geometry
        sign = builder.sign
        now = self.steady()
        ages = {topic: now - self._scene_received[topic] for topic in
                (topics.FPSO_ODOM, topics.NOCK_ODOM, topics.CRAFT_ODOM) if topic in self._scene_received}
        half = 0.5 * g.beam_m
        head_top_m = max(g.davit_nock_height_m, g.boom_hinge_height_m + g.boom_length_m)
        view: Dict[str, object] = {
            'design': g.design, 'launch_side': g.launch_side,
            'frame': {'u_min_m': half - SIDE_VIEW_INBOARD_M, 'u_max_m': half + SIDE_VIEW_OUTBOARD_M,
                      'z_min_m': -SIDE_VIEW_BELOW_M, 'z_max_m': head_top_m + SIDE_VIEW_ABOVE_HEAD_M},
            'side_shell_at_rest_u_m': half, 'pose_s_ago': ages, 'rejected': builder.inputs.rejected,
            'phase': builder.inputs.phase, 'sea_known': builder.inputs.sea is not None}
        stale = []
        if shown_level == Level.STALE:
            stale.append('advisory STALE')
        for topic, what in ((topics.FPSO_ODOM, 'hull'), (topics.NOCK_ODOM, 'davit head')):
            if topic not in ages:
                stale.append(f'no {topic} received ({what})')
            elif ages[topic] > self.heartbeat_timeout_s:
                stale.append(f'{topic} silent for {ages[topic]:.1f} s ({what})')
        craft_age = ages.get(topics.CRAFT_ODOM)
        if builder.inputs.phase in LOWERING_PHASES and (craft_age is None or craft_age > self.heartbeat_timeout_s):
            stale.append(f'{topics.CRAFT_ODOM} silent during {builder.inputs.phase.replace("_", " ")}'
                         + (f' for {craft_age:.1f} s' if craft_age is not None else ''))
        view['stale'] = bool(stale)
        view['stale_reason'] = '; '.join(stale)
        view['ready'] = builder.ready
        if not builder.ready:
            return view

        def uz(point: Tuple[float, float, float]) -> List[float]:
            return [sign * point[1], point[2]]

        markers: Dict[Tuple[str, int], MarkerSpec] = {(m.ns, m.id): m for m in builder.markers()}
        hull = markers[('hull', 0)].points   # two triangles: keel inboard, keel outboard, deck outboard, deck inboard
        view['hull'] = [uz(hull[i]) for i in (0, 1, 2, 5)]
        view['davit'] = [uz(p) for p in markers[('davit', 0)].points]
        view['head'] = uz(markers[('davit', 1)].position)
        wire = markers.get(('wire', 0))
        if wire is not None and wire.action == 'add':
            view['wire'] = {'points': [uz(p) for p in wire.points], 'taut': builder.inputs.tension_n > 0.0,
                            'tension_kn': builder.inputs.tension_n / 1000.0}
            view['hook'] = uz(markers[('wire', 1)].position)
        else:
            view['wire'], view['hook'] = None, None
        box = markers.get(('craft', 0))
        craft = builder.inputs.craft
        if box is not None and craft is not None:
            half_b, half_h = 0.5 * box.scale[1], 0.5 * box.scale[2]
            corners = []
            for by, bz in ((-half_b, -half_h), (half_b, -half_h), (half_b, half_h), (-half_b, half_h)):
                dy, dz = body_to_world_yz(box.roll_rad, by, bz)
                corners.append([sign * (box.position[1] + dy), box.position[2] + dz])
            view['craft'] = {'corners': corners, 'centre': uz(box.position), 'cog': [sign * craft.y_m, craft.z_m],
                             'angle_deg': math.degrees(sign * craft.roll_rad)}
        else:
            view['craft'] = None
        view['sea'] = [uz(p) for p in markers[('sea', 0)].points]
        clearance = builder.hull_clearance_m()
        view['fender'] = None if clearance is None else {
            'clearance_m': clearance, 'contact': clearance <= 0.0, 'indentation_m': max(0.0, -clearance),
            'at': [sign * (craft.y_m if craft is not None else 0.0) - 0.5 * g.craft_beam_m,
                   craft.z_m if craft is not None else 0.0]}
        return view

    def _side_view_or_why(self, shown_level: str) -> Optional[Dict[str, object]]:
        """The side view; a picture that cannot be drawn never keeps the level off the page."""
        try:
            return self.side_view(shown_level)
        except Exception as error:  # noqa: BLE001 - the advisory must reach the page whatever the picture does
            return {'ready': False, 'stale': True, 'stale_reason': f'side view not drawn ({type(error).__name__}: '
                                                                   f'{error})'}

    def _window_card(self, ros_now_s: float, topic: str) -> Optional[Dict[str, object]]:
        """The window on ``topic`` as the page shows it; None: none received."""
        feed = self._windows[topic]
        shown = self.shown_window(ros_now_s, topic)
        if feed.received is None or shown is None:
            return None
        return {'level': shown[0], 'stale_reason': shown[1], 'published_level': feed.received.level,
                'message': feed.received.reason, 'values': feed.received.values,
                'received_s_ago': self.steady() - feed.received.received_steady_s,
                'publisher_alive': feed.alive, 'writers': feed.writers,
                'timeline': self.window_timeline(ros_now_s, shown, topic)}

    def snapshot(self, ros_now_s: float) -> Dict[str, object]:
        """Everything the page shows, JSON-able (no NaN: unknown numbers are ``None``)."""
        now = self.steady()
        level, override = self.shown_level()
        advisory = self._advisory
        values = advisory.values if advisory else {}
        design = values.get('design') or self.design
        if advisory is None:
            age = None
        elif math.isfinite(advisory.stamp_s):
            age = max(0.0, ros_now_s - advisory.stamp_s)
        else:
            given = _float(values.get('age_s'))
            age = given + (now - advisory.received_steady_s) if math.isfinite(given) else None
        latest = self._accel[-1] if self._accel else None
        return {
            'level': level,
            'stale_reason': override,
            'advisory_level': advisory.level if advisory else None,
            'reason': advisory.reason if advisory else 'waiting for the launch advisor',
            'age_s': _finite_or_none(age) if age is not None else None,
            'received_s_ago': (now - advisory.received_steady_s) if advisory else None,
            'heartbeat_timeout_s': self.heartbeat_timeout_s,
            'advisor_alive': self._advisor_alive,
            'advisor_writers': self._advisor_writers,
            'limiting': limiting_probability(advisory.level, values) if advisory else None,
            'design': design,
            'sea_state': values.get('sea_state'),
            'source': values.get('source'),
            'runs': (f'{values["n_valid"]}/{values["n_runs"]}' if 'n_valid' in values and 'n_runs' in values
                     else None),
            'phase': self._phase,
            'phase_s_ago': (now - self._phase_steady_s) if self._phase_steady_s is not None else None,
            topics.LAUNCH_WINDOW: self._window_card(ros_now_s, topics.LAUNCH_WINDOW),   # 'launch_window'
            topics.LIFT_WINDOW: self._window_card(ros_now_s, topics.LIFT_WINDOW),       # 'lift_window'
            topics.LEE_ADVICE: self.shown_lee(),   # 'lee_advice'
            topics.RECOVERY_ADVISORY: self.shown_recovery(),   # 'recovery_advisory'
            'side_view': self._side_view_or_why(level),
            'malformed': dict(self._malformed),
            'accel': {
                'history_s': self.history_s,
                'latest_t_s': latest[0] if latest else None,
                'latest_y_g': latest[1] if latest else None,
                'latest_z_g': latest[2] if latest else None,
                'rejected': self._rejected_accel,
                'limits': [line.as_dict() for line in acceleration_limit_lines(self.policy, design, self._phase)],
                **self._acceleration_envelope(),
            },
        }


__all__ = ['BridgeView', 'LimitLine', 'acceleration_limit_lines', 'limiting_probability', 'LEVELS',
           'DEFAULT_HEARTBEAT_TIMEOUT_S', 'HEARTBEAT_TIMEOUT_RANGE_S', 'heartbeat_timeout_problem']
