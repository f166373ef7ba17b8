"""The ship's sensors in (rescue_craft_sim.nmea.sensor_sentences, rescue_craft_sim.vessel.ship_sensors):
each sentence family decoded against hand-computed values, the heading in all four
quadrants, refused lines counted, a silent sensor named."""
from __future__ import annotations

import math

import pytest

from nmea_reference import parse_strictly
from rescue_craft_sim.nmea.sensor_sentences import SensorSentenceError, decode_line
from rescue_craft_sim.nmea.sentences import datagram, format_sentence
from rescue_craft_sim.vessel.ship_frame import heading_quaternion, heading_to_yaw_rad
from rescue_craft_sim.vessel.ship_sensors import HeadingSample, MruEpoch, ShipSensors, ShipSensorSettings

G = 9.81
TSS1_EXAMPLE = ':00FFCA -0003F-0325  0319'   # the format's published example
PSXN23_EXAMPLE = '$PSXN,23,0.30,-0.97,298.57,0.13*1B'   # pynmea2's documented sample, checksum given there


def rotate(q, v):
    """v rotated by unit quaternion q = (x, y, z, w): an independent q v q* (no library)."""
    x, y, z, w = q
    vx, vy, vz = v
    # t = 2 (q_vec × v); v' = v + w t + q_vec × t
    tx, ty, tz = 2 * (y * vz - z * vy), 2 * (z * vx - x * vz), 2 * (x * vy - y * vx)
    return (vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx))


@pytest.mark.parametrize('heading_deg, yaw_deg', [(45.0, 45.0), (135.0, -45.0), (225.0, -135.0), (315.0, 135.0),
                                                  (0.0, 90.0), (90.0, 0.0), (180.0, -90.0), (270.0, 180.0)])
def test_heading_to_rep_103_105_in_each_quadrant(heading_deg, yaw_deg):
    assert math.degrees(heading_to_yaw_rad(heading_deg)) == pytest.approx(yaw_deg, abs=1e-12)
    # the bow (body +x) points along the heading: east = sin h, north = cos h in ENU
    bow = rotate(heading_quaternion(heading_deg), (1.0, 0.0, 0.0))
    h = math.radians(heading_deg)
    assert bow == pytest.approx((math.sin(h), math.cos(h), 0.0), abs=1e-12)
    # port (body +y) is 90° anticlockwise of the bow, seen from above
    port = rotate(heading_quaternion(heading_deg), (0.0, 1.0, 0.0))
    assert port == pytest.approx((-math.cos(h), math.sin(h), 0.0), abs=1e-12)


def test_hdt_and_ths():
    hdt = format_sentence('HEHDT', ['271.50', 'T'])
    assert float(parse_strictly(hdt).heading) == 271.5
    assert decode_line(hdt).heading_deg == 271.5
    assert decode_line(format_sentence('HETHS', ['12.34', 'A'])).heading_deg == 12.34
    for mode in ('V', 'E', 'S', 'M'):
        with pytest.raises(SensorSentenceError) as raised:
            decode_line(format_sentence('HETHS', ['12.34', mode]))
        assert raised.value.cause == 'invalid'
    for value in ('360.0', '-0.5'):
        with pytest.raises(SensorSentenceError) as raised:
            decode_line(format_sentence('HEHDT', [value, 'T']))
        assert raised.value.cause == 'out_of_range'


def test_tss1_by_hand():
    record = decode_line(TSS1_EXAMPLE)
    # FFCA = -54 in 16-bit two's complement; 0.0625 cm/s² per bit
    assert record.heave_acceleration_m_s2 == pytest.approx(-54 * 0.000625)
    assert record.horizontal_acceleration_m_s2 == 0.0
    assert (record.heave_m, record.status) == (pytest.approx(-0.03), 'F')
    assert (record.roll_deg, record.pitch_deg) == (pytest.approx(-3.25), pytest.approx(3.19))
    positive = ':' + '1A' + '0320' + ' ' + ' ' + '0125' + 'H' + ' ' + '0150' + ' ' + '-' + '0200'
    record = decode_line(positive + '\r\n')
    assert record.horizontal_acceleration_m_s2 == pytest.approx(26 * 0.0383)
    assert record.heave_acceleration_m_s2 == pytest.approx(800 * 0.000625)   # 0x0320 = 800
    assert (record.heave_m, record.roll_deg, record.pitch_deg) == (pytest.approx(1.25), pytest.approx(1.5),
                                                                    pytest.approx(-2.0))


