"""The package's layers (ARCHITECTURE.md "Shape"): each folder imports only the folders below it.

The contract is ``.importlinter`` at the checkout's root: the layers from ``cli`` and ``ros``
down to ``settings`` (no import upwards, so no cycle between folders; every top-level module
belongs to a folder), node executables that do not import one another, no cycle inside a
folder either (between sibling modules or sub-folders, at every depth: the statics or the timed
entry importing the simulation that imports them, say), and the warm worker's client importing
nothing of the command line that imports it (``cli/worker_server`` hands the server the command
line's ``main``; a module importing its own package is no sibling cycle). import-linter
reads every import statement, also one inside a function; ``importlib.import_module`` strings
are test/test_override_paths.py's business (it also keeps rclpy inside ``ros/``).

The checker runs in a fresh interpreter with the tree under test first on ``sys.path``, so it
reads this checkout (not the package the venv has installed) or a copy of it.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGE = 'rescue_craft_sim'
LINT = ('import sys\n'
        'from importlinter.cli import lint_imports\n'
        'sys.exit(lint_imports(config_filename=".importlinter", no_cache=True, no_logo=True))\n')


def lint(root: Path) -> subprocess.CompletedProcess:
    """import-linter on the package under ``root`` with ``root``'s .importlinter."""
    # the tree under test first; an existing PYTHONPATH stays behind it
    path = os.pathsep.join(filter(None, (str(root), os.environ.get('PYTHONPATH', ''))))
    env = dict(os.environ, PYTHONPATH=path, COLUMNS='200')
    return subprocess.run([sys.executable, '-c', LINT], cwd=root, env=env, capture_output=True, text=True,
                          timeout=300)


def report(result: subprocess.CompletedProcess) -> str:
    """The checker's report with its line wrapping undone."""
    return ' '.join(result.stdout.split())


def test_the_package_keeps_its_layers():
    result = lint(REPO)
    assert result.returncode == 0, result.stdout + result.stderr
    assert 'Contracts: 4 kept, 0 broken.' in report(result), result.stdout


@pytest.fixture
def copy(tmp_path: Path) -> Path:
    """A copy of the package and its contract, to break on purpose."""
    shutil.copytree(REPO / PACKAGE, tmp_path / PACKAGE, ignore=shutil.ignore_patterns('__pycache__'))
    shutil.copy2(REPO / '.importlinter', tmp_path / '.importlinter')
    return tmp_path


def add(path: Path, code: str) -> None:
    path.write_text(path.read_text(encoding='utf-8') + '\n' + code, encoding='utf-8')


@pytest.mark.parametrize('module, code, broken', [
    # settings is the bottom layer: importing the command line from it is upwards
    ('settings/config_io.py', 'from rescue_craft_sim.cli import main as _main\n',
     'rescue_craft_sim.settings.config_io -> rescue_craft_sim.cli'),
    # lazy, one layer up: sea/ must not reach for the craft even inside a function
    ('sea/waves.py', 'def _lazy():\n    from rescue_craft_sim.craft import simulation\n    return simulation\n',
     'rescue_craft_sim.sea.waves -> rescue_craft_sim.craft.simulation'),
    # the pure core importing the ROS layer
    ('decision/advisory.py', 'import rescue_craft_sim.ros.qos\n',
     'rescue_craft_sim.decision.advisory -> rescue_craft_sim.ros.qos'),
    # one node executable importing another
    ('ros/nodes/limit_monitor.py', 'from rescue_craft_sim.ros.nodes import fpso_motion as _other\n',
     'rescue_craft_sim.ros.nodes.limit_monitor -> rescue_craft_sim.ros.nodes.fpso_motion'),
    # the worker reaching back for the command line it serves (one folder, so no layer sees it)
    ('cli/warm_worker.py', 'def _lazy():\n    from rescue_craft_sim import cli\n    return cli.main\n',
     'rescue_craft_sim.cli.warm_worker -> rescue_craft_sim.cli'),
    ('cli/warm_worker.py', 'def _lazy():\n    from rescue_craft_sim.cli.commands import options\n    return options\n',
     'rescue_craft_sim.cli.warm_worker -> rescue_craft_sim.cli.commands.options'),
    ('cli/warm_worker.py',
     'def _lazy():\n    from rescue_craft_sim.cli import worker_server\n    return worker_server\n',
     'rescue_craft_sim.cli.warm_worker -> rescue_craft_sim.cli.worker_server'),
    # a cycle inside one folder: the statics or the timed entry reaching back for the
    # simulation that imports them (the report names the two siblings)
    ('craft/dynamics/statics.py',
     'def _lazy():\n    from rescue_craft_sim.craft import simulation\n    return simulation\n',
     'No cycles are allowed in rescue_craft_sim.craft. It could be made acyclic by removing 1 dependency: '
     '- .dynamics -> .simulation'),
    ('craft/timed_entry.py', 'def _lazy():\n    from rescue_craft_sim.craft.simulation import simulate_launch\n'
     '    return simulate_launch\n',
     'No cycles are allowed in rescue_craft_sim.craft. It could be made acyclic by removing 1 dependency: '
     '- .timed_entry -> .simulation'),
    # two modules of one folder importing each other, one of them inside a function
    ('windows/wave_prediction.py', 'def _lazy():\n    from rescue_craft_sim.windows import launch_window\n'
     '    return launch_window\n',
     'No cycles are allowed in rescue_craft_sim.windows. It could be made acyclic by removing 1 dependency: '
     '- .wave_prediction -> .launch_window'),
])
def test_an_inverted_import_breaks_the_contract(copy, module, code, broken):
    add(copy / PACKAGE / module, code)
    result = lint(copy)
    assert result.returncode == 1, result.stdout + result.stderr
    assert 'BROKEN' in result.stdout and broken in report(result), result.stdout


def test_a_module_outside_every_layer_breaks_the_contract(copy):
    (copy / PACKAGE / 'stray.py').write_text('"""Belongs to no folder."""\n', encoding='utf-8')
    result = lint(copy)
    assert result.returncode == 1, result.stdout + result.stderr
    assert 'rescue_craft_sim.stray' in report(result), result.stdout
