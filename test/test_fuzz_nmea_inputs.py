"""Fuzzing the two sentence inputs from the ship (hypothesis; no middleware, the pure cores
the nodes call on every datagram): the gyro and MRU lines into ``ship_sensors``
(``nmea/sensor_sentences.decode_line``, ``vessel/ship_sensors.ShipSensors.feed_datagram``)
and the ACN acknowledge / silence commands into ``bridge_alerts``
(``nmea/alert_sentences.parse_acn``, ``live/bridge_alerts.BridgeAlerts.receive``).

Cases: arbitrary bytes, valid sentences with a wrong checksum, cut short, with one character
changed, with fields that are not numbers (``1_0``, ``1e2``, ``0x1F``, ``-FFF`` in a TSS1 hex
field), out of range, and valid sentences of other kinds or for another system. The
properties:

- nothing raises; every line is either accepted or counted under one cause and dropped;
- a refused line is never acted on: no output, the sensor's freshness not renewed, no alert's
  state, priority or revision changed, no answer sent;
- what is accepted is what an independent decoder written here (strict grammar, its own
  checksum) accepts, with the hand-computed values (scale factors and signs of
  docs/bridge_alerts.md); an accepted ACN moves the alert as the state table says.

The nodes' UDP reader thread drops a payload whose handling raises and reads on (a dead
thread would leave the node running deaf).

Each property prints how many cases it ran (``fuzz <name>: <n> cases``); the inverted cases
run the same properties on a decoder that reads a TSS1 hex field with ``int(x, 16)`` and on
an alert core that ignores the status flag, which must be caught.
"""
from __future__ import annotations

import math
import re
import socket
import threading
from dataclasses import replace
from functools import reduce
from typing import Any, Callable, Dict, List, Optional, Tuple

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from fuzz_support import CaseCounter, fuzz_settings, one_line, property_fails, run_property
from rescue_craft_sim.live import bridge_alerts as alerts_module
from rescue_craft_sim.live.bridge_alerts import ALERTS, BridgeAlerts, BridgeAlertSettings
from rescue_craft_sim.nmea import sensor_sentences
from rescue_craft_sim.nmea.alert_sentences import parse_acn
from rescue_craft_sim.nmea.sensor_sentences import (CAUSES, Heading, SeatexAttitude, SeatexRates, SensorSentenceError,
                                                    Tss1, decode_line)
from rescue_craft_sim.nmea.sentences import datagram
from rescue_craft_sim.ros.udp_lines import DatagramReader
from rescue_craft_sim.vessel.ship_sensors import HeadingSample, MruEpoch, ShipSensors

UTC_S = 1_766_448_000.0 + 12 * 3600 + 34 * 60 + 56.78

# ----------------------------------------------------------------------- the reference decoder
# Written from the sentence layouts (docs/bridge_alerts.md), sharing no code with nmea/.

NUMBER = re.compile(r'^[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)$')
FRAME = re.compile(r'^[$!]([^$!*\\^~\x7f]*)\*([0-9A-Fa-f]{2})$')
TSS1 = re.compile(r'^:([0-9A-Fa-f]{2})([0-9A-Fa-f]{4}) ([ +-])([0-9]{4})([UGHFughf])'
                  r'([ +-])([0-9]{4}) ([ +-])([0-9]{4})$')
ACN_TIME = re.compile(r'^(?:[01][0-9]|2[0-3])[0-5][0-9](?:[0-5][0-9]|60)(?:\.[0-9]+)?$')


def xor(text: str) -> int:
    return reduce(lambda acc, ch: acc ^ ord(ch), text, 0)


def frame_fields(line: str) -> Optional[Tuple[str, List[str]]]:
    """(address, fields) of a line whose frame, characters, length and checksum are right."""
    text = line.rstrip('\r\n')
    match = FRAME.match(text)
    if not match or len(text) + 2 > 82 or any(not ' ' <= ch <= '~' for ch in text):
        return None
    body, given_sum = match.groups()
    if xor(body) != int(given_sum, 16):
        return None
    address, *fields = body.split(',')
    if not re.match(r'^(?:[A-Z]{5}|P[A-Z0-9]{3,4})$', address):
        return None
    return address, fields


