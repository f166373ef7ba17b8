"""Offline replay harness: a bag drives the very core objects the nodes use, with no middleware.

Pure core: no rclpy and no message package. A bag's messages are decoded at the edge by
:mod:`rescue_craft_sim.message_fields` (attribute access: rosbags objects and rclpy
messages alike) and fed, in stamp order, to the objects the nodes wrap:

- :class:`~rescue_craft_sim.stages.MotionPairer`: ``fpso/odom`` + ``fpso/accel`` by stamp;
- :class:`~rescue_craft_sim.advisory.LaunchAdvisor` and
  :class:`~rescue_craft_sim.stages.AdvisoryPublication` (what ``launch_advisor`` wraps,
  with the bag's time as the clock), the latched ``sea_state``;
- :class:`~rescue_craft_sim.stages.DynamicsStage` (``launch_dynamics``): the same FPSO CoG
  motion, started at the launch start (bag custom data ``launch_start_s`` or an option);
- :class:`~rescue_craft_sim.stages.LimitReport` (``limit_monitor``): the craft
  acceleration, wire tension and launch phase the stage produces;
- :class:`~rescue_craft_sim.launch_window.WindowPlanner` and
  :class:`~rescue_craft_sim.stages.WindowPublication` (``launch_window``), fed the
  ``wave_radar/scan`` messages (and the FPSO motion), when the bag's custom data carry
  ``window_settings`` (JSON: the node's parameters) or ``HarnessOptions.windows`` asks:
  a search every ``period_s`` (inline, on the scans held then), a check every
  ``check_period_s`` that publishes when level or message change — the node's timers
  under ideal simulated time (the node's worker process makes a live window appear at
  the first check after its search ends, a live recording's timing can differ).

It returns everything those nodes would publish as core objects
(:class:`HarnessResult.outputs`: topic, stamp, payload; the nodes' conversions make the
messages: ``rescue_craft_sim.nodes.conversions.harness_output_message``) and the
advisories.

When advisories are predicted (the ``schedule``):

- ``recorded``: at each advisory recorded in the bag, with exactly its inputs: the motion
  samples the advisor had accepted then (the advisory's ``samples_accepted`` value), the
  sea state then, the prediction time (its ``stamp_s``). This reproduces a live node's
  advisories whatever the thread and DDS timing were, and re-runs them through a changed
  model or config (:func:`rerun_bag`) for a like-for-like comparison.
- ``timer``: as the node does under ideal simulated time: a staleness check every
  ``check_period_s``, a prediction when the data turn fresh, every ``period_s`` and when
  the sea state changes. ``scripts/record_scenarios.py`` makes the scenario library so.

Advisor settings: ``HarnessOptions.advisor_settings``, else what the node runs with:
config/advisor.yaml overridden by the node's params file (config/nodes/launch_advisor.yaml),
then by the bag's custom data ``advisor_settings`` (JSON, as the scenario bags carry).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple

from .advisory import Advisory, AdvisorSettings, LaunchAdvisor, load_advisor_settings
from .bag_io import BagError, BagTopicError, open_bag
from .config_io import check_known_keys, config_dir, from_mapping, params_file_parameters
from .fpso_motion import load_fpso_geometry
from .limits import LimitPolicy, load_limit_policy
from .message_fields import (ACCEL, LEGACY_CONVENTIONS, ODOM, bag_conventions, fpso_motion, header_stamp_ns,
                             radar_scan_fields,
                             status_fields, status_to_sea_state)
from .parameters import DESIGNS
from .sea_states import SeaState, sea_state_by_number
from .stages import (FRESH_REASON, AdvisoryPublication, CraftOutput, DynamicsStage, LimitReport,
                     MotionPairer, heartbeat_advisory)

SCHEDULES = ('auto', 'recorded', 'timer')
ADVISOR_NAME = 'launch_advisor'
CHECK_PERIOD_S = AdvisorSettings.check_period_s   # launch_advisor's default check_period_s

# Topics (default names, docs/ros_interface.md)
FPSO_ODOM, FPSO_ACCEL, SEA_STATE, ADVISORY = ODOM, ACCEL, 'sea_state', 'advisory'
RADAR_SCAN, LAUNCH_WINDOW = 'wave_radar/scan', 'launch_window'
INPUT_TOPICS = (FPSO_ODOM, FPSO_ACCEL, SEA_STATE, RADAR_SCAN)
WINDOW_DEFAULTS = {'source': 'radar', 'period_s': 10.0, 'check_period_s': 0.5, 'seed': 1}   # the node's
CRAFT_TOPICS = ('craft/accel', 'craft/odom', 'craft/imu', 'wire/tension')   # one CraftOutput each


def bag_topic(name: str) -> str:
    return name if name.startswith('/') else '/' + name


def stamp_ns_of(t_s: float) -> int:
    """The ns a message stamped at model time ``t_s`` carries (as the nodes round it)."""
    return int(round(t_s * 1e9))


def stamp_s_of(t_s: float) -> float:
    """``t_s`` as a receiver reads it back from the stamp (sec + 1e-9 nanosec)."""
    ns = stamp_ns_of(t_s)
    return float(ns // 1_000_000_000) + 1e-9 * float(ns % 1_000_000_000)


# ----------------------------------------------------------------------------- options/results

@dataclass
class HarnessOptions:
    """What to run. ``None`` fields come from the bag's custom data, else the shipped config."""
    design: Optional[str] = None
    schedule: str = 'auto'
    advisor_settings: Optional[AdvisorSettings] = None
    advisor_overrides: Dict[str, Any] = field(default_factory=dict)   # validated by the schema
    launch_config: Any = None            # rescue_craft_sim.parameters.LaunchConfig (a changed model)
    launch_overrides: Optional[Dict[str, Any]] = None   # load_launch_config overrides
    policy: Optional[LimitPolicy] = None
    sea: Optional[SeaState] = None       # the operator's sea state before a sea_state message
    check_period_s: Optional[float] = None   # None: the settings' check_period_s
    monitor_rate_hz: float = 2.0         # limit_monitor's publish_rate_hz
    launch_start_s: Optional[float] = None   # launch/start time (else the bag's custom data)
    dynamics: bool = True                # run LaunchSession + LimitMonitor when a launch start is known
    advisor: bool = True                 # run the LaunchAdvisor (False: motion + dynamics + monitor only)
    launch_every_s: Optional[float] = None   # start a new launch this often (benchmarks, long bags)
    namespace: Optional[str] = None      # the graph's namespace in the bag (None: found, see bag_namespace)
    simulate: Optional[Callable[..., Sequence[Any]]] = None   # ensemble stand-in (tests)
    windows: Optional[bool] = None       # run the launch_window stage (None: if the bag has window_settings)
    window_settings: Optional[Dict[str, Any]] = None   # the node's parameters (else the bag's)

    def __post_init__(self) -> None:
        if self.schedule not in SCHEDULES:
            raise ValueError(f'schedule must be one of {SCHEDULES}, got {self.schedule!r}')
        if self.design is not None and self.design not in DESIGNS:
            raise ValueError(f'design must be one of {DESIGNS}, got {self.design!r}')
        if self.check_period_s is not None and not self.check_period_s > 0:
            raise ValueError(f'check_period_s must be > 0, got {self.check_period_s}')


