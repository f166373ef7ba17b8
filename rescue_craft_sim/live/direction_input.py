"""The FPSO's heading and the sea's true directions from topics (pure core; MODEL.md §12.1, §12.7).

The launch advisor's lee advice (and, with ``wave_direction_input: topic``, the advisory for the
heading held) needs where the sea comes from relative to the bow. On a real unit that is the
gyro's true heading (``fpso/heading``) and a true wave direction (``wave_direction``: a wave
radar's, a forecast's or the crew's); in the simulated graph ``fpso_motion`` publishes its
scenario's on the same topics. :class:`DirectionInput` keeps the latest of each, refuses and
counts what cannot be used, says which is missing or old, and turns them into the launch
model's relative directions with :func:`rescue_craft_sim.vessel.ship_frame.relative_direction_deg`.

``wave_direction`` carries three true directions, each where that system comes *from*,
degrees clockwise from north in [0, 360): the wind sea's (required), the swell's and the
wind's (NaN: not given; the swell then keeps its relative ``swell_direction_deg`` parameter,
the wind follows the wind sea). A message with a NaN or infinite wind-sea direction, a
direction outside [0, 360), no stamp (0) or a stamp in the future is refused, counted, and
never used.

Following a turn: the directions in use are re-derived only when the heading or the wave
direction moved more than ``direction_change_deg`` from those they were derived from
(:meth:`DirectionInput.moved`), so that a gyro's jitter or a turret-moored unit's slow yaw
does not re-run the ensembles every second, while a turn by a heading-advice step (15°) always
re-judges.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple

from rescue_craft_sim.settings.topics import FPSO_HEADING, WAVE_DIRECTION
from rescue_craft_sim.vessel.ship_frame import relative_direction_deg

HEADING_STALE_AFTER_S, HEADING_STALE_RANGE_S = 5.0, (0.1, 60.0)
"""A heading older than this (steady clock, s) is not used: a gyro speaks every second or faster.
The advisor and launch_dynamics both take it (``heading_stale_after_s``)."""
WAVE_DIRECTION_STALE_AFTER_S, WAVE_DIRECTION_STALE_RANGE_S = 180.0, (1.0, 3600.0)
"""A wave direction older than this (s) is not used: a wave radar's directional analysis comes
every minute or two, so one may be missed (``wave_direction_stale_after_s``)."""
FUTURE_TOLERANCE_S = 1.0
"""A wave direction stamped further ahead of the receiver's clock is refused (clock trouble)."""
REFUSAL_KINDS = ('non_finite', 'out_of_range', 'unstamped', 'future_stamp')


@dataclass(frozen=True)
class TrueDirections:
    """One ``wave_direction`` message: true directions the systems come from (deg; NaN: not
    given) at ``stamp_s`` (ROS time)."""
    wave_deg: float
    swell_deg: float
    wind_deg: float
    stamp_s: float


def angle_change_deg(a_deg: float, b_deg: float) -> float:
    """The smaller angle (deg, 0 to 180) between two directions (359° and 1° are 2° apart)."""
    difference = math.fmod(abs(float(a_deg) - float(b_deg)), 360.0)
    return min(difference, 360.0 - difference)


def refusal(directions: TrueDirections, now_s: float) -> Optional[str]:
    """Why a ``wave_direction`` message cannot be used (one of :data:`REFUSAL_KINDS`), or None."""
    if not math.isfinite(directions.wave_deg) or math.isinf(directions.swell_deg) or math.isinf(directions.wind_deg):
        return 'non_finite'
    given = [d for d in (directions.wave_deg, directions.swell_deg, directions.wind_deg) if math.isfinite(d)]
    if any(not 0.0 <= d < 360.0 for d in given):
        return 'out_of_range'
    if not math.isfinite(directions.stamp_s) or directions.stamp_s <= 0.0:
        return 'unstamped'
    if now_s > 0.0 and directions.stamp_s > now_s + FUTURE_TOLERANCE_S:
        return 'future_stamp'
    return None


