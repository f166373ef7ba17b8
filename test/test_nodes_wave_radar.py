"""wave_radar over real DDS: scans on the model-time grid, equal to the core's (MODEL.md §11).

ROS_DOMAIN_ID 47 (this module).
"""
from __future__ import annotations

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from sensor_msgs.msg import PointCloud2  # noqa: E402

from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.testing import GraphUnderTest  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.sea.wave_radar import RadarSettings, WaveRadar  # noqa: E402
from rescue_craft_sim.sea.waves import realise_waves  # noqa: E402

DOMAIN_ID = 47


def test_scans_are_the_core_radar_scans_stamped_on_the_scan_grid():
    with GraphUnderTest(DOMAIN_ID) as graph:
        graph.start('wave_radar', {'sea_state': '4', 'seed': 9, 'scan_period_s': 0.5})
        scans = graph.collect(PointCloud2, 'wave_radar/scan', qos.SENSOR)
        graph.spin_until(lambda: len(scans) >= 3, 30.0, '3 radar scans')
    core = WaveRadar(realise_waves(sea_state_by_number('4'), 9), RadarSettings(scan_period_s=0.5), seed=9)
    for msg in scans[:3]:
        stamp_s, range_m, elevation_m = conversions.cloud_to_radar_scan(msg)
        k = int(round(stamp_s / 0.5))
        assert conversions.stamp_to_ns(msg.header.stamp) == k * 500_000_000
        expected = core.scan(k)
        np.testing.assert_array_equal(range_m, expected.range_m)
        np.testing.assert_allclose(elevation_m, expected.elevation_m, rtol=0, atol=1e-12)
        assert msg.header.frame_id == 'world' and msg.width == expected.range_m.size


def test_cloud_conversion_round_trip_keeps_nan():
    msg = conversions.radar_scan_to_cloud(12.5, [200.0, 207.5], [0.25, float('nan')])
    assert not msg.is_dense
    stamp, r, z = conversions.cloud_to_radar_scan(msg)
    assert stamp == 12.5 and r.tolist() == [200.0, 207.5] and z[0] == 0.25 and np.isnan(z[1])
