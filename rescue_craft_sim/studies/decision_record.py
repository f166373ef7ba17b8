"""A decision record a permit to work can carry: one printable, self-contained HTML page.

What it holds (``predict --report decision.html``, and the ``launch_advisor`` node's
``~/write_decision_record`` service for its latest prediction): the inputs (sea state, sea direction as
the model takes it, design, runs and seeds, the configuration and its overrides), the
model version and the limit policy's name, triggers and confidence, the verdict with its
reason, the criteria table, the exceedance plot (inline PNG, base64: the page fetches
nothing), and when (UTC) and by what (program, version, command line, host) it was made.

The page has no script, no stylesheet link and no remote address: it reads the same
printed, offline or mailed. Every text from the inputs is HTML-escaped.

Both writers use :func:`decision_record_html` with :func:`record_headline`; the advisor's
record (:func:`advisor_record`) takes the verdict of the advisory it publishes now: when that
is no longer its latest prediction (STALE data, a prediction running for new inputs), the
record says so, STALE, and shows the last prediction's criteria as not valid now.
"""
from __future__ import annotations

import base64
import datetime
import html
import io
import math
import os
import socket
import sys
from dataclasses import dataclass
from importlib import metadata
from typing import Any, List, Mapping, Optional, Sequence, Tuple

from rescue_craft_sim import MODEL_VERSION

from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.limits import LimitPolicy, format_value
from rescue_craft_sim.studies.plots import _pyplot, criterion_label

LEVEL_COLOURS = {Level.GO: '#2e7d32', Level.CAUTION: '#b26a00', Level.NO_GO: '#c62828', Level.STALE: '#616161'}


@dataclass(frozen=True)
class RecordContext:
    """What the prediction itself does not know: who made it, when, from what."""

    made_at_utc: str                  # ISO 8601, e.g. 2026-12-23T19:00:00Z
    made_by: str                      # program and version, e.g. "rescue-craft-sim predict 0.1.0"
    command_line: str
    host: str
    model_version: str
    inputs: Tuple[Tuple[str, str], ...]   # (label, value) rows of the inputs table


def record_context(program: str, command_line: str, inputs: Tuple[Tuple[str, str], ...]) -> RecordContext:
    """A record made now (UTC) on this host by ``program`` of this package."""
    try:
        version = metadata.version('rescue_craft_sim')
    except metadata.PackageNotFoundError:
        version = 'unknown'
    return RecordContext(
        made_at_utc=datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ'),
        made_by=f'{program} (package {version}, Python {sys.version.split()[0]})', command_line=command_line,
        host=socket.gethostname(), model_version=MODEL_VERSION, inputs=inputs)


def record_headline(prediction: Any, advisory: Any) -> str:
    """The decision line: the level once (the reason starts with it, "NO-GO: ..."). A GO with
    no run at any CAUTION or NO-GO level says so, instead of naming a 'highest risk' that no
    run showed."""
    items = list(prediction.criteria.values())
    if advisory.level == Level.GO and items and not any(i.n_exceed or i.n_caution for i in items):
        return (f'GO: none of the {prediction.n_valid} runs reached a CAUTION or NO-GO level; every '
                f'upper bound at {100 * prediction.confidence:.0f} % confidence is below its trigger')
    return _leveled(advisory)


def _leveled(advisory: Any) -> str:
    return advisory.reason if advisory.reason.startswith(advisory.level) else f'{advisory.level}: {advisory.reason}'


@dataclass(frozen=True)
class AdvisorRecord:
    """What the advisor's record is made of: the ensemble, the advisory whose level is the
    verdict, and the decision line."""

    prediction: Any
    advisory: Any
    headline: str


def advisor_record(last: Any, current: Any) -> Tuple[Optional[AdvisorRecord], str]:
    """The record of the advisor's latest prediction ``last`` (an Advisory with its ensemble)
    under the advisory it publishes now, ``current``: (record, '') or (None, why there is
    none). The verdict is ``current``'s level: a record never says GO for data gone stale."""
    if last is None or getattr(last, 'prediction', None) is None:
        now = f' (the advisory now: {_leveled(current)})' if current is not None else ''
        return None, f'no prediction yet{now}'
    if current is None or (current.level, current.reason, current.stamp_s) == (last.level, last.reason,
                                                                                 last.stamp_s):
        return AdvisorRecord(last.prediction, last, record_headline(last.prediction, last)), ''
    headline = (f'{_leveled(current)}. The criteria below are those of the latest prediction ({last.level}, '
                f'made for ROS time {last.stamp_s:.3f} s): not valid now.')
    return AdvisorRecord(last.prediction, current, headline), ''


