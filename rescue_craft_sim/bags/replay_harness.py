"""Offline replay harness: a bag drives the very core objects the nodes use, with no middleware.

Pure core: no rclpy and no message package. A bag's messages are decoded at the edge by
:mod:`rescue_craft_sim.live.message_fields` (attribute access: rosbags objects and rclpy
messages alike) and fed, in stamp order, to the objects the nodes wrap:

- :class:`~rescue_craft_sim.live.stages.MotionPairer`: ``fpso/odom`` + ``fpso/accel`` by stamp;
- :class:`~rescue_craft_sim.decision.advisory.LaunchAdvisor` and
  :class:`~rescue_craft_sim.live.stages.AdvisoryPublication` (what ``launch_advisor`` wraps,
  with the bag's time as the clock), the latched ``sea_state``; ``fpso/heading`` and
  ``wave_direction`` (to the advisor core's ``on_heading`` / ``on_wave_direction`` and the
  window cores', at their bag times: with ``wave_direction_input: topic`` the relative
  direction comes from them, STALE naming the one missing), and the ``lee_advice`` the core
  publishes after each advisory (its own settings from the bag's custom data
  ``advisor_node_settings``, :data:`NODE_SETTINGS_KEY`);
- :class:`~rescue_craft_sim.live.stages.DynamicsStage` (``launch_dynamics``): the same FPSO CoG
  motion, started at the launch start (bag custom data ``launch_start_s`` or an option) as
  the operation the bag's custom data ``operation`` names (``launch``, the default, as
  ``launch/start``; ``recovery``, as ``launch/start_recovery``; ``launch_recovery``, as
  ``launch/start_launch_recovery``) or ``HarnessOptions.operation``;
- :class:`~rescue_craft_sim.live.stages.LimitReport` (``limit_monitor``): the craft
  acceleration, wire tension and launch phase the stage produces;
- :class:`~rescue_craft_sim.windows.launch_window.WindowPlanner` and
  :class:`~rescue_craft_sim.live.stages.WindowPublication` (``launch_window``), fed the
  ``wave_radar/scan`` messages (and the FPSO motion), when the bag's custom data carry
  ``window_settings`` (JSON: the node's parameters) or ``HarnessOptions.windows`` asks:
  a search every ``period_s`` (inline, on the scans held then), a check every
  ``check_period_s`` that publishes when level or message change — the node's timers
  under ideal simulated time (the node's worker process makes a live window appear at
  the first check after its search ends, a live recording's timing can differ); and the
  lift window beside it (``lift_window``: the same node with ``operation: recovery``, MODEL.md
  §13.3) when the custom data carry ``lift_window_settings`` or ``HarnessOptions.lift_windows``
  asks.

It returns everything those nodes would publish as core objects
(:class:`HarnessResult.outputs`: topic, stamp, payload; the nodes' conversions make the
messages: ``rescue_craft_sim.ros.conversions.harness_output_message``) and the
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
from typing import TYPE_CHECKING, Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from rescue_craft_sim.decision.advisory import Advisory, AdvisorSettings, LaunchAdvisor, load_advisor_settings
from rescue_craft_sim.bags.reader import BagError, BagTopicError, open_bag
from rescue_craft_sim.settings.config_io import check_known_keys, from_mapping
from rescue_craft_sim.settings.freshness import steady_age_in_reason
from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
from rescue_craft_sim.decision.limits import LimitPolicy
from rescue_craft_sim.live.advisor import (AdvisorCore, AdvisorNodeSettings, AdvisorStep, load_advisor_node_settings,
                                           node_parameters)
from rescue_craft_sim.live.clock import ManualClock, TimerSpec
from rescue_craft_sim.live.window import (WindowCore, WindowNodeSettings, WindowStep, load_window_node_settings,
                                          window_topic)
from rescue_craft_sim.live.message_fields import (ACCEL, LEGACY_CONVENTIONS, ODOM, bag_conventions, fpso_heading_deg,
                                                  fpso_motion, header_stamp_ns, radar_cloud_scan, status_fields,
                                                  status_to_sea_state, true_directions)
from rescue_craft_sim.settings.topics import FPSO_HEADING, LEE_ADVICE, WAVE_DIRECTION
from rescue_craft_sim.craft.parameters import DESIGNS
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number
from rescue_craft_sim.decision.advisory import stamp_text
from rescue_craft_sim.live.stages import (PROGRESS_KEYS, CraftOutput, DynamicsStage, LimitReport, MotionPairer,
                                          heartbeat_advisory, is_fresh_reason, progress_placeholder)

if TYPE_CHECKING:   # annotations only: no import at run time
    from rescue_craft_sim.craft.parameters import LaunchConfig

SCHEDULES = ('auto', 'recorded', 'timer')
# What the start at launch_start_s begins: DynamicsStage.start's operation (launch_dynamics'
# launch/start, launch/start_recovery, launch/start_launch_recovery)
OPERATIONS = ('launch', 'recovery', 'launch_recovery')

# Topics (default names, docs/ros_interface.md)
FPSO_ODOM, FPSO_ACCEL, SEA_STATE, ADVISORY = ODOM, ACCEL, 'sea_state', 'advisory'
RADAR_SCAN, LAUNCH_WINDOW, LIFT_WINDOW = 'wave_radar/scan', 'launch_window', 'lift_window'
WINDOW_SETTINGS_KEYS = {'launch': 'window_settings', 'recovery': 'lift_window_settings'}
"""The bag custom data that carry a window node's parameters (JSON), by its ``operation``: a
launch window and a lift window (MODEL.md §13.3) can be replayed side by side."""
DIRECTION_TOPICS = (FPSO_HEADING, WAVE_DIRECTION)   # fpso_motion's (or a gyro's and a wave source's)
INPUT_TOPICS = (FPSO_ODOM, FPSO_ACCEL, SEA_STATE, RADAR_SCAN) + DIRECTION_TOPICS
NODE_SETTINGS_KEY = 'advisor_node_settings'
"""The bag custom data that carry the launch_advisor's own settings over its params file (JSON:
``davits``, ``heading_control``, ``wave_direction_input`` ...; the lee-advice scenario's)."""
LEE_WALL_KEY = 'lee_wall_s'
"""The lee advice's one wall-clock figure (its ensembles' computing time): the harness runs them
inline, on no clock, and writes ``nan``; a comparison with a live bag leaves it out."""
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
    advisor_node_overrides: Dict[str, Any] = field(default_factory=dict)   # AdvisorNodeSettings (davits, ...)
    launch_config: Optional[LaunchConfig] = None   # a changed model
    launch_overrides: Optional[Dict[str, Any]] = None   # load_launch_config overrides
    policy: Optional[LimitPolicy] = None
    sea: Optional[SeaState] = None       # the operator's sea state before a sea_state message
    check_period_s: Optional[float] = None   # None: the settings' check_period_s
    monitor_rate_hz: Optional[float] = None   # limit_monitor's publish_rate_hz (None: its params file's)
    launch_start_s: Optional[float] = None   # launch/start time (else the bag's custom data)
    operation: Optional[str] = None      # what starts then, one of OPERATIONS (else the bag's custom data, 'launch')
    dynamics: bool = True                # run LaunchSession + LimitMonitor when a launch start is known
    advisor: bool = True                 # run the LaunchAdvisor (False: motion + dynamics + monitor only)
    launch_every_s: Optional[float] = None   # start a new launch this often (benchmarks, long bags)
    namespace: Optional[str] = None      # the graph's namespace in the bag (None: found, see bag_namespace)
    simulate: Optional[Callable[..., Sequence[Any]]] = None   # ensemble stand-in (tests)
    windows: Optional[bool] = None       # run the launch_window stage (None: if the bag has window_settings)
    window_settings: Optional[Dict[str, Any]] = None   # the node's parameters (else the bag's)
    lift_windows: Optional[bool] = None  # run the lift_window stage (None: if the bag has lift_window_settings)
    lift_window_settings: Optional[Dict[str, Any]] = None   # its node's parameters (else the bag's)

    def __post_init__(self) -> None:
        if self.schedule not in SCHEDULES:
            raise ValueError(f'schedule must be one of {SCHEDULES}, got {self.schedule!r}')
        if self.design is not None and self.design not in DESIGNS:
            raise ValueError(f'design must be one of {DESIGNS}, got {self.design!r}')
        if self.operation is not None and self.operation not in OPERATIONS:
            raise ValueError(f'operation must be one of {OPERATIONS}, got {self.operation!r}')
        if self.check_period_s is not None and not self.check_period_s > 0:
            raise ValueError(f'check_period_s must be > 0, got {self.check_period_s}')


