"""bag_compare: recorded vs replayed messages, exact but for the floating-point last digits."""
from __future__ import annotations

import json

from rescue_craft_sim.bags.compare import difference, first_difference
from rescue_craft_sim.bags.reader import jazzy_typestore

ACCEL = 'geometry_msgs/msg/AccelStamped'


def accel_cdr(y: float, frame: str = 'world', sec: int = 5) -> bytes:
    store = jazzy_typestore()
    msg_type = store.types[ACCEL]
    header = store.types['std_msgs/msg/Header'](stamp=store.types['builtin_interfaces/msg/Time'](sec=sec, nanosec=0),
                                                 frame_id=frame)
    vector = store.types['geometry_msgs/msg/Vector3']
    accel = store.types['geometry_msgs/msg/Accel'](linear=vector(x=0.0, y=y, z=-9.81),
                                                   angular=vector(x=0.0, y=0.0, z=0.0))
    return bytes(store.serialize_cdr(msg_type(header=header, accel=accel), ACCEL))


def test_last_digit_differences_match_and_real_ones_do_not():
    assert first_difference([accel_cdr(1.2345)], [accel_cdr(1.2345 * (1 + 3e-8))], ACCEL) is None
    found = first_difference([accel_cdr(1.2345)], [accel_cdr(1.2345 * (1 + 1e-4))], ACCEL)
    assert found is not None and 'linear.y' in found


def test_everything_that_is_not_a_float_must_be_equal():
    assert 'frame_id' in first_difference([accel_cdr(1.0)], [accel_cdr(1.0, frame='map')], ACCEL)
    assert 'sec' in first_difference([accel_cdr(1.0)], [accel_cdr(1.0, sec=6)], ACCEL)
    assert 'messages' in first_difference([accel_cdr(1.0)], [], ACCEL)


def test_numbers_inside_strings_json_and_nan():
    event = {'t_s': 12.5, 'kind': 'finished', 'detail': {'peak_g': 0.2761234567, 'status': 'ok'}}
    close = json.dumps({**event, 'detail': {'peak_g': 0.2761234567 * (1 + 1e-9), 'status': 'ok'}})
    assert difference(json.dumps(event), close) is None
    assert difference(json.dumps(event), json.dumps({**event, 'kind': 'aborted'})) is not None
    assert difference('0.2500000001', '0.25') is None and difference('0.26', '0.25') is not None
    assert difference('GO', 'NO-GO') is not None
    assert difference(float('nan'), float('nan')) is None and difference(float('nan'), 0.0) is not None