def number(text: str) -> Optional[float]:
    return float(text) if NUMBER.match(text) else None


def signed(sign: str, digits: str) -> float:
    return (-1 if sign == '-' else 1) * int(digits) * 0.01


def reference_sensor(line: str) -> Optional[Tuple[str, Tuple[float, ...]]]:
    """(kind, values in the sentence's own units and signs) of an acceptable line (CR LF
    optional), else None."""
    text = line.rstrip('\r\n')
    if text.startswith(':'):
        m = TSS1.match(text)
        if not m or m.group(5).islower():
            return None
        vertical = int(m.group(2), 16)
        vertical = vertical - 0x10000 if vertical >= 0x8000 else vertical
        roll, pitch = signed(m.group(6), m.group(7)), signed(m.group(8), m.group(9))
        if abs(roll) > 90.0 or abs(pitch) > 90.0:
            return None
        return 'TSS1', (int(m.group(1), 16) * 0.0383, vertical * 0.000625, signed(m.group(3), m.group(4)),
                        roll, pitch)
    framed = frame_fields(line)
    if framed is None:
        return None
    address, fields = framed
    values = [number(f) for f in fields]
    if not address.startswith('P') and address[2:] in ('HDT', 'THS'):
        mode = 'T' if address[2:] == 'HDT' else 'A'
        if len(fields) != 2 or fields[1] != mode or values[0] is None or not 0.0 <= values[0] < 360.0:
            return None
        return address[2:], (values[0],)
    if address == 'PSXN' and fields[:1] in (['23'], ['24']) and len(fields) == 5:
        if any(v is None for v in values[1:]):
            return None
        limits = (90.0, 90.0, None, 99.99) if fields[0] == '23' else (90.0, 90.0, 90.0, 20.0)
        for value, limit in zip(values[1:], limits):
            if limit is None and not 0.0 <= value < 360.0 or limit is not None and abs(value) > limit:
                return None
        return f'PSXN,{fields[0]}', tuple(values[1:])
    return None


def decoded_values(reading: Any) -> Tuple[str, Tuple[float, ...]]:
    if isinstance(reading, Heading):
        return reading.sentence, (reading.heading_deg,)
    if isinstance(reading, Tss1):
        return 'TSS1', (reading.horizontal_acceleration_m_s2, reading.heave_acceleration_m_s2, reading.heave_m,
                        reading.roll_deg, reading.pitch_deg)
    if isinstance(reading, SeatexAttitude):
        return 'PSXN,23', (reading.roll_deg, reading.pitch_deg, reading.heading_deg, reading.heave_down_m)
    assert isinstance(reading, SeatexRates), reading
    return 'PSXN,24', (reading.roll_rate_deg_s, reading.pitch_rate_deg_s, reading.yaw_rate_deg_s,
                       reading.vertical_velocity_down_m_s)


# ----------------------------------------------------------------------------- generators

def framed(address: str, fields: List[str], start: str = '$') -> str:
    body = ','.join([address, *fields])
    return f'{start}{body}*{xor(body):02X}\r\n'


def fixed(value: float, decimals: int) -> str:
    text = f'{value:.{decimals}f}'
    return text[1:] if text.startswith('-') and float(text) == 0.0 else text


def hex_field(value: int, width: int) -> str:
    return f'{value & (16 ** width - 1):0{width}X}'


def sign_digits(centi: int) -> str:
    return ('-' if centi < 0 else ' ') + f'{abs(centi):04d}'


@st.composite
def tss1_lines(draw: Any, roll_limit: int = 9000) -> str:
    status = draw(st.sampled_from('UGHFughf'))
    return (':' + hex_field(draw(st.integers(0, 255)), 2) + hex_field(draw(st.integers(-32768, 32767)), 4) + ' '
            + sign_digits(draw(st.integers(-9999, 9999))) + status + sign_digits(draw(st.integers(-roll_limit,
                                                                                                 roll_limit)))
            + ' ' + sign_digits(draw(st.integers(-9999, 9999))) + '\r\n')


angle = st.floats(-90.0, 90.0)
heading = st.floats(0.0, 359.99)


