"""Parameters shared by several nodes: the sea state (fpso_motion, launch_advisor, ...) and the
davit's side (every node that publishes or reads FPSO or craft motion)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional

from rescue_craft_sim.settings.config_io import from_mapping
from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
from rescue_craft_sim.sea.sea_states import SeaState, is_custom_sea, sea_state_by_number
from rescue_craft_sim.sea.waves import WaveSettings, load_wave_settings
from rescue_craft_sim.vessel.ship_frame import LAUNCH_SIDES
from rescue_craft_sim.live.sea_input import (CUSTOM_SEA, CUSTOM_SEA_KEYS, DIRECTION_PARAMETER_NAMES,
                                             SEA_PARAMETER_NAMES, direction_overrides, sea_from_parameters)
from rescue_craft_sim.ros.runtime import ParamSpec, one_of, specs_from_schema


@dataclass(frozen=True)
class SeaStateParamSpec(ParamSpec):
    """``sea_state`` takes 5 and "5" alike: restarting a node from its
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
    if is_custom_sea(value):
        return None
    try:
        sea_state_by_number(value)
    except ValueError as error:
        return f'= {value!r}: {error}'
    return None


_CUSTOM_DEFAULT = SeaState(hs_m=3.25, tp_s=9.7, wind_mean_kn=24.5, wind_std_kn=1.25)   # sea state 5's numbers
SEA_PARAMETERS = (
    SeaStateParamSpec('sea_state', '5', 'sea state number 1-9 of config/sea_states.yaml (5 or "5"), or "custom" '
              'to use hs_m, tp_s, wind_mean_kn, wind_std_kn', _sea_state_name),
    # the ranges of a sea state are SeaState's own (the command line and the table use them too)
    *(spec for spec in specs_from_schema(SeaState, _CUSTOM_DEFAULT, 'sea state') if spec.name in CUSTOM_SEA_KEYS),
)
assert set(SEA_PARAMETER_NAMES) == {spec.name for spec in SEA_PARAMETERS}, 'live.sea_input names them all'
__all__ = ['SEA_PARAMETERS', 'SEA_PARAMETER_NAMES', 'sea_from_parameters', 'launch_side_parameter', 'CUSTOM_SEA',
           'DIRECTION_PARAMETERS', 'DIRECTION_PARAMETER_NAMES', 'direction_overrides', 'wave_settings_from_parameters']


DIRECTION_PARAMETERS = tuple(spec for spec in specs_from_schema(WaveSettings, load_wave_settings(), 'config/waves.yaml')
                             if spec.name in DIRECTION_PARAMETER_NAMES)
"""The sea's directions (MODEL.md §12) as node parameters: the waves settings of these names."""


def wave_settings_from_parameters(values: Dict[str, Any]) -> WaveSettings:
    """config/waves.yaml's settings with the direction parameters' values (checked by the schema)."""
    return from_mapping(WaveSettings, direction_overrides(values)['waves'], 'direction parameters', partial=True,
                        base=load_wave_settings())


def launch_side_parameter() -> ParamSpec:
    """``launch_side`` (port | starboard; default config/fpso.yaml's): how the model plane (y
    outboard) maps onto REP-103 (y to port) in the messages. Read-only: a launch cannot change
    sides, and the nodes of one graph must agree (``rescue-craft-sim graph --launch-side``)."""
    return ParamSpec('launch_side', load_fpso_geometry().launch_side,
                     "the davit's side, port | starboard: REP-103 frames either way, the model plane "
                     'mirrored for starboard', one_of(LAUNCH_SIDES), read_only=True)
