"""Fuzzing the settings a user types (hypothesis): node parameter files and ``-p`` values, the
command line's ``--set SECTION.KEY=VALUE`` and option values. No traceback, only one-line
errors, and nothing out of its bounds gets through.

- params files (``--ros-args --params-file``): the check every node runs before rclpy starts,
  ``runtime.check_node_arguments`` (rcl's reading of the file, then the node's ParamSpecs),
  on files built from the node's own parameter names with awkward values, and on byte-level
  mutations of the shipped ``config/nodes/*.yaml``; ``-p name:=value`` the same way;
- ``--set``: ``cli.commands.common.parse_overrides`` then ``load_launch_config`` (the schema
  of config/SECTION.yaml), as ``simulate`` / ``predict`` apply them;
- option values: the whole ``rescue-craft-sim`` parser on options whose values are settings.

Each property prints its case count; the inverted case shows that a check that lets an
out-of-range value through is caught.
"""
from __future__ import annotations

import io
import math
from contextlib import redirect_stderr
from pathlib import Path
from typing import Callable, Dict, Mapping

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

pytest.importorskip('rclpy')

from fuzz_support import CaseCounter, fuzz_settings, one_line, property_fails, run_property  # noqa: E402
from rescue_craft_sim.cli import build_parser  # noqa: E402
from rescue_craft_sim.cli.commands.common import parse_overrides  # noqa: E402
from rescue_craft_sim.cli.commands.options import SettingType  # noqa: E402
from rescue_craft_sim.craft.parameters import load_launch_config  # noqa: E402
from rescue_craft_sim.ros.nodes import bridge_display, launch_advisor, launch_window, mru_adapter  # noqa: E402
from rescue_craft_sim.ros.runtime import ROS_OWNED, ParamSpec, StartupError, check_node_arguments  # noqa: E402
from rescue_craft_sim.settings.config_io import ParameterError, check_setting, config_dir  # noqa: E402

NODES = {'launch_advisor': launch_advisor.PARAMETERS, 'bridge_display': bridge_display.PARAMETERS,
         'launch_window': launch_window.PARAMETERS, 'mru_adapter': mru_adapter.PARAMETERS}
NODE_FILES = {name: (config_dir() / 'nodes' / f'{name}.yaml') for name in NODES}

# what a person (or a bad editor) writes as a YAML value
scalar_texts = st.one_of(
    st.sampled_from(['1e308', '-1e308', '1e-300', '.nan', '.inf', '-.inf', 'nan', 'inf', '0', '-1', '0x10', '010',
                     'yes', 'no', 'on', 'true', 'True', '"5"', "'yes'", '~', 'null', '', '[]', '[1, a]', '[1, 2.5]',
                     '{a: 1}', '&x 1', '*x', '!!str 3', '!!binary aGk=', '9' * 400, '1_000', '2.', '.5', '+3',
                     '"\\u0000"', '<script>', '- 1', '|\n  block']),
    st.integers(-2 ** 70, 2 ** 70).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.text(alphabet=st.characters(blacklist_categories=('Cs',)), max_size=12))


@st.composite
def params_files(draw, node: str) -> bytes:
    specs = NODES[node]
    shape = draw(st.integers(0, 3 if NODE_FILES[node].is_file() else 2))
    if shape == 3:   # a shipped file with a few bytes changed, inserted or cut
        data = bytearray(NODE_FILES[node].read_bytes())
        for _ in range(draw(st.integers(1, 4))):
            at = draw(st.integers(0, max(len(data) - 1, 0)))
            action = draw(st.integers(0, 2))
            if action == 0 and data:
                data[at] = draw(st.integers(0, 255))
            elif action == 1:
                data[at:at] = draw(st.binary(min_size=1, max_size=3))
            else:
                del data[at:at + draw(st.integers(1, 8))]
        return bytes(data)
    names = [s.name for s in specs] + list(ROS_OWNED) + ['qos_overrides./advisory.publisher.depth', 'typo_name']
    lines = []
    for name in draw(st.lists(st.sampled_from(names), min_size=1, max_size=4, unique=True)):
        lines.append(f'    {name}: {draw(scalar_texts)}')
    header = draw(st.sampled_from(['/**', f'/{node}', f'{node}', '/other_node', '/**/x', '/a b', '"*"', '']))
    body = '\n'.join(lines)
    if shape == 0:
        text = f'{header}:\n  ros__parameters:\n{body}\n'
    elif shape == 1:
        text = f'{header}:\n  ros__parameters:\n{body}\n  extra: 1\n'
    else:
        text = f'{header}:\n{body}\n'
    return text.encode('utf-8')


