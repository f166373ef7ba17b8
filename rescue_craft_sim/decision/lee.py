"""The lee (MODEL.md §12.7): the same sea judged for the davit on either side and at other headings.

Every alternative is an ensemble judged by the §8 policy, never a guess: the only thing that
changes between the launch held and an alternative is the sea's relative directions, made by
the one function :func:`relative_directions`, and the davit's side.

Conventions (MODEL.md §12.1):

- Directions are where the waves (or the wind) come **from**, relative to the bow, positive
  towards the davit's own side. The davit on the other side sees the same sea mirrored about
  the centreplane: a system from ``μ`` for one side is from ``−μ`` for the other (a beam sea
  from the launch side, 90°, is 270° for the far side: that davit is in the lee). The spread
  components' offsets from their mean are mirrored too (``waves.directions_mirrored``), so
  the far side sees the same realisation, component by component.
- A heading offset ``δ`` (deg) is a change of the FPSO's true heading, the gyro's: positive
  **clockwise seen from above, the bow turning to starboard** (MODEL.md §12.1: ``μ = Θ − ψ``).
  Turning the ship by ``δ`` moves every system's and the wind's true bearing from the bow by
  ``−δ``; for a port davit (directions positive towards port) ``μ → μ + δ``, for a starboard
  davit ``μ → μ − δ``.
- The lee is the side the dominant system (the highest: the wind sea unless a swell is higher)
  does not come from; a sea exactly from ahead or astern has no lee.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Optional, Sequence

import numpy as np

from rescue_craft_sim.decision.advisory import Advisory, advisory_from_prediction
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.limits import LimitPolicy
from rescue_craft_sim.decision.prediction import EnsemblePrediction, predict_launch
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.settings.choices import MAX_HEADING_OFFSET_DEG, SIDE_CHOICES  # noqa: F401 - re-exported
from rescue_craft_sim.sea.waves import WaveSettings, cos_sin_deg
from rescue_craft_sim.vessel.ship_frame import LAUNCH_SIDES, outboard_sign, wrap_deg

if TYPE_CHECKING:   # annotations only: no import at run time
    from rescue_craft_sim.craft.parameters import LaunchConfig



def other_side(side: str) -> str:
    """The davit on the other side: port <-> starboard (a ValueError names a bad side)."""
    outboard_sign(side)
    return LAUNCH_SIDES[1] if side == LAUNCH_SIDES[0] else LAUNCH_SIDES[0]


def relative_directions(waves: WaveSettings, launch_side: str, side: str,
                        heading_offset_deg: float = 0.0) -> WaveSettings:
    """``waves`` (directions for the davit on ``launch_side``) as the davit on ``side`` sees them
    with the FPSO turned by ``heading_offset_deg`` (clockwise from above positive: the bow to
    starboard). Every system's and the wind's direction move; the wind left to follow the wind
    sea (``wind_direction_deg: null``) still follows it. The launch side at offset 0 is
    ``waves`` itself, unchanged."""
    if not math.isfinite(heading_offset_deg) or abs(heading_offset_deg) > MAX_HEADING_OFFSET_DEG:
        raise ValueError(f'heading offset must be within ±{MAX_HEADING_OFFSET_DEG:g} deg, got {heading_offset_deg!r}')
    turn_deg = outboard_sign(launch_side) * float(heading_offset_deg)
    mirrored = side != launch_side
    if mirrored:
        outboard_sign(side)   # a bad side name is an error, not a silent mirror
    if not mirrored and turn_deg == 0.0:
        return waves

    def seen(direction_deg: float) -> float:
        turned = direction_deg + turn_deg
        return wrap_deg(-turned if mirrored else turned)

    wind = None if waves.wind_direction_deg is None else seen(waves.wind_direction_deg)
    return dataclasses.replace(waves, direction_deg=seen(waves.direction_deg),
                               swell_direction_deg=seen(waves.swell_direction_deg), wind_direction_deg=wind,
                               directions_mirrored=waves.directions_mirrored != mirrored)


def config_for(config: LaunchConfig, side: str, heading_offset_deg: float = 0.0) -> LaunchConfig:
    """``config`` for the davit on ``side`` with the FPSO turned by ``heading_offset_deg``: the
    sea's directions by :func:`relative_directions`, ``fpso.launch_side`` the side judged."""
    launch_side = config.fpso.launch_side
    waves = relative_directions(config.waves, launch_side, side, heading_offset_deg)
    if waves is config.waves and side == launch_side:
        return config
    return dataclasses.replace(config, waves=waves, fpso=dataclasses.replace(config.fpso, launch_side=side))


def lee_side(waves: WaveSettings, launch_side: str, wind_sea_hs_m: float) -> Optional[str]:
    """The side sheltered from the dominant system (the wind sea unless the swell is higher):
    the far side when it comes from the launch side (``sin μ > 0``), the launch side when from the
    far side, None for a sea exactly from ahead or astern."""
    direction = waves.swell_direction_deg if waves.swell_hs_m > wind_sea_hs_m else waves.direction_deg
    towards_launch_side = float(cos_sin_deg(np.array([float(direction)]))[1][0])   # exact at quadrants
    if towards_launch_side > 0.0:
        return other_side(launch_side)
    if towards_launch_side < 0.0:
        return launch_side
    return None


