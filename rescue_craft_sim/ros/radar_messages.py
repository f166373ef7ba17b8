"""sensor_msgs/PointCloud2 <-> wave-radar scans (MODEL.md §11, §12.6)."""
from __future__ import annotations

from typing import Sequence

import numpy as np
from sensor_msgs.msg import PointCloud2, PointField

from rescue_craft_sim.live.message_fields import POLAR_FIELDS, RADAR_FIELDS  # noqa: F401 - re-exported
from rescue_craft_sim.live.message_fields import radar_cloud_scan  # noqa: F401 - re-exported: line or polar
from rescue_craft_sim.live.message_fields import radar_scan_fields as cloud_to_radar_scan  # noqa: F401 - one decoder
from rescue_craft_sim.sea.wave_radar import PolarScan
from rescue_craft_sim.vessel.ship_frame import outboard_sign
from rescue_craft_sim.ros.motion_messages import as_stamp


def _float64_cloud(stamp_s: float, frame_id: str, names: Sequence[str], data: np.ndarray,
                   height: int, width: int) -> PointCloud2:
    """A little-endian float64 PointCloud2 of fields ``names`` (``data``: one row per point)."""
    data = np.ascontiguousarray(data, dtype='<f8')
    msg = PointCloud2()
    msg.header.stamp = as_stamp(stamp_s)
    msg.header.frame_id = frame_id
    msg.height, msg.width = int(height), int(width)
    msg.fields = [PointField(name=name, offset=8 * i, datatype=PointField.FLOAT64, count=1)
                  for i, name in enumerate(names)]
    msg.is_bigendian = False
    msg.point_step = 8 * len(names)
    msg.row_step = msg.point_step * msg.width
    msg.data = data.tobytes()
    msg.is_dense = bool(np.all(np.isfinite(data)))
    return msg


def radar_scan_to_cloud(stamp_s: float, range_m: 'Sequence[float] | np.ndarray',
                        elevation_m: 'Sequence[float] | np.ndarray', frame_id: str = 'world',
                        launch_side: str = 'port') -> PointCloud2:
    """A wave-radar scan as ``sensor_msgs/PointCloud2``: one point per range cell, float64
    fields ``y`` (the cell's y in ``world``: the range upwind from the FPSO CoG, m, on the
    launch side, so negative for a starboard davit, REP-103) and ``z`` (sea-surface
    elevation, m, NaN = no return), stamped in model time (MODEL.md §11)."""
    side = outboard_sign(launch_side)
    data = np.stack([side * np.asarray(range_m, dtype='<f8'), np.asarray(elevation_m, dtype='<f8')], axis=1)
    return _float64_cloud(stamp_s, frame_id, RADAR_FIELDS, data, 1, data.shape[0])


def polar_scan_to_cloud(stamp_s: float, scan: PolarScan, frame_id: str = 'world',
                        launch_side: str = 'port') -> PointCloud2:
    """A polar wave-radar scan (MODEL.md §12.6) as an organised ``sensor_msgs/PointCloud2``:
    ``height`` = azimuths, ``width`` = ranges, row-major, float64 fields ``x``, ``y`` (the
    cell in ``world``, m, REP-103: ``x = r cos α``, ``y = ±r sin α``, α from the bow towards
    the launch side, so ``-`` for a starboard davit) and ``z`` (elevation, m, NaN = no return),
    stamped in model time (``stamp_s``: s, or ns as an int). An RViz
    PointCloud2 display draws it as the sea surface around the FPSO."""
    cos_a, sin_a = np.cos(np.radians(scan.azimuth_deg)), np.sin(np.radians(scan.azimuth_deg))
    x = np.multiply.outer(cos_a, scan.range_m)
    y = outboard_sign(launch_side) * np.multiply.outer(sin_a, scan.range_m)
    data = np.stack([x.ravel(), y.ravel(), np.asarray(scan.elevation_m, dtype=float).ravel()], axis=1)
    return _float64_cloud(stamp_s, frame_id, POLAR_FIELDS, data, scan.azimuth_deg.size, scan.range_m.size)