@dataclass(frozen=True)
class HarnessOutput:
    """One output a node would have published: topic, stamp (ns) and the core object
    (Advisory, CraftOutput, EventOutput, PhaseOutput, LimitSummary); the nodes' conversions
    (``rescue_craft_sim.ros.conversions.harness_output_message``) make it the message."""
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
    radar_scans: int = 0   # the radar scans a window stage received (every stage gets every one)
    launch_side: str = 'port'     # the bag's (custom data): how its messages map onto the model plane
    twist_frame: str = 'child'    # how its Odometry twists were read ('world': a bag from before)

    @property
    def advisory_records(self) -> List[AdvisoryRecord]:
        return [record_of(o) for o in self.outputs if o.topic == ADVISORY]

    @property
    def lee_records(self) -> List[AdvisoryRecord]:
        """The ``lee_advice`` messages as a bridge reads them (none unless the settings ask)."""
        return [record_of(o) for o in self.outputs if o.topic == LEE_ADVICE]


def advisory_record(advisory: Advisory, stamp_ns: int) -> AdvisoryRecord:
    """What a bridge reads of ``advisory`` (the values the node's status carries)."""
    values = dict(advisory.values)
    values.setdefault('level', advisory.level)
    values.setdefault('stamp_s', f'{float(advisory.stamp_s):.6f}')
    return AdvisoryRecord(stamp_ns, advisory.level, advisory.reason, values)


def record_of(output: HarnessOutput) -> AdvisoryRecord:
    return advisory_record(output.payload, output.stamp_ns)


