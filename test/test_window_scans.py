"""Radar scans are validated before any work (pure core, no middleware).

The decoder (``message_fields.radar_scan_fields``) refuses a malformed PointCloud2 by its
layout and size before it makes an array; the points a search fits, and the planner holds,
are bounded; the planner's intake
(``wave_prediction.scan_fault``, ``WindowPlanner.adopt_scan``) refuses a scan whose
contents no radar makes: too few or too many cells, ranges that are not finite, positive,
increasing and evenly spaced, non-finite or implausible elevations, a stamp older than the
input stale limit or ahead of the clock. Each refusal is one line, counted by cause; a
refused scan neither keeps the input fresh nor blocks the good scans after it.
"""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from rescue_craft_sim.windows.launch_window import WindowPlanner, WindowSettings
from rescue_craft_sim.live.message_fields import ConversionError, radar_scan_fields
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.windows.wave_prediction import (MAX_ELEVATION_M, MAX_FIT_POINTS, MAX_SCAN_CELLS, MIN_SCAN_CELLS,
                                              SCAN_REJECTIONS, RadarHistoryError, check_radar_history,
                                              scan_fault)
from rescue_craft_sim.sea.wave_radar import RadarScan, RadarSettings, WaveRadar
from rescue_craft_sim.sea.waves import realise_waves

FLOAT64 = 8   # sensor_msgs/PointField.FLOAT64
RANGES = RadarSettings().ranges_m


def good_scan(stamp_s: float = 100.0, ranges: np.ndarray = RANGES) -> RadarScan:
    return RadarScan(stamp_s, np.array(ranges, dtype=float), 0.5 * np.sin(0.1 * np.arange(len(ranges))))


def cloud(points: np.ndarray, stamp_s: float = 100.0, **changes) -> SimpleNamespace:
    """A PointCloud2 as the decoder reads it (attribute access only, as rosbags objects)."""
    data = np.ascontiguousarray(points, dtype='<f8').tobytes()
    n = len(data) // 16
    fields = [SimpleNamespace(name='y', offset=0, datatype=FLOAT64, count=1),
              SimpleNamespace(name='z', offset=8, datatype=FLOAT64, count=1)]
    message = SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=int(stamp_s), nanosec=0)),
                              height=1, width=n, fields=fields, is_bigendian=False, point_step=16,
                              row_step=16 * n, data=data, is_dense=True)
    for key, value in changes.items():
        setattr(message, key, value)
    return message


def test_the_shipped_radar_lies_well_inside_the_bounds():
    assert MIN_SCAN_CELLS < RANGES.size < MAX_SCAN_CELLS / 10
    assert scan_fault(good_scan()) is None
    assert scan_fault(good_scan(), now_s=100.5, max_age_s=7.5, future_tolerance_s=1.0) is None


def test_the_decoder_reads_a_good_cloud():
    points = np.stack([RANGES, np.zeros(RANGES.size)], axis=1)
    stamp, ranges, elevation = radar_scan_fields(cloud(points))
    assert stamp == 100.0 and ranges.tolist() == RANGES.tolist() and elevation.size == RANGES.size


@pytest.mark.parametrize('changes, named', [
    ({'data': b'\0' * (16 * 10 + 5)}, 'not a multiple of point_step 16'),
    ({'point_step': 24}, 'point_step'),
    ({'is_bigendian': True}, 'big-endian'),
    ({'width': 7}, 'width x height'),
    ({'fields': [SimpleNamespace(name='x', offset=0, datatype=FLOAT64, count=1),
                 SimpleNamespace(name='z', offset=8, datatype=FLOAT64, count=1)]}, 'fields'),
    ({'fields': [SimpleNamespace(name='y', offset=0, datatype=7, count=1),
                 SimpleNamespace(name='z', offset=8, datatype=FLOAT64, count=1)]}, 'fields'),
    ({'fields': [SimpleNamespace(name='y', offset=0, datatype=FLOAT64, count=1)]}, 'fields'),
])
def test_a_malformed_cloud_is_one_line_naming_the_fault(changes, named):
    points = np.stack([RANGES[:10], np.zeros(10)], axis=1)
    with pytest.raises(ConversionError, match=named) as caught:
        radar_scan_fields(cloud(points, **changes))
    assert '\n' not in str(caught.value) and str(caught.value).startswith('wave radar scan:')


