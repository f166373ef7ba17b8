"""A short chaos run on the real graph (ROS_DOMAIN_ID 14): three faults in a row on the motion
source, judged by the outside probe's trace (scripts/chaos.py --core, supervisor/chaos.py).

``graph --sim-time`` at x2 (motion, dynamics, monitor, advisor; concept davit, sea state 4,
where GO is the normal advisory; 25 runs a prediction, one every 10 s) and the chaos probe.
Once the first advisory is out, in the seed's order about 8.5 s of wall time apart: a SIGKILL
of fpso_motion (the graph restarts it), a SIGSTOP of it for 7.4 s, then SIGCONT, and a burst
of malformed FPSO motion (non-finite values from a second publisher); then up to 60 s
without faults, so that the last recovery is seen too on a loaded machine (on a fresh clone,
kernels compiling beside it, the fresh advisories came up to 37 s after their recoveries, and
a 30 s quiet end did not see the last one); the run ends as soon as every recovery has had
its fresh advisory and the burst's quiet time is over (``--end-when-settled``). The rows
that must hold, each exercised:

- no GO (or CAUTION) sent while the newest motion sample was more than 2 s old (sim);
- STALE within 2 s (sim) of each loss of the motion (the kill and the stop);
- the malformed burst reached the graph and no node died of it;
- after each fault's recovery, a fresh advisory (a prediction started after it).

The bag and memory rows of the long run are not judged here (no recorder; a minute is too
short for a memory trend): docs/ros_interface.md "Chaos run" has the 25-minute run. About
100 s of wall time on a quiet machine (the first prediction included).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip('rclpy')

DOMAIN_ID = 14
REPO = Path(__file__).resolve().parents[1]
JUDGED = ('no GO on motion older than', 'STALE within', 'malformed motion brings no node down',
          'a fresh advisory after each recovery')


def test_three_motion_faults_in_a_row_keep_the_fail_safe_invariants(tmp_path):
    workdir, report = tmp_path / 'chaos', tmp_path / 'chaos.json'
    command = [sys.executable, str(REPO / 'scripts' / 'chaos.py'), '--core', '--duration', '86',
               '--period-min', '8', '--period-max', '9', '--quiet-end', '60', '--end-when-settled',
               '--rate-factor', '2', '--runs', '25',
               '--seed', '3', '--must', 'motion:malformed', '--must', 'motion:kill', '--must', 'motion:stop',
               '--node-param', 'launch_advisor:period_s:=10.0', '--domain-id', str(DOMAIN_ID),
               '--workdir', str(workdir), '--json', str(report)]
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', ROS_DOMAIN_ID=str(DOMAIN_ID))
    env.pop('ROS_LOCALHOST_ONLY', None)
    done = subprocess.run(command, env=env, cwd=str(REPO), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=600)
    output = done.stdout
    print(output)
    assert report.exists(), output[-4000:]
    result = json.loads(report.read_text())
    assert result['completed'], output[-4000:]
    faults = sorted(f['action'] for f in result['faults'] if f['node'] == 'fpso_motion')
    assert faults == ['kill', 'malformed', 'stop'], output   # each dealt (in the seed's order), none skipped
    rows = {row['invariant']: row for row in result['rows']}
    for prefix in JUDGED:
        [row] = [r for name, r in rows.items() if name.startswith(prefix)]
        assert row['held'] and row['checked'] >= 1, f'{row["invariant"]}: {row["detail"]}\n{output[-4000:]}'
    assert rows['STALE within 2 s of losing the motion']['checked'] == 2, output   # the kill and the stop
    assert result['go'] >= 1, 'no GO seen: the "no GO on old motion" row judged nothing'
    assert done.returncode == 0, output[-4000:]
    assert not result['orphans'], result['orphans']