@dataclass(frozen=True)
class HarnessOutput:
    """One output a node would have published: topic, stamp (ns) and the core object
    (Advisory, CraftOutput, EventOutput, PhaseOutput, LimitSummary); the nodes' conversions
    (``rescue_craft_sim.nodes.conversions.harness_output_message``) make it the message."""
    topic: str
    stamp_ns: int
    payload: Any


@dataclass(frozen=True)
class AdvisoryRecord:
    """An advisory as a bridge reads it: level name, reason, values (all strings)."""
    stamp_ns: int
    level: str
    reason: str
    values: Dict[str, str]

    @property
    def samples_accepted(self) -> Optional[int]:
        text = self.values.get('samples_accepted')
        return int(text) if text is not None and text.isdigit() else None

    @property
    def stamp_s(self) -> float:
        text = self.values.get('stamp_s')
        return float(text) if text is not None else self.stamp_ns * 1e-9

    @property
    def heartbeat_s(self) -> Optional[float]:
        text = self.values.get('heartbeat_s')
        return float(text) if text is not None else None

    @property
    def last_sample_ns(self) -> Optional[int]:
        """Stamp of the newest motion sample the advisor held (stamp_s - input_age_s, to
        0.5 ms); -1 when it held none; None when the advisory does not say."""
        text = self.values.get('input_age_s')
        if text is None:
            return None
        try:
            age = float(text)
        except ValueError:
            return None
        if not math.isfinite(age):
            return -1
        return int(round((self.stamp_s - age) * 1e9))


