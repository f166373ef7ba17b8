"""PNG plots for studies and reports: exceedance probability against Hs per design, and sample
launch time series against the limit levels. matplotlib is optional: it is imported only here,
with the Agg backend (no screen), and a clear error says how to get it.

What a report needs from them, and how it is done here:

- one colour and marker per criterion, the same in every panel and every plot
  (:func:`criterion_style`, a fixed order: the v4 policy's criteria, then the v3 ones);
- readable labels (:func:`criterion_label`) and legends at report size (one shared legend
  below the panels, 9 pt);
- the probability *and* its one-sided Wilson upper bound, because the decision compares the
  bound, not the estimate, with the trigger; the trigger is drawn and labelled so;
- Hs on the x-axis (the sea-state numbers on the top axis);
- on sample launches: first water contact, hook release and every hull contact marked, the
  CAUTION and NO-GO levels the policy applies, and the series' rate stated: at the
  integration rate a plotted peak is the judged peak; otherwise the plot says it is sampled
  and marks the judged peak (from the launch's peaks) separately;
- the MBL drawn on the tension axis when it fits, else named as off scale.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from rescue_craft_sim.decision.limits import LimitPolicy
from rescue_craft_sim.sea.waves import GRAVITY_M_S2

PHASE_NAMES = ('stowed', 'lowering', 'splash_zone', 'released')
LEGEND_PT = 9
DPI = 120

_ORDER = ('accel_y_launch', 'accel_y_splash', 'accel_y_released', 'accel_z_up_launch', 'accel_z_down_launch',
          'accel_z_up_splash', 'accel_z_down_splash', 'wire_tension', 'luff_tension', 'hull_contact',
          'fender_compression', 'hull_contact_released', 'fender_compression_released', 'release_drop',
          'capsize', 'hook_above_davit', 'collision_force', 'collision_force_released', 'hull_clearance')
"""Every shipped criterion (config/limits.yaml, then config/limits_v3.yaml), in style order."""

_LABELS = {
    'accel_y_launch': 'horizontal accel., launch phase', 'accel_y_splash': 'horizontal accel., splash zone',
    'accel_y_released': 'horizontal accel., after release', 'accel_z_up_launch': 'vertical accel. up, launch phase',
    'accel_z_down_launch': 'vertical accel. down, launch phase', 'accel_z_up_splash': 'vertical accel. up, splash zone',
    'accel_z_down_splash': 'vertical accel. down, splash zone', 'wire_tension': 'fall-wire tension (MBL/6)',
    'luff_tension': 'luffing-tackle tension (MBL/6)', 'hull_contact': 'hull contact before release',
    'fender_compression': 'fender compression before release', 'hull_contact_released': 'hull contact after release',
    'fender_compression_released': 'fender compression after release', 'release_drop': 'drop at hook release',
    'capsize': 'capsized', 'hook_above_davit': 'craft thrown up to the davit', 'collision_force': 'hull contact force',
    'collision_force_released': 'hull contact force after release', 'hull_clearance': 'hull clearance < 0'}

_COLOURS = ('#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f',
            '#bcbd22', '#17becf', '#000000', '#800000', '#808000', '#000075', '#469990', '#f032e6',
            '#9a6324', '#42d4f4', '#3cb44b')
_MARKERS = ('o', 's', '^', 'v', 'D', 'P', 'X')   # 19 colours (one per shipped criterion) x 7 markers


class PlottingUnavailable(RuntimeError):
    """matplotlib is not installed."""


def _pyplot():
    try:
        # lazy: matplotlib only when plots are asked for
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt  # after use('Agg'): no display needed
    except ImportError as error:  # pragma: no cover - depends on the installation
        raise PlottingUnavailable('plots need matplotlib: install it into the venv '
                                  '(pip install matplotlib) or run the study with --no-plots') from error
    return plt


def criterion_style(name: str, others: Sequence[str] = ()) -> Dict[str, str]:
    """{'color', 'marker'} of criterion ``name``: fixed for the shipped criteria, so a criterion
    looks the same in every panel and plot; a user's criterion takes the next free slot in
    the sorted order of ``others`` (the names plotted together)."""
    if name in _ORDER:
        index = _ORDER.index(name)
    else:
        extra = sorted({n for n in (*others, name) if n not in _ORDER})
        index = len(_ORDER) + extra.index(name)
    return {'color': _COLOURS[index % len(_COLOURS)], 'marker': _MARKERS[index % len(_MARKERS)]}


def criterion_label(name: str) -> str:
    """A reader's label of criterion ``name`` (its name when it is not a shipped one)."""
    return _LABELS.get(name, name.replace('_', ' '))


