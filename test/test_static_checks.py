"""Types and lint of the package, as the README's test command runs them.

``mypy`` (configuration: setup.cfg [mypy]; strict on the core layers settings/ sea/ vessel/
craft/ decision/, the numba kernels in craft/dynamics excepted) and ``ruff check`` (ruff.toml:
pyflakes, pycodestyle and McCabe complexity) on ``rescue_craft_sim/``, ``test/`` and
``scripts/`` must report nothing. Both are pinned in requirements.txt and constraints.txt and
installed by scripts/bootstrap.sh, which the test command (scripts/run_tests.sh, CI's
.ci/run) runs first: in CI a missing tool fails these tests, elsewhere it skips them. By hand:

    .venv/bin/mypy && .venv/bin/ruff check rescue_craft_sim test scripts
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
RUFF_PATHS = ('rescue_craft_sim', 'test', 'scripts')


def tool(name: str) -> str:
    found = BIN / name if (BIN / name).exists() else shutil.which(name)
    if not found:
        message = f'{name} is not installed (scripts/bootstrap.sh installs it from requirements.txt)'
        if os.environ.get('CI'):
            pytest.fail(message)   # CI's test command bootstraps first: a missing tool is a broken set-up
        pytest.skip(message)
    return str(found)


def test_mypy_reports_no_error():
    result = subprocess.run([tool('mypy'), '--no-error-summary'], cwd=REPO, text=True, capture_output=True,
                            timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr


def test_ruff_reports_nothing():
    result = subprocess.run([tool('ruff'), 'check', '--output-format', 'concise', *RUFF_PATHS], cwd=REPO,
                            text=True, capture_output=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
