"""The ``launch_advisor`` node's core: every rule the node applies, with time injected.

:class:`AdvisorCore` owns the :class:`~rescue_craft_sim.decision.advisory.LaunchAdvisor`
(its motion window) and the publication policy
(:class:`~rescue_craft_sim.live.stages.AdvisoryPublication`), and applies around them:

- the sea-state rule: with ``sea_state_input: topic`` the advisor follows the ``sea_state``
  topic (the parameters until it speaks), a changed sea state invalidates what was
  predicted and, with ``predict_on_sea_state_change``, asks for a prediction at once;
- the fresh placeholder (STALE, :data:`~rescue_craft_sim.live.stages.FRESH_REASON`) when
  data turn fresh, and the running prediction's progress in it;
- which predictions run: never on stale data, one at a time (a request while one runs
  queues one more), on parameter changes that alter the prediction;
- a crashed prediction -> NO-GO (fail safe: never a silent GO);
- STALE on stale data, an outage, a shutdown; the heartbeat;
- the motion input's faults: more than one publisher on a motion topic, or the ship
  sensors' own word on their motion (:func:`input_fault`), STALE;
- what follows each advisory, in a worker of its own (:mod:`rescue_craft_sim.live.follow_up`):
  the recovery advisory (``recovery_advisory``,
  :mod:`rescue_craft_sim.live.recovery_advisory`) and the lee advice (``davits``,
  ``heading_control``, :mod:`rescue_craft_sim.live.lee_advice`).

The core reads the time from an injected :class:`~rescue_craft_sim.live.clock.Clock` (ROS
time stamps and judges the data; steady time paces the publication and, so that a stopped
/clock cannot hold the data fresh, judges staleness too) and declares its timers
(:meth:`AdvisorCore.timers`: the check, the prediction). Each ``on_*`` call returns an
:class:`AdvisorStep`: what to publish, in order. The node runs the predictions in its
worker process (a :class:`PredictionJobs` the core submits to and collects from at each
check); the offline replay harness gives none, so each prediction runs inline, with the
same rules.

The node's parameters map onto the core's settings here (:func:`parameter_schemas`, whose
schemas make the node's ROS parameter specs, and :func:`advisor_parameters`); the node's
own settings (:class:`AdvisorNodeSettings`) and their defaults, from the node's params
file, are what the harness runs with too (:func:`load_advisor_node_settings`).
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Protocol, Sequence, Set, Tuple

from rescue_craft_sim.craft.parameters import DESIGNS, load_launch_config
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.decision.advisory import Advisory, AdvisorSettings, LaunchAdvisor, load_advisor_settings
from rescue_craft_sim.live.clock import Clock, ParameterSchema, TimerSpec, schema_names
from rescue_craft_sim.live.follow_up import FollowUpState, run_follow_up_job
from rescue_craft_sim.live.direction_input import (HEADING_STALE_AFTER_S, HEADING_STALE_RANGE_S,
                                                   WAVE_DIRECTION_STALE_AFTER_S, WAVE_DIRECTION_STALE_RANGE_S,
                                                   DirectionInput, TrueDirections, direction_change_text,
                                                   effective_waves, same_directions)
from rescue_craft_sim.live.lee_advice import (HEADING_INPUTS, LAUNCH_SIDE_ONLY, NO_HEADING_CONTROL,
                                              WAVE_DIRECTION_INPUTS, LeeAdviceState, LeeJob, LeePlan, lee_plan)
from rescue_craft_sim.live.recovery_advisory import RecoveryAdvisoryState, RecoveryJob
from rescue_craft_sim.live.sea_input import (DIRECTION_PARAMETER_NAMES, SEA_PARAMETER_NAMES, direction_overrides,
                                             sea_from_parameters)
from rescue_craft_sim.live.stages import FRESH_REASON, AdvisoryPublication, progress_placeholder, progress_shown
from rescue_craft_sim.sea.sea_states import SeaState
from rescue_craft_sim.settings.config_io import (choice, config_dir, flag, from_mapping, integer, num,
                                                 params_file_parameters, text)
from rescue_craft_sim.vessel.plausibility import MotionBounds, load_motion_bounds

NAME = 'launch_advisor'
RECOVERY_OFF_REASON = 'STALE: no recovery advisory (recovery_advisory: false)'
RECOVERY_MAX_RUNS = 100
"""The recovery advisory's ensemble at most (``recovery_max_runs``): the advisory's 400 runs are sized
to its 15 s freshness budget (config/advisor.yaml), and a recovery run costs 3.8 launch runs of CPU
(conventional; concept 3.1: scripts/bench_recovery_cost.py), so 100 recoveries cost what the
advisory's 400 launches do. At least 25 (a GO's minimum at the 10 % trigger, 95 %)."""
SEA_STATE_INPUTS = ('topic', 'parameters')
PREDICTION_PARAMETERS = frozenset({'design', 'n_runs', 'source'})
"""Parameters whose change asks for a new prediction (with the sea parameters)."""


@dataclass(frozen=True)
class AdvisorNodeSettings:
    """The launch_advisor node's own parameters (config/nodes/launch_advisor.yaml)."""

    design: str = choice('conventional', DESIGNS, 'davit design predicted')
    sea_state_input: str = choice('topic', SEA_STATE_INPUTS, 'topic: follow the sea_state topic (a wave radar, '
                                  'or fpso_motion), the parameters until it speaks; parameters: the parameters only')
    predict_on_sea_state_change: bool = flag(True, 'predict at once when the sea state changes')
    # the lee advice (MODEL.md §12.7, docs/directional_seas.md): off unless davits or heading_control ask
    davits: str = text(LAUNCH_SIDE_ONLY, 'the davits to judge after each advisory: "launch" (the launch side only: '
                       'no side advice) or sides, e.g. port,starboard (must include the launch side)')
    heading_control: str = text(NO_HEADING_CONTROL, 'none, or the reach N (deg) of the heading control: the '
                                'offsets every 15 deg within +-N are judged after each advisory')
    heading_input: str = choice('fixed', HEADING_INPUTS, "the FPSO's true heading for the heading advice: fixed "
                                '(heading_deg) or topic (fpso/heading, the gyro: ship_sensors)')
    heading_deg: float = num(0.0, 'deg', 'the true heading held with heading_input: fixed', lo=0.0, hi=360.0,
                             hi_exclusive=True)
    heading_stale_after_s: float = num(HEADING_STALE_AFTER_S, 's', 'the lee advice (and with wave_direction_input: '
                                       'topic the advisory) is STALE when fpso/heading is older (heading_input: '
                                       'topic)', lo=HEADING_STALE_RANGE_S[0], hi=HEADING_STALE_RANGE_S[1])
    wave_direction_input: str = choice('none', WAVE_DIRECTION_INPUTS, 'the wave direction the lee advice is judged '
                                       'on: none (STALE: never a GO on the default direction), parameters (the '
                                       'direction parameters: a radar, a forecast or the crew set them) or topic '
                                       '(wave_direction, true, with the heading: the advisory follows it too)')
    wave_direction_stale_after_s: float = num(WAVE_DIRECTION_STALE_AFTER_S, 's', 'the lee advice and the advisory '
                                              'are STALE when wave_direction is older (wave_direction_input: topic; '
                                              "a wave radar's directional analysis comes every minute or two: one "
                                              'missed)', lo=WAVE_DIRECTION_STALE_RANGE_S[0],
                                              hi=WAVE_DIRECTION_STALE_RANGE_S[1])
    direction_change_deg: float = num(10.0, 'deg', 'a turn: the heading or a wave direction on the topics moved '
                                      'more than this re-derives the relative directions (advisory and lee advice '
                                      'judged again); under the 15 deg heading-advice step, over gyro jitter and a '
                                      "moored unit's slow yaw", lo=1.0, hi=45.0)
    # the recovery advisory (MODEL.md §13.3, docs/recovery.md): off unless asked
    recovery_advisory: bool = flag(False, 'also judge a recovery after each advisory (the same sea, seeds and '
                                   'policy) and publish it on recovery_advisory')
    recovery_max_runs: int = integer(RECOVERY_MAX_RUNS, 'the recovery ensemble: the advisor\'s n_runs, at most '
                                     'this many (a recovery run costs ~4 launch runs: 100 cost what the '
                                     'advisory\'s 400 do, its freshness budget)', lo=25, hi=100_000)