def _phase_mask(series: Mapping[str, np.ndarray], names: Sequence[str]) -> np.ndarray:
    phase = np.asarray(series['phase'])
    codes = [PHASE_NAMES.index(n) for n in names]
    return np.isin(np.round(phase).astype(int), codes)


def _first_time(t: np.ndarray, mask: np.ndarray) -> Optional[float]:
    return float(t[np.argmax(mask)]) if mask.any() else None


def _events(series: Mapping[str, np.ndarray]) -> Dict[str, Any]:
    """Times of first water contact, hook release and the start of every hull contact."""
    t = np.asarray(series['time_s'])
    phase = np.round(np.asarray(series['phase'])).astype(int)
    contact = np.asarray(series.get('collision_force_n', np.zeros_like(t))) > 0.0
    starts = t[1:][contact[1:] & ~contact[:-1]].tolist() + ([float(t[0])] if contact[:1].any() else [])
    return {'water': _first_time(t, phase >= PHASE_NAMES.index('splash_zone')),
            'release': _first_time(t, phase >= PHASE_NAMES.index('released')),
            'contacts': sorted(starts)}


def _mark_events(ax, events: Mapping[str, Any], with_labels: bool) -> None:
    if events['water'] is not None:
        ax.axvline(events['water'], color='tab:cyan', linestyle='--', linewidth=1.0,
                   label='first water contact' if with_labels else None)
    if events['release'] is not None:
        ax.axvline(events['release'], color='tab:green', linestyle='--', linewidth=1.0,
                   label='hook release' if with_labels else None)
    for i, t_s in enumerate(events['contacts']):
        ax.axvline(t_s, color='tab:orange', linestyle=':', linewidth=0.9,
                   label='hull contact' if with_labels and i == 0 else None)


def _policy_levels(ax, criterion, unit_scale: float = 1.0, unit: str = 'g') -> None:
    """The criterion's CAUTION and NO-GO levels as the policy applies them; a level the
    policy does not judge is drawn faint and said so."""
    caution, nogo = criterion.caution_threshold, criterion.nogo_threshold
    for value in criterion.levels:
        if nogo is not None and value == nogo:
            ax.axhline(value * unit_scale, color='tab:red', linestyle='-', linewidth=1.3,
                       label=f'NO-GO level {value * unit_scale:g} {unit}')
        elif caution is not None and value == caution:
            ax.axhline(value * unit_scale, color='goldenrod', linestyle='-', linewidth=1.3,
                       label=f'CAUTION level {value * unit_scale:g} {unit}')
        else:
            ax.axhline(value * unit_scale, color='0.55', linestyle=':', linewidth=0.9,
                       label=f'{value * unit_scale:g} {unit}: not a decision level of this policy')


def _annotate_peak(ax, t: np.ndarray, values: np.ndarray, unit: str = 'g') -> None:
    """Write the largest value of the coloured (judged-phase) trace beside it."""
    if not np.any(np.isfinite(values)):
        return
    i = int(np.nanargmax(values))
    ax.annotate(f'peak {values[i]:.2f} {unit}', (t[i], values[i]), xytext=(4, -2), textcoords='offset points',
                fontsize=LEGEND_PT, color='tab:blue', va='top')


def _rate_hz(t: np.ndarray) -> float:
    return float(1.0 / np.median(np.diff(t))) if t.size > 1 else float('nan')