@st.composite
def checksummed_lines(draw: Any, scale: float = 1.0) -> str:
    """Valid HDT, THS, $PSXN,23 and $PSXN,24 (``scale`` > 1: values mostly out of range)."""
    kind = draw(st.sampled_from(['HDT', 'THS', '23', '24']))
    decimals = draw(st.integers(0, 3))
    if kind in ('HDT', 'THS'):
        talker = draw(st.sampled_from(['HE', 'HC', 'GP', 'II']))
        value = draw(heading) * scale + (360.0 if scale > 1 else 0.0)
        return framed(talker + kind, [fixed(value, decimals), 'T' if kind == 'HDT' else 'A'])
    limits = (90.0, 90.0, None, 99.0) if kind == '23' else (90.0, 90.0, 90.0, 20.0)
    values = [draw(heading) if limit is None else draw(st.floats(-limit, limit)) * scale for limit in limits]
    return framed('PSXN', [kind, *(fixed(v, decimals) for v in values)])


FOREIGN_ADDRESSES = ['GPGGA', 'GPRMC', 'IIALF', 'IIHBT', 'HEROT', 'IIACN', 'PSXN', 'PGRME', 'PRDID', 'SDDPT']
odd_fields = st.one_of(st.sampled_from(['', '1_0', '1e2', '0x1F', ' 12', 'nan', 'inf', '-', '.', '+', '1.2.3',
                                        '٣', '12 ', '1E-1', '--1', 'T', 'A']),
                       st.text(st.characters(min_codepoint=0x20, max_codepoint=0x7e, exclude_characters='$!*,\\^~'),
                               max_size=8))


@st.composite
def odd_field_lines(draw: Any) -> str:
    """Well-framed lines of the families read here, with odd field texts (any may be refused)."""
    address = draw(st.sampled_from(['HEHDT', 'HETHS', 'PSXN']))
    count = draw(st.integers(0, 6))
    fields = [draw(odd_fields) for _ in range(count)]
    if address == 'PSXN' and fields and draw(st.booleans()):
        fields[0] = draw(st.sampled_from(['23', '24']))
    return framed(address, fields)


@st.composite
def foreign_lines(draw: Any) -> str:
    address = draw(st.sampled_from(FOREIGN_ADDRESSES))
    fields = draw(st.lists(st.sampled_from(['1', '2.5', 'A', 'T', '', '22', '25']), max_size=5))
    if address == 'PSXN' and fields[:1] in (['23'], ['24']):
        fields[0] = '22'
    return framed(address, fields)


def valid_sensor_lines() -> Any:
    return st.one_of(tss1_lines(), checksummed_lines())


@st.composite
def corrupted(draw: Any, lines: Any) -> Tuple[str, str]:
    """(how, line): one valid line broken one way."""
    line = draw(lines)
    text = line[:-2]
    how = draw(st.sampled_from(['checksum', 'cut', 'substitute', 'insert', 'delete']))
    if how == 'checksum' and '*' in text:
        given_sum = text[-2:]
        other = draw(st.integers(0, 255).filter(lambda v: v != int(given_sum, 16)))
        return how, f'{text[:-2]}{other:02X}\r\n'
    if how in ('checksum', 'cut'):
        return 'cut', text[:draw(st.integers(0, len(text) - 1))] + draw(st.sampled_from(['', '\r\n']))
    at = draw(st.integers(0, len(text) - 1))
    char = draw(st.characters(min_codepoint=0x20, max_codepoint=0x7e))
    if how == 'substitute':
        return how, text[:at] + char + text[at + 1:] + '\r\n'
    if how == 'insert':
        return how, text[:at] + char + text[at:] + '\r\n'
    return how, text[:at] + text[at + 1:] + '\r\n'


any_sensor_line = st.one_of(
    valid_sensor_lines().map(lambda line: ('valid', line)),
    checksummed_lines(scale=5.0).map(lambda line: ('out_of_range', line)),
    tss1_lines(roll_limit=9999).map(lambda line: ('tss1 wide roll', line)),
    corrupted(valid_sensor_lines()),
    odd_field_lines().map(lambda line: ('odd fields', line)),
    foreign_lines().map(lambda line: ('foreign', line)),
    st.binary(max_size=90).map(lambda b: ('bytes', b.decode('latin-1'))),
    st.text(max_size=40).map(lambda t: ('text', t)))


