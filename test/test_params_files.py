"""ROS 2 params files (``--ros-args --params-file F``, and the package's own config/nodes/*.yaml)
are read as rcl reads them and checked before rclpy starts: every fault is one line naming
the file and why, and a node given such a file ends with status 2 (ROS_DOMAIN_ID 230, 231).

- the pure reader: not UTF-8, a folder, no ``ros__parameters``, YAML anchors, an empty value,
  arrays of mixed types, parameters only under other nodes' names (an error naming them,
  unless under ``/**``); scalars typed as rcl types them (``1e308`` a double, ``yes`` true,
  ``"yes"`` a string), checked against rcl itself;
- a node process with each such file, ``use_sim_time: "yes"`` and ``period_s: 1e308``: status
  2 and one line, never a traceback, never status 0 with an rcl error.
"""
from __future__ import annotations

import math
import subprocess

import pytest

from rescue_craft_sim.settings import config_io
from rescue_craft_sim.settings.config_io import ParameterError, config_dir

DOMAIN_ID = 230
RCL_DOMAIN_ID = 231

GOOD = '/**:\n  ros__parameters:\n    n_runs: 20\n'


def write(tmp_path, text, name='params.yaml'):
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode('utf-8'))
    return path


@pytest.mark.parametrize('text, named', [
    (b'/**:\n  ros__parameters:\n    design: "conventional \xff"\n', 'not UTF-8'),
    ('/**:\n  design: concept\n', 'ros__parameters'),
    ('design: concept\n', 'ros__parameters'),
    ('/**:\n  ros__parameters:\n', 'ros__parameters'),
    ('/**:\n  other: 1\n  ros__parameters:\n    n_runs: 2\n', "'other'"),
    ('base: &b\n  n_runs: 2\n/**:\n  ros__parameters:\n    <<: *b\n', 'anchor'),
    ('/**:\n  ros__parameters:\n    n_runs:\n', 'no value'),
    ('/**:\n  ros__parameters:\n    topics: [1, "a"]\n', 'one type'),
    ('/**:\n  ros__parameters:\n    topics: [1, 2.5]\n', 'one type'),
    ('/**:\n  ros__parameters:\n    topics: [[1]]\n', 'topics'),
    ('- 1\n- 2\n', 'mapping'),
    ('/**:\n  ros__parameters:\n    a: [\n', 'not valid YAML'),
])
def test_a_malformed_params_file_is_one_line_naming_it(tmp_path, text, named):
    path = write(tmp_path, text)
    with pytest.raises(ParameterError, match=named) as error:
        config_io.read_ros_params(path)
    assert str(path) in str(error.value) and '\n' not in str(error.value)


def test_a_folder_or_a_missing_file_is_one_line(tmp_path):
    with pytest.raises(ParameterError, match='is a folder'):
        config_io.read_ros_params(tmp_path)
    with pytest.raises(ParameterError, match='file not found'):
        config_io.read_ros_params(tmp_path / 'none.yaml')


def test_parameters_under_another_nodes_name_are_an_error_naming_the_names_found(tmp_path):
    path = write(tmp_path, 'fpso_motion:\n  ros__parameters:\n    seed: 2\n'
                           '/port/launch_dynamics:\n  ros__parameters:\n    seed: 3\n')
    with pytest.raises(ParameterError, match=r'no parameters for /launch_advisor.*/fpso_motion, '
                                             r'/port/launch_dynamics'):
        config_io.params_file_parameters(path, 'launch_advisor')
    assert config_io.params_file_parameters(path, 'fpso_motion') == {'seed': 2}
    assert config_io.params_file_parameters(path, 'launch_dynamics', '/port/launch_dynamics') == {'seed': 3}


