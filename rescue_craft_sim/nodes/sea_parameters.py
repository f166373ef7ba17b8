"""Parameters shared by several nodes: the sea state (fpso_motion, launch_advisor, ...) and the
davit's side (every node that publishes or reads FPSO or craft motion)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional

from ..fpso_motion import load_fpso_geometry
from ..sea_states import SPECTRA, SeaState, sea_state_by_number
from ..ship_frame import LAUNCH_SIDES
from .runtime import ParamSpec, at_least, greater_than, in_range, one_of

CUSTOM_SEA = ('', 'custom')


@dataclass(frozen=True)
class SeaStateParamSpec(ParamSpec):
    """``sea_state`` takes 5 and "5" alike (issue 14 item 6): restarting a node from its
    ``ps`` line, the shell strips the quotes of ``-p sea_state:='5'`` and rcl's YAML parser
    then gives an integer. Integers become their decimal string here, before any check, so
    the node's value is always the string the rest of the code expects."""

    def coerce(self, value: Any) -> Any:
        if isinstance(value, int) and not isinstance(value, bool):
            return str(value)
        return super().coerce(value)


def _sea_state_name(value: Any) -> Optional[str]:
    if not isinstance(value, str):
        return f'must be a table number (5 or "5") or "custom", got {value!r}'
    if value.strip().lower() in CUSTOM_SEA:
        return None
    try:
        sea_state_by_number(value)
    except ValueError as error:
        return f'= {value!r}: {error}'
    return None


SEA_PARAMETERS = (
    SeaStateParamSpec('sea_state', '5', 'sea state number 1-9 of config/sea_states.yaml (5 or "5"), or "custom" '
              'to use hs_m, tp_s, wind_mean_kn, wind_std_kn', _sea_state_name),
    ParamSpec('hs_m', 3.25, 'significant wave height, m (sea_state "custom")', at_least(0.0)),
    ParamSpec('tp_s', 9.7, 'peak period, s (sea_state "custom")', greater_than(0.0)),
    ParamSpec('wind_mean_kn', 24.5, 'mean wind, kn (sea_state "custom")', at_least(0.0)),
    ParamSpec('wind_std_kn', 1.25, 'gust standard deviation, kn (sea_state "custom")', at_least(0.0)),
    ParamSpec('spectrum', 'ittc', 'ittc, jonswap or regular', one_of(SPECTRA)),
    ParamSpec('gamma', 3.3, 'JONSWAP peak enhancement', in_range(1.0, 10.0)),
)
SEA_PARAMETER_NAMES = tuple(spec.name for spec in SEA_PARAMETERS)


def sea_from_parameters(values: Dict[str, Any]) -> SeaState:
    """The sea state the parameters name (a table number or the custom numbers)."""
    raw = values['sea_state']
    name = (str(raw) if isinstance(raw, int) and not isinstance(raw, bool) else raw).strip()
    if name.lower() in CUSTOM_SEA:
        return SeaState(hs_m=values['hs_m'], tp_s=values['tp_s'], wind_mean_kn=values['wind_mean_kn'],
                        wind_std_kn=values['wind_std_kn'], spectrum=values['spectrum'],
                        gamma=values['gamma'], name=f'Hs {values["hs_m"]} m Tp {values["tp_s"]} s')
    return sea_state_by_number(name, spectrum=values['spectrum'], gamma=values['gamma'])


def launch_side_parameter() -> ParamSpec:
    """``launch_side`` (port | starboard; default config/fpso.yaml's): how the model plane (y
    outboard) maps onto REP-103 (y to port) in the messages. Read-only: a launch cannot change
    sides, and the nodes of one graph must agree (``rescue-craft-sim graph --launch-side``)."""
    return ParamSpec('launch_side', load_fpso_geometry().launch_side,
                     "the davit's side, port | starboard: REP-103 frames either way, the model plane "
                     'mirrored for starboard', one_of(LAUNCH_SIDES), read_only=True)