def unclocked(status: Advisory) -> Advisory:
    """A lee advice status with its wall-clock figure (:data:`LEE_WALL_KEY`) as ``nan``: the
    harness's ensembles run inline, on no clock, so that the same inputs give the same bytes."""
    if LEE_WALL_KEY not in status.values:
        return status
    return replace(status, values={**status.values, LEE_WALL_KEY: 'nan'})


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


def direction_step(core: Any, message: StreamMessage) -> Any:
    """What a core (the advisor's, the window's: the same two callbacks) says to an
    ``fpso/heading`` or ``wave_direction`` message, decoded as the nodes decode it."""
    if message.topic == FPSO_HEADING:
        return core.on_heading(fpso_heading_deg(message.message))
    return core.on_wave_direction(true_directions(message.message))[0]


def _stamp_order(messages: Iterable[StreamMessage]) -> List[StreamMessage]:
    # stable: equal stamps keep their bag order (odom before accel of one sample)
    return sorted(messages, key=lambda m: m.stamp_ns)


# ----------------------------------------------------------------------------- the advisor stage

class _AdvisorStage:
    """The launch_advisor's core (:class:`~rescue_craft_sim.live.advisor.AdvisorCore`) on
    simulated time (a :class:`~rescue_craft_sim.live.clock.ManualClock`: steady time is the
    simulated time, unless a recorded steady time is set apart), its predictions run inline
    (the node's worker process replaced by a blocking call); what it publishes becomes
    harness outputs."""

    def __init__(self, settings: AdvisorSettings, sea: SeaState, design: str, options: HarnessOptions,
                 launch_config: LaunchConfig, node_settings: Optional[AdvisorNodeSettings] = None,
                 directions: Optional[Mapping[str, Any]] = None, launch_side: Optional[str] = None) -> None:
        node_settings = replace(node_settings or load_advisor_node_settings(), design=design)
        self.clock = ManualClock()
        # directions: the node's direction parameters (the bag's waves settings); with
        # wave_direction_input: topic the topics' directions are made relative over them
        self.core = AdvisorCore(settings, node_settings, sea, self.clock, launch_config=launch_config,
                                policy=options.policy, simulate=options.simulate, directions=directions,
                                launch_side=launch_side)
        if options.check_period_s is not None:   # the harness's own check period (not bounded as the node's)
            self.core.check_period_s = options.check_period_s
        self.advisories: List[Advisory] = []
        self.outputs: List[HarnessOutput] = []

    @property
    def advisor(self) -> LaunchAdvisor:
        return self.core.advisor

    @property
    def now_s(self) -> float:
        return self.clock.now

    def emit(self, advisory: Advisory, stamp_ns: Optional[int] = None, heartbeat: bool = False) -> None:
        if not heartbeat:
            self.advisories.append(advisory)
        self.outputs.append(HarnessOutput(ADVISORY, stamp_ns_of(self.now_s) if stamp_ns is None else stamp_ns,
                                          advisory))

    def run(self, step: AdvisorStep, stamp_ns: Optional[int] = None) -> None:
        """What the core said, in the node's order: the advisories, then the lee advice (the
        recovery advisory is not replayed)."""
        for sent in step.sent:
            self.emit(sent.advisory, heartbeat=sent.heartbeat)
        for status in step.lee:
            self.outputs.append(HarnessOutput(LEE_ADVICE, stamp_ns_of(self.now_s) if stamp_ns is None else stamp_ns,
                                              unclocked(status)))

    def motion(self, sample: Tuple[Any, ...], receive_s: float) -> None:
        """An FPSO sample received at ``receive_s`` (the bag's time: the recorder's clock, as the node's)."""
        self.clock.set(receive_s)
        self.core.on_motion(*sample)

    def direction(self, message: StreamMessage) -> None:
        """An ``fpso/heading`` or ``wave_direction`` message, received at the bag's time (as
        a motion sample): the node's callback, the core's rules (a turn, STALE, the lee advice)."""
        self.clock.set(message.bag_ns * 1e-9)
        self.run(direction_step(self.core, message))

    @property
    def follows(self) -> bool:
        """Whether something follows each advisory (the lee advice, the recovery advisory)."""
        return self.core.lee is not None or self.core.recovery is not None

    def follow(self, advisory: Advisory, record: AdvisoryRecord, heartbeat: bool) -> None:
        """Recorded schedule: what follows a re-made advisory (the lee advice), on the node's
        clock when it sent it (the heartbeat's time, else the advisory's), stamped as the
        advisory was; the clock is put back (the next re-made prediction reads it)."""
        if not self.follows:
            return
        before = (self.clock.now, self.clock.steady)
        self.clock.set(record.heartbeat_s if record.heartbeat_s is not None else record.stamp_s)
        try:
            self.run(self.core.after_published(advisory, heartbeat), record.stamp_ns)
        finally:
            self.clock.now, self.clock.steady = before

    def sea_state(self, sea: SeaState, now_s: float) -> None:
        """A ``sea_state`` message, under the node's sea-state rule."""
        self.clock.set(now_s)
        self.run(self.core.on_sea_state(sea))

    def invalidate(self) -> None:
        """The prediction inputs changed (sea state): the last prediction no longer stands."""
        self.core.publication.invalidate()

    def add_timers(self, timers: '_Timers', start_s: float) -> None:
        """The node's first check, at start-up, before any /clock (ROS time 0), then the
        timers the core declares."""
        self.clock.set(0.0)
        self.run(self.core.on_start())
        timers.add_core(start_s, self.core.timers(), self.clock, self.run)


