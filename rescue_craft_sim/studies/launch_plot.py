"""One launch on one page: what ``simulate --plot`` and ``replay BAG --plot`` draw.

The figure is made in two steps so that a test (or a report) can check what is drawn
without reading pixels:

1. :func:`launch_plot_data` turns a :class:`LaunchTrace` (the craft's accelerations, the
   wire tension, the hull clearance and the launch phase on one time base, from a simulated
   series or a bag) and the limit policy into :class:`LaunchPlotData`: the phase spans, the
   traces in g / kN / m, the CAUTION and NO-GO levels of every acceleration criterion *on
   the phase it judges*, the wire's NO-GO level and the per-phase peaks;
2. :func:`plot_launch` draws exactly those numbers (matplotlib, Agg backend).

Panels, top to bottom: horizontal acceleration |a_y| against the horizontal criteria of
each phase; vertical acceleration a_z (+ up) against the upward levels above zero and the
downward levels below (for a policy that judges the downward peak by its excess over free
fall, a downward level L is drawn at -(1 + L) g, free fall at -1 g); the wire tension
against the policy's NO-GO level (MBL / 6 by default); the hull clearance (0 = contact).
The launch phases are shaded behind every panel.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Tuple

import numpy as np

from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.limits import LimitPolicy
from rescue_craft_sim.sea.waves import GRAVITY_M_S2
from rescue_craft_sim.studies.plots import DPI, LEGEND_PT, PHASE_NAMES, _pyplot

JUDGED_PHASE = {'stowed': 'launch', 'lowering': 'launch', 'splash_zone': 'splash', 'released': 'released'}
"""Which judged phase of the limit policy (decision/limits.PHASES) each launch phase belongs to."""
PHASE_COLOURS = {'stowed': '#eeeeee', 'lowering': '#dbe9f6', 'splash_zone': '#fde7c8', 'released': '#dff2d8'}
ACCEL_SIGNALS = ('accel_y', 'accel_z_up', 'accel_z_down')


@dataclass(frozen=True)
class LaunchTrace:
    """One launch on one time base (SI units, model plane: y outboard, z up).

    ``phase`` holds indices into :data:`~rescue_craft_sim.studies.plots.PHASE_NAMES`;
    ``hull_clearance_m`` may be None when the source cannot give it."""

    time_s: np.ndarray
    phase: np.ndarray
    accel_y_m_s2: np.ndarray
    accel_z_m_s2: np.ndarray
    wire_tension_n: np.ndarray
    hull_clearance_m: Optional[np.ndarray]
    design: str
    source: str = ''

    def __post_init__(self) -> None:
        n = np.asarray(self.time_s).size
        for name in ('phase', 'accel_y_m_s2', 'accel_z_m_s2', 'wire_tension_n'):
            if np.asarray(getattr(self, name)).size != n:
                raise ValueError(f'launch trace: {name} has {np.asarray(getattr(self, name)).size} samples, '
                                 f'time_s {n}')
        if n < 2:
            raise ValueError(f'launch trace: {n} samples, need at least 2 to plot a launch')


def trace_from_series(series: Mapping[str, np.ndarray], design: str, source: str = 'simulate') -> LaunchTrace:
    """A :func:`rescue_craft_sim.craft.simulation.simulate_launch` time series as a trace."""
    return LaunchTrace(np.asarray(series['time_s'], float), np.round(np.asarray(series['phase'])).astype(int),
                       np.asarray(series['craft_ay_m_s2'], float), np.asarray(series['craft_az_m_s2'], float),
                       np.asarray(series['wire_tension_n'], float), np.asarray(series['hull_clearance_m'], float),
                       design, source)


@dataclass(frozen=True)
class LevelLine:
    """One decision level drawn over the spans of one judged phase."""

    panel: str            # 'accel_y', 'accel_z', 'tension'
    criterion: str
    outcome: str          # 'CAUTION' or 'NO-GO'
    value: float          # as drawn: g (signed on the a_z panel) or kN
    spans: Tuple[Tuple[float, float], ...]


@dataclass
class LaunchPlotData:
    """Everything :func:`plot_launch` draws (see the module docstring)."""

    time_s: np.ndarray
    accel_y_g: np.ndarray              # |a_y|
    accel_z_g: np.ndarray              # a_z, + up
    tension_kn: np.ndarray
    clearance_m: Optional[np.ndarray]
    phase_spans: List[Tuple[str, float, float]]
    levels: List[LevelLine]
    peaks: Dict[str, Dict[str, float]]   # judged phase -> accel_y_max_g, accel_z_up_max_g, accel_z_down_max_g
    tension_max_kn: float
    tension_nogo_kn: float
    clearance_min_m: Optional[float]
    free_fall_line: bool
    title: str = ''
    notes: List[str] = field(default_factory=list)


def phase_spans(time_s: np.ndarray, phase: np.ndarray) -> List[Tuple[str, float, float]]:
    """(phase name, start s, end s) of each run of one phase; a span ends where the next starts."""
    t = np.asarray(time_s, float)
    codes = np.asarray(phase).astype(int)
    changes = np.flatnonzero(np.diff(codes)) + 1
    starts = np.concatenate([[0], changes])
    ends = np.concatenate([changes, [t.size - 1]])
    return [(PHASE_NAMES[codes[a]], float(t[a]), float(t[b])) for a, b in zip(starts, ends)]


def _peak(values: np.ndarray, mask: np.ndarray) -> float:
    picked = values[mask & np.isfinite(values)]
    return float(picked.max()) if picked.size else float('nan')


def launch_plot_data(trace: LaunchTrace, policy: LimitPolicy, title: str = '') -> LaunchPlotData:
    """The numbers of the figure (module docstring): levels from ``policy`` for ``trace.design``."""
    t = np.asarray(trace.time_s, float)
    names = np.array([PHASE_NAMES[int(c)] for c in trace.phase])
    judged = np.array([JUDGED_PHASE[n] for n in names])
    ay = np.abs(np.asarray(trace.accel_y_m_s2, float)) / GRAVITY_M_S2
    az = np.asarray(trace.accel_z_m_s2, float) / GRAVITY_M_S2
    spans = phase_spans(t, trace.phase)
    peaks: Dict[str, Dict[str, float]] = {}
    for phase in dict.fromkeys(judged.tolist()):
        mask = judged == phase
        peaks[phase] = {'accel_y_max_g': _peak(ay, mask), 'accel_z_up_max_g': max(0.0, _peak(az, mask)),
                        'accel_z_down_max_g': max(0.0, _peak(-az, mask))}
    levels: List[LevelLine] = []
    free_fall = False
    for criterion in policy.for_design(trace.design):
        signal = criterion.info.signal
        if signal not in ACCEL_SIGNALS:
            continue
        mine = tuple((a, b) for name, a, b in spans if JUDGED_PHASE[name] == criterion.phase)
        if not mine:
            continue
        for outcome, value in ((Level.CAUTION, criterion.caution_threshold), (Level.NO_GO, criterion.nogo_threshold)):
            if value is None:
                continue
            if signal == 'accel_y':
                levels.append(LevelLine('accel_y', criterion.name, outcome, float(value), mine))
            elif signal == 'accel_z_up':
                levels.append(LevelLine('accel_z', criterion.name, outcome, float(value), mine))
            else:   # downward: below zero, beyond free fall when the policy judges the excess
                excess = criterion.judges_excess_over_free_fall
                free_fall = free_fall or excess
                levels.append(LevelLine('accel_z', criterion.name, outcome,
                                        -(1.0 + float(value)) if excess else -float(value), mine))
    tension_nogo_n = _tension_nogo_n(policy)
    whole = ((spans[0][1], spans[-1][2]),)
    levels.append(LevelLine('tension', 'wire_tension', Level.NO_GO, tension_nogo_n / 1000.0, whole))
    tension_kn = np.asarray(trace.wire_tension_n, float) / 1000.0
    clearance = None if trace.hull_clearance_m is None else np.asarray(trace.hull_clearance_m, float)
    notes = []
    if clearance is None:
        notes.append('hull clearance: not available from this source')
    return LaunchPlotData(t, ay, az, tension_kn, clearance, spans, levels, peaks,
                          float(np.nanmax(tension_kn)), tension_nogo_n / 1000.0,
                          None if clearance is None or not np.any(np.isfinite(clearance))
                          else float(np.nanmin(clearance)), free_fall, title, notes)


def _tension_nogo_n(policy: LimitPolicy) -> float:
    """The fall wire's NO-GO level in N: the policy's ``wire_tension`` criterion if it has one
    (it is MBL / safety factor in the shipped policies), else MBL / safety factor."""
    try:
        value = policy.criterion('wire_tension').nogo_threshold
    except KeyError:
        value = None
    return float(value) if value is not None else policy.wire_mbl_n / policy.wire_safety_factor


_OUTCOME_STYLE: Dict[str, Dict[str, object]] = {Level.CAUTION: dict(color='goldenrod', linewidth=1.3),
                                               Level.NO_GO: dict(color='tab:red', linewidth=1.3)}


def plot_launch(data: LaunchPlotData, path: Path | str) -> Path:
    """Draw ``data`` (four panels sharing the time axis) into the PNG ``path``."""
    plt = _pyplot()
    fig, axes = plt.subplots(4, 1, figsize=(10.0, 11.0), sharex=True)
    t = data.time_s
    for ax in axes:
        for i, (name, a, b) in enumerate(data.phase_spans):
            first = all(n != name for n, _, _ in data.phase_spans[:i])
            ax.axvspan(a, b, color=PHASE_COLOURS[name], zorder=0, linewidth=0,
                       label=name.replace('_', ' ') if first and ax is axes[0] else None)
        ax.grid(True, alpha=0.3)
    panels = {'accel_y': axes[0], 'accel_z': axes[1], 'tension': axes[2]}
    axes[0].plot(t, data.accel_y_g, color='tab:blue', linewidth=0.8, label='|a_y|')
    axes[1].plot(t, data.accel_z_g, color='tab:blue', linewidth=0.8, label='a_z (+ up)')
    if data.free_fall_line:
        axes[1].axhline(-1.0, color='k', linestyle=':', linewidth=0.8, label='free fall (-1 g)')
    axes[2].plot(t, data.tension_kn, color='tab:blue', linewidth=0.8, label='fall-wire tension')
    labelled = set()
    for level in data.levels:
        ax = panels[level.panel]
        unit = 'kN' if level.panel == 'tension' else 'g'
        key = (level.panel, level.outcome, level.value)
        label = None
        if key not in labelled:
            labelled.add(key)
            label = (f'{level.outcome} MBL/6 = {level.value:.1f} kN' if level.panel == 'tension'
                     else f'{level.outcome} {abs(level.value):g} {unit}' + (' (down)' if level.value < 0 else ''))
        for j, (a, b) in enumerate(level.spans):
            ax.hlines(level.value, a, b, label=label if j == 0 else None, **_OUTCOME_STYLE[level.outcome])
    def peak_text(key: str) -> str:
        return ', '.join(f'{phase} {values[key]:.3f} g' for phase, values in data.peaks.items()
                         if np.isfinite(values[key]))
    axes[0].set_title(f'peak |a_y|: {peak_text("accel_y_max_g")}', fontsize=9, loc='right')
    axes[1].set_title(f'peak up: {peak_text("accel_z_up_max_g")}; down: {peak_text("accel_z_down_max_g")}',
                      fontsize=9, loc='right')
    axes[2].set_title(f'peak {data.tension_max_kn:.1f} kN', fontsize=9, loc='right')
    axes[0].set_ylabel('horizontal |a_y| (g)')
    axes[1].set_ylabel('vertical a_z (g, + up)')
    axes[2].set_ylabel('wire tension (kN)')
    axes[2].set_ylim(0.0, 1.15 * max(data.tension_nogo_kn, data.tension_max_kn))
    if data.clearance_m is not None:
        axes[3].plot(t, data.clearance_m, color='tab:blue', linewidth=0.8, label='hull clearance')
        axes[3].axhline(0.0, color='tab:red', linewidth=1.0, label='contact (clearance 0)')
        if data.clearance_min_m is not None:
            axes[3].set_title(f'minimum clearance {data.clearance_min_m:.2f} m', fontsize=9, loc='right')
    else:
        axes[3].text(0.5, 0.5, data.notes[0] if data.notes else 'no hull clearance', ha='center',
                     va='center', transform=axes[3].transAxes)
    axes[3].set_ylabel('hull clearance (m)')
    axes[3].set_xlabel('time (s)')
    for ax in axes:
        handles, labels = ax.get_legend_handles_labels()
        if handles:
            ax.legend(fontsize=LEGEND_PT - 1, loc='upper left', framealpha=0.85, ncol=2)
    fig.suptitle(data.title, fontsize=11)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path
