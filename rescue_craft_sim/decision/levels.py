"""The advisory levels GO / CAUTION / NO-GO / STALE: one type for every module.

A :class:`Level` is its name (a ``str``: ``Level.NO_GO == 'NO-GO'``, so JSON, key/values and
printed lines read as before), its ``diagnostic_msgs/DiagnosticStatus`` level code
(OK / WARN / ERROR / STALE = 0 / 1 / 2 / 3; rclpy carries it as one byte, :attr:`Level.status_byte`)
and its place in the severity order (GO < CAUTION < NO-GO < STALE: the code's order).
A limit check gives only one of :data:`OUTCOMES`; STALE means no check could be made.

Reading a received code is :meth:`Level.from_code`: ``None`` for a code that is not one of
the four, which the message readers (``live.message_fields.read_status``) show as STALE.
"""
from __future__ import annotations

import enum
from typing import Iterable, Optional


class Level(enum.StrEnum):
    """An advisory or criterion level; the string value is the name shown everywhere."""

    GO = 'GO'
    CAUTION = 'CAUTION'
    NO_GO = 'NO-GO'
    STALE = 'STALE'

    @property
    def code(self) -> int:
        """The DiagnosticStatus level constant (OK 0, WARN 1, ERROR 2, STALE 3)."""
        return _CODES[self]

    @property
    def status_byte(self) -> bytes:
        """The level as rclpy's ``DiagnosticStatus.level`` holds it (one byte)."""
        return bytes([_CODES[self]])

    @property
    def severity(self) -> int:
        """Rank in GO < CAUTION < NO-GO < STALE (for ``max(..., key=...)`` and sorting)."""
        return _CODES[self]

    @classmethod
    def from_code(cls, code: int) -> Optional['Level']:
        """The level of a DiagnosticStatus code, or None when ``code`` is not one of 0..3."""
        return _BY_CODE.get(code)

    @classmethod
    def parse(cls, text: str) -> 'Level':
        """A level from its name, any case, or a DiagnosticStatus name (OK / WARN / ERROR).
        Raises ``ValueError`` naming the known names."""
        key = str(text).strip().upper()
        key = ALIASES.get(key, key)
        try:
            return cls(key)
        except ValueError:
            raise ValueError(f'unknown level name {text!r} (known: {", ".join(cls)})') from None


_CODES = {Level.GO: 0, Level.CAUTION: 1, Level.NO_GO: 2, Level.STALE: 3}
_BY_CODE = {code: level for level, code in _CODES.items()}

ALIASES = {'OK': Level.GO, 'WARN': Level.CAUTION, 'WARNING': Level.CAUTION, 'ERROR': Level.NO_GO,
           'NOGO': Level.NO_GO, 'NO_GO': Level.NO_GO}
"""Other spellings :meth:`Level.parse` accepts (DiagnosticStatus's own names among them)."""

LEVELS = tuple(Level)
"""All four, in severity order."""

OUTCOMES = (Level.GO, Level.CAUTION, Level.NO_GO)
"""What a limit check can give, in increasing severity."""


def worst(levels: Iterable[str], default: Level = Level.GO) -> Level:
    """The most severe of ``levels`` (names or :class:`Level`), ``default`` when there are none."""
    return max((Level(level) for level in levels), key=lambda level: level.severity, default=default)


__all__ = ['ALIASES', 'LEVELS', 'Level', 'OUTCOMES', 'worst']
