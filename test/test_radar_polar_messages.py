"""The polar radar scan as a message (MODEL.md §12.6), offline: no node, no middleware.

- a polar scan sent as the wave_radar node sends it (an organised PointCloud2, fields x, y, z)
  reads back as the very scan (ranges, azimuths, centre, elevations, NaN included), on either
  side and for a sector across 180°; a line scan still reads back as a line scan;
- the decoder refuses a polar cloud above ``MAX_POLAR_SCAN_CELLS`` before it makes an array, and
  one whose cells are not a polar grid; the planner's intake refuses bad bearings, shapes,
  ranges, NaN and implausible elevations, each counted by cause, one line each;
- the node's planner, fed the decoded scans, makes the forecast ``rescue-craft-sim window``
  makes of the same scans (the same directional fit, settings and directions);
- the node's default stays the line for a long-crested sea from one direction (recorded bags
  and studies unchanged), polar for a short-crested one; graph passes the directions on.
"""
from __future__ import annotations

import argparse
import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from rescue_craft_sim.cli.commands import graph as graph_command
from rescue_craft_sim.live.clock import ManualClock
from rescue_craft_sim.live.message_fields import ConversionError, polar_scan_fields, radar_cloud_scan
from rescue_craft_sim.live.window import WindowCore, load_window_node_settings
from rescue_craft_sim.ros import conversions
from rescue_craft_sim.ros.nodes.wave_radar import polar_centre_deg, scan_messages
from rescue_craft_sim.sea.sea_states import sea_state_by_number
from rescue_craft_sim.sea.wave_radar import PolarScan, RadarScan, WaveRadar, load_radar_settings
from rescue_craft_sim.sea.waves import load_wave_settings, realise_waves
from rescue_craft_sim.windows.directional_fit import polar_forecast
from rescue_craft_sim.windows.launch_window import forecast_from
from rescue_craft_sim.windows.wave_prediction import MAX_POLAR_SCAN_CELLS, scan_fault

SEA = sea_state_by_number('3')
DIRECTIONS = {'direction_deg': 60.0, 'spreading_n': 4.0}
SHORT_RADAR = {'scan_period_s': 1.0, 'r_min_m': 20.0, 'range_m': 800.0}   # as the node tests' short radar
WAVES = dataclasses.replace(load_wave_settings(), **DIRECTIONS)


def short_radar(waves=WAVES, seed: int = 5) -> WaveRadar:
    return WaveRadar(realise_waves(SEA, seed, waves), load_radar_settings(overrides=SHORT_RADAR), seed=seed)


def polar_cloud(n_az: int, n_r: int, points: np.ndarray = None) -> SimpleNamespace:
    """A polar PointCloud2 as the decoder reads it (attribute access only, as rosbags objects)."""
    data = np.zeros((n_az * n_r, 3)) if points is None else points
    fields = [SimpleNamespace(name=name, offset=8 * i, datatype=8, count=1) for i, name in enumerate('xyz')]
    return SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=10, nanosec=0)), height=n_az,
                           width=n_r, fields=fields, is_bigendian=False, point_step=24, row_step=24 * n_r,
                           data=np.ascontiguousarray(data, dtype='<f8').tobytes(), is_dense=True)


@pytest.mark.parametrize('side, centre_deg', [('port', 60.0), ('starboard', 60.0), ('port', 180.0), ('port', -90.0)])
def test_a_polar_scan_reads_back_as_the_very_scan(side, centre_deg):
    scan = short_radar().polar_scan(7, centre_deg)
    scan.elevation_m[3, 5] = np.nan                               # a cell without return travels as NaN
    message = conversions.polar_scan_to_cloud(7_000_000_000, scan, launch_side=side)
    assert message.header.frame_id == 'world' and [f.name for f in message.fields] == ['x', 'y', 'z']
    assert (message.height, message.width) == scan.elevation_m.shape and not message.is_dense
    back = conversions.radar_cloud_scan(message, side)
    assert isinstance(back, PolarScan) and back.stamp_s == 7.0
    assert np.array_equal(back.range_m, scan.range_m) and np.array_equal(back.azimuth_deg, scan.azimuth_deg)
    assert back.centre_deg == scan.centre_deg
    assert np.array_equal(back.elevation_m, scan.elevation_m, equal_nan=True)
    # REP-103: the cell on the launch side's beam (α = 90°) lies at +y for a port davit, -y for starboard
    points = np.frombuffer(bytes(message.data), dtype='<f8').reshape(scan.azimuth_deg.size, -1, 3)
    i = int(np.argmin(np.abs(scan.azimuth_deg - 90.0)))
    if scan.azimuth_deg[i] == 90.0:
        assert np.sign(points[i, 0, 1]) == (1.0 if side == 'port' else -1.0)
    # a starboard cloud read as a port one is another sector (mirrored), never the same scan
    if side == 'starboard':
        assert not np.array_equal(conversions.radar_cloud_scan(message, 'port').azimuth_deg, scan.azimuth_deg)


