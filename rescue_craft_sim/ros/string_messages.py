"""std_msgs/String messages: the launch phase and launch events (one JSON line each)."""
from __future__ import annotations

import json
import math
from typing import Mapping

import numpy as np
from std_msgs.msg import String


def string_message(text: str) -> String:
    return String(data=str(text))


def event_message(t_s: float, kind: str, detail: object) -> String:
    """A launch event as one JSON line: {"t_s", "kind", "detail"}."""
    return String(data=json.dumps({'t_s': float(t_s), 'kind': str(kind), 'detail': _jsonable(detail)}))


def _jsonable(value: object) -> object:
    if isinstance(value, (str, int, bool)) or value is None:
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return _jsonable(value.item())
    return str(value)
