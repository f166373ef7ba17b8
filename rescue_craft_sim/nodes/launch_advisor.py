"""``launch_advisor`` node: the go / no-go launch advisory.

Wraps :class:`rescue_craft_sim.advisory.LaunchAdvisor` (its :class:`MotionWindow` of FPSO
CoG motion, ``fpso/odom`` + ``fpso/accel``) and the shared publication policy
:class:`rescue_craft_sim.stages.AdvisoryPublication`, the very objects the replay harness
runs. Periodically (``period_s``), on a sea-state change and on request (``~/predict``,
std_srvs/Trigger) the Monte-Carlo prediction runs in a worker process, so motion callbacks
keep flowing; the staleness timer (``check_period_s``) polls it. The advisory is a
DiagnosticStatus on ``advisory`` (``qos.advisory_qos()``: reliable, transient-local, depth 1,
2 s deadline and liveliness lease), re-published at
1 Hz with its age (a heartbeat), and, with the input counters, in a DiagnosticArray on
``/diagnostics``.

Fail safe (ARCHITECTURE.md, docs/ros_interface.md): STALE as soon as the newest valid
motion sample is older than ``stale_after_s`` (checked every ``check_period_s``, both
read-only and bounded so that STALE comes within 2 s; by ROS time and, so that a stopped
/clock cannot freeze an advisory, by the steady clock too); after an outage, STALE until a
prediction on the fresh data completes; a prediction that finishes after its data went
stale is not published; NaN, implausible, far-future and out-of-order samples are
rejected and counted by the core; more than one publisher on a motion topic is an input
fault (STALE, WARN on /diagnostics); an orderly shutdown publishes STALE last.
"""
from __future__ import annotations

import dataclasses
import multiprocessing
import os
import signal
import sys
import threading
import time
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Callable, Dict, Optional, Sequence, Set

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.node import Node
from std_srvs.srv import Trigger

from ..advisory import Advisory, AdvisorSettings, LaunchAdvisor, load_advisor_settings
from ..config_io import from_mapping
from ..fpso_motion import load_fpso_geometry
from ..parameters import DESIGNS
from ..plausibility import MotionBounds, load_motion_bounds
from ..stages import FRESH_REASON, AdvisoryPublication
from . import conversions, qos
from .motion_input import FpsoMotionInput
from .runtime import (ParamSpec, ValidatedParameters, boolean, one_of, run_node,
                      specs_from_schema, status_name)
from .sea_parameters import SEA_PARAMETER_NAMES, SEA_PARAMETERS, launch_side_parameter, sea_from_parameters
from .sim_progress import SimProgressReporter

NAME = 'launch_advisor'
PUBLISHER_CHECK_PERIOD_S = 1.0   # how often the motion topics' publishers are counted

SETTINGS_PARAMETERS = specs_from_schema(AdvisorSettings, load_advisor_settings(), 'config/advisor.yaml')
SETTINGS_NAMES = tuple(spec.name for spec in SETTINGS_PARAMETERS)
# plausibility bounds: read-only (a wider bound at run time would weaken the fail-safe)
BOUNDS_PARAMETERS = tuple(dataclasses.replace(spec, read_only=True) for spec in specs_from_schema(
    MotionBounds, load_motion_bounds(), 'config/plausibility.yaml'))
BOUNDS_NAMES = tuple(spec.name for spec in BOUNDS_PARAMETERS)
PARAMETERS = SETTINGS_PARAMETERS + BOUNDS_PARAMETERS + SEA_PARAMETERS + (
    ParamSpec('design', 'conventional', 'davit design predicted: conventional | concept', one_of(DESIGNS)),
    ParamSpec('sea_state_input', 'topic', 'topic: follow the sea_state topic (a wave radar, or '
              'fpso_motion), the parameters until it speaks; parameters: the parameters only',
              one_of(('topic', 'parameters'))),
    ParamSpec('predict_on_sea_state_change', True, 'predict at once when the sea state changes', boolean),
    launch_side_parameter(),
)


WORKER_NICENESS = 10  # the ensemble yields the CPU to the motion chain (real-time first)


def _die_with_parent() -> None:
    """Linux: the kernel kills this worker when the node process ends, however it ends."""
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def warm_up_worker() -> int:
    """In the worker, before the first prediction: tie its life to the node's, lower its
    priority, load the core and the compiled kernels. Returns the worker's pid."""
    _die_with_parent()
    try:
        os.nice(WORKER_NICENESS)
    except OSError:
        pass
    from .. import launch  # noqa: F401
    return os.getpid()


