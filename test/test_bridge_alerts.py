"""The bridge alert core (rescue_craft_sim.live.bridge_alerts): the priority mapping, the
states through ACN commands, the sentences against pynmea2, and refused input."""
from __future__ import annotations

import pytest

from nmea_reference import parse_strictly
from rescue_craft_sim.live.bridge_alerts import (ALERTS, BridgeAlerts, BridgeAlertSettings, advisory_priority,
                                                 window_priority)
from rescue_craft_sim.nmea.alert_sentences import acn_sentence
from rescue_craft_sim.nmea.sentences import format_sentence, split_datagram
from rescue_craft_sim.settings.config_io import ParameterError

UTC_S = 1_766_448_000.0 + 12 * 3600 + 34 * 60 + 56.78   # 12:34:56.78 UTC
ADVISORY = 10001


def core(**settings) -> BridgeAlerts:
    return BridgeAlerts(BridgeAlertSettings(**settings), utc_clock=lambda: UTC_S)


def acn(command: str, identifier: int = ADVISORY, instance: int = 1, mnemonic: str = 'RCS') -> bytes:
    return acn_sentence('II', UTC_S, mnemonic, identifier, instance, command).encode()


def alf_fields(lines):
    """The first ALF sentence's fields of ``lines`` (parsed by pynmea2)."""
    first = [parse_strictly(line) for line in lines if line[3:6] == 'ALF' and line.split(',')[2] == '1']
    assert first, f'no ALF in {lines}'
    return first[-1]


@pytest.mark.parametrize('level, lowering, priority', [
    ('GO', False, None), ('GO', True, None), ('CAUTION', False, 'C'), ('CAUTION', True, 'C'),
    ('NO-GO', False, 'C'), ('NO-GO', True, 'W'), ('STALE', False, 'W'), ('STALE', True, 'W')])
def test_advisory_priorities(level, lowering, priority):
    assert advisory_priority(level, lowering) == priority


def test_window_priorities():
    assert [window_priority(level) for level in ('GO', 'CAUTION', 'NO-GO', 'STALE')] == [None, None, 'C', 'C']


def test_stale_advisory_is_an_unacknowledged_warning_then_silence_acknowledge_rectify():
    alerts = core()
    lines = alerts.update('advisory', 'STALE', 'STALE: last valid FPSO motion sample is 2.0 s old', 0.0)
    alf = alf_fields(lines)
    assert (alf.category, alf.priority, alf.state, alf.mnemonic, alf.alert_id, alf.instance) == \
        ('B', 'W', 'U', 'RCS', str(ADVISORY), '1')
    assert alf.time == '123456.78' and alf.text == 'Launch STALE' and alf.escalation == '0'
    description = [parse_strictly(line) for line in lines if line.split(',')[2] == '2']
    assert description and description[0].text.startswith('STALE: last valid FPSO motion')
    revision = int(alf.revision)

    silenced = alf_fields(alerts.receive(acn('S'), '127.0.0.1', 1.0))
    assert silenced.state == 'S' and int(silenced.revision) == revision + 1
    # a silence that runs out without an acknowledgement: the warning sounds again
    assert alerts.tick(10.0) and alerts.alert('advisory').state == 'S'
    back = alf_fields(alerts.tick(31.0))
    assert back.state == 'U'
    acknowledged = alf_fields(alerts.receive(acn('A'), '127.0.0.1', 32.0))
    assert acknowledged.state == 'A'
    # GO: an acknowledged warning goes back to normal
    normal = alf_fields(alerts.update('advisory', 'GO', 'GO: p = 0.01', 40.0))
    assert (normal.state, normal.priority) == ('N', 'W')   # the warning it was, now normal
    assert alerts.transitions == [('advisory', 'N', 'U'), ('advisory', 'U', 'S'), ('advisory', 'S', 'U'),
                                  ('advisory', 'U', 'A'), ('advisory', 'A', 'N')]


def test_rectified_before_acknowledgement_waits_for_it():
    alerts = core()
    alerts.update('advisory', 'STALE', 'STALE: x', 0.0)
    assert alf_fields(alerts.update('advisory', 'GO', 'GO', 1.0)).state == 'V'
    assert alerts.alert('advisory').state == 'V'
    alc = [parse_strictly(line) for line in alerts.alert_list()]
    assert alc[0].entries == '1'   # still listed until acknowledged
    assert alf_fields(alerts.receive(acn('A'), '127.0.0.1', 2.0)).state == 'N'
    assert parse_strictly(alerts.alert_list()[0]).entries == '0'
    # active again from rectified-unacknowledged: unacknowledged again
    alerts.update('advisory', 'STALE', 'STALE: x', 3.0)
    alerts.update('advisory', 'GO', 'GO', 4.0)
    assert alf_fields(alerts.update('advisory', 'STALE', 'STALE: y', 5.0)).state == 'U'


