"""Where numba caches the compiled dynamics kernels, known without importing numba.

The folder is named by a hash of the compiled sources: numba's own cache only notices
changes to the file that defines a function, not to the functions it calls in other files
(the integrator inlines the equations and forces), so an edit could silently run stale
machine code; keying the folder by the sources of every module with compiled code makes any
edit compile afresh. :mod:`._numba_cache` points numba at it. This module imports no numba
(~0.6 s with its initialisation), so the command line can tell whether the kernels must be
compiled first (a one-off ~20 s) before it loads anything heavy.
"""
from __future__ import annotations

import hashlib
import os
import sys
from importlib import metadata
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
COMPILED_SOURCES = ('dynamics/layout.py', 'dynamics/forces.py',
                    'dynamics/equations.py', 'dynamics/integrator.py')
"""Every module with compiled code, relative to craft/ (the cache key)."""
KERNEL_SOURCE = _PACKAGE / 'dynamics' / 'integrator.py'
"""The module of the launch kernels (its cache index files tell whether they are compiled)."""


def package_cache_dir() -> Path:
    """``$XDG_CACHE_HOME`` (or ``~/.cache``) ``/rescue_craft_sim/numba-<version>-<sources hash>``."""
    digest = hashlib.sha256()
    for name in COMPILED_SOURCES:
        digest.update((_PACKAGE / name).read_bytes())
    base = Path(os.environ.get('XDG_CACHE_HOME', Path.home() / '.cache'))
    return base / 'rescue_craft_sim' / f'numba-{metadata.version("numba")}-{digest.hexdigest()[:16]}'


def numba_cache_dir() -> Path:
    """numba's ``CACHE_DIR`` in this process: ``$NUMBA_CACHE_DIR`` if set, else :func:`package_cache_dir`."""
    return Path(os.environ['NUMBA_CACHE_DIR']) if os.environ.get('NUMBA_CACHE_DIR') else package_cache_dir()


def kernel_cache_folder() -> Path:
    """The folder numba writes the launch kernels to: under ``CACHE_DIR`` one sub-folder per
    source folder, ``<folder name>_<sha1 of its absolute path>`` (numba's own naming, checked
    against numba by a test), so another checkout's kernels do not count."""
    folder = os.path.dirname(os.path.abspath(KERNEL_SOURCE))
    return numba_cache_dir() / f'{os.path.basename(folder)}_{hashlib.sha1(folder.encode()).hexdigest()}'


COMPILING_NOTICE = 'compiling numerical kernels (one-off, ~20 s)'
"""What a command prints on stderr before the kernels are compiled (so the pause is not taken for a hang)."""


def announce_compilation(command: str) -> None:
    """One line on stderr, ``rescue-craft-sim COMMAND: compiling ...``, when the kernels are not
    compiled yet. A command calls it once its input is checked, just before the kernels run, so
    a refused input stays one line."""
    if kernel_cache_empty():
        print(f'rescue-craft-sim {command}: {COMPILING_NOTICE}', file=sys.stderr, flush=True)


def kernel_cache_empty() -> bool:
    """True when no launch kernel is compiled for these sources yet: the next launch compiles
    them (a one-off ~20 s on this 2-core machine), so a command can say so first."""
    if os.environ.get('NUMBA_DISABLE_JIT', '0') not in ('', '0'):   # nothing is compiled at all
        return False
    return not any(kernel_cache_folder().glob(f'{KERNEL_SOURCE.stem}.*.nbi'))