def test_psxn_by_hand():
    parse_strictly(PSXN23_EXAMPLE + '\r\n')
    attitude = decode_line(PSXN23_EXAMPLE)
    assert (attitude.roll_deg, attitude.pitch_deg, attitude.heading_deg, attitude.heave_down_m) == \
        (0.30, -0.97, 298.57, 0.13)
    rates = format_sentence('PSXN', ['24', '1.50', '-0.20', '0.05', '-0.40'])
    parse_strictly(rates)
    decoded = decode_line(rates)
    assert (decoded.roll_rate_deg_s, decoded.pitch_rate_deg_s, decoded.yaw_rate_deg_s,
            decoded.vertical_velocity_down_m_s) == (1.5, -0.2, 0.05, -0.4)


def test_an_mru_epoch_in_rep_103():
    sensors = ShipSensors()
    assert sensors.feed(format_sentence('PSXN', ['24', '1.50', '-0.20', '0.05', '-0.40']), 10.00) == []
    [epoch] = sensors.feed(TSS1_EXAMPLE, 10.02)
    assert isinstance(epoch, MruEpoch) and epoch.t_s == 10.02
    roll = math.radians(-3.25)                      # port up positive: REP-103's roll as sent
    assert epoch.roll_rad == pytest.approx(roll)
    assert epoch.pitch_rad == pytest.approx(-math.radians(3.19))   # bow up 3.19° = −3.19° about +y
    assert epoch.roll_rate_rad_s == pytest.approx(math.radians(1.5))
    assert epoch.heave_m == pytest.approx(-0.03) and epoch.heave_rate_m_s == pytest.approx(0.40)
    # f = R(roll)ᵀ (a − g): world (0, a_z + g) seen from the rolled MRU
    vertical = -54 * 0.000625 + G
    assert epoch.specific_force_yz_m_s2 == pytest.approx((math.sin(roll) * vertical, math.cos(roll) * vertical))
    assert (epoch.sway_m, epoch.sway_rate_m_s, epoch.sway_measured) == (0.0, 0.0, False)
    # a recent $PSXN,23 of the same MRU must agree: this one (roll 0.30°, heave 0.13 m down) does not
    sensors.feed(PSXN23_EXAMPLE, 10.03)
    assert sensors.feed(TSS1_EXAMPLE, 10.04) == [] and sensors.rejected['disagree'] == 1
    agreeing = format_sentence('PSXN', ['23', '-3.20', '3.10', '298.57', '0.05'])   # heave 0.05 m down
    sensors.feed(agreeing, 10.05)
    assert len(sensors.feed(TSS1_EXAMPLE, 10.06)) == 1