@dataclass
class HarnessResult:
    advisories: List[Advisory]           # what the advisor decided (heartbeats not repeated)
    outputs: List[HarnessOutput]         # everything published, heartbeats included
    recorded_advisories: List[AdvisoryRecord]
    schedule: str
    settings: AdvisorSettings
    design: str
    motion_samples: int
    simulated_s: float
    radar_scans: int = 0
    launch_side: str = 'port'     # the bag's (custom data): how its messages map onto the model plane
    twist_frame: str = 'child'    # how its Odometry twists were read ('world': a bag from before)

    @property
    def advisory_records(self) -> List[AdvisoryRecord]:
        return [record_of(o) for o in self.outputs if o.topic == ADVISORY]


def advisory_record(advisory: Advisory, stamp_ns: int) -> AdvisoryRecord:
    """What a bridge reads of ``advisory`` (the values the node's status carries)."""
    values = dict(advisory.values)
    values.setdefault('level', advisory.level)
    values.setdefault('stamp_s', f'{float(advisory.stamp_s):.6f}')
    return AdvisoryRecord(stamp_ns, advisory.level, advisory.reason, values)


def record_of(output: HarnessOutput) -> AdvisoryRecord:
    return advisory_record(output.payload, output.stamp_ns)


# ----------------------------------------------------------------------------- input stream

@dataclass(frozen=True)
class StreamMessage:
    """A decoded input message (rosbags or rclpy object) with its bag timestamp.

    ``stamp_ns`` is the header stamp (the model time) where the message has one, else the
    bag time; it is worked out once here (the harness sorts and compares it often).
    """
    topic: str
    bag_ns: int
    message: Any
    stamp_ns: int = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, 'stamp_ns', int(header_stamp_ns(self.message, self.bag_ns)))


def _stamp_order(messages: Iterable[StreamMessage]) -> List[StreamMessage]:
    # stable: equal stamps keep their bag order (odom before accel of one sample)
    return sorted(messages, key=lambda m: m.stamp_ns)


# ----------------------------------------------------------------------------- the advisor stage

class _AdvisorStage:
    """LaunchAdvisor + the shared publication policy, on simulated time (what launch_advisor
    runs, with its worker process replaced by a blocking call)."""

    def __init__(self, settings: AdvisorSettings, sea: SeaState, design: str, options: HarnessOptions,
                 launch_config: Any) -> None:
        self.advisor = LaunchAdvisor(settings, sea, design, launch_config=launch_config,
                                     policy=options.policy, simulate=options.simulate)
        self.now_s = 0.0
        self.policy = AdvisoryPublication(clock=lambda: self.now_s)
        self.advisories: List[Advisory] = []
        self.outputs: List[HarnessOutput] = []

    def emit(self, advisory: Advisory, stamp_ns: Optional[int] = None, heartbeat: bool = False) -> None:
        if not heartbeat:
            self.advisories.append(advisory)
        self.outputs.append(HarnessOutput(ADVISORY, stamp_ns_of(self.now_s) if stamp_ns is None else stamp_ns,
                                          advisory))

    def predict(self, now_s: float) -> None:
        """``request_prediction``: nothing is predicted from stale data (the node waits for fresh)."""
        self.now_s = now_s
        if self.advisor.check_stale(now_s) is not None:
            return
        generation = self.policy.generation
        advisory = self.advisor.predict(now_s)
        chosen = self.policy.prediction_done(advisory, generation, self.advisor.check_stale(now_s))
        if chosen is not None:
            self.emit(chosen)

    def invalidate(self) -> None:
        """The prediction inputs changed (sea state): the last prediction no longer stands."""
        self.policy.invalidate()

    def check(self, now_s: float) -> None:
        self.now_s = now_s
        result = self.policy.check(self.advisor.check_stale(now_s),
                                   lambda: fresh_placeholder(self.advisor, now_s))
        for advisory in result.publish:
            self.emit(advisory)
        if result.predict:
            self.predict(now_s)
        beat = self.policy.heartbeat(now_s)
        if beat is not None:
            self.emit(beat, heartbeat=True)


def fresh_placeholder(advisor: LaunchAdvisor, now_s: float) -> Advisory:
    """What launch_advisor publishes when data turn fresh, until that prediction is done."""
    return Advisory('STALE', FRESH_REASON, advisor.placeholder_values(now_s), now_s)


# ----------------------------------------------------------------------------- dynamics + monitor