def test_a_line_scan_still_reads_back_as_a_line_scan():
    radar = short_radar()
    [(stamp_ns, message)] = scan_messages(radar, [4], 1_000_000_000)
    back = radar_cloud_scan(message)
    line = radar.scan(4)
    assert stamp_ns == 4_000_000_000 and isinstance(back, RadarScan)
    assert np.array_equal(back.range_m, line.range_m) and np.array_equal(back.elevation_m, line.elevation_m)
    [(_stamp, polar)] = scan_messages(radar, [4], 1_000_000_000, centre_deg=60.0)
    assert isinstance(radar_cloud_scan(polar), PolarScan)


def test_the_decoder_refuses_a_huge_or_scrambled_polar_cloud():
    n_r = 174
    n_az = MAX_POLAR_SCAN_CELLS // n_r + 1
    with pytest.raises(ConversionError, match=f'{n_az * n_r} points: more than {MAX_POLAR_SCAN_CELLS}'):
        polar_scan_fields(polar_cloud(n_az, n_r))
    scan = short_radar().polar_scan(3, 60.0)
    good = np.frombuffer(bytes(conversions.polar_scan_to_cloud(3.0, scan).data), dtype='<f8').reshape(-1, 3).copy()
    shape = scan.elevation_m.shape
    assert isinstance(polar_scan_fields(polar_cloud(*shape, good)), PolarScan)
    moved = good.copy()
    moved[shape[1] * 4 + 9, :2] *= 1.01                         # one cell 1 % off its range
    with pytest.raises(ConversionError, match=r'not a polar grid: cell \(row 4, column 9\)'):
        polar_scan_fields(polar_cloud(*shape, moved))
    with pytest.raises(ConversionError, match='not a polar grid'):   # rows and columns swapped
        polar_scan_fields(polar_cloud(shape[1], shape[0], good))
    lost = good.copy()
    lost[17, 0] = np.nan
    with pytest.raises(ConversionError, match='1 cells with a non-finite position'):
        polar_scan_fields(polar_cloud(*shape, lost))
    short = polar_cloud(*shape, good)
    short.point_step = 16
    with pytest.raises(ConversionError, match='point_step 16, expected 24'):
        polar_scan_fields(short)