# --------------------------------------------------------------------- sensor properties

Decoder = Callable[[str], Any]


def check_sensor_line(decode: Decoder, how: str, line: str) -> None:
    """One line through ``decode``: refused with a known cause and a one-line reason, or
    accepted exactly when the reference accepts it and with its values."""
    expected = reference_sensor(line)
    try:
        reading = decode(line)
    except SensorSentenceError as error:
        assert error.cause in CAUSES, error.cause
        one_line(str(error))
        assert expected is None, f'{how} {line!r} refused ({error.cause}: {error}), the reference reads {expected}'
        if how == 'checksum':
            assert error.cause == 'checksum', (line, error.cause)
        if how == 'foreign':
            assert error.cause == 'foreign', (line, error.cause)
        return
    except Exception as error:  # noqa: BLE001 - any other exception is the failure looked for
        raise AssertionError(f'{how} {line!r}: the decoder raised {type(error).__name__}: {error}') from error
    assert expected is not None, f'{how} {line!r} accepted as {reading}, the reference refuses it'
    kind, values = decoded_values(reading)
    assert kind == expected[0], (line, kind, expected)
    assert values == pytest.approx(expected[1], rel=1e-12, abs=1e-12), (line, values, expected)
    assert all(math.isfinite(v) for v in values)


def sensor_property(decode: Decoder, counter: CaseCounter, examples: int, shrink: bool = True):
    @fuzz_settings(examples, shrink)
    @given(any_sensor_line)
    @example(('odd fields', framed('HEHDT', ['1_0', 'T'])))
    @example(('odd fields', framed('PSXN', ['24', '1e1', '0', '0', '0'])))
    @example(('tss1 hex', ':-1FFCA -0003F-0325  0319'))
    @example(('tss1 hex', ':000x1F -0003F-0325  0319'))
    @example(('tss1 hex', ':00-FFF -0003F-0325  0319'))
    @example(('text', ':00FFCA -0003F-03²5  0319'))
    @example(('valid', ':00FFCA -0003F-0325  0319'))
    @counter
    def test(case: Tuple[str, str]) -> None:
        check_sensor_line(decode, *case)
    return test


def test_fuzz_sensor_lines_decode_as_the_reference_says(request):
    counter = CaseCounter()
    run_property('sensor lines', sensor_property(decode_line, counter, 400), counter, request, minimum=300)


def test_fuzz_sensor_lines_inverted_a_lenient_hex_field_is_caught():
    def lenient(line: str) -> Any:   # the TSS1 accelerations read with int(x, 16): ' 1', '-1', '0x', '_'
        text = line.rstrip('\r\n')
        record = decode_line(':00' + text[3:] if text.startswith(':') and len(text) == 25 else line)
        if isinstance(record, Tss1):
            return replace(record, horizontal_acceleration_m_s2=int(text[1:3], 16) * 0.0383)
        return record

    @fuzz_settings(30, shrink=False)
    @given(st.sampled_from([':-1FFCA -0003F-0325  0319', ': 1FFCA -0003F-0325  0319']))
    def test(line: str) -> None:
        check_sensor_line(lenient, 'tss1 hex', line)
    failure = property_fails(test)
    assert 'the reference refuses it' in repr(failure), failure


def predictable(lines: List[str], payload: bytes) -> bool:
    """Whether the lines of a datagram are the lines the reference judges: ASCII, no line
    break inside a line, no line that opens a tag block (which would judge the datagram)."""
    return payload.isascii() and all(
        line.isascii() and '\n' not in line.rstrip('\r\n') and '\r' not in line.rstrip('\r\n')
        and not line.startswith('\\') for line in lines)


def content(payload: bytes) -> bytes:
    """What a datagram holds besides its -450 header and line breaks (nothing: no input)."""
    return payload.removeprefix(b'UdPbC\x00').replace(b'\r', b'').replace(b'\n', b'')


