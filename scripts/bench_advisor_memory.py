#!/usr/bin/env python3
"""The advisor's memory without ROS (prints figures, asserts nothing).

    .venv/bin/python scripts/bench_advisor_memory.py prediction [--source measured] [--runs 30]
                                                                 [--window-s 1300]
    .venv/bin/python scripts/bench_advisor_memory.py window [--period-s 30] [--sim-s 3600]

``prediction``: in this (fresh) process, as the advisor's worker does, one prediction and then
a second one of a LaunchAdvisor (concept davit, sea state 4) whose window holds
``--window-s`` of FPSO motion at 50 Hz (from the RAO response); prints the RSS before and
after and the peak (``ru_maxrss``). Run it once per ``--source`` (sea_state, measured): the
peak is the process's, so one source per process.

``window``: the node's side of the window: samples at 50 Hz into a LaunchAdvisor and, every
``--period-s`` of simulated time, a snapshot pickled as the worker pool sends it; the RSS
every 300 s of simulated time. A bounded window levels off once it holds ``max_window_s``.
"""
from __future__ import annotations

import argparse
import pickle
import resource
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from rescue_craft_sim.decision.advisory import LaunchAdvisor, load_advisor_settings  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402

RATE_HZ = 50.0   # fpso_motion's rate


def rss_mb() -> float:
    """VmRSS of this process, MB (10^6 bytes)."""
    for line in Path('/proc/self/status').read_text().splitlines():
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) * 1024 / 1e6
    return float('nan')


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 / 1e6


def prediction(source: str, runs: int, window_s: float) -> None:
    from rescue_craft_sim.craft import simulation  # noqa: F401 - loaded first, as the worker's warm-up does
    from rescue_craft_sim.craft.parameters import load_launch_config
    from rescue_craft_sim.sea.waves import realise_waves
    from rescue_craft_sim.vessel.fpso_motion import fpso_response
    from rescue_craft_sim.vessel.rao import load_rao_table

    sea = sea_state_by_number(4)
    config = load_launch_config('concept')
    settings = load_advisor_settings(overrides={'n_runs': runs, 'source': source})
    advisor = LaunchAdvisor(settings, sea, 'concept', launch_config=config)
    response = fpso_response(realise_waves(sea, 99), load_rao_table(config.fpso.rao_path()))
    t_s = np.arange(0.0, window_s, 1.0 / RATE_HZ)
    motion = response.motion(t_s)
    for i, t in enumerate(t_s):
        advisor.add_motion(t, motion.displacement[:, i], motion.velocity[:, i], motion.acceleration[:, i])
    del motion
    snapshot = advisor.snapshot()   # what the worker receives
    for which in ('first', 'second'):
        before, started = rss_mb(), time.monotonic()
        advisory = snapshot.predict(float(t_s[-1]))
        print(f'{which} prediction, {runs} runs, window {advisor.window_s:.0f} s, source '
              f'{advisory.values.get("source")} ({advisory.level}): RSS {before:.0f} -> {rss_mb():.0f} MB, '
              f'peak {peak_mb():.0f} MB, {time.monotonic() - started:.0f} s', flush=True)


def window(period_s: float, sim_s: float) -> None:
    advisor = LaunchAdvisor(load_advisor_settings(), sea_state_by_number(4), 'concept')
    every = max(1, int(round(period_s * RATE_HZ)))
    report = int(round(300.0 * RATE_HZ))
    sent = b''
    for k in range(int(sim_s * RATE_HZ) + 1):
        t = k / RATE_HZ
        phase = np.array([0.6 * t, 0.7 * t, 0.5 * t])
        advisor.add_motion(t, 0.1 * np.sin(phase), 0.1 * np.cos(phase), 0.05 * np.sin(phase), now_s=t)
        if k % every == 0:
            sent = pickle.dumps(advisor.snapshot(), protocol=pickle.HIGHEST_PROTOCOL)   # the call item in flight
        if k % report == 0:
            print(f't {t:6.0f} s, window {advisor.window_s:5.0f} s: RSS {rss_mb():6.1f} MB '
                  f'(a pickled snapshot {len(sent) / 1e6:.1f} MB)', flush=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    sub = parser.add_subparsers(dest='what', required=True)
    one = sub.add_parser('prediction', help='one prediction and a second, RSS and peak')
    one.add_argument('--source', choices=('sea_state', 'measured'), default='measured')
    one.add_argument('--runs', type=int, default=30)
    one.add_argument('--window-s', type=float, default=1300.0)
    ring = sub.add_parser('window', help="the node's window and its snapshots, RSS over simulated time")
    ring.add_argument('--period-s', type=float, default=30.0, help="the advisor's period_s (30)")
    ring.add_argument('--sim-s', type=float, default=3600.0)
    args = parser.parse_args()
    if args.what == 'prediction':
        prediction(args.source, args.runs, args.window_s)
    else:
        window(args.period_s, args.sim_s)
    return 0


if __name__ == '__main__':
    sys.exit(main())
