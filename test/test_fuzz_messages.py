"""Fuzzing every message decoder a node runs on what it receives (hypothesis; no middleware):
no uncaught exception, no GO from bad input, and every error one line.

- ``advisory`` / ``launch_window`` DiagnosticStatus levels: ``message_fields.read_status``,
  the one decoder of every reader (bridge display, console, graph driver, bags), then the
  display's own rules (``BridgeView``): a malformed message is never shown as GO;
  ``entry_window`` (launch_dynamics' timed entry) of any window status;
- FPSO motion, Odometry + AccelStamped: ``message_fields.fpso_motion`` into the advisor's
  ``MotionWindow``: a non-finite sample is never accepted;
- the MRU adapter's Imu and Odometry: the decoding sits in the node's callbacks, so the
  smallest pure chain the callbacks run is fuzzed (``covariance_unavailable``,
  ``planar_twist``, ``MruToFpso.push_imu_orientation`` / ``push_heave_sway``, and the
  output messages ``fpso_motion_to_messages`` the node then publishes);
- wave-radar PointCloud2 scans: ``message_fields.radar_scan_fields`` into
  ``WindowPlanner.adopt_scan``: a refused scan is one line and never held;
- the ``sea_state`` input: ``message_fields.decode_input``: either a sea state inside
  SeaState's ranges with a usable seed, or a one-line error.

Each property prints how many cases it ran (``fuzz <name>: <n> cases``); the inverted cases
run the same properties on deliberately broken decoders, which must be caught.
"""
from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any, Callable

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue  # noqa: E402
from geometry_msgs.msg import AccelStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs.msg import Imu  # noqa: E402

from fuzz_support import CaseCounter, fuzz_settings, one_line, property_fails, run_property  # noqa: E402
from rescue_craft_sim.decision.advisory import motion_window_for  # noqa: E402
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402
from rescue_craft_sim.display.bridge_view import BridgeView  # noqa: E402
from rescue_craft_sim.live import message_fields  # noqa: E402
from rescue_craft_sim.live.message_fields import (SEA_STATE, ConversionError, SeaStateInput, decode_input,  # noqa: E402
                                                  entry_window, fpso_motion, planar_twist, radar_scan_fields,
                                                  read_status)
from rescue_craft_sim.ros import conversions  # noqa: E402
from rescue_craft_sim.sea.sea_states import HS_RANGE_M, TP_RANGE_S  # noqa: E402
from rescue_craft_sim.sea.wave_radar import RadarScan, RadarSettings  # noqa: E402
from rescue_craft_sim.vessel.mru import MruToFpso  # noqa: E402
from rescue_craft_sim.windows.launch_window import WindowPlanner, WindowSettings  # noqa: E402
from rescue_craft_sim.decision.advisory import load_advisor_settings  # noqa: E402

LEVELS = ('GO', 'CAUTION', 'NO-GO', 'STALE')
INT32 = (-2 ** 31, 2 ** 31 - 1)
UINT32 = (0, 2 ** 32 - 1)

# any float, the awkward ones often: NaN, infinities, huge, tiny, negative zero
wild_floats = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                        st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 1e-308, -0.0, 0.0, 1e200]),
                        st.floats(-1e3, 1e3))
sane_floats = st.floats(-50.0, 50.0, allow_nan=False)
stamp_sec = st.one_of(st.integers(*INT32), st.integers(0, 10 ** 6))
stamp_nanosec = st.one_of(st.integers(*UINT32), st.integers(0, 999_999_999))
texts = st.one_of(st.text(max_size=40), st.sampled_from(['<script>alert(1)</script>', 'GO', 'line\nbreak', '',
                                                         '\x00', 'nan', '1e400', '-1', '9' * 5000]))


@pytest.fixture(scope='module')
def policy():
    return load_limit_policy()


# ----------------------------------------------------------------------------- levels

def rclpy_status(level: bytes, message: str, values: dict) -> DiagnosticStatus:
    return DiagnosticStatus(level=level, name='fuzz', message=message,
                            values=[KeyValue(key=k, value=v) for k, v in values.items()])