# Datagrams into the core: a few lines each, plain or IEC 61162-450, after a valid MRU and
# gyro stream went silent; nothing refused may renew a sensor or produce an output.
sensor_payloads = st.one_of(
    st.lists(any_sensor_line, min_size=1, max_size=4).map(
        lambda cases: ('lines', [line for _how, line in cases],
                       ''.join(line if line.endswith('\r\n') else line + '\r\n' for _h, line in cases)
                       .encode('utf-8'))),
    st.binary(max_size=200).map(lambda b: ('bytes', None, b)),
    st.binary(max_size=120).map(lambda b: ('bytes', None, b'UdPbC\x00' + b)))


def test_fuzz_sensor_datagrams_are_counted_and_never_acted_on(request):
    counter = CaseCounter()
    rates = framed('PSXN', ['24', '0.00', '0.00', '0.00', '0.00'])
    good = [rates, ':00FFCA -0003F-0325  0319\r\n', framed('HEHDT', ['10.0', 'T'])]

    @fuzz_settings(250)
    @given(sensor_payloads, st.booleans())
    @example(('lines', [framed('HEHDT', ['1_0', 'T'])], framed('HEHDT', ['1_0', 'T']).encode()), False)
    @example(('lines', ['UdPbC\x00'], b'UdPbC\x00\r\n'), False)   # a -450 header with no sentence: refused
    @counter
    def test(case: Tuple[str, Optional[List[str]], bytes], as_450: bool) -> None:
        kind, lines, payload = case
        if as_450 and lines is not None and predictable(lines, b''):
            payload = datagram([line if line.endswith('\r\n') else line + '\r\n' for line in lines], 'GP0001')
        sensors = ShipSensors()
        sensors.feed_datagram(''.join(good).encode(), 0.0)
        assert sensors.status(0.0)[0]
        before_accepted, before_rejected = dict(sensors.accepted), dict(sensors.rejected)
        try:
            outputs = sensors.feed_datagram(payload, 10.0)
        except Exception as error:  # noqa: BLE001 - any exception is the failure looked for
            raise AssertionError(f'feed_datagram raised {type(error).__name__}: {error} on {payload!r}') from error
        accepted = sum(sensors.accepted.values()) - sum(before_accepted.values())
        rejected = sum(sensors.rejected.values()) - sum(before_rejected.values())
        if kind == 'lines' and predictable(lines, payload):
            non_empty = [line for line in lines if line.rstrip('\r\n')]
            valid = [line for line in non_empty if reference_sensor(line) is not None]
            assert accepted == len(valid), (lines, sensors.accepted)
            assert rejected >= len(non_empty) - len(valid), (lines, sensors.rejected)
        else:
            assert accepted + rejected >= 1 or not content(payload), payload
        if accepted == 0:
            assert outputs == [], outputs
            fresh, reason, _values = sensors.status(10.0)
            assert not fresh and 'MRU silent' in reason and 'gyro silent' in reason, reason
            one_line(reason)
        for out in outputs:
            assert isinstance(out, (HeadingSample, MruEpoch))
            if isinstance(out, HeadingSample):
                assert 0.0 <= out.heading_deg < 360.0
        if sensors.last_rejection:
            one_line(sensors.last_rejection)
    run_property('sensor datagrams', test, counter, request, minimum=200)


# ------------------------------------------------------------------------ ACN into the alerts

SYSTEM = {'mnemonic': 'RCS', 'instance': 1, 'identifiers': {d.identifier: d.key for d in ALERTS}}


def reference_acn(line: str) -> Optional[Tuple[int, str]]:
    """(alert identifier, command) of an ACN this system must act on, else None."""
    framed_ = frame_fields(line)
    if framed_ is None:
        return None
    address, fields = framed_
    if address.startswith('P') or address[2:] != 'ACN' or len(fields) != 6:
        return None
    time_field, mnemonic, identifier, instance, command, status = fields
    if time_field and not ACN_TIME.match(time_field):
        return None
    if command not in 'ASQO' or len(command) != 1 or status != 'C':
        return None
    if not (identifier.isdigit() and instance.isdigit()) or mnemonic != SYSTEM['mnemonic']:
        return None
    if int(instance) != SYSTEM['instance'] or int(identifier) not in SYSTEM['identifiers']:
        return None
    return int(identifier), command