class DirectionInput:
    """The heading and the wave direction the advisor has heard (module doc), on its clocks:
    ``now_s`` (ROS time) ages a wave direction by its stamp, ``steady_s`` by its arrival, the
    older of the two counting (a stopped /clock cannot hold it fresh)."""

    def __init__(self, *, heading_input: str, heading_deg: float, heading_stale_after_s: float,
                 wave_direction_input: str, wave_direction_stale_after_s: float,
                 direction_change_deg: float, heading_setting: str = 'heading_input: topic') -> None:
        self.heading_input = heading_input
        self.heading_setting = heading_setting   # the setting a missing heading's reason names
        self.fixed_heading_deg = heading_deg
        self.heading_stale_after_s = heading_stale_after_s
        self.wave_direction_input = wave_direction_input
        self.wave_direction_stale_after_s = wave_direction_stale_after_s
        self.direction_change_deg = direction_change_deg
        self.heading: Optional[Tuple[float, float]] = None          # (true heading deg, steady s received)
        self.wave: Optional[Tuple[TrueDirections, float]] = None    # (directions, steady s received)
        self.refused: Dict[str, int] = {kind: 0 for kind in REFUSAL_KINDS}
        self.heading_refused = 0

    def carry_over(self, before: 'DirectionInput') -> None:
        """What ``before`` heard (new settings keep the inputs and their counts)."""
        self.heading, self.wave = before.heading, before.wave
        self.refused, self.heading_refused = dict(before.refused), before.heading_refused

    # ------------------------------------------------------------------ inputs
    def on_heading(self, heading_deg: float, steady_s: float) -> bool:
        """A true heading (deg) from ``fpso/heading``: False (counted) when it is not finite."""
        if not math.isfinite(heading_deg):
            self.heading_refused += 1
            return False
        self.heading = (float(heading_deg) % 360.0, float(steady_s))
        return True

    def on_wave_direction(self, directions: TrueDirections, now_s: float, steady_s: float) -> Optional[str]:
        """A ``wave_direction`` message: None when taken, else the refusal's kind (counted)."""
        kind = refusal(directions, now_s)
        if kind is not None:
            self.refused[kind] += 1
            return kind
        self.wave = (directions, float(steady_s))
        return None

    # ------------------------------------------------------------------ state
    def heading_deg(self, steady_s: float) -> Optional[float]:
        """The true heading held, as configured (None: unknown or too old)."""
        if self.heading_input == 'fixed':
            return self.fixed_heading_deg
        if self.heading is None or steady_s - self.heading[1] > self.heading_stale_after_s:
            return None
        return self.heading[0]

    def wave_age_s(self, now_s: float, steady_s: float) -> float:
        assert self.wave is not None
        directions, received_s = self.wave
        return max(now_s - directions.stamp_s, steady_s - received_s)

    def true_directions(self, now_s: float, steady_s: float) -> Optional[TrueDirections]:
        """The wave direction heard, None when there is none or it is too old."""
        if self.wave is None or self.wave_age_s(now_s, steady_s) > self.wave_direction_stale_after_s:
            return None
        return self.wave[0]

    def heading_missing(self, steady_s: float) -> Optional[str]:
        """The reason naming a missing or old ``fpso/heading`` (``heading_input: topic``), else None."""
        if self.heading_input != 'topic':
            return None
        if self.heading is None:
            return f'STALE: no FPSO heading on {FPSO_HEADING} ({self.heading_setting})'
        age_s = steady_s - self.heading[1]
        if age_s > self.heading_stale_after_s:
            return (f'STALE: FPSO heading on {FPSO_HEADING} is {age_s:.1f} s old '
                    f'(heading_stale_after_s {self.heading_stale_after_s:g} s)')
        return None

    def wave_missing(self, now_s: float, steady_s: float) -> Optional[str]:
        """The reason naming a missing or old wave direction, else None."""
        if self.wave_direction_input == 'none':
            return ('STALE: no wave direction (wave_direction_input: none): the lee is never judged on the '
                    f'default direction; set wave_direction_input: topic ({WAVE_DIRECTION}) or parameters')
        if self.wave_direction_input != 'topic':
            return None
        if self.wave is None:
            return f'STALE: no wave direction on {WAVE_DIRECTION} (wave_direction_input: topic)'
        age_s = self.wave_age_s(now_s, steady_s)
        if age_s > self.wave_direction_stale_after_s:
            return (f'STALE: wave direction on {WAVE_DIRECTION} is {age_s:.1f} s old '
                    f'(wave_direction_stale_after_s {self.wave_direction_stale_after_s:g} s)')
        return None

    def missing(self, now_s: float, steady_s: float) -> Optional[str]:
        """The reason naming the missing or old input, the heading first, else None."""
        return self.heading_missing(steady_s) or self.wave_missing(now_s, steady_s)

    def unknown_reason(self, now_s: float, steady_s: float) -> Optional[str]:
        """The STALE reason of an output that rests on the relative direction (the advisory, a
        window) while an input is missing or old (:meth:`missing`), else None."""
        reason = self.missing(now_s, steady_s)
        return None if reason is None else f'{reason}: the relative wave direction is not known'

    def observed(self, now_s: float, steady_s: float) -> Optional[Tuple[float, TrueDirections]]:
        """(true heading, true directions) usable now (``wave_direction_input: topic``), else None."""
        if self.wave_direction_input != 'topic':
            return None
        heading_deg = self.heading_deg(steady_s)
        directions = self.true_directions(now_s, steady_s)
        if heading_deg is None or directions is None:
            return None
        return heading_deg, directions

    def moved(self, reference: Optional[Tuple[float, TrueDirections]],
              observed: Tuple[float, TrueDirections]) -> bool:
        """Whether the heading or any true direction moved more than ``direction_change_deg``
        from ``reference`` (None: nothing derived yet) or a system's direction appeared or went."""
        if reference is None:
            return True
        (heading_a, a), (heading_b, b) = reference, observed
        if angle_change_deg(heading_a, heading_b) > self.direction_change_deg:
            return True
        for x, y in ((a.wave_deg, b.wave_deg), (a.swell_deg, b.swell_deg), (a.wind_deg, b.wind_deg)):
            if math.isfinite(x) != math.isfinite(y):
                return True
            if math.isfinite(x) and angle_change_deg(x, y) > self.direction_change_deg:
                return True
        return False

    def turned(self, reference: Optional[Tuple[float, TrueDirections]], now_s: float,
               steady_s: float) -> Optional[Tuple[float, TrueDirections]]:
        """The (heading, true directions) usable now when they moved from ``reference``
        (:meth:`moved`: a turn, not jitter), else None: the directions to derive again from."""
        observed = self.observed(now_s, steady_s)
        if observed is None or not self.moved(reference, observed):
            return None
        return observed


