"""``wave_radar`` node: simulated X-band wave-radar scans (MODEL.md §11, §12.6).

Wraps :class:`rescue_craft_sim.sea.wave_radar.WaveRadar`, driven by the same realisation as
``fpso_motion`` (same sea-state and direction parameters and ``seed``). Publishes each scan
``k`` when the clock reaches its stamp ``k · scan_period_s`` (ROS time, so ``use_sim_time``
works; :class:`~rescue_craft_sim.ros.grid_timer.GridTimer`), on ``wave_radar/scan`` as
``sensor_msgs/PointCloud2``, SENSOR QoS, frame ``world``: the **line** scan (float64 fields
``y`` = range upwind from the FPSO CoG, m, and ``z`` = elevation, m) or the **polar** scan
(MODEL.md §12.6; an organised cloud, one row per azimuth, float64 fields ``x``, ``y``, ``z``:
:func:`~rescue_craft_sim.ros.radar_messages.polar_scan_to_cloud`). Which one: the ``scan``
parameter (config/wave_radar.yaml's ``auto``: the line for a long-crested sea from one
direction, so every v4 scenario publishes what it did; polar otherwise), the sector about the
dominant system's mean direction (``sector_half_width_deg``, ``azimuth_step_deg``). The
direction parameters are relative to the bow (as fpso_motion's with ``direction_reference:
bow``). A parameter change rebuilds the radar from the next scan on.
"""
from __future__ import annotations

import sys
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

from rclpy.node import Node
from sensor_msgs.msg import PointCloud2

from rescue_craft_sim.settings.config_io import from_mapping
from rescue_craft_sim.sea.wave_radar import (SCAN_MODES, RadarSettings, WaveRadar, load_radar_settings,
                                             sector_centre_deg, system_directions, uses_polar_scan)
from rescue_craft_sim.sea.waves import WaveSettings, realise_waves
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.live.sample_grid import SampleSchedule, period_schedule
from rescue_craft_sim.ros.grid_timer import GridTimer
from rescue_craft_sim.ros.runtime import (ParamSpec, ValidatedParameters, greater_than, in_range, integer_at_least,
                                          one_of, run_node)
from rescue_craft_sim.ros.sea_parameters import (DIRECTION_PARAMETERS, SEA_PARAMETERS, launch_side_parameter,
                                                 sea_from_parameters, wave_settings_from_parameters)
from rescue_craft_sim.ros.sim_progress import SimProgressReporter

_BASE = load_radar_settings()
RADAR_KEYS = ('scan_period_s', 'range_m', 'r_min_m', 'spacing_m', 'noise_fraction', 'scan', 'sector_half_width_deg',
              'azimuth_step_deg')
PARAMETERS = SEA_PARAMETERS + DIRECTION_PARAMETERS + (
    ParamSpec('seed', 1, 'wave realisation seed (the same as fpso_motion)', integer_at_least(0)),
    ParamSpec('scan_period_s', _BASE.scan_period_s, 'scan period, s (config/wave_radar.yaml)',
              in_range(0.1, 60.0)),
    ParamSpec('range_m', _BASE.range_m, 'outer range R, m', greater_than(0.0)),
    ParamSpec('r_min_m', _BASE.r_min_m, 'inner range (hull shadow), m', in_range(0.0, 1e5)),
    ParamSpec('spacing_m', _BASE.spacing_m, 'range-cell spacing, m', greater_than(0.0)),
    ParamSpec('noise_fraction', _BASE.noise_fraction, 'noise std / elevation std', in_range(0.0, 10.0)),
    ParamSpec('scan', _BASE.scan, 'line, polar, or auto (the line for a long-crested sea from one direction, '
              'else polar; MODEL.md §12.6)', one_of(SCAN_MODES)),
    ParamSpec('sector_half_width_deg', _BASE.sector_half_width_deg, 'polar sector ±this about the dominant '
              "system's mean direction, deg (180: the full circle)", in_range(1.0, 180.0)),
    ParamSpec('azimuth_step_deg', _BASE.azimuth_step_deg, 'polar azimuth step, deg', in_range(0.1, 30.0)),
    launch_side_parameter(),   # the scan line lies on the launch side: -y for starboard (REP-103)
)