def test_no_go_is_a_caution_before_the_launch_and_a_warning_once_lowering():
    alerts = core()
    caution = alf_fields(alerts.update('advisory', 'NO-GO', 'NO-GO: p = 0.3', 0.0))
    assert (caution.priority, caution.state, caution.text) == ('C', 'A', 'Launch NO-GO')
    # a caution has nothing to acknowledge or silence: refused with ARC naming the command
    for command in ('A', 'S'):
        refused = [parse_strictly(line) for line in alerts.receive(acn(command), '127.0.0.1', 1.0)]
        assert [(r.sentence_type, r.alert_id, r.instance, r.command) for r in refused] == \
            [('ARC', str(ADVISORY), '1', command)]
    warning = alf_fields(alerts.set_phase('lowering', 2.0))
    assert (warning.priority, warning.state) == ('W', 'U')
    assert alf_fields(alerts.receive(acn('A'), '127.0.0.1', 3.0)).state == 'A'
    assert alerts.commands_refused == 2 and alerts.commands_accepted == 1
    # responsibility transfer is not offered
    assert parse_strictly(alerts.receive(acn('O'), '127.0.0.1', 4.0)[0]).sentence_type == 'ARC'
    # a repeat request is answered with the alert itself, no change
    assert alf_fields(alerts.receive(acn('Q'), '127.0.0.1', 5.0)).state == 'A'


def test_every_sentence_written_parses_in_pynmea2():
    alerts = core(framing='iec61162-450')
    lines = alerts.tick(0.0)
    lines += alerts.update('advisory', 'STALE', 'STALE: a reason, with commas * and $ signs ' + 'x' * 100, 0.0)
    lines += alerts.update('launch_window', 'NO-GO', 'no window in the next 90 s', 0.0)
    lines += alerts.update('ship_sensors', 'STALE', 'STALE: MRU silent: no valid TSS1 within 0.5 s', 0.0)
    lines += alerts.receive(acn('S', 10003), '127.0.0.1', 0.5)
    lines += alerts.receive(acn('S', 10002), '127.0.0.1', 0.5)
    lines += alerts.tick(31.0)
    kinds = set()
    for line in lines:
        kinds.add(parse_strictly(line).sentence_type)
    assert kinds == {'ALF', 'ALC', 'HBT', 'ARC'}
    alc = [parse_strictly(line) for line in alerts.alert_list()]
    assert int(alc[0].entries) == 3 and alc[0].data[4:8] == ['RCS', '10001', '1', alerts.alert('advisory').revision
                                                            .__str__()]
    payload = alerts.frame(lines)
    is_450, items = split_datagram(payload)
    assert is_450 and [int(tags['n']) for tags, _line in items] == list(range(1, len(lines) + 1))


def test_heartbeat_and_alert_list_periods():
    alerts = core(heartbeat_period_s=1.0, alert_list_period_s=30.0)
    sent = []
    for step in range(0, 650):   # 65 s in 0.1 s ticks
        sent += [(step / 10.0, parse_strictly(line)) for line in alerts.tick(step / 10.0)]
    beats = [s for t, s in sent if s.sentence_type == 'HBT']
    lists = [t for t, s in sent if s.sentence_type == 'ALC']
    assert len(beats) == 65 and [b.sequence for b in beats[:11]] == [str(i % 10) for i in range(11)]
    assert all(b.interval == '1.0' and b.status == 'A' for b in beats)
    assert lists == [0.0, 30.0, 60.0]


def test_an_advisory_that_stops_coming_is_a_warning():
    alerts = core(input_timeout_s=3.0)
    alerts.tick(0.0)
    assert alerts.update('advisory', 'GO', 'GO', 0.5) == []
    assert alerts.tick(3.0) == [] or all(line[3:6] != 'ALF' for line in alerts.tick(3.0))
    alf = alf_fields(alerts.tick(3.6))
    assert (alf.priority, alf.state, alf.text) == ('W', 'U', 'Launch STALE')
    assert 'no advisory for 3.1 s' in alerts.alert('advisory').description
    # never heard of at all: STALE too
    silent = core(input_timeout_s=3.0)
    silent.tick(0.0)
    assert alf_fields(silent.tick(3.1)).priority == 'W'
    assert silent.alert('advisory').description == 'STALE: no advisory received yet'


def test_refused_input_is_counted_and_never_acted_on():
    alerts = core(acn_sources='127.0.0.1')
    alerts.update('advisory', 'STALE', 'STALE: x', 0.0)
    before = alerts.alert('advisory').state
    assert alerts.receive(acn('A'), '127.0.0.2', 1.0) == []             # not an accepted source
    assert alerts.receive(acn('A')[:-5] + b'\r\n', '127.0.0.1', 1.0) == []   # truncated
    assert alerts.receive(acn('A').replace(b'RCS', b'RCT'), '127.0.0.1', 1.0) == []   # checksum wrong now
    assert alerts.receive(acn('A', mnemonic='XYZ'), '127.0.0.1', 1.0) == []  # another system's alert
    assert alerts.receive(acn('A', instance=2), '127.0.0.1', 1.0) == []      # another instance
    assert alerts.receive(acn('A', identifier=99), '127.0.0.1', 1.0) == []   # not one of ours
    other = format_sentence('HEHDT', ['10.0', 'T']).encode()
    assert alerts.receive(other, '127.0.0.1', 1.0) == []                # not an ACN
    bad_command = format_sentence('IIACN', ['123456.00', 'RCS', '10001', '1', 'X', 'C']).encode()
    assert alerts.receive(bad_command, '127.0.0.1', 1.0) == []
    assert alerts.receive(b'\xff\xfe garbage', '127.0.0.1', 1.0) == []
    assert alerts.ignored == {'unauthorised': 1, 'malformed': 4, 'foreign': 4}
    assert alerts.alert('advisory').state == before == 'U'
    assert alerts.commands_accepted == alerts.commands_refused == 0