# ----------------------------------------------------------------------------- dynamics + monitor

class _DynamicsStage:
    """The shared DynamicsStage; its outputs become harness outputs (and the monitor's inputs)."""

    def __init__(self, config: LaunchConfig, operation: str = 'launch') -> None:
        self.stage = DynamicsStage(config)
        self.operation = operation   # what each start begins (OPERATIONS)
        self.sea_and_seed: Optional[Tuple[SeaState, int]] = None
        self.outputs: List[HarnessOutput] = []
        self.craft_outputs: List[HarnessOutput] = []   # the monitor's inputs, in order

    def start(self, fallback_sea: SeaState, fallback_seed: int) -> bool:
        sea, seed = self.sea_and_seed or (fallback_sea, fallback_seed)
        return self.stage.start(sea, seed, self.operation)[0]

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
    """The limit_monitor's core (:class:`~rescue_craft_sim.live.monitor.MonitorCore`, the
    node's settings from its params file), fed what limit_monitor receives: the craft's
    acceleration both ways (``craft/accel`` and ``craft/imu``; the core's
    ``acceleration_source`` picks one), the wire tension, the launch phase."""

    def __init__(self, policy: Optional[LimitPolicy], design: str, publish_rate_hz: Optional[float] = None) -> None:
        from rescue_craft_sim.live.monitor import MonitorCore, load_monitor_node_settings, prepare_monitor
        settings = replace(load_monitor_node_settings(), design=design)
        if publish_rate_hz is not None:
            settings = replace(settings, publish_rate_hz=publish_rate_hz)
        self.clock = ManualClock()
        self.core = MonitorCore(settings, self.clock, prepare_monitor(settings, policy))
        self.outputs: List[HarnessOutput] = []

    @property
    def report(self) -> LimitReport:
        return self.core.report

    def take(self, output: HarnessOutput) -> None:
        core = self.core
        if output.topic == 'craft/accel':
            out = output.payload
            t_s = stamp_s_of(out.t_s)
            core.on_accel(t_s, out.acceleration_yz[0], out.acceleration_yz[1])
            half = 0.5 * out.angle_rad   # the craft IMU's orientation: a roll about +x
            core.on_imu(t_s, (math.sin(half), 0.0, 0.0, math.cos(half)), out.specific_force_body)
        elif output.topic == 'wire/tension':
            core.on_tension(stamp_s_of(output.payload.t_s), output.payload.tension_n)
        elif output.topic == 'launch/phase':
            core.on_phase(output.payload.phase)

    def run(self, summary: Any) -> None:
        self.outputs.append(HarnessOutput('limit_status', stamp_ns_of(self.clock.now), summary))

    def add_timers(self, timers: '_Timers', start_s: float) -> None:
        timers.add_core(start_s, self.core.timers(), self.clock, self.run)


class _WindowStage:
    """The launch_window's core (:class:`~rescue_craft_sim.live.window.WindowCore`) on
    simulated time, its searches run inline (the node's worker process replaced by a
    blocking search); what it publishes becomes harness outputs."""

    def __init__(self, settings: WindowNodeSettings, sea: SeaState, launch_config: LaunchConfig,
                 launch_side: str = 'port', directions: Optional[Mapping[str, Any]] = None) -> None:
        self.settings = settings
        self.topic = window_topic(settings.operation)   # launch_window, or lift_window for a recovery
        self.launch_side = launch_side
        self.clock = ManualClock()
        self.core = WindowCore(settings, sea, self.clock, launch_config=launch_config, directions=directions,
                               launch_side=launch_side)
        self.outputs: List[HarnessOutput] = []
        self.scans = 0

    def scan(self, message: StreamMessage) -> None:
        """A recorded scan, decoded and handed to the core as the node does (a malformed one
        is counted, not raised); received at the bag's time."""
        from rescue_craft_sim.live.message_fields import ConversionError
        self.clock.set(message.bag_ns * 1e-9)
        self.scans += 1
        try:
            scan = radar_cloud_scan(message.message, self.launch_side)   # line or polar, as the node
        except ConversionError as error:
            self.core.on_malformed_scan(str(error))
            return
        self.core.on_scan(scan)

    def motion(self, sample: Tuple[Any, ...], receive_s: float) -> None:
        self.clock.set(receive_s)
        self.core.on_motion(*sample)

    def direction(self, message: StreamMessage) -> None:
        """An ``fpso/heading`` or ``wave_direction`` message, received at the bag's time."""
        self.clock.set(message.bag_ns * 1e-9)
        self.run(direction_step(self.core, message))

    def run(self, step: WindowStep) -> None:
        for output in step.outputs:
            self.outputs.append(HarnessOutput(self.topic, stamp_ns_of(self.clock.now), output))

    def add_timers(self, timers: '_Timers', start_s: float) -> None:
        """The node's check at start-up (ROS time 0), then the timers the core declares."""
        self.clock.set(0.0)
        self.run(self.core.on_start())
        timers.add_core(start_s, self.core.timers(), self.clock, self.run)