class _DynamicsStage:
    """The shared DynamicsStage; its outputs become harness outputs (and the monitor's inputs)."""

    def __init__(self, config: Any) -> None:
        self.stage = DynamicsStage(config)
        self.sea_and_seed: Optional[Tuple[SeaState, int]] = None
        self.outputs: List[HarnessOutput] = []
        self.craft_outputs: List[HarnessOutput] = []   # the monitor's inputs, in order

    def start(self, fallback_sea: SeaState, fallback_seed: int) -> bool:
        sea, seed = self.sea_and_seed or (fallback_sea, fallback_seed)
        return self.stage.start(sea, seed)[0]

    def _emit(self, outputs: Sequence[Any], t_s: float) -> None:
        for out in outputs:
            if isinstance(out, CraftOutput):
                ns = stamp_ns_of(stamp_s_of(out.t_s))
                for topic in CRAFT_TOPICS:
                    output = HarnessOutput(topic, ns, out)
                    self.outputs.append(output)
                    if topic in ('craft/accel', 'wire/tension'):
                        self.craft_outputs.append(output)
            else:
                topic = 'launch/phase' if hasattr(out, 'phase') else 'launch/events'
                output = HarnessOutput(topic, stamp_ns_of(t_s), out)
                self.outputs.append(output)
                if topic == 'launch/phase':
                    self.craft_outputs.append(output)

    def set_phase(self, phase: str, t_s: float) -> None:
        self._emit(self.stage.set_phase(phase, t_s), t_s)

    def motion(self, t_s: float, displacement: Any, velocity: Any, acceleration: Any) -> None:
        self._emit(self.stage.motion(t_s, displacement, velocity, acceleration), t_s)


class _MonitorStage:
    """LimitMonitor + the shared LimitReport, fed what limit_monitor receives."""

    def __init__(self, policy: Optional[LimitPolicy], design: str) -> None:
        from .limits import LimitMonitor
        self.report = LimitReport(LimitMonitor(policy or load_limit_policy(), design), design)
        self.outputs: List[HarnessOutput] = []

    def take(self, output: HarnessOutput) -> None:
        monitor = self.report.monitor
        if output.topic == 'craft/accel':
            out = output.payload
            monitor.update_acceleration(stamp_s_of(out.t_s), out.acceleration_yz[0], out.acceleration_yz[1])
        elif output.topic == 'wire/tension':
            monitor.update_tension(stamp_s_of(output.payload.t_s), output.payload.tension_n)
        elif output.topic == 'launch/phase':
            try:
                self.report.set_phase(output.payload.phase)
            except ValueError:
                pass

    def publish(self, now_s: float) -> None:
        self.outputs.append(HarnessOutput('limit_status', stamp_ns_of(now_s), self.report.summary(now_s)))


class _WindowStage:
    """WindowPlanner + the shared WindowPublication on simulated time (what launch_window
    runs, its worker process replaced by a blocking search)."""

    def __init__(self, values: Dict[str, Any], sea: SeaState, design: str, launch_config: Any,
                 launch_side: str = 'port') -> None:
        from .launch_window import node_planner
        from .stages import WindowPublication
        self.values = values
        self.launch_side = launch_side
        self.now_s = 0.0
        self.follow_topic = values.get('sea_state_input', 'topic') == 'topic'
        self.planner = node_planner(launch_config, sea, lambda: self.now_s, values['source'],
                                    values['seed'], values, values.get('history_s'))
        self.publication = WindowPublication(self.planner)
        self.outputs: List[HarnessOutput] = []
        self.scans = 0

    def scan(self, message: StreamMessage) -> None:
        from .wave_radar import RadarScan
        stamp, ranges, elevation = radar_scan_fields(message.message, self.launch_side)
        self.now_s = message.bag_ns * 1e-9
        self.planner.adopt_scan(RadarScan(stamp, ranges, elevation))
        self.scans += 1

    def search(self, now_s: float) -> None:
        from .launch_window import plan_window
        self.now_s = now_s
        if not self.publication.wants_search():
            return
        try:
            window = plan_window(self.planner.snapshot(), now_s)
        except Exception as error:   # noqa: BLE001 - the node reports whatever its worker raised
            self.publication.search_done(None, error)
            return
        self.publication.search_done(window, None)

    def check(self, now_s: float) -> None:
        self.now_s = now_s
        output = self.publication.check(now_s)
        if output is not None:
            self.outputs.append(HarnessOutput(LAUNCH_WINDOW, stamp_ns_of(now_s), output))


def window_values(options: HarnessOptions, custom: Dict[str, str], design: str) -> Optional[Dict[str, Any]]:
    """The launch_window node's parameters for this replay, or None (no window stage)."""
    recorded = json.loads(custom['window_settings']) if custom.get('window_settings') else None
    wanted = options.windows if options.windows is not None else \
        (recorded is not None or options.window_settings is not None)
    if not wanted:
        return None
    values = {**WINDOW_DEFAULTS, 'seed': int(custom.get('seed', 1)), **(recorded or {}),
              **(options.window_settings or {})}
    values['design'] = design
    return values


# ----------------------------------------------------------------------------- running