def test_sections_apply_as_rclpy_applies_them(tmp_path):
    path = write(tmp_path, '/**:\n  ros__parameters:\n    a: 1\n    b: 1\n'
                           'port:\n  launch_advisor:\n    ros__parameters:\n      b: 2\n'
                           '/**/launch_advisor:\n  ros__parameters:\n    c: {d: 3}\n')
    namespaced = config_io.params_file_parameters(path, 'launch_advisor', '/port/launch_advisor')
    assert namespaced == {'a': 1, 'b': 2, 'c.d': 3}
    assert config_io.params_file_parameters(path, 'launch_advisor') == {'a': 1, 'b': 1, 'c.d': 3}
    assert config_io.params_file_parameters(path, 'fpso_motion') == {'a': 1, 'b': 1}


def test_every_shipped_node_params_file_reads():
    for path in sorted((config_dir() / 'nodes').glob('*.yaml')):
        assert config_io.params_file_parameters(path, path.stem), path


SCALARS = ['1e308', '1.0e308', '1e309', '1e-400', 'yes', '"yes"', "'5'", 'on', 'Off', 'Y', '010', '0x1f', '08',
           '+5', '-.5', '5.', '.inf', '-.inf', 'nan', 'NaN', '~', 'null', '1_000', '0o17', '99999999999999999999',
           'abc', '[1, 2]', '[1.5, 2.5]', '[true, false]', '["a", b]', '1e-310', '0x1p3', 'infinity', '+.inf',
           '.NaN', '!!str 5', '-0', '0', '9223372036854775808', '-9223372036854775808']


def test_scalars_are_typed_as_rcl_types_them(tmp_path):
    """Checked against rcl itself: the parameter overrides rclpy hands a node from the same file."""
    rclpy = pytest.importorskip('rclpy')
    from rclpy.context import Context
    from rclpy.node import Node
    path = write(tmp_path, '/**:\n  ros__parameters:\n' + ''.join(f'    p{k}: {v}\n' for k, v in enumerate(SCALARS)))
    ours = config_io.params_file_parameters(path, 'probe')
    context = Context()
    rclpy.init(args=['probe', '--ros-args', '--params-file', str(path)], context=context,
               domain_id=RCL_DOMAIN_ID)
    try:
        node = Node('probe', context=context)
        theirs = {name: p.value for name, p in node._parameter_overrides.items()}
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
    assert set(ours) == set(theirs)
    for name, value in theirs.items():
        mine = ours[name]
        if isinstance(value, float) and math.isnan(value):
            assert isinstance(mine, float) and math.isnan(mine), name
        else:
            assert (type(mine), mine) == (type(value), list(value) if isinstance(value, list) else value), \
                (name, SCALARS[int(name[1:])])
    assert config_io.ros_parameter_value('1e308') == 1e308 and config_io.ros_parameter_value("'yes'") == 'yes'


def start_advisor(args):
    rclpy = pytest.importorskip('rclpy')  # noqa: F841 - the node needs it
    from rescue_craft_sim.supervisor.graph import graph_environment, node_command
    command = node_command('launch_advisor', params_file=None) + list(args)
    return subprocess.run(command, env=graph_environment(DOMAIN_ID), text=True, capture_output=True, timeout=120)


@pytest.mark.parametrize('text, named', [
    (b'/**:\n  ros__parameters:\n    design: "conventional \xff"\n', 'not UTF-8'),
    (None, 'is a folder'),
    ('/**:\n  ros__parameters:\n    use_sim_time: "yes"\n', 'use_sim_time'),
    ('/**:\n  ros__parameters:\n    period_s: 1e308\n', 'period_s'),
    ('/**:\n  ros__parameters:\n    period_s: 1.0e+308\n', 'period_s'),
    ('/**:\n  design: concept\n', 'ros__parameters'),
    ('base: &b\n  n_runs: 2\n/**:\n  ros__parameters:\n    <<: *b\n', 'anchor'),
    ('fpso_motion:\n  ros__parameters:\n    seed: 2\n', 'no parameters for /launch_advisor'),
])
def test_a_node_given_a_bad_params_file_ends_with_status_2_and_one_line(tmp_path, text, named):
    path = tmp_path if text is None else write(tmp_path, text)
    result = start_advisor(['--params-file', str(path)])
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.returncode == 2, result.stderr
    assert len(lines) == 1 and named in lines[0] and str(path) in lines[0], result.stderr
