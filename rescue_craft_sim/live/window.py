"""The ``launch_window`` node's core: every rule the node applies, with time injected.

:class:`WindowCore` owns the :class:`~rescue_craft_sim.windows.launch_window.WindowPlanner` and
the publication policy (:class:`~rescue_craft_sim.live.stages.WindowPublication`), and
applies around them:

- the node's parameters as the planner's settings (:class:`WindowNodeSettings`, one schema
  with config/launch_window.yaml and the radar fit's ``history_s``); a parameter change
  makes a new planner that keeps the inputs held (same source) and asks for a search;
- the input rules: a radar scan is held only if the planner's intake accepts it (contents,
  age and future stamps against the ROS clock; none before the first ``/clock``), a scan
  the decoder refused is counted ``malformed``; FPSO motion likewise;
- ``operation``: ``recovery`` makes it the lift window (MODEL.md §13.3: the candidates are
  haul-in starts, "haul in now" / "haul in in N s", on :data:`WINDOW_TOPICS`' ``lift_window``)
  under the same rules; radar only, no timed entry (refused as a parameter set);
- the sea-state rule (``sea_state_input: topic``: the planner follows the ``sea_state``
  topic, the parameters until it speaks); the sea's directions (MODEL.md §12: the direction
  parameters, relative to the bow) make the launch model, and with polar radar scans the
  directional fit (``fit``, MODEL.md §12.6) is told them, as ``rescue-craft-sim window`` is;
- the directions from topics (``wave_direction_input: topic``, the advisor's rule, MODEL.md
  §12.1, :class:`~rescue_craft_sim.live.direction_input.DirectionInput`): ``wave_direction``'s
  true directions made relative with ``fpso/heading``; while either is missing or old the window
  is STALE naming it (an input fault: no search, a window or search in flight dropped), never
  a window on the parameters' direction; a refused message is counted and never used; a move
  over ``direction_change_deg`` derives the directions again and searches again on them (a new
  planner keeping the inputs held), gyro jitter under it does not;
- which searches run: one at a time, never on stale input or too short a radar history,
  at once when the input turns fresh; the window, its STALE reasons and the heartbeat
  (:meth:`WindowCore.on_check`); STALE on shutdown.

The clock (:class:`~rescue_craft_sim.live.clock.Clock`): ROS time for the window and the
input stamps, steady time for the heartbeat and, with ``steady_staleness``, the input's
freshness when ``/clock`` stops. The node runs each search in its worker process
(:class:`SearchJobs`); the offline replay harness gives none, so each search runs inline.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any, Dict, List, Mapping, Optional, Protocol, Set, Tuple

from rescue_craft_sim.craft.parameters import DESIGNS, load_launch_config
from rescue_craft_sim.live.clock import Clock, ParameterSchema, TimerSpec
from rescue_craft_sim.live.direction_input import (HEADING_STALE_AFTER_S, HEADING_STALE_RANGE_S,
                                                   WAVE_DIRECTION_STALE_AFTER_S, WAVE_DIRECTION_STALE_RANGE_S,
                                                   DirectionInput, TrueDirections, direction_change_text,
                                                   effective_waves, same_directions, topic_directions)
from rescue_craft_sim.live.sea_input import direction_overrides, sea_from_parameters
from rescue_craft_sim.live.stages import WindowOutput, WindowPublication
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.settings import topics
from rescue_craft_sim.settings.config_io import ParameterError, choice, field_like, from_mapping, integer, num
from rescue_craft_sim.windows.launch_window import (NODE_WINDOW_KEYS, OPERATIONS, WindowPlanner, WindowSettings,
                                                    check_operation, load_window_settings, node_planner,
                                                    plan_window)
from rescue_craft_sim.windows.wave_prediction import PredictionSettings, load_prediction_settings

NAME = 'launch_window'
SOURCES = ('radar', 'motion')
SEA_STATE_INPUTS = ('topic', 'parameters')
WAVE_DIRECTION_INPUTS = ('parameters', 'topic')


@dataclass(frozen=True)
class WindowNodeSettings:
    """The launch_window node's parameters (besides the sea and ``launch_side``); the window
    keys and ``history_s`` take the schema of config/launch_window.yaml and of the radar fit
    (:func:`default_window_node_settings` gives their configured defaults)."""

    seed: int = integer(1, "seed of the nominal runs' gusts", lo=0)
    operation: str = choice('launch', OPERATIONS, 'launch: the launch window on launch_window; recovery: '
                            'the lift window (MODEL.md §13.3, haul-in starts, radar only) on lift_window',
                            read_only=True)
    design: str = choice('conventional', DESIGNS, 'davit design')
    source: str = choice('radar', SOURCES, 'radar (wave_radar/scan) or motion (fpso/odom + fpso/accel)')
    sea_state_input: str = choice('topic', SEA_STATE_INPUTS, 'topic: follow the latched sea_state, the '
                                  'parameters until it speaks; parameters: the parameters only')
    period_s: float = num(10.0, 's', 'search period', lo=0.5, hi=600.0)
    check_period_s: float = num(0.5, 's', 'staleness check period (a safety setting)', lo=0.05, hi=1.0,
                                read_only=True)
    horizon_s: float = field_like(WindowSettings, 'horizon_s')
    candidate_step_s: float = field_like(WindowSettings, 'candidate_step_s')
    ensemble_runs: int = field_like(WindowSettings, 'ensemble_runs')
    ensemble_candidates: int = field_like(WindowSettings, 'ensemble_candidates')
    timed_entry: bool = field_like(WindowSettings, 'timed_entry')
    history_s: float = field_like(PredictionSettings, 'history_s')
    fit: str = field_like(PredictionSettings, 'fit')
    # the sea's directions from topics, as the advisor takes them (MODEL.md §12.1)
    wave_direction_input: str = choice('parameters', WAVE_DIRECTION_INPUTS, "parameters: the direction parameters "
                                       "are the sea's, relative to the bow; topic: wave_direction (true) made "
                                       'relative with fpso/heading, STALE while either is missing or old')
    heading_stale_after_s: float = num(HEADING_STALE_AFTER_S, 's', 'wave_direction_input topic: the window is STALE '
                                       'when fpso/heading is older (steady clock)', lo=HEADING_STALE_RANGE_S[0],
                                       hi=HEADING_STALE_RANGE_S[1])
    wave_direction_stale_after_s: float = num(WAVE_DIRECTION_STALE_AFTER_S, 's', 'wave_direction_input topic: the '
                                              'window is STALE when wave_direction is older',
                                              lo=WAVE_DIRECTION_STALE_RANGE_S[0], hi=WAVE_DIRECTION_STALE_RANGE_S[1])
    direction_change_deg: float = num(10.0, 'deg', 'wave_direction_input topic: a move of the heading or a wave '
                                      'direction over this derives the directions again and searches again; '
                                      'gyro jitter under it does not', lo=1.0, hi=45.0)

    def planner_values(self) -> Dict[str, Any]:
        """The values :func:`~rescue_craft_sim.windows.launch_window.node_planner` takes."""
        return {name: getattr(self, name) for name in NODE_WINDOW_KEYS}


NODE_SETTINGS_NAMES = tuple(f.name for f in fields(WindowNodeSettings))
DIRECTION_SETTINGS_NAMES = ('wave_direction_input', 'heading_stale_after_s', 'wave_direction_stale_after_s',
                            'direction_change_deg')


def window_direction_input(settings: WindowNodeSettings) -> DirectionInput:
    """The heading and wave-direction inputs the settings name (the heading always from the gyro)."""
    return topic_directions(heading_stale_after_s=settings.heading_stale_after_s,
                            wave_direction_stale_after_s=settings.wave_direction_stale_after_s,
                            direction_change_deg=settings.direction_change_deg,
                            wave_direction_input=settings.wave_direction_input,
                            heading_setting='wave_direction_input: topic')


def default_window_node_settings() -> WindowNodeSettings:
    """The node's defaults: the schema's, the window keys from config/launch_window.yaml and
    ``history_s`` from the radar fit's config."""
    window = load_window_settings()
    prediction = load_prediction_settings()
    return WindowNodeSettings(**{name: getattr(window, name) for name in NODE_WINDOW_KEYS},
                              history_s=prediction.history_s, fit=prediction.fit)