def test_settings_are_checked():
    with pytest.raises(ParameterError, match='IPv4'):
        BridgeAlertSettings(destination_host='bridge.local')
    with pytest.raises(ParameterError, match='mnemonic'):
        BridgeAlertSettings(mnemonic='rc')
    with pytest.raises(ParameterError, match='acn_sources'):
        BridgeAlertSettings(acn_sources='127.0.0.1, nowhere')


def test_a_better_side_or_heading_is_a_caution_and_a_stale_or_silent_advice_rectifies_it():
    alerts = core()
    assert alerts.update('lee_advice', 'NO-GO', 'NO-GO now on the port davit; no side or heading judged is better',
                         0.0, {'held_level': 'NO-GO'}) == []   # nothing better: no alert
    lines = alerts.update('lee_advice', 'GO', 'NO-GO now on the port davit; GO on the starboard davit', 0.1,
                          {'held_level': 'NO-GO'})
    alf = alf_fields(lines)
    assert (alf.priority, alf.state, alf.alert_id, alf.text) == ('C', 'A', '10004', 'Lee GO')
    description = [parse_strictly(line) for line in lines if line.split(',')[2] == '2']
    assert description and description[0].text.startswith('NO-GO now on the port davit; GO on')
    assert alf_fields(alerts.update('lee_advice', 'STALE', 'STALE: the advisory is STALE (...)', 0.2,
                                    {})).state == 'N'
    alerts.update('lee_advice', 'GO', 'NO-GO now on the port davit; GO on the starboard davit', 0.3,
                  {'held_level': 'NO-GO'})
    assert alerts.alert('lee_advice').state == 'A'
    alerts.tick(0.4)
    alerts.tick(10.0)   # the advice silent past input_timeout_s: STALE, the caution rectified
    assert alerts.alert('lee_advice').state == 'N'


def test_a_recovery_caution_or_no_go_is_a_caution_with_its_own_identifier():
    alerts = core()
    assert alerts.update('recovery_advisory', 'GO', 'GO: every criterion below its trigger', 0.0, {}) == []
    assert alerts.update('recovery_advisory', 'STALE', 'STALE: recovery advisory running', 0.1, {}) == []
    lines = alerts.update('recovery_advisory', 'NO-GO', 'NO-GO: accel_y_launch (recovery: ...)', 0.2, {})
    alf = alf_fields(lines)
    assert (alf.priority, alf.state, alf.alert_id, alf.text) == ('C', 'A', '10005', 'Recovery NO-GO')
    assert alf_fields(alerts.update('recovery_advisory', 'CAUTION', 'CAUTION: ...', 0.3, {})).text == \
        'Recovery CAUTION'
    assert alf_fields(alerts.update('recovery_advisory', 'STALE', 'STALE: the advisory is STALE (...)', 0.4,
                                    {})).state == 'N'   # the Launch alert says when the advisor is STALE
    alerts.update('recovery_advisory', 'NO-GO', 'NO-GO: ...', 0.5, {})
    alerts.tick(0.6)
    alerts.tick(10.0)   # silent past input_timeout_s: STALE, the caution rectified
    assert alerts.alert('recovery_advisory').state == 'N'
    assert len({d.identifier for d in ALERTS}) == len(ALERTS)


def test_the_lift_window_is_alerted_by_the_launch_windows_rule_under_its_own_identifier():
    alerts = core()
    assert alerts.update('lift_window', 'GO', 'haul in in 20 s', 0.0) == []          # a haul-in: no alert
    lines = alerts.update('lift_window', 'NO-GO', 'no lift window in the next 90 s', 0.1)
    alf = alf_fields(lines)
    assert (alf.priority, alf.state, alf.alert_id, alf.text) == ('C', 'A', '10006', 'Lift NO-GO')
    assert alerts.alert('launch_window').state == 'N'                                 # the launch window's apart
    assert alf_fields(alerts.update('lift_window', 'CAUTION', 'haul in now', 0.2)).state == 'N'
    assert alf_fields(alerts.update('lift_window', 'STALE', 'STALE: no valid radar input', 0.3)).text == 'Lift STALE'
    alerts.update('lift_window', 'GO', 'haul in now', 0.4)
    assert alerts.alert('lift_window').state == 'N'
    alerts.tick(0.5)
    lines = alerts.tick(10.0)   # silent past input_timeout_s: STALE, a caution like the launch window's
    assert alerts.alert('lift_window').state == 'A' and alerts.alert('lift_window').title == 'Lift STALE'
    assert any('no lift window for' in line for line in lines)