# The state table (docs/bridge_alerts.md "Commands in"): (state, priority, command) -> new state;
# None: refused with an ARC; 'same': accepted, no change (Q).
def expected_state(state: str, priority: Optional[str], command: str) -> Optional[str]:
    if command == 'Q':
        return 'same'
    if command == 'A':
        return {'U': 'A', 'S': 'A', 'V': 'N'}.get(state)
    if command == 'S':
        return 'S' if state == 'U' and priority == 'W' else None
    return None


def alert_snapshot(core: BridgeAlerts) -> Dict[str, Tuple[Any, ...]]:
    return {d.key: (core.alert(d.key).state, core.alert(d.key).priority, core.alert(d.key).revision,
                    core.alert(d.key).silenced_until_s) for d in ALERTS}


def prepared_core(kind: str, core_class: type = BridgeAlerts) -> BridgeAlerts:
    """Alerts in each state the commands act on: advisory a warning (U, S or V), the window a
    caution (A), the sensors normal (N)."""
    core = core_class(BridgeAlertSettings(), utc_clock=lambda: UTC_S)
    core.update('advisory', 'STALE', 'STALE: no motion', 0.0)
    core.update('launch_window', 'NO-GO', 'NO-GO: no start', 0.0)
    core.update('ship_sensors', 'GO', 'fresh', 0.0)
    if kind == 'silenced':
        core.receive(acn_line('10001', 'S').encode(), '127.0.0.1', 0.5)
    elif kind == 'rectified':
        core.update('advisory', 'GO', 'GO', 0.5)
    return core


def acn_line(identifier: str = '10001', command: str = 'A', mnemonic: str = 'RCS', instance: str = '1',
             time_field: str = '123456.78', status: str = 'C', talker: str = 'II') -> str:
    return framed(talker + 'ACN', [time_field, mnemonic, identifier, instance, command, status])


@st.composite
def acn_lines(draw: Any) -> str:
    """ACNs, valid and not: any field from a list of right, wrong and odd values."""
    return acn_line(identifier=draw(st.sampled_from(['10001', '10002', '10003', '10004', '10005', '10099', '', '010001',
                                                     '+10001', '1e4', '10001 ', 'x'])),
                    command=draw(st.sampled_from(['A', 'S', 'Q', 'O', 'a', '', 'AS', 'X'])),
                    mnemonic=draw(st.sampled_from(['RCS', 'rcs', 'ABC', '', 'RCSX'])),
                    instance=draw(st.sampled_from(['1', '2', '01', '', '-1', '1.0'])),
                    time_field=draw(st.sampled_from(['123456.78', '', '000000', '235960.00', '246000.00',
                                                     '12:34:56', 'garbage', '1234', '-12345.6', '125959.5'])),
                    status=draw(st.sampled_from(['C', 'C', 'c', '', 'A', 'CC'])),
                    talker=draw(st.sampled_from(['II', 'CA', 'GP'])))


def foreign_acn_kind_lines() -> Any:
    return st.one_of(foreign_lines(), valid_sensor_lines(),
                     st.just(framed('IIALF', ['1', '1', '0', '123456.78', 'B', 'W', 'U', 'RCS', '10001', '1', '2',
                                              '0', 'Launch STALE'])),
                     st.just(framed('PRCS', ['ACN', '10001', '1', 'A', 'C'])))


any_acn_line = st.one_of(
    acn_lines().map(lambda line: ('acn', line)),
    corrupted(acn_lines()),
    foreign_acn_kind_lines().map(lambda line: ('foreign', line)),
    st.binary(max_size=90).map(lambda b: ('bytes', b.decode('latin-1'))))