def parameter_schemas() -> Tuple[ParameterSchema, ...]:
    return (ParameterSchema(WindowNodeSettings, default_window_node_settings(), 'config/launch_window.yaml'),)


def window_parameters(values: Mapping[str, Any]) -> Tuple[WindowNodeSettings, SeaState]:
    """The node's parameter values as the core's settings and the parameters' sea state (a
    lift window on the motion source or with a timed entry is refused)."""
    settings = from_mapping(WindowNodeSettings, {k: values[k] for k in NODE_SETTINGS_NAMES}, f'{NAME} parameters')
    try:
        check_operation(settings.operation, settings.source, settings.timed_entry)
    except ValueError as error:
        raise ParameterError(f'{NAME} parameters: {error}') from None
    return settings, sea_from_parameters(values)


def window_directions(values: Mapping[str, Any]) -> Dict[str, Any]:
    """The node's direction parameters (MODEL.md §12) as config/waves.yaml overrides."""
    return direction_overrides(values)['waves']


WINDOW_TOPICS = {'launch': topics.LAUNCH_WINDOW, 'recovery': topics.LIFT_WINDOW}
"""The topic a window node publishes on, by its ``operation`` (read-only: the topic is fixed
at start-up): a launch window and a lift window can run side by side."""


def window_topic(operation: str) -> str:
    return WINDOW_TOPICS[operation]


