"""The ament_python layout that ``ros2 run rescue_craft_sim <exe>`` relies on.

A copy of the package is built with colcon (from PyPI, in the venv) in a temporary
workspace; the install tree must hold the executables under ``lib/rescue_craft_sim``, the
ament index marker and ``share/rescue_craft_sim/package.xml``, and ament_index_python must
find the prefix. package.xml must be a valid format-3 manifest: colcon silently builds an
invalid one (e.g. maintainer e-mail ``a@b.c``) as a plain Python package without the ament hooks.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from catkin_pkg.package import InvalidPackage, parse_package

PACKAGE = 'rescue_craft_sim'
COPIED = ('package.xml', 'setup.py', 'setup.cfg', 'resource', PACKAGE, 'config')
MESSAGE_PACKAGE = re.compile(r'^\s*(?:from|import)\s+(\w+_(?:msgs|srvs))\b', re.MULTILINE)


def node_executables(repo_root: Path) -> list:
    """The node executables setup.py installs: rescue_craft_sim/node_names.py, the list's
    one home (setup.py reads that file; checked here without running setup.py)."""
    assert "'node_names.py'" in (repo_root / 'setup.py').read_text()
    names: dict = {}
    exec((repo_root / 'rescue_craft_sim' / 'node_names.py').read_text(), names)
    return list(names['NODE_EXECUTABLES'])


@pytest.fixture(scope='module')
def colcon_install(tmp_path_factory) -> dict:
    """Build a copy of the package with colcon once for this module's tests."""
    repo_root = Path(__file__).resolve().parent.parent
    workspace = tmp_path_factory.mktemp('colcon_ws')
    source = workspace / 'src' / PACKAGE
    source.mkdir(parents=True)
    for name in COPIED:
        origin = repo_root / name
        if origin.is_dir():
            shutil.copytree(origin, source / name,
                            ignore=shutil.ignore_patterns('__pycache__', '*.pyc', '*.egg-info'))
        else:
            shutil.copy2(origin, source / name)
    venv_bin = Path(sys.executable).parent
    env = dict(os.environ)
    env['PATH'] = f'{venv_bin}{os.pathsep}{env.get("PATH", "")}'
    done = subprocess.run([str(venv_bin / 'colcon'), 'build', '--event-handlers', 'console_direct-'],
                          cwd=workspace, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, f'colcon build failed:\n{done.stdout}\n{done.stderr}'
    log = (workspace / 'log' / 'latest_build' / 'logger_all.log').read_text()
    return {'repo_root': repo_root, 'prefix': workspace / 'install' / PACKAGE, 'log': log,
            'env': env, 'stdout': done.stdout}


def test_executables_installed_under_lib_package(colcon_install):
    lib = colcon_install['prefix'] / 'lib' / PACKAGE
    for exe in ['rescue-craft-sim', *node_executables(colcon_install['repo_root'])]:
        path = lib / exe
        assert path.is_file(), f'{path} missing'
        assert os.access(path, os.X_OK), f'{path} is not executable'


def test_ament_index_marker_and_manifest_installed(colcon_install):
    prefix = colcon_install['prefix']
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE).is_file()
    assert (prefix / 'share' / PACKAGE / 'package.xml').is_file()
    assert (prefix / 'share' / PACKAGE / 'config' / 'sea_states.yaml').is_file()


def test_colcon_identified_an_ament_python_package(colcon_install):
    """A manifest that fails validation is built as type 'python', silently, without the hook
    that puts the prefix on AMENT_PREFIX_PATH; both traces are checked."""
    assert f"with type 'ros.ament_python' and name '{PACKAGE}'" in colcon_install['log']
    assert "build type 'ament_python'" in colcon_install['log']
    hooks = colcon_install['prefix'] / 'share' / PACKAGE / 'hook'
    assert (hooks / 'ament_prefix_path.dsv').is_file()
    assert (colcon_install['prefix'] / 'share' / 'colcon-core' / 'packages' / PACKAGE).is_file()