def test_a_huge_cloud_is_refused_before_an_array_is_made():
    class Data(bytes):
        """Counts what the decoder does with the payload: only its length may be read."""
        touched = False

        def __iter__(self):
            Data.touched = True
            return super().__iter__()

        def __bytes__(self):
            Data.touched = True
            return memoryview(self).tobytes()

    n = 1_000_000
    huge = cloud(np.zeros((1, 2)), width=n, row_step=16 * n, data=Data(b'\0' * (16 * n)))
    with pytest.raises(ConversionError, match=f'{n} points: more than {MAX_SCAN_CELLS}'):
        radar_scan_fields(huge)
    assert not Data.touched


@pytest.mark.parametrize('scan, cause, named', [
    (good_scan(ranges=RANGES[:3]), 'cells', f'3 cells: fewer than {MIN_SCAN_CELLS}'),
    (RadarScan(100.0, np.arange(MAX_SCAN_CELLS + 1.0) * 7.5, np.zeros(MAX_SCAN_CELLS + 1)), 'cells',
     f'more than {MAX_SCAN_CELLS}'),
    (RadarScan(100.0, RANGES, np.zeros(RANGES.size - 1)), 'cells', 'elevations for'),
    (good_scan(ranges=RANGES[::-1]), 'ranges', 'not increasing'),
    (good_scan(ranges=np.r_[RANGES[:5], RANGES[6], RANGES[5], RANGES[7:]]), 'ranges', 'not increasing'),
    (good_scan(ranges=np.r_[RANGES[:5], RANGES[5] + 1.0, RANGES[6:]]), 'ranges', 'evenly spaced'),
    (good_scan(ranges=np.r_[np.nan, RANGES[1:]]), 'ranges', 'non-finite'),
    (good_scan(ranges=np.r_[RANGES[:-1], np.inf]), 'ranges', 'non-finite'),
    (good_scan(ranges=-RANGES[::-1]), 'ranges', 'negative'),
    (RadarScan(100.0, RANGES, np.r_[np.nan, np.zeros(RANGES.size - 1)]), 'non_finite', '1 non-finite'),
    (RadarScan(100.0, RANGES, np.r_[np.zeros(RANGES.size - 1), np.inf]), 'non_finite', 'non-finite'),
    (RadarScan(100.0, RANGES, np.r_[1e6, np.zeros(RANGES.size - 1)]), 'implausible',
     f'beyond {MAX_ELEVATION_M:g} m'),
    (good_scan(stamp_s=math.nan), 'stamp', 'stamp'),
])
def test_a_scan_no_radar_makes_is_refused_by_cause(scan, cause, named):
    fault = scan_fault(scan)
    assert fault is not None and fault.cause == cause and cause in SCAN_REJECTIONS
    assert named in fault.reason and '\n' not in fault.reason, fault.reason


def test_age_and_future_stamps_are_judged_against_the_clock():
    scan = good_scan(stamp_s=100.0)
    old = scan_fault(scan, now_s=200.0, max_age_s=7.5, future_tolerance_s=1.0)
    assert old is not None and old.cause == 'too_old' and '100.0 s old' in old.reason
    ahead = scan_fault(scan, now_s=100.0 - 3600.0, max_age_s=7.5, future_tolerance_s=1.0)
    assert ahead is not None and ahead.cause == 'future_stamp' and 'ahead of the clock' in ahead.reason
    assert scan_fault(scan, now_s=99.5, max_age_s=7.5, future_tolerance_s=1.0) is None   # within tolerance
    assert scan_fault(scan, now_s=None, max_age_s=7.5, future_tolerance_s=1.0) is None   # no clock yet
    again = scan_fault(scan, newest_s=100.0)
    assert again is not None and again.cause == 'out_of_order'


def planner(clock) -> WindowPlanner:
    return WindowPlanner(load_launch_config('conventional'), sea_state_by_number(3), clock,
                         settings=WindowSettings(horizon_s=5.0, ensemble_runs=2, ensemble_candidates=0))