# A reader may get what rclpy delivers (one byte), what a bag holds (an int), or garbage from a
# hand-made object: any level, values that are not KeyValues, fields that are missing.
any_level = st.one_of(st.binary(max_size=3), st.integers(-2 ** 70, 2 ** 70), st.none(), st.booleans(),
                      wild_floats, texts, st.sampled_from([b'\x00', b'\x01', b'\x02', b'\x03', b'\x04', b'\x09', 3, 4]))
value_dicts = st.dictionaries(texts, texts, max_size=6)


@st.composite
def statuses(draw) -> Any:
    kind = draw(st.sampled_from(['rclpy', 'bag', 'garbage']))
    message, values = draw(texts), draw(value_dicts)
    if kind == 'rclpy':
        return rclpy_status(bytes([draw(st.integers(0, 255))]), message, values)
    pairs = [SimpleNamespace(key=k, value=v) for k, v in values.items()]
    status = SimpleNamespace(level=draw(any_level), message=message, values=pairs, name='fuzz', hardware_id='')
    if kind == 'garbage':
        for name in draw(st.lists(st.sampled_from(['level', 'message', 'values']), max_size=2, unique=True)):
            delattr(status, name)
        if draw(st.booleans()) and hasattr(status, 'values'):
            status.values = draw(st.sampled_from([None, 5, 'kv', [1, 2], [SimpleNamespace(key='k')]]))
    return status


def level_code_of(status: Any) -> Any:
    level = getattr(status, 'level', None)
    if isinstance(level, (bytes, bytearray)) and len(level) == 1:
        return level[0]
    return level if isinstance(level, int) and not isinstance(level, bool) else None


def check_reader(decoder: Callable[[Any, str], Any], status: Any, policy_: Any) -> None:
    """The property every advisory reader holds, for ``decoder`` in place of read_status."""
    for what in ('advisory', 'launch_window'):
        try:
            level, reason, values, problem = decoder(status, what)
        except Exception as error:  # noqa: BLE001 - a reader that raises is the failure looked for
            raise AssertionError(f'the decoder raised {type(error).__name__}: {error}') from error
        assert level in LEVELS, level
        if level_code_of(status) not in (0, 1, 2, 3):
            assert level == 'STALE' and problem, (level, problem)
        if problem:
            one_line(problem, 'problem')
            assert level == 'STALE'
        view = BridgeView(policy_, heartbeat_timeout_s=2.0)
        (view.on_advisory if what == 'advisory' else view.on_launch_window)(level, reason, values,
                                                                            malformed=bool(problem))
        shown = view.snapshot(0.0)
        if problem:
            assert shown['level'] != 'GO' if what == 'advisory' else True
            window = shown.get('launch_window')
            assert window is None or window['level'] == 'STALE' or what == 'advisory'


def reader_property(decoder: Callable[[Any, str], Any], counter: CaseCounter, policy_: Any, examples: int,
                    shrink: bool = True) -> Callable[[], None]:
    @fuzz_settings(examples, shrink)
    @given(statuses())
    @example(rclpy_status(b'\x04', 'GO: level byte 4', {'level': 'GO'}))
    @example(SimpleNamespace(level=9, message='window', values=[]))
    @example(SimpleNamespace(level=b'', message='empty level', values=[]))
    @example(SimpleNamespace(level=True, message='a bool is no level', values=[]))
    @counter
    def test(status: Any) -> None:
        check_reader(decoder, status, policy_)
    return test


def test_fuzz_status_levels_every_reader(request, policy):
    counter = CaseCounter()
    run_property('status levels', reader_property(read_status, counter, policy, 200), counter, request)


def test_fuzz_status_levels_inverted_a_decoder_that_trusts_the_byte_is_caught(request, policy):
    def trusting(status: Any, what: str):   # reads any byte as a level: 4 -> a KeyError, b'' -> IndexError
        return message_fields.LEVEL_BY_CODE[status.level[0]], str(status.message), {}, ''
    failure = property_fails(reader_property(trusting, CaseCounter(), policy, 60, shrink=False))
    assert 'the decoder raised' in repr(failure)


@st.composite
def window_statuses(draw) -> DiagnosticStatus:
    keys = ('best_entry_s', 'valid_until_s', 'stamp_s', 'first_entry_s', 'level')
    numbers = st.one_of(st.floats(allow_nan=True).map(repr), texts, st.sampled_from(['1e400', 'inf', '-0']))
    values = draw(st.dictionaries(st.sampled_from(keys), numbers, max_size=5))
    return rclpy_status(bytes([draw(st.integers(0, 255))]), draw(texts), values)