NODE_SETTINGS_NAMES = tuple(f.name for f in fields(AdvisorNodeSettings))


def recovery_runs(n_runs: int, recovery_max_runs: int) -> int:
    """The recovery advisory's ensemble size: the advisor's ``n_runs``, at most ``recovery_max_runs``
    (its first seeds: ``predict --operation recovery --runs <this> --curtail`` judges the same)."""
    return min(int(n_runs), int(recovery_max_runs))
DIRECTION_SETTINGS_NAMES = ('heading_input', 'heading_deg', 'heading_stale_after_s', 'wave_direction_input',
                            'wave_direction_stale_after_s', 'direction_change_deg')
"""The node settings of the heading and wave-direction inputs (live.direction_input)."""
LEE_SETTINGS_NAMES = ('davits', 'heading_control') + DIRECTION_SETTINGS_NAMES
"""The node settings of the lee advice: a change judges the alternatives again, not the advisory."""


def advisor_lee_plan(node_settings: AdvisorNodeSettings, launch_side: str) -> LeePlan:
    """The lee advice's plan from the node settings (a ValueError names a bad ``davits`` or
    ``heading_control``)."""
    return lee_plan(node_settings.davits, node_settings.heading_control, launch_side)


def lee_asked(node_settings: AdvisorNodeSettings) -> bool:
    """Whether the settings ask for any lee advice (the defaults do not)."""
    return (node_settings.davits.strip() not in ('', LAUNCH_SIDE_ONLY)
            or node_settings.heading_control.strip().lower() != NO_HEADING_CONTROL)


