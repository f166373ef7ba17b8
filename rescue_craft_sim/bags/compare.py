"""Message-for-message comparison of recorded and replayed messages, tolerant of the last digits.

The scenario bags are generated from the core, so on one machine a re-run gives them byte for
byte. On another CPU the floating-point last digits differ: NumPy picks its SIMD routines for
``sin``/``cos``/``exp`` by CPU (AVX-512 or AVX2), and numba compiles the kernels for the host
CPU. Measured between two machines of this project (an AVX-512 one that made the bags and an
AVX2 AMD EPYC): FPSO motion ≤ 2e-13 relative, craft motion and wire tension ≤ 3e-8 relative
over the whole library, sea states 2-8 (no trajectory blew up: the differences stay at the
rounding level). A byte comparison then fails on a correct model.

So the checks compare decoded messages: every non-float field exactly (stamps, frame ids,
names, levels, counts), floats with ``|a - b| <= rtol * max(|a|, |b|) + atol``, and strings
that hold numbers or JSON (diagnostic values, launch events) by their numbers. The defaults
(1e-6 relative) are 30 times the cross-machine differences measured, and far below anything a
model change moves (a changed parameter moves peaks by per cent). Pure (rosbags' typestore).
"""
from __future__ import annotations

import json
import math
from typing import Any, Iterable, List, Optional, Sequence

import numpy as np

from rescue_craft_sim.bags.reader import jazzy_typestore

RTOL = 1e-6
ATOL = 1e-9


def _close(a: float, b: float, rtol: float, atol: float) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= rtol * max(abs(a), abs(b)) + atol


def _parsed(text: str) -> Any:
    """A string's numbers: JSON (events) or a plain number (diagnostic values); else None."""
    try:
        return json.loads(text)
    except ValueError:
        return None


def difference(a: Any, b: Any, rtol: float = RTOL, atol: float = ATOL, where: str = '') -> Optional[str]:
    """Where two decoded values differ (beyond the tolerance for numbers), or None."""
    if isinstance(a, bool) or isinstance(b, bool):
        return None if a == b else f'{where}: {a!r} != {b!r}'
    if isinstance(a, float) or isinstance(b, float):
        if isinstance(a, (int, float)) and isinstance(b, (int, float)) and _close(float(a), float(b), rtol, atol):
            return None
        return f'{where}: {a!r} != {b!r}'
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        x, y = np.asarray(a), np.asarray(b)
        if x.shape != y.shape:
            return f'{where}: shape {x.shape} != {y.shape}'
        if x.dtype.kind == 'f' or y.dtype.kind == 'f':
            ok = np.isclose(x, y, rtol=rtol, atol=atol, equal_nan=True)
            if not bool(np.all(ok)):
                i = int(np.flatnonzero(~ok.ravel())[0])
                return f'{where}[{i}]: {x.ravel()[i]!r} != {y.ravel()[i]!r}'
            return None
        return None if np.array_equal(x, y) else f'{where}: arrays differ'
    if isinstance(a, str) and isinstance(b, str):
        if a == b:
            return None
        pa, pb = _parsed(a), _parsed(b)
        if pa is not None and pb is not None and not (isinstance(pa, str) or isinstance(pb, str)):
            return difference(pa, pb, rtol, atol, where)
        return f'{where}: {a!r} != {b!r}'
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            return f'{where}: keys {sorted(a)} != {sorted(b)}'
        for key in a:
            found = difference(a[key], b[key], rtol, atol, f'{where}.{key}')
            if found:
                return found
        return None
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        if len(a) != len(b):
            return f'{where}: {len(a)} items != {len(b)}'
        for i, (x, y) in enumerate(zip(a, b)):
            found = difference(x, y, rtol, atol, f'{where}[{i}]')
            if found:
                return found
        return None
    if hasattr(a, '__dataclass_fields__') and type(a) is type(b):
        for name in a.__dataclass_fields__:
            found = difference(getattr(a, name), getattr(b, name), rtol, atol, f'{where}.{name}')
            if found:
                return found
        return None
    return None if a == b else f'{where}: {a!r} != {b!r}'


def first_difference(recorded: Sequence[bytes], replayed: Sequence[bytes], type_name: str,
                     rtol: float = RTOL, atol: float = ATOL) -> Optional[str]:
    """The first message (index and field) where two CDR message lists of ``type_name`` differ
    beyond the tolerance, or None when they match message for message."""
    if len(recorded) != len(replayed):
        return f'{len(recorded)} messages recorded, {len(replayed)} replayed'
    typestore = jazzy_typestore()
    for i, (x, y) in enumerate(zip(recorded, replayed)):
        if x == y:
            continue
        found = difference(typestore.deserialize_cdr(x, type_name), typestore.deserialize_cdr(y, type_name),
                           rtol, atol, f'message {i}')
        if found:
            return found
    return None


def differing_topics(pairs: Iterable[tuple]) -> List[str]:
    """Names of the ``(topic, type_name, recorded, replayed)`` entries that differ, with where."""
    problems = []
    for topic, type_name, recorded, replayed in pairs:
        found = first_difference(recorded, replayed, type_name)
        if found:
            problems.append(f'{topic}: {found}')
    return problems
