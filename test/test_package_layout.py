"""The ament_python layout that ``ros2 run rescue_craft_sim <exe>`` relies on.

A copy of the package is built with colcon (from PyPI, in the venv) in a temporary
workspace; the install tree must hold the executables under ``lib/rescue_craft_sim``, the
ament index marker and ``share/rescue_craft_sim/package.xml``, and ament_index_python must
find the prefix. package.xml must be a valid format-3 manifest: colcon silently builds an
invalid one (e.g. maintainer e-mail ``a@b.c``) as a plain Python package without the ament hooks.

The launch file (launch/rescue_craft_sim.launch.py) is checked here too, without the
``launch`` package (not on PyPI): its syntax tree gives the nodes, executables, params files,
arguments and respawn settings, compared with rescue_craft_sim/supervisor/graph.py and the colcon install.
package.xml is compared with the imports found in the syntax trees of the package, the launch
file and the tests: a missing declaration and a declaration nothing imports both fail.
"""
from __future__ import annotations

import ast
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from catkin_pkg.package import InvalidPackage, parse_package

PACKAGE = 'rescue_craft_sim'
COPIED = ('package.xml', 'setup.py', 'setup.cfg', 'resource', PACKAGE, 'config', 'launch')
MESSAGE_PACKAGE = re.compile(r'^\s*(?:from|import)\s+(\w+_(?:msgs|srvs))\b', re.MULTILINE)


def node_executables(repo_root: Path) -> list:
    """The node executables setup.py installs: rescue_craft_sim/settings/node_names.py, the list's
    one home (setup.py reads that file; checked here without running setup.py)."""
    assert "'node_names.py'" in (repo_root / 'setup.py').read_text()
    names: dict = {}
    exec((repo_root / 'rescue_craft_sim' / 'settings' / 'node_names.py').read_text(), names)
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
             'import rescue_craft_sim, rescue_craft_sim.settings.config_io as c\n'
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
    """ARCHITECTURE.md: the core is importable without ROS. Only rescue_craft_sim/ros/ imports
    rclpy at module level; a command that must talk to ROS imports it inside its run()."""
    offenders = []
    for path in (repo_root / PACKAGE).rglob('*.py'):
        relative = path.relative_to(repo_root / PACKAGE)
        if relative.parts[0] == 'ros':
            continue
        if re.search(r'^(?:from|import)\s+rclpy\b', path.read_text(encoding='utf-8'), re.MULTILINE):
            offenders.append(str(relative))
    assert not offenders, f'rclpy imported in the pure core: {offenders}'



# ----------------------------------------------------------------------------- launch file

LAUNCH_FILE = Path('launch') / 'rescue_craft_sim.launch.py'
OPTIONAL_NODES = {'wave_radar', 'launch_window', 'lift_window', 'bag_recorder', 'bridge_display', 'bridge_alerts',
                  'scene'}
"""Started on a launch argument (windows, lift_window, record, display, alerts, scene)."""
LAUNCH_API = {
    'launch': {'LaunchDescription'},
    'launch.actions': {'DeclareLaunchArgument', 'SetEnvironmentVariable', 'UnsetEnvironmentVariable',
                       'GroupAction', 'IncludeLaunchDescription', 'LogInfo'},
    'launch.conditions': {'IfCondition', 'UnlessCondition'},
    'launch.substitutions': {'LaunchConfiguration', 'NotEqualsSubstitution', 'EqualsSubstitution',
                             'PathJoinSubstitution', 'PythonExpression', 'EnvironmentVariable'},
    'launch_ros.actions': {'Node', 'PushRosNamespace', 'SetRemap'},
    'launch_ros.parameter_descriptions': {'ParameterValue', 'ParameterFile'},
    'launch_ros.substitutions': {'FindPackageShare'},
}
"""The launch API names the file may use (all present in ROS 2 Jazzy's launch 3.4 / launch_ros 0.26)."""


def _call_name(node: ast.AST) -> str:
    func = getattr(node, 'func', None)
    return getattr(func, 'id', None) or getattr(func, 'attr', '') if func is not None else ''