def test_a_future_stamp_is_dropped_and_does_not_block_the_scans_after_it():
    clock = {'t': 100.0}
    p = planner(lambda: clock['t'])
    radar = WaveRadar(realise_waves(sea_state_by_number(3), 2), RadarSettings(), seed=2)
    assert p.adopt_scan(radar.scan(40), now_s=100.0)                          # stamp 100 s
    ahead = radar.scan(40 + 1440)                                             # stamped +1 h
    assert not p.adopt_scan(ahead, now_s=100.5)
    assert p.rejected['future_stamp'] == 1 and 'ahead of the clock' in p.last_rejection
    for k in range(41, 45):                                                   # later good scans flow
        clock['t'] = 2.5 * k
        assert p.adopt_scan(radar.scan(k), now_s=clock['t'])
    assert p.keeper.last_valid_input_s == 110.0 and len(p.scans) == 5
    clock['t'] = 119.0                                                        # and the age check works
    assert p.status().stale and 'old' in p.status().reason


def test_every_refused_scan_is_counted_and_never_keeps_the_input_fresh():
    clock = {'t': 100.0}
    p = planner(lambda: clock['t'])
    assert p.adopt_scan(good_scan(100.0), now_s=100.0)
    bad = [good_scan(102.5, ranges=RANGES[:3]), good_scan(105.0, ranges=RANGES[::-1]),
           RadarScan(107.5, RANGES, np.full(RANGES.size, 1e6)),
           RadarScan(110.0, RANGES, np.full(RANGES.size, np.nan)), good_scan(10.0)]
    for scan in bad:
        clock['t'] = max(clock['t'], scan.stamp_s)
        assert not p.adopt_scan(scan, now_s=clock['t'])
    assert {cause: n for cause, n in p.rejected.items() if n} == {
        'cells': 1, 'ranges': 1, 'implausible': 1, 'non_finite': 1, 'too_old': 1}
    assert p.keeper.last_valid_input_s == 100.0 and len(p.scans) == 1
    assert p.radar_settings.ranges_m.size == RANGES.size                     # the geometry is the good scan's
    p.reject('malformed', 'wave radar scan: data length 21 bytes is not a multiple of point_step 16')
    assert p.rejected['malformed'] == 1 and p.last_rejection.startswith('wave radar scan: data length')


def test_a_future_motion_sample_does_not_block_the_motion_source():
    clock = {'t': 100.0}
    p = WindowPlanner(load_launch_config('conventional'), sea_state_by_number(3), lambda: clock['t'],
                      source='motion')
    zero = np.zeros(3)
    assert p.add_motion(100.0, zero, zero, zero, now_s=100.0)
    assert not p.add_motion(3700.0, zero, zero, zero, now_s=100.0)
    assert p.rejected['future_stamp'] == 1
    assert p.add_motion(100.1, zero, zero, zero, now_s=100.1)
    assert p.keeper.last_valid_input_s == pytest.approx(100.1)


def test_the_points_a_search_would_fit_are_bounded_and_the_planner_holds_no_more():
    clock = {'t': 0.0}
    p = WindowPlanner(load_launch_config('conventional'), sea_state_by_number(3), lambda: clock['t'],
                      settings=WindowSettings(horizon_s=5.0, ensemble_runs=2, ensemble_candidates=0))
    wide = 200.0 + 7.5 * np.arange(4000)                                    # allowed per scan ...
    for k in range(60):                                                     # ... but 60 of them: 240 000 points
        clock['t'] = 2.5 * k
        assert p.adopt_scan(RadarScan(clock['t'], wide, np.zeros(wide.size)), now_s=clock['t'])
    assert sum(s.range_m.size for s in p.scans) <= 2 * MAX_FIT_POINTS      # held: bounded
    reason = p.history_shortfall()
    assert reason.startswith('too many radar points for a fit') and str(MAX_FIT_POINTS) in reason
    assert p.status().stale and 'too many radar points' in p.status().reason
    with pytest.raises(RadarHistoryError, match='too many radar points'):
        check_radar_history(p.scans, 2.5, 120.0)
