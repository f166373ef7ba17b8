"""PNG plots for studies: sample launch time series against the limit levels, and exceedance
probability against sea state per design. matplotlib is optional: it is imported only
here, with the Agg backend (no screen), and a clear error says how to get it."""
from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence

import numpy as np

from .limits import GRAVITY_M_S2, LimitPolicy

PHASE_NAMES = ('stowed', 'lowering', 'splash_zone', 'released')


class PlottingUnavailable(RuntimeError):
    """matplotlib is not installed."""


def _pyplot():
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError as error:  # pragma: no cover - depends on the installation
        raise PlottingUnavailable('plots need matplotlib: install it into the venv '
                                  '(pip install matplotlib) or run the study with --no-plots') from error
    return plt


def _phase_mask(series: Mapping[str, np.ndarray], names: Sequence[str]) -> np.ndarray:
    phase = np.asarray(series['phase'])
    codes = [PHASE_NAMES.index(n) for n in names]
    return np.isin(np.round(phase).astype(int), codes)


def _levels(ax, levels: Sequence[float], labels: Sequence[str], color: str = 'tab:red') -> None:
    for value, label, style in zip(levels, labels, ('--', '-.', ':', '-')):
        ax.axhline(value, color=color, linestyle=style, linewidth=1.0, label=label)


def plot_sample_launches(launches: Mapping[str, Mapping[str, np.ndarray]], policy: LimitPolicy,
                         path: Path, title: str) -> Path:
    """One column per launch (e.g. per design): horizontal acceleration in the launch phase
    against the HSC levels, vertical acceleration in the splash zone against the Nordforsk
    levels, and wire tension against MBL/6 and MBL. ``launches``: label → time series of
    :func:`rescue_craft_sim.simulation.simulate_launch` (``output_rate_hz`` set)."""
    plt = _pyplot()
    horizontal = policy.criterion('accel_y_launch').levels
    vertical = policy.criterion('accel_z_up_splash').levels
    mbl, sf = policy.wire_mbl_n, policy.wire_safety_factor
    n = len(launches)
    fig, axes = plt.subplots(3, n, figsize=(6.0 * n, 9.0), squeeze=False, sharex='col')
    for col, (label, series) in enumerate(launches.items()):
        t = np.asarray(series['time_s'])
        launch = _phase_mask(series, ('stowed', 'lowering'))
        splash = _phase_mask(series, ('splash_zone',))
        ay = np.abs(np.asarray(series['craft_ay_m_s2'])) / GRAVITY_M_S2
        az = np.asarray(series['craft_az_m_s2']) / GRAVITY_M_S2
        ax = axes[0, col]
        ax.plot(t, np.where(launch, ay, np.nan), color='tab:blue', linewidth=0.8, label='|a_y|, launch phase')
        ax.plot(t, np.where(launch, np.nan, ay), color='0.75', linewidth=0.6, label='|a_y|, other phases')
        _levels(ax, horizontal, [f'HSC level {i + 1}: {v:g} g' for i, v in enumerate(horizontal)])
        ax.set_ylabel('horizontal acceleration (g)')
        ax.set_title(label)
        ax = axes[1, col]
        ax.plot(t, np.where(splash, az, np.nan), color='tab:blue', linewidth=0.8, label='a_z, splash zone')
        ax.plot(t, np.where(splash, np.nan, az), color='0.75', linewidth=0.6, label='a_z, other phases')
        _levels(ax, vertical, [f'Nordforsk level {i + 1}: {v:g} g' for i, v in enumerate(vertical)])
        ax.axhline(-1.0, color='k', linestyle=':', linewidth=0.8, label='free fall (-1 g)')
        ax.set_ylabel('vertical acceleration (g, + up)')
        ax = axes[2, col]
        ax.plot(t, np.asarray(series['wire_tension_n']) / 1000.0, color='tab:blue', linewidth=0.8,
                label='wire tension')
        _levels(ax, [mbl / sf / 1000.0, mbl / 1000.0], [f'MBL/{sf:g} = {mbl / sf / 1000:.1f} kN',
                                                         f'MBL = {mbl / 1000:.0f} kN'])
        # scale to MBL/SF (the NO-GO level); MBL shows only when a peak comes near it
        ax.set_ylim(0.0, max(1.15 * mbl / sf, 1.1 * float(np.nanmax(series['wire_tension_n']))) / 1000.0)
        ax.set_ylabel('wire tension (kN)')
        ax.set_xlabel('time from launch start (s)')
        for row in range(3):
            axes[row, col].grid(True, alpha=0.3)
            axes[row, col].legend(fontsize=7, loc='upper left')
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_exceedance(rows: List[Dict], criteria: Sequence[str], path: Path, title: str,
                    x_key: str = 'sea_state', x_label: str = 'sea state') -> Path:
    """Probability of reaching each criterion's NO-GO level against sea state, one panel
    per design (``rows`` from :func:`rescue_craft_sim.workability.summarise`)."""
    plt = _pyplot()
    designs = list(dict.fromkeys(r['design'] for r in rows))
    fig, axes = plt.subplots(1, len(designs), figsize=(6.5 * len(designs), 4.5), squeeze=False, sharey=True)
    for col, design in enumerate(designs):
        ax = axes[0, col]
        mine = [r for r in rows if r['design'] == design]
        x = [float(r[x_key]) for r in mine]
        styles = iter([(m, ls) for ls in ('-', '--', ':') for m in ('o', 's', '^', 'v', 'D', 'x')])
        for name in criteria:
            p = [r.get(f'{name}.p_exceed') for r in mine]
            if all(v is None for v in p):
                continue
            y = np.array([np.nan if v is None else 100.0 * v for v in p])
            if np.nanmax(y) <= 0:
                continue  # keep the legend to criteria that ever matter
            marker, style = next(styles)  # distinct styles: curves of 100 % often coincide
            ax.plot(x, y, marker=marker, linestyle=style, linewidth=1.2, markersize=5, label=name)
        ax.axhline(100.0 * mine[0]['nogo_probability'], color='k', linestyle='--', linewidth=0.8,
                   label='NO-GO trigger')
        ax.set_title(design)
        if x_key == 'sea_state':
            ax.set_xticks(sorted(set(x)))
        ax.set_xlabel(x_label)
        ax.set_ylabel('P(reaching NO-GO level) (%)')
        ax.set_ylim(-2, 102)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def optional_pyplot_available() -> Optional[str]:
    """None when plotting works, else the reason it does not."""
    try:
        _pyplot()
    except PlottingUnavailable as error:
        return str(error)
    return None
