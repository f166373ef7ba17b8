"""The sea state a node's parameters name (pure core; the parameter specs are in ros/sea_parameters).

``sea_state`` is a table number of config/sea_states.yaml, or "custom" (or empty) for the
numbers ``hs_m``, ``tp_s``, ``wind_mean_kn``, ``wind_std_kn``; ``spectrum`` and ``gamma``
apply to both. The nodes and the replay harness read a node's sea the same way here.
"""
from __future__ import annotations

from typing import Any, Dict, Mapping

from rescue_craft_sim.sea.sea_states import CUSTOM_SEA_NAMES, SeaState, is_custom_sea, sea_state_by_number
from rescue_craft_sim.vessel.ship_frame import relative_direction_deg

CUSTOM_SEA = CUSTOM_SEA_NAMES
CUSTOM_SEA_KEYS = ('hs_m', 'tp_s', 'wind_mean_kn', 'wind_std_kn', 'spectrum', 'gamma')
SEA_PARAMETER_NAMES = ('sea_state',) + CUSTOM_SEA_KEYS
"""Every parameter that names the sea state; a change of any of them asks for a new prediction."""


def sea_from_parameters(values: Mapping[str, Any]) -> SeaState:
    """The sea state the parameters name (a table number or the custom numbers)."""
    raw = values['sea_state']
    name = (str(raw) if isinstance(raw, int) and not isinstance(raw, bool) else raw).strip()
    if is_custom_sea(name):
        return SeaState(hs_m=values['hs_m'], tp_s=values['tp_s'], wind_mean_kn=values['wind_mean_kn'],
                        wind_std_kn=values['wind_std_kn'], spectrum=values['spectrum'],
                        gamma=values['gamma'], name=f'Hs {values["hs_m"]} m Tp {values["tp_s"]} s')
    return sea_state_by_number(name, spectrum=values['spectrum'], gamma=values['gamma'])


DIRECTION_PARAMETER_NAMES = ('direction_deg', 'spreading_n', 'swell_hs_m', 'swell_tp_s', 'swell_direction_deg',
                             'swell_spreading_n', 'wind_direction_deg', 'near_field')
"""The sea's directions (MODEL.md §12): the waves settings of these names, the CLI's --wave-dir ...;
a change of any of them makes a new launch model (and asks for a new prediction)."""


DIRECTION_REFERENCES = ('bow', 'north')
"""What fpso_motion's direction parameters are measured from: ``bow`` (relative, the model's
own: a new heading turns the sea with the ship) or ``north`` (true, where each system comes
from: a new heading turns the ship in a fixed sea, the relative directions change)."""
ANGLE_PARAMETER_NAMES = ('direction_deg', 'swell_direction_deg', 'wind_direction_deg')


def relative_to_bow(values: Mapping[str, Any], heading_deg: float, launch_side: str) -> Dict[str, Any]:
    """``values`` with its true directions (deg from north, where each system comes from) made
    relative to the bow of a ship on ``heading_deg`` with its davit on ``launch_side``
    (:func:`~rescue_craft_sim.vessel.ship_frame.relative_direction_deg`); a wind direction of
    None (the wind sea's) stays None."""
    relative = dict(values)
    for name in ANGLE_PARAMETER_NAMES:
        if relative.get(name) is not None:
            relative[name] = relative_direction_deg(float(relative[name]), heading_deg, launch_side)
    return relative


def direction_overrides(values: Mapping[str, Any]) -> Dict[str, Dict[str, Any]]:
    """The direction parameters as launch-config overrides (``{'waves': {...}}``)."""
    return {'waves': {name: values[name] for name in DIRECTION_PARAMETER_NAMES}}
