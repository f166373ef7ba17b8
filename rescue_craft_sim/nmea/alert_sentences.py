"""The bridge alert sentences of IEC 61162-1 (bridge alert management, IEC 62923): ALF, ALC,
ARC and HBT out, ACN in (pure core). Field layouts: docs/bridge_alerts.md, where each field's
meaning that is this package's reading of the standard (its text is not freely available)
is marked as such.

- ``$--ALF,c,n,s,hhmmss.ss,a,a,a,aaa,x,x,x,x,c--c``: sentence count and number (1..2),
  sequential message id (0..9), time of last change, category (A/B/C), priority
  (E/A/W/C), state (:data:`ALERT_STATES`), manufacturer mnemonic, alert identifier, alert
  instance, revision counter (1..99), escalation counter (0..9), text (sentence 1: the
  title, at most 16 characters; sentence 2: the description, fields 4-7 and 11-12 null).
- ``$--ALC,c,n,s,e,(aaa,x,x,x)×e``: the cyclic list of the active alerts (mnemonic,
  identifier, instance, revision counter each).
- ``$--ARC,hhmmss.ss,aaa,x,x,c``: an alert command refused (the refused command letter).
- ``$--HBT,x.x,A,x``: heartbeat (repeat interval s, A normal / V not, sequence 0..9).
- ``$--ACN,hhmmss.ss,aaa,x,x,c,C``: alert command (A acknowledge, S silence, Q request
  repeat, O responsibility transfer), the status flag always C.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

from rescue_craft_sim.nmea.sentences import Sentence, format_number, format_sentence, format_utc_time, valid_utc_time

PRIORITIES = ('E', 'A', 'W', 'C')          # emergency alarm, alarm, warning, caution
CATEGORIES = ('A', 'B', 'C')
ALERT_STATES = {'U': 'active-unacknowledged', 'S': 'active-silenced', 'A': 'active-acknowledged',
                'O': 'active-responsibility-transferred', 'V': 'rectified-unacknowledged', 'N': 'normal'}
COMMANDS = {'A': 'acknowledge', 'S': 'silence', 'Q': 'request repeat', 'O': 'responsibility transfer'}
TITLE_CHARS = 16                           # ALF sentence 1 text
MAX_ALC_ENTRIES = 3                        # entries that fit one 82-character ALC


@dataclass(frozen=True)
class AlertReport:
    """What one ALF message reports of one alert."""

    changed_utc_s: float
    category: str
    priority: str
    state: str
    mnemonic: str
    identifier: int
    instance: int
    revision: int
    escalation: int
    title: str
    description: str


def clean_text(text: str, limit: int) -> str:
    """``text`` with the reserved characters replaced (``,`` → ``;``, others → space), cut to ``limit``."""
    replaced = ''.join(';' if ch == ',' else (' ' if ch in '$!*\\^~\x7f' or not ' ' <= ch <= '~' else ch)
                       for ch in text)
    return replaced[:limit].rstrip()


def alf_sentences(talker: str, report: AlertReport, message_id: int) -> List[str]:
    """The ALF message (one or two sentences; the second carries the description)."""
    ident = (report.mnemonic, str(report.identifier), str(report.instance))
    first = [ '1', '1', str(message_id % 10), format_utc_time(report.changed_utc_s), report.category,
             report.priority, report.state, *ident, str(report.revision), str(report.escalation)]
    description = clean_text(report.description, 200)
    count = '2' if description else '1'
    first[0] = count
    lines = [format_sentence(talker + 'ALF', [*first, clean_text(report.title, TITLE_CHARS)])]
    if description:
        second = [count, '2', str(message_id % 10), '', '', '', '', *ident, '', '']
        room = 82 - len(format_sentence(talker + 'ALF', [*second, '']))
        lines.append(format_sentence(talker + 'ALF', [*second, clean_text(description, room)]))
    return lines


def alc_sentences(talker: str, entries: Sequence[Tuple[str, int, int, int]], message_id: int) -> List[str]:
    """The ALC message listing ``entries`` (mnemonic, identifier, instance, revision), split
    over as many sentences as the 82-character limit needs; one sentence with no entry when
    no alert is active."""
    chunks = [list(entries[i:i + MAX_ALC_ENTRIES]) for i in range(0, len(entries), MAX_ALC_ENTRIES)] or [[]]
    lines = []
    for number, chunk in enumerate(chunks, start=1):
        fields = [f'{len(chunks):02d}', f'{number:02d}', str(message_id % 10), str(len(chunk))]
        for mnemonic, identifier, instance, revision in chunk:
            fields += [mnemonic, str(identifier), str(instance), str(revision)]
        lines.append(format_sentence(talker + 'ALC', fields))
    return lines


def hbt_sentence(talker: str, interval_s: float, normal: bool, sequence: int) -> str:
    return format_sentence(talker + 'HBT', [format_number(interval_s, 1), 'A' if normal else 'V', str(sequence % 10)])


def arc_sentence(talker: str, utc_s: float, mnemonic: str, identifier: int, instance: int, command: str) -> str:
    return format_sentence(talker + 'ARC', [format_utc_time(utc_s), mnemonic, str(identifier), str(instance),
                                            command])


@dataclass(frozen=True)
class AlertCommand:
    """A received ACN: who it is for and what it asks."""

    talker: str
    mnemonic: str
    identifier: Optional[int]      # None: a null field (the command is refused)
    instance: Optional[int]
    command: str


def parse_acn(sentence: Sentence) -> AlertCommand:
    """An ACN's fields; ValueError naming the field when the layout is wrong (the caller
    counts it as malformed and acts on nothing)."""
    if sentence.proprietary or sentence.formatter != 'ACN':
        raise ValueError(f'{sentence.address} is not an ACN')
    if len(sentence.fields) != 6:
        raise ValueError(f'ACN has {len(sentence.fields)} fields, not 6')
    time_field, mnemonic, identifier, instance, command, status = sentence.fields
    if time_field and not valid_utc_time(time_field):   # null is allowed; garbage is no command
        raise ValueError(f'ACN time {time_field[:20]!r} is not hhmmss.ss')
    if command not in COMMANDS:
        raise ValueError(f'ACN command {command!r} is not one of {", ".join(COMMANDS)}')
    if status != 'C':
        raise ValueError(f'ACN status flag {status!r} is not C')

    def integer(text: str, what: str) -> Optional[int]:
        if text == '':
            return None
        if not text.isdigit():
            raise ValueError(f'ACN {what} {text!r} is not a whole number')
        return int(text)

    return AlertCommand(sentence.talker, mnemonic, integer(identifier, 'alert identifier'),
                        integer(instance, 'alert instance'), command)


def acn_sentence(talker: str, utc_s: float, mnemonic: str, identifier: int, instance: int, command: str) -> str:
    """An ACN as a bridge alert management system would send it (tests, benchmark)."""
    return format_sentence(talker + 'ACN', [format_utc_time(utc_s), mnemonic, str(identifier), str(instance),
                                            command, 'C'])