def predict_in_worker(advisor: LaunchAdvisor, now_s: float) -> Advisory:
    """Runs in the worker process: the prediction of ``advisor`` (a snapshot) at ``now_s``."""
    return advisor.predict(now_s)


class PredictionWorker:
    """One worker process: the Monte-Carlo ensemble runs there, so it never holds this
    node's GIL and motion callbacks keep flowing (a thread would starve them for seconds).
    'spawn': the worker starts clean, without this process's DDS threads. The worker's pid
    comes from its own warm-up call (no private pool attributes)."""

    def __init__(self) -> None:
        self._pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context('spawn'))
        self._pid: Future = self._pool.submit(warm_up_worker)  # import the core and the kernels now

    def submit(self, fn: Callable[..., Any], *args: Any) -> Future:
        """Run ``fn(*args)`` in the worker (a prediction, a window search)."""
        return self._pool.submit(fn, *args)

    def kill(self) -> None:
        """End the worker at once (it holds no state worth keeping) and let the pool tidy up
        (left running, its thread trips over closed pipes at exit), never waiting long."""
        if self._pid.done() and not self._pid.cancelled() and self._pid.exception() is None:
            try:
                os.kill(self._pid.result(), signal.SIGKILL)
            except ProcessLookupError:
                pass
        closer = threading.Thread(target=self._pool.shutdown, kwargs={'wait': True, 'cancel_futures': True},
                                  daemon=True)
        closer.start()
        closer.join(timeout=2.0)


class LaunchAdvisorNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._closing = False
        self._topic_sea: Any = None
        self._last_valid_steady: Optional[float] = None
        self._publication = AdvisoryPublication(clock=time.monotonic)
        self._worker = PredictionWorker()
        self._running: Dict[Future, int] = {}        # prediction in flight -> its generation
        self._again = False
        self._predict_timer: Any = None
        self._check_timer: Any = None
        self._publishers_checked = -float('inf')
        self.predictions = 0
        self.last_prediction_wall_s = float('nan')
        self._cog_z_m = load_fpso_geometry().cog_z_m
        self._pub_advisory = self.create_publisher(DiagnosticStatus, 'advisory', qos.advisory_qos())
        self._pub_diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
        self.publisher_counts: Dict[str, int] = {}
        self._last_level: Optional[str] = None
        self._advisor: LaunchAdvisor   # made by _apply, at start-up
        self.params = ValidatedParameters(self, PARAMETERS, self._apply, self._validate)
        self.progress = SimProgressReporter(self)
        self._motion = FpsoMotionInput(self, self._cog_z_m, self._on_motion, progress=self.progress,
                                       launch_side=self.params['launch_side'])
        self.create_subscription(DiagnosticStatus, 'sea_state', self._on_sea_state, qos.LATCHED)
        self.create_service(Trigger, '~/predict', self._on_predict_request)
        self._check()

    # parameters ----------------------------------------------------------------------
    def _make_advisor(self, values: Dict[str, Any]) -> LaunchAdvisor:
        advisor = LaunchAdvisor(self._settings_of(values), self._sea_of(values), values['design'],
                                bounds=self._bounds_of(values))
        _ = advisor.launch_config  # load the launch model once, here, not per prediction
        return advisor

    @staticmethod
    def _settings_of(values: Dict[str, Any]) -> AdvisorSettings:
        return from_mapping(AdvisorSettings, {k: values[k] for k in SETTINGS_NAMES}, 'launch_advisor parameters')

    @staticmethod
    def _bounds_of(values: Dict[str, Any]) -> MotionBounds:
        return from_mapping(MotionBounds, {k: values[k] for k in BOUNDS_NAMES}, 'launch_advisor parameters')

    def _sea_of(self, values: Dict[str, Any]) -> Any:
        use_topic = values['sea_state_input'] == 'topic' and self._topic_sea is not None
        return self._topic_sea if use_topic else sea_from_parameters(values)

    def _validate(self, values: Dict[str, Any], changed: Set[str]) -> None:
        """add_on_set_parameters_callback: the whole candidate set, through the schema."""
        self._settings_of(values)
        self._bounds_of(values)
        sea_from_parameters(values)

    def _apply(self, values: Dict[str, Any], changed: Set[str]) -> None:
        """add_post_set_parameters_callback (and once at start-up): the side effects."""
        starting = len(changed) == len(values)
        self._publication.invalidate()
        if starting or 'design' in changed:
            if not starting:
                self.get_logger().info('design changed: the motion window starts again')
            self._advisor = self._make_advisor(values)
        else:
            self._advisor.settings = self._settings_of(values)
            self._advisor.set_sea_state(self._sea_of(values))
        if 'period_s' in changed:
            if self._predict_timer is not None:
                self.destroy_timer(self._predict_timer)
            self._predict_timer = self.create_timer(values['period_s'], self.request_prediction)
        if 'check_period_s' in changed:   # read-only: at start-up only
            self._check_timer = self.create_timer(values['check_period_s'], self._check)
        if not starting and changed & (set(SEA_PARAMETER_NAMES) | {'design', 'n_runs', 'source'}):
            self.request_prediction()

    @property
    def advisor(self) -> LaunchAdvisor:
        return self._advisor

    # inputs -------------------------------------------------------------------------
    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_motion(self, t_s: float, displacement: Any, velocity: Any, acceleration: Any) -> None:
        now_ns = self.get_clock().now().nanoseconds
        # no clock to compare with before the first /clock message (sim time at 0)
        if self._advisor.add_motion(t_s, displacement, velocity, acceleration,
                                    now_s=now_ns * 1e-9 if now_ns > 0 else None):
            self._last_valid_steady = time.monotonic()

    def _on_sea_state(self, msg: DiagnosticStatus) -> None:
        try:
            sea, _seed = conversions.status_to_sea_state(msg)
        except ValueError as error:
            self.get_logger().warning(f'sea_state ignored: {error}')
            return
        if sea == self._topic_sea:
            return
        self._topic_sea = sea
        if self.params['sea_state_input'] != 'topic':
            return
        self._advisor.set_sea_state(sea)
        self._publication.invalidate()
        self.get_logger().info(f'sea state from the sea_state topic: {sea.name} (Hs {sea.hs_m} m)')
        if self.params['predict_on_sea_state_change']:
            self.request_prediction()

    def _on_predict_request(self, _request: Any, response: Any) -> Any:
        started = self.request_prediction()
        stale = self._advisor.check_stale(self._staleness_time_s())
        response.success = started or stale is None
        response.message = ('prediction started' if started else
                            'a prediction is running: another follows it' if stale is None else
                            f'no prediction: {stale.reason}')
        return response

    def _check_publishers(self) -> None:
        """More than one publisher on a motion topic: an input fault (STALE, WARN)."""
        if time.monotonic() - self._publishers_checked < PUBLISHER_CHECK_PERIOD_S:
            return
        self._publishers_checked = time.monotonic()
        publishers = self._motion.publishers()
        self.publisher_counts = {topic: len(nodes) for topic, nodes in publishers.items()}
        crowded = [(topic, nodes) for topic, nodes in publishers.items() if len(nodes) > 1]
        fault = None if not crowded else (
            f'{len(crowded[0][1])} publishers on {crowded[0][0]} ({", ".join(sorted(crowded[0][1]))}): '
            'the FPSO motion source is ambiguous')
        if fault != self._advisor.motion.input_fault:
            if fault is not None:
                self.get_logger().warning(f'input fault: {fault}')
            else:
                self.get_logger().info('input fault cleared: one publisher per motion topic')
            self._advisor.motion.input_fault = fault

    # staleness -----------------------------------------------------------------------
    def _staleness_time_s(self) -> float:
        """ROS now, or later if the steady clock says more time passed since the last valid
        sample (a stopped /clock must not hold an advisory fresh)."""
        now_s = self._now_s()
        last = self._advisor.last_valid_stamp_s
        if last is not None and self._last_valid_steady is not None:
            now_s = max(now_s, last + (time.monotonic() - self._last_valid_steady))
        return now_s

    def _check(self) -> None:
        """The check timer: input faults, staleness, finished predictions, the heartbeat."""
        self._check_publishers()
        advisor = self._advisor
        ros_now = self._now_s()
        result = self._publication.check(
            advisor.check_stale(self._staleness_time_s()),
            lambda: Advisory('STALE', FRESH_REASON, advisor.placeholder_values(ros_now), ros_now))
        for advisory in result.publish:
            self._send(advisory)
        if result.predict:
            self.request_prediction()
        self._poll_predictions()
        beat = self._publication.heartbeat(self._now_s())
        if beat is not None:
            self._send(beat)

    # prediction ----------------------------------------------------------------------
    def request_prediction(self) -> bool:
        """Start a prediction in the worker process (or queue one after the running one)."""
        if self._closing:
            return False
        if self._running:
            self._again = True
            return False
        self._again = False
        now_s = self._staleness_time_s()
        if self._advisor.check_stale(now_s) is not None:
            return False  # nothing fresh to predict from; the fresh transition asks again
        snapshot = self._advisor.snapshot()
        try:
            future = self._worker.submit(predict_in_worker, snapshot, now_s)
        except BrokenProcessPool:
            self._worker = PredictionWorker()
            future = self._worker.submit(predict_in_worker, snapshot, now_s)
        self._running[future] = self._publication.generation
        return True

    def _poll_predictions(self) -> None:
        """Publish what finished (in the executor's thread, never the pool's)."""
        for future, generation in list(self._running.items()):
            if not future.done():
                continue
            del self._running[future]
            if future.cancelled():
                continue
            error = future.exception()
            if error is not None:  # fail safe: say so, never keep a silent GO
                self.get_logger().error(f'prediction crashed: {type(error).__name__}: {error}')
                crashed = Advisory('NO-GO', f'NO-GO: prediction crashed ({type(error).__name__}: {error})',
                                   {'error': str(error), 'level': 'NO-GO'}, self._now_s())
                if isinstance(error, BrokenProcessPool):
                    self._worker = PredictionWorker()
                if self._publication.offer(crashed, new_prediction=True):
                    self._send(crashed)
                continue
            advisory = future.result()
            self.predictions += 1
            self.last_prediction_wall_s = advisory.wall_time_s
            stale = self._advisor.check_stale(self._staleness_time_s())
            chosen = self._publication.prediction_done(advisory, generation, stale)
            if chosen is advisory:
                self._advisor.last_advisory = advisory
            if chosen is not None:
                self._send(chosen)
        if self._again and not self._running:
            self.request_prediction()

    # outputs -------------------------------------------------------------------------
    def _send(self, advisory: Advisory) -> None:
        """Publish an advisory the publication policy passed, and /diagnostics with it."""
        previous = self._last_level
        self._pub_advisory.publish(conversions.advisory_to_status(advisory, status_name(self),
                                                                  advisory.values.get('design', '')))
        self._publish_diagnostics(advisory)
        self._last_level = advisory.level
        if advisory.level != previous:
            self.get_logger().info(f'advisory {advisory.level}: {advisory.reason}')

    def _publish_diagnostics(self, advisory: Advisory) -> None:
        a = self._advisor
        window = a.motion
        counters: Dict[str, Any] = {
            'samples_accepted': window.accepted, 'rejected_non_finite': window.rejected['non_finite'],
            'rejected_out_of_order': window.rejected['out_of_order'],
            'rejected_future_stamp': window.rejected['future_stamp'],
            'rejected_implausible': window.rejected['implausible'],
            'window_restarts': window.window_restarts, 'window_s': window.window_s,
            'unpaired_messages': self._motion.unpaired, 'predictions': self.predictions,
            'last_prediction_wall_s': self.last_prediction_wall_s,
            'rejected_parameter_changes': self.params.rejected_count,
            'heartbeats': self._publication.heartbeats,
            'sea_state': a.sea.name, 'design': a.design}
        for topic, count in self.publisher_counts.items():
            counters[f'publishers {topic}'] = count
        rejected = sum(window.rejected.values())
        if window.input_fault is not None:
            inputs_level, message = 'WARN', f'input fault: {window.input_fault}'
        else:
            inputs_level = 'STALE' if advisory.level == 'STALE' else ('WARN' if rejected else 'OK')
            message = 'FPSO motion input counters'
        inputs = conversions.diagnostic_status(f'{status_name(self)}/inputs', inputs_level, message, counters)
        status = conversions.advisory_to_status(advisory, status_name(self), advisory.values.get('design', ''))
        self._pub_diagnostics.publish(conversions.diagnostic_array(max(self._now_s(), 0.0), [status, inputs]))

    def close(self) -> None:
        """Orderly shutdown: publish STALE (a bridge must not keep showing the last GO), then
        stop the prediction worker at once."""
        self._closing = True
        if self.context.ok():
            now_s = self._now_s()
            advisory = self._publication.shutdown(self._advisor.placeholder_values(now_s), now_s)
            try:
                self._send(advisory)
            except Exception as error:  # noqa: BLE001 - shutting down: say it, do not mask the exit
                self.get_logger().warning(f'STALE on shutdown not published: {error}')
        self._worker.kill()


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(LaunchAdvisorNode, args, signals_after_close=True)


if __name__ == '__main__':
    sys.exit(main())
