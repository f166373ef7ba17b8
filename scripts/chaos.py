#!/usr/bin/env python3
"""Chaos run: the full node graph, a random node killed or stopped every 1-3 minutes, and an
outside checker that holds the fail-safe invariants.

    .venv/bin/python scripts/chaos.py [--duration 1800] [--period-min 60] [--period-max 180]
                                      [--seed 1] [--rate-factor 4] [--domain-id 150]
                                      [--workdir DIR] [--json FILE] [--must NODE:ACTION ...]
                                      [--core] [--node-param NODE:NAME:=VALUE ...]

Starts ``rescue-craft-sim graph --sim-time --rate-factor X --windows --record DIR/bag
--max-respawns 100 --alerts 127.0.0.1:PORT`` (concept davit, sea state 4, where GO is the normal
advisory, so that "no GO on old motion" has GOs to judge; bridge_alerts sends its sentences to a
UDP port nobody reads), a ``bridge_display`` on a free port, ``ship_sensors`` on a free UDP port
fed a gyro heading (HDT) and an MRU ($PSXN,24 + TSS1) at 20 Hz by this script, and the probe
(``rescue_craft_sim.ros.chaos_probe``, its own rclpy process on loopback in the same domain).
From the first completed advisory and launch window, every ``--period-min``..``--period-max``
wall seconds (seeded by ``--seed``) one fault from a shuffled deck: SIGKILL of fpso_motion,
launch_dynamics, limit_monitor, launch_advisor, wave_radar, launch_window, bridge_display,
bridge_alerts, ship_sensors or bag_recorder (the graph restarts it, the recorder into
``bag.restart<k>``; this script restarts the display and ship_sensors), SIGSTOP and, 3-10 s
later, SIGCONT of one of them, or a burst of malformed FPSO motion (non-finite values, published
by the probe from a second publisher that it removes again). After each recorder kill its bag
is checked with bag-verify's checker. The RSS of every node (its processes together, the
advisor's worker included) is sampled every ``--rss-interval`` s, and any process left over
from a killed node is reported. At the end: the invariant table
(rescue_craft_sim/supervisor/chaos.py), the faults, and the RSS per node.
Exit status 0 when every invariant held, 1 when one did not.

``--core`` runs only the motion, dynamics, monitor and advisor (no windows, recorder, display
or scene) and deals faults to them alone, warm at the first completed advisory: the short run
of test/test_chaos_graph.py, whose table has no bag row and a memory row too short to judge.

Stops only what it started, by PID: SIGCONT to a stopped node, SIGINT to the graph (which
stops its nodes), the display and the probe.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import asdict
from pathlib import Path
from typing import Dict, List, Optional, Set, Tuple

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')   # as rescue-craft-sim sets it

from rescue_craft_sim.bags.verify import verify_bag  # noqa: E402
from rescue_craft_sim.decision.levels import Level  # noqa: E402
from rescue_craft_sim.nmea.sentences import format_number, format_sentence  # noqa: E402
from rescue_craft_sim.supervisor.chaos import (ACTIONS, CHAOS_NODES, MALFORMED, Fault, FaultRecord, Row,  # noqa: E402
                                               Trace, evaluate, fault_schedule, format_table, read_trace_lines,
                                               settled)
from rescue_craft_sim.supervisor.graph import ManagedProcess, Supervisor, graph_environment, node_command  # noqa: E402
from rescue_craft_sim.supervisor.procfs import children_of, rss_mb, sessions  # noqa: E402
from rescue_craft_sim.settings.node_names import GRAPH_NODES  # noqa: E402

STARTED = re.compile(r'(?:re)?started (\w+) \(pid (\d+)\)')
COMPLETED = '|'.join(re.escape(level) for level in Level if level != Level.STALE)
FIRST_ADVISORY = re.compile(rf'ADVISORY ({COMPLETED}) ')
# a completed window search: its window, or STALE because the clock overtook it (a loaded machine)
FIRST_WINDOW = re.compile(rf'WINDOW +(({COMPLETED}) |STALE .*(has passed|aged past))')
WARM_UP_TIMEOUT_S = 300.0    # the graph's --advisory-timeout: then it runs on without one
START_TIMEOUT_S = 600.0      # the graph's start-up, kernels compiled on an empty cache included
DISPLAY = 'bridge_display'
SENSORS = 'ship_sensors'
SIDE_NODES = (DISPLAY, SENSORS)   # started and restarted by this script, not by the graph
SETTLE_CHECK_PERIOD_S = 1.0   # wall s between the --end-when-settled checks of the trace so far
DISPLAY_RESTART_S = 2.0      # as the graph's first respawn backoff (the display and ship_sensors)
HEADING_PERIOD_S = 0.05      # the fed gyro's and MRU's rate: 20 Hz (the MRU is silent after 0.5 s)
MALFORMED_SETTLE_S = 3.0     # a malformed burst counts as over this long after it was asked for


def _rescue_craft_sim() -> List[str]:
    script = Path(sys.executable).parent / 'rescue-craft-sim'
    return [str(script)] if script.is_file() else [sys.executable, '-m', 'rescue_craft_sim.cli']


class GraphOutput:
    """Reads the graph's stdout on a thread: the node PIDs (started / restarted) and the
    session's start; every line is kept for the log."""

    def __init__(self, stream, log) -> None:
        self.pids: Dict[str, int] = {}
        self.restarted: List[Tuple[float, str, int]] = []   # (wall, node, pid)
        self.session_start_wall: Optional[float] = None
        self.first_advisory_wall: Optional[float] = None
        self.first_window_wall: Optional[float] = None
        self.lock = threading.Lock()
        self._log = log
        self._thread = threading.Thread(target=self._read, args=(stream,), daemon=True)
        self._thread.start()

    def _read(self, stream) -> None:
        for line in stream:
            now = time.monotonic()
            self._log.write(f'{now:.3f} {line}')
            self._log.flush()
            with self.lock:
                for match in STARTED.finditer(line):
                    name, pid = match.group(1), int(match.group(2))
                    self.pids[name] = pid
                    if match.group(0).startswith('restarted'):
                        self.restarted.append((now, name, pid))
                if self.session_start_wall is None and line.startswith('graph started'):
                    self.session_start_wall = now
                if self.first_advisory_wall is None and FIRST_ADVISORY.search(line):
                    self.first_advisory_wall = now
                if self.first_window_wall is None and FIRST_WINDOW.search(line):
                    self.first_window_wall = now

    def snapshot(self) -> Tuple[Dict[str, int], List[Tuple[float, str, int]]]:
        with self.lock:
            return dict(self.pids), list(self.restarted)