def direction_text(waves: Any) -> str:
    """The sea's directions as the launch model takes them (MODEL.md §12)."""
    spread = 'long-crested' if waves.spreading_n is None else f'spread cos^{waves.spreading_n:g}'
    words = f'wind sea from {waves.direction_deg:g} deg off the bow (90: beam, launch side), {spread}'
    if waves.swell_hs_m > 0:
        words += f'; swell Hs {waves.swell_hs_m:g} m, Tp {waves.swell_tp_s:g} s from {waves.swell_direction_deg:g} deg'
    return words + f'; wave at the craft: {waves.near_field}'


def _sea_rows(sea: Any, design: str) -> List[Tuple[str, str]]:
    return [('design', design),
            ('sea state', f'{sea.name}: Hs {sea.hs_m:g} m, Tp {sea.tp_s:g} s, spectrum {sea.spectrum}'
                          + (f' (gamma {sea.gamma:g})' if sea.spectrum == 'jonswap' else '')),
            ('wind', f'{sea.wind_mean_kn:g} kn mean, {sea.wind_std_kn:g} kn standard deviation of the gusts')]


def advisor_input_rows(advisory: Any, prediction: Any, launch_side: str, waves: Any) -> Tuple[Tuple[str, str], ...]:
    """The inputs table of the advisor's record: the ensemble's sea and design, the sea's
    directions, and the motion input the prediction rested on (the advisory's values)."""
    values = advisory.values
    source = values.get('source', prediction.source)
    rows = _sea_rows(prediction.sea, prediction.design)
    rows += [('sea direction', direction_text(waves)), ('launch side', launch_side),
             ('source of the conditions',
              'the FPSO motion measured by the sensors (its spectrum)' if source == 'measured_window'
              else 'the sea state (the sea_state topic or the node\'s parameters)'),
             ('motion input', f'{values.get("window_s", "?")} s window, {values.get("samples_accepted", "?")} '
                              f'samples accepted, newest {values.get("input_age_s", "?")} s old when predicted; '
                              f'rejected: {values.get("rejected_non_finite", "0")} non-finite, '
                              f'{values.get("rejected_out_of_order", "0")} out of order'),
             ('prediction for ROS time', f'{advisory.stamp_s:.3f} s')]
    return tuple(rows)


def write_record_file(path: str, text: str) -> None:
    """Write the record whole or not at all (a ``.partial`` file renamed into place); OSError
    on failure, the partial file removed."""
    partial = f'{path}.partial'
    try:
        with open(partial, 'w', encoding='utf-8') as stream:
            stream.write(text)
        os.replace(partial, path)
    except OSError:
        if os.path.exists(partial):
            os.unlink(partial)
        raise


def default_record_dir() -> str:
    """Where the advisor writes its records unless told: ``$ROS_HOME/decision_records``
    (``ROS_HOME`` defaults to ``~/.ros``, where ROS keeps its logs)."""
    ros_home = os.environ.get('ROS_HOME') or os.path.join(os.path.expanduser('~'), '.ros')
    return os.path.join(ros_home, 'decision_records')


def write_advisor_record(folder: str, last: Any, current: Any, policy: LimitPolicy, launch_side: str, waves: Any,
                         program: str, request: str) -> Tuple[bool, str]:
    """Write the advisor's record (:func:`advisor_record`) into ``folder`` (made if need be)
    as ``decision_record_<UTC time>_<verdict>.html``: (True, its absolute path) or (False,
    why none was written: no prediction yet, the folder or the file could not be written)."""
    record, why = advisor_record(last, current)
    if record is None:
        return False, f'no decision record written: {why}'
    folder = os.path.abspath(os.path.expanduser(folder or default_record_dir()))
    context = record_context(program, request, advisor_input_rows(last, record.prediction, launch_side, waves))
    text = decision_record_html(record.prediction, record.advisory, record.headline, policy, context)
    stem = f'decision_record_{context.made_at_utc.replace("-", "").replace(":", "")}_{record.advisory.level}'
    try:
        os.makedirs(folder, exist_ok=True)
        path, n = os.path.join(folder, f'{stem}.html'), 1
        while os.path.exists(path):   # two requests within a second: never overwrite a record
            n += 1
            path = os.path.join(folder, f'{stem}_{n}.html')
        write_record_file(path, text)
    except OSError as error:
        return False, f'no decision record written: folder {folder}: {error.strerror or error}'
    return True, path


def _pct(value: Optional[float]) -> str:
    return '–' if value is None or not math.isfinite(value) else f'{100.0 * value:.1f} %'


