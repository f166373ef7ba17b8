"""Types and lint of the package, as the README's test command runs them (issue 10).

``mypy`` (configuration: setup.cfg [mypy]) and ``ruff check`` (ruff.toml) on
``rescue_craft_sim/`` must report nothing. Both are pinned in requirements.txt and
constraints.txt and installed by scripts/bootstrap.sh; by hand:

    .venv/bin/mypy && .venv/bin/ruff check rescue_craft_sim
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def tool(name: str) -> str:
    found = BIN / name if (BIN / name).exists() else shutil.which(name)
    if not found:
        pytest.skip(f'{name} is not installed (scripts/bootstrap.sh installs it)')
    return str(found)


def test_mypy_reports_no_error():
    result = subprocess.run([tool('mypy'), '--no-error-summary'], cwd=REPO, text=True, capture_output=True,
                            timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr


def test_ruff_reports_nothing():
    result = subprocess.run([tool('ruff'), 'check', '--output-format', 'concise', 'rescue_craft_sim'], cwd=REPO,
                            text=True, capture_output=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
