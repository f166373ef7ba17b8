"""Live replay into ROS (domain 65): a scenario bag drives the real launch_advisor node under
use_sim_time; its advisories match the bag's, and the offline harness reproduces the live
recording exactly.

A small scenario is generated here with the real model (4-run ensembles) so the test does
not depend on the checked-in library and stays short.
"""
from __future__ import annotations

import re
import signal
import sys
import time
from pathlib import Path

from bag_helpers import PYTHON, recorder_command, start, stop, wait_for_text
from rescue_craft_sim.bags.reader import BagError, open_bag
from rescue_craft_sim.bags.replay_harness import HarnessOptions, compare_advisories, replay_bag
from rescue_craft_sim.decision.levels import Level

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / 'scripts'))
import record_scenarios  # noqa: E402

CHECKPOINT = re.compile(r'checkpoint: (\d+) messages')
# values that say when a prediction ran and on how many samples (thread / DDS timing)
TIMING_KEYS = ('samples_accepted', 'input_age_s', 'window_s', 'stamp_s', 'window_restarts')


def predictions_recorded(bag: Path) -> int:
    """Advisories a prediction made (not STALE) in the bag as its last checkpoint left it."""
    try:
        with open_bag(bag) as reader:
            if '/advisory' not in reader.topics:
                return 0
            return sum(1 for m in reader.messages(['/advisory']) if m.message.level != Level.STALE.code)
    except BagError:
        return 0


def test_live_advisor_on_a_replayed_bag_matches_and_the_harness_reproduces_it(tmp_path, monkeypatch):
    domain = 65
    overrides = {'n_runs': 4, 'period_s': 8.0, 'workers': 1}
    monkeypatch.setattr(record_scenarios, 'ADVISOR_OVERRIDES', overrides)
    scenario = record_scenarios.Scenario('6', 'conventional', 606, duration_s=20.0)
    record_scenarios.make_scenario(scenario, tmp_path)
    source = tmp_path / scenario.name
    live = tmp_path / 'live'

    advisor_args = [PYTHON, '-m', 'rescue_craft_sim.ros.nodes.launch_advisor', '--ros-args',
                    '--params-file', str(REPO / 'config' / 'nodes' / 'launch_advisor.yaml'),
                    '-p', 'use_sim_time:=true', '-p', f'design:={scenario.design}']
    for key, value in overrides.items():
        advisor_args += ['-p', f'{key}:={value!r}']
    advisor = start(advisor_args, domain, tmp_path / 'advisor.log')
    recorder = start(recorder_command(live, 'use_sim_time:=true',
                                      'topics:=[/fpso/odom, /fpso/accel, /sea_state, /advisory]'),
                     domain, tmp_path / 'recorder.log')
    replay = None
    try:
        # inputs only: the advisory comes from the live node
        replay = start([PYTHON, '-m', 'rescue_craft_sim.cli', 'replay', str(source), '--rate', '2',
                        '--topics', '/fpso/odom', '/fpso/accel', '/sea_state',
                        '--clock-subscribers', '2', '--wait-for-topic', '/fpso/odom=2',
                        '--wait-for-topic', '/fpso/accel=2', '--wait-for-topic', '/sea_state=2',
                        '--wait-timeout', '60', '--hold', '1'],
                       domain, tmp_path / 'replay.log')
        replay.wait(timeout=240)
        assert replay.returncode == 0, (tmp_path / 'replay.log').read_text()
        # every replayed input is recorded, and (the last prediction may still be running)
        # the recording holds a prediction after the last input
        n_inputs = int(scenario.duration_s * scenario.rate_hz + 1) * 2 + 1
        n_predictions = 1 + int(scenario.duration_s // overrides['period_s'])
        wait_for_text(tmp_path / 'recorder.log',
                      lambda t: any(int(n) >= n_inputs + n_predictions for n in CHECKPOINT.findall(t)),
                      process=recorder)
        # that count includes STALE advisories (republished while a prediction runs): on a
        # loaded machine it was reached before any prediction was done (CI: none recorded).
        # The checkpointed bag is readable while it records: wait for the predictions themselves.
        deadline = time.monotonic() + 180.0
        while predictions_recorded(live) < n_predictions - 1 and time.monotonic() < deadline:
            time.sleep(0.5)
    finally:
        for process in (recorder, advisor):
            stop(process, signal.SIGINT)
        if replay is not None:
            stop(replay, signal.SIGINT)

    # 1. the offline harness reproduces the live recording (level, reason, every probability,
    # bound and percentile). Only the values that say how many samples the node held when it
    # took its snapshot may differ: a sample recorded just before an advisory's stamp can
    # reach the node just after its snapshot (seen once in CI: samples_accepted 1 vs 2).
    # A live bag does not carry the node's parameters: the harness is told them.
    result = replay_bag(live, HarnessOptions(design=scenario.design, advisor_overrides=overrides))
    assert result.schedule == 'recorded' and len(result.recorded_advisories) >= 2
    assert compare_advisories(result.recorded_advisories, result.advisory_records,
                              ignore=TIMING_KEYS) == []

    # 2. the live node's predictions equal the scenario bag's (same seeds, same sea state);
    #    only when they ran (samples held, input age) may differ
    expected = [r for r in replay_bag(source).recorded_advisories if r.level != 'STALE']
    got = [r for r in result.recorded_advisories if r.level != 'STALE']
    assert got and expected
    assert len(got) >= min(len(expected), n_predictions - 1)
    assert compare_advisories(expected[:1], got[:1], ignore=TIMING_KEYS) == []
    assert {(r.level, r.reason) for r in got} <= {(r.level, r.reason) for r in expected}