def _value(value: Optional[float], unit: str) -> str:
    if value is None or not math.isfinite(value):
        return '–'
    if unit in ('N', 'g', 'm'):
        return format_value(value, unit)
    return f'{value:.3g}' if unit == '-' else f'{value:g} {unit}'


def exceedance_png(criteria: Sequence[Any], policy: LimitPolicy, confidence: float) -> bytes:
    """Bar chart: P(reaching the NO-GO level) and P(reaching CAUTION) per criterion, each with
    its one-sided Wilson upper bound (what the decision compares) and the triggers drawn."""
    plt = _pyplot()
    shown = [c for c in criteria if c.threshold is not None or c.caution_threshold is not None]
    fig, ax = plt.subplots(figsize=(7.2, 0.28 * max(len(shown), 4) + 1.2))
    rows = list(range(len(shown)))[::-1]
    for row, item in zip(rows, shown):
        for offset, p, upper, colour, level in ((0.18, item.p_exceed, item.p_upper, '#c62828', item.threshold),
                                                (-0.18, item.p_caution, item.p_caution_upper, '#f9a825',
                                                 item.caution_threshold)):
            if level is None or not math.isfinite(p):
                continue
            ax.barh(row + offset, 100.0 * p, height=0.34, color=colour)
            ax.plot([100.0 * p, 100.0 * upper], [row + offset] * 2, color='k', linewidth=0.8)
            ax.plot([100.0 * upper], [row + offset], marker='|', color='k', markersize=6)
    ax.axvline(100.0 * policy.nogo_probability, color='#c62828', linestyle='--', linewidth=1.0,
               label=f'NO-GO trigger {100 * policy.nogo_probability:g} %')
    if policy.caution_probability != policy.nogo_probability:
        ax.axvline(100.0 * policy.caution_probability, color='#f9a825', linestyle='--', linewidth=1.0,
                   label=f'CAUTION trigger {100 * policy.caution_probability:g} %')
    ax.barh([], [], color='#c62828', label='P(NO-GO level)')
    ax.barh([], [], color='#f9a825', label='P(CAUTION level)')
    ax.plot([], [], color='k', linewidth=0.8, label=f'to the {100 * confidence:.0f} % upper bound')
    ax.set_yticks(rows)
    ax.set_yticklabels([criterion_label(c.name) for c in shown], fontsize=7)
    ax.set_xlim(0.0, 100.0)
    ax.set_xlabel('probability over the ensemble (%)', fontsize=8)
    ax.tick_params(axis='x', labelsize=7)
    ax.grid(True, axis='x', alpha=0.3)
    ax.legend(fontsize=7, loc='lower right', framealpha=0.9)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format='png', dpi=110)
    plt.close(fig)
    return buffer.getvalue()


_STYLE = """
@page { size: A4; margin: 12mm; }
body { font-family: sans-serif; font-size: 9.5pt; color: #111; margin: 0 auto; max-width: 190mm; }
h1 { font-size: 14pt; margin: 0 0 2mm 0; }
h2 { font-size: 10.5pt; margin: 4mm 0 1.5mm 0; border-bottom: 0.3mm solid #999; }
table { border-collapse: collapse; width: 100%; }
td, th { border: 0.2mm solid #bbb; padding: 0.6mm 1.5mm; text-align: left; vertical-align: top; }
th { background: #eee; }
td.num { text-align: right; white-space: nowrap; }
table.criteria { font-size: 7.5pt; }
table.criteria td, table.criteria th { padding: 0.3mm 1mm; }
.verdict { font-size: 13pt; font-weight: bold; padding: 2mm 3mm; color: #fff; }
.reason { margin: 1.5mm 0 0 0; }
.two { display: flex; gap: 4mm; }
.two > div { flex: 1; }
img { max-width: 100%; }
.sign td { height: 9mm; }
@media print { .two { break-inside: avoid; } }
"""