def _unpack(item: Any) -> Tuple[Mapping[str, np.ndarray], Any, Optional[float]]:
    """(series, peaks or None, integration rate Hz or None) of a series or a
    :func:`rescue_craft_sim.studies.workability.sample_launch_series` result."""
    if isinstance(item, Mapping) and 'series' in item:
        return item['series'], item.get('peaks'), item.get('integration_rate_hz')
    return item, None, None


def plot_sample_launches(launches: Mapping[str, Any], policy: LimitPolicy, path: Path, title: str) -> Path:
    """One column per launch (e.g. per design): horizontal acceleration (launch phase in colour)
    against the policy's levels, vertical acceleration (splash zone in colour), and wire
    tension against MBL/6 and MBL, with water contact, hook release and hull contacts marked.

    ``launches``: label → a time series of :func:`rescue_craft_sim.craft.simulation.simulate_launch`
    (``output_rate_hz`` set), or a :func:`rescue_craft_sim.studies.workability.sample_launch_series`
    result (series, peaks and the integration rate: then the rate is stated as such and the
    judged peaks are marked)."""
    plt = _pyplot()
    horizontal = policy.criterion('accel_y_launch')
    vertical = policy.criterion('accel_z_up_splash')
    mbl, sf = policy.wire_mbl_n, policy.wire_safety_factor
    n = len(launches)
    fig, axes = plt.subplots(3, n, figsize=(6.4 * n, 10.0), squeeze=False, sharex='col')
    for col, (label, item) in enumerate(launches.items()):
        series, peaks, integration_hz = _unpack(item)
        t = np.asarray(series['time_s'])
        rate = _rate_hz(t)
        at_integration = integration_hz is not None and rate >= 0.999 * integration_hz
        rate_text = (f'series at {rate:.0f} Hz = the integration rate: plotted peaks are the judged ones'
                     if at_integration else f'series sampled at {rate:.0f} Hz: peaks between samples not shown')
        events = _events(series)
        launch = _phase_mask(series, ('stowed', 'lowering'))
        splash = _phase_mask(series, ('splash_zone',))
        ay = np.abs(np.asarray(series['craft_ay_m_s2'])) / GRAVITY_M_S2
        az = np.asarray(series['craft_az_m_s2']) / GRAVITY_M_S2
        ax = axes[0, col]
        ax.plot(t, np.where(launch, ay, np.nan), color='tab:blue', linewidth=0.8, label='|a_y|, launch phase')
        ax.plot(t, np.where(launch, np.nan, ay), color='0.6', linewidth=0.7, label='|a_y|, other phases')
        _policy_levels(ax, horizontal)
        _annotate_peak(ax, t, np.where(launch, ay, np.nan))
        if peaks is not None and not at_integration and np.isfinite(peaks.launch_accel_y_max_g):
            ax.axhline(peaks.launch_accel_y_max_g, color='tab:blue', linestyle=':', linewidth=0.9,
                       label=f'judged peak, launch phase {peaks.launch_accel_y_max_g:.2f} g')
        _mark_events(ax, events, with_labels=True)
        ax.set_ylabel('horizontal acceleration |a_y| (g)')
        ax.set_title(f'{label}\n{rate_text}', fontsize=10)
        ax = axes[1, col]
        ax.plot(t, np.where(splash, az, np.nan), color='tab:blue', linewidth=0.8, label='a_z, splash zone')
        ax.plot(t, np.where(splash, np.nan, az), color='0.6', linewidth=0.7, label='a_z, other phases')
        _policy_levels(ax, vertical)
        _annotate_peak(ax, t, np.where(splash, az, np.nan))
        ax.axhline(-1.0, color='k', linestyle=':', linewidth=0.8, label='free fall (-1 g)')
        if peaks is not None and not at_integration and np.isfinite(peaks.splash_accel_z_up_max_g):
            ax.axhline(peaks.splash_accel_z_up_max_g, color='tab:blue', linestyle=':', linewidth=0.9,
                       label=f'judged peak up, splash zone {peaks.splash_accel_z_up_max_g:.2f} g')
        _mark_events(ax, events, with_labels=False)
        ax.set_ylabel('vertical acceleration a_z (g, + up)')
        ax = axes[2, col]
        tension_kn = np.asarray(series['wire_tension_n']) / 1000.0
        ax.plot(t, tension_kn, color='tab:blue', linewidth=0.8, label='fall-wire tension')
        ax.axhline(mbl / sf / 1000.0, color='tab:red', linestyle='-', linewidth=1.3,
                   label=f'NO-GO level MBL/{sf:g} = {mbl / sf / 1000:.1f} kN')
        top = max(1.15 * mbl / sf, 1.1 * float(np.nanmax(series['wire_tension_n']))) / 1000.0
        if mbl / 1000.0 <= top:
            ax.axhline(mbl / 1000.0, color='k', linestyle='-', linewidth=1.0, label=f'MBL = {mbl / 1000:.0f} kN')
        else:   # scaled to the NO-GO level: the MBL would flatten the trace
            ax.plot([], [], ' ', label=f'MBL = {mbl / 1000:.0f} kN (off scale)')
        _mark_events(ax, events, with_labels=False)
        ax.set_ylim(0.0, top)
        ax.set_ylabel('wire tension (kN)')
        ax.set_xlabel('time from the start of the run (s)')
        for row in range(3):
            axes[row, col].grid(True, alpha=0.3)
            axes[row, col].legend(fontsize=LEGEND_PT, loc='upper left', framealpha=0.85)
    fig.suptitle(title, fontsize=12)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_exceedance(rows: List[Dict], criteria: Sequence[str], path: Path, title: str,
                    x_key: str = 'sea_state', x_label: str = 'sea state') -> Path:
    """Probability of reaching each criterion's NO-GO level against Hs, one panel per design
    (``rows`` from :func:`rescue_craft_sim.studies.workability.summarise`, or read back from its CSV).

    Markers are the estimates P; each whisker runs up to the one-sided Wilson upper bound,
    which is what the decision compares with the NO-GO trigger (drawn). The x-axis is Hs
    (m) always; with table sea states (``x_key='sea_state'``) their numbers label the top
    axis. ``x_label`` is kept for callers of the earlier signature."""
    del x_label   # the axis is Hs whatever the caller's label was
    plt = _pyplot()
    designs = list(dict.fromkeys(r['design'] for r in rows))
    fig, axes = plt.subplots(1, len(designs), figsize=(6.4 * len(designs), 5.0), squeeze=False, sharey=True)
    shown: Dict[str, Any] = {}
    trigger_pct = 100.0 * float(rows[0]['nogo_probability'])
    for col, design in enumerate(designs):
        ax = axes[0, col]
        mine = sorted((r for r in rows if r['design'] == design), key=lambda r: float(r['hs_m']))
        x = np.array([float(r['hs_m']) for r in mine])
        for name in criteria:
            p = np.array([_pct(r.get(f'{name}.p_exceed')) for r in mine])
            if np.all(np.isnan(p)) or np.nanmax(p) <= 0:
                continue  # the legend keeps the criteria that ever matter
            upper = np.array([_pct(r.get(f'{name}.p_upper')) for r in mine])
            style = criterion_style(name, criteria)
            line = ax.errorbar(x, p, yerr=[np.zeros_like(p), np.clip(upper - p, 0.0, None)], color=style['color'],
                               marker=style['marker'], markersize=5, linewidth=1.2, elinewidth=0.8, capsize=2,
                               label=criterion_label(name))
            shown.setdefault(criterion_label(name), line)
        trig = ax.axhline(trigger_pct, color='k', linestyle='--', linewidth=1.0)
        ax.set_title(design, fontsize=11)
        ax.set_xlabel('significant wave height Hs (m)')
        ax.set_xlim(0.0, 1.05 * float(x.max()) + 0.2)
        if col == 0:
            ax.set_ylabel('P(reaching the NO-GO level) (%)')
        ax.set_ylim(-2, 102)
        ax.grid(True, alpha=0.3)
        if x_key == 'sea_state' and all(r.get('sea_state') for r in mine):
            top = ax.secondary_xaxis('top')
            top.set_xticks(x)
            top.set_xticklabels([str(r['sea_state']) for r in mine], fontsize=8)
            top.set_xlabel('sea state', fontsize=9)
    handles = list(shown.values()) + [trig]
    labels = list(shown) + [f'NO-GO trigger {trigger_pct:g} %: a criterion drives NO-GO when its upper bound '
                            f'(whisker) reaches it']
    fig.legend(handles, labels, loc='lower center', ncol=3, fontsize=LEGEND_PT, frameon=False)
    fig.suptitle(f'{title}\nmarkers: P; whiskers: 95 % one-sided Wilson upper bound (what the decision uses)',
                 fontsize=11)
    rows_of_legend = (len(labels) + 2) // 3
    fig.tight_layout(rect=(0.0, 0.04 + 0.035 * rows_of_legend, 1.0, 1.0))
    path = Path(path)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def _pct(value: Any) -> float:
    """A probability (0..1, None or '' from a CSV) in per cent; NaN when missing."""
    if value is None or value == '':
        return float('nan')
    return 100.0 * float(value)