def window_settings(options: HarnessOptions, custom: Dict[str, str], design: str,
                    operation: str = 'launch') -> Optional[WindowNodeSettings]:
    """The settings of the window node for ``operation`` (``launch``: launch_window; ``recovery``:
    the lift window) for this replay: its defaults, the bag's ``window_settings`` (or
    ``lift_window_settings``), then the options'; validated by the schema. None: no such stage."""
    key = WINDOW_SETTINGS_KEYS[operation]
    asked, given = ((options.windows, options.window_settings) if operation == 'launch'
                    else (options.lift_windows, options.lift_window_settings))
    recorded = json.loads(custom[key]) if custom.get(key) else None
    wanted = asked if asked is not None else (recorded is not None or given is not None)
    if not wanted:
        return None
    settings = load_window_node_settings({'seed': int(custom.get('seed', 1)), **(recorded or {}),
                                          'operation': operation}, f'bag {key}')
    if given:
        settings = from_mapping(WindowNodeSettings, given, f'{key} option', partial=True, base=settings)
    if settings.operation != operation:
        raise ValueError(f'{key}: operation is {settings.operation!r}, the {window_topic(operation)} stage '
                         f'is {operation!r}')
    return replace(settings, design=design)


# ----------------------------------------------------------------------------- running

class _Timers:
    """Periodic timers on simulated time, in integer ns as a ROS clock counts: tick k of a
    timer is at start + k * period exactly (no drift), handed on as ns / 1e9 seconds."""

    def __init__(self) -> None:
        self._timers: List[list] = []   # [next_ns, k, start_ns, period_ns, callback, once]

    def add(self, start_s: float, period_s: float, callback: Callable[[float], object], once: bool = False) -> None:
        start_ns, period_ns = int(round(start_s * 1e9)), int(round(period_s * 1e9))
        self._timers.append([start_ns if once else start_ns + period_ns, 1, start_ns, period_ns, callback, once])

    def add_core(self, start_s: float, specs: Sequence[TimerSpec], clock: ManualClock,
                 run: Callable[[Any], object]) -> None:
        """The timers a core declares, from ``start_s``: each tick sets ``clock`` to its time,
        calls the core and hands what it returns to ``run``."""
        for spec in specs:
            def tick(now_s: float, callback: Callable[[], object] = spec.callback) -> None:
                clock.set(now_s)
                run(callback())
            self.add(start_s, spec.period_s, tick)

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
    names = set(AdvisorSettings.__dataclass_fields__)
    return {key: value for key, value in node_parameters().items() if key in names}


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


def _node_settings_for(options: HarnessOptions, custom: Mapping[str, str]) -> AdvisorNodeSettings:
    """The launch_advisor's own settings: its params file's, the bag's custom data
    (:data:`NODE_SETTINGS_KEY`, JSON), then ``HarnessOptions.advisor_node_overrides``; validated."""
    overrides = dict(json.loads(custom[NODE_SETTINGS_KEY])) if custom.get(NODE_SETTINGS_KEY) else {}
    overrides.update(options.advisor_node_overrides)
    return load_advisor_node_settings(overrides=overrides or None)


def _launch_config_for(options: HarnessOptions, design: str, custom: Mapping[str, str]) -> Any:
    """The launch model: the options' own, else the shipped one with the bag's ``waves``
    settings (custom data, JSON: a directional scenario's sea, MODEL.md §12) and the options'
    overrides over them."""
    if options.launch_config is not None:
        return options.launch_config
    from rescue_craft_sim.craft.parameters import load_launch_config
    overrides: Dict[str, Any] = {}
    if custom.get('waves'):
        overrides['waves'] = dict(json.loads(custom['waves']))
    for section, values in (options.launch_overrides or {}).items():
        overrides[section] = {**overrides.get(section, {}), **values}
    return load_launch_config(design, overrides=overrides or None)


def bag_operation(options: HarnessOptions, custom: Mapping[str, str]) -> str:
    """What the bag's start began: the options' operation, else the custom data's
    ``operation`` (a recovery scenario's), else a launch (every bag made before it existed)."""
    operation = options.operation or custom.get('operation') or 'launch'
    if operation not in OPERATIONS:
        raise ValueError(f'custom data operation must be one of {OPERATIONS}, got {operation!r}')
    return operation


def run_harness(messages: Iterable[StreamMessage], options: Optional[HarnessOptions] = None,
                custom_data: Optional[Dict[str, str]] = None,
                recorded: Sequence[AdvisoryRecord] = (), end_s: Optional[float] = None) -> HarnessResult:
    """Drive the core objects with ``messages`` (any order: sorted by stamp here)."""
    session = _ReplaySession(messages, options or HarnessOptions(), dict(custom_data or {}), recorded)
    session.run(end_s)
    return session.result()


def _resolve_schedule(requested: str, recorded: Sequence[AdvisoryRecord]) -> str:
    """'auto' is the recorded schedule where the bag holds advisories, the timers' otherwise."""
    schedule = ('recorded' if recorded else 'timer') if requested == 'auto' else requested
    if schedule == 'recorded' and not recorded:
        raise ValueError('schedule "recorded" needs advisories recorded in the bag; use "timer"')
    return schedule


