"""An import inside a function is there for start-up time only, and says so.

A function-level import must not hide an import cycle (test/test_import_layers.py: the
acyclic contract reads lazy imports too); the ones that keep a command or a node start
light (numpy, numba, scipy.interpolate, rclpy, rosbags, matplotlib, distributed ...) carry a
one-line comment saying why: on the import's own line, or on the line above the block of
imports it starts. ``python test/test_lazy_imports.py`` lists them all.
"""
from __future__ import annotations

import ast
import sys
from pathlib import Path
from typing import Iterator, List, Tuple

PACKAGE = Path(__file__).resolve().parents[1] / 'rescue_craft_sim'
# Modules whose function-level imports are not yet commented (their owners' next change):
# the imports are listed, and a new one in any other module must say why.
NOT_YET = ('bags/replay_harness.py', 'live/', 'decision/', 'settings/', 'vessel/', 'craft/dynamics/',
           'ros/nodes/')

Import = Tuple[Path, int]   # (file, line)


def function_level_imports(path: Path) -> Iterator[Tuple[ast.stmt, bool]]:
    """Every import statement inside a function of ``path``, with whether the statement just
    before it (in the same body) is also an import, i.e. it continues a block."""
    tree = ast.parse(path.read_text(encoding='utf-8'))
    for node in ast.walk(tree):
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        bodies = [getattr(n, field) for n in ast.walk(node) for field in ('body', 'orelse', 'finalbody', 'handlers')
                  if isinstance(getattr(n, field, None), list)]
        seen = set()
        for body in bodies:
            previous = None
            for statement in body:
                if isinstance(statement, (ast.Import, ast.ImportFrom)) and id(statement) not in seen:
                    seen.add(id(statement))
                    yield statement, isinstance(previous, (ast.Import, ast.ImportFrom))
                previous = statement


def uncommented(path: Path) -> List[int]:
    lines = path.read_text(encoding='utf-8').splitlines()
    missing = []
    for statement, continues_block in function_level_imports(path):
        own_line = lines[statement.lineno - 1]
        above = lines[statement.lineno - 2].strip() if statement.lineno > 1 else ''
        if '#' in own_line or above.startswith('#') or continues_block:
            continue
        missing.append(statement.lineno)
    return sorted(missing)


def modules() -> Iterator[Path]:
    for path in sorted(PACKAGE.rglob('*.py')):
        if '__pycache__' not in path.parts:
            yield path


def test_every_function_level_import_says_why():
    missing = [f'{path.relative_to(PACKAGE)}:{line}'
               for path in modules() if not str(path.relative_to(PACKAGE)).startswith(NOT_YET)
               for line in uncommented(path)]
    assert not missing, ('function-level imports without a one-line why (start-up time is the only '
                         'reason to import in a function): ' + ', '.join(missing))


def test_the_check_sees_an_uncommented_lazy_import(tmp_path):
    module = tmp_path / 'lazy.py'
    module.write_text('def f():\n    import json\n    return json\n\n'
                      'def g():\n    # lazy: numpy only when g runs\n    import numpy\n    import math\n'
                      '    return numpy, math\n\n'
                      'def h():\n    import os  # why, on its own line\n    return os\n', encoding='utf-8')
    assert uncommented(module) == [2]


if __name__ == '__main__':
    total = 0
    for path in modules():
        for statement, _ in function_level_imports(path):
            total += 1
            print(f'{path.relative_to(PACKAGE.parent)}:{statement.lineno}: {ast.unparse(statement)}')
    print(f'{total} function-level imports', file=sys.stderr)
