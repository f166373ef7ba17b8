"""pynmea2, the independent parser the sentence tests check against, taught the field names of
the bridge alert sentences it does not ship (ALF, ALC, ARC, HBT, ACN): pynmea2 itself does
the framing, the split and the checksum."""
from __future__ import annotations

import pynmea2
from pynmea2.nmea import TalkerSentence


class ALF(TalkerSentence):
    fields = (('Total sentences', 'total'), ('Sentence number', 'number'), ('Sequential message id', 'message_id'),
              ('Time of last change', 'time'), ('Category', 'category'), ('Priority', 'priority'),
              ('State', 'state'), ('Manufacturer mnemonic', 'mnemonic'), ('Alert identifier', 'alert_id'),
              ('Alert instance', 'instance'), ('Revision counter', 'revision'),
              ('Escalation counter', 'escalation'), ('Alert text', 'text'))


class ALC(TalkerSentence):
    fields = (('Total sentences', 'total'), ('Sentence number', 'number'), ('Sequential message id', 'message_id'),
              ('Number of entries', 'entries'))


class ARC(TalkerSentence):
    fields = (('Time', 'time'), ('Manufacturer mnemonic', 'mnemonic'), ('Alert identifier', 'alert_id'),
              ('Alert instance', 'instance'), ('Refused command', 'command'))


class HBT(TalkerSentence):
    fields = (('Repeat interval', 'interval'), ('Equipment status', 'status'), ('Sequence', 'sequence'))


class ACN(TalkerSentence):
    fields = (('Time', 'time'), ('Manufacturer mnemonic', 'mnemonic'), ('Alert identifier', 'alert_id'),
              ('Alert instance', 'instance'), ('Command', 'command'), ('Status flag', 'status'))


def parse_strictly(line: str):
    """pynmea2's parse with the checksum required (a ChecksumError or ParseError otherwise)."""
    assert line.endswith('\r\n'), f'{line!r} does not end with CR LF'
    assert len(line) <= 82, f'{line!r}: {len(line)} characters'
    return pynmea2.parse(line, check=True)
