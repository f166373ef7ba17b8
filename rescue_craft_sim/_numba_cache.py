"""Point numba's on-disk cache at a folder named by a hash of the compiled sources.

numba's own cache only notices changes to the file that defines a function, not to the
functions it calls in other files (the integrator inlines the equations and forces), so an
edit could silently run stale machine code. Keying the folder by the sources of every
module with compiled code makes any edit compile afresh. Import this before any module
that defines ``@njit`` functions.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba

_PACKAGE = Path(__file__).resolve().parent
_COMPILED_SOURCES = ('dynamics/layout.py', 'dynamics/forces.py',
                     'dynamics/equations.py', 'dynamics/integrator.py')


def _cache_dir() -> Path:
    digest = hashlib.sha256()
    for name in _COMPILED_SOURCES:
        digest.update((_PACKAGE / name).read_bytes())
    base = Path(os.environ.get('XDG_CACHE_HOME', Path.home() / '.cache'))
    return base / 'rescue_craft_sim' / f'numba-{numba.__version__}-{digest.hexdigest()[:16]}'


if 'NUMBA_CACHE_DIR' not in os.environ:
    numba.config.CACHE_DIR = str(_cache_dir())  # type: ignore[attr-defined]  # set at run time by numba
