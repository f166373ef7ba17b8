"""``predict --report decision.html``: a self-contained, printable decision record that carries
the verdict and its reason, the versions, the inputs and the criteria, and fetches nothing."""
from __future__ import annotations

import base64
import html
import json
import re

import pytest

pytest.importorskip('matplotlib')

from rescue_craft_sim import MODEL_VERSION, cli  # noqa: E402
from rescue_craft_sim.decision.limits import load_limit_policy  # noqa: E402

PNG_MAGIC = b'\x89PNG\r\n\x1a\n'


def test_the_record_holds_the_verdict_and_no_network_reference(tmp_path, capsys):
    report = tmp_path / 'decision.html'
    status = cli.main(['predict', '--hs', '0.5', '--tp', '7', '--wind-kn', '5', '--runs', '6', '--seed', '3',
                       '--report', str(report), '--json'], use_worker=False)
    out = capsys.readouterr().out
    assert status == 0
    summary = json.loads(out)
    assert summary['report_file'] == str(report)
    text = report.read_text(encoding='utf-8')
    plain = html.unescape(text)
    # the verdict with its reason, as predict gives it
    assert '<div class="verdict" style="background:' in text
    assert re.search(r'<div class="verdict"[^>]*>' + re.escape(html.escape(summary['level'])) + '</div>', text)
    assert summary['reason'].split(';')[0] in plain
    # the versions, the inputs, every criterion of the policy that was judged, when and by what
    assert MODEL_VERSION in plain and 'v4' in plain
    assert 'Hs 0.5 m, Tp 7 s' in plain and '5 kn mean' in plain and 'conventional' in plain
    for name in summary['criteria']:
        assert f'<td>{name}<br>' in text
    assert set(summary['criteria']) <= set(load_limit_policy().names)
    assert re.search(r'\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ', text) and 'rescue-craft-sim predict' in plain
    # self-contained: the one image is inline, nothing is fetched, no script
    images = re.findall(r'src="([^"]*)"', text)
    assert len(images) == 1 and images[0].startswith('data:image/png;base64,')
    assert base64.b64decode(images[0].split(',', 1)[1]).startswith(PNG_MAGIC)
    lowered = text.lower()
    for remote in ('http:', 'https:', '//cdn', '<script', '<link', '@import', 'url(', '<iframe'):
        assert remote not in lowered, remote
    assert '@page' in text and '@media print' in text   # printable on one page


def test_an_existing_record_is_never_overwritten(tmp_path, capsys):
    report = tmp_path / 'decision.html'
    report.write_text('kept')
    status = cli.main(['predict', '--hs', '0.5', '--tp', '7', '--runs', '2', '--report', str(report)],
                      use_worker=False)
    err = capsys.readouterr().err
    assert status == 2 and '--report' in err and 'exists' in err
    assert report.read_text() == 'kept'