def spec_map(node: str) -> Dict[str, ParamSpec]:
    return {spec.name: spec for spec in NODES[node]}


def check_params_file(checker: Callable[..., None], node: str, path: Path, argv: list) -> None:
    specs = spec_map(node)
    try:
        checker(specs, argv, node)
    except StartupError as error:
        one_line(str(error))
        return
    except Exception as error:  # noqa: BLE001 - a node would end with a traceback
        raise AssertionError(f'{type(error).__name__} instead of one line: {error}') from error
    # accepted: every value this node gets is within its spec (what it then runs on)
    from rescue_craft_sim.ros.runtime import ros_argument_parameters
    for _source, params in ros_argument_parameters(argv, node):
        for name, raw in params.items():
            if name in specs:
                assert specs[name].problem(specs[name].coerce(raw)) is None, (name, raw)


def params_property(checker: Callable[..., None], counter: CaseCounter, tmp_path: Path, examples: int,
                    shrink: bool = True) -> Callable[[], None]:
    @fuzz_settings(examples, shrink)
    @given(st.sampled_from(sorted(NODES)).flatmap(lambda node: st.tuples(st.just(node), params_files(node))))
    @example(('launch_advisor', b'/**:\n  ros__parameters:\n    period_s: 1e308\n'))
    @example(('launch_advisor', b'/**:\n  ros__parameters:\n    use_sim_time: "yes"\n'))
    @example(('bridge_display', b'\xff\xfe not UTF-8'))
    @example(('bridge_display', b'a: &x 1\nb: *x\n'))
    @example(('mru_adapter', b'/**:\n  ros__parameters:\n    max_gap_s: .nan\n'))
    @counter
    def test(case) -> None:
        node, data = case
        path = tmp_path / f'{node}.yaml'
        path.write_bytes(data)
        check_params_file(checker, node, path, ['--ros-args', '--params-file', str(path)])
    return test


def test_fuzz_node_params_files(request, tmp_path):
    counter = CaseCounter()
    run_property('node params files', params_property(check_node_arguments, counter, tmp_path, 200), counter,
                 request)


def test_fuzz_node_params_inverted_a_check_that_skips_the_specs_is_caught(request, tmp_path):
    def types_only(specs: Mapping[str, ParamSpec], argv: list, node: str) -> None:   # rcl's reading, no ranges
        from rescue_craft_sim.ros.runtime import ros_argument_parameters
        ros_argument_parameters(argv, node)
    failure = property_fails(params_property(types_only, CaseCounter(), tmp_path, 80, shrink=False))
    assert 'problem' in repr(failure) or isinstance(failure, AssertionError)


def test_fuzz_dash_p_values(request):
    counter = CaseCounter()

    @fuzz_settings(200)
    @given(st.sampled_from(sorted(NODES)).flatmap(
        lambda node: st.tuples(st.just(node), st.sampled_from([s.name for s in NODES[node]] + ['nope']),
                               scalar_texts)))
    @example(('launch_advisor', 'stale_after_s', '1e308'))
    @example(('bridge_display', 'port', '99999999999999999999999'))
    @example(('bridge_display', 'port', '|\n  block'))   # a line break in the value: the error stays one line
    @counter
    def test(case) -> None:
        node, name, text = case
        check_params_file(check_node_arguments, node, Path('-'), ['--ros-args', '-p', f'{name}:={text}'])
    run_property('-p name:=value', test, counter, request)


# ----------------------------------------------------------------------------- --set

SECTIONS = ('winch', 'wire', 'craft', 'numerics', 'fender', 'fpso', 'waves', 'davit', 'restraints', 'design',
            'nosuch', '')


