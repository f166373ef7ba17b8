"""launch_dynamics under test over DDS, with this test as the FPSO lying still (shared by the
node's tests; each names its own ROS_DOMAIN_ID)."""
from __future__ import annotations

from contextlib import contextmanager
from typing import Any, Dict, Iterator

import pytest
from geometry_msgs.msg import AccelStamped
from nav_msgs.msg import Odometry

from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.testing import GraphUnderTest
from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry

GEOMETRY = load_fpso_geometry()
RATE_HZ = 50


@contextmanager
def launch_dynamics_graph(domain_id: int, parameters: Dict[str, Any]) -> Iterator[Any]:
    """The node started with ``parameters``; ``g.odom`` and ``g.accel`` publish the FPSO's motion."""
    with GraphUnderTest(domain_id) as g:
        g.start('launch_dynamics', parameters)
        g.odom = g.node.create_publisher(Odometry, 'fpso/odom', qos.SENSOR)
        g.accel = g.node.create_publisher(AccelStamped, 'fpso/accel', qos.SENSOR)
        g.wait_for_subscriber('fpso/odom')
        g.wait_for_subscriber('fpso/accel')
        yield g


STILL_SEA = {'sea_state': '1', 'sea_state_input': 'parameters', 'seed': 4}


def graph_fixture(domain_id: int, parameters: Dict[str, Any] = STILL_SEA) -> Any:
    """A module's ``graph`` fixture: ``graph = graph_fixture(DOMAIN_ID)``."""
    @pytest.fixture(scope='module')
    def graph() -> Iterator[Any]:
        with launch_dynamics_graph(domain_id, parameters) as g:
            yield g
    return graph


def still_fpso(graph: Any) -> Any:
    """A 50 Hz timer in the probe publishing a motionless FPSO at its ROS time."""
    def tick() -> None:
        k = graph.node.get_clock().now().nanoseconds * RATE_HZ // 1_000_000_000
        odom, accel = conversions.fpso_motion_to_messages(int(k * 1_000_000_000 // RATE_HZ), (0.0, 0.0, 0.0),
                                                          (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), GEOMETRY.cog_z_m)
        graph.odom.publish(odom)
        graph.accel.publish(accel)
    return graph.node.create_timer(1.0 / RATE_HZ, tick)