class _ReplaySession:
    """One replay: the stages the bag's nodes ran (advisor, dynamics and monitor, window), the
    timers they declare, and the stream fed to them in stamp order."""

    def __init__(self, messages: Iterable[StreamMessage], options: HarnessOptions, custom: Dict[str, str],
                 recorded: Sequence[AdvisoryRecord]) -> None:
        self.options, self.recorded = options, recorded
        node_settings = _node_settings_for(options, custom)
        self.design = options.design or custom.get('design') or node_settings.design
        self.settings = _settings_for(options, custom)
        self.schedule = _resolve_schedule(options.schedule, recorded)
        self.stream = _stamp_order(m for m in messages if m.topic in INPUT_TOPICS)
        self.sea = options.sea or _initial_sea(custom)
        self.seed = int(custom.get('seed', 1))
        launch_config = _launch_config_for(options, self.design, custom)
        self.launch_side, self.twist_frame = bag_conventions(custom)
        directions = dict(json.loads(custom['waves'])) if custom.get('waves') else None   # the nodes' parameters
        self.advisor = _AdvisorStage(self.settings, self.sea, self.design, options, launch_config, node_settings,
                                     directions, self.launch_side)
        self.launch_start_s = options.launch_start_s
        if self.launch_start_s is None and custom.get('launch_start_s'):
            self.launch_start_s = float(custom['launch_start_s'])
        self.dynamics = (_DynamicsStage(launch_config, bag_operation(options, custom))
                         if options.dynamics and self.launch_start_s is not None else None)
        self.monitor = (_MonitorStage(options.policy, self.design, options.monitor_rate_hz)
                        if self.dynamics is not None else None)
        self.monitor_fed = 0
        self.pairs = MotionPairer()
        self.cog_z_m = load_fpso_geometry().cog_z_m
        nodes = [window_settings(options, custom, self.design, operation) for operation in WINDOW_SETTINGS_KEYS]
        self.windows = [_WindowStage(node, self.sea, launch_config, self.launch_side, directions)
                        for node in nodes if node is not None]   # the launch window, the lift window
        self.timers = _Timers()
        self.samples = 0
        self.last_s = 0.0
        self.topic_sea: Optional[SeaState] = None
        self.seas = _RecordedSeas(self.stream)

    def feed_monitor(self) -> None:
        if self.monitor is None or self.dynamics is None:
            return
        for output in self.dynamics.craft_outputs[self.monitor_fed:]:
            self.monitor.take(output)
        self.monitor_fed = len(self.dynamics.craft_outputs)

    def take(self, message: StreamMessage) -> None:
        """Feed one input."""
        if message.topic == RADAR_SCAN:
            for window in self.windows:
                window.scan(message)
        elif message.topic in DIRECTION_TOPICS:
            for window in self.windows:
                window.direction(message)
            if self.options.advisor:
                self.advisor.direction(message)
        elif message.topic == SEA_STATE:
            self.take_sea_state(message)
        else:
            self.take_motion(message)

    def take_sea_state(self, message: StreamMessage) -> None:
        for window in self.windows:
            window.core.on_sea_state(status_to_sea_state(message.message)[0])
        if not self.options.advisor and self.dynamics is None:
            return
        # as the nodes do: a sea_state message that differs from the last one received
        new_sea, new_seed = status_to_sea_state(message.message)
        if self.dynamics is not None:
            self.dynamics.sea_and_seed = (new_sea, new_seed)
        if new_sea == self.topic_sea:
            return
        self.topic_sea = new_sea
        self.seas.received(new_sea)
        if self.schedule == 'recorded':
            if self.seas.early:   # applied already, when an advisory named it (_apply_seas)
                self.seas.early -= 1
            else:
                self.seas.deferred.append(new_sea)   # applied when the advisories show it (_apply_seas)
        elif self.options.advisor:   # the node's sea-state rule (sea_state_input, predict_on_sea_state_change)
            self.advisor.sea_state(new_sea, message.stamp_ns / 1e9)

    def take_motion(self, message: StreamMessage) -> None:
        pair = self.pairs.add(message.topic, message.stamp_ns, message.message)
        if pair is None:
            return
        sample = fpso_motion(pair[0], pair[1], self.cog_z_m, self.launch_side, self.twist_frame)
        for window in self.windows:
            window.motion(sample, message.bag_ns * 1e-9)
        if self.options.advisor:
            self.advisor.motion(sample, message.bag_ns * 1e-9)
        if self.dynamics is not None:
            self.dynamics.motion(*sample)
            self.feed_monitor()
        self.samples += 1
        self.last_s = max(self.last_s, sample[0])

    def add_timers(self, start_s: float) -> None:
        """The nodes' timers from the first message on."""
        dynamics, monitor, options = self.dynamics, self.monitor, self.options
        if dynamics is not None and monitor is not None and self.launch_start_s is not None:
            dynamics.set_phase('stowed', start_s)   # launch_dynamics publishes it at start-up
            sea, seed = self.sea, self.seed
            if options.launch_every_s:
                self.timers.add(self.launch_start_s - options.launch_every_s, options.launch_every_s,
                                lambda now: dynamics.start(sea, seed))
            else:
                self.timers.add(self.launch_start_s, 0.0, lambda now: dynamics.start(sea, seed), once=True)
            monitor.add_timers(self.timers, start_s)
        for window in self.windows:
            window.add_timers(self.timers, start_s)
        if self.schedule == 'timer' and options.advisor:
            self.advisor.add_timers(self.timers, start_s)

    def run(self, end_s: Optional[float]) -> None:
        if self.stream:
            self.add_timers(self.stream[0].stamp_ns / 1e9)
        pending = list(self.recorded) if self.schedule == 'recorded' and self.options.advisor else []
        for message in self.stream:
            self.timers.fire_until(message.stamp_ns, inclusive=False)
            # recorded schedule: an advisory is re-made once the advisor holds the samples it had
            while pending and _due(pending[0], self.advisor.advisor.accepted, message, self.advisor.follows):
                _apply_seas(self.advisor, self.seas, pending[0])
                _remake(self.advisor, pending.pop(0))
            self.take(message)
        stop_s = end_s if end_s is not None else self.last_s
        self.timers.fire_until(int(round(stop_s * 1e9)), inclusive=True)
        while pending:
            _apply_seas(self.advisor, self.seas, pending[0])
            _remake(self.advisor, pending.pop(0))

    def result(self) -> HarnessResult:
        dynamics, monitor, windows = self.dynamics, self.monitor, self.windows
        outputs = sorted(self.advisor.outputs + (dynamics.outputs if dynamics else []) +
                         (monitor.outputs if monitor else []) + [o for w in windows for o in w.outputs],
                         key=lambda o: o.stamp_ns)
        return HarnessResult(self.advisor.advisories, outputs, list(self.recorded), self.schedule, self.settings,
                             self.design, self.samples, self.last_s,
                             radar_scans=windows[0].scans if windows else 0,
                             launch_side=self.launch_side, twist_frame=self.twist_frame)