class _Timers:
    """Periodic timers on simulated time, in integer ns as a ROS clock counts: tick k of a
    timer is at start + k * period exactly (no drift), handed on as ns / 1e9 seconds."""

    def __init__(self) -> None:
        self._timers: List[list] = []   # [next_ns, k, start_ns, period_ns, callback, once]

    def add(self, start_s: float, period_s: float, callback: Callable[[float], object], once: bool = False) -> None:
        start_ns, period_ns = int(round(start_s * 1e9)), int(round(period_s * 1e9))
        self._timers.append([start_ns if once else start_ns + period_ns, 1, start_ns, period_ns, callback, once])

    def fire_until(self, t_ns: int, inclusive: bool) -> None:
        """Fire every tick before ``t_ns`` (or at it, ``inclusive``), in time order."""
        while self._timers:
            timer = min(self._timers, key=lambda x: x[0])
            if timer[0] > t_ns or (not inclusive and timer[0] == t_ns):
                return
            timer[4](timer[0] / 1e9)
            if timer[5]:
                self._timers.remove(timer)
            else:
                timer[1] += 1
                timer[0] = timer[2] + timer[1] * timer[3]


def node_advisor_parameters() -> Dict[str, Any]:
    """The AdvisorSettings values the launch_advisor node's params file
    (config/nodes/launch_advisor.yaml) sets over config/advisor.yaml (validated by the schema)."""
    path = config_dir() / 'nodes' / 'launch_advisor.yaml'
    if not path.exists():
        return {}
    params = params_file_parameters(path, ADVISOR_NAME)
    names = set(AdvisorSettings.__dataclass_fields__)
    return {key: value for key, value in params.items() if key in names}


def _settings_for(options: HarnessOptions, custom: Dict[str, str]) -> AdvisorSettings:
    if options.advisor_settings is not None:
        settings = options.advisor_settings
    else:
        overrides = node_advisor_parameters()
        if custom.get('advisor_settings'):
            recorded = json.loads(custom['advisor_settings'])
            check_known_keys(recorded, AdvisorSettings.__dataclass_fields__, 'bag advisor_settings')
            overrides.update(recorded)
        settings = load_advisor_settings(overrides=overrides or None)
    if options.advisor_overrides:
        settings = from_mapping(AdvisorSettings, options.advisor_overrides, 'advisor override',
                                partial=True, base=settings)
    return settings


def _launch_config_for(options: HarnessOptions, design: str) -> Any:
    if options.launch_config is not None:
        return options.launch_config
    from .parameters import load_launch_config
    return load_launch_config(design, overrides=options.launch_overrides)


