#!/usr/bin/env python3
"""What one decision record of the advisor costs (``launch_advisor``'s
``~/write_decision_record``): the wall time of ``write_advisor_record`` for an advisor core's
latest prediction (sea state 4, 30 fake benign launches: the record's cost does not depend on
how the ensemble was made), the first one loading matplotlib; and the page's size.

    .venv/bin/python scripts/bench_decision_record.py [--repeat 3]
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / 'test'))

from launch_fakes import benign  # noqa: E402
from rescue_craft_sim.decision.advisory import load_advisor_settings  # noqa: E402
from rescue_craft_sim.live.advisor import AdvisorCore, load_advisor_node_settings  # noqa: E402
from rescue_craft_sim.live.clock import ManualClock  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.studies.decision_record import write_advisor_record  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeat', type=int, default=3)
    args = parser.parse_args()
    settings = load_advisor_settings(overrides={'n_runs': 30, 'source': 'sea_state', 'period_s': 600.0})
    clock = ManualClock()
    core = AdvisorCore(settings, load_advisor_node_settings(overrides={'sea_state_input': 'parameters'}),
                       sea_state_by_number('4'), clock,
                       simulate=lambda config, sea, seeds, **_: [benign(s, design=config.design) for s in seeds])
    for k in range(1, 31):   # 3 s of motion at 10 Hz: fresh data, a prediction (inline)
        clock.set(k / 10.0)
        core.on_motion(k / 10.0, np.zeros(3), np.zeros(3), np.zeros(3))
        core.on_check()
    folder = tempfile.mkdtemp(prefix='decision_records_')
    for k in range(args.repeat):
        start = time.perf_counter()
        ok, path = write_advisor_record(folder, core.last_prediction, core.publication.current, core.advisor.policy,
                                        'port', core.advisor.launch_config.waves, 'bench', 'bench')
        took_s = time.perf_counter() - start
        print(f'record {k + 1}: {took_s:.3f} s, {"written" if ok else "refused"}: '
              f'{os.path.getsize(path) if ok else path}{" bytes" if ok else ""}')
    load = os.getloadavg()[0] if hasattr(os, 'getloadavg') else float('nan')
    print(f'load average {load:.1f} on {os.cpu_count()} cores; records in {folder}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
