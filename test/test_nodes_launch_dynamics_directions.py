"""launch_dynamics takes the sea's direction parameters (MODEL.md §12), as fpso_motion and
launch_advisor do, so that ``graph --wave-dir`` gives the craft the same sea (ROS_DOMAIN_ID 144).

Started in a head sea, spread cos^4: the values hold; a bad direction is rejected with a reason
naming it, the node running on; a good one is taken (for the next launch).
"""
from __future__ import annotations

import pytest

rclpy = pytest.importorskip('rclpy')

from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 144


def test_launch_dynamics_takes_and_checks_the_direction_parameters() -> None:
    with GraphUnderTest(DOMAIN_ID) as graph:
        graph.start('launch_dynamics', {'sea_state': '3', 'direction_deg': 0.0, 'spreading_n': 4.0})
        assert graph.get_parameters('launch_dynamics', ['direction_deg', 'spreading_n']) == [0.0, 4.0]
        for name, value in {'direction_deg': 999.0, 'spreading_n': 0.1, 'near_field': 'mirror'}.items():
            (result,) = graph.set_parameters('launch_dynamics', {name: value})
            assert not result.successful and name in result.reason, (name, result.reason)
        for result in graph.set_parameters('launch_dynamics', {'direction_deg': 60.0, 'swell_hs_m': 1.0}):
            assert result.successful, result.reason
        assert graph.get_parameters('launch_dynamics', ['direction_deg']) == [60.0]
        assert graph.supervisor.find('launch_dynamics').running()