@dataclass(frozen=True)
class Alternative:
    """One launch judged: the davit on ``side``, the FPSO turned by ``heading_offset_deg``,
    ``waves`` the directions that davit sees, its ensemble and advisory. ``prediction`` is None
    only for the launch held as the live advisor published it (:func:`published_alternative`:
    its advisory is all that crossed from the advisor's worker)."""

    side: str
    heading_offset_deg: float
    waves: WaveSettings
    prediction: Optional[EnsemblePrediction]
    advisory: Advisory

    @property
    def level(self) -> Level:
        return Level(self.advisory.level)

    @property
    def limiting_criterion(self) -> str:
        return self.advisory.values.get('limiting_criterion', 'none')


def judge(config: LaunchConfig, sea: SeaState, seeds: Sequence[int], policy: LimitPolicy, side: str,
          heading_offset_deg: float = 0.0, *, predict: Callable[..., EnsemblePrediction] = predict_launch,
          **predict_kwargs: Any) -> Alternative:
    """The ensemble for the davit on ``side`` at ``heading_offset_deg``, judged by ``policy``
    (``predict`` is :func:`predict_launch`'s signature; its keywords pass through)."""
    turned = config_for(config, side, heading_offset_deg)
    prediction = predict(turned, sea, seeds, policy, design=config.design, **predict_kwargs)
    advisory = advisory_from_prediction(prediction, policy, 0.0, {
        'side': side, 'heading_offset_deg': f'{float(heading_offset_deg):g}'})
    return Alternative(side, float(heading_offset_deg), turned.waves, prediction, advisory)


def held_alternative(config: LaunchConfig, prediction: EnsemblePrediction, advisory: Advisory) -> Alternative:
    """The launch already judged (the davit on the launch side, the heading held) as an
    :class:`Alternative`, so that it is not run twice."""
    return Alternative(config.fpso.launch_side, 0.0, config.waves, prediction, advisory)


def published_alternative(config: LaunchConfig, advisory: Advisory) -> Alternative:
    """The launch held as an advisory already published says it (the live advisor: its
    ensemble stayed in the worker), so that it is not run again."""
    return Alternative(config.fpso.launch_side, 0.0, config.waves, None, advisory)


@dataclass(frozen=True)
class LeeAdvice:
    """The sides and headings judged for one sea: ``held`` the launch side at the heading held,
    ``sides`` one per side asked (the held one first), ``headings`` one per (offset, side)."""

    held: Alternative
    sides: List[Alternative]
    headings: List[Alternative]
    lee: Optional[str]

    def sentence(self) -> str:
        """The advice in one line (MODEL.md §12.7): "NO-GO now; GO on the starboard davit; or GO
        at heading +30°" — the alternatives that are better than the launch held, at their best."""
        now = f'{self.held.level} now on the {self.held.side} davit'
        better = [a for a in self.sides + self.headings
                  if a.level.severity < self.held.level.severity]
        if not better:   # a GO held needs no alternative; otherwise say that none was better
            alone = self.held.level == Level.GO or not (self.sides[1:] or self.headings)
            return now if alone else f'{now}; no side or heading judged is better'
        best = min(a.level.severity for a in better)
        words = []
        for alternative in better:
            if alternative.level.severity != best:
                continue
            where = f'on the {alternative.side} davit'
            if alternative.heading_offset_deg != 0.0:
                where = f'at heading {alternative.heading_offset_deg:+g}°' + (
                    '' if alternative.side == self.held.side else f' {where}')
            words.append(f'{alternative.level} {where}')
        return f'{now}; ' + '; or '.join(words)


def lee_advice(config: LaunchConfig, sea: SeaState, seeds: Sequence[int], policy: LimitPolicy,
               held: Alternative, *, both_sides: bool, heading_offsets_deg: Sequence[float],
               predict: Callable[..., EnsemblePrediction] = predict_launch,
               **predict_kwargs: Any) -> LeeAdvice:
    """Judge the other side (when ``both_sides``) and every heading offset (for each side judged),
    on the same seeds as ``held``; the held launch is not run again."""
    sides = [held.side] + ([other_side(held.side)] if both_sides else [])
    alternatives = [held] + [judge(config, sea, seeds, policy, side, 0.0, predict=predict, **predict_kwargs)
                             for side in sides[1:]]
    headings = [judge(config, sea, seeds, policy, side, offset, predict=predict, **predict_kwargs)
                for offset in heading_offsets_deg for side in sides]
    return LeeAdvice(held, alternatives, headings, lee_side(config.waves, held.side, sea.hs_m))


def alternative_record(alternative: Alternative, lee: Optional[str]) -> Dict[str, Any]:
    """One alternative as JSON: its side, heading, the directions it saw, level, reason, limiting
    criterion and every criterion's probabilities (NO-GO and CAUTION, with their upper bounds)."""
    waves = alternative.waves
    criteria = {}
    prediction = alternative.prediction
    for name, item in (prediction.criteria if prediction is not None else {}).items():
        criteria[name] = {'p_exceed': _finite(item.p_exceed), 'p_upper': _finite(item.p_upper),
                          'caution_p_exceed': _finite(item.p_caution),
                          'caution_p_upper': _finite(item.p_caution_upper), 'outcome': item.outcome}
    return {
        'side': alternative.side, 'heading_offset_deg': alternative.heading_offset_deg,
        'lee': lee == alternative.side,
        'wave_dir_deg': waves.direction_deg, 'wind_dir_deg': waves.wind_from_deg,
        'swell_dir_deg': waves.swell_direction_deg if waves.swell_hs_m > 0.0 else None,
        'level': alternative.level, 'reason': alternative.advisory.reason,
        'limiting_criterion': alternative.limiting_criterion,
        'n_valid': prediction.n_valid if prediction is not None else alternative.advisory.values.get('n_valid'),
        'criteria': criteria}


def _finite(value: Optional[float]) -> Optional[float]:
    return None if value is None or not math.isfinite(value) else float(value)