def _parse_must(items: List[str]) -> List[Tuple[str, str]]:
    out = []
    for item in items:
        node, _, action = item.partition(':')
        node = CHAOS_NODES.get(node, node)
        if (node, action) != MALFORMED and (node not in CHAOS_NODES.values() or action not in ACTIONS):
            raise SystemExit(f'chaos.py: error: --must {item!r}: NODE:ACTION with NODE one of '
                             f'{", ".join(CHAOS_NODES)} and ACTION kill or stop, or motion:malformed')
        out.append((node, action))
    return out


def _current_bag(first: Path) -> Path:
    """The folder the running recorder writes: the newest of ``first``, ``first.restart<k>``."""
    folders = [first] + sorted(first.parent.glob(f'{first.name}.restart*'),
                               key=lambda p: int(p.name.rsplit('restart', 1)[1] or 0))
    existing = [p for p in folders if p.exists()]
    return existing[-1] if existing else first


def _free_port(kind: int) -> int:
    """A loopback port free now (the kernel's pick), for a node that must keep it across restarts."""
    with socket.socket(socket.AF_INET, kind) as probe:
        probe.bind(('127.0.0.1', 0))
        return int(probe.getsockname()[1])


def _signal(pid: int, sig: int) -> None:
    try:
        os.kill(pid, sig)
    except ProcessLookupError:
        pass