def run_harness(messages: Iterable[StreamMessage], options: Optional[HarnessOptions] = None,
                custom_data: Optional[Dict[str, str]] = None,
                recorded: Sequence[AdvisoryRecord] = (), end_s: Optional[float] = None) -> HarnessResult:
    """Drive the core objects with ``messages`` (any order: sorted by stamp here)."""
    options = options or HarnessOptions()
    custom = dict(custom_data or {})
    design = options.design or custom.get('design') or 'conventional'
    settings = _settings_for(options, custom)
    schedule = options.schedule
    if schedule == 'auto':
        schedule = 'recorded' if recorded else 'timer'
    if schedule == 'recorded' and not recorded:
        raise ValueError('schedule "recorded" needs advisories recorded in the bag; use "timer"')
    stream = _stamp_order(m for m in messages if m.topic in INPUT_TOPICS)
    sea = options.sea or _initial_sea(custom)
    seed = int(custom.get('seed', 1))
    launch_config = _launch_config_for(options, design)
    advisor = _AdvisorStage(settings, sea, design, options, launch_config)
    launch_start_s = options.launch_start_s
    if launch_start_s is None and custom.get('launch_start_s'):
        launch_start_s = float(custom['launch_start_s'])
    dynamics = _DynamicsStage(launch_config) if options.dynamics and launch_start_s is not None else None
    monitor = _MonitorStage(options.policy, design) if dynamics is not None else None
    monitor_fed = 0
    pairs = MotionPairer()
    cog_z_m = load_fpso_geometry().cog_z_m
    launch_side, twist_frame = bag_conventions(custom)
    values = window_values(options, custom, design)
    windows = _WindowStage(values, sea, design, launch_config, launch_side) if values is not None else None
    timers = _Timers()
    samples = 0
    last_s = 0.0
    topic_sea: List[Optional[SeaState]] = [None]
    deferred_seas: List[SeaState] = []
    check_period_s = options.check_period_s or settings.check_period_s

    def feed_monitor() -> None:
        nonlocal monitor_fed
        if monitor is None or dynamics is None:
            return
        for output in dynamics.craft_outputs[monitor_fed:]:
            monitor.take(output)
        monitor_fed = len(dynamics.craft_outputs)

    def take(message: StreamMessage) -> bool:
        """Feed one input; True when it changed the advisor's sea state."""
        nonlocal samples, last_s
        if message.topic == RADAR_SCAN:
            if windows is not None:
                windows.scan(message)
            return False
        if message.topic == SEA_STATE:
            if windows is not None and windows.follow_topic:
                windows.planner.sea = status_to_sea_state(message.message)[0]
            if not options.advisor and dynamics is None:
                return False
            # as the nodes do: a sea_state message that differs from the last one received
            new_sea, new_seed = status_to_sea_state(message.message)
            if dynamics is not None:
                dynamics.sea_and_seed = (new_sea, new_seed)
            if new_sea == topic_sea[0]:
                return False
            topic_sea[0] = new_sea
            if schedule == 'recorded':
                deferred_seas.append(new_sea)   # applied when the advisories show it (_apply_seas)
                return False
            advisor.advisor.set_sea_state(new_sea)
            advisor.invalidate()
            return True
        pair = pairs.add(message.topic, message.stamp_ns, message.message)
        if pair is not None:
            sample = fpso_motion(pair[0], pair[1], cog_z_m, launch_side, twist_frame)
            if windows is not None:
                windows.planner.add_motion(*sample)
            if options.advisor:
                # the receiving clock: the bag's time (the recorder's clock, as the node's)
                advisor.advisor.add_motion(*sample, now_s=message.bag_ns * 1e-9)
            if dynamics is not None:
                dynamics.motion(*sample)
                feed_monitor()
            samples += 1
            last_s = max(last_s, sample[0])
        return False

    if stream:
        start_s = stream[0].stamp_ns / 1e9
        if dynamics is not None and monitor is not None and launch_start_s is not None:
            dynamics.set_phase('stowed', start_s)   # launch_dynamics publishes it at start-up
            if options.launch_every_s:
                timers.add(launch_start_s - options.launch_every_s, options.launch_every_s,
                           lambda now: dynamics.start(sea, seed))
            else:
                timers.add(launch_start_s, 0.0, lambda now: dynamics.start(sea, seed), once=True)
            timers.add(start_s, 1.0 / options.monitor_rate_hz, monitor.publish)
        if windows is not None:   # launch_window: a check at start-up (ROS time 0), then its timers
            windows.check(0.0)
            timers.add(start_s, float(windows.values['period_s']), windows.search)
            timers.add(start_s, float(windows.values['check_period_s']), windows.check)
        if schedule == 'timer' and options.advisor:
            advisor.check(0.0)   # the node's first check, at start-up, before any /clock: ROS time 0
            timers.add(start_s, check_period_s, advisor.check)
            timers.add(start_s, settings.period_s, advisor.predict)
    pending = list(recorded) if schedule == 'recorded' and options.advisor else []

    for message in stream:
        t_s = message.stamp_ns / 1e9
        timers.fire_until(message.stamp_ns, inclusive=False)
        # recorded schedule: an advisory is re-made once the advisor holds the samples it had
        while pending and _due(pending[0], advisor.advisor.accepted, message):
            _apply_seas(advisor, deferred_seas, pending[0])
            _remake(advisor, pending.pop(0))
        if take(message) and schedule == 'timer' and options.advisor:  # predict_on_sea_state_change
            advisor.predict(t_s)
    stop_s = end_s if end_s is not None else last_s
    timers.fire_until(int(round(stop_s * 1e9)), inclusive=True)
    while pending:
        _apply_seas(advisor, deferred_seas, pending[0])
        _remake(advisor, pending.pop(0))
    outputs = sorted(advisor.outputs + (dynamics.outputs if dynamics else []) +
                     (monitor.outputs if monitor else []) + (windows.outputs if windows else []),
                     key=lambda o: o.stamp_ns)
    return HarnessResult(advisor.advisories, outputs, list(recorded), schedule, settings, design,
                         samples, last_s, radar_scans=windows.scans if windows else 0,
                         launch_side=launch_side, twist_frame=twist_frame)


def _apply_seas(stage: _AdvisorStage, deferred: List[SeaState], record: AdvisoryRecord) -> None:
    """Recorded schedule: give the advisor the sea states received so far, unless the record
    still names the advisor's current one (each node receives a topic at its own moment)."""
    named = record.values.get('sea_state')
    while deferred:
        if named is not None and named == stage.advisor.sea.name and deferred[0].name != named:
            return
        stage.advisor.set_sea_state(deferred.pop(0))
        stage.invalidate()