def load_window_node_settings(overrides: Optional[Mapping[str, Any]] = None,
                              source: str = 'launch_window settings') -> WindowNodeSettings:
    """The node's defaults with ``overrides`` (validated by the schema)."""
    return from_mapping(WindowNodeSettings, dict(overrides or {}), source, partial=True,
                        base=default_window_node_settings())


# ----------------------------------------------------------------------------- searches

@dataclass(frozen=True)
class SearchJob:
    """A search to run on ``inputs`` (a planner snapshot) at ``now_s`` (ROS time); its
    ``generation`` decides whether its window still counts when it ends."""
    inputs: Any
    now_s: float
    generation: int
    newest: Dict[str, float]         # stamps of the newest scan / motion sample it rests on
    started_steady_s: float


class SearchJobs(Protocol):
    """Where the core's searches run (the node: its worker process)."""

    def submit(self, job: SearchJob) -> None: ...

    def result(self, job: SearchJob) -> Optional[Tuple[Any, Optional[BaseException]]]:
        """(window, None) or (None, the error) once ``job`` ended; None while it runs."""


@dataclass(frozen=True)
class SearchReport:
    """A finished search, for ``/diagnostics``: what it rested on, how long it took, whether
    it changed the published window (``published``) or was ``discarded`` (its input went
    stale while it ran)."""
    job: SearchJob
    error: Optional[BaseException]
    published: bool
    discarded: bool
    wall_s: float
    searches: int
    timings: Dict[str, float] = field(default_factory=dict)   # the worker's: fit_s, search_s


@dataclass
class WindowStep:
    """What one event makes the node publish: ``outputs`` on ``launch_window`` (in order),
    ``reports`` of finished searches."""
    outputs: List[WindowOutput] = field(default_factory=list)
    reports: List[SearchReport] = field(default_factory=list)


def newest_inputs(snapshot: Any) -> Dict[str, float]:
    """The stamps (s, model time) of the newest valid radar scan and motion sample a search
    snapshot holds (``radar_scan_stamp_s``, ``motion_stamp_s``; absent when it holds none)."""
    newest: Dict[str, float] = {}
    scans = [scan.stamp_s for scan in snapshot.scans if scan.valid]
    if scans:
        newest['radar_scan_stamp_s'] = float(max(scans))
    if snapshot.motion:
        newest['motion_stamp_s'] = float(snapshot.motion[-1][0])
    return newest


# ----------------------------------------------------------------------------- the core