def direction_input(node_settings: AdvisorNodeSettings) -> DirectionInput:
    """The heading and wave-direction inputs the settings name."""
    return DirectionInput(heading_input=node_settings.heading_input, heading_deg=node_settings.heading_deg,
                          heading_stale_after_s=node_settings.heading_stale_after_s,
                          wave_direction_input=node_settings.wave_direction_input,
                          wave_direction_stale_after_s=node_settings.wave_direction_stale_after_s,
                          direction_change_deg=node_settings.direction_change_deg)


def lee_state(node_settings: AdvisorNodeSettings, launch_side: str,
              directions: DirectionInput) -> Optional[LeeAdviceState]:
    """The lee advice's state, None when nothing but the launch held is asked for."""
    plan = advisor_lee_plan(node_settings, launch_side)
    if not plan.enabled:
        return None
    return LeeAdviceState(plan, directions)


SIMULATED_MOTION_NODES = ('fpso_motion',)
"""Nodes that synthesise the FPSO's motion (no MRU behind them): while only they publish it,
the ship sensors' MRU fault says nothing about the motion the advisor judges."""


def input_fault(publishers: Mapping[str, Sequence[str]], sensor_fault: Optional[str],
                simulated_nodes: Sequence[str] = SIMULATED_MOTION_NODES) -> Optional[str]:
    """The motion input's fault (None: none): more than one publisher on a motion topic (which
    one is the FPSO cannot be told), else the ship sensors' own word on their motion, unless
    every motion publisher is a simulator (``simulated_nodes``: a silent MRU beside the
    simulated FPSO is not a fault of its motion). Any other publisher (mru_adapter, a renamed
    or vendor MRU bridge) or none known yet: the fault stands (fail safe)."""
    crowded = [(topic, nodes) for topic, nodes in publishers.items() if len(nodes) > 1]
    if crowded:
        topic, nodes = crowded[0]
        return f'{len(nodes)} publishers on {topic} ({", ".join(sorted(nodes))}): the FPSO motion source is ambiguous'
    nodes = [node.rsplit('/', 1)[-1] for names in publishers.values() for node in names]
    simulated = bool(nodes) and all(node in simulated_nodes for node in nodes)
    return None if simulated else (sensor_fault or None)


def node_params_path() -> Path:
    return config_dir() / 'nodes' / f'{NAME}.yaml'


def node_parameters(path: Optional[Path | str] = None) -> Dict[str, Any]:
    """Every parameter the node's params file sets (``{}`` without the file)."""
    path = Path(path) if path is not None else node_params_path()
    return params_file_parameters(path, NAME) if path.exists() else {}


def load_advisor_node_settings(path: Optional[Path | str] = None,
                               overrides: Optional[Mapping[str, Any]] = None) -> AdvisorNodeSettings:
    """The node's own settings: the schema's defaults, the node's params file over them
    (default config/nodes/launch_advisor.yaml), then ``overrides``; all validated."""
    source = str(path if path is not None else node_params_path())
    values = {k: v for k, v in node_parameters(path).items() if k in NODE_SETTINGS_NAMES}
    settings = from_mapping(AdvisorNodeSettings, values, source, partial=True, base=AdvisorNodeSettings())
    if overrides:
        settings = from_mapping(AdvisorNodeSettings, dict(overrides), 'launch_advisor settings', partial=True,
                                base=settings)
    return settings


def parameter_schemas() -> Tuple[ParameterSchema, ...]:
    """The launch_advisor's own parameter groups (besides the sea and ``launch_side``): the
    prediction settings (config/advisor.yaml), the plausibility bounds (read-only: a wider
    bound at run time would weaken the fail-safe), the node's settings."""
    return (ParameterSchema(AdvisorSettings, load_advisor_settings(), 'config/advisor.yaml'),
            ParameterSchema(MotionBounds, load_motion_bounds(), 'config/plausibility.yaml', read_only=True),
            ParameterSchema(AdvisorNodeSettings, AdvisorNodeSettings(), f'config/nodes/{NAME}.yaml'))


def advisor_parameters(values: Mapping[str, Any]) -> Tuple[AdvisorSettings, MotionBounds, AdvisorNodeSettings,
                                                            SeaState]:
    """The node's parameter values as the core's settings: (prediction settings, motion
    bounds, node settings, the parameters' sea state), each through its schema (a bad value
    is a ParameterError naming it)."""
    where = f'{NAME} parameters'
    advisor = from_mapping(AdvisorSettings, {k: values[k] for k in schema_names(AdvisorSettings)}, where)
    bounds = from_mapping(MotionBounds, {k: values[k] for k in schema_names(MotionBounds)}, where)
    node = from_mapping(AdvisorNodeSettings, {k: values[k] for k in NODE_SETTINGS_NAMES}, where)
    return advisor, bounds, node, sea_from_parameters(values)