def _stamp_text(stamp_s: float) -> str:
    return f'{float(stamp_s):.6f}'


SAMPLE_MATCH_NS = 600_000  # stamp_s (.6f) - input_age_s (.3f) finds the newest sample to 0.5 ms


def _due(record: AdvisoryRecord, accepted: int, message: StreamMessage) -> bool:
    """Is ``record`` to be re-made before ``message`` is fed? By the newest motion sample the
    advisor held (from the advisory's own stamp and input age: robust to samples a late
    recorder missed), else by their number."""
    if message.topic == SEA_STATE:
        return False   # sea states are deferred and applied by what the record names (_apply_seas)
    last_ns = record.last_sample_ns
    if last_ns is not None:
        return last_ns < 0 or message.stamp_ns > last_ns + SAMPLE_MATCH_NS
    wanted = record.samples_accepted
    if wanted is not None:
        return accepted >= wanted
    return message.stamp_ns > record.stamp_ns


def _remake(stage: _AdvisorStage, record: AdvisoryRecord) -> None:
    """Make a recorded advisory again at its time: a prediction (STALE ones come out of
    predict too), the node's "prediction running" placeholder, or a republished earlier one
    (a heartbeat, at the time the record names)."""
    earlier = next((a for a in reversed(stage.advisories)
                    if (a.level, a.reason) == (record.level, record.reason)
                    and a.values.get('stamp_s', _stamp_text(a.stamp_s)) == record.values.get('stamp_s')
                    and abs(a.stamp_s - record.stamp_s) < 1e-6), None)
    beat_s = record.heartbeat_s
    if beat_s is not None and earlier is not None:
        stage.emit(heartbeat_advisory(earlier, beat_s), record.stamp_ns, heartbeat=True)
        return
    if earlier is not None and earlier.level != 'STALE':
        advisory = earlier   # the node published it again
    elif record.reason == FRESH_REASON:
        advisory = fresh_placeholder(stage.advisor, record.stamp_s)
    else:
        advisory = stage.advisor.predict(record.stamp_s)
    stage.emit(advisory, record.stamp_ns)


def _initial_sea(custom: Dict[str, str]) -> SeaState:
    """The advisor's sea state before a sea_state message: the bag's, else the node's parameter."""
    if custom.get('sea_state'):
        return sea_state_by_number(custom['sea_state'])
    path = config_dir() / 'nodes' / 'launch_advisor.yaml'
    params = params_file_parameters(path, ADVISOR_NAME) if path.exists() else {}
    number = str(params.get('sea_state', '5'))
    return sea_state_by_number(number if number.lower() not in ('', 'custom') else '5')


# ----------------------------------------------------------------------------- bags

def bag_namespace(topics: Iterable[str], namespace: Optional[str] = None, path: Path | str = '') -> str:
    """The topic prefix of the graph to replay: ``''`` or ``'/NS'``.

    A bag of a graph started with ``graph --namespace NS`` names its topics ``/NS/fpso/odom``
    and so on. ``namespace`` chooses one; None finds it: the un-namespaced graph if the bag
    has one, else the only namespace with FPSO motion (several: a BagError naming them).
    """
    topics = set(topics)
    if namespace is not None:
        return '/' + namespace.strip('/') if namespace.strip('/') else ''
    odom = bag_topic(FPSO_ODOM)
    if odom in topics:
        return ''
    found = sorted(t[:-len(odom)] for t in topics if t.endswith(odom))
    if len(found) > 1:
        raise BagTopicError(path, f'holds the graphs of several namespaces ({", ".join(found)}): '
                            'choose one (replay --namespace NS)')
    return found[0] if found else ''


def bag_stream(path: Path | str, namespace: Optional[str] = None
               ) -> Tuple[List[StreamMessage], List[AdvisoryRecord], Dict[str, str]]:
    """(input messages, recorded advisories, custom data) of a bag, topics named without the
    graph's namespace (:func:`bag_namespace`); a missing input is a BagError."""
    with open_bag(path) as reader:
        prefix = bag_namespace(reader.topics, namespace, path)
        reader.require_topics([prefix + bag_topic(FPSO_ODOM), prefix + bag_topic(FPSO_ACCEL)])
        # a bag recorded before the side and twist-frame keys: what it was recorded with
        custom = {**LEGACY_CONVENTIONS, **reader.custom_data}
        topics = [prefix + bag_topic(t) for t in INPUT_TOPICS + (ADVISORY,)
                  if prefix + bag_topic(t) in reader.topics]
        inputs, recorded = [], []
        for m in reader.messages(topics):
            name = m.topic[len(prefix):].lstrip('/')
            if name == ADVISORY:
                level, reason, values = status_fields(m.message)   # decoded here, at the edge
                recorded.append(AdvisoryRecord(m.timestamp_ns, level, reason, values))
            else:
                inputs.append(StreamMessage(name, m.timestamp_ns, m.message))
    if not any(m.topic == FPSO_ODOM for m in inputs):
        raise BagError(path, 'holds no fpso/odom messages to replay')
    return inputs, recorded, custom