def topic_directions(*, heading_stale_after_s: float, wave_direction_stale_after_s: float,
                     direction_change_deg: float = 0.0, wave_direction_input: str = 'topic',
                     heading_setting: str = 'heading_input: topic') -> DirectionInput:
    """The inputs of a node whose heading always comes from ``fpso/heading`` (no fixed heading):
    launch_dynamics (every start derives again) and the window node."""
    return DirectionInput(heading_input='topic', heading_deg=0.0, heading_stale_after_s=heading_stale_after_s,
                          wave_direction_input=wave_direction_input,
                          wave_direction_stale_after_s=wave_direction_stale_after_s,
                          direction_change_deg=direction_change_deg, heading_setting=heading_setting)


DIRECTION_KEYS = ('direction_deg', 'swell_direction_deg', 'wind_direction_deg')
SAME_DIRECTION_DEG = 1e-6
"""Directions closer than this are the same (a true/relative round trip's last digits)."""


def same_directions(a: Dict[str, Any], b: Dict[str, Any]) -> bool:
    """Whether two sets of direction parameters are the same sea (directions to 1e-6 deg)."""
    if set(a) != set(b):
        return False
    for key in a:
        x, y = a[key], b[key]
        if key in DIRECTION_KEYS and x is not None and y is not None:
            if angle_change_deg(x, y) >= SAME_DIRECTION_DEG:
                return False
        elif x != y:
            return False
    return True


def direction_change_text(before: Dict[str, Any], after: Dict[str, Any]) -> str:
    """What a turn changed, for a STALE reason: the wind sea's relative direction before and after."""
    old_deg, new_deg = before.get('direction_deg'), after.get('direction_deg')
    known = old_deg is not None and new_deg is not None
    changed = f'{old_deg:g} -> {new_deg:g} deg from the bow' if known else 'changed'
    return f'the relative wave direction changed ({changed}, from {WAVE_DIRECTION} and {FPSO_HEADING})'


def effective_waves(reference: Optional[Tuple[float, TrueDirections]], launch_side: str,
                    parameters: Dict[str, Any]) -> Dict[str, Any]:
    """The direction parameters, with the topics' directions made relative once they were heard
    (``reference``: what they were derived from; None: the parameters stand)."""
    return dict(parameters) if reference is None else relative_waves(reference, launch_side, parameters)


def relative_waves(observed: Tuple[float, TrueDirections], launch_side: str,
                   parameters: Dict[str, Any]) -> Dict[str, Any]:
    """The direction parameters (``waves`` overrides) with the topics' directions made relative
    to the bow for ``launch_side``: the wind sea's always, the swell's when given (else its
    parameter stands), the wind's when given (else it follows the wind sea: ``None``)."""
    heading_deg, directions = observed
    waves = dict(parameters)
    waves['direction_deg'] = relative_direction_deg(directions.wave_deg, heading_deg, launch_side)
    if math.isfinite(directions.swell_deg):
        waves['swell_direction_deg'] = relative_direction_deg(directions.swell_deg, heading_deg, launch_side)
    waves['wind_direction_deg'] = (relative_direction_deg(directions.wind_deg, heading_deg, launch_side)
                                   if math.isfinite(directions.wind_deg) else None)
    return waves
