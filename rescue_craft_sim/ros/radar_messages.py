"""sensor_msgs/PointCloud2 <-> wave-radar scans (MODEL.md §11)."""
from __future__ import annotations

from typing import Sequence

import numpy as np
from sensor_msgs.msg import PointCloud2, PointField

from rescue_craft_sim.live.message_fields import RADAR_FIELDS  # noqa: F401 - re-exported
from rescue_craft_sim.live.message_fields import radar_scan_fields as cloud_to_radar_scan  # noqa: F401 - one decoder
from rescue_craft_sim.vessel.ship_frame import outboard_sign
from rescue_craft_sim.ros.motion_messages import as_stamp


def radar_scan_to_cloud(stamp_s: float, range_m: 'Sequence[float] | np.ndarray',
                        elevation_m: 'Sequence[float] | np.ndarray', frame_id: str = 'world',
                        launch_side: str = 'port') -> PointCloud2:
    """A wave-radar scan as ``sensor_msgs/PointCloud2``: one point per range cell, float64
    fields ``y`` (the cell's y in ``world``: the range upwind from the FPSO CoG, m, on the
    launch side, so negative for a starboard davit, REP-103) and ``z`` (sea-surface
    elevation, m, NaN = no return), stamped in model time (MODEL.md §11)."""
    side = outboard_sign(launch_side)
    data = np.ascontiguousarray(np.stack([side * np.asarray(range_m, dtype='<f8'),
                                          np.asarray(elevation_m, dtype='<f8')], axis=1))
    msg = PointCloud2()
    msg.header.stamp = as_stamp(stamp_s)
    msg.header.frame_id = frame_id
    msg.height, msg.width = 1, int(data.shape[0])
    msg.fields = [PointField(name=name, offset=8 * i, datatype=PointField.FLOAT64, count=1)
                  for i, name in enumerate(RADAR_FIELDS)]
    msg.is_bigendian = False
    msg.point_step = 16
    msg.row_step = 16 * msg.width
    msg.data = data.tobytes()
    msg.is_dense = bool(np.all(np.isfinite(data)))
    return msg