class WaveRadarNode(Node):
    def __init__(self) -> None:
        super().__init__('wave_radar')
        self._radar: Optional[WaveRadar] = None
        self._centre_deg: Optional[float] = None   # the polar sector's centre; None: line scans
        self._schedule: Optional[SampleSchedule] = None   # which scans k are owed
        self._timer: Optional[GridTimer] = None
        self._pub = self.create_publisher(PointCloud2, 'wave_radar/scan', qos.SENSOR)
        self.params = ValidatedParameters(self, PARAMETERS, self._apply)
        self.progress = SimProgressReporter(self)

    def _apply(self, values: Dict[str, Any], changed: set) -> None:
        waves = wave_settings_from_parameters(values)
        self._radar, settings, sea = radar_from_parameters(values, waves)
        self._centre_deg = polar_centre_deg(settings, sea, waves)
        self._schedule = period_schedule(settings.scan_period_s)
        self._period_ns = self._schedule.stamp_ns(1)
        if self._timer is not None:
            self._timer.destroy()
        # scan k when the clock reaches k x period (a quarter-period tick delayed each scan
        # by up to 0.6 s and ticked idle three times in four)
        self._timer = GridTimer(self, self._schedule.period_s, self._tick)
        shape = 'line' if self._centre_deg is None else \
            f'polar {settings.azimuths_deg(self._centre_deg).size} azimuths about {self._centre_deg:g} deg x'
        self.get_logger().info(f'radar on {sea.name}, seed {values["seed"]}: {shape} '
                               f'{settings.ranges_m.size} cells {settings.r_min_m:g}-{settings.range_m:g} m '
                               f'every {settings.scan_period_s:g} s')

    def _tick(self) -> None:
        now_ns = self.get_clock().now().nanoseconds
        if now_ns <= 0:   # sim time before the first /clock message
            return
        assert self._radar is not None and self._schedule is not None, 'the timer is created by _apply, after both'
        due = self._schedule.due(now_ns)
        for _stamp_ns, message in scan_messages(self._radar, due.indices, self._period_ns,
                                                self.params['launch_side'], self._centre_deg):
            self._pub.publish(message)
        # every scan due before the next one is out: the governed sim-time clock need not
        # wait for this node until the next scan's stamp
        self.progress.note(self._schedule.covered_until_ns())


def radar_from_parameters(values: Dict[str, Any], wave_settings: WaveSettings
                          ) -> Tuple[WaveRadar, RadarSettings, Any]:
    """(radar, its settings, the sea) the node's parameters make, the sea realised with
    ``wave_settings`` (the node: its direction parameters'; the trace test builds the same)."""
    settings = from_mapping(RadarSettings, {k: values[k] for k in RADAR_KEYS}, 'wave_radar parameters')
    sea = sea_from_parameters(values)
    return WaveRadar(realise_waves(sea, values['seed'], wave_settings), settings, seed=values['seed']), settings, sea


def polar_centre_deg(settings: RadarSettings, sea: Any, waves: WaveSettings) -> Optional[float]:
    """The polar sector's centre when the radar scans polar for this sea (the ``scan``
    setting resolved, MODEL.md §12.6), else None (line scans)."""
    systems = system_directions(sea, waves)
    return sector_centre_deg(settings, systems) if uses_polar_scan(settings, systems) else None


def scan_messages(radar: WaveRadar, indices: Iterable[int], period_ns: int, launch_side: str = 'port',
                  centre_deg: Optional[float] = None) -> List[Tuple[int, PointCloud2]]:
    """(stamp ns, message) of scans ``indices``, scan k stamped k x ``period_ns`` (what the node
    publishes; scripts/record_scenarios.py writes the window bags with it): line scans, or
    polar scans about ``centre_deg`` when it is given."""
    out = []
    for k in indices:
        if centre_deg is not None:
            polar = radar.polar_scan(k, centre_deg)
            out.append((k * period_ns, conversions.polar_scan_to_cloud(k * period_ns, polar,
                                                                       launch_side=launch_side)))
            continue
        scan = radar.scan(k)
        out.append((k * period_ns, conversions.radar_scan_to_cloud(k * period_ns, scan.range_m, scan.elevation_m,
                                                                   launch_side=launch_side)))
    return out


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(WaveRadarNode, args)


if __name__ == '__main__':
    sys.exit(main())