def test_fuzz_window_status_for_timed_entry(request):
    counter = CaseCounter()

    @fuzz_settings(120)
    @given(window_statuses())
    @example(rclpy_status(b'\x07', 'go', {'best_entry_s': '12.0', 'valid_until_s': '20.0'}))
    @counter
    def test(status: DiagnosticStatus) -> None:
        try:
            entry = entry_window(status)
        except ConversionError as error:
            one_line(str(error))
            return
        if status.level[0] not in (0, 1, 2) or 'best_entry_s' not in {kv.key for kv in status.values}:
            assert not entry.fresh   # an unknown level or STALE never gives a timed entry
    run_property('window status (timed entry)', test, counter, request)


# ----------------------------------------------------------------------------- FPSO motion

@st.composite
def motion_pairs(draw, values=wild_floats):
    odom, accel = Odometry(), AccelStamped()
    sec, nanosec = draw(stamp_sec), draw(stamp_nanosec)
    odom.header.stamp.sec, odom.header.stamp.nanosec = sec, nanosec
    if draw(st.integers(0, 9)) == 0:   # now and then the halves disagree
        accel.header.stamp.sec, accel.header.stamp.nanosec = draw(stamp_sec), draw(stamp_nanosec)
    else:
        accel.header.stamp.sec, accel.header.stamp.nanosec = sec, nanosec
    p, o, t = odom.pose.pose.position, odom.pose.pose.orientation, odom.twist.twist
    p.x, p.y, p.z = draw(values), draw(values), draw(values)
    o.x, o.y, o.z, o.w = draw(values), draw(values), draw(values), draw(values)
    t.linear.y, t.linear.z, t.angular.x = draw(values), draw(values), draw(values)
    a = accel.accel
    a.linear.y, a.linear.z, a.angular.x = draw(values), draw(values), draw(values)
    return odom, accel


def test_fuzz_fpso_motion_into_the_advisor_window(request):
    counter = CaseCounter()
    settings = load_advisor_settings()

    @fuzz_settings(150)
    @given(motion_pairs(), st.sampled_from(['port', 'starboard']), st.sampled_from(['child', 'world']))
    @counter
    def test(pair, side: str, frame: str) -> None:
        odom, accel = pair
        try:
            t_s, displacement, velocity, acceleration = fpso_motion(odom, accel, 10.0, side, frame)
        except ConversionError as error:
            one_line(str(error))
            return
        window = motion_window_for(settings)
        accepted = window.add(t_s, displacement, velocity, acceleration, now_s=t_s)
        finite = all(np.all(np.isfinite(v)) for v in (displacement, velocity, acceleration))
        if not finite:
            assert not accepted, 'a non-finite FPSO motion sample was accepted'
        if not accepted:
            assert window.accepted == 0 and window.stale_reason(t_s) is not None
    run_property('fpso motion (Odometry + AccelStamped)', test, counter, request)


# ----------------------------------------------------------------------------- MRU adapter

@st.composite
def imu_messages(draw) -> Imu:
    imu = Imu()
    imu.header.stamp.sec, imu.header.stamp.nanosec = draw(stamp_sec), draw(stamp_nanosec)
    o = imu.orientation
    if draw(st.booleans()):   # a unit quaternion about x, the usual case, now and then scaled
        half = 0.5 * draw(st.floats(-3.2, 3.2))
        scale = draw(st.sampled_from([1.0, 1.0, 1.0, 20.0, 1.0005, 0.0]))
        o.x, o.y, o.z, o.w = scale * math.sin(half), 0.0, 0.0, scale * math.cos(half)
    else:
        o.x, o.y, o.z, o.w = draw(wild_floats), draw(wild_floats), draw(wild_floats), draw(wild_floats)
    imu.angular_velocity.x = draw(wild_floats)
    f = imu.linear_acceleration
    f.x, f.y, f.z = draw(wild_floats), draw(wild_floats), draw(wild_floats)
    for name in ('orientation_covariance', 'angular_velocity_covariance', 'linear_acceleration_covariance'):
        if draw(st.integers(0, 7)) == 0:
            getattr(imu, name)[0] = -1.0
    return imu


