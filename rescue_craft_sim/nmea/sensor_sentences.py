"""What the ship's gyro and motion reference unit (MRU) send, decoded (pure core).

- ``$--HDT,x.x,T``: true heading, degrees clockwise from north (IEC 61162-1).
- ``$--THS,x.x,a``: true heading and its mode (A autonomous; E estimated, M manual,
  S simulator and V not valid are refused: only a measured heading is used).
- TSS1 (the Teledyne TSS "sounder" format, no checksum):
  ``:XXAAAA MHHHHQMRRRR MPPPP`` — horizontal acceleration (unsigned hex, 3.83 cm/s² per
  bit), vertical (heave) acceleration (16-bit two's complement hex, 0.0625 cm/s² per bit,
  up positive), heave (cm, up positive), status (U/G/H/F settled; lower case: settling,
  refused), roll (0.01°, port side up positive), pitch (0.01°, bow up positive).
- ``$PSXN,23,roll,pitch,heading,heave`` (Kongsberg Seatex): roll (°, port up positive),
  pitch (°, bow up positive), true heading (°), heave (m, **down** positive).
- ``$PSXN,24,roll-rate,pitch-rate,yaw-rate,vertical-velocity``: °/s (port side moving up,
  bow moving up, bow turning to starboard positive) and m/s (**down** positive).

Signs and scale factors, with their sources: docs/bridge_alerts.md ("Ship sensors in").
Each refused line raises :class:`SensorSentenceError` with its cause (:data:`CAUSES`), so
the caller counts it and acts on nothing.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Union

from rescue_craft_sim.nmea.sentences import ERROR_CAUSES, SentenceError, parse_number, parse_sentence

CAUSES = ERROR_CAUSES + ('layout', 'out_of_range', 'invalid', 'foreign')
TSS1_CHARS = 25                         # without CR LF
TSS1_HORIZONTAL_M_S2_PER_BIT = 0.0383
TSS1_VERTICAL_M_S2_PER_BIT = 0.000625
TSS1_SETTLED = 'UGHF'                   # lower case: the MRU is still settling
MAX_ANGLE_DEG = 90.0                    # roll and pitch beyond: not a ship's attitude
MAX_HEAVE_M = 99.99
MAX_RATE_DEG_S = 90.0
MAX_VERTICAL_SPEED_M_S = 20.0


class SensorSentenceError(ValueError):
    """A refused sensor line; ``cause`` one of :data:`CAUSES`."""

    def __init__(self, cause: str, message: str) -> None:
        super().__init__(message)
        self.cause = cause


@dataclass(frozen=True)
class Heading:
    """A true heading (degrees clockwise from north, 0 <= heading < 360) and its sentence."""

    heading_deg: float
    sentence: str


@dataclass(frozen=True)
class Tss1:
    """One TSS1 record, in SI units and its own signs (see the module doc)."""

    horizontal_acceleration_m_s2: float   # magnitude, no sign
    heave_acceleration_m_s2: float        # up positive
    heave_m: float                        # up positive
    status: str
    roll_deg: float                       # port side up positive
    pitch_deg: float                      # bow up positive


@dataclass(frozen=True)
class SeatexAttitude:
    """$PSXN,23, in its own signs."""

    roll_deg: float                       # port side up positive
    pitch_deg: float                      # bow up positive
    heading_deg: float
    heave_down_m: float                   # down positive


@dataclass(frozen=True)
class SeatexRates:
    """$PSXN,24, in its own signs."""

    roll_rate_deg_s: float                # port side moving up positive
    pitch_rate_deg_s: float               # bow moving up positive
    yaw_rate_deg_s: float                 # bow towards starboard positive
    vertical_velocity_down_m_s: float     # down positive


Reading = Union[Heading, Tss1, SeatexAttitude, SeatexRates]


def _bounded(value: float, limit: float, what: str) -> float:
    if abs(value) > limit:
        raise SensorSentenceError('out_of_range', f'{what} {value:g} is beyond ±{limit:g}')
    return value


def _heading(value: float, what: str) -> float:
    if not 0.0 <= value < 360.0:
        raise SensorSentenceError('out_of_range', f'{what} {value:g}° is not in [0, 360)')
    return value


HEX_DIGITS = frozenset('0123456789ABCDEFabcdef')


def _signed_digits(sign: str, digits: str, what: str) -> int:
    if sign not in ' -+' or len(digits) != 4 or not set(digits) <= set('0123456789'):
        raise SensorSentenceError('layout', f'TSS1 {what} {sign + digits!r} is not a sign and four digits')
    return -int(digits) if sign == '-' else int(digits)


def decode_tss1(line: str) -> Tss1:
    """One TSS1 record (CR LF optional)."""
    text = line.rstrip('\r\n')
    if len(text) < TSS1_CHARS:
        raise SensorSentenceError('truncated', f'TSS1 record of {len(text)} characters, not {TSS1_CHARS}')
    if len(text) > TSS1_CHARS or text[0] != ':' or text[7] != ' ' or text[19] != ' ':
        raise SensorSentenceError('layout', f'{text[:30]!r} is not a TSS1 record (:XXAAAA MHHHHQMRRRR MPPPP)')
    if any(ch not in HEX_DIGITS for ch in text[1:7]):   # int(x, 16) alone takes ' 1', '-1', '0x', '_'
        raise SensorSentenceError('layout', f'TSS1 accelerations {text[1:7]!r} are not hexadecimal')
    horizontal = int(text[1:3], 16)
    vertical = int(text[3:7], 16)
    if vertical >= 0x8000:
        vertical -= 0x10000
    status = text[13]
    if status not in TSS1_SETTLED + TSS1_SETTLED.lower():
        raise SensorSentenceError('layout', f'TSS1 status {status!r} is not one of U G H F (or lower case)')
    if status.islower():
        raise SensorSentenceError('invalid', f'TSS1 status {status!r}: the MRU is still settling')
    roll = _signed_digits(text[14], text[15:19], 'roll') * 0.01
    pitch = _signed_digits(text[20], text[21:25], 'pitch') * 0.01
    return Tss1(horizontal * TSS1_HORIZONTAL_M_S2_PER_BIT, vertical * TSS1_VERTICAL_M_S2_PER_BIT,
                _signed_digits(text[8], text[9:13], 'heave') * 0.01, status,
                _bounded(roll, MAX_ANGLE_DEG, 'TSS1 roll °'), _bounded(pitch, MAX_ANGLE_DEG, 'TSS1 pitch °'))


def decode_line(line: str) -> Reading:
    """A gyro or MRU line decoded; :class:`SensorSentenceError` with its cause otherwise
    (``foreign``: a valid sentence this node does not read)."""
    text = line.rstrip('\r\n')
    if any(not ' ' <= ch <= '~' for ch in text):   # (a datagram is ASCII already; a str may not be)
        raise SensorSentenceError('characters', f'non-printable or non-ASCII characters in {text[:20]!r}')
    if text.startswith(':'):
        return decode_tss1(text)
    try:
        sentence = parse_sentence(text)
    except SentenceError as error:
        raise SensorSentenceError(error.cause, str(error)) from None
    fields = sentence.fields
    try:
        if not sentence.proprietary and sentence.formatter == 'HDT':
            if len(fields) != 2 or fields[1] != 'T':
                raise SensorSentenceError('layout', f'{sentence.address}: fields {fields} are not heading,T')
            return Heading(_heading(parse_number(fields[0], 'HDT heading'), 'HDT heading'), 'HDT')
        if not sentence.proprietary and sentence.formatter == 'THS':
            if len(fields) != 2:
                raise SensorSentenceError('layout', f'{sentence.address}: {len(fields)} fields, not 2')
            if fields[1] != 'A':
                raise SensorSentenceError('invalid', f'THS mode {fields[1]!r} is not A (autonomous)')
            return Heading(_heading(parse_number(fields[0], 'THS heading'), 'THS heading'), 'THS')
        if sentence.address == 'PSXN' and fields[:1] == ('23',):
            if len(fields) != 5:
                raise SensorSentenceError('layout', f'PSXN,23: {len(fields) - 1} values, not 4')
            roll, pitch, heading, heave = (parse_number(f, f'PSXN,23 {name}') for f, name in
                                           zip(fields[1:], ('roll', 'pitch', 'heading', 'heave')))
            return SeatexAttitude(_bounded(roll, MAX_ANGLE_DEG, 'PSXN,23 roll °'),
                                  _bounded(pitch, MAX_ANGLE_DEG, 'PSXN,23 pitch °'),
                                  _heading(heading, 'PSXN,23 heading'), _bounded(heave, MAX_HEAVE_M, 'PSXN,23 heave m'))
        if sentence.address == 'PSXN' and fields[:1] == ('24',):
            if len(fields) != 5:
                raise SensorSentenceError('layout', f'PSXN,24: {len(fields) - 1} values, not 4')
            roll_rate, pitch_rate, yaw_rate, vertical = (
                parse_number(f, f'PSXN,24 {name}') for f, name in
                zip(fields[1:], ('roll rate', 'pitch rate', 'yaw rate', 'vertical velocity')))
            return SeatexRates(_bounded(roll_rate, MAX_RATE_DEG_S, 'PSXN,24 roll rate °/s'),
                               _bounded(pitch_rate, MAX_RATE_DEG_S, 'PSXN,24 pitch rate °/s'),
                               _bounded(yaw_rate, MAX_RATE_DEG_S, 'PSXN,24 yaw rate °/s'),
                               _bounded(vertical, MAX_VERTICAL_SPEED_M_S, 'PSXN,24 vertical velocity m/s'))
    except ValueError as error:
        if isinstance(error, SensorSentenceError):
            raise
        raise SensorSentenceError('layout', str(error)) from None
    raise SensorSentenceError('foreign', f'{sentence.address} is not a sentence this node reads')
