#!/usr/bin/env python3
"""Make the scenario library in bags/: sea states 2-8 x both designs, fixed seeds, + bags/index.yaml;
two launch-window scenarios (radar scans + launch_window, 160 s), see WINDOW_SCENARIOS, and two
directional ones (a head sea, the lee), see DIRECTION_SCENARIOS; and a recovery and a launch
then recovery, see RECOVERY_SCENARIOS; and a lift-window scenario, see LIFT_WINDOW_SCENARIOS; and
a lee-advice session (the directions on fpso/heading and wave_direction, the advisor's
lee_advice), see LEE_ADVICE_SCENARIOS.

    .venv/bin/python scripts/record_scenarios.py            # all 23 (refuses to replace a bag)
    .venv/bin/python scripts/record_scenarios.py --force    # re-make them (same seed -> same bytes)
    .venv/bin/python scripts/record_scenarios.py --only ss5_conventional --out /tmp/lib
    .venv/bin/python scripts/record_scenarios.py --check    # are the bags current? (exit 1 if not)

How (and why not by running the live graph with --record): the bags are generated directly
from the core, through the very code paths the nodes publish with:

- FPSO CoG and nock motion: ``MotionSource`` (what ``fpso_motion`` samples) on the node's
  sample grid, turned into messages by ``FpsoMotionNode.publish_sample`` itself (called on
  a collector instead of publishers) and ``conversions``;
- the sea state, latched: ``conversions.sea_state_to_status``, as ``fpso_motion`` publishes it;
- the true heading and wave direction (lee-advice scenario): ``FpsoMotionNode.publish_directions``
  itself (on collectors) at the ticks its ``PeriodicDue`` picks on the sample grid, after that
  tick's samples;
- wave radar scans (window scenarios): ``wave_radar.scan_messages``, what the
  ``wave_radar`` node publishes, scan k stamped k x 2.5 s from k = 0;
- advisories (and, once a launch is in the scenario, craft motion, tension, phase, events
  and limit status; in a window scenario the ``launch_window`` output): the offline replay
  harness, i.e. the core objects the nodes wrap, on the node's timers in simulated time,
  converted by ``conversions``;
- serialised by ``rclpy.serialization`` (the CDR the DDS layer carries; its alignment
  padding zeroed, see :func:`canonical_cdr`), timestamped with the message stamp (what the
  recorder writes under sim time with no latency).

A live recording depends on scheduling (which sample a prediction saw, DDS delivery
order), so "same seed -> same messages" would hold for contents at best; generated bags
are identical byte for byte on every run on one machine (on another CPU the floating-point
last digits differ, so ``--check`` and the replay tests compare numbers to 1e-6 relative:
``rescue_craft_sim/bags/compare.py``), take seconds instead of minutes, and still carry
exactly what the graph publishes. A live recording is what ``rescue-craft-sim graph
--record`` is for; the harness's ``recorded`` schedule replays those too.
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from rclpy.serialization import serialize_message  # noqa: E402

from rescue_craft_sim.bags.compare import differing_topics  # noqa: E402
from rescue_craft_sim.bags.reader import jazzy_typestore, open_bag  # noqa: E402
from rescue_craft_sim.bags.writer import BagWriter  # noqa: E402  (MCAP chunk, data and summary CRCs)
from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry  # noqa: E402
from rescue_craft_sim.live.message_fields import LAUNCH_SIDE_KEY, TWIST_FRAME_KEY  # noqa: E402
from rescue_craft_sim.ros.conversions import harness_output_message  # noqa: E402
from rescue_craft_sim.ros import conversions, qos  # noqa: E402
from rescue_craft_sim.ros.nodes.bag_recorder import offered_qos  # noqa: E402
from rescue_craft_sim.ros.nodes.fpso_motion import FpsoMotionNode, resolve_rao_path  # noqa: E402
from rescue_craft_sim.vessel.motion_source import MotionSource, make_response  # noqa: E402
from rescue_craft_sim.bags.replay_harness import HarnessOptions, StreamMessage, run_harness  # noqa: E402
from rescue_craft_sim.sea.sea_states import sea_state_by_number  # noqa: E402
from rescue_craft_sim.ros.nodes.wave_radar import scan_messages  # noqa: E402
from rescue_craft_sim.sea.wave_radar import WaveRadar, load_radar_settings  # noqa: E402
from rescue_craft_sim.sea.waves import WaveSettings, load_wave_settings, realise_waves  # noqa: E402
from rescue_craft_sim.settings.config_io import from_mapping  # noqa: E402
from rescue_craft_sim.live.sample_grid import PeriodicDue  # noqa: E402
from rescue_craft_sim.live.sea_input import DIRECTION_PARAMETER_NAMES  # noqa: E402
from rescue_craft_sim.ros.nodes.fpso_motion import DIRECTIONS_PERIOD_NS  # noqa: E402
from rescue_craft_sim.bags.replay_harness import NODE_SETTINGS_KEY  # noqa: E402

SEA_STATES = ('2', '3', '4', '5', '6', '7', '8')
from rescue_craft_sim.craft.parameters import DESIGNS  # noqa: E402,F401 - one home
CLOCK_START_S = 1.0          # sim time starts here (graph_driver's CLOCK_START_S)
RATE_HZ = 10.0               # fpso_motion rate_hz: low, to keep bags/ small
DURATION_S = 60.0
# Advisor settings of the library (overrides of config/advisor.yaml): a 25-run ensemble,
# the smallest that can give a GO at the 10 % trigger and 95 % confidence (fewer would make
# every advisory "ensemble too small"), so that replaying all 14 bags stays quick in the
# test suite; one prediction per bag (period longer than the bag), from the sea state (the
# window is far below min_window_s).
ADVISOR_OVERRIDES = {'n_runs': 25, 'period_s': 600.0, 'workers': 1}
RAO_FILE = 'rao/generic_fpso_beam_seas.rao'

# QoS each topic is published with (ros/qos.py): what a recorder stores as offered.
TOPIC_QOS = {
    'fpso/odom': qos.SENSOR, 'fpso/accel': qos.SENSOR, 'nock/odom': qos.SENSOR, 'nock/accel': qos.SENSOR,
    'craft/odom': qos.SENSOR, 'craft/accel': qos.SENSOR, 'craft/imu': qos.SENSOR,
    'wire/tension': qos.SENSOR, 'sea_state': qos.LATCHED, 'advisory': qos.LATCHED,
    'launch/phase': qos.EVENTS, 'launch/events': qos.EVENTS, 'limit_status': qos.DIAGNOSTICS,
    'wave_radar/scan': qos.SENSOR, 'launch_window': qos.window_qos(), 'lift_window': qos.window_qos(),
    'fpso/heading': qos.SENSOR, 'wave_direction': qos.LATCHED, 'lee_advice': qos.LATCHED,
}
# Window scenarios: the radar's first scan after the clock start is at 2.5 s, its full 120 s
# history there from 122.5 s, so 160 s of sea; the launch_window node's parameters
# (docs/bags.md): a search every 20 s (the first with enough scans at 141 s, then 161 s),
# a 30 s horizon and one ensemble candidate besides "now" (25 runs each), so that replaying
# them in the test suite stays within a minute or two; no launch (no craft messages).
WINDOW_DURATION_S = 160.0
WINDOW_SETTINGS = {'source': 'radar', 'period_s': 20.0, 'check_period_s': 0.5, 'horizon_s': 30.0,
                   'candidate_step_s': 5.0, 'ensemble_runs': 25, 'ensemble_candidates': 1}
WINDOW_SCENARIOS = (('3', 'conventional'), ('6', 'concept'))   # where timing helps (docs/studies/)
# The lift window (MODEL.md §13.3: launch_window with operation recovery, on lift_window): the
# same radar and settings as the window scenarios, in the sea where its advice was validated best
# (concept, sea state 3: NO-GO 0.10 advised against 0.46 at random, docs/recovery.md)
LIFT_WINDOW_SCENARIOS = (('3', 'concept'),)
DIRECTION_SCENARIOS = (
    # (sea state, design, label, waves settings): ss4_conventional's sea and seed from another
    # direction (MODEL.md §12; docs/directional_seas.md): a long-crested head sea, and the beam
    # sea from the far side with the davit in the hull's lee (the wind from there too)
    ('4', 'conventional', 'head', (('direction_deg', 0.0),)),
    ('4', 'conventional', 'lee', (('direction_deg', 270.0),)),
)
# The lee-advice session (MODEL.md §12.7, docs/directional_seas.md): what `graph --davits
# port,starboard --heading-control 30` runs: fpso_motion publishes its true heading and the sea's
# true direction, the advisor takes them from the topics (wave_direction_input, heading_input:
# topic) and publishes its lee advice (both davits, four headings) after each advisory. A
# long-crested sea state 3 from 60 deg off the bow on the launch (port) side, where
# `predict --sides both --heading-offsets -30,-15,15,30 --runs 25` gives the held port davit
# NO-GO, the starboard one GO and the headings between (docs/bags.md); ss3_conventional's seed; 20 s
# without a launch (the advice follows the one prediction, then the 1 Hz heartbeats): (sea state,
# design, label, waves settings, true heading deg, duration s)
LEE_ADVICE_SCENARIOS = (
    ('3', 'conventional', 'lee_advice', (('direction_deg', 60.0),), 30.0, 20.0),
)
LEE_ADVICE_NODE_SETTINGS = {'davits': 'port,starboard', 'heading_control': '30', 'heading_input': 'topic',
                            'wave_direction_input': 'topic'}
"""The launch_advisor's settings `graph --davits port,starboard --heading-control 30` sets (custom
data ``advisor_node_settings``, replay_harness.NODE_SETTINGS_KEY)."""
# Recovery scenarios (MODEL.md §13; docs/recovery.md "Live"): at the same LAUNCH_AT_S,
# launch/start_recovery (operation 'recovery', the plain scenario's sea and seed: the craft lies
# alongside for recovery.alongside_s, hooks on, lifts off, is hoisted and stowed) or
# launch/start_launch_recovery ('launch_recovery', a seed of its own: the launch, then the
# released craft hooked on where it lies and recovered), long enough for the whole sequence:
# (sea state, design, duration s, operation, seed)
RECOVERY_SCENARIOS = (
    ('3', 'conventional', 115.0, 'recovery', 300),           # stowed at 105.3 s, the run ends 110.3 s
    ('3', 'conventional', 132.0, 'launch_recovery', 310),    # hooked on 54.56 s, stowed 123.91 s, ends 128.91 s
    ('3', 'concept', 143.0, 'launch_recovery', 311),         # hooked on 69.38 s, stowed 134.50 s, ends 139.50 s
)


@dataclass(frozen=True)
class Scenario:
    sea_state: str
    design: str
    seed: int
    duration_s: float = DURATION_S
    rate_hz: float = RATE_HZ
    launch_start_s: Optional[float] = None   # None: no launch in the bag (advisory path only)
    windows: bool = False                     # radar scans and the launch_window output
    lift_window: bool = False                 # radar scans and the lift_window output
    waves: Tuple[Tuple[str, Any], ...] = ()   # waves settings other than config/waves.yaml's (directions)
    label: str = ''                           # the name's suffix for such a sea
    operation: str = 'launch'                 # what starts at launch_start_s (replay_harness.OPERATIONS)
    heading_deg: Optional[float] = None       # fpso_motion's true heading on fpso/heading (None: no direction topics)
    advisor_node: Tuple[Tuple[str, Any], ...] = ()   # launch_advisor settings over its params file

    @property
    def name(self) -> str:
        return f'ss{self.sea_state}_{self.design}' + (f'_{self.label}' if self.label else '') + \
            ('_window' if self.windows else '') + ('_lift_window' if self.lift_window else '') + \
            ('' if self.operation == 'launch' else f'_{self.operation}')

    @property
    def radar(self) -> bool:
        """Whether the bag holds radar scans (a window node needs them)."""
        return self.windows or self.lift_window

    @property
    def wave_settings(self) -> WaveSettings:
        """config/waves.yaml's settings with the scenario's (checked by the schema)."""
        return from_mapping(WaveSettings, dict(self.waves), f'scenario {self.name} waves', partial=True,
                            base=load_wave_settings())


LAUNCH_AT_S = 5.0            # the launch/start call, s after the clock start (graph_driver's trigger)


def library(launch_start_s: Optional[float] = LAUNCH_AT_S) -> List[Scenario]:
    """The 14 scenarios (seed = 100 * sea state + design index, fixed) and the window ones
    (the same seeds, 160 s, no launch), then the directional ones (DIRECTION_SCENARIOS), then
    the recovery ones (RECOVERY_SCENARIOS, with their seeds), then the lee-advice one
    (LEE_ADVICE_SCENARIOS, no launch)."""
    return [Scenario(ss, design, 100 * int(ss) + i, launch_start_s=launch_start_s)
            for ss in SEA_STATES for i, design in enumerate(DESIGNS)] + \
        [Scenario(ss, design, 100 * int(ss) + DESIGNS.index(design), duration_s=WINDOW_DURATION_S,
                  windows=True) for ss, design in WINDOW_SCENARIOS] + \
        [Scenario(ss, design, 100 * int(ss) + DESIGNS.index(design), duration_s=WINDOW_DURATION_S,
                  lift_window=True) for ss, design in LIFT_WINDOW_SCENARIOS] + \
        [Scenario(ss, design, 100 * int(ss) + DESIGNS.index(design), launch_start_s=launch_start_s, waves=waves,
                  label=label) for ss, design, label, waves in DIRECTION_SCENARIOS] + \
        [Scenario(ss, design, seed, duration_s=duration_s, launch_start_s=launch_start_s, operation=operation)
         for ss, design, duration_s, operation, seed in RECOVERY_SCENARIOS] + \
        [Scenario(ss, design, 100 * int(ss) + DESIGNS.index(design), duration_s=duration_s, waves=waves, label=label,
                  heading_deg=heading_deg, advisor_node=tuple(sorted(LEE_ADVICE_NODE_SETTINGS.items())))
         for ss, design, label, waves, heading_deg, duration_s in LEE_ADVICE_SCENARIOS]


class _Collector:
    """Stands in for an rclpy publisher: keeps what the node code publishes."""

    def __init__(self, topic: str, sink: list) -> None:
        self.topic, self.sink = topic, sink

    def publish(self, message) -> None:
        self.sink.append((self.topic, message))


class _MotionNodeOutputs:
    """The attributes FpsoMotionNode.publish_sample uses, with collectors for publishers."""

    def __init__(self, sink: list, scenario: Optional['Scenario'] = None) -> None:
        self._geometry = load_fpso_geometry()
        self.launch_side = 'port'   # the scenario library is recorded for a port davit
        if scenario is not None:    # what publish_directions reads
            self.params = _Parameters(scenario, self.launch_side)
        self._pub_nock_odom = _Collector('nock/odom', sink)
        self._pub_nock_accel = _Collector('nock/accel', sink)
        self._pub_fpso_odom = _Collector('fpso/odom', sink)
        self._pub_fpso_accel = _Collector('fpso/accel', sink)
        self._pub_heading = _Collector('fpso/heading', sink)
        self._pub_directions = _Collector('wave_direction', sink)


class _Parameters:
    """The ``params.values`` FpsoMotionNode.publish_directions reads: the true heading and the
    scenario's direction parameters, relative to the bow (``direction_reference: bow``)."""

    def __init__(self, scenario: 'Scenario', launch_side: str) -> None:
        waves = scenario.wave_settings
        self.values = {'heading_deg': scenario.heading_deg, 'direction_reference': 'bow', 'launch_side': launch_side,
                       **{name: getattr(waves, name) for name in DIRECTION_PARAMETER_NAMES}}