def mru_sequence():
    """A few MRU samples, each an (Imu, Odometry) pair sharing a stamp (or not), as the driver sends."""
    return st.lists(st.tuples(imu_messages(), motion_pairs().map(lambda pair: pair[0]), st.booleans()),
                    min_size=1, max_size=6)


def mru_node_chain(core: MruToFpso, imu: Imu, odom: Odometry, now_ns: Any) -> list:
    """What mru_adapter's callbacks do with one Imu and one Odometry: the published messages."""
    published = []
    for kind in ('imu', 'odom'):
        if kind == 'imu':
            if any(conversions.covariance_unavailable(getattr(imu, f'{name}_covariance'))
                   for name in ('orientation', 'angular_velocity', 'linear_acceleration')):
                continue
            o, f = imu.orientation, imu.linear_acceleration
            sample = core.push_imu_orientation(conversions.stamp_to_ns(imu.header.stamp), (o.x, o.y, o.z, o.w),
                                               imu.angular_velocity.x, (f.y, f.z), now_ns)
        else:
            p = odom.pose.pose.position
            v_y, v_z, _rate = planar_twist(odom)
            sample = core.push_heave_sway(conversions.stamp_to_ns(odom.header.stamp), (p.y, p.z), (v_y, v_z),
                                          now_ns)
        if core.last_rejection is not None:
            one_line(core.last_rejection, 'MRU rejection')
        if sample is not None:
            assert all(np.all(np.isfinite(v)) for v in (sample.displacement, sample.velocity, sample.acceleration)), \
                'a non-finite CoG sample would be published'
            published.append(conversions.fpso_motion_to_messages(sample.t_ns, sample.displacement, sample.velocity,
                                                                 sample.acceleration, 10.0))
    return published


def _imu(sec: int, roll_rad: float = 0.01, rate: float = 0.0, force=(0.0, 9.81)) -> Imu:
    imu = Imu()
    imu.header.stamp.sec = sec
    imu.orientation.x, imu.orientation.w = math.sin(roll_rad / 2), math.cos(roll_rad / 2)
    imu.angular_velocity.x = rate
    imu.linear_acceleration.y, imu.linear_acceleration.z = force
    return imu


def _odom(sec: int, heave_m: float = 0.0) -> Odometry:
    odom = Odometry()
    odom.header.stamp.sec = sec
    odom.pose.pose.orientation.w = 1.0
    odom.pose.pose.position.z = heave_m
    return odom


NEGATIVE_STAMPS = [(_imu(-3 + k, rate=0.01 * k), _odom(-3 + k, 0.1 * k), True) for k in range(3)]
HUGE_RATE = [(_imu(k, rate=1e200 * (k + 1)), _odom(k, 0.1 * k), True) for k in range(3)]


def test_fuzz_mru_imu_and_odometry(request):
    counter = CaseCounter()

    @fuzz_settings(120)
    @given(mru_sequence(), st.sampled_from([None, 0, 10 ** 9, 2 ** 62]))
    @example(NEGATIVE_STAMPS, None)   # stamps before 1970: a CoG sample with a negative stamp
    @example(HUGE_RATE, None)         # a roll rate whose square overflows
    @counter
    def test(samples, now_ns) -> None:
        core = MruToFpso((1.5, -2.0))
        for imu, odom, same_stamp in samples:
            if same_stamp:
                odom.header.stamp = imu.header.stamp
            mru_node_chain(core, imu, odom, now_ns)
    run_property('mru adapter (Imu + Odometry)', test, counter, request)


# ----------------------------------------------------------------------------- radar scans

RANGES = RadarSettings().ranges_m
FLOAT64 = 8


def _field(name: str, offset: int, datatype: int = FLOAT64, count: int = 1) -> SimpleNamespace:
    return SimpleNamespace(name=name, offset=offset, datatype=datatype, count=count)


