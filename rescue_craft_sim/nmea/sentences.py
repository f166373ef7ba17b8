"""IEC 61162-1 sentence framing and IEC 61162-450 datagrams: the one implementation both the
alert node and the ship-sensor node use (pure core).

A sentence is ``$`` (or ``!``), an address (talker + formatter, e.g. ``IIALF``, or a
proprietary ``P`` + mnemonic, e.g. ``PSXN``), comma-separated fields, ``*``, a two-digit
hexadecimal checksum (the XOR of every character between the start character and ``*``),
and CR LF: at most 82 characters in all (:data:`MAX_SENTENCE_CHARS`). Fields are printable
ASCII without the reserved ``$ ! * , \\ ^ ~`` and delete (:func:`field_problem`).

IEC 61162-450 puts one or more sentences into a UDP datagram that starts with the header
``UdPbC\\0``; each sentence may carry a tag block ``\\s:SSSSSS,n:NNN*hh\\`` in front of it,
``s`` the sender's source identification (system function ID, two letters and four digits),
``n`` the sender's line count (1 to 999, wrapping), ``hh`` the XOR of the characters between
the first ``\\`` and ``*``. docs/bridge_alerts.md says which parts are read from the standard
and which are this package's reading of it.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import reduce
from typing import Dict, List, Optional, Sequence, Tuple

MAX_SENTENCE_CHARS = 82          # '$' ... '*hh' CR LF, IEC 61162-1
UDPBC_HEADER = b'UdPbC\x00'      # IEC 61162-450 datagram header
MAX_LINE_COUNT = 999             # the tag block's n: wraps to 1
RESERVED = set('$!*,\\^~\x7f')
_ADDRESS = re.compile(r'^(?:[A-Z]{2}[A-Z]{3}|P[A-Z0-9]{3,4}|P[A-Z]{3})$')
_SOURCE_ID = re.compile(r'^[A-Z]{2}\d{4}$')
# a numeric field: optional sign, ASCII digits, optional decimal point; no exponent, blanks,
# underscores or hexadecimal, which float() would take ('1_0' is 10, '1e2' is 100)
_NUMBER = re.compile(r'^[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)$')
# hhmmss(.ss): hours 00-23, minutes 00-59, seconds 00-60 (a leap second)
_UTC_TIME = re.compile(r'^(?:[01][0-9]|2[0-3])[0-5][0-9](?:[0-5][0-9]|60)(?:\.[0-9]+)?$')
ERROR_CAUSES = ('framing', 'checksum', 'truncated', 'too_long', 'characters')


class SentenceError(ValueError):
    """A line that is not a valid sentence; ``cause`` is one of :data:`ERROR_CAUSES`."""

    def __init__(self, cause: str, message: str) -> None:
        super().__init__(message)
        self.cause = cause


def checksum(body: str) -> str:
    """The two-digit hexadecimal XOR of ``body`` (what lies between the start character and ``*``)."""
    return f'{reduce(lambda acc, ch: acc ^ ord(ch), body, 0):02X}'


def field_problem(text: str) -> Optional[str]:
    """Why ``text`` cannot be a field (a reserved or non-printable character), else None."""
    bad = sorted({ch for ch in text if ch in RESERVED or not ' ' <= ch <= '~'})
    return None if not bad else f'field {text!r} holds reserved or non-printable characters {bad}'


@dataclass(frozen=True)
class Sentence:
    """One parsed sentence: start character, address (``IIALF``, ``PSXN``) and its fields."""

    address: str
    fields: Tuple[str, ...]
    start: str = '$'

    @property
    def proprietary(self) -> bool:
        return self.address.startswith('P')

    @property
    def talker(self) -> str:
        """The two-letter talker (``''`` for a proprietary sentence)."""
        return '' if self.proprietary else self.address[:2]

    @property
    def formatter(self) -> str:
        """The sentence formatter (``ALF``; for a proprietary sentence its mnemonic, ``SXN``)."""
        return self.address[1:] if self.proprietary else self.address[2:]

    def text(self) -> str:
        """The framed sentence, CR LF included (:func:`format_sentence`)."""
        return format_sentence(self.address, self.fields, self.start)


def format_sentence(address: str, fields: Sequence[str], start: str = '$') -> str:
    """``$ADDRESS,f1,...*hh\\r\\n``; a ValueError when the address, a field or the length is wrong."""
    if not _ADDRESS.match(address):
        raise ValueError(f'sentence address {address!r} must be a talker and formatter (IIALF) or P + mnemonic')
    for item in fields:
        problem = field_problem(str(item))
        if problem:
            raise ValueError(f'{address}: {problem}')
    body = ','.join([address, *map(str, fields)])
    line = f'{start}{body}*{checksum(body)}\r\n'
    if len(line) > MAX_SENTENCE_CHARS:
        raise ValueError(f'{address}: {len(line)} characters, more than the {MAX_SENTENCE_CHARS} of IEC 61162-1')
    return line


def parse_sentence(line: str, require_checksum: bool = True) -> Sentence:
    """A received line (CR LF optional) as a :class:`Sentence`; :class:`SentenceError` names
    what is wrong: no start character or address (``framing``), a missing checksum
    (``truncated``: a line cut before ``*hh``), a wrong one (``checksum``), more than 82
    characters (``too_long``), reserved or non-printable characters (``characters``)."""
    text = line.rstrip('\r\n')
    if len(text) + 2 > MAX_SENTENCE_CHARS:
        raise SentenceError('too_long', f'{len(text) + 2} characters, more than {MAX_SENTENCE_CHARS}')
    if not text or text[0] not in '$!':
        raise SentenceError('framing', f'no $ or ! at the start of {text[:20]!r}')
    star = text.rfind('*')
    if star < 0:
        if require_checksum:
            raise SentenceError('truncated', f'no checksum in {text[:20]!r}... (cut short?)')
        body = text[1:]
    else:
        body, given = text[1:star], text[star + 1:]
        if len(given) != 2 or any(c not in '0123456789ABCDEFabcdef' for c in given):
            raise SentenceError('truncated', f'checksum field {given!r} is not two hexadecimal digits')
        if given.upper() != checksum(body):
            raise SentenceError('checksum', f'checksum {given.upper()} != {checksum(body)} computed')
    parts = body.split(',')
    if any(ch in RESERVED - {','} or not ' ' <= ch <= '~' for ch in body):
        raise SentenceError('characters', f'reserved or non-printable characters in {body[:20]!r}')
    if not _ADDRESS.match(parts[0]):
        raise SentenceError('framing', f'address {parts[0]!r} is not a talker + formatter or P + mnemonic')
    return Sentence(parts[0], tuple(parts[1:]), text[0])


# ------------------------------------------------------------------------------------ fields

def format_number(value: float, decimals: int) -> str:
    """A finite number with ``decimals`` decimals (``-0.0`` printed as ``0.0``)."""
    if not math.isfinite(value):
        raise ValueError(f'field value {value} is not finite')
    text = f'{value:.{decimals}f}'
    return text[1:] if text.startswith('-') and float(text) == 0.0 else text


def parse_number(text: str, what: str) -> float:
    """A field (``[+-]digits[.digits]``) as a finite float; ValueError naming ``what`` (an
    empty field is a null field)."""
    if text == '':
        raise ValueError(f'{what}: null field')
    if not _NUMBER.match(text):
        raise ValueError(f'{what}: {text[:20]!r} is not a number')
    value = float(text)
    if not math.isfinite(value):   # 400 digits overflow
        raise ValueError(f'{what}: {text[:20]!r} is not a finite number')
    return value


def valid_utc_time(text: str) -> bool:
    """Whether ``text`` is a time-of-day field ``hhmmss`` or ``hhmmss.ss``."""
    return bool(_UTC_TIME.match(text))


def format_utc_time(utc_s: float) -> str:
    """``hhmmss.ss`` of a UTC time in seconds since the epoch (the time-of-day fields; the
    hundredths truncated, with a micro-second allowance for the binary fraction)."""
    centiseconds = int(math.floor((utc_s % 86400.0) * 100.0 + 1e-4)) % 8_640_000
    seconds, hundredths = divmod(centiseconds, 100)
    return f'{seconds // 3600:02d}{seconds // 60 % 60:02d}{seconds % 60:02d}.{hundredths:02d}'


# ------------------------------------------------------------------ IEC 61162-450 datagrams

def tag_block(source_id: str, line_count: int) -> str:
    """``\\s:SOURCE,n:N*hh\\`` (source identification ``AA9999``; line count 1..999)."""
    if not _SOURCE_ID.match(source_id):
        raise ValueError(f'source id {source_id!r} must be two capital letters and four digits (e.g. II0001)')
    if not 1 <= line_count <= MAX_LINE_COUNT:
        raise ValueError(f'line count {line_count} must be 1..{MAX_LINE_COUNT}')
    body = f's:{source_id},n:{line_count}'
    return f'\\{body}*{checksum(body)}\\'


def next_line_count(count: int) -> int:
    """The line count after ``count`` (1..999, wrapping)."""
    return count % MAX_LINE_COUNT + 1


def datagram(lines: Sequence[str], source_id: Optional[str] = None, first_line_count: int = 1) -> bytes:
    """The UDP payload of ``lines`` (framed sentences): plain (``source_id`` None: the lines as
    they are) or IEC 61162-450 (``UdPbC\\0``, then each line behind its tag block)."""
    if source_id is None:
        return ''.join(lines).encode('ascii')
    out, count = [], first_line_count
    for line in lines:
        out.append(tag_block(source_id, count) + line)
        count = next_line_count(count)
    return UDPBC_HEADER + ''.join(out).encode('ascii')


def _parse_tag_block(text: str) -> Dict[str, str]:
    star = text.rfind('*')
    if star < 0 or len(text) - star != 3:
        raise SentenceError('truncated', f'tag block {text[:20]!r} has no checksum')
    body, given = text[:star], text[star + 1:]
    if given.upper() != checksum(body):
        raise SentenceError('checksum', f'tag block checksum {given.upper()} != {checksum(body)} computed')
    tags: Dict[str, str] = {}
    for item in body.split(','):
        key, sep, value = item.partition(':')
        if not sep or len(key) != 1:
            raise SentenceError('framing', f'tag {item!r} is not c:value')
        tags[key] = value
    return tags


def split_datagram(payload: bytes) -> Tuple[bool, List[Tuple[Dict[str, str], str]]]:
    """(is IEC 61162-450, [(tags, line)]) of a received UDP payload. A plain payload is split
    into lines; a -450 one (``UdPbC\\0``) into its sentences, each with the tags of its tag
    block (``{}`` without one). Non-ASCII bytes, an unterminated or bad tag block, a -450
    header with no sentence behind it raise
    :class:`SentenceError`; the sentences themselves are checked by :func:`parse_sentence`."""
    is_450 = payload.startswith(UDPBC_HEADER)
    body = payload[len(UDPBC_HEADER):] if is_450 else payload
    try:
        text = body.decode('ascii')
    except UnicodeDecodeError:
        raise SentenceError('characters', 'the datagram holds non-ASCII bytes') from None
    out: List[Tuple[Dict[str, str], str]] = []
    for raw in text.replace('\r\n', '\n').split('\n'):
        line = raw.strip('\r')
        if not line:
            continue
        tags: Dict[str, str] = {}
        if line.startswith('\\'):
            end = line.find('\\', 1)
            if end < 0:
                raise SentenceError('truncated', f'tag block {line[:20]!r} is not closed')
            tags = _parse_tag_block(line[1:end])
            line = line[end + 1:]
        out.append((tags, line))
    if is_450 and not out:   # a -450 datagram carries at least one sentence: this one is refused, not lost
        raise SentenceError('framing', 'an IEC 61162-450 datagram (UdPbC) with no sentence')
    return is_450, out
