"""ParamSpec ``read_only``: a safety setting is taken at start-up only (ros/runtime.py).

In this process (ROS_DOMAIN_ID 220; nothing is published to other processes): a node with
a read-only and a dynamic parameter. A run-time set of the read-only one is rejected with
"NAME is a safety setting: read-only at run time" whatever the value (in range, out of
range, wrong type), the node keeps its value and keeps taking other changes; a bound
violated at start-up is one StartupError line naming the parameter. The launch advisor's
fail-safe settings are such read-only specs.
"""
from __future__ import annotations

import sys

import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.node import Node  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

from rescue_craft_sim.ros.runtime import (ParamSpec, StartupError, ValidatedParameters,  # noqa: E402
                                            in_range, read_only_reason)

DOMAIN_ID = 220
SPECS = (ParamSpec('guard_s', 1.0, 's, a fail-safe limit', in_range(0.1, 2.0), read_only=True,
                   minimum=0.1, maximum=2.0),
         ParamSpec('gain', 1.0, 'a tuning value', in_range(0.0, 10.0)))


@pytest.fixture
def ros(monkeypatch):
    """rclpy on this module's domain; yields a function making the test node with ``argv``."""
    monkeypatch.setenv('ROS_DOMAIN_ID', str(DOMAIN_ID))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.delenv('ROS_LOCALHOST_ONLY', raising=False)
    made = []

    def start(argv=('test',)):
        monkeypatch.setattr(sys, 'argv', list(argv))
        rclpy.init(args=sys.argv)
        node = Node('read_only_probe')
        made.append(node)
        applied = []
        node.params = ValidatedParameters(node, SPECS, lambda values, changed: applied.append(set(changed)))
        node.applied = applied
        return node
    yield start
    for node in made:
        node.destroy_node()
    rclpy.try_shutdown()


def test_a_run_time_set_of_a_safety_setting_is_rejected_and_the_node_keeps_running(ros):
    node = ros()
    for value in (1.5, 0.0, 3600.0, 'loose'):     # in range, below, above, wrong type
        (result,) = node.set_parameters([Parameter('guard_s', value=value)])
        assert not result.successful
        assert result.reason == 'guard_s is a safety setting: read-only at run time'
        assert node.get_parameter('guard_s').value == 1.0 and node.params['guard_s'] == 1.0
    assert node.params.rejected_count == 4
    (result,) = node.set_parameters([Parameter('gain', value=2.5)])   # the node still takes changes
    assert result.successful and node.params['gain'] == 2.5 and node.applied[-1] == {'gain'}
    (result,) = node.set_parameters([Parameter('guard_s', value=1.0)])   # the same value: nothing changes
    assert result.successful and node.applied[-1] == {'gain'}
    assert read_only_reason('guard_s') == 'guard_s is a safety setting: read-only at run time'


def test_a_safety_setting_is_described_read_only_at_run_time(ros):
    node = ros()
    (descriptor,) = node.describe_parameters(['guard_s'])
    assert 'read-only at run time' in descriptor.additional_constraints
    assert '[0.1, 2.0]' in descriptor.additional_constraints


def test_a_safety_setting_out_of_bounds_at_start_up_is_one_line_naming_it(ros):
    with pytest.raises(StartupError) as error:
        ros(['test', '--ros-args', '-p', 'guard_s:=5.0'])
    assert 'guard_s' in str(error.value) and '\n' not in str(error.value)


def test_the_advisors_fail_safe_settings_are_read_only():
    from rescue_craft_sim.ros.nodes.launch_advisor import PARAMETERS
    specs = {spec.name: spec for spec in PARAMETERS}
    for name in ('stale_after_s', 'check_period_s', 'future_tolerance_s', 'roll_rad', 'launch_side'):
        assert specs[name].read_only, name
    assert not specs['n_runs'].read_only