@st.composite
def clouds(draw) -> SimpleNamespace:
    n = draw(st.one_of(st.just(RANGES.size), st.integers(0, 12), st.integers(RANGES.size - 3, RANGES.size + 3)))
    if draw(st.booleans()):
        ranges = RANGES[:n] if n <= RANGES.size else np.linspace(RANGES[0], 3 * RANGES[-1], n)
        elevation = 0.5 * np.sin(np.arange(n) * 0.3)
        points = np.stack([np.asarray(ranges, dtype=float), elevation], axis=1) if n else np.zeros((0, 2))
        for _ in range(draw(st.integers(0, 3))):   # plant a few awkward values
            if n:
                points[draw(st.integers(0, n - 1)), draw(st.integers(0, 1))] = draw(wild_floats)
        if draw(st.integers(0, 5)) == 0:
            points = points[::-1].copy()
        data = np.ascontiguousarray(points, dtype='<f8').tobytes()
    else:
        data = draw(st.binary(max_size=16 * 12 + 7))
    points_in_data = len(data) // 16
    fields = [_field('y', 0), _field('z', 8)]
    if draw(st.integers(0, 6)) == 0:
        fields = draw(st.sampled_from([[_field('x', 0), _field('z', 8)], [_field('y', 0, 7), _field('z', 8)],
                                       [_field('y', 0)], [], [_field('y', 8), _field('z', 0)],
                                       [_field('y', 0), _field('z', 8, count=2)]]))
    stamp_s = draw(st.one_of(st.just(100.0), st.floats(-1e3, 1e4), st.just(3700.0)))
    sec = int(math.floor(stamp_s))
    cloud = SimpleNamespace(header=SimpleNamespace(stamp=SimpleNamespace(sec=sec, nanosec=0)),
                            height=1, width=points_in_data, fields=fields, is_bigendian=False, point_step=16,
                            row_step=16 * points_in_data, data=data, is_dense=False)
    if draw(st.integers(0, 6)) == 0:
        setattr(cloud, draw(st.sampled_from(['height', 'width', 'point_step', 'is_bigendian'])),
                draw(st.sampled_from([0, 2, 7, 24, 10 ** 7, True])))
    return cloud


def check_scan_intake(decoder: Callable[[Any, str], Any], cloud: Any, planner: WindowPlanner) -> None:
    held = len(planner.scans)
    try:
        stamp, ranges, elevation = decoder(cloud, 'port')
    except ConversionError as error:
        one_line(str(error))
        planner.reject('malformed', str(error))
        return
    finite = bool(np.all(np.isfinite(ranges)) and np.all(np.isfinite(elevation)))
    accepted = planner.adopt_scan(RadarScan(stamp, ranges, elevation), now_s=100.0)
    if not accepted:
        one_line(planner.last_rejection, 'scan rejection')
        assert len(planner.scans) == held, 'a refused scan was held'
    else:
        assert finite and ranges.size >= 3, 'a non-finite or tiny scan was accepted'
        assert bool(np.all(np.diff(ranges) > 0)), 'a scan with ranges not increasing was accepted'
    status = planner.status()
    assert status.stale, 'a window status without any search must be STALE'


def scan_property(decoder: Callable[[Any, str], Any], counter: CaseCounter, examples: int,
                  shrink: bool = True) -> Callable[[], None]:
    config = None

    @fuzz_settings(examples, shrink)
    @given(clouds())
    @counter
    def test(cloud: Any) -> None:
        nonlocal config
        if config is None:
            from rescue_craft_sim.craft.parameters import load_launch_config
            config = load_launch_config('conventional')
        from rescue_craft_sim.sea.sea_states import sea_state_by_number
        planner = WindowPlanner(config, sea_state_by_number(3), lambda: 100.0,
                                settings=WindowSettings(horizon_s=5.0, ensemble_runs=2, ensemble_candidates=0))
        check_scan_intake(decoder, cloud, planner)
    return test


def test_fuzz_radar_scans_into_the_window_planner(request):
    counter = CaseCounter()
    run_property('radar scans (PointCloud2)', scan_property(radar_scan_fields, counter, 120), counter, request)


def test_fuzz_radar_scans_inverted_a_decoder_without_layout_checks_is_caught(request):
    def careless(cloud: Any, side: str):   # no layout or size checks: reshape fails on odd lengths
        data = np.frombuffer(bytes(cloud.data), dtype='<f8').reshape(-1, 2)
        return message_fields.stamp_to_s(cloud.header.stamp), data[:, 0], data[:, 1].copy()
    property_fails(scan_property(careless, CaseCounter(), 80, shrink=False))


