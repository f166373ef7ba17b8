"""One set of rules: the harness and the live node run the same publication policy, and every
override path goes through the one schema (issue 10).

- Patching :class:`rescue_craft_sim.stages.AdvisoryPublication` changes what the offline
  harness publishes *and* what a live ``LaunchAdvisorNode`` publishes (in this process,
  ROS_DOMAIN_ID 91): neither has a copy of the rule.
- CLI ``--advisor`` / ``--set``, YAML files and the harness's params file reject a bad
  key, type or range with one line naming it and exit status 2.
- The pure core imports neither rclpy nor a message package, at any indentation or lazily.
"""
from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from launch_fakes import benign
from rescue_craft_sim import stages
from rescue_craft_sim.advisory import Advisory
from rescue_craft_sim.replay_harness import HarnessOptions, StreamMessage, run_harness

REPO = Path(__file__).resolve().parents[1]
PACKAGE = REPO / 'rescue_craft_sim'
sys.path.insert(0, str(REPO / 'scripts'))
import record_scenarios  # noqa: E402

PATCHED = 'STALE: patched placeholder (test_one_set_of_rules)'
MESSAGE_PACKAGES = ('rclpy', 'builtin_interfaces', 'std_msgs', 'geometry_msgs', 'nav_msgs', 'sensor_msgs',
                    'diagnostic_msgs', 'visualization_msgs', 'std_srvs', 'rcl_interfaces', 'rosgraph_msgs')


def fake_ensemble(config, sea, seeds, **_kwargs):
    return [benign(seed, splash_accel_z_up_max_g=0.05, design=config.design) for seed in seeds]


@pytest.fixture
def patched_policy(monkeypatch):
    original = stages.AdvisoryPublication.check

    def check(self, stale, placeholder):
        def patched() -> Advisory:
            advisory = placeholder()
            return Advisory(advisory.level, PATCHED, advisory.values, advisory.stamp_s)
        return original(self, stale, patched)
    monkeypatch.setattr(stages.AdvisoryPublication, 'check', check)


def tiny_stream():
    scenario = record_scenarios.Scenario(sea_state='4', design='conventional', seed=7, duration_s=4.0, rate_hz=10.0)
    return [StreamMessage(t, ns, m) for t, ns, m in record_scenarios.motion_messages(scenario)]


def test_the_harness_runs_the_shared_publication_policy(patched_policy):
    result = run_harness(tiny_stream(), HarnessOptions(schedule='timer', simulate=fake_ensemble,
                                                       advisor_overrides={'n_runs': 5}), end_s=5.0)
    assert PATCHED in [a.reason for a in result.advisories]


def test_the_live_node_runs_the_shared_publication_policy(patched_policy, monkeypatch):
    rclpy = pytest.importorskip('rclpy')
    from geometry_msgs.msg import AccelStamped
    from nav_msgs.msg import Odometry

    from rescue_craft_sim.fpso_motion import load_fpso_geometry
    from rescue_craft_sim.nodes import conversions, qos
    from rescue_craft_sim.nodes.launch_advisor import LaunchAdvisorNode
    monkeypatch.setenv('ROS_DOMAIN_ID', '91')
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.delenv('ROS_LOCALHOST_ONLY', raising=False)
    monkeypatch.setattr(sys, 'argv', ['launch_advisor', '--ros-args', '-p', 'n_runs:=2', '-p', 'workers:=1',
                                      '-p', 'period_s:=600.0'])
    rclpy.init(args=sys.argv)   # the default context: the node takes it
    try:
        from diagnostic_msgs.msg import DiagnosticStatus
        from rclpy.executors import SingleThreadedExecutor
        node = LaunchAdvisorNode()
        probe = rclpy.create_node('probe')
        odom = probe.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        accel = probe.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        reasons = []
        probe.create_subscription(DiagnosticStatus, 'advisory', lambda m: reasons.append(m.message), qos.LATCHED)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        executor.add_node(probe)
        cog_z = load_fpso_geometry().cog_z_m
        deadline = time.monotonic() + 30.0
        while PATCHED not in reasons and time.monotonic() < deadline:
            t_s = node.get_clock().now().nanoseconds * 1e-9
            o, a = conversions.fpso_motion_to_messages(t_s, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), cog_z)
            odom.publish(o)
            accel.publish(a)
            executor.spin_once(timeout_sec=0.05)
        assert PATCHED in reasons, reasons[-3:]
        node.close()
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        probe.destroy_node()
    finally:
        rclpy.try_shutdown()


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
    assert result.returncode == 2 and 'stale_after_s' in result.stderr and '<= 2.0' in result.stderr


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
        if relative.parts[0] == 'nodes':
            continue
        for lineno, module, level in _imports(ast.parse(path.read_text(encoding='utf-8'))):
            top = module.split('.')[0]
            into_nodes = (level > 0 and (module == 'nodes' or module.startswith('nodes.'))) or \
                module.startswith('rescue_craft_sim.nodes')
            if top in MESSAGE_PACKAGES or module.endswith('.msg') or module.endswith('.srv') or into_nodes:
                offenders.append(f'{relative}:{lineno}: {module}')
    return offenders


ALLOWED = {
    # commands that must talk to ROS import their node wrapper inside run() (ARCHITECTURE.md)
    'commands/replay.py: nodes.bag_player', 'commands/record.py: nodes.bag_recorder',
}


def test_the_pure_core_imports_no_rclpy_and_no_message_package_even_lazily():
    offenders = [o for o in core_offenders(PACKAGE)
                 if f'{o.split(":")[0]}:{o.split(":", 2)[2]}' not in ALLOWED]
    assert offenders == [], offenders


def test_the_core_check_catches_indented_and_lazy_imports(tmp_path):
    (tmp_path / 'nodes').mkdir()
    (tmp_path / 'nodes' / 'ok.py').write_text('import rclpy\n')
    (tmp_path / 'lazy.py').write_text('def f():\n    if True:\n        from std_msgs.msg import String\n')
    (tmp_path / 'dynamic.py').write_text('import importlib\nm = importlib.import_module("rclpy.node")\n')
    (tmp_path / 'relative.py').write_text('def g():\n    from .nodes import conversions\n')
    found = core_offenders(tmp_path)
    assert [o.split(':')[0] for o in found] == ['dynamic.py', 'lazy.py', 'relative.py'], found
