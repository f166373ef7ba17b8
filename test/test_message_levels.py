"""Reading DiagnosticStatus levels, on the pure core (no middleware): rescue_craft_sim.live.message_fields.

One decoder for every reader (bridge display, console, graph driver, bag and replay readers):
GO / CAUTION / NO-GO / STALE for the message constants 0..3, and STALE with a reason naming
the level for anything else; it never raises. A message object here is a plain namespace,
as rosbags gives them (rclpy's levels are bytes, rosbags' ints: both are read).
"""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from rescue_craft_sim.live.message_fields import (entry_window, level_name, read_status, several_writers,
                                             status_fields)


def status(level, message='GO: launch now', **values):
    return SimpleNamespace(level=level, message=message,
                           values=[SimpleNamespace(key=k, value=v) for k, v in values.items()])


@pytest.mark.parametrize('level, name', [(0, 'GO'), (1, 'CAUTION'), (2, 'NO-GO'), (3, 'STALE'),
                                         (b'\x00', 'GO'), (b'\x01', 'CAUTION'), (b'\x02', 'NO-GO'),
                                         (b'\x03', 'STALE')])
def test_the_four_levels_by_their_codes_as_bytes_or_ints(level, name):
    assert level_name(level) == name
    reading = read_status(status(level, f'{name}: fine'))
    assert (reading.level, reading.reason, reading.problem) == (name, f'{name}: fine', '')


@pytest.mark.parametrize('level, shown', [(4, '4'), (9, '9'), (255, '255'), (-1, '-1'), (b'\x04', '4'),
                                          (b'\x09', '9'), (b'', "b''"), (b'\x00\x01', "b'\\x00\\x01'"),
                                          ('GO', "'GO'"), (None, 'None'), (True, 'True')])
def test_any_other_level_is_stale_with_a_reason_naming_it_never_an_exception(level, shown):
    assert level_name(level) == 'STALE'
    reading = read_status(status(level, 'GO: launch now', stamp_s='12.000000'))
    assert reading.level == 'STALE'
    assert reading.problem == f'unknown advisory level {shown}'
    assert reading.reason == f'STALE: unknown advisory level {shown}'
    assert reading.values == {'stamp_s': '12.000000'}
    assert 'launch now' not in reading.reason             # the unknown message's own words are not shown
    assert status_fields(status(level)) == ('STALE', f'STALE: unknown advisory level {shown}', {})


def test_the_reason_names_the_topic_read():
    level, reason, _ = status_fields(status(9, 'launch now'), 'launch_window')
    assert (level, reason) == ('STALE', 'STALE: unknown launch_window level 9')


def test_an_unreadable_message_is_stale_not_an_exception():
    broken = SimpleNamespace(level=0, message='GO: fine', values=[object()])   # a value without key/value
    reading = read_status(broken)
    assert reading.level == 'STALE' and reading.problem.startswith('unreadable advisory')
    assert read_status(SimpleNamespace()).level == 'STALE'                  # no fields at all


def test_a_timed_entry_window_of_an_unknown_level_gives_no_entry():
    window = status(9, 'launch now, hold, enter the water in 20 s', best_entry_s='50.000000',
                    valid_until_s='55.000000', stamp_s='30.000000')
    assert not entry_window(window).fresh and entry_window(window).best_entry_s is None


def test_more_than_one_writer_is_a_reason_for_stale():
    assert several_writers(None) is None and several_writers(0) is None and several_writers(1) is None
    assert several_writers(2) == 'two advisory publishers: cannot tell which is current'
    assert several_writers(3, 'launch_window') == '3 launch_window publishers: cannot tell which is current'
