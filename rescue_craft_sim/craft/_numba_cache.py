"""Point numba's on-disk cache at a folder named by a hash of the compiled sources.

:mod:`.kernel_cache` names the folder (and says why a hash of every compiled source) without
importing numba. Import this before any module that defines ``@njit`` functions.
"""
from __future__ import annotations

import os

import numba

from rescue_craft_sim.craft.kernel_cache import package_cache_dir

if 'NUMBA_CACHE_DIR' not in os.environ:
    numba.config.CACHE_DIR = str(package_cache_dir())  # type: ignore[attr-defined]  # set at run time by numba
