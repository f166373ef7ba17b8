"""fpso_motion with the sea's directions as node parameters (MODEL.md §12), over real DDS.

ROS_DOMAIN_ID 61 (this module). A long-crested head sea drives the six-DoF table: the
published motion has heave but no sway or roll; a bad direction value is rejected with a
reason naming it, the node running on.
"""
from __future__ import annotations

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from nav_msgs.msg import Odometry  # noqa: E402
from geometry_msgs.msg import AccelStamped  # noqa: E402

from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402

DOMAIN_ID = 61


def test_a_head_sea_from_the_parameters_moves_the_fpso_in_heave_only() -> None:
    with GraphUnderTest(DOMAIN_ID) as graph:
        graph.start('fpso_motion', {'sea_state': '6', 'rate_hz': 20.0, 'seed': 3, 'direction_deg': 0.0})
        odom = graph.collect(Odometry, 'fpso/odom', qos.SENSOR)
        accel = graph.collect(AccelStamped, 'fpso/accel', qos.SENSOR)
        graph.spin_until(lambda: min(len(odom), len(accel)) >= 120, 40.0, '120 motion samples (6 s)')
        by_stamp = {conversions.stamp_to_ns(m.header.stamp): m for m in accel}
        common = [m for m in odom if conversions.stamp_to_ns(m.header.stamp) in by_stamp]
        cog_z = load_fpso_geometry().cog_z_m
        samples = [conversions.messages_to_fpso_motion(m, by_stamp[conversions.stamp_to_ns(m.header.stamp)], cog_z)
                   for m in common]
        displacement = np.stack([s[1] for s in samples], axis=1)
        # heave: the window is wherever the wall clock puts it in the realisation (real time), so
        # its size is not asserted, only that it moves by far more than sway and roll's zero
        # (1.5 s of it once moved 0.045 m in all and never reached 0.05 m: CI)
        assert np.ptp(displacement[1]) > 1e-3                   # heave
        assert np.max(np.abs(displacement[0])) < 1e-6          # sway (+ x_d yaw) at the station
        assert np.max(np.abs(displacement[2])) < 1e-6          # roll
        for name, value in {'spreading_n': 0.1, 'direction_deg': 999.0, 'near_field': 'mirror'}.items():
            (result,) = graph.set_parameters('fpso_motion', {name: value})
            assert not result.successful and name in result.reason, (name, result.reason)
        for result in graph.set_parameters('fpso_motion', {'spreading_n': 4.0, 'direction_deg': 30.0}):
            assert result.successful, result.reason
        assert graph.supervisor.find('fpso_motion').running()