@st.composite
def acn_payloads(draw: Any) -> Tuple[str, List[str], bytes, str]:
    """(kind, lines, payload, sender host)."""
    host = draw(st.sampled_from(['127.0.0.1'] * 6 + ['127.0.0.2', '10.0.0.9']))
    if draw(st.integers(0, 5)) == 0:
        raw = draw(st.binary(max_size=160))
        return 'bytes', [], draw(st.sampled_from([b'', b'UdPbC\x00'])) + raw, host
    cases = draw(st.lists(any_acn_line, min_size=1, max_size=3))
    lines = [line for _how, line in cases]
    clean = all(line.isascii() and '\\' not in line and '\n' not in line.rstrip('\r\n') for line in lines)
    terminated = [line if line.endswith('\r\n') else line + '\r\n' for line in lines]
    if clean and draw(st.booleans()):
        payload = datagram(terminated, 'CA0001', draw(st.integers(1, 999)))
    else:
        payload = ''.join(terminated).encode('latin-1')
    return 'lines', lines, payload, host


def check_acn(core: BridgeAlerts, case: Tuple[str, List[str], bytes, str]) -> None:
    kind, lines, payload, host = case
    before = alert_snapshot(core)
    accepted, refused, ignored = core.commands_accepted, core.commands_refused, sum(core.ignored.values())
    try:
        answer = core.receive(payload, host, 1.0)
    except Exception as error:  # noqa: BLE001 - any exception is the failure looked for
        raise AssertionError(f'receive raised {type(error).__name__}: {error} on {payload!r}') from error
    after = alert_snapshot(core)
    if host != '127.0.0.1':
        commands: List[Tuple[int, str]] = []
    elif kind == 'lines' and predictable(lines, payload):
        commands = [c for c in map(reference_acn, lines) if c]
    else:   # bytes, or lines the reference cannot split as the core does: judged by what was done
        commands = [] if (core.commands_accepted, core.commands_refused) == (accepted, refused) else [(0, '?')]
        if commands:
            return
    if not commands:
        assert after == before, f'{payload!r} from {host} changed the alerts: {before} -> {after}'
        assert answer == [], f'{payload!r} from {host} was answered: {answer}'
        assert (core.commands_accepted, core.commands_refused) == (accepted, refused)
        assert sum(core.ignored.values()) > ignored or not content(payload), \
            f'{payload!r} from {host} was not counted'
        if host != '127.0.0.1':
            assert core.ignored['unauthorised'] == 1
        if core.last_ignored:
            one_line(core.last_ignored, 'last_ignored')
        return
    # the datagram's valid commands, in order, on a copy of the state table
    states = {key: (state, priority) for key, (state, priority, _r, _s) in before.items()}
    for identifier, command in commands:
        key = SYSTEM['identifiers'][identifier]
        state, priority = states[key]
        target = expected_state(state, priority, command)
        if target not in (None, 'same'):
            states[key] = (target, None if target == 'N' else priority)
    assert {k: v[0] for k, v in after.items()} == {k: v[0] for k, v in states.items()}, (lines, before, after)
    assert core.commands_accepted + core.commands_refused - accepted - refused == len(commands)
    if not payload.startswith(b'UdPbC\x00'):   # (-450: an empty line behind its tag block is one more)
        non_empty = [line for line in lines if line.rstrip('\r\n')]
        assert sum(core.ignored.values()) - ignored == len(non_empty) - len(commands), (lines, core.ignored)
    assert answer, 'an accepted or refused command is answered (ALF or ARC)'


def acn_property(core_class: type, counter: CaseCounter, examples: int, shrink: bool = True):
    @fuzz_settings(examples, shrink)
    @given(st.sampled_from(['unacknowledged', 'silenced', 'rectified']), acn_payloads())
    @example('unacknowledged', ('lines', [acn_line(time_field='garbage')],
                                acn_line(time_field='garbage').encode(), '127.0.0.1'))
    @example('unacknowledged', ('lines', [acn_line(status='A')], acn_line(status='A').encode(), '127.0.0.1'))
    @example('unacknowledged', ('lines', [acn_line()], acn_line().encode(), '10.0.0.9'))
    @example('silenced', ('lines', [acn_line(instance='2')], acn_line(instance='2').encode(), '127.0.0.1'))
    @example('unacknowledged', ('lines', [acn_line(command='S')], acn_line(command='S').encode(), '127.0.0.1'))
    @counter
    def test(kind: str, case: Tuple[str, List[str], bytes, str]) -> None:
        check_acn(prepared_core(kind, core_class), case)
    return test


