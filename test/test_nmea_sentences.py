"""IEC 61162-1 framing and IEC 61162-450 datagrams (rescue_craft_sim.nmea.sentences), against
pynmea2 and hand-computed checksums."""
from __future__ import annotations

import pytest

from nmea_reference import parse_strictly
from rescue_craft_sim.nmea.sentences import (UDPBC_HEADER, SentenceError, checksum, datagram, format_number,
                                             format_sentence, format_utc_time, parse_sentence, split_datagram,
                                             tag_block)


def test_checksum_of_a_published_sentence():
    # pynmea2's own docstring example, checksum 6D given there
    body = 'GPGGA,184353.07,1929.045,S,02410.506,E,1,04,2.6,100.00,M,-33.9,M,,0000'
    assert checksum(body) == '6D'
    # by hand: 'A' ^ 'B' = 0x41 ^ 0x42 = 0x03
    assert checksum('AB') == '03'


def test_a_formatted_sentence_parses_in_pynmea2_with_its_checksum():
    line = format_sentence('HEHDT', ['271.5', 'T'])
    parsed = parse_strictly(line)
    assert float(parsed.heading) == 271.5 and parsed.hdg_true == 'T'
    again = parse_sentence(line)
    assert again.address == 'HEHDT' and again.talker == 'HE' and again.formatter == 'HDT'
    assert again.fields == ('271.5', 'T')


@pytest.mark.parametrize('line, cause', [
    ('$HEHDT,271.5,T*00', 'checksum'),
    ('$HEHDT,271.5,T', 'truncated'),
    ('$HEHDT,271.5,T*2', 'truncated'),
    ('HEHDT,271.5,T*2D', 'framing'),
    ('$H1HDT,271.5,T*' + checksum('H1HDT,271.5,T'), 'framing'),
    ('$HEHDT,' + '1' * 80 + '*00', 'too_long'),
])
def test_a_bad_line_names_its_fault(line, cause):
    with pytest.raises(SentenceError) as raised:
        parse_sentence(line)
    assert raised.value.cause == cause


def test_sentences_over_82_characters_and_reserved_characters_are_refused():
    with pytest.raises(ValueError, match='82'):
        format_sentence('IIALF', ['x' * 80])
    with pytest.raises(ValueError, match='reserved'):
        format_sentence('IIALF', ['a*b'])


def test_fields_and_time():
    assert format_number(-0.0001, 2) == '0.00'
    assert format_number(12.345, 1) == '12.3'
    assert format_utc_time(3723.456) == '010203.45'
    assert format_utc_time(86400.0 * 20000 + 45296.999) == '123456.99'


def test_tag_block_by_hand():
    block = tag_block('II0001', 7)
    body = 's:II0001,n:7'
    expected = 0
    for ch in body:
        expected ^= ord(ch)
    assert block == f'\\{body}*{expected:02X}\\'
    with pytest.raises(ValueError):
        tag_block('I0001', 1)
    with pytest.raises(ValueError):
        tag_block('II0001', 1000)


def test_iec_61162_450_datagram_round_trip():
    lines = [format_sentence('IIHBT', ['1.0', 'A', '0']), format_sentence('IIALC', ['01', '01', '0', '0'])]
    payload = datagram(lines, 'II0001', first_line_count=999)
    assert payload.startswith(UDPBC_HEADER)
    is_450, items = split_datagram(payload)
    assert is_450
    assert [tags for tags, _line in items] == [{'s': 'II0001', 'n': '999'}, {'s': 'II0001', 'n': '1'}]
    assert [line + '\r\n' for _tags, line in items] == lines
    for _tags, line in items:
        parse_strictly(line + '\r\n')
    plain, plain_items = split_datagram(datagram(lines))
    assert not plain and [line + '\r\n' for _t, line in plain_items] == lines


def test_a_bad_tag_block_is_refused():
    block = tag_block('II0001', 3).replace('n:3', 'n:4')   # checksum no longer matches
    with pytest.raises(SentenceError) as raised:
        split_datagram(UDPBC_HEADER + (block + '$IIHBT,1.0,A,0*2C\r\n').encode())
    assert raised.value.cause == 'checksum'
    with pytest.raises(SentenceError):
        split_datagram(b'$IIHBT,1.0,A,0*2C\xff\r\n')
