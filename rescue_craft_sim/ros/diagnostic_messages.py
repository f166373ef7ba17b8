"""diagnostic_msgs (DiagnosticStatus, DiagnosticArray, KeyValue) <-> core values: levels,
advisories, limit criteria and summaries, the sea state.

``DiagnosticStatus.level`` is ``bytes`` in rclpy: levels are only ever made from the
message constants here (:data:`LEVEL_BYTES`), never from ASCII digits; reading them back
(bytes from rclpy, int from bags; an unknown level is STALE) is
:func:`rescue_craft_sim.live.message_fields.read_status` alone, for every reader.
"""
from __future__ import annotations

import math
from typing import Any, Dict, Iterable, Mapping, Optional

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.live.message_fields import ConversionError, level_code  # noqa: F401 - ConversionError re-exported
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.live.stages import LimitSummary
from rescue_craft_sim.ros.motion_messages import s_to_stamp

# Advisory / criterion levels -> DiagnosticStatus level constants (bytes in rclpy): the codes
# of decision.levels.Level, which are the message's OK / WARN / ERROR / STALE (test_nodes_conversions).
LEVEL_BYTES: Dict[str, bytes] = {level: level.status_byte for level in Level}


def level_bytes(name: str) -> bytes:
    """The DiagnosticStatus level constant for GO / CAUTION / NO-GO / STALE (or OK/WARN/ERROR):
    the byte of the core's level code (one table, message_fields.LEVEL_CODES)."""
    return bytes([level_code(name)])


def format_value(value: object) -> str:
    """A KeyValue value: floats with 6 significant digits, the rest as text."""
    if isinstance(value, (float, np.floating)):
        return f'{float(value):.6g}'
    return str(value)


def key_values(values: Mapping[str, object]) -> list:
    return [KeyValue(key=str(key), value=format_value(value)) for key, value in values.items()]


def diagnostic_status(name: str, level: str, message: str, values: Mapping[str, object],
                      hardware_id: str = '') -> DiagnosticStatus:
    """A DiagnosticStatus with ``level`` given by name (GO/CAUTION/NO-GO/STALE or OK/WARN/ERROR)."""
    return DiagnosticStatus(level=level_bytes(level), name=name, message=str(message),
                            hardware_id=hardware_id, values=key_values(values))


def diagnostic_array(t_s: float, statuses: Iterable[DiagnosticStatus]) -> DiagnosticArray:
    array = DiagnosticArray()
    array.header.stamp = s_to_stamp(t_s)
    array.status = list(statuses)
    return array


def advisory_to_status(advisory, name: str, hardware_id: str = '') -> DiagnosticStatus:
    """Core ``Advisory`` (level, reason, values, stamp_s) -> DiagnosticStatus.

    ``values`` keep the core's strings, plus ``level`` and ``stamp_s`` so a consumer that
    only reads key/values has everything.
    """
    return diagnostic_status(name, advisory.level, advisory.reason, advisory.status_values(), hardware_id)


def criterion_to_status(criterion, prefix: str) -> DiagnosticStatus:
    """Core ``CriterionStatus`` (name, level, value, threshold, margin, message) -> DiagnosticStatus."""
    values = {'value': criterion.value, 'threshold': criterion.threshold, 'margin': criterion.margin,
              'level': criterion.level}
    return diagnostic_status(f'{prefix}/{criterion.name}', criterion.level, criterion.message, values)


def limit_summary_to_array(summary: LimitSummary, name: str) -> DiagnosticArray:
    """limit_monitor's DiagnosticArray: the summary first, then one status per criterion."""
    statuses = [criterion_to_status(c, name) for c in summary.criteria]
    statuses.insert(0, diagnostic_status(name, summary.level, summary.message, summary.counters))
    return diagnostic_array(max(summary.t_s, 0.0), statuses)


def sea_state_to_status(sea: SeaState, seed: int, name: str = 'fpso_motion/sea_state'
                        ) -> DiagnosticStatus:
    """The running sea state as a DiagnosticStatus (level OK) with KeyValues of SEA_STATE_KEYS."""
    values = {'hs_m': repr(float(sea.hs_m)), 'tp_s': repr(float(sea.tp_s)),
              'gamma': repr(float(sea.gamma)), 'spectrum': sea.spectrum,
              'wind_mean_kn': repr(float(sea.wind_mean_kn)),
              'wind_std_kn': repr(float(sea.wind_std_kn)), 'seed': str(int(seed)),
              'sea_name': sea.name}
    return DiagnosticStatus(level=DiagnosticStatus.OK, name=name, message=sea.name,
                            hardware_id='', values=key_values(values))


def optional_float(text: Optional[str]) -> float:
    """A KeyValue value as float (NaN when absent or not a number)."""
    try:
        return float(text) if text is not None else math.nan
    except ValueError:
        return math.nan


def window_to_status(output: Any, name: str = 'launch_window') -> DiagnosticStatus:
    """A :class:`rescue_craft_sim.live.stages.WindowOutput` -> the ``launch_window`` message: the
    window (level of its best start, "launch now" / "wait N s" / "no window ..."), or STALE
    with its reason; values from ``output.values()``."""
    design = output.window.design if output.level != Level.STALE else ''
    return diagnostic_status(name, output.level, output.message, output.values(), design)