BASE_CONFIG = load_launch_config('conventional')
SECTION_KEYS = {section: sorted(getattr(getattr(BASE_CONFIG, section, None), '__dataclass_fields__', {})) or ['x']
                for section in SECTIONS}


@st.composite
def set_items(draw) -> list:
    items = []
    for _ in range(draw(st.integers(1, 3))):
        section = draw(st.sampled_from(SECTIONS))
        keys = SECTION_KEYS[section]
        key = draw(st.one_of(st.sampled_from(keys), st.text(max_size=6)))
        shape = draw(st.integers(0, 5))
        items.append(f'{section}.{key}={draw(scalar_texts)}' if shape else draw(st.text(max_size=20)))
    return items


def test_fuzz_set_overrides(request):
    counter = CaseCounter()
    base = BASE_CONFIG

    @fuzz_settings(200)
    @given(set_items())
    @example(['winch.payout_speed_m_s=1e308'])
    @example(['design.x=1'])
    @example(['fpso.rao_file=[1, 2]'])
    @example(['numerics.time_step_s=.nan'])
    @counter
    def test(items: list) -> None:
        try:
            config = base.with_overrides(parse_overrides(items))
        except ValueError as error:   # ParameterError included: the CLI's one line, exit 2
            one_line(str(error))
            return
        except Exception as error:  # noqa: BLE001
            raise AssertionError(f'--set {items}: {type(error).__name__}: {error}') from error
        for section in ('winch', 'wire', 'numerics'):   # every accepted number is finite
            for name, value in vars(getattr(config, section)).items():
                if isinstance(value, float):
                    assert math.isfinite(value), (section, name, value)
    run_property('--set overrides', test, counter, request)


# ----------------------------------------------------------------------------- option values

OPTIONS = [  # (argv before the value, option) for options whose values are settings
    (['predict', '--sea-state', '5', '--runs'], '--runs'), (['predict', '--hs', '3', '--tp'], '--tp'),
    (['predict', '--tp', '9', '--hs'], '--hs'), (['simulate', '--sea-state', '5', '--seed'], '--seed'),
    (['motion', '--sea-state', '5', '--duration'], '--duration'), (['motion', '--sea-state', '5', '--rate'],
                                                                   '--rate'),
    (['graph', '--rate-factor'], '--rate-factor'), (['predict', '--sea-state', '5', '--wind-kn'], '--wind-kn'),
    (['window', '--sea-state', '5', '--step'], '--step'),
]


def test_fuzz_command_line_option_values(request):
    counter = CaseCounter()
    parser = build_parser()
    parsed: list = []

    @fuzz_settings(200)
    @given(st.sampled_from(OPTIONS), scalar_texts)
    @example((['predict', '--hs', '3', '--tp'], '--tp'), '1e308')
    @example((['predict', '--hs', '3', '--tp'], '--tp'), '1e-300')
    @example((['motion', '--sea-state', '5', '--rate'], '--rate'), '1e308')
    @example((['graph', '--rate-factor'], '--rate-factor'), '1e308')
    @counter
    def test(option, text: str) -> None:
        argv, name = option
        err = io.StringIO()
        try:
            with redirect_stderr(err):
                args = parser.parse_args([*argv, text])
        except SystemExit as stop:
            assert stop.code == 2, stop.code
            one_line(err.getvalue().rstrip('\n'), 'usage error')
            return
        except Exception as error:  # noqa: BLE001
            raise AssertionError(f'{argv} {text!r}: {type(error).__name__}: {error}') from error
        parsed.append(name)
        for action in parser._subparsers._group_actions[0].choices[argv[0]]._actions:   # noqa: SLF001
            if name in action.option_strings and isinstance(action.type, SettingType):
                owner = action.type.owner
                if isinstance(owner, str):
                    import importlib
                    module, _, cls = owner.partition(':')
                    owner = getattr(importlib.import_module(module), cls)
                value = getattr(args, action.dest)
                try:
                    check_setting(owner, action.type.name, value, 'parsed')
                except ParameterError as error:
                    raise AssertionError(f'{name} {text!r} parsed to an out-of-range {value!r}: {error}') from error
    run_property('command-line option values', test, counter, request)
    assert len(set(parsed)) >= 5, f'too few options ever parsed: {sorted(set(parsed))}'