def motion_messages(scenario: Scenario) -> List[tuple]:
    """(topic, stamp_ns, message) that fpso_motion publishes for the scenario, in publish order."""
    sea = sea_state_by_number(scenario.sea_state)
    response = make_response(sea, scenario.seed, resolve_rao_path(RAO_FILE), scenario.wave_settings,
                             load_fpso_geometry() if scenario.waves else None)
    source = MotionSource(response, load_fpso_geometry())
    # the node's grid: sample k at k / rate (exact integer ns), from the clock start on
    first = int(round(CLOCK_START_S * scenario.rate_hz))
    count = int(round(scenario.duration_s * scenario.rate_hz)) + 1
    period_ns = int(round(1e9 / scenario.rate_hz))
    stamps_ns = [(first + k) * period_ns for k in range(count)]
    collected: list = [('sea_state', conversions.sea_state_to_status(sea, scenario.seed))]
    sample = source.sample(np.array(stamps_ns, dtype=float) * 1e-9)
    FpsoMotionNode.publish_sample(_MotionNodeOutputs(collected), stamps_ns, sample)
    out = [(collected[0][0], stamps_ns[0], collected[0][1])]
    for topic, message in collected[1:]:
        out.append((topic, conversions.stamp_to_ns(message.header.stamp), message))
    if scenario.heading_deg is not None:
        out += direction_messages(scenario, stamps_ns)
    if scenario.radar:
        out += radar_messages(scenario, sea)
    return out