def optional_pyplot_available() -> Optional[str]:
    """None when plotting works, else the reason it does not."""
    try:
        _pyplot()
    except PlottingUnavailable as error:
        return str(error)
    return None


def _polar_axes(ax, direction_label: str = 'sea from (deg, relative to the bow)') -> None:
    """Bow up, the launch side to the right (MODEL.md §12.1: μ positive towards the launch side)."""
    ax.set_theta_zero_location('N')
    ax.set_theta_direction(-1)
    names = {0: '0° head', 90: '90°\nlaunch side', 180: '180° following', 270: '270°\nfar side'}
    ax.set_thetagrids(range(0, 360, 30), labels=[names.get(d, f'{d}°') for d in range(0, 360, 30)], fontsize=8)
    ax.set_rlabel_position(75.0)   # between the 60° and 90° spokes, clear of their labels
    ax.set_xlabel(direction_label, fontsize=9)


def _closed(directions_deg: Sequence[float], values: Sequence[float]) -> Tuple[np.ndarray, np.ndarray]:
    """Angles (rad) and values with the first point repeated at the end when the grid is a full circle."""
    theta = np.deg2rad(np.asarray(directions_deg, dtype=float))
    r = np.asarray(values, dtype=float)
    if len(directions_deg) > 2:
        theta, r = np.append(theta, theta[0] + 2.0 * np.pi), np.append(r, r[0])
    return theta, r


