"""``launch_advisor`` node: the go / no-go launch advisory.

Converts messages and calls :class:`rescue_craft_sim.live.advisor.AdvisorCore`, which owns every
rule the node applies (the one the replay harness drives); the node keeps the timers, the
parameters and the worker process. Periodically (``period_s``), on a sea-state change and on request (``~/predict``,
std_srvs/Trigger) the Monte-Carlo prediction runs in a worker process, so motion callbacks
keep flowing; the staleness timer (``check_period_s``) polls it. The advisory is a
DiagnosticStatus on ``advisory`` (``qos.advisory_qos()``: reliable, transient-local, depth 1,
2 s deadline and liveliness lease), re-published at
1 Hz with its age (a heartbeat), and, with the input counters, in a DiagnosticArray on
``/diagnostics``. While the fresh data's first prediction runs, the STALE placeholder says
how far it has got in tenths of the ensemble ("prediction running: 120/200 launches", values
``prediction_runs_done``, ``prediction_runs``), read from the worker's shared memory.
With ``recovery_advisory: true`` the core's recovery advisory goes on the latched
``recovery_advisory`` topic, and with ``davits`` / ``heading_control`` its lee advice on
``lee_advice``; both are judged after the advisory in a follow-up worker of their own (nice 15).

Fail safe (ARCHITECTURE.md, docs/ros_interface.md): STALE as soon as the newest valid
motion sample is older than ``stale_after_s`` (checked every ``check_period_s``, both
read-only and bounded so that STALE comes within 2 s), judged by the core on ROS time and,
so that a stopped or frozen /clock cannot hold an advisory fresh, on the steady clock too:
the check runs on a ROS-time timer and on a steady-clock one (a timer on a stopped /clock
never fires); after an outage, STALE until a
prediction on the fresh data completes; a prediction that finishes after its data went
stale is not published; NaN, implausible, far-future and out-of-order samples are
rejected and counted by the core; more than one publisher on a motion topic is an input
fault (STALE, WARN on /diagnostics); an orderly shutdown publishes STALE last.
"""
from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass
import time
from concurrent.futures import Future, ThreadPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Dict, List, Optional, Sequence, Set, Tuple

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rclpy.node import Node
from rclpy.task import Future as RclpyFuture
from std_srvs.srv import Trigger

from rescue_craft_sim.decision.advisory import Advisory, LaunchAdvisor
from rescue_craft_sim.live.advisor import (NAME, AdvisorCore, AdvisorStep, PredictionJob, advisor_directions,
                                           advisor_lee_plan, advisor_parameters, parameter_schemas)
from rescue_craft_sim.live.follow_up import run_follow_up_job
from rescue_craft_sim.live.lee_advice import LeeJob, davits_problem, davits_text, heading_control_problem
from rescue_craft_sim.live.recovery_advisory import RecoveryJob
from rescue_craft_sim.settings import topics
from rescue_craft_sim.live.message_fields import fpso_heading_deg   # the replay harness's reader too
from rescue_craft_sim.vessel.fpso_motion import load_fpso_geometry
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.motion_input import FpsoMotionInput
from rescue_craft_sim.ros.runtime import (CoreTimers, NodeClock, ParamSpec, ValidatedParameters, any_string, run_node,
                                          specs_from_schema, status_name)
from rescue_craft_sim.ros.sea_parameters import DIRECTION_PARAMETERS, SEA_PARAMETERS, launch_side_parameter
from rescue_craft_sim.ros.sim_progress import SimProgressReporter
from rescue_craft_sim.ros.ship_sensor_messages import true_directions
from rescue_craft_sim.ros.prediction_worker import FOLLOW_UP_NICENESS, PredictionWorker, predict_in_worker

PUBLISHER_CHECK_PERIOD_S = 1.0   # how often the motion topics' publishers are counted
LEE_WORKER_NICENESS = FOLLOW_UP_NICENESS   # the lee advice and the recovery yield to the advisory's prediction



@dataclass(frozen=True)
class DavitsParamSpec(ParamSpec):
    """``davits`` takes "port,starboard" and ``[port, starboard]`` alike (a string array joined)."""

    def coerce(self, value: Any) -> Any:
        return super().coerce(davits_text(value))


LEE_CHECKS = {'davits': davits_problem, 'heading_control': heading_control_problem}
"""The lee parameters' own checks (the schema holds them as text), so that a bad value is
refused by name at start-up, at run time and by ``graph``'s preflight."""