def test_fuzz_acn_commands_act_only_when_valid_and_addressed_here(request):
    counter = CaseCounter()
    run_property('ACN commands', acn_property(BridgeAlerts, counter, 300), counter, request, minimum=250)


def test_fuzz_acn_inverted_a_core_that_ignores_the_status_flag_is_caught(monkeypatch):
    def careless(sentence):   # the status flag read as C whatever it is
        fields = list(sentence.fields)
        if len(fields) == 6:
            fields[5] = 'C'
        return parse_acn(replace(sentence, fields=tuple(fields)))
    monkeypatch.setattr(alerts_module, 'parse_acn', careless)
    failure = property_fails(acn_property(BridgeAlerts, CaseCounter(), 40, shrink=False))
    assert 'changed the alerts' in repr(failure) or 'was answered' in repr(failure), failure


def test_valid_acn_by_hand_and_the_causes_of_refused_ones():
    """Hand-computed: the table's transitions, and each refused line under its cause."""
    core = prepared_core('unacknowledged')
    assert core.alert('advisory').state == 'U'
    core.receive(acn_line('10001', 'S').encode(), '127.0.0.1', 1.0)
    assert core.alert('advisory').state == 'S'
    cases = {'malformed': [acn_line(time_field='garbage'), acn_line(status='A'), acn_line(command='X'),
                           acn_line()[:-5] + '\r\n', acn_line()[:-4] + '00\r\n'],
             'foreign': [acn_line(instance='2'), acn_line(mnemonic='ABC'), acn_line(identifier='10099'),
                         framed('GPGGA', ['1']), framed('PRCS', ['ACN'])]}
    for cause, lines in cases.items():
        for line in lines:
            before, count = alert_snapshot(core), core.ignored[cause]
            assert core.receive(line.encode(), '127.0.0.1', 2.0) == [], line
            assert core.ignored[cause] == count + 1 and alert_snapshot(core) == before, (cause, line, core.last_ignored)
    core.receive(acn_line('10001', 'A', time_field='').encode(), '127.0.0.1', 3.0)   # a null time is no fault
    assert core.alert('advisory').state == 'A'


def test_tss1_and_number_fields_by_hand():
    """Hand-computed decodes of the fields the fuzzing found read too leniently."""
    with pytest.raises(SensorSentenceError) as raised:
        decode_line(':-1FFCA -0003F-0325  0319')
    assert raised.value.cause == 'layout'
    for field in ('1_0', '1e1', ' 10', '0x1F'):
        with pytest.raises(SensorSentenceError):
            decode_line(framed('HEHDT', [field, 'T']))
    assert decode_line(framed('HEHDT', ['+10.5', 'T'])).heading_deg == 10.5
    assert decode_line(framed('HEHDT', ['.5', 'T'])).heading_deg == 0.5
    record = decode_line(':1aff9c  0125H-0150 +0200')   # lower-case hex is still hex
    assert record.horizontal_acceleration_m_s2 == pytest.approx(26 * 0.0383)
    assert record.heave_acceleration_m_s2 == pytest.approx((0xff9c - 0x10000) * 0.000625)   # -100 bits
    assert (record.heave_m, record.roll_deg, record.pitch_deg) == (pytest.approx(1.25), pytest.approx(-1.5),
                                                                    pytest.approx(2.0))
    assert sensor_sentences.TSS1_CHARS == 25


def test_the_udp_reader_survives_a_handler_that_raises(capfd):
    """The nodes' reader thread: a payload whose handling raises is dropped, the next is read."""
    got: List[bytes] = []
    done = threading.Event()

    def handler(payload: bytes, host: str) -> None:
        if payload == b'bad':
            raise ValueError('a decoder bug')
        got.append(payload)
        done.set()
    reader = DatagramReader('127.0.0.1', 0, handler)
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sender:
            sender.sendto(b'bad', ('127.0.0.1', reader.port))
            sender.sendto(b'good', ('127.0.0.1', reader.port))
        assert done.wait(10.0), 'the reader stopped after the handler raised'
    finally:
        reader.close()
    assert got == [b'good'] and reader.failures == 1
    logged = capfd.readouterr().err
    assert 'dropped: ValueError' in logged and len(logged.strip().splitlines()) == 1, logged