def parse_launch_file(repo_root: Path) -> dict:
    """Nodes, arguments, imports and module constants of the launch file, from its syntax tree."""
    tree = ast.parse((repo_root / LAUNCH_FILE).read_text(encoding='utf-8'))
    constants = {t.id: ast.literal_eval(n.value) for n in tree.body if isinstance(n, ast.Assign)
                 for t in n.targets if isinstance(t, ast.Name) and isinstance(n.value, ast.Constant)}
    imports = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            imports.setdefault(node.module, set()).update(a.name for a in node.names)
        elif isinstance(node, ast.Import):
            imports.setdefault('', set()).update(a.name for a in node.names)

    def value(node):
        if isinstance(node, ast.Name) and node.id in constants:
            return constants[node.id]
        return ast.literal_eval(node)

    nodes, arguments = [], {}
    for call in ast.walk(tree):
        if not isinstance(call, ast.Call):
            continue
        keywords = {k.arg: k.value for k in call.keywords}
        if _call_name(call) == 'Node':
            params_files = [value(c.args[0]) for p in keywords['parameters'].elts
                            if isinstance(p, ast.Call) and _call_name(p) == '_params' for c in [p]]
            nodes.append({'package': value(keywords['package']), 'executable': value(keywords['executable']),
                          'name': value(keywords['name']), 'params_files': params_files,
                          'respawn': value(keywords['respawn']) if 'respawn' in keywords else False,
                          'respawn_delay': value(keywords['respawn_delay']) if 'respawn_delay' in keywords else None,
                          'conditional': 'condition' in keywords})
        elif _call_name(call) == 'DeclareLaunchArgument':
            arguments[value(call.args[0])] = {k: value(v) for k, v in keywords.items()
                                              if k in ('default_value', 'choices')}
    return {'nodes': nodes, 'arguments': arguments, 'imports': imports, 'constants': constants}


def test_launch_file_starts_the_graphs_nodes_with_their_params_files(repo_root):
    from rescue_craft_sim.cli.commands.graph import DESIGNS, RESPAWNED
    from rescue_craft_sim.supervisor.graph import GRAPH_NODES, WINDOW_NODES, node_module
    launch = parse_launch_file(repo_root)
    nodes = {n['name']: n for n in launch['nodes']}   # by node name: lift_window runs launch_window's module
    assert len(nodes) == len(launch['nodes']), 'a node name is started twice'
    assert {n['package'] for n in launch['nodes']} == {PACKAGE}
    always = {exe for exe, n in nodes.items() if not n['conditional']}
    assert always == set(GRAPH_NODES), f'unconditional nodes {sorted(always)} != graph {sorted(GRAPH_NODES)}'
    assert {exe for exe, n in nodes.items() if n['conditional']} == OPTIONAL_NODES
    assert set(WINDOW_NODES) <= OPTIONAL_NODES
    for name, node in nodes.items():
        exe = node_module(name)
        assert node['executable'] == exe
        # the same params file as `rescue-craft-sim graph` (graph.node_params_file: config/nodes/<node>.yaml
        # when there is one)
        expected = [exe] if (repo_root / 'config' / 'nodes' / f'{exe}.yaml').is_file() else []
        assert node['params_files'] == expected, f'{exe}: params files {node["params_files"]} != {expected}'
    # what the graph restarts, and the display; not bag_recorder, which the graph restarts into a
    # new bag folder: a launch file's respawn would give it its own, existing one, which it refuses
    respawned = (set(RESPAWNED) - {'bag_recorder'}) | {'bridge_display'}
    assert {'limit_monitor', 'launch_advisor'} <= respawned
    for exe in respawned:
        assert nodes[exe]['respawn'] is True, f'{exe}: respawn=True (the graph restarts it)'
        delay = nodes[exe]['respawn_delay']
        assert isinstance(delay, (int, float)) and 0.5 <= delay <= 10.0, f'{exe}: respawn_delay {delay}'
    for exe in set(nodes) - respawned:
        assert nodes[exe]['respawn'] is False, f'{exe}: the graph does not restart it'
    arguments = launch['arguments']
    assert {'design', 'sea_state', 'use_sim_time', 'record', 'windows', 'display'} <= set(arguments)
    assert tuple(arguments['design']['choices']) == tuple(DESIGNS)
    assert arguments['design']['default_value'] == 'conventional'
    assert arguments['sea_state']['default_value'] == '5'
    assert arguments['use_sim_time']['default_value'] == 'false'
    assert arguments['record']['default_value'] == ''


def test_launch_file_uses_only_the_jazzy_launch_api(repo_root):
    imports = parse_launch_file(repo_root)['imports']
    assert '' not in imports, f'plain imports in the launch file: {imports.get("")}'
    for module, names in imports.items():
        unknown = names - LAUNCH_API.get(module, set())
        assert not unknown, f'from {module} import {sorted(unknown)}: not in the checked launch API'


def test_launch_file_installed_and_its_executables_and_params_exist(colcon_install):
    prefix = colcon_install['prefix']
    installed = prefix / 'share' / PACKAGE / 'launch' / LAUNCH_FILE.name
    assert installed.is_file(), f'{installed} missing (setup.py data_files)'
    launch = parse_launch_file(colcon_install['repo_root'])
    for node in launch['nodes']:
        exe = prefix / 'lib' / PACKAGE / node['executable']
        assert exe.is_file() and os.access(exe, os.X_OK), f'{exe} missing: ros2 launch could not start it'
        for name in node['params_files']:
            assert (prefix / 'share' / PACKAGE / 'config' / 'nodes' / f'{name}.yaml').is_file()
    assert (prefix / 'share' / PACKAGE / 'config' / 'fastdds_localhost.xml').is_file()
    site = next((prefix / 'lib').glob('python3*/site-packages'))
    assert (site / PACKAGE / 'display' / 'web' / 'index.html').is_file(), 'the bridge page is not installed'