def direction_messages(scenario: Scenario, stamps_ns: Sequence[int]) -> List[tuple]:
    """('fpso/heading' | 'wave_direction', stamp_ns, message) of fpso_motion on the scenario's
    heading: at each grid tick its once-a-second schedule (``PeriodicDue``, the sim-time one:
    ideal simulated time) finds due, stamped with the tick (after that tick's samples: a stable
    sort by stamp keeps them there)."""
    collected: list = []
    outputs = _MotionNodeOutputs(collected, scenario)
    due = PeriodicDue(DIRECTIONS_PERIOD_NS)
    for stamp_ns in stamps_ns:
        if due.due(stamp_ns):
            FpsoMotionNode.publish_directions(outputs, stamp_ns)   # type: ignore[arg-type]
    return [(topic, conversions.stamp_to_ns(message.header.stamp), message) for topic, message in collected]


def radar_messages(scenario: Scenario, sea) -> List[tuple]:
    """('wave_radar/scan', stamp_ns, message) of the wave_radar node (default settings) on the
    scenario's sea: every scan stamped from the clock start to the end (the node, started
    with the graph, scans from then on)."""
    settings = load_radar_settings()
    radar = WaveRadar(realise_waves(sea, scenario.seed, scenario.wave_settings), settings, seed=scenario.seed)
    period_ns = int(round(settings.scan_period_s * 1e9))
    start_ns = int(round(CLOCK_START_S * 1e9))
    first_k = -(-start_ns // period_ns)
    last_k = int(round((CLOCK_START_S + scenario.duration_s) * 1e9)) // period_ns
    return [('wave_radar/scan', stamp_ns, message)
            for stamp_ns, message in scan_messages(radar, range(first_k, last_k + 1), period_ns)]


def custom_data(scenario: Scenario) -> Dict[str, str]:
    data = {'generator': 'scripts/record_scenarios.py', 'scenario': scenario.name,
            'design': scenario.design, 'sea_state': scenario.sea_state, 'seed': str(scenario.seed),
            'rate_hz': repr(scenario.rate_hz), 'duration_s': repr(scenario.duration_s),
            'end_s': repr(CLOCK_START_S + scenario.duration_s),
            'advisor_settings': json.dumps(ADVISOR_OVERRIDES, sort_keys=True),
            # message conventions (rescue_craft_sim.live.message_fields.bag_conventions)
            LAUNCH_SIDE_KEY: 'port', TWIST_FRAME_KEY: 'child'}
    if scenario.launch_start_s is not None:
        data['launch_start_s'] = repr(CLOCK_START_S + scenario.launch_start_s)
    if scenario.operation != 'launch':   # what the harness starts (replay_harness.bag_operation)
        data['operation'] = scenario.operation
    if scenario.waves:   # the harness's launch model takes them (bags/replay_harness.py)
        data['waves'] = json.dumps(dict(scenario.waves), sort_keys=True)
    if scenario.windows:
        data['window_settings'] = json.dumps({**WINDOW_SETTINGS, 'seed': scenario.seed}, sort_keys=True)
    if scenario.lift_window:   # the harness sets its operation (replay_harness.WINDOW_SETTINGS_KEYS)
        data['lift_window_settings'] = json.dumps({**WINDOW_SETTINGS, 'seed': scenario.seed}, sort_keys=True)
    if scenario.advisor_node:   # the advisor's own settings (replay_harness.NODE_SETTINGS_KEY)
        data[NODE_SETTINGS_KEY] = json.dumps(dict(scenario.advisor_node), sort_keys=True)
    if scenario.heading_deg is not None:
        data['heading_deg'] = repr(scenario.heading_deg)
    return data


def make_scenario(scenario: Scenario, out_dir: Path, simulate=None) -> dict:
    """Write ``out_dir/<name>`` and return its index entry (``simulate``: an ensemble
    stand-in for tests; None = the real model)."""
    started = time.perf_counter()
    inputs = motion_messages(scenario)
    custom = custom_data(scenario)
    stream = [StreamMessage(topic, stamp_ns, message) for topic, stamp_ns, message in inputs]
    result = run_harness(stream, HarnessOptions(schedule='timer', simulate=simulate), custom,
                         end_s=float(custom['end_s']))
    records = [(o.topic, o.stamp_ns, harness_output_message(o)) for o in result.outputs]
    everything = sorted(inputs + records, key=lambda item: item[1])  # stable: publish order kept
    path = out_dir / scenario.name
    with BagWriter(path, compress=True, custom_data=custom) as writer:
        for topic, _stamp, message in everything:
            name = '/' + topic
            if name not in writer.topics:
                writer.add_topic(name, _type_name(message), [offered_qos(TOPIC_QOS[topic])])
        for topic, stamp_ns, message in everything:
            writer.write('/' + topic, stamp_ns, canonical_cdr(message))
    sea = sea_state_by_number(scenario.sea_state)
    advisories = [{'stamp_s': round(a.stamp_s, 6), 'level': str(a.level), 'reason': a.reason,
                   'limiting_criterion': a.values.get('limiting_criterion', 'none'),
                   'source': a.values.get('source', 'none')} for a in result.advisories]
    final = next((a for a in reversed(advisories) if a['level'] != 'STALE'), advisories[-1])
    finished = [json.loads(harness_output_message(o).data) for o in result.outputs
                if o.topic == 'launch/events' and o.payload.kind == 'finished']
    launch = None
    if finished:
        peaks = finished[-1]['detail']
        launch = {key: peaks.get(key) for key in (
            'status', 'time_to_water_s', 'launch_accel_y_max_g', 'splash_accel_z_up_max_g',
            'wire_tension_max_n', 'collision_count', 'hull_clearance_min_m', 'slack_events')}
        if 'recovery' in peaks:   # a recovery's outcome (times from hook-on, MODEL.md §13.2)
            launch['recovery'] = {key: peaks['recovery'].get(key) for key in (
                'stowed_s', 'recontact_count', 'liftoff_snap_count', 'liftoff_tension_max_n',
                'hoist_clearance_m')}
        if len(finished) > 1:     # a launch then recovery: the launch's outcome too (its own 'finished')
            launch['launch_run'] = {key: finished[0]['detail'].get(key) for key in ('status', 'time_to_water_s')}
    extra = {key: window_summary(result.outputs, topic) for key, topic, wanted in (
        ('windows', 'launch_window', scenario.windows), ('lift_windows', 'lift_window', scenario.lift_window))
        if wanted}
    if scenario.advisor_node:
        extra.update(advisor_node=dict(scenario.advisor_node), heading_deg=scenario.heading_deg,
                     lee_advice=lee_summary(result.outputs))
    return {'name': scenario.name, 'path': scenario.name, 'design': scenario.design,
            'sea_state': scenario.sea_state, 'hs_m': sea.hs_m, 'tp_s': sea.tp_s,
            'wind_mean_kn': sea.wind_mean_kn, 'wind_std_kn': sea.wind_std_kn, 'spectrum': sea.spectrum,
            'seed': scenario.seed, 'duration_s': scenario.duration_s, 'rate_hz': scenario.rate_hz,
            'launch_start_s': None if scenario.launch_start_s is None else CLOCK_START_S + scenario.launch_start_s,
            **({'waves': dict(scenario.waves)} if scenario.waves else {}),
            **({'operation': scenario.operation} if scenario.operation != 'launch' else {}),
            'advisor': dict(ADVISOR_OVERRIDES), 'messages': len(everything),
            'advisory': {'level': final['level'], 'reason': final['reason'],
                         'limiting_criterion': final['limiting_criterion'], 'source': final['source']},
            'advisories': advisories, 'launch': launch, **extra,
            '_wall_s': round(time.perf_counter() - started, 2)}


def lee_summary(outputs: Sequence[Any]) -> Dict[str, Any]:
    """The lee advice for the index: how many messages (one after each advisory, heartbeats
    included), each change of level or reason (stamp, level, reason), and the last judged
    advice's level per davit and per heading offset."""
    published = [o for o in outputs if o.topic == 'lee_advice']
    changes, last = [], None
    for o in published:
        key = (str(o.payload.level), o.payload.reason)
        if key != last:
            changes.append({'stamp_s': round(o.stamp_ns * 1e-9, 6), 'level': key[0], 'reason': key[1]})
            last = key
    judged = next((o.payload.values for o in reversed(published) if 'held_level' in o.payload.values), {})
    levels = {key[:-len('.level')]: value for key, value in sorted(judged.items()) if key.endswith('.level')}
    return {'published': len(published), 'messages': changes, 'lee': judged.get('lee'), 'levels': levels}


def window_summary(outputs: Sequence[Any], topic: str) -> Dict[str, Any]:
    """A window node's messages for the index: all of them, but the radar's warm-up ("not enough
    radar scans: have N ...", one per scan) only as its count and end, and the 1 Hz heartbeats
    only as their count."""
    published = [(round(o.stamp_ns * 1e-9, 6), str(o.payload.level), o.payload.message, o.payload.heartbeat)
                 for o in outputs if o.topic == topic]
    warm_up = [p for p in published if p[2].startswith('STALE: not enough radar scans')]
    return {'published': len(published), 'heartbeats': sum(p[3] for p in published),
            'radar_warm_up': {'messages': len(warm_up), 'last_s': warm_up[-1][0] if warm_up else None},
            'messages': [{'stamp_s': t, 'level': level, 'message': message}
                         for t, level, message, beat in published
                         if not beat and (t, level, message, beat) not in warm_up]}


def canonical_cdr(message) -> bytes:
    """The message's CDR with zeroed alignment padding: rclpy's serialiser leaves whatever
    was in memory in the padding bytes, which would make equal messages differ byte-wise.
    Decoded by rosbags and encoded again: same fields, deterministic bytes."""
    typestore = jazzy_typestore()
    type_name = _type_name(message)
    return bytes(typestore.serialize_cdr(typestore.deserialize_cdr(serialize_message(message), type_name),
                                         type_name))


def _type_name(message) -> str:
    module = type(message).__module__.split('.')   # e.g. nav_msgs.msg._odometry
    return f'{module[0]}/msg/{type(message).__name__}'


def bag_messages(path: Path) -> List[tuple]:
    with open_bag(path) as reader:
        return [(m.topic, m.timestamp_ns, m.raw, m.msgtype) for m in reader.messages(decode=False)]


def library_difference(kept: List[tuple], fresh: List[tuple]) -> Optional[str]:
    """Where a checked-in bag differs from a fresh one: the same topics, bag timestamps and
    message count exactly, the numbers to 1e-6 relative (``bag_compare``: the last digits
    differ from CPU to CPU), or None."""
    if [(t, ns, ty) for t, ns, _, ty in kept] != [(t, ns, ty) for t, ns, _, ty in fresh]:
        return 'different topics, types, timestamps or message counts'
    by_topic: Dict[str, List[List[bytes]]] = {}
    types: Dict[str, str] = {}
    for (topic, _, old, type_name), (_, _, new, _) in zip(kept, fresh):
        pair = by_topic.setdefault(topic, [[], []])
        pair[0].append(old)
        pair[1].append(new)
        types[topic] = type_name
    problems = differing_topics((topic, types[topic], old, new) for topic, (old, new) in by_topic.items())
    return '; '.join(problems) if problems else None


def check(scenarios: Sequence[Scenario], library_dir: Path) -> int:
    """Are the checked-in bags what the current model makes? (after a model change: no)"""
    stale = []
    with tempfile.TemporaryDirectory() as tmp:
        for scenario in scenarios:
            make_scenario(scenario, Path(tmp))
            fresh = bag_messages(Path(tmp) / scenario.name)
            target = library_dir / scenario.name
            kept = bag_messages(target) if target.exists() else []
            problem = library_difference(kept, fresh)
            same = problem is None
            print(f'{scenario.name}: {"current" if same else "OUT OF DATE (" + str(problem) + ")"}', flush=True)
            if not same:
                stale.append(scenario.name)
    if stale:
        print(f'{len(stale)} bags out of date: re-make them with scripts/record_scenarios.py --force')
    return 1 if stale else 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--out', type=Path, default=REPO / 'bags', help='library folder (default bags/)')
    parser.add_argument('--only', nargs='+', metavar='NAME', help='only these scenarios (e.g. ss5_concept)')
    parser.add_argument('--force', action='store_true', help='replace bags that exist')
    parser.add_argument('--check', action='store_true',
                        help='make each scenario in a temp folder and say whether the checked-in bag '
                             'still matches it (exit 1 if not); writes nothing')
    parser.add_argument('--launch-at', type=float, default=LAUNCH_AT_S, metavar='S',
                        help=f'start the launch S s into each scenario (default {LAUNCH_AT_S:g}; '
                             'a negative value: no launch, advisories only)')
    args = parser.parse_args(argv)
    launch_at = args.launch_at if args.launch_at >= 0 else None
    scenarios = [s for s in library(launch_at) if not args.only or s.name in args.only]
    if args.only and len(scenarios) != len(args.only):
        known = ', '.join(s.name for s in library())
        parser.error(f'--only: unknown scenario among {args.only} (known: {known})')
    if args.check:
        return check(scenarios, args.out)
    args.out.mkdir(parents=True, exist_ok=True)
    index_path = args.out / 'index.yaml'
    index = yaml.safe_load(index_path.read_text()) if index_path.exists() else None
    entries = {e['name']: e for e in (index or {}).get('scenarios', [])}
    for scenario in scenarios:
        target = args.out / scenario.name
        if target.exists() and not args.force:
            print(f'{target} exists: keeping it (--force re-makes it)', file=sys.stderr)
            continue
        with tempfile.TemporaryDirectory(dir=args.out) as tmp:
            entry = make_scenario(scenario, Path(tmp))
            if target.exists():
                shutil.rmtree(target)
            (Path(tmp) / scenario.name).rename(target)
        wall_s = entry.pop('_wall_s')   # not in the index: it must not change on a re-run
        entries[scenario.name] = entry
        print(f'{scenario.name}: {entry["messages"]} messages, advisory {entry["advisory"]["level"]}, '
              f'launch {(entry["launch"] or {}).get("status", "none")} ({wall_s} s)', flush=True)
    ordered = [entries[s.name] for s in library() if s.name in entries]
    header = ('# Scenario library (scripts/record_scenarios.py). Each entry: the bag folder, its sea\n'
              '# state (Hs m, Tp s, wind kn), seed, length, design, and the advisories it recorded\n'
              '# (the last non-STALE one as "advisory"). docs/bags.md explains the bags.\n')
    index_path.write_text(header + yaml.safe_dump({'version': 1, 'scenarios': ordered}, sort_keys=False))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