class _RecordedSeas:
    """The sea states of a replay on the recorded schedule: those received and not yet shown
    (``deferred``), and those still to come in the stream (``upcoming``, each change once):
    a live node may hear the latched ``sea_state`` before the recorder stamps it."""

    def __init__(self, stream: Sequence[StreamMessage]) -> None:
        self.deferred: List[SeaState] = []
        self.upcoming: List[SeaState] = []
        self.early = 0   # changes applied before their message came in the stream
        for message in stream:
            if message.topic == SEA_STATE:
                sea = status_to_sea_state(message.message)[0]
                if not self.upcoming or self.upcoming[-1] != sea:
                    self.upcoming.append(sea)

    def received(self, sea: SeaState) -> None:
        if self.upcoming and self.upcoming[0] == sea:
            self.upcoming.pop(0)


def _apply_seas(stage: _AdvisorStage, seas: _RecordedSeas, record: AdvisoryRecord) -> None:
    """Recorded schedule: give the advisor the sea states received so far, unless the record
    still names the advisor's current one (each node receives a topic at its own moment);
    and the next one still to come when the record names it already."""
    named = record.values.get('sea_state')
    deferred = seas.deferred
    while deferred:
        if named is not None and named == stage.advisor.sea.name and deferred[0].name != named:
            return
        stage.advisor.set_sea_state(deferred.pop(0))
        stage.invalidate()
    if named is not None and named != stage.advisor.sea.name and seas.upcoming \
            and seas.upcoming[0].name == named:
        stage.advisor.set_sea_state(seas.upcoming.pop(0))
        stage.invalidate()
        seas.early += 1


SAMPLE_MATCH_NS = 600_000  # stamp_s (.6f) - input_age_s (.3f) finds the newest sample to 0.5 ms


def _due(record: AdvisoryRecord, accepted: int, message: StreamMessage, follows: bool = False) -> bool:
    """Is ``record`` to be re-made before ``message`` is fed? By the newest motion sample the
    advisor held (from the advisory's own stamp and input age: robust to samples a late
    recorder missed), else by their number. A heartbeat, when something follows each
    advisory (``follows``: the lee advice, judged on the heading and wave direction heard by
    then), by its own time, as the node's check timer sends it after the inputs stamped up to then."""
    if message.topic == SEA_STATE:
        return False   # sea states are deferred and applied by what the record names (_apply_seas)
    if follows and record.heartbeat_s is not None:
        return message.stamp_ns > stamp_ns_of(record.heartbeat_s)
    last_ns = record.last_sample_ns
    if last_ns is not None:
        return last_ns < 0 or message.stamp_ns > last_ns + SAMPLE_MATCH_NS
    wanted = record.samples_accepted
    if wanted is not None:
        return accepted >= wanted
    return message.stamp_ns > record.stamp_ns