def bag_windows(path: Path | str, namespace: Optional[str] = None) -> List[AdvisoryRecord]:
    """The ``launch_window`` messages recorded in a bag (level, message, values; bag time)."""
    with open_bag(path) as reader:
        topic = bag_namespace(reader.topics, namespace, path) + bag_topic(LAUNCH_WINDOW)
        if topic not in reader.topics:
            return []
        return [AdvisoryRecord(m.timestamp_ns, *status_fields(m.message)) for m in reader.messages([topic])]


def replay_bag(path: Path | str, options: Optional[HarnessOptions] = None) -> HarnessResult:
    """Replay a bag through the core objects; see the module doc. ``options.namespace``
    chooses the graph of a bag that holds several (:func:`bag_namespace`)."""
    inputs, recorded, custom = bag_stream(path, options.namespace if options else None)
    end_s = float(custom['end_s']) if custom.get('end_s') else None
    return run_harness(inputs, options, custom, recorded, end_s)


# ----------------------------------------------------------------------------- comparing

@dataclass(frozen=True)
class AdvisoryDifference:
    """How one advisory differs: index, stamp, levels, reasons and the values that differ."""
    index: int
    stamp_s: float
    level: Tuple[Optional[str], Optional[str]]
    reason: Tuple[Optional[str], Optional[str]]
    values: Dict[str, Tuple[Optional[str], Optional[str]]]

    def describe(self) -> str:
        parts = [f'#{self.index} at {self.stamp_s:.3f} s']
        if self.level[0] != self.level[1]:
            parts.append(f'level {self.level[0]} -> {self.level[1]}')
        changed = ', '.join(f'{k}: {a} -> {b}' for k, (a, b) in sorted(self.values.items())[:6])
        if changed:
            parts.append(changed + (' ...' if len(self.values) > 6 else ''))
        return '; '.join(parts)


def compare_advisories(before: Sequence[AdvisoryRecord], after: Sequence[AdvisoryRecord],
                       ignore: Sequence[str] = ()) -> List[AdvisoryDifference]:
    """Pairwise differences (level, reason, values) of two advisory sequences."""
    differences = []
    for index in range(max(len(before), len(after))):
        a = before[index] if index < len(before) else None
        b = after[index] if index < len(after) else None
        keys = set(a.values if a else {}) | set(b.values if b else {})
        values = {k: ((a.values.get(k) if a else None), (b.values.get(k) if b else None))
                  for k in keys if k not in ignore}
        values = {k: v for k, v in values.items() if v[0] != v[1]}
        level = (a.level if a else None, b.level if b else None)
        reason = (a.reason if a else None, b.reason if b else None)
        either = a if a is not None else b
        if either is not None and (values or level[0] != level[1] or reason[0] != reason[1]):
            differences.append(AdvisoryDifference(index, either.stamp_s, level, reason, values))
    return differences


@dataclass
class RerunReport:
    """A bag's recorded advisories against the same inputs re-run through changed options."""
    recorded: List[AdvisoryRecord]
    rerun: List[AdvisoryRecord]
    differences: List[AdvisoryDifference]

    def summary(self) -> str:
        lines = [f'{len(self.recorded)} recorded advisories, {len(self.rerun)} re-run, '
                 f'{len(self.differences)} differ']
        changed = [d for d in self.differences if d.level[0] != d.level[1]]
        lines.append(f'{len(changed)} change level')
        lines += ['  ' + d.describe() for d in self.differences[:20]]
        return '\n'.join(lines)


def rerun_bag(path: Path | str, options: HarnessOptions) -> RerunReport:
    """Re-run a bag's recorded FPSO motion through ``options`` (a changed model or config) on
    the recorded schedule and report how the advisories differ from those recorded."""
    inputs, recorded, custom = bag_stream(path)
    if not recorded:
        raise BagError(path, 'holds no recorded advisories to compare with')
    result = run_harness(inputs, replace(options, schedule='recorded'), custom, recorded)
    rerun = result.advisory_records
    return RerunReport(list(recorded), rerun, compare_advisories(recorded, rerun))