def plot_polar(rows: Sequence[Mapping[str, Any]], out_dir: Path, subtitle: str,
               heading_reach_deg: float = 30.0) -> List[Path]:
    """The operability polar of a directional workability study (MODEL.md §12.7):

    - ``polar_workability.png``, one polar panel per design: the workability (% of the time,
      sea states weighted by their probability) with the sea held at each relative
      direction, counting GO, and GO or CAUTION; with the side choice (the better of μ and
      −μ) and the heading choice (:func:`rescue_craft_sim.studies.polar.polar_summary`);
    - ``polar_nogo.png``, one panel per design: per sea state, the largest probability over
      the criteria of reaching a NO-GO level, against the direction, with the NO-GO trigger.
    """
    # lazy: the polar's pure functions, loaded with the plots that use them
    from rescue_craft_sim.decision.levels import Level
    from rescue_craft_sim.studies.polar import normalise_deg, polar_summary
    plt = _pyplot()
    out_dir = Path(out_dir)
    go = polar_summary(rows, heading_reach_deg)
    go_caution = polar_summary(rows, heading_reach_deg, (Level.GO, Level.CAUTION))
    designs = list(go)
    paths = []
    fig, axes = plt.subplots(1, len(designs), figsize=(5.6 * len(designs), 5.8), squeeze=False,
                             subplot_kw={'projection': 'polar'})
    for col, design in enumerate(designs):
        ax = axes[0, col]
        figures = go[design]
        directions = figures['directions_deg']
        curves = [('held, GO', figures['polar'], '#1f77b4', '-', 'o'),
                  ('held, GO or CAUTION', go_caution[design]['polar'], '#1f77b4', ':', None),
                  ('side choice (best of μ, −μ), GO', figures.get('side_choice'), '#2ca02c', '--', 's'),
                  (f'heading choice (±{figures.get("heading_reach_deg", 0):g}°), GO', figures.get('heading_choice'),
                   '#d62728', '-.', '^')]
        for label, values, colour, style, marker in curves:
            if not values:
                continue
            theta, r = _closed(directions, [values[d] for d in directions])
            ax.plot(theta, r, color=colour, linestyle=style, marker=marker, markersize=4, linewidth=1.3, label=label)
        ax.set_ylim(0.0, 100.0)
        ax.set_rgrids([25, 50, 75, 100], labels=['25', '50', '75', '100 %'], fontsize=8)
        _polar_axes(ax)
        ax.set_title(design, fontsize=11, pad=22)
        if col == 0:
            handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc='lower center', ncol=2, fontsize=LEGEND_PT, frameon=False)
    fig.suptitle(f'Operability polar: workability (% of the time, weighted by P(sea state)), {subtitle}',
                 fontsize=11)
    fig.tight_layout(rect=(0.0, 0.1, 1.0, 0.95))
    paths.append(out_dir / 'polar_workability.png')
    fig.savefig(paths[-1], dpi=DPI)
    plt.close(fig)

    fig, axes = plt.subplots(1, len(designs), figsize=(5.6 * len(designs), 6.2), squeeze=False,
                             subplot_kw={'projection': 'polar'})
    trigger_pct = 100.0 * float(rows[0]['nogo_probability'])
    seas = list(dict.fromkeys(str(r['sea_key']) for r in rows))
    colours = plt.get_cmap('viridis')(np.linspace(0.0, 0.95, max(len(seas), 1)))
    for col, design in enumerate(designs):
        ax = axes[0, col]
        directions = go[design]['directions_deg']
        for colour, sea in zip(colours, seas):
            largest = {}
            for row in rows:
                if row['design'] != design or str(row['sea_key']) != sea or row.get('direction_deg') in (None, ''):
                    continue
                values = [_pct(v) for k, v in row.items()
                          if k.endswith('.p_exceed') and not k.endswith('caution_p_exceed')]
                values = [v for v in values if np.isfinite(v)]
                largest[normalise_deg(float(row['direction_deg']))] = max(values) if values else float('nan')
            if not largest:
                continue
            theta, r_values = _closed(directions, [largest.get(d, float('nan')) for d in directions])
            ax.plot(theta, r_values, color=colour, marker='o', markersize=3, linewidth=1.2,
                    label=f'sea state {sea[2:] if sea.startswith("ss") else sea}')
        circle = np.linspace(0.0, 2.0 * np.pi, 181)
        ax.plot(circle, np.full_like(circle, trigger_pct), color='k', linestyle='--', linewidth=1.0,
                label=f'NO-GO trigger {trigger_pct:g} % (on the upper bound)')
        ax.set_ylim(0.0, 100.0)
        ax.set_rgrids([10, 25, 50, 75, 100], labels=['10', '25', '50', '75', '100 %'], fontsize=8)
        _polar_axes(ax)
        ax.set_title(design, fontsize=11, pad=22)
        if col == 0:
            handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc='lower center', ncol=4, fontsize=LEGEND_PT, frameon=False)
    fig.suptitle(f'P(reaching a NO-GO level), the largest over the criteria, against the sea\'s direction, '
                 f'{subtitle}', fontsize=11)
    fig.tight_layout(rect=(0.0, 0.12, 1.0, 0.95))
    paths.append(out_dir / 'polar_nogo.png')
    fig.savefig(paths[-1], dpi=DPI)
    plt.close(fig)
    return paths
