"""What the bridge display shows, as a pure object (no rclpy, no web server).

:class:`BridgeView` is fed the messages' contents (already converted to plain values by the
node) with an injected steady clock, and :meth:`BridgeView.snapshot` returns one JSON-able
dict: exactly what the page draws. All the display's rules live here, so they are tested
without middleware or a browser:

- **Shown level.** The advisory's own level (GO / CAUTION / NO-GO / STALE), except that the
  page shows **STALE** whenever it cannot vouch for it: no advisory received yet; the last
  one received longer ago than ``heartbeat_timeout_s`` (the advisor re-publishes its
  advisory every second, so silence means it is gone or starved); the advisor gone or its
  liveliness lost (QoS events); or the display's own data feed (the browser side applies the same rule to its
  connection). A GO is never held on screen by silence. ``heartbeat_timeout_s = 0`` turns
  the heartbeat rule off, for an advisor that publishes only on change.
  Both QoS signals count: the reader's *matched* count dropping to 0 (the writer was
  deleted, or its participant's lease ran out) and the writers' *liveliness* lost.
- **Age.** ROS time now minus the advisory's ``stamp_s`` (the time it is for), falling back
  to the advisor's own ``age_s`` value plus the time since it arrived.
- **Limiting criterion.** Its name, the Wilson upper bound of its exceedance probability
  and the trigger that bound is compared with, as the decision uses them
  (``rescue_craft_sim.advisory.decide``): the NO-GO bound against ``nogo_probability`` for
  a NO-GO, else the CAUTION bound against ``caution_probability`` when the criterion has a
  CAUTION level, else the NO-GO bound.
- **Craft accelerations.** A rolling record (``history_s``) of the craft CoG kinematic
  acceleration in g (horizontal y, vertical z up), sent as a min/max envelope per
  ``bin_s`` so that no peak is lost to decimation, with the CAUTION / NO-GO levels of the
  limit policy for the design and phase (downward levels as excess over free fall, as
  the policy judges them).
- **Launch phase** and the **launch window** (when one is published), with their age.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Callable, Deque, Dict, List, Mapping, Optional, Tuple

from .limits import SPLASH_PHASE_NAMES, LimitPolicy

G = 9.81
LEVELS = ('GO', 'CAUTION', 'NO-GO', 'STALE')
DEFAULT_HEARTBEAT_TIMEOUT_S = 2.0
"""Matches the advisory QoS deadline (2 s) with a 1 Hz heartbeat: one missed beat is tolerated."""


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
    outcome: str      # 'CAUTION' or 'NO-GO'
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
        for outcome, index in (('CAUTION', criterion.caution_above_level),
                               ('NO-GO', criterion.nogo_above_level)):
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
    if level != 'NO-GO' and has_caution:
        kind, p, upper = ('CAUTION', _float(values.get(f'{name}.caution_p_exceed')),
                          _float(values.get(f'{name}.caution_p_upper')))
        trigger = _float(values.get('caution_probability'))
        threshold = _float(values.get(f'{name}.caution_threshold'))
    else:
        kind, p, upper = ('NO-GO', _float(values.get(f'{name}.p_exceed')),
                          _float(values.get(f'{name}.p_upper')))
        trigger = _float(values.get('nogo_probability'))
        threshold = _float(values.get(f'{name}.threshold'))
    return {'criterion': name, 'kind': kind, 'p': _finite_or_none(p), 'p_upper': _finite_or_none(upper),
            'trigger': _finite_or_none(trigger), 'threshold': _finite_or_none(threshold),
            'unit': values.get(f'{name}.unit', ''),
            'confidence': _finite_or_none(_float(values.get('confidence'))),
            'triggered': bool(math.isfinite(upper) and math.isfinite(trigger) and upper >= trigger)}


@dataclass
class _Received:
    level: str
    reason: str
    values: Dict[str, str]
    stamp_s: float
    received_steady_s: float


@dataclass
class BridgeView:
    """The display's state. ``steady`` is a monotonic clock in seconds (injected for tests)."""

    policy: LimitPolicy
    design: str = 'conventional'
    heartbeat_timeout_s: float = DEFAULT_HEARTBEAT_TIMEOUT_S
    history_s: float = 60.0
    bin_s: float = 0.1
    steady: Callable[[], float] = field(default=lambda: 0.0)
    _advisory: Optional[_Received] = None
    _advisor_alive: Optional[bool] = None
    _advisor_writers: Optional[int] = None
    _phase: Optional[str] = None
    _phase_steady_s: Optional[float] = None
    _window: Optional[_Received] = None
    _accel: Deque[Tuple[float, float, float]] = field(default_factory=deque)
    _rejected_accel: int = 0

    def __post_init__(self) -> None:
        if not (self.heartbeat_timeout_s >= 0 and math.isfinite(self.heartbeat_timeout_s)):
            raise ValueError(f'heartbeat_timeout_s = {self.heartbeat_timeout_s} must be a finite number >= 0')
        if not (self.history_s > 0 and math.isfinite(self.history_s)):
            raise ValueError(f'history_s = {self.history_s} must be a finite number > 0')
        if not (self.bin_s > 0 and math.isfinite(self.bin_s)):
            raise ValueError(f'bin_s = {self.bin_s} must be a finite number > 0')

    # inputs ------------------------------------------------------------------------------
    def on_advisory(self, level: str, reason: str, values: Mapping[str, str]) -> None:
        if level not in LEVELS:
            level, reason = 'STALE', f'STALE: advisory with unknown level {level!r} ({reason})'
        self._advisory = _Received(level, reason, dict(values), _float(values.get('stamp_s')), self.steady())

    def on_advisor_liveliness(self, alive: bool) -> None:
        """QoS liveliness of the advisor's writer(s): any alive or none."""
        self._advisor_alive = bool(alive)

    def on_advisor_matched(self, writers: int) -> None:
        """How many advisory writers the display's reader is matched with (QoS matched event)."""
        self._advisor_writers = int(writers)

    def on_phase(self, phase: str) -> None:
        self._phase = phase
        self._phase_steady_s = self.steady()

    def on_launch_window(self, level: str, message: str, values: Mapping[str, str]) -> None:
        self._window = _Received(level, message, dict(values), _float(values.get('stamp_s')), self.steady())

    def on_craft_accel(self, t_s: float, a_y: float, a_z: float) -> None:
        """One craft acceleration sample (m/s², kinematic: hanging still reads 0)."""
        if not all(math.isfinite(v) for v in (t_s, a_y, a_z)):
            self._rejected_accel += 1
            return
        if self._accel and t_s < self._accel[-1][0]:
            self._accel.clear()  # time went back (a replay or a restarted sim clock): start over
        self._accel.append((t_s, a_y / G, a_z / G))
        while self._accel and self._accel[0][0] < t_s - self.history_s:
            self._accel.popleft()

    # output ------------------------------------------------------------------------------
    def shown_level(self) -> Tuple[str, str]:
        """(level on screen, why it is STALE when the display overrides the advisory, else '')."""
        advisory = self._advisory
        if advisory is None:
            return 'STALE', 'no advisory received yet'
        if self._advisor_writers == 0:
            return 'STALE', 'advisor gone: no advisory publisher (QoS matched count 0)'
        if self._advisor_alive is False:
            return 'STALE', 'advisor lost (QoS liveliness): the last advisory is not current'
        silent_s = self.steady() - advisory.received_steady_s
        if self.heartbeat_timeout_s > 0 and silent_s > self.heartbeat_timeout_s:
            return 'STALE', (f'advisory heartbeat missing: nothing from the advisor for {silent_s:.1f} s '
                             f'(> {self.heartbeat_timeout_s:g} s)')
        return advisory.level, ''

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
        window = None
        if self._window is not None:
            window = {'level': self._window.level, 'message': self._window.reason,
                      'values': self._window.values,
                      'received_s_ago': now - self._window.received_steady_s}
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
            'launch_window': window,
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
           'DEFAULT_HEARTBEAT_TIMEOUT_S', 'G']