def _with_lee_check(spec: ParamSpec) -> ParamSpec:
    check = LEE_CHECKS.get(spec.name)
    if check is None:
        return spec
    kind = DavitsParamSpec if spec.name == 'davits' else ParamSpec
    return kind(spec.name, spec.default, spec.description, check, spec.read_only, spec.minimum, spec.maximum)


RECORD_DIR_PARAMETER = ParamSpec(
    'decision_record_dir', '', 'folder of the decision records ~/write_decision_record writes (empty: '
    '$ROS_HOME/decision_records, ROS_HOME defaulting to ~/.ros)', any_string)

PARAMETERS = tuple(
    _with_lee_check(spec) for group in parameter_schemas()
    for spec in (dataclasses.replace(s, read_only=True) if group.read_only else s
                 for s in specs_from_schema(group.cls, group.base, group.source))) + (
    SEA_PARAMETERS + DIRECTION_PARAMETERS + (launch_side_parameter(), RECORD_DIR_PARAMETER))


class WorkerJobs:
    """The core's :class:`~rescue_craft_sim.live.advisor.PredictionJobs`: each prediction in
    the worker process, collected at the core's check (in the executor's thread)."""

    def __init__(self, log: Any) -> None:
        self.worker = PredictionWorker()
        self.lee_worker: Optional[PredictionWorker] = None   # made for the first follow-up job (lee, recovery)
        self._futures: Dict[int, Future] = {}     # job id -> its prediction in the worker
        self._log = log

    def submit(self, job: 'PredictionJob | LeeJob | RecoveryJob') -> None:
        if isinstance(job, (LeeJob, RecoveryJob)):
            self._submit_lee(job)
            return
        try:
            future = self.worker.submit(predict_in_worker, job.advisor, job.now_s, job.job_id)
        except BrokenProcessPool:   # the worker died (killed, out of memory): a new one
            self.worker = PredictionWorker()
            future = self.worker.submit(predict_in_worker, job.advisor, job.now_s, job.job_id)
        self._futures[job.job_id] = future

    def warm_lee_worker(self) -> None:
        """Start the lee worker now (it loads the kernels while the first prediction runs)."""
        if self.lee_worker is None:
            self.lee_worker = PredictionWorker(niceness=LEE_WORKER_NICENESS)

    def _submit_lee(self, job: 'LeeJob | RecoveryJob') -> None:
        """A follow-up job (the lee advice, the recovery) in a worker of its own, so that it
        never queues the next prediction."""
        self.warm_lee_worker()
        assert self.lee_worker is not None
        try:
            future = self.lee_worker.submit(run_follow_up_job, job)
        except BrokenProcessPool:
            self.lee_worker = PredictionWorker(niceness=LEE_WORKER_NICENESS)
            future = self.lee_worker.submit(run_follow_up_job, job)
        self._futures[job.job_id] = future

    def kill(self) -> None:
        self.worker.kill()
        if self.lee_worker is not None:
            self.lee_worker.kill()

    def finished(self) -> List[Tuple[int, Any]]:
        finished: List[Tuple[int, Any]] = []
        for job_id, future in list(self._futures.items()):
            if not future.done():
                continue
            del self._futures[job_id]
            if future.cancelled():
                continue
            error = future.exception()
            if error is not None:
                self._log.error(f'{"follow-up job" if job_id < 0 else "prediction"} crashed: '
                                f'{type(error).__name__}: {error}')
                if isinstance(error, BrokenProcessPool):
                    if job_id < 0:
                        self.lee_worker = None   # made again for the next lee job
                    else:
                        self.worker = PredictionWorker()
            finished.append((job_id, error if error is not None else future.result()))
        return finished

    def progress(self, job_id: int) -> Optional[Tuple[int, int]]:
        """Read from the worker's shared slot, so the worker never waits for it."""
        future = self._futures.get(job_id)
        if future is None or future.done():
            return None
        return self.worker.progress(job_id)


class LaunchAdvisorNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._jobs = WorkerJobs(self.get_logger())
        # the core's timers: name -> (period, its ROS timers)
        self._core_timers = CoreTimers(self, self._run, self._check_publishers)
        self._publishers_checked = -float('inf')
        self._cog_z_m = load_fpso_geometry().cog_z_m
        self._pub_advisory = self.create_publisher(DiagnosticStatus, 'advisory', qos.advisory_qos())
        self._pub_diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
        self._pub_lee = self.create_publisher(DiagnosticStatus, topics.LEE_ADVICE, qos.LATCHED)
        self._pub_recovery = self.create_publisher(DiagnosticStatus, topics.RECOVERY_ADVISORY, qos.LATCHED)
        self.publisher_counts: Dict[str, int] = {}
        self._last_level: Optional[str] = None
        self._last_lee: Optional[Tuple[str, str]] = None
        self._last_recovery: Optional[Tuple[str, str]] = None
        self._core: AdvisorCore   # made by _apply, at start-up
        self.params = ValidatedParameters(self, PARAMETERS, self._apply, self._validate)
        self.progress = SimProgressReporter(self)
        self._motion = FpsoMotionInput(self, self._cog_z_m, self._on_motion, progress=self.progress,
                                       launch_side=self.params['launch_side'])
        self.create_subscription(DiagnosticStatus, 'sea_state', self._on_sea_state, qos.LATCHED)
        self.create_subscription(QuaternionStamped, topics.FPSO_HEADING, self._on_heading, qos.SENSOR)
        self.create_subscription(Vector3Stamped, topics.WAVE_DIRECTION, self._on_wave_direction, qos.LATCHED)
        self.create_service(Trigger, '~/predict', self._on_predict_request)
        self._record_thread = ThreadPoolExecutor(max_workers=1, thread_name_prefix='decision_record')
        self.create_service(Trigger, '~/write_decision_record', self._on_write_decision_record)
        self._check_publishers()
        self._run(self._core.on_start())

    # parameters ----------------------------------------------------------------------
    def _validate(self, values: Dict[str, Any], changed: Set[str]) -> None:
        """add_on_set_parameters_callback: the whole candidate set, through the schema."""
        _advisor, _bounds, node_settings, _sea = advisor_parameters(values)
        advisor_directions(values)
        advisor_lee_plan(node_settings, values['launch_side'])

    def _apply(self, values: Dict[str, Any], changed: Set[str]) -> None:
        """add_post_set_parameters_callback (and once at start-up): the side effects."""
        settings, bounds, node_settings, sea = advisor_parameters(values)
        directions = advisor_directions(values)
        if changed == {RECORD_DIR_PARAMETER.name}:   # where records go: nothing the prediction rests on
            return
        if len(changed) == len(values):   # start-up
            self._core = AdvisorCore(settings, node_settings, sea, NodeClock(self), bounds=bounds, jobs=self._jobs,
                                     directions=directions, launch_side=values['launch_side'])
        else:
            if 'design' in changed:
                self.get_logger().info('design changed: the motion window starts again')
            self._run(self._core.on_parameters(settings, node_settings, sea, changed, directions))
        self._core_timers.sync(self._core.timers())   # made again only when their period changed
        if self._core.lee is not None or self._core.recovery is not None:
            self._jobs.warm_lee_worker()

    @property
    def advisor(self) -> LaunchAdvisor:
        return self._core.advisor

    @property
    def core(self) -> AdvisorCore:
        return self._core

    @property
    def predictions(self) -> int:
        return self._core.predictions

    # inputs -------------------------------------------------------------------------
    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_motion(self, t_s: float, displacement: Any, velocity: Any, acceleration: Any) -> None:
        self._core.on_motion(t_s, displacement, velocity, acceleration)

    def _on_sea_state(self, msg: DiagnosticStatus) -> None:
        try:
            sea, _seed = conversions.status_to_sea_state(msg)
        except ValueError as error:
            self.get_logger().warning(f'sea_state ignored: {error}')
            return
        before = self._core.advisor.sea
        self._run(self._core.on_sea_state(sea))
        if self._core.advisor.sea is not before:
            self.get_logger().info(f'sea state from the sea_state topic: {sea.name} (Hs {sea.hs_m} m)')

    def _on_heading(self, msg: QuaternionStamped) -> None:
        self._run(self._core.on_heading(fpso_heading_deg(msg)))

    def _on_wave_direction(self, msg: Vector3Stamped) -> None:
        step, refused = self._core.on_wave_direction(true_directions(msg))
        if refused is not None:   # counted on /diagnostics; never used
            self.get_logger().warning(f'{topics.WAVE_DIRECTION} refused ({refused}): {msg.vector.x}, '
                                      f'{msg.vector.y}, {msg.vector.z} deg at {msg.header.stamp.sec} s',
                                      throttle_duration_sec=10.0)
        self._run(step)

    def _on_predict_request(self, _request: Any, response: Any) -> Any:
        step, response.success, response.message = self._core.on_predict_request()
        self._run(step)
        return response

    async def _on_write_decision_record(self, _request: Any, response: Any) -> Any:
        """The decision record of the latest prediction, under the advisory now (STALE says
        STALE): success and its path, or not and why. Rendered on the record thread (the
        plot takes a second or more on a loaded machine), so the motion callbacks and the
        staleness check keep running while this request waits for it."""
        # lazy: the record's module (matplotlib) loads only when a record is asked for
        from rescue_craft_sim.studies.decision_record import write_advisor_record
        core, name = self._core, self.get_fully_qualified_name()
        job = self._record_thread.submit(   # what the record rests on, taken now
            write_advisor_record, self.params[RECORD_DIR_PARAMETER.name], core.last_prediction,
            core.publication.current, core.advisor.policy, self.params['launch_side'],
            core.advisor.launch_config.waves, f'launch_advisor node {name}', f'service {name}/write_decision_record')
        done = RclpyFuture()
        job.add_done_callback(done.set_result)
        await done   # the executor resumes this request once the thread is done
        try:
            response.success, response.message = job.result()
        except Exception as error:  # noqa: BLE001 - a record that fails must never end the advisor
            response.success, response.message = False, (f'no decision record written: '
                                                          f'{type(error).__name__}: {error}')
        if response.success:
            self.get_logger().info(f'decision record written: {response.message}')
        else:
            self.get_logger().warning(response.message)
        return response

    def _check_publishers(self) -> None:
        """More than one publisher on a motion topic: an input fault (STALE, WARN)."""
        if time.monotonic() - self._publishers_checked < PUBLISHER_CHECK_PERIOD_S:
            return
        self._publishers_checked = time.monotonic()
        publishers = self._motion.publishers()
        self.publisher_counts = {topic: len(nodes) for topic, nodes in publishers.items()}
        changed, fault = self._core.on_motion_sources(publishers, self._motion.sensor_fault)
        if changed and fault is not None:
            self.get_logger().warning(f'input fault: {fault}')
        elif changed:
            self.get_logger().info('input fault cleared: one publisher per motion topic')

    def request_prediction(self) -> bool:
        """Start a prediction in the worker process (or queue one after the running one)."""
        submitted = self._core.latest_job_id
        self._run(self._core.request_prediction())
        return self._core.latest_job_id != submitted

    def _run(self, step: AdvisorStep) -> None:
        """Publish what the core said, in order: the advisories, then the recovery advisory and
        the lee advice."""
        for sent in step.sent:
            self._send(sent.advisory)
        for status in step.recovery:
            self._pub_recovery.publish(conversions.advisory_to_status(status, f'{status_name(self)}/recovery',
                                                                      status.values.get('design', '')))
            self._last_recovery = self._log_change('recovery advisory', status, self._last_recovery)
        for status in step.lee:
            self._pub_lee.publish(conversions.advisory_to_status(status, f'{status_name(self)}/lee',
                                                                 status.values.get('davits', '')))
            self._last_lee = self._log_change('lee advice', status, self._last_lee)

    def _log_change(self, what: str, status: Advisory, last: Optional[Tuple[str, str]]) -> Tuple[str, str]:
        """Logged on change (published with each advisory)."""
        if (status.level, status.reason) != last:
            self.get_logger().info(f'{what} {status.level}: {status.reason}')
        return (status.level, status.reason)

    # outputs -------------------------------------------------------------------------
    def _send(self, advisory: Advisory) -> None:
        """Publish an advisory the core passed, and /diagnostics with it."""
        previous = self._last_level
        self._pub_advisory.publish(conversions.advisory_to_status(advisory, status_name(self),
                                                                  advisory.values.get('design', '')))
        self._publish_diagnostics(advisory)
        self._last_level = advisory.level
        if advisory.level != previous:
            self.get_logger().info(f'advisory {advisory.level}: {advisory.reason}')

    def _publish_diagnostics(self, advisory: Advisory) -> None:
        window = self._core.advisor.motion
        counters: Dict[str, Any] = self._core.counters()
        counters['unpaired_messages'] = self._motion.unpaired
        counters['rejected_parameter_changes'] = self.params.rejected_count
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
        if self.context.ok():
            try:
                self._run(self._core.on_shutdown())
            except Exception as error:  # noqa: BLE001 - shutting down: say it, do not mask the exit
                self.get_logger().warning(f'STALE on shutdown not published: {error}')
        else:
            self._core.closing = True
        self._jobs.kill()
        self._record_thread.shutdown(wait=False)


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(LaunchAdvisorNode, args, signals_after_close=True)


if __name__ == '__main__':
    sys.exit(main())