def polar(azimuths=None, ranges=None, elevation=None, centre=None, stamp_s: float = 100.0) -> PolarScan:
    azimuths = np.arange(30.0, 151.0, 2.0) if azimuths is None else np.asarray(azimuths, dtype=float)
    ranges = 200.0 + 7.5 * np.arange(40) if ranges is None else np.asarray(ranges, dtype=float)
    elevation = 0.3 * np.ones((azimuths.size, ranges.size)) if elevation is None else elevation
    return PolarScan(stamp_s, ranges, azimuths, elevation, float(azimuths[azimuths.size // 2]) if centre is None
                     else centre)


def with_elevation(value: float) -> PolarScan:
    scan = polar()
    scan.elevation_m[2, 3] = value
    return scan


@pytest.mark.parametrize('scan, cause, words', [
    (polar(azimuths=[90.0]), 'cells', '1 azimuths: fewer than 2'),
    (polar(azimuths=np.arange(0.0, 120.0, 0.5), ranges=200.0 + 7.5 * np.arange(200)), 'cells',
     '240 x 200 cells: more than 32768'),
    (polar(elevation=np.zeros((3, 4))), 'cells', 'elevations of shape (3, 4) for 61 azimuths x 40 ranges'),
    (polar(azimuths=np.arange(150.0, 29.0, -2.0)), 'bearings', 'azimuths not increasing'),
    (polar(azimuths=np.r_[np.arange(30.0, 90.0, 2.0), np.arange(90.0, 151.0, 3.0)]), 'bearings',
     'not evenly stepped'),
    (polar(azimuths=np.arange(0.0, 400.0, 10.0)), 'bearings', 'more than a full turn'),
    (polar(centre=10.0), 'bearings', 'sector centre 10 deg is not the middle azimuth 90 deg'),
    (polar(azimuths=[np.nan, 1.0, 2.0]), 'bearings', 'non-finite azimuths'),
    (polar(ranges=-200.0 + 7.5 * np.arange(40)), 'ranges', 'negative range'),
    (polar(ranges=np.r_[200.0 + 7.5 * np.arange(39), 600.0]), 'ranges', 'not evenly spaced'),
    (with_elevation(np.nan), 'non_finite', '1 non-finite elevations (no return)'),
    (with_elevation(45.0), 'implausible', 'elevation 45 m beyond 30 m'),
])
def test_the_intake_refuses_a_polar_scan_no_radar_makes(scan, cause, words):
    assert scan_fault(polar()) is None
    fault = scan_fault(scan)
    assert fault is not None and fault.cause == cause and words in fault.reason, fault
    assert '\n' not in fault.reason
    core = WindowCore(load_window_node_settings({'sea_state_input': 'parameters'}), SEA, ManualClock())
    assert not core.on_scan(scan)
    assert core.planner.rejected[cause] == 1 and core.planner.last_rejection == fault.reason
    assert core.planner.scans == [] and core.planner.keeper.last_valid_input_s is None   # not held, not fresh


def test_the_node_fits_the_decoded_polar_scans_as_the_window_command_does():
    radar = short_radar()
    centre = polar_centre_deg(radar.settings, SEA, WAVES)
    assert centre == 60.0                                          # the wind sea's mean direction
    clock = ManualClock()
    core = WindowCore(load_window_node_settings({'seed': 5, 'history_s': 30.0, 'sea_state_input': 'parameters'}),
                      SEA, clock, directions=DIRECTIONS)
    for k, message in scan_messages(radar, range(1, 32), 1_000_000_000, centre_deg=centre):
        clock.set(k * 1e-9)
        assert core.on_scan(conversions.radar_cloud_scan(message)), core.planner.last_rejection
    live = forecast_from(core.planner.snapshot())
    settings = dataclasses.replace(core.planner.prediction_settings, history_s=30.0)
    offline = polar_forecast(radar.polar_history(31.0, 30.0, centre), radar.settings, SEA, settings, WAVES)
    assert live.forecast.fit == 'directional' and live.forecast.sector_deg == (60.0, 60.0)
    assert np.array_equal(live.forecast.field.direction_deg, offline.field.direction_deg)
    np.testing.assert_allclose(live.forecast.field.amplitude_m, offline.field.amplitude_m, rtol=1e-9, atol=1e-12)
    assert not live.forecast.field.is_beam and type(live.rao).__name__ == 'DirectionalRaoTable'
    # the long-crested fit, as --fit long-crested: v4's line fit of the central ray
    core.on_parameters(load_window_node_settings({'seed': 5, 'history_s': 30.0, 'fit': 'long-crested',
                                                  'sea_state_input': 'parameters'}), SEA, {'fit'})
    crested = forecast_from(core.planner.snapshot())
    assert crested.forecast.fit == 'long-crested' and np.all(crested.forecast.field.direction_deg == 60.0)


def test_the_line_stays_the_default_for_a_long_crested_sea_from_one_direction():
    settings = load_radar_settings()
    assert polar_centre_deg(settings, SEA, load_wave_settings()) is None           # v4's beam sea: the line
    head = dataclasses.replace(load_wave_settings(), direction_deg=0.0)
    assert polar_centre_deg(settings, SEA, head) is None                          # long-crested from one direction
    assert polar_centre_deg(settings, SEA, WAVES) == 60.0                         # short-crested: polar
    assert polar_centre_deg(dataclasses.replace(settings, scan='line'), SEA, WAVES) is None


def test_graph_windows_takes_the_sea_directions():
    parser = argparse.ArgumentParser()
    graph_command.add_arguments(parser)
    args = parser.parse_args(['--windows', '--wave-dir', '60', '--spreading', '4'])
    graph_command._check(args)                                     # no longer refused
    params = graph_command._node_params(args)
    for node in ('wave_radar', 'launch_window', 'fpso_motion'):
        assert params[node]['direction_deg'] == 60.0 and params[node]['spreading_n'] == 4.0, node