def _remake(stage: _AdvisorStage, record: AdvisoryRecord) -> None:
    """Make a recorded advisory again at its time: a prediction (STALE ones come out of
    predict too), the node's "prediction running" placeholder (with the progress it
    recorded), or a republished earlier one (a heartbeat, at the time the record names)."""
    earlier = next((a for a in reversed(stage.advisories)
                    if (a.level, a.reason) == (record.level, record.reason)
                    and a.values.get('stamp_s', stamp_text(a.stamp_s)) == record.values.get('stamp_s')
                    and abs(a.stamp_s - record.stamp_s) < 1e-6), None)
    beat_s = record.heartbeat_s
    if beat_s is not None and earlier is None:   # the re-made advisory it repeats (a re-run's, or a STALE's)
        earlier = next((a for a in reversed(stage.advisories) if abs(a.stamp_s - record.stamp_s) < 1e-6), None)
    if beat_s is not None and earlier is not None:
        _emit_followed(stage, heartbeat_advisory(earlier, beat_s), record, heartbeat=True)
        return
    if earlier is not None and earlier.level != 'STALE':
        advisory = earlier   # the node published it again
    elif is_fresh_reason(record.reason):
        advisory = _direction_stale(stage, record) or _placeholder_as_recorded(stage, record)
    else:
        advisory = _predict_as_recorded(stage, record)
    if beat_s is not None:   # a heartbeat of an advisory the recording missed (it started late)
        stage.advisories.append(advisory)
        _emit_followed(stage, heartbeat_advisory(advisory, beat_s), record, heartbeat=True)
        return
    _emit_followed(stage, advisory, record)


def _emit_followed(stage: _AdvisorStage, advisory: Advisory, record: AdvisoryRecord, heartbeat: bool = False) -> None:
    """A re-made advisory published at ``record``'s time, and what follows it (the lee advice)."""
    stage.emit(advisory, record.stamp_ns, heartbeat=heartbeat)
    stage.follow(advisory, record, heartbeat)


def _predict_as_recorded(stage: _AdvisorStage, record: AdvisoryRecord) -> Advisory:
    """The prediction at ``record``'s time. A STALE by the steady clock (``/clock`` stopped
    while the node's steady clock ran on) is made again by setting the harness's steady
    clock apart by the steady age the record names, so the core's own rule says it."""
    age_s = steady_age_in_reason(record.reason)
    last_s = stage.advisor.motion.steady.last_s
    if age_s is None or last_s is None:
        return _direction_stale(stage, record) or stage.advisor.predict(record.stamp_s)
    # the reason rounds the age to 0.1 s: "1.8" may stand for 1.84 s > a 1.8 s limit
    age_s = max(age_s, stage.advisor.motion.stale_after_s + 1e-6)
    stage.clock.set(stage.clock.now, steady=last_s + age_s)
    try:
        return stage.advisor.predict(record.stamp_s)
    finally:
        stage.clock.steady = None   # steady time follows the simulated time again


def _direction_stale(stage: _AdvisorStage, record: AdvisoryRecord) -> Optional[Advisory]:
    """The node's rule at ``record``'s time, after the motion's: with ``wave_direction_input:
    topic`` a missing or old heading or wave direction is STALE naming it (never a GO, nor a
    prediction running, on a relative direction not known), else None."""
    if stage.advisor.check_stale(record.stamp_s) is not None:
        return None
    return stage.core.direction_stale(record.stamp_s)


def _placeholder_as_recorded(stage: _AdvisorStage, record: AdvisoryRecord) -> Advisory:
    """The "prediction running" placeholder of ``record``, with the progress it names: the
    worker's wall-clock pace, not a result, so it is taken as recorded."""
    advisor, placeholder = stage.advisor, stage.core.placeholder
    try:
        done, runs = (int(record.values[key]) for key in PROGRESS_KEYS)
    except (KeyError, ValueError):
        return placeholder(record.stamp_s)
    return progress_placeholder(advisor.placeholder_values(record.stamp_s), record.stamp_s, done, runs)


def _initial_sea(custom: Dict[str, str]) -> SeaState:
    """The advisor's sea state before a sea_state message: the bag's, else the node's parameter."""
    if custom.get('sea_state'):
        return sea_state_by_number(custom['sea_state'])
    number = str(node_parameters().get('sea_state', '5'))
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


def bag_windows(path: Path | str, namespace: Optional[str] = None,
                window: str = LAUNCH_WINDOW) -> List[AdvisoryRecord]:
    """The ``launch_window`` (or ``window`` = ``lift_window``) messages recorded in a bag
    (level, message, values; bag time)."""
    return bag_statuses(path, window, namespace)


def bag_lee_advice(path: Path | str, namespace: Optional[str] = None) -> List[AdvisoryRecord]:
    """The ``lee_advice`` messages recorded in a bag (level, reason, values; bag time)."""
    return bag_statuses(path, LEE_ADVICE, namespace)


def bag_statuses(path: Path | str, name: str, namespace: Optional[str] = None) -> List[AdvisoryRecord]:
    """The DiagnosticStatus messages of topic ``name`` recorded in a bag ([] without the topic)."""
    with open_bag(path) as reader:
        topic = bag_namespace(reader.topics, namespace, path) + bag_topic(name)
        if topic not in reader.topics:
            return []
        return [AdvisoryRecord(m.timestamp_ns, *status_fields(m.message, name))
                for m in reader.messages([topic])]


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