def test_ament_index_finds_the_prefix_and_installed_code_runs(colcon_install):
    prefix = colcon_install['prefix']
    site = next((prefix / 'lib').glob('python3*/site-packages'))
    env = dict(colcon_install['env'], AMENT_PREFIX_PATH=str(prefix), PYTHONPATH=str(site))
    env.pop('RESCUE_CRAFT_SIM_CONFIG', None)
    probe = ('from ament_index_python.packages import get_package_prefix\n'
             'import rescue_craft_sim, rescue_craft_sim.config_io as c\n'
             f'print(get_package_prefix("{PACKAGE}"))\n'
             'print(rescue_craft_sim.__file__)\n'
             'print(c.config_dir())\n')
    # cwd outside the checkout: `python -c` puts the cwd first on sys.path
    done = subprocess.run([sys.executable, '-c', probe], env=env, cwd=prefix, capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    found_prefix, module_file, config = done.stdout.splitlines()
    assert Path(found_prefix) == prefix
    # the installed copy (not the source checkout) is imported, and finds its config via the index
    assert Path(module_file).is_relative_to(prefix)
    assert Path(config) == prefix / 'share' / PACKAGE / 'config'
    # what `ros2 run rescue_craft_sim rescue-craft-sim --version` would start
    exe = Path(found_prefix) / 'lib' / PACKAGE / 'rescue-craft-sim'
    ran = subprocess.run([str(exe), '--version'], env=env, cwd=prefix, capture_output=True, text=True,
                         timeout=60)
    assert ran.returncode == 0 and ran.stdout.startswith('rescue-craft-sim ')


def test_package_xml_is_a_valid_format_3_manifest(repo_root):
    package = parse_package(str(repo_root / 'package.xml'))  # validates, e-mails included
    assert package.package_format == 3
    assert package.name == PACKAGE
    assert package.maintainers and all(m.email for m in package.maintainers)
    assert [e.content for e in package.exports if e.tagname == 'build_type'] == ['ament_python']
    exec_depends = {d.name for d in package.exec_depends}
    assert {'rclpy', 'python3-numpy', 'python3-scipy'} <= exec_depends
    assert 'python3-pytest' in {d.name for d in package.test_depends}


def test_an_invalid_maintainer_email_is_caught(tmp_path, repo_root):
    """The validator used above rejects the e-mail that makes colcon fall back to plain Python."""
    text = (repo_root / 'package.xml').read_text()
    broken = tmp_path / 'package.xml'
    broken.write_text(re.sub(r'email="[^"]*"', 'email="a@b.c"', text))
    with pytest.raises(InvalidPackage, match='email'):
        parse_package(str(broken))


def test_every_message_package_used_is_an_exec_depend(repo_root):
    exec_depends = {d.name for d in parse_package(str(repo_root / 'package.xml')).exec_depends}
    used = set()
    for path in (repo_root / PACKAGE).rglob('*.py'):
        used |= set(MESSAGE_PACKAGE.findall(path.read_text(encoding='utf-8')))
    missing = sorted(used - exec_depends)
    assert not missing, f'package.xml lacks <exec_depend> for {missing}'


def test_pure_core_never_imports_rclpy(repo_root):
    """ARCHITECTURE.md: the core is importable without ROS. Only rescue_craft_sim/nodes/ imports
    rclpy at module level; a command that must talk to ROS imports it inside its run()."""
    offenders = []
    for path in (repo_root / PACKAGE).rglob('*.py'):
        relative = path.relative_to(repo_root / PACKAGE)
        if relative.parts[0] == 'nodes':
            continue
        if re.search(r'^(?:from|import)\s+rclpy\b', path.read_text(encoding='utf-8'), re.MULTILINE):
            offenders.append(str(relative))
    assert not offenders, f'rclpy imported in the pure core: {offenders}'
