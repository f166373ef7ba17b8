"""Every override path goes through the one schema, and the pure core stays pure.

- CLI ``--advisor`` / ``--set``, YAML files and the harness's params file reject a bad
  key, type or range with one line naming it and exit status 2.
- The pure core imports neither rclpy nor a message package, at any indentation or lazily.

(That the nodes and the harness run one set of rules is tested trace by trace:
test/test_advisor_trace.py, test_window_trace.py, test_monitor_trace.py.)
"""
from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / 'rescue_craft_sim'
MESSAGE_PACKAGES = ('rclpy', 'builtin_interfaces', 'std_msgs', 'geometry_msgs', 'nav_msgs', 'sensor_msgs',
                    'diagnostic_msgs', 'visualization_msgs', 'std_srvs', 'rcl_interfaces', 'rosgraph_msgs')


# ----------------------------------------------------------------------------- override paths

def cli(*args, env=None):
    return subprocess.run([sys.executable, '-m', 'rescue_craft_sim.cli', *args], text=True, capture_output=True,
                          timeout=300, env=env)


@pytest.mark.parametrize('option, named', [
    (['--advisor', 'n_rnus=30'], "'n_rnus'"), (['--advisor', 'n_runs=-5'], 'n_runs'),
    (['--advisor', 'n_runs=2.5'], 'n_runs'), (['--advisor', 'stale_after_s=3600'], 'stale_after_s'),
    (['--set', 'winch.payout_speed_m_s=abc'], 'payout_speed_m_s'), (['--set', 'winch.nosuch=1'], "'nosuch'")])
def test_cli_overrides_are_rejected_with_one_line_and_status_2(option, named):
    result = cli('replay', '--offline', str(REPO / 'bags' / 'ss2_concept'), *option)
    assert result.returncode == 2, result.stdout + result.stderr
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and named in lines[0], result.stderr


def test_a_yaml_typo_names_the_file_and_the_key(tmp_path):
    config = tmp_path / 'config'
    shutil.copytree(REPO / 'config', config)
    advisor = config / 'advisor.yaml'
    advisor.write_text(advisor.read_text().replace('stale_after_s:', 'stale_afer_s:'))
    env = dict(os.environ, RESCUE_CRAFT_SIM_CONFIG=str(config))
    result = cli('replay', '--offline', str(REPO / 'bags' / 'ss2_concept'), env=env)
    assert result.returncode == 2
    assert str(advisor) in result.stderr and "'stale_afer_s'" in result.stderr
    advisor.write_text(advisor.read_text().replace('stale_afer_s: 1.8', 'stale_after_s: 3600'))
    result = cli('replay', '--offline', str(REPO / 'bags' / 'ss2_concept'), env=env)
    assert result.returncode == 2 and 'stale_after_s' in result.stderr and '<= 2 s' in result.stderr


# ----------------------------------------------------------------------------- the pure core

def _imports(tree: ast.AST):
    """Every imported module name in ``tree``: at any depth (functions, try, if), absolute or
    relative, and ``importlib.import_module('x')`` / ``__import__('x')`` with a literal."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name, 0
        elif isinstance(node, ast.ImportFrom):
            yield node.lineno, node.module or '', node.level
        elif isinstance(node, ast.Call):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, 'id', '')
            if name in ('import_module', '__import__') and node.args and isinstance(node.args[0], ast.Constant) \
                    and isinstance(node.args[0].value, str):
                yield node.lineno, node.args[0].value, 0


def core_offenders(root: Path):
    offenders = []
    for path in sorted(root.rglob('*.py')):
        relative = path.relative_to(root)
        if relative.parts[0] == 'ros':
            continue
        for lineno, module, level in _imports(ast.parse(path.read_text(encoding='utf-8'))):
            top = module.split('.')[0]
            into_nodes = (level > 0 and (module == 'ros' or module.startswith('ros.'))) or \
                module.startswith('rescue_craft_sim.ros')
            if top in MESSAGE_PACKAGES or module.endswith('.msg') or module.endswith('.srv') or into_nodes:
                offenders.append(f'{relative}:{lineno}: {module}')
    return offenders


ALLOWED = {
    # commands that must talk to ROS import their node wrapper inside run() (ARCHITECTURE.md)
    'cli/commands/replay.py: rescue_craft_sim.ros.bag_player',
    'cli/commands/record.py: rescue_craft_sim.ros.nodes.bag_recorder',
    # graph runs each node's own start-up check of its parameters before it starts any process
    'cli/commands/graph.py: rescue_craft_sim.ros.runtime',
}


def test_the_pure_core_imports_no_rclpy_and_no_message_package_even_lazily():
    offenders = [o for o in core_offenders(PACKAGE)
                 if f'{o.split(":")[0]}:{o.split(":", 2)[2]}' not in ALLOWED]
    assert offenders == [], offenders


def test_the_core_check_catches_indented_and_lazy_imports(tmp_path):
    (tmp_path / 'ros').mkdir()
    (tmp_path / 'ros' / 'ok.py').write_text('import rclpy\n')
    (tmp_path / 'lazy.py').write_text('def f():\n    if True:\n        from std_msgs.msg import String\n')
    (tmp_path / 'dynamic.py').write_text('import importlib\nm = importlib.import_module("rclpy.node")\n')
    (tmp_path / 'relative.py').write_text('def g():\n    from .ros import conversions\n')
    found = core_offenders(tmp_path)
    assert [o.split(':')[0] for o in found] == ['dynamic.py', 'lazy.py', 'relative.py'], found
