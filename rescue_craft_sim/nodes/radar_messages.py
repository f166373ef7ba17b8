"""sensor_msgs/PointCloud2 <-> wave-radar scans (MODEL.md §11)."""
from __future__ import annotations

from typing import Sequence, Tuple

import numpy as np
from sensor_msgs.msg import PointCloud2, PointField

from ..message_fields import ConversionError, stamp_to_s
from ..ship_frame import outboard_sign
from .motion_messages import as_stamp

RADAR_FIELDS = ('y', 'z')   # the scan line's inertial y (= ±range, REP-103), elevation (m)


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


def cloud_to_radar_scan(msg: PointCloud2, launch_side: str = 'port') -> Tuple[float, np.ndarray, np.ndarray]:
    """Inverse of :func:`radar_scan_to_cloud`: (stamp s, range m, elevation m)."""
    names = [f.name for f in msg.fields]
    if tuple(names[:2]) != RADAR_FIELDS or msg.point_step != 16 or msg.is_bigendian:
        raise ConversionError(f'wave radar scan: expected float64 fields {RADAR_FIELDS}, got {names}')
    data = np.frombuffer(bytes(msg.data), dtype='<f8').reshape(-1, 2)
    return stamp_to_s(msg.header.stamp), outboard_sign(launch_side) * data[:, 0], data[:, 1].copy()