class ChaosRun:
    """One chaos run: starts the graph, the display and the probe, deals the faults, samples
    the RSS, stops what it started and builds the :class:`Trace`."""

    def __init__(self, args: argparse.Namespace, schedule: List[Fault], workdir: Path) -> None:
        self.args = args
        self.todo = list(schedule)
        self.workdir = workdir
        self.bag = workdir / 'bag'
        self.trace_path = workdir / 'probe.trace'
        self.env = graph_environment(args.domain_id)
        # the children import this checkout's package, as this script does
        self.env['PYTHONPATH'] = os.pathsep.join(filter(None, [str(ROOT), self.env.get('PYTHONPATH', '')]))
        self.supervisor = Supervisor(self.env)
        self.records: List[FaultRecord] = []
        self.stopped: List[Tuple[float, int, FaultRecord]] = []   # (SIGCONT due, pid, record)
        self.pending: List[FaultRecord] = []                      # kills waiting for the restart, bursts
        self.side: Dict[str, ManagedProcess] = {}      # the display and ship_sensors
        self.side_due: Dict[str, float] = {}           # when a killed one is restarted
        self.sensors_port = 0
        self._feeding = threading.Event()
        self.rss: Dict[str, List[Tuple[float, float]]] = {}
        self.known_pids: Dict[int, str] = {}
        self.orphans: Set[str] = set()
        self.start_wall = math.nan
        self.end_wall = math.nan
        self._logs = [open(workdir / name, 'w') for name in ('probe.log', 'graph.log', 'display.log',
                                                             'sensors.log')]

    # ------------------------------------------------------------------------- start
    def start(self) -> None:
        args = self.args
        self.probe = self.supervisor.start(
            'chaos_probe', [sys.executable, '-m', 'rescue_craft_sim.ros.chaos_probe', '--out', str(self.trace_path)],
            stdout=self._logs[0], stderr=subprocess.STDOUT)
        extras = ['--no-scene'] if args.core else ['--windows', '--record', str(self.bag),
                                                   '--alerts', f'127.0.0.1:{_free_port(socket.SOCK_DGRAM)}',
                                                   '--node-param', 'bridge_alerts:listen_port:=0',
                                                   # ship_sensors is the gyro here: one source on fpso/heading
                                                   '--node-param', 'fpso_motion:publish_directions:=false']
        for item in args.node_param:
            extras += ['--node-param', item]
        command = _rescue_craft_sim() + [
            'graph', '--sim-time', '--rate-factor', f'{args.rate_factor:g}', *extras,
            '--design', args.design, '--sea-state', str(args.sea_state), '--runs', str(args.runs),
            '--duration', f'{args.rate_factor * (args.duration + 600) * 2:.0f}', '--trigger-at', '60',
            '--max-respawns', '100', '--domain-id', str(args.domain_id)]
        self.graph = subprocess.Popen(command, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                      text=True, start_new_session=True)
        self.output = GraphOutput(self.graph.stdout, self._logs[1])
        deadline = time.monotonic() + START_TIMEOUT_S
        while self.output.session_start_wall is None:
            if self.graph.poll() is not None or time.monotonic() > deadline:
                raise SystemExit(f'chaos: the graph did not start (see {self.workdir / "graph.log"})')
            time.sleep(0.1)
        if not args.core:
            self.sensors_port = _free_port(socket.SOCK_DGRAM)
            for name in SIDE_NODES:
                self.side[name] = self._start_side(name)
            self._feeding.set()
            threading.Thread(target=self._feed_sensors, daemon=True).start()
        # The faults start once the graph is warm: the first completed advisory (a loaded
        # machine delays it; the graph's clock crawls until then), so that every fault has a
        # live advisory to break, and the first completed launch-window search (its worker's
        # memory is the window node's start-up, not a growth).
        deadline = self.output.session_start_wall + WARM_UP_TIMEOUT_S
        while (self.output.first_advisory_wall is None or (self.output.first_window_wall is None and not args.core)) \
                and time.monotonic() < deadline and self.graph.poll() is None:
            time.sleep(0.1)
        self.start_wall = time.monotonic()
        side = ', '.join(f'{name} pid {process.pid}' for name, process in self.side.items()) or 'no display'
        print(f'chaos: graph warm after {self.start_wall - self.output.session_start_wall:.1f} s of wall time '
              f'(first advisory{"" if args.core else ", first launch window"}); {side}', flush=True)

    def _start_side(self, name: str) -> ManagedProcess:
        parameters = {'port': 0} if name == DISPLAY else {'listen_port': self.sensors_port}
        log = self._logs[2 if name == DISPLAY else 3]
        return self.supervisor.start(name, node_command(name, parameters), stdout=log, stderr=subprocess.STDOUT)

    def _feed_sensors(self) -> None:
        """A gyro and an MRU for ship_sensors: HDT turning slowly (1°/s), and an MRU epoch
        ($PSXN,24 rates, then TSS1) rolling ±1° over 10 s, at ``1 / HEADING_PERIOD_S`` Hz, sent
        whether it listens or not. The advisor ignores ship_sensors' MRU fault while only the
        simulator (fpso_motion) publishes the motion, as here, so a silent MRU no longer holds
        the advisory STALE; it is fed so that ship_sensors is a live target."""
        def signed(value: float) -> str:   # TSS1's sign and four digits, in hundredths
            hundredths = int(round(value * 100))
            return ('-' if hundredths < 0 else ' ') + f'{abs(hundredths):04d}'
        heading_deg, t_s = 0.0, 0.0
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as out:
            while self._feeding.is_set():
                phase = 2.0 * math.pi * t_s / 10.0
                roll_deg, roll_rate_deg_s = math.sin(phase), 2.0 * math.pi / 10.0 * math.cos(phase)
                rates = ['24', format_number(roll_rate_deg_s, 3), '0.000', '0.000', '0.000']
                for line in (format_sentence('HEHDT', [format_number(heading_deg, 1), 'T']),
                             format_sentence('PSXN', rates),
                             f':000000 {signed(0.0)}F{signed(roll_deg)} {signed(0.0)}\r\n'):
                    out.sendto(line.encode('ascii'), ('127.0.0.1', self.sensors_port))
                heading_deg = (heading_deg + HEADING_PERIOD_S) % 360.0   # 1°/s
                t_s += HEADING_PERIOD_S
                time.sleep(HEADING_PERIOD_S)

    # ------------------------------------------------------------------------- the run
    def run(self) -> bool:
        """Deal the faults for ``--duration`` wall s; False if the graph or the probe ended early."""
        next_rss = next_settle_check = time.monotonic()
        end = self.start_wall + self.args.duration
        while time.monotonic() < end:
            now = time.monotonic()
            if self.graph.poll() is not None:
                print(f'chaos: the graph ended early (status {self.graph.returncode})', flush=True)
                return False
            if not self.probe.running():
                print(f'chaos: the probe died (status {self.probe.popen.returncode}, see '
                      f'{self.workdir / "probe.log"})', flush=True)
                return False
            pids, restarted = self.output.snapshot()
            pids.update({name: process.pid for name, process in self.side.items()})
            for name, pid in pids.items():
                self.known_pids.setdefault(pid, name)
            self._note_recoveries(now, restarted)
            self._resume_stopped(now)
            if self.todo and now >= self.start_wall + self.todo[0].at_s:
                self._inject(self.todo.pop(0), pids, now)
            if now >= next_rss:
                next_rss = now + self.args.rss_interval
                self._sample_rss(pids, now)
            if self.args.end_when_settled and not (self.todo or self.stopped or self.pending) \
                    and now >= next_settle_check:
                next_settle_check = now + SETTLE_CHECK_PERIOD_S
                if settled(self.trace(verify_bags=False), now):
                    self._say(now, 'settled: every fault recovered with a fresh advisory after it; the quiet '
                                   'end ends here')
                    return True
            time.sleep(0.05)
        return True

    def _say(self, now: float, what: str) -> None:
        print(f'chaos: +{now - self.start_wall:7.1f} s {what}', flush=True)

    def _note_recoveries(self, now: float, restarted: List[Tuple[float, str, int]]) -> None:
        for record in list(self.pending):
            if record.action == MALFORMED[1]:
                if now >= record.wall_s + MALFORMED_SETTLE_S:
                    record.recovered_wall_s = now
                    self.pending.remove(record)
                continue
            if record.node in SIDE_NODES:
                continue
            later = [wall for wall, name, _pid in restarted if name == record.node and wall >= record.wall_s]
            if later:
                record.recovered_wall_s = later[0]
                self.pending.remove(record)
                self._say(later[0], f'{record.node} restarted')
        for name, due in list(self.side_due.items()):
            if now < due:
                continue
            self.side[name] = self.supervisor.restart(self.side[name])
            del self.side_due[name]
            for record in [r for r in self.pending if r.node == name]:
                record.recovered_wall_s = time.monotonic()
                self.pending.remove(record)
            self._say(now, f'{name} restarted (pid {self.side[name].pid})')

    def _resume_stopped(self, now: float) -> None:
        for due, pid, record in list(self.stopped):
            if now >= due:
                _signal(pid, signal.SIGCONT)
                record.recovered_wall_s = time.monotonic()
                self.stopped.remove((due, pid, record))
                self._say(now, f'SIGCONT {record.node}')

    def _inject(self, fault: Fault, pids: Dict[str, int], now: float) -> None:
        pid = pids.get(fault.node)
        busy = {r.node for r in self.pending} | {r.node for _due, _pid, r in self.stopped}
        if (fault.node, fault.action) == MALFORMED:
            if fault.node in busy:
                self._say(now, f'skipped the malformed motion ({fault.node} is down)')
                return
            record = FaultRecord(fault.node, fault.action, time.monotonic())
            self.records.append(record)
            self.pending.append(record)
            _signal(self.probe.pid, signal.SIGUSR1)   # the probe publishes the burst
            self._say(now, 'malformed FPSO motion (a burst from the probe)')
            return
        if pid is None or fault.node in busy:
            self._say(now, f'skipped {fault.action} {fault.node} (not running)')
            return
        record = FaultRecord(fault.node, fault.action, time.monotonic())
        self.records.append(record)
        if fault.action == 'stop':
            _signal(pid, signal.SIGSTOP)
            self.stopped.append((time.monotonic() + fault.stop_s, pid, record))
            self._say(now, f'stop {fault.node} (pid {pid}) for {fault.stop_s:.1f} s')
            return
        if fault.node == 'bag_recorder':
            record.bag = str(_current_bag(self.bag))
        _signal(pid, signal.SIGKILL)
        self.pending.append(record)
        if fault.node in self.side:
            self.side[fault.node].popen.wait(timeout=10)
            self.side_due[fault.node] = time.monotonic() + DISPLAY_RESTART_S
        if record.bag:
            time.sleep(0.3)   # the recorder is gone: its files are what they will stay
            report = verify_bag(record.bag)
            record.bag_ok, record.bag_verdict = report.ok, report.summary()
        self._say(now, f'kill {fault.node} (pid {pid})' + (f'; its bag: {record.bag_verdict}' if record.bag else ''))

    def _sample_rss(self, pids: Dict[str, int], now: float) -> None:
        for name, pid in pids.items():
            own = rss_mb(pid)
            if own is None:
                continue
            total = own + sum(v for v in (rss_mb(child) for child in children_of(pid)) if v is not None)
            self.rss.setdefault(name, []).append((now, total))
        live = set(pids.values())
        for pid, sid, proc in sessions():
            if sid in self.known_pids and sid not in live and pid != sid:
                self.orphans.add(f'{proc} (pid {pid}) of {self.known_pids[sid]} (pid {sid}), which had died')

    # ------------------------------------------------------------------------- stop
    def stop(self) -> None:
        for _due, pid, record in self.stopped:
            _signal(pid, signal.SIGCONT)
            record.recovered_wall_s = time.monotonic()
        self.end_wall = time.monotonic()
        self._feeding.clear()
        for process in self.side.values():
            self.supervisor.stop(process)
        if getattr(self, 'graph', None) is not None and self.graph.poll() is None:
            self.graph.send_signal(signal.SIGINT)
            try:
                self.graph.wait(timeout=60)
            except subprocess.TimeoutExpired:
                self.graph.kill()
                self.graph.wait()
        if getattr(self, 'probe', None) is not None:
            self.supervisor.stop(self.probe)
        time.sleep(1.0)
        for pid, sid, name in sessions():
            if sid in self.known_pids and sid != pid:
                self.orphans.add(f'{name} (pid {pid}) of {self.known_pids[sid]} (pid {sid}) after the stop')
        for log in self._logs:
            log.close()

    def trace(self, verify_bags: bool = True) -> Trace:
        with open(self.trace_path, encoding='utf-8') as handle:
            stamps, walls, advisories, clock, self.links, malformed_seen = read_trace_lines(handle)
        bags = {}
        folders = sorted(p for p in self.workdir.glob('bag*') if p.is_dir()) if verify_bags else []
        for folder in folders:
            report = verify_bag(folder)
            bags[str(folder)] = (report.ok, report.summary())
        _pids, restarted = self.output.snapshot()
        return Trace(stamps, walls, advisories, clock, self.records, self.end_wall, bags, self.rss,
                     sorted(self.orphans), restarts=[(wall, name) for wall, name, _pid in restarted],
                     malformed_seen=malformed_seen)