def test_a_real_point_cloud_decodes_as_the_fuzzed_stand_ins_do():
    """The stand-ins above read as rclpy's PointCloud2 does (same attributes, same result)."""
    msg = conversions.radar_scan_to_cloud(100.0, RANGES, np.zeros(RANGES.size))
    stamp, ranges, elevation = radar_scan_fields(msg)
    assert stamp == 100.0 and ranges.tolist() == RANGES.tolist() and not elevation.any()


# ----------------------------------------------------------------------------- sea-state input

SEA_KEYS = ('hs_m', 'tp_s', 'gamma', 'spectrum', 'wind_mean_kn', 'wind_std_kn', 'seed', 'sea_name')


@st.composite
def sea_statuses(draw) -> DiagnosticStatus:
    good = {'hs_m': '3.25', 'tp_s': '9.7', 'gamma': '3.3', 'spectrum': 'ittc', 'wind_mean_kn': '24.5',
            'wind_std_kn': '1.25', 'seed': '7', 'sea_name': 'sea state 5'}
    values = dict(good)
    for key in draw(st.lists(st.sampled_from(SEA_KEYS), max_size=4, unique=True)):
        choice = draw(st.integers(0, 3))
        if choice == 0:
            del values[key]
        elif choice == 1:
            values[key] = draw(texts)
        else:
            values[key] = repr(draw(wild_floats)) if choice == 2 else str(draw(st.integers(-2 ** 70, 2 ** 70)))
    return rclpy_status(bytes([draw(st.integers(0, 255))]), draw(texts), values)


def sea_property(decoder: Callable[[str, Any], Any], counter: CaseCounter, examples: int,
                 shrink: bool = True) -> Callable[[], None]:
    @fuzz_settings(examples, shrink)
    @given(sea_statuses())
    @example(rclpy_status(b'\x00', 'sea', {'hs_m': '1e308', 'tp_s': '9.7', 'gamma': '3.3', 'spectrum': 'ittc',
                                           'wind_mean_kn': '0', 'wind_std_kn': '0', 'seed': '1'}))
    @example(rclpy_status(b'\x00', 'sea', {'hs_m': '2', 'tp_s': '9.7', 'gamma': '3.3', 'spectrum': 'ittc',
                                           'wind_mean_kn': '0', 'wind_std_kn': '0', 'seed': '-1'}))
    @example(rclpy_status(b'\x00', 'sea', {'hs_m': '2', 'tp_s': '9.7', 'gamma': '3.3', 'spectrum': 'ittc',
                                           'wind_mean_kn': '0', 'wind_std_kn': '0', 'seed': str(2 ** 64)}))
    @counter
    def test(status: DiagnosticStatus) -> None:
        try:
            decoded = decoder(SEA_STATE, status)
        except Exception as error:  # noqa: BLE001 - the node would crash on it
            raise AssertionError(f'decode_input raised {type(error).__name__}: {error}') from error
        assert isinstance(decoded, SeaStateInput)
        if decoded.sea is None:
            one_line(decoded.error or '', 'sea_state error')
            return
        sea = decoded.sea
        assert HS_RANGE_M[0] <= sea.hs_m <= HS_RANGE_M[1] and TP_RANGE_S[0] <= sea.tp_s <= TP_RANGE_S[1]
        assert 0 <= decoded.seed <= 2 ** 63 - 1, f'seed {decoded.seed} is no realisation seed'
        np.random.default_rng(decoded.seed)   # what a consumer does with it
    return test


def test_fuzz_sea_state_input(request):
    counter = CaseCounter()
    run_property('sea_state input', sea_property(decode_input, counter, 150), counter, request)


def test_fuzz_sea_state_inverted_a_decoder_that_skips_the_ranges_is_caught(request):
    def unchecked(topic: str, status: Any):   # takes the numbers as they come, no SeaState rules
        values = message_fields.values_dict(status)
        sea = SimpleNamespace(hs_m=float(values['hs_m']), tp_s=float(values['tp_s']))
        return SeaStateInput(sea, int(values['seed']))   # type: ignore[arg-type]
    property_fails(sea_property(unchecked, CaseCounter(), 60, shrink=False))