def advisor_directions(values: Mapping[str, Any]) -> Dict[str, Any]:
    """The direction parameters' values (MODEL.md §12) as the launch model's ``waves`` overrides,
    checked by the launch configuration's schema (a bad value is a ParameterError naming it)."""
    directions = direction_overrides(values)
    load_launch_config(values['design'], overrides=directions)
    return directions['waves']


@dataclass(frozen=True)
class Sent:
    """One advisory to publish; ``heartbeat``: the current one again, with its age."""
    advisory: Advisory
    heartbeat: bool = False


@dataclass(frozen=True)
class PredictionJob:
    """A prediction to run (in the node's worker): ``advisor`` is a snapshot, ``now_s`` the
    prediction time (ROS time), ``job_id`` what its result is handed back with."""
    job_id: int
    advisor: LaunchAdvisor
    now_s: float


class PredictionJobs(Protocol):
    """Where the core's predictions run (the node: its worker process). The core submits a
    job and, at each check, collects what finished and the latest job's progress. With the lee
    advice or the recovery advisory asked for, :class:`~rescue_craft_sim.live.lee_advice.LeeJob`
    and :class:`~rescue_craft_sim.live.recovery_advisory.RecoveryJob` too (negative ids: the
    node runs them in a worker of their own, so that they never queue a prediction)."""

    def submit(self, job: 'PredictionJob | LeeJob | RecoveryJob') -> None: ...

    def finished(self) -> Sequence[Tuple[int, Any]]:
        """(job id, Advisory / LeeAdvice or the exception it raised) of each job finished since asked."""

    def progress(self, job_id: int) -> Optional[Tuple[int, int]]:
        """(runs done, runs) of a running job, None when it says nothing (yet)."""


@dataclass
class AdvisorStep:
    """What one event makes the node publish (in order): the advisories, then the recovery
    advisory and the lee advice."""
    sent: List[Sent] = field(default_factory=list)
    lee: List[Advisory] = field(default_factory=list)
    recovery: List[Advisory] = field(default_factory=list)

    @property
    def advisories(self) -> List[Advisory]:
        return [s.advisory for s in self.sent]


