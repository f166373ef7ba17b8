"""Reproducible random streams.

One integer seed names a scenario. Independent streams for the waves and the wind gusts
are spawned from it with :class:`numpy.random.SeedSequence`, so adding wind draws never
changes the wave realisation, and PCG64 gives the same numbers on every machine.
"""
from __future__ import annotations

from typing import Dict

import numpy as np

# New streams go at the end: a child's draws depend on its index only, so the earlier
# streams (and every realisation made from them) stay as they were.
STREAMS = ('waves', 'wind', 'resynthesis', 'wave_directions', 'swell', 'swell_directions')
MAX_SEED = 2 ** 63 - 1
"""Largest seed: a node's ``seed`` parameter is an int64, so a seed travels through ROS only up to it."""


def rng_streams(seed: int) -> Dict[str, np.random.Generator]:
    """Generators for each named stream of scenario ``seed`` (a non-negative integer)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f'seed must be a non-negative integer, got {seed!r}')
    children = np.random.SeedSequence(int(seed)).spawn(len(STREAMS))
    return {name: np.random.Generator(np.random.PCG64(child))
            for name, child in zip(STREAMS, children)}
