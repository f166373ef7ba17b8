"""Names the package shares are written down once: gravity (sea/waves.py), the designs
(settings/choices.py) and the topic names (settings/topics.py). A second spelling of one of
them elsewhere is a copy that can drift; these checks find it.

The node executables (ros/nodes/) and the replay harness are being rewritten into live/
objects by another change and are not checked yet (NOT_YET).
"""
from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from rescue_craft_sim.settings import topics

PACKAGE = Path(__file__).resolve().parents[1] / 'rescue_craft_sim'
NOT_YET = ('ros/nodes/', 'bags/replay_harness.py')
TOPIC_NAMES = sorted(value for name, value in vars(topics).items() if name.isupper() and isinstance(value, str))


def code_lines(skip=()):
    """(module, line number, code) of every package line outside comments, ``skip`` and NOT_YET."""
    for path in sorted(PACKAGE.rglob('*.py')):
        name = path.relative_to(PACKAGE).as_posix()
        if name in skip or name.startswith(NOT_YET):
            continue
        for number, line in enumerate(path.read_text(encoding='utf-8').splitlines(), 1):
            yield name, number, line.split('#')[0]


def test_gravity_is_defined_once():
    """No number 9.81 (or 9.80665) in the code outside sea/waves.py (docstrings may quote it)."""
    found = []
    for path in sorted(PACKAGE.rglob('*.py')):
        name = path.relative_to(PACKAGE).as_posix()
        if name == 'sea/waves.py' or name.startswith(NOT_YET):
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
            if isinstance(node, ast.Constant) and node.value in (9.81, 9.80665) and isinstance(node.value, float):
                found.append(f'{name}:{node.lineno}')
    assert not found, found


def test_the_designs_are_named_once():
    tuple_of_designs = re.compile(r"""\(\s*['"]conventional['"]\s*,\s*['"]concept['"]\s*\)""")
    found = [f'{m}:{n}' for m, n, code in code_lines({'settings/choices.py'}) if tuple_of_designs.search(code)]
    assert not found, found


@pytest.mark.parametrize('topic', TOPIC_NAMES)
def test_a_topic_name_is_spelled_only_in_the_topic_table(topic):
    literal = re.compile(rf"""(?<![\w/])['"]{re.escape(topic)}['"]""")
    # 'sea_state' and 'advisory' are also key/value keys and words of the messages: only
    # their use as a topic is the table's; those modules name them as keys (a node's own name too;
    # 'recovery_advisory' is also the advisor's parameter that turns the topic on)
    keys = {'sea_state': {'decision/advisory.py', 'decision/prediction.py', 'studies/workability.py',
                          'studies/plots.py', 'display/bridge_view.py', 'cli/commands/simulate.py',
                          'cli/commands/window.py', 'cli/commands/graph.py', 'cli/commands/predict.py',
                          'cli/commands/motion.py', 'cli/commands/workability.py', 'ros/sea_parameters.py',
                          'live/advisor.py', 'live/sea_input.py', 'live/recovery_advisory.py'},
            'advisory': {'live/message_fields.py'},
            'launch_window': {'settings/node_names.py', 'live/window.py', 'cli/commands/graph.py',
                              'ros/diagnostic_messages.py', 'display/bridge_view.py'},
            'recovery_advisory': {'cli/commands/graph.py'},
            'lift_window': {'settings/node_names.py'}}   # the graph's second window node, named after its topic
    skip = {'settings/topics.py'} | keys.get(topic, set())
    found = [f'{m}:{n}: {code.strip()}' for m, n, code in code_lines(skip) if literal.search(code)]
    assert not found, '\n'.join(found)