def decision_record_html(prediction: Any, advisory: Any, headline: str, policy: LimitPolicy,
                         context: RecordContext) -> str:
    """The page (module docstring) of one ``predict`` result."""
    e = html.escape
    colour = LEVEL_COLOURS.get(advisory.level, '#616161')
    criteria = list(prediction.criteria.values())
    png = base64.b64encode(exceedance_png(criteria, policy, prediction.confidence)).decode('ascii') \
        if criteria else ''
    inputs = ''.join(f'<tr><th>{e(k)}</th><td>{e(v)}</td></tr>' for k, v in context.inputs)
    versions = [('model version', context.model_version), ('limit policy', policy.name or '(unnamed)'),
                ('policy file', policy.source or '–'),
                ('triggers', f'CAUTION when a CAUTION bound reaches {100 * policy.caution_probability:g} %, '
                             f'NO-GO when a NO-GO bound reaches {100 * policy.nogo_probability:g} % '
                             f'(one-sided Wilson bound at {100 * policy.confidence:g} % confidence)'),
                ('ensemble', f'{prediction.n_runs} runs, {prediction.n_valid} valid, seeds '
                             f'{prediction.seeds[0]}..{prediction.seeds[-1]}, {prediction.wall_time_s:.1f} s')]
    version_rows = ''.join(f'<tr><th>{e(k)}</th><td>{e(v)}</td></tr>' for k, v in versions)
    table_rows: List[str] = []
    for item in criteria:
        table_rows.append(
            f'<tr><td>{e(item.name)}<br><small>{e(item.description)}</small></td>'
            f'<td class="num">{e(_value(item.caution_threshold, item.unit))}</td>'
            f'<td class="num">{e(_pct(item.p_caution) if item.caution_threshold is not None else "–")}</td>'
            f'<td class="num">{e(_pct(item.p_caution_upper) if item.caution_threshold is not None else "–")}</td>'
            f'<td class="num">{e(_value(item.threshold, item.unit))}</td>'
            f'<td class="num">{e(_pct(item.p_exceed) if item.threshold is not None else "–")}</td>'
            f'<td class="num">{e(_pct(item.p_upper) if item.threshold is not None else "–")}</td>'
            f'<td class="num">{e(_value(item.p50, item.unit))}</td>'
            f'<td class="num">{e(_value(item.p90, item.unit))}</td>'
            f'<td style="color:{LEVEL_COLOURS.get(item.outcome, "#111")}"><b>{e(item.outcome)}</b></td></tr>')
    failures = ''.join(f'<li>seed {f.seed}: {e(f.status)} ({e(f.reason)})</li>' for f in prediction.failures[:10])
    plot = (f'<img alt="exceedance probabilities per criterion" src="data:image/png;base64,{png}">'
            if png else '<p>no criteria judged</p>')
    made = [('made at (UTC)', context.made_at_utc), ('made by', context.made_by),
            ('command line', context.command_line), ('host', context.host)]
    made_rows = ''.join(f'<tr><th>{e(k)}</th><td>{e(v)}</td></tr>' for k, v in made)
    error = f'<p class="reason"><b>Prediction error:</b> {e(prediction.error)}</p>' if prediction.error else ''
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>Rescue craft launch decision record: {e(advisory.level)}</title>
<style>{_STYLE}</style></head>
<body>
<h1>Rescue craft launch &mdash; decision record</h1>
<div class="verdict" style="background:{colour}">{e(advisory.level)}</div>
<p class="reason">{e(headline)}</p>{error}
<div class="two"><div>
<h2>Inputs</h2><table>{inputs}</table>
</div><div>
<h2>Model and policy</h2><table>{version_rows}</table>
<h2>Made</h2><table>{made_rows}</table>
</div></div>
<h2>Criteria</h2>
<table class="criteria"><tr><th>criterion</th><th>CAUTION at</th><th>P</th><th>bound</th>
<th>NO-GO at</th><th>P</th><th>bound</th><th>P50</th><th>P90</th><th>outcome</th></tr>
{''.join(table_rows)}</table>
{'<h2>Runs that could not be used</h2><ul>' + failures + '</ul>' if failures else ''}
<h2>Exceedance</h2>
{plot}
<h2>Sign-off</h2>
<table class="sign"><tr><th>officer of the watch</th><td></td><th>time</th><td></td></tr>
<tr><th>person in charge of the launch</th><td></td><th>time</th><td></td></tr></table>
<p><small>Decision support only: the limits are engineering choices of the policy named above, not
regulation; the master and the person in charge decide.</small></p>
</body></html>
"""


def input_rows(sea: Any, design: str, config_dir: Optional[str], overrides: Mapping[str, Any],
               launch_side: str) -> Tuple[Tuple[str, str], ...]:
    """The inputs table of a ``predict`` run."""
    rows = _sea_rows(sea, design) + [
            ('sea direction', 'long-crested from the beam on the launch side, wind from the same side (the '
                              'model plane of MODEL.md §1: the worst case)'),
            ('launch side', launch_side),
            ('source of the conditions', 'sea state given on the command line (no sensors)'),
            ('configuration', config_dir or 'the shipped config/')]
    if overrides:
        rows.append(('overrides', ', '.join(f'{s}.{k}={v}' for s, values in overrides.items()
                                            for k, v in values.items())))
    return tuple(rows)
