"""The README's main job on a busy machine (ROS_DOMAIN_ID 164).

``scripts/run_main.sh`` (200-run predictions at x4), shortened to 40 s of simulated time,
beside two CPU hogs (busy loops at normal priority, one per core, started here and ended by
PID). The advisor's worker runs at nice 10, so the hogs leave it a small share of the CPU:
its first prediction takes many times longer than on an idle machine. The job must still
print a completed advisory (GO / CAUTION / NO-GO), say on the way how far the prediction has
got, and trigger the launch only after that advisory, or say plainly that it launches while
STALE. Nothing here is skipped or relaxed under load: working loaded is the point.
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip('rclpy')

from rescue_craft_sim.supervisor.graph import graph_environment  # noqa: E402

DOMAIN_ID = 164
REPO = Path(__file__).resolve().parents[1]
HOGS = 2
COMPLETED = re.compile(r'ADVISORY (GO|CAUTION|NO-GO) ')


def test_the_main_job_gives_an_advisory_and_then_the_launch_beside_cpu_hogs():
    hogs = [subprocess.Popen([sys.executable, '-c', 'while True: pass']) for _ in range(HOGS)]
    job = None
    try:
        job = subprocess.Popen([str(REPO / 'scripts' / 'run_main.sh'), '--duration', '40',
                                '--domain-id', str(DOMAIN_ID)],
                               env=graph_environment(DOMAIN_ID), text=True, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, start_new_session=True)
        out, err = job.communicate(timeout=900)
    finally:
        if job is not None and job.poll() is None:
            os.killpg(job.pid, signal.SIGKILL)
        for hog in hogs:
            hog.kill()
            hog.wait()
    assert job.returncode == 0, out + err
    assert 'Traceback' not in err, err
    lines = out.splitlines()
    completed = [i for i, line in enumerate(lines) if COMPLETED.search(line)]
    assert completed, out                                   # the first advisory came
    assert re.search(r'prediction running: \d+/200 launches', out), out   # and said how far it had got
    triggered = [i for i, line in enumerate(lines) if 'launch triggered' in line]
    plainly_stale = [i for i, line in enumerate(lines) if 'launching while the advisory is STALE' in line]
    assert len(triggered) == 1, out
    assert completed[0] < triggered[0] or (plainly_stale and plainly_stale[0] < triggered[0]), out
    assert 'launch/start: accepted' in out and 'duration reached' in out, out