class AdvisorCore:
    """The launch_advisor's rules (module doc), on an injected :class:`Clock`: ``now_s``
    (ROS time) stamps and judges the data, ``steady_s`` paces republishing and the
    heartbeat and, with ``steady_staleness``, judges staleness too (a stopped /clock cannot
    hold the data fresh). ``jobs`` runs the predictions (the node's worker); without it
    (``jobs`` None: the harness) each prediction runs at once, in the call that asks for it."""

    def __init__(self, settings: AdvisorSettings, node_settings: AdvisorNodeSettings, sea: SeaState,
                 clock: Clock, *, bounds: Any = None, steady_staleness: bool = True,
                 launch_config: Any = None, policy: Any = None,
                 simulate: Optional[Callable[..., Sequence[Any]]] = None,
                 jobs: Optional[PredictionJobs] = None, directions: Optional[Mapping[str, Any]] = None,
                 launch_side: Optional[str] = None) -> None:
        self.node_settings = node_settings
        self._directions = dict(directions) if directions else None   # the waves settings of the sea's directions
        self._parameter_directions = dict(self._directions or {})      # as the direction parameters set them
        self.direction_input = direction_input(node_settings)
        self._direction_reference: Any = None   # (heading, true directions) the relative ones were derived from
        self.clock = clock
        self.jobs = jobs
        self._parameter_sea = sea
        self._bounds = bounds
        self._advisor_steady_clock = clock.steady_s if steady_staleness else None
        self._policy = policy
        self._simulate = simulate
        self.topic_sea: Optional[SeaState] = None
        self.check_period_s: Optional[float] = None   # None: the settings'
        self.publication = AdvisoryPublication(clock=clock.steady_s)
        self.advisor = self._make_advisor(settings, node_settings.design, launch_config)
        self._running: Dict[int, int] = {}     # job id -> the generation it was started at
        self._submitted = 0
        self._again = False
        self.closing = False
        self.predictions = 0
        self.last_prediction_wall_s = float('nan')
        self.last_prediction: Optional[Advisory] = None   # the latest published one with its ensemble
        self._out: List[Sent] = []
        self._lee_out: List[Advisory] = []
        self._recovery_out: List[Advisory] = []
        self._launch_side = launch_side
        self.lee = (lee_state(node_settings, self.launch_side, self.direction_input)
                    if lee_asked(node_settings) else None)
        self.recovery = RecoveryAdvisoryState() if node_settings.recovery_advisory else None
        self._follow_up_submitted = 0

    # -------------------------------------------------------------------- set-up
    def _make_advisor(self, settings: AdvisorSettings, design: str, launch_config: Any = None) -> LaunchAdvisor:
        if launch_config is None and self._directions:   # the node's direction parameters (MODEL.md §12)
            launch_config = load_launch_config(design, overrides={'waves': dict(self._directions)})
        advisor = LaunchAdvisor(settings, self.sea, design, launch_config=launch_config, policy=self._policy,
                                simulate=self._simulate, bounds=self._bounds,
                                steady_clock=self._advisor_steady_clock)
        _ = advisor.launch_config   # load the launch model once, here, not per prediction
        return advisor

    @property
    def settings(self) -> AdvisorSettings:
        return self.advisor.settings

    @property
    def launch_side(self) -> str:
        """The side the node maps messages with (default the launch model's)."""
        return self._launch_side or self.advisor.launch_config.fpso.launch_side

    def timers(self) -> List[TimerSpec]:
        """The node's timers: the staleness check every ``check_period_s`` (on the steady
        clock too: a timer on a stopped /clock never fires) and a prediction every ``period_s``."""
        check_period_s = self.check_period_s if self.check_period_s is not None else self.settings.check_period_s
        return [TimerSpec('check', check_period_s, self.on_check, steady_too=True),
                TimerSpec('predict', self.settings.period_s, self.request_prediction)]

    @property
    def sea(self) -> SeaState:
        """The sea state predicted: the topic's (``sea_state_input: topic``, once it spoke),
        else the parameters'."""
        use_topic = self.node_settings.sea_state_input == 'topic' and self.topic_sea is not None
        return self.topic_sea if use_topic and self.topic_sea is not None else self._parameter_sea

    @property
    def latest_job_id(self) -> int:
        return self._submitted

    @property
    def running(self) -> bool:
        return bool(self._running)

    def _step(self) -> AdvisorStep:
        sent, self._out = self._out, []
        lee, self._lee_out = self._lee_out, []
        recovery, self._recovery_out = self._recovery_out, []
        return AdvisorStep(sent, lee, recovery)

    def _send(self, advisory: Advisory, heartbeat: bool = False) -> None:
        self._out.append(Sent(advisory, heartbeat))
        self._follow(advisory, heartbeat)

    def after_published(self, advisory: Advisory, heartbeat: bool = False) -> AdvisorStep:
        """What follows an advisory published without this core's publication rules (the
        offline harness's ``recorded`` schedule makes each recorded advisory again): the
        recovery advisory and the lee advice, as after one the core sent itself."""
        self._follow(advisory, heartbeat)
        return self._step()

    def _follow(self, advisory: Advisory, heartbeat: bool) -> None:
        # after the advisory, never before it: the recovery (a verdict) first, then the lee advice
        for state in self._follow_ups():
            if state.after_advisory(advisory, heartbeat, self._follow_up_inputs(state)):
                self._submit_follow_up(state, advisory)
            self._send_follow_up(state, force=True)   # with every advisory: a reader times it out like it

    # -------------------------------------------------------------------- what follows the advisory
    def _follow_ups(self) -> List[FollowUpState]:
        return [state for state in (self.recovery, self.lee) if state is not None]

    def _follow_up_inputs(self, state: FollowUpState) -> Tuple[Any, ...]:
        """What ``state``'s job depends on (its outcome for equal inputs holds for the next advisory)."""
        directions = tuple(sorted((self._directions or {}).items()))
        inputs = (self.advisor.design, directions, self.advisor.sea, self.settings.seed)
        if isinstance(state, LeeAdviceState):
            return inputs + (self.settings.n_runs, state.plan, self.launch_side)
        return inputs + (recovery_runs(self.settings.n_runs, self.node_settings.recovery_max_runs),)

    def _submit_follow_up(self, state: FollowUpState, advisory: Advisory) -> None:
        """``state``'s job for ``advisory``: in the follow-up worker (the node), or at once (the harness)."""
        self._follow_up_submitted += 1
        job_id = -self._follow_up_submitted
        job: 'LeeJob | RecoveryJob' = (LeeJob.of(job_id, self.advisor, advisory, state.plan, self.launch_side)
                                       if isinstance(state, LeeAdviceState)
                                       else RecoveryJob.of(job_id, self.advisor,
                                                           recovery_runs(self.settings.n_runs,
                                                                         self.node_settings.recovery_max_runs)))
        state.started(job.job_id, self._follow_up_inputs(state))
        if self.jobs is None:
            try:
                outcome: Any = run_follow_up_job(job)
            except Exception as error:  # noqa: BLE001 - said on the topic (STALE / NO-GO), never a silent GO
                outcome = error
            state.finished(job.job_id, outcome)
        else:
            self.jobs.submit(job)

    def _send_follow_up(self, state: FollowUpState, force: bool = False) -> None:
        status = state.changed(self.clock.now_s(), self.clock.steady_s(), force=force)
        if status is not None:
            (self._lee_out if state is self.lee else self._recovery_out).append(status)

    def _send_follow_ups(self) -> None:
        for state in self._follow_ups():
            self._send_follow_up(state)

    def _follow_up_finished(self, job_id: int, outcome: Any) -> None:
        for state in self._follow_ups():
            if job_id in state.running:
                state.finished(job_id, outcome)

    def _catch_up(self, state: FollowUpState, current: Optional[Advisory]) -> None:
        """A new follow-up state: judged at once for the current advisory, if there is a valid one."""
        if current is not None and current.level != Level.STALE and state.after_advisory(
                current, False, self._follow_up_inputs(state)):
            self._submit_follow_up(state, current)
        self._send_follow_up(state)

    def on_heading(self, heading_deg: float) -> AdvisorStep:
        """A true heading (deg) from ``fpso/heading`` (not finite: refused and counted)."""
        if self.direction_input.on_heading(heading_deg, self.clock.steady_s()):
            self._follow_directions()
        self._send_follow_ups()
        return self._step()

    def on_wave_direction(self, directions: TrueDirections) -> Tuple[AdvisorStep, Optional[str]]:
        """A ``wave_direction`` message: (step, None when taken, else the refusal's kind, counted)."""
        refused = self.direction_input.on_wave_direction(directions, self.clock.now_s(), self.clock.steady_s())
        if refused is None:
            self._follow_directions()
        self._send_follow_ups()
        return self._step(), refused

    # -------------------------------------------------------------------- following a turn
    def _effective_directions(self) -> Dict[str, Any]:
        """The direction parameters, with the topics' directions made relative to the bow once
        they were heard (``wave_direction_input: topic``)."""
        reference = self._direction_reference if self.node_settings.wave_direction_input == 'topic' else None
        return effective_waves(reference, self.launch_side, self._parameter_directions)

    def _follow_directions(self) -> None:
        """The topics' heading or wave direction moved more than ``direction_change_deg`` from
        those the relative directions in use were derived from: derive them again and, if they
        changed, the advisory predicted on the old ones no longer stands (STALE until a
        prediction on the new ones: never a GO on a relative direction no longer true)."""
        observed = self.direction_input.turned(self._direction_reference, self.clock.now_s(), self.clock.steady_s())
        if observed is None:
            return
        self._direction_reference = observed
        self._apply_directions()

    def _apply_directions(self) -> None:
        """The effective directions into the launch model; a change invalidates the advisory."""
        waves = self._effective_directions()
        before = self._directions or {}
        if same_directions(waves, before):
            return
        self._directions = waves
        self.advisor.set_launch_config(load_launch_config(self.advisor.design, overrides={'waves': dict(waves)}))
        self.publication.invalidate()
        now_s = self.clock.now_s()
        # fresh data: STALE now, a prediction on the new directions. (Coming out of a STALE, e.g.
        # the first heading heard, the next check's fresh transition predicts on them instead.)
        if self.stale(now_s) is None and not self.publication.was_stale:
            stale = Advisory(Level.STALE, f'STALE: {direction_change_text(before, waves)}; prediction running',
                             self.advisor.placeholder_values(now_s), now_s)
            if self.publication.offer(stale, force=True):
                self._send(stale)
            self._request()

    # -------------------------------------------------------------------- events
    def on_parameters(self, settings: AdvisorSettings, node_settings: AdvisorNodeSettings, sea: SeaState,
                      changed: Set[str], directions: Optional[Mapping[str, Any]] = None) -> AdvisorStep:
        """A parameter set that passed every check, ``changed`` naming what changed: a change
        that alters the prediction (:data:`PREDICTION_PARAMETERS`, the sea and direction
        parameters) asks for one; a new design or new directions start the motion window again
        (``directions``: the direction parameters' values, None: unchanged)."""
        self.publication.invalidate()
        design_changed = node_settings.design != self.node_settings.design
        lee_changed = any(getattr(node_settings, name) != getattr(self.node_settings, name)
                          for name in LEE_SETTINGS_NAMES)
        inputs_changed = any(getattr(node_settings, name) != getattr(self.node_settings, name)
                             for name in DIRECTION_SETTINGS_NAMES)
        cap_changed = node_settings.recovery_max_runs != self.node_settings.recovery_max_runs
        self.node_settings = node_settings
        if inputs_changed:   # what was heard stands; the reference is judged again under the new settings
            fresh = direction_input(node_settings)
            fresh.carry_over(self.direction_input)
            self.direction_input = fresh
            self._direction_reference = None
        if directions is not None:
            self._parameter_directions = dict(directions)
        if directions is not None or inputs_changed:
            if inputs_changed:
                self._direction_reference = self.direction_input.observed(self.clock.now_s(), self.clock.steady_s())
            effective = self._effective_directions()
            if not same_directions(effective, self._directions or {}):
                self._directions = effective
                design_changed = True
        self._parameter_sea = sea
        recovery_changed = node_settings.recovery_advisory != (self.recovery is not None) or cap_changed
        if lee_changed:
            self._new_lee_state()
        if recovery_changed:
            self._new_recovery_state()
        if design_changed:
            self.advisor = self._make_advisor(settings, node_settings.design)
        else:
            self.advisor.settings = settings
            self.advisor.set_sea_state(self.sea)
        if changed & (PREDICTION_PARAMETERS | set(SEA_PARAMETER_NAMES) | set(DIRECTION_PARAMETER_NAMES)):
            self._request()
        return self._step()

    def _new_lee_state(self) -> None:
        """New lee settings: the advice judged again for the current advisory, if there is one."""
        current = self.publication.current if self.lee is None else self.lee.advisory
        self.lee = (lee_state(self.node_settings, self.launch_side, self.direction_input)
                    if lee_asked(self.node_settings) else None)
        if self.lee is None:
            return
        self._catch_up(self.lee, current)

    def _new_recovery_state(self) -> None:
        """``recovery_advisory`` switched: on, judged for the current advisory; off, a last STALE
        (the topic is latched: it must not keep showing the last GO)."""
        current = self.publication.current if self.recovery is None else self.recovery.advisory
        if not self.node_settings.recovery_advisory:
            self.recovery = None
            now_s = self.clock.now_s()
            self._recovery_out.append(Advisory(Level.STALE, RECOVERY_OFF_REASON, {'operation': 'recovery'}, now_s))
            return
        self.recovery = RecoveryAdvisoryState()
        self._catch_up(self.recovery, current)

    def on_motion(self, t_s: float, displacement: Any, velocity: Any, acceleration: Any) -> None:
        """One FPSO CoG sample, judged against the ROS clock (none before the first /clock:
        simulated time at 0)."""
        now_s = self.clock.now_s()
        self.advisor.add_motion(t_s, displacement, velocity, acceleration, now_s=now_s if now_s > 0 else None)

    def on_sea_state(self, sea: SeaState) -> AdvisorStep:
        """A ``sea_state`` message: the sea-state rule (module doc). Only a changed one counts."""
        if sea == self.topic_sea:
            return self._step()
        self.topic_sea = sea
        if self.node_settings.sea_state_input != 'topic':
            return self._step()
        self.advisor.set_sea_state(sea)
        self.publication.invalidate()
        if self.node_settings.predict_on_sea_state_change:
            self._request()
        return self._step()

    def on_input_fault(self, fault: Optional[str]) -> None:
        """An input fault (e.g. several publishers on a motion topic: STALE) or None."""
        self.advisor.motion.input_fault = fault

    def on_motion_sources(self, publishers: Mapping[str, Sequence[str]],
                          sensor_fault: Optional[str]) -> Tuple[bool, Optional[str]]:
        """The motion topics' publishers (topic -> node names) and the ship sensors' own motion
        fault (None: none said): the input fault they make (:func:`input_fault`), and whether
        it changed."""
        fault = input_fault(publishers, sensor_fault)
        changed = fault != self.advisor.motion.input_fault
        if changed:
            self.on_input_fault(fault)
        return changed, fault

    def on_check(self) -> AdvisorStep:
        """The check timer: STALE or the fresh placeholder (and a prediction then), the
        predictions that finished, the latest one's progress, the heartbeat."""
        now_s = self.clock.now_s()
        result = self.publication.check(self.stale(now_s), lambda: self.placeholder(now_s))
        for advisory in result.publish:
            self._send(advisory)
        started = self._request() if result.predict else False
        if self.jobs is not None:
            for job_id, outcome in self.jobs.finished():
                if job_id < 0:   # a follow-up's (the lee advice, the recovery advisory)
                    self._follow_up_finished(job_id, outcome)
                elif isinstance(outcome, BaseException):
                    self._failed(job_id, outcome)
                else:
                    self._done(job_id, outcome)
            if self._again and not self._running and not started:
                self._request()
            progress = self.jobs.progress(self._submitted) if self._submitted in self._running else None
            if progress is not None:
                self._progress(*progress)
        beat = self.publication.heartbeat(now_s)
        if beat is not None:
            self._send(beat, heartbeat=True)
        self._send_follow_ups()   # a follow-up job done, an input gone old
        return self._step()

    def on_start(self) -> AdvisorStep:
        """At start-up, before any /clock: the first check (STALE: no motion yet)."""
        return self.on_check()

    def on_predict_request(self) -> Tuple[AdvisorStep, bool, str]:
        """``~/predict``: (step, success, message)."""
        started = self._request()
        stale = self.stale(self.clock.now_s())
        message = ('prediction started' if started else
                   'a prediction is running: another follows it' if stale is None else
                   f'no prediction: {stale.reason}')
        return self._step(), started or stale is None, message

    def request_prediction(self) -> AdvisorStep:
        """Ask for a prediction (the prediction timer, a parameter change): started, or queued
        after the running one, or none on stale data (the fresh transition asks again)."""
        self._request()
        return self._step()

    def on_shutdown(self) -> AdvisorStep:
        """An orderly shutdown: STALE last (a bridge must not keep showing the last GO)."""
        self.closing = True
        now_s = self.clock.now_s()
        self._send(self.publication.shutdown(self.advisor.placeholder_values(now_s), now_s))
        return self._step()

    # -------------------------------------------------------------------- the rules
    def stale(self, now_s: float) -> Optional[Advisory]:
        """The STALE advisory when the inputs the advisory rests on are not fresh, else None:
        the motion (``LaunchAdvisor.check_stale``) and, with ``wave_direction_input: topic``,
        the heading and the wave direction that give the relative direction it is predicted
        on. A silent gyro or wave source must not leave a GO standing on the last direction
        heard: the FPSO may have turned since."""
        stale = self.advisor.check_stale(now_s)
        return stale if stale is not None else self.direction_stale(now_s)

    def direction_stale(self, now_s: float) -> Optional[Advisory]:
        """With ``wave_direction_input: topic``, the STALE advisory naming the heading or wave
        direction that is missing or old (the relative direction is then not known), else None."""
        if self.node_settings.wave_direction_input != 'topic':
            return None
        reason = self.direction_input.unknown_reason(now_s, self.clock.steady_s())
        if reason is None:
            return None
        return Advisory(Level.STALE, reason, self.advisor.placeholder_values(now_s), now_s)

    def placeholder(self, now_s: float) -> Advisory:
        """What is published when data turn fresh, until that prediction is done."""
        return Advisory(Level.STALE, FRESH_REASON, self.advisor.placeholder_values(now_s), now_s)

    def _request(self) -> bool:
        """Start a prediction now if one may start (True), else queue one after the running one."""
        if self.closing:
            return False
        if self._running:
            self._again = True
            return False
        self._again = False
        now_s = self.clock.now_s()
        if self.stale(now_s) is not None:
            return False   # nothing fresh to predict from; the fresh transition asks again
        self._submitted += 1
        self._running[self._submitted] = self.publication.generation
        if self.jobs is None:
            self._done(self._submitted, self.advisor.predict(now_s))
        else:
            self.jobs.submit(PredictionJob(self._submitted, self.advisor.snapshot(), now_s))
        return True

    def _done(self, job_id: int, advisory: Advisory) -> None:
        generation = self._running.pop(job_id, None)
        if generation is None:
            return
        self.predictions += 1
        self.last_prediction_wall_s = advisory.wall_time_s
        chosen = self.publication.prediction_done(advisory, generation, self.stale(self.clock.now_s()))
        if chosen is advisory:
            self.advisor.last_advisory = advisory
            if advisory.prediction is not None:
                self.last_prediction = advisory
        if chosen is not None:
            self._send(chosen)

    def _failed(self, job_id: int, error: BaseException) -> None:
        """Fail safe: a crashed prediction says so, NO-GO, never a silent GO."""
        if self._running.pop(job_id, None) is None:
            return
        crashed = Advisory(Level.NO_GO, f'{Level.NO_GO}: prediction crashed ({type(error).__name__}: {error})',
                           {'error': str(error), 'level': Level.NO_GO}, self.clock.now_s())
        if self.publication.offer(crashed, new_prediction=True):
            self._send(crashed)

    def _progress(self, runs_done: int, runs: int) -> None:
        """While the fresh data's placeholder stands, how far the latest prediction (for the
        current inputs) has got, in tenths of the ensemble."""
        if self._running.get(self._submitted) != self.publication.generation:
            return
        shown = progress_shown(runs_done, runs)
        if shown == 0:   # nothing ended yet: the placeholder says "running" already
            return
        now_s = self.clock.now_s()
        placeholder = progress_placeholder(self.advisor.placeholder_values(now_s), now_s, shown, runs)
        if self.publication.progress(placeholder):
            self._send(placeholder)

    def counters(self) -> Dict[str, Any]:
        """The advisor's input counters for /diagnostics."""
        window = self.advisor.motion
        return {
            'samples_accepted': window.accepted, 'rejected_non_finite': window.rejected['non_finite'],
            'rejected_out_of_order': window.rejected['out_of_order'],
            'rejected_future_stamp': window.rejected['future_stamp'],
            'rejected_implausible': window.rejected['implausible'],
            'window_restarts': window.window_restarts, 'window_s': window.window_s,
            'predictions': self.predictions, 'last_prediction_wall_s': self.last_prediction_wall_s,
            'heartbeats': self.publication.heartbeats,
            'sea_state': self.advisor.sea.name, 'design': self.advisor.design,
            'heading_refused_non_finite': self.direction_input.heading_refused,
            **{f'wave_direction_refused_{kind}': count for kind, count in self.direction_input.refused.items()}}
