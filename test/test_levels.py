"""One level type (rescue_craft_sim.decision.levels.Level): its name, its DiagnosticStatus code
and its severity, and no other level table in the package.

Every level's name and code round-trip through the readers (bytes as rclpy gives them, ints as
rosbags gives them); a code outside 0..3 is STALE, never an exception; the name is the plain
string every output showed before (JSON, key/values, printed lines).
"""
from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import pytest

from rescue_craft_sim.decision.levels import LEVELS, OUTCOMES, Level, worst
from rescue_craft_sim.live.message_fields import ConversionError, level_code, level_name, read_status

PACKAGE = Path(__file__).resolve().parents[1] / 'rescue_craft_sim'
# the two files another change is rewriting into live/ objects: they still spell some levels
NOT_YET = {'bags/replay_harness.py'}


@pytest.mark.parametrize('level', list(Level))
def test_every_level_round_trips_through_its_code_byte_and_name(level):
    assert Level.from_code(level.code) is level
    assert level.status_byte == bytes([level.code])
    assert level_name(level.status_byte) is level        # rclpy: one byte
    assert level_name(level.code) is level               # rosbags: an int
    assert Level.parse(str(level).lower()) is level
    assert level_code(str(level)) == level.code
    reading = read_status(SimpleNamespace(level=level.status_byte, message=f'{level}: x', values=[]))
    assert (reading.level, reading.reason, reading.problem) == (level, f'{level}: x', '')


def test_the_codes_are_the_diagnostic_status_constants():
    assert [level.code for level in LEVELS] == [0, 1, 2, 3]   # OK, WARN, ERROR, STALE
    assert [Level.parse(name) for name in ('OK', 'WARN', 'ERROR')] == [Level.GO, Level.CAUTION, Level.NO_GO]


@pytest.mark.parametrize('code', [4, 9, 255, -1, b'\x04', b'', b'\x00\x00', None, 'GO', True])
def test_an_unknown_code_stays_stale(code):
    if isinstance(code, int) and not isinstance(code, bool):
        assert Level.from_code(code) is None
    assert level_name(code) is Level.STALE
    assert read_status(SimpleNamespace(level=code, message='GO: launch', values=[])).level is Level.STALE


def test_an_unknown_name_is_one_line_naming_the_known_ones():
    known = r'\(known: GO, CAUTION, NO-GO, STALE\)'
    with pytest.raises(ConversionError, match=rf"^level: unknown level name 'MAYBE' {known}$"):
        level_code('MAYBE')


def test_severity_order_and_the_worst_level():
    assert [level.severity for level in LEVELS] == sorted(level.severity for level in LEVELS)
    assert OUTCOMES == (Level.GO, Level.CAUTION, Level.NO_GO)
    assert worst([]) is Level.GO
    assert worst(['GO', 'NO-GO', 'CAUTION']) is Level.NO_GO
    assert worst([Level.CAUTION, 'GO']) is Level.CAUTION


def test_a_level_reads_as_its_name_everywhere():
    assert Level.NO_GO == 'NO-GO' and f'{Level.NO_GO}' == str(Level.NO_GO) == 'NO-GO'
    assert json.dumps({'level': Level.NO_GO}) == '{"level": "NO-GO"}'
    assert {'NO-GO': 1}[Level.NO_GO] == 1


def test_no_other_module_spells_a_level_as_a_literal():
    """Outside decision/levels.py (and the node executables, which convert messages), a level
    is ``Level.X``: a quoted 'NO-GO' / 'CAUTION' / 'STALE' / 'GO' value is a second table."""
    literal = re.compile(r"(?<![\w\"])'(GO|CAUTION|NO-GO|STALE)'(?!\w)")
    found = []
    for path in PACKAGE.rglob('*.py'):
        name = path.relative_to(PACKAGE).as_posix()
        if name == 'decision/levels.py' or name.startswith('ros/nodes/') or name in NOT_YET:
            continue
        for number, line in enumerate(path.read_text(encoding='utf-8').splitlines(), 1):
            if literal.search(line.split('#')[0]):
                found.append(f'{name}:{number}: {line.strip()}')
    assert not found, '\n'.join(found)