def _report(run: ChaosRun, trace: Trace, rows: List[Row]) -> Dict[str, object]:
    start, end = run.start_wall, run.end_wall
    advisories = trace.advisories
    simulated_s = trace.sim_at(end) - trace.sim_at(start)
    print('\nchaos: invariants')
    print(format_table(rows))
    print(f'\nchaos: {len(run.records)} faults; {len(trace.motion_stamp_s)} motion samples, {len(advisories)} '
          f'advisories seen ({sum(a.level == Level.GO for a in advisories)} GO, '
          f'{sum(a.level == Level.STALE for a in advisories)} STALE), {len(run.links)} liveliness/deadline '
          f'events; simulated {simulated_s:.0f} s in {end - start:.0f} s of wall time '
          f'(x{simulated_s / (end - start):.1f})')
    for record in run.records:
        recovery = record.recovered_wall_s - record.wall_s
        print(f'  +{record.wall_s - start:7.1f} s {record.action:<9} {record.node:<16} recovered after '
              f'{recovery:5.1f} s' + (f'; bag {Path(record.bag).name}: {record.bag_verdict}' if record.bag else ''))
    print('\nchaos: RSS per node, MB (its processes together): first, peak, last')
    summary = {}
    for node, points in sorted(run.rss.items()):
        values = [mb for _t, mb in points]
        summary[node] = {'first_mb': values[0], 'peak_mb': max(values), 'last_mb': values[-1], 'samples': len(values)}
        print(f'  {node:<16} {values[0]:7.1f} {max(values):7.1f} {values[-1]:7.1f}   ({len(values)} samples)')
    return {'rows': [asdict(r) for r in rows], 'rss': summary, 'faults': [asdict(r) for r in run.records],
            'motion_samples': int(len(trace.motion_stamp_s)), 'advisories': len(advisories),
            'go': sum(a.level == Level.GO for a in advisories), 'wall_s': end - start,
            'simulated_s': simulated_s, 'orphans': trace.orphans}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--duration', type=float, default=1800.0, help='wall s of chaos (default 1800)')
    parser.add_argument('--period-min', type=float, default=60.0, help='shortest wall s between faults (60)')
    parser.add_argument('--period-max', type=float, default=180.0, help='longest wall s between faults (180)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the fault schedule (1)')
    parser.add_argument('--rate-factor', type=float, default=4.0, help='simulated s per wall s (4)')
    parser.add_argument('--runs', type=int, default=50, help='ensemble size of each prediction (50)')
    parser.add_argument('--design', default='concept')
    parser.add_argument('--sea-state', default='4')
    parser.add_argument('--domain-id', type=int, default=int(os.environ.get('ROS_DOMAIN_ID', '150')))
    parser.add_argument('--quiet-end', type=float, default=None,
                        help='wall s at the end without faults, to see the last recovery (default: '
                             '--period-min, at least 40)')
    parser.add_argument('--end-when-settled', action='store_true',
                        help='end the quiet end as soon as every fault has recovered with a fresh advisory '
                             'after it and each malformed burst\'s quiet time is over (the short test run)')
    parser.add_argument('--rss-interval', type=float, default=5.0, help='wall s between RSS samples (5)')
    parser.add_argument('--must', action='append', default=[], metavar='NODE:ACTION',
                        help='faults dealt first, e.g. motion:kill recorder:kill motion:malformed (repeatable)')
    parser.add_argument('--workdir', type=Path, default=None, help='trace, logs and bags (default: a temp dir)')
    parser.add_argument('--keep', action='store_true', help='keep the temp workdir')
    parser.add_argument('--json', type=Path, default=None, help='write the rows, faults and RSS here')
    parser.add_argument('--node-param', action='append', default=[], metavar='NODE:NAME:=VALUE',
                        help="passed to graph's --node-param, e.g. launch_advisor:period_s:=10 (repeatable)")
    parser.add_argument('--core', action='store_true',
                        help='only motion, dynamics, monitor and advisor, faults to them alone (the short test run)')
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    args = _parser().parse_args(argv)
    must = _parse_must(args.must)
    quiet = max(args.period_min, 40.0) if args.quiet_end is None else args.quiet_end
    nodes = GRAPH_NODES if args.core else tuple(CHAOS_NODES.values())
    schedule = fault_schedule(args.seed, args.duration, args.period_min, args.period_max, nodes=nodes, must=must,
                              quiet_end_s=quiet)
    workdir = args.workdir or Path(tempfile.mkdtemp(prefix='chaos_'))
    workdir.mkdir(parents=True, exist_ok=True)
    print(f'chaos: seed {args.seed}, {len(schedule)} faults in {args.duration:g} s of wall time, graph at '
          f'x{args.rate_factor:g}, ROS_DOMAIN_ID {args.domain_id}, workdir {workdir}', flush=True)
    for fault in schedule:
        print(f'  planned: +{fault.at_s:7.1f} s {fault.action:<9} {fault.node}'
              + (f' for {fault.stop_s:.1f} s' if fault.action == 'stop' else ''), flush=True)
    run = ChaosRun(args, schedule, workdir)
    completed = False
    try:
        run.start()
        completed = run.run()
    except KeyboardInterrupt:
        print('chaos: interrupted', flush=True)
    finally:
        run.stop()
    if math.isnan(run.start_wall):
        return 1
    trace = run.trace()
    rows = evaluate(trace, run.start_wall)
    report = _report(run, trace, rows)
    # --core: no recorder to kill, and a run too short to judge memory by its thirds
    judged = [row for row in rows if not (args.core and row.invariant.startswith(('bag-verify', 'flat memory')))]
    held = all(row.held for row in judged)
    if args.json:
        args.json.write_text(json.dumps({'held': held, 'completed': completed, **report}, indent=1))
    if args.workdir is None and not args.keep:
        shutil.rmtree(workdir, ignore_errors=True)
    return 0 if held and completed else 1


if __name__ == '__main__':
    sys.exit(main())