# ----------------------------------------------------------------------------- manifest vs imports

ROSDEP_KEYS = {'numpy': 'python3-numpy', 'scipy': 'python3-scipy', 'yaml': 'python3-yaml',
               'ruamel': 'python3-ruamel.yaml', 'matplotlib': 'python3-matplotlib',
               'pytest': 'python3-pytest', 'catkin_pkg': 'python3-catkin-pkg',
               'hypothesis': 'python3-hypothesis'}
"""Python modules with a rosdep key."""
ROS_PACKAGES = {'rclpy', 'ament_index_python', 'launch', 'launch_ros'}
ROS_INTERFACES = re.compile(r'^\w+_(?:msgs|srvs|interfaces)$')
PIP_ONLY = {'rosbags': 'rosbags', 'numba': 'numba', 'aiohttp': 'aiohttp', 'mcap': 'mcap',
            'zstandard': 'zstandard', 'lz4': 'lz4', 'distributed': 'distributed',
            'mcap_ros2': 'mcap-ros2-support', 'selenium': 'selenium', 'pynmea2': 'pynmea2'}
"""Modules without a rosdep key: the pip distribution that package.xml's comment must name."""


def imported_modules(folder: Path) -> set:
    """Top-level names of the absolute imports in every .py under ``folder`` (also inside functions)."""
    scripts = Path(__file__).resolve().parent.parent / 'scripts'  # tests import scripts/ modules
    local = {p.stem for p in folder.rglob('*.py')} | {p.stem for p in scripts.glob('*.py')} | {PACKAGE}
    found = set()
    for path in folder.rglob('*.py'):
        for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            found |= {n.split('.')[0] for n in names}
    return {m for m in found if m not in sys.stdlib_module_names and m not in local
            and not m.startswith('_')}


def manifest_keys(modules: set) -> tuple:
    """(package.xml keys the modules need, pip distributions, modules nobody classified)."""
    keys, pip, unknown = set(), set(), set()
    for module in modules:
        if module in ROS_PACKAGES or ROS_INTERFACES.match(module):
            keys.add(module)
        elif module in ROSDEP_KEYS:
            keys.add(ROSDEP_KEYS[module])
        elif module in PIP_ONLY:
            pip.add(PIP_ONLY[module])
        else:
            unknown.add(module)
    return keys, pip, unknown


def test_package_xml_declares_what_the_code_imports_and_nothing_else(repo_root):
    package = parse_package(str(repo_root / 'package.xml'))
    exec_depends = {d.name for d in package.exec_depends}
    test_depends = {d.name for d in package.test_depends}
    run_keys, run_pip, run_unknown = manifest_keys(imported_modules(repo_root / PACKAGE)
                                                   | imported_modules(repo_root / 'launch'))
    test_keys, test_pip, test_unknown = manifest_keys(imported_modules(repo_root / 'test'))
    assert not run_unknown | test_unknown, (
        f'imports {sorted(run_unknown | test_unknown)} are neither ROS packages, rosdep keys (ROSDEP_KEYS) '
        'nor named pip dependencies (PIP_ONLY): classify them here and declare them in package.xml')
    assert not run_keys - exec_depends, f'package.xml lacks <exec_depend> for {sorted(run_keys - exec_depends)}'
    assert not exec_depends - run_keys, f'<exec_depend> nothing imports: {sorted(exec_depends - run_keys)}'
    missing_test = test_keys - exec_depends - test_depends
    assert not missing_test, f'package.xml lacks <test_depend> for {sorted(missing_test)}'
    unused_test = test_depends - test_keys
    assert not unused_test, f'<test_depend> no test imports: {sorted(unused_test)}'
    text = (repo_root / 'package.xml').read_text(encoding='utf-8')
    comments = ' '.join(re.findall(r'<!--(.*?)-->', text, re.DOTALL))
    for distribution in sorted(run_pip | test_pip):
        assert re.search(rf'(?<![\w-]){re.escape(distribution)}(?![\w-])', comments), (
            f'pip dependency {distribution} is not named in a package.xml comment')
    assert 'visualization_msgs' not in exec_depends or 'visualization_msgs' in run_keys


def test_the_manifest_check_catches_both_kinds_of_gap(tmp_path):
    """The comparison itself: an import without a declaration, and a declaration without an import."""
    (tmp_path / 'mod.py').write_text('import numpy\nfrom std_msgs.msg import String\nimport os\n'
                                     'def f():\n    import rosbags.highlevel\n')
    keys, pip, unknown = manifest_keys(imported_modules(tmp_path))
    assert keys == {'python3-numpy', 'std_msgs'} and pip == {'rosbags'} and not unknown
    declared = {'python3-numpy', 'visualization_msgs'}
    assert keys - declared == {'std_msgs'} and declared - keys == {'visualization_msgs'}
    (tmp_path / 'other.py').write_text('import some_unlisted_library\n')
    assert manifest_keys(imported_modules(tmp_path))[2] == {'some_unlisted_library'}
