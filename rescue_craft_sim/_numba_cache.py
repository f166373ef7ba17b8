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


def kernel_cache_folder() -> Path:
    """The folder numba writes the compiled dynamics kernels to (under ``CACHE_DIR``, one
    sub-folder per source folder: numba's own naming, so another checkout does not count)."""
    source = str(_PACKAGE / 'dynamics' / 'integrator.py')
    root = Path(numba.config.CACHE_DIR)  # type: ignore[attr-defined]
    try:
        from numba.core.caching import _CacheLocator
        return root / _CacheLocator.get_suitable_cache_subpath(source)
    except (ImportError, AttributeError):  # a numba without that helper: its naming, by hand
        folder = os.path.dirname(source)
        return root / f'{os.path.basename(folder)}_{hashlib.sha1(folder.encode()).hexdigest()}'


def kernel_cache_empty() -> bool:
    """True when no dynamics kernel is compiled for these sources yet: the next launch
    compiles them (a one-off ~20 s on this 2-core machine), so a command can say so first."""
    if numba.config.DISABLE_JIT:  # type: ignore[attr-defined]  # nothing is compiled at all
        return False
    return not any(kernel_cache_folder().glob('integrator.*.nbi'))