def test_refused_lines_are_counted_and_dropped():
    sensors = ShipSensors()
    good_rates = format_sentence('PSXN', ['24', '0.00', '0.00', '0.00', '0.00'])
    lines = [
        '$HEHDT,271.50,T*00',                       # checksum
        '$HEHDT,271.50,T',                          # truncated: no checksum
        TSS1_EXAMPLE[:20],                          # truncated TSS1
        ':00FFCA -0003f-0325  0319',                # settling
        ':00FFCA -0003F-9325  0319',                # roll beyond 90°
        format_sentence('HEHDT', ['400.0', 'T']),   # out of range
        format_sentence('PSXN', ['24', '200.0', '0', '0', '0']),   # roll rate out of range
        format_sentence('GPGGA', ['1', '2']),       # a sentence this node does not read
        format_sentence('HEHDT', ['nan', 'T']),     # not a number
    ]
    for line in lines:
        assert sensors.feed(line, 1.0) == []
    assert sensors.feed(TSS1_EXAMPLE, 1.0) == []    # no $PSXN,24 yet: withheld
    counts = {cause: n for cause, n in sensors.rejected.items() if n}
    assert counts == {'checksum': 1, 'truncated': 2, 'invalid': 1, 'out_of_range': 3, 'foreign': 1, 'layout': 1,
                      'no_rates': 1}
    sensors.feed(good_rates, 1.0)
    assert len(sensors.feed(TSS1_EXAMPLE, 1.3)) == 0   # the rates are 0.3 s old: too old
    assert sensors.rejected['no_rates'] == 2


def test_a_silent_sensor_is_stale_with_its_name():
    sensors = ShipSensors(ShipSensorSettings(mru_stale_after_s=0.5, heading_stale_after_s=1.0))
    fresh, reason, values = sensors.status(0.0)
    assert not fresh and 'MRU silent' in reason and 'gyro silent' in reason
    rates = format_sentence('PSXN', ['24', '0.00', '0.00', '0.00', '0.00'])
    hdt = format_sentence('HEHDT', ['10.0', 'T'])
    t = 0.0
    while t < 2.0:   # 20 Hz MRU and 10 Hz gyro, in datagrams
        out = sensors.feed_datagram(datagram([rates, TSS1_EXAMPLE + '\r\n'] + ([hdt] if round(t * 20) % 2 == 0
                                                                            else [])), t)
        assert any(isinstance(o, MruEpoch) for o in out)
        t = round(t + 0.05, 3)
    assert sensors.status(2.0)[0] is True
    # the MRU stops, the gyro goes on
    while t < 3.0:
        assert all(isinstance(o, HeadingSample) for o in sensors.feed_datagram(datagram([hdt]), t))
        t = round(t + 0.1, 3)
    fresh, reason, values = sensors.status(3.0)
    assert not fresh and reason.startswith('STALE: MRU silent: no valid TSS1 within 0.5 s')
    assert values['motion_fault'] == 'MRU silent: no valid TSS1 within 0.5 s' and values['heading_fault'] == ''
    # the MRU sends TSS1 but its rates stop: silent all the same, and said so
    for k in range(10):
        sensors.feed(TSS1_EXAMPLE, 3.0 + 0.05 * k)
    assert 'no valid epoch (TSS1 with a fresh $PSXN,24)' in sensors.motion_fault(3.5)
    # the gyro stops too
    assert sensors.status(5.0)[2]['heading_fault'] == 'gyro silent: no valid HDT/THS heading within 1 s'


def test_serial_lines_from_a_pseudo_terminal():
    """The serial input reads CR LF lines from a tty (here a pseudo-terminal) into the core."""
    import os
    import threading
    import time
    import tty

    from rescue_craft_sim.ros.udp_lines import SerialLineReader

    master, slave = os.openpty()
    tty.setraw(slave)
    sensors = ShipSensors()
    outputs, lock = [], threading.Lock()

    def handle(payload: bytes, _device: str) -> None:
        with lock:
            outputs.extend(sensors.feed_datagram(payload, 1.0))

    reader = SerialLineReader(os.ttyname(slave), handle)
    try:
        os.write(master, format_sentence('HEHDT', ['90.00', 'T']).encode())
        os.write(master, b'$HEHDT,90.0')            # a line cut in two writes
        os.write(master, b'0,T*' + format_sentence('HEHDT', ['90.00', 'T']).split('*')[1].encode())
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            with lock:
                if len(outputs) >= 2:
                    break
            time.sleep(0.02)
    finally:
        reader.close()
        os.close(master)
        os.close(slave)
    assert [round(o.heading_deg, 2) for o in outputs] == [90.0, 90.0]
    assert sum(sensors.rejected.values()) == 0
