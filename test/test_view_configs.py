"""The shipped RViz config and Foxglove layout name only topics the graph publishes, with the
types it publishes them with, and message paths that exist in those types.

What the graph publishes is read from the code itself: every ``create_publisher(Type,
'topic', ...)`` of the node executables (rescue_craft_sim/ros/nodes/), with ``Type``
resolved through the module's own ``from <package>.msg import Type``."""
from __future__ import annotations

import ast
import json
import re
from pathlib import Path
from typing import Dict

import pytest
import yaml

pytest.importorskip('rclpy')   # the message classes

from rescue_craft_sim.ros.message_types import message_class  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
RVIZ_TYPES = {'rviz_default_plugins/MarkerArray': 'visualization_msgs/msg/MarkerArray',
              'rviz_default_plugins/Marker': 'visualization_msgs/msg/Marker',
              'rviz_default_plugins/Odometry': 'nav_msgs/msg/Odometry',
              'rviz_default_plugins/Wrench': 'geometry_msgs/msg/WrenchStamped'}


def published_topics() -> Dict[str, str]:
    """{'/topic': 'pkg/msg/Type'} of every literal-named publisher of the node executables."""
    table: Dict[str, str] = {}
    for path in sorted((REPO / 'rescue_craft_sim' / 'ros' / 'nodes').glob('*.py')):
        tree = ast.parse(path.read_text())
        imported = {alias.asname or alias.name: f'{node.module.split(".")[0]}/msg/{alias.name}'
                    for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.module
                    and node.module.endswith('.msg') for alias in node.names}
        for call in ast.walk(tree):
            if (isinstance(call, ast.Call) and isinstance(call.func, ast.Attribute)
                    and call.func.attr == 'create_publisher' and len(call.args) >= 2
                    and isinstance(call.args[0], ast.Name) and isinstance(call.args[1], ast.Constant)):
                topic = call.args[1].value
                if topic.startswith('~'):
                    continue
                name = topic if topic.startswith('/') else '/' + topic
                type_name = imported[call.args[0].id]
                assert table.setdefault(name, type_name) == type_name, f'{name} published with two types'
    return table


def check_field_path(type_name: str, fields: str) -> None:
    """``fields`` (``accel.linear.z``, ``status[:]{name=="x"}.level``) exists in ``type_name``."""
    cls = message_class(type_name)
    for part in [p for p in fields.split('.') if p]:
        name = re.match(r'^(\w+)', part).group(1)
        types = cls.get_fields_and_field_types()
        assert name in types, f'{type_name}: no field {name!r} (path {fields!r}); fields {sorted(types)}'
        field_type = types[name]
        inner = re.sub(r'^sequence<(.+?)(, \d+)?>$', r'\1', field_type).split('[')[0]
        if '/' in inner:
            package, msg = inner.split('/')
            cls = message_class(f'{package}/msg/{msg}')
        else:
            cls = None   # a primitive: it must be the last part


def rviz_topics(config: dict) -> Dict[str, str]:
    out = {}
    for display in config['Visualization Manager']['Displays']:
        if 'Topic' in display:
            out[display['Topic']['Value']] = RVIZ_TYPES[display['Class']]
    return out


def test_the_code_table_holds_the_graph_topics():
    table = published_topics()
    assert table['/scene'] == 'visualization_msgs/msg/MarkerArray'
    assert table['/craft/accel'] == 'geometry_msgs/msg/AccelStamped'
    assert table['/advisory'] == 'diagnostic_msgs/msg/DiagnosticStatus'
    assert table['/limit_status'] == 'diagnostic_msgs/msg/DiagnosticArray'


def test_rviz_config_names_only_published_topics_and_types():
    config = yaml.safe_load((REPO / 'config' / 'rviz' / 'launch_scene.rviz').read_text())
    assert config['Visualization Manager']['Global Options']['Fixed Frame'] == 'world'   # the markers' frame
    topics = rviz_topics(config)
    assert '/scene' in topics
    table = published_topics()
    for topic, type_name in topics.items():
        assert table.get(topic) == type_name, f'RViz shows {topic} as {type_name}; the graph: {table.get(topic)}'


def foxglove_paths(layout: dict):
    """(topic, field path) of every message path and 3D topic of the layout."""
    for panel_id, panel in layout['configById'].items():
        for topic in panel.get('topics', {}):
            yield panel_id, topic, ''
        values = [p['value'] for p in panel.get('paths', [])]
        values += [panel[key] for key in ('path', 'topicPath') if key in panel]
        for value in values:
            match = re.match(r'^(/[\w/]+?)((?:\.|$).*)$', value)
            assert match, f'{panel_id}: {value!r} is not a message path'
            yield panel_id, match.group(1), match.group(2)


def test_foxglove_layout_names_only_published_topics_types_and_fields():
    layout = json.loads((REPO / 'config' / 'foxglove' / 'launch_review.json').read_text())
    table = published_topics()
    seen = set()
    for panel_id, topic, fields in foxglove_paths(layout):
        assert topic in table, f'{panel_id}: {topic} is not published by the graph (published: {sorted(table)})'
        check_field_path(table[topic], fields)
        seen.add(topic)
    # what a bag review needs: the scene, the accelerations and their limits, the wire, the advisory
    assert {'/scene', '/craft/accel', '/limit_status', '/wire/tension', '/advisory'} <= seen
    # every panel of the layout tree is configured, and every configured panel is in the tree
    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node['first']) + leaves(node['second'])
    assert sorted(leaves(layout['layout'])) == sorted(layout['configById'])


def test_criteria_named_in_the_layout_are_criteria_of_the_shipped_policy():
    from rescue_craft_sim.decision.limits import load_limit_policy
    layout = (REPO / 'config' / 'foxglove' / 'launch_review.json').read_text()
    named = set(re.findall(r'limit_monitor/(\w+)', layout))
    assert named and named <= set(load_limit_policy().names)


def test_a_wrong_field_is_caught():
    with pytest.raises(AssertionError, match='no field'):
        check_field_path('geometry_msgs/msg/AccelStamped', '.accel.linear.w')