class WindowCore:
    """The launch_window's rules (module doc) on an injected :class:`Clock`."""

    def __init__(self, settings: WindowNodeSettings, sea: SeaState, clock: Clock, *, launch_config: Any = None,
                 steady_staleness: bool = True, jobs: Optional[SearchJobs] = None,
                 directions: Optional[Mapping[str, Any]] = None, launch_side: Optional[str] = None) -> None:
        self.clock = clock
        self.directions = dict(directions or {})   # config/waves.yaml overrides: the sea's directions in use
        self._parameter_directions = dict(self.directions)   # as the direction parameters set them
        self.direction_input = window_direction_input(settings)
        self._direction_reference: Any = None   # (heading, true directions) the ones in use were derived from
        self._launch_side = launch_side
        self.jobs = jobs
        self.settings = settings
        self._parameter_sea = sea
        self.topic_sea: Optional[SeaState] = None
        self._steady = clock.steady_s if steady_staleness else None
        self.config = launch_config if launch_config is not None else self._launch_config(settings.design)
        self.planner = self._make_planner()
        self.publication = WindowPublication(self.planner, clock=clock.steady_s, direction_fault=self.direction_fault)
        self.pending: Optional[SearchJob] = None
        self.closing = False
        self.searches = 0

    def _launch_config(self, design: str) -> Any:
        return load_launch_config(design, overrides={'waves': dict(self.directions)} if self.directions else None)

    @property
    def launch_side(self) -> str:
        """The side the node maps messages with (default the launch model's)."""
        return self._launch_side or self.config.fpso.launch_side

    def _make_planner(self) -> WindowPlanner:
        s = self.settings
        return node_planner(self.config, self.sea, self.clock.now_s, s.source, s.seed, s.planner_values(),
                            s.history_s, steady=self._steady, operation=s.operation, fit=s.fit)

    @property
    def sea(self) -> SeaState:
        """The topic's sea state (``sea_state_input: topic``, once it spoke), else the parameters'."""
        use_topic = self.settings.sea_state_input == 'topic' and self.topic_sea is not None
        return self.topic_sea if use_topic and self.topic_sea is not None else self._parameter_sea

    def timers(self) -> List[TimerSpec]:
        """A search every ``period_s``; the check every ``check_period_s`` (on the steady
        clock too: a timer on a stopped /clock never fires)."""
        return [TimerSpec('search', self.settings.period_s, self.on_search_timer),
                TimerSpec('check', self.settings.check_period_s, self.on_check, steady_too=True)]

    def _receive_s(self) -> Optional[float]:
        """ROS now to judge an input's stamp by; None before the first /clock (sim time at 0)."""
        now_s = self.clock.now_s()
        return now_s if now_s > 0 else None

    # -------------------------------------------------------------------- events
    def on_parameters(self, settings: WindowNodeSettings, sea: SeaState, changed: Set[str],
                      directions: Optional[Mapping[str, Any]] = None) -> WindowStep:
        """A parameter set that passed every check: a new planner (keeping the inputs held
        when the source stays), a search wanted at once; ``directions`` (None: kept) the sea's."""
        inputs_changed = any(getattr(settings, name) != getattr(self.settings, name)
                             for name in DIRECTION_SETTINGS_NAMES)
        self.settings, self._parameter_sea = settings, sea
        if inputs_changed:   # what was heard stands, judged again under the new settings
            fresh = window_direction_input(settings)
            fresh.carry_over(self.direction_input)
            self.direction_input = fresh
            self._direction_reference = fresh.observed(self.clock.now_s(), self.clock.steady_s())
        if directions is not None:
            self._parameter_directions = dict(directions)
        self.directions = self._effective_directions()
        self._new_planner()
        return WindowStep()

    def _new_planner(self) -> None:
        """A planner on the settings and directions now, keeping the inputs held (same source);
        a search running counts no more and a new one is wanted."""
        base = self.planner
        self.config = self._launch_config(self.settings.design)
        planner = self._make_planner()
        if base.source == planner.source:
            planner.take_inputs(base)
        self.planner = planner
        self.publication.reset(planner)

    # -------------------------------------------------------------------- the sea's directions
    def on_heading(self, heading_deg: float) -> WindowStep:
        """A true heading (deg) from ``fpso/heading`` (not finite: refused and counted)."""
        if self.direction_input.on_heading(heading_deg, self.clock.steady_s()):
            self._follow_directions()
        return WindowStep()

    def on_wave_direction(self, directions: TrueDirections) -> Tuple[WindowStep, Optional[str]]:
        """A ``wave_direction`` message: (step, None when taken, else the refusal's kind, counted)."""
        refused = self.direction_input.on_wave_direction(directions, self.clock.now_s(), self.clock.steady_s())
        if refused is None:
            self._follow_directions()
        return WindowStep(), refused

    def direction_fault(self) -> Optional[str]:
        """Why the window cannot rest on the sea's directions now (``wave_direction_input:
        topic``: the heading or the wave direction missing or old), else None."""
        if self.settings.wave_direction_input != 'topic':
            return None
        return self.direction_input.unknown_reason(self.clock.now_s(), self.clock.steady_s())

    def _effective_directions(self) -> Dict[str, Any]:
        reference = self._direction_reference if self.settings.wave_direction_input == 'topic' else None
        return effective_waves(reference, self.launch_side, self._parameter_directions)

    def _follow_directions(self) -> None:
        """A turn (module doc): the directions derived again and, if they changed, a new planner
        on them (the window on the old ones dropped, a search on the new ones wanted)."""
        observed = self.direction_input.turned(self._direction_reference, self.clock.now_s(), self.clock.steady_s())
        if observed is None:
            return
        self._direction_reference = observed
        waves, before = self._effective_directions(), self.directions
        if same_directions(waves, before):
            return
        dropped = self.planner.keeper.window is not None
        self.directions = waves
        self._new_planner()
        if dropped:   # say why the window on the old directions went, until the search on the new ones
            self.publication.error = f'STALE: {direction_change_text(before, waves)}; search running'


    def on_scan(self, scan: Any) -> bool:
        """A decoded radar scan (:class:`~rescue_craft_sim.sea.wave_radar.RadarScan`): held if
        the planner's intake accepts it (False: refused, counted, ``planner.last_rejection``)."""
        return self.planner.adopt_scan(scan, self._receive_s())

    def on_malformed_scan(self, reason: str) -> None:
        """A scan the decoder refused (layout, size): counted, never raised."""
        self.planner.reject('malformed', reason)

    def on_motion(self, t_s: float, displacement: Any, velocity: Any, acceleration: Any) -> bool:
        return self.planner.add_motion(t_s, displacement, velocity, acceleration, self._receive_s())

    def on_sea_state(self, sea: SeaState) -> None:
        self.topic_sea = sea
        if self.settings.sea_state_input == 'topic':
            self.planner.sea = sea

    def on_search_timer(self) -> WindowStep:
        """The search timer: a search if one may start (module doc)."""
        step = WindowStep()
        self._search(step)
        return step

    def on_start(self) -> WindowStep:
        """At start-up: the first check (STALE: no input yet)."""
        return self.on_check()

    def on_check(self) -> WindowStep:
        """A finished search, the staleness rules, the window or its heartbeat; a search at
        once when fresh input asks for one."""
        step = WindowStep()
        finished: Optional[Tuple[SearchJob, Optional[BaseException], bool, Dict[str, float]]] = None
        if self.pending is not None and self.jobs is not None:
            result = self.jobs.result(self.pending)
            if result is not None:
                job, self.pending = self.pending, None
                window, error = result
                taken = self.publication.search_done(window if error is None else None, error, job.generation)
                finished = (job, error, taken, dict(getattr(window, 'timings', None) or {}))
        output = self.publication.check(self.clock.now_s())
        if output is not None:
            step.outputs.append(output)
        if finished is not None:
            job, error, taken, timings = finished
            self.searches += 1
            step.reports.append(SearchReport(job, error, output is not None, not taken,
                                             round(self.clock.steady_s() - job.started_steady_s, 3), self.searches,
                                             timings))
        if self.publication.search_wanted:
            self._search(step)
        return step

    def on_shutdown(self) -> WindowStep:
        """An orderly shutdown: STALE last (a reader must not keep the last window)."""
        self.closing = True
        return WindowStep([self.publication.shutdown(self.clock.now_s())])

    # -------------------------------------------------------------------- the rules
    def _search(self, step: WindowStep) -> None:
        if self.closing or self.pending is not None:   # one at a time; the check collects it
            return
        if not self.publication.wants_search():   # never on stale input
            return
        snapshot, now_s = self.planner.snapshot(), self.clock.now_s()
        generation = self.publication.start_search()
        job = SearchJob(snapshot, now_s, generation, newest_inputs(snapshot), self.clock.steady_s())
        if self.jobs is not None:
            self.pending = job
            self.jobs.submit(job)
            return
        try:
            window = plan_window(snapshot, now_s)
        except Exception as error:   # noqa: BLE001 - as the node reports whatever its worker raised
            self.publication.search_done(None, error, generation)
            return
        self.publication.search_done(window, None, generation)

    def inputs_values(self) -> Dict[str, Any]:
        """The input counters of ``launch_window/inputs`` on /diagnostics."""
        planner, publication = self.planner, self.publication
        values: Dict[str, Any] = {'inputs_accepted': planner.accepted}
        values.update({f'rejected_{cause}': count for cause, count in planner.rejected.items()})
        values.update({'last_rejection': planner.last_rejection or 'none',
                       'searches_discarded': publication.discarded, 'heartbeats': publication.heartbeats,
                       'source': planner.source,
                       'heading_refused_non_finite': self.direction_input.heading_refused})
        values.update({f'wave_direction_refused_{kind}': count
                       for kind, count in self.direction_input.refused.items()})
        return values

