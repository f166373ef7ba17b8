"""``launch_window`` node: the deterministic launch window (MODEL.md §11, §12.6).

Wraps :class:`rescue_craft_sim.windows.launch_window.WindowPlanner`. Holds the recent radar scans
(``wave_radar/scan``, PointCloud2: line scans, or polar scans that get the directional fit,
``fit`` parameter, told the sea's directions by the direction parameters, as
``rescue-craft-sim window --wave-dir --spreading --fit`` is) and FPSO CoG motion (``fpso/odom`` + ``fpso/accel``);
every ``period_s`` runs a window search in a worker process (the launch_advisor's pool, so
callbacks keep flowing) on a snapshot, and publishes the window on ``launch_window``
(DiagnosticStatus, latched): level OK / WARN / ERROR for a best start that is GO / CAUTION /
NO-GO, message "launch now" / "wait N s" / "no window in the next 90 s"; values
``best_start_in_s``, ``best_start_s``, ``p_exceed_best``, ``p_exceed_now``,
``predictable_s``, ``source``, ``valid_until_s``, ``candidates`` (JSON). With
``timed_entry`` (the timed water entry): "launch now, hold, enter the water in N s", plus
``best_entry_s``, ``best_entry_in_s``, ``hold_height_m`` and each candidate's ``entry_s``;
launch_dynamics (``timed_entry`` too) enters the water on the newest such window.

With ``operation: recovery`` (read-only) it is the lift window (MODEL.md §13.3) and publishes
on ``lift_window`` instead, under the same rules: "haul in now" / "haul in in N s" / "no
lift window in the next N s", the best start the best haul-in, values as above plus
``operation`` (``recovery``) and each candidate's nominal ``recontacts`` and ``snaps``
after lift-off. Radar only, no timed entry (such a parameter set is refused). Its searches run
at the launch's follow-ups' priority (``FOLLOW_UP_NICENESS``, as the advisor's recovery
advisory), below the launch window's: beside a launch window and the advisor on two cores a
lift window search took as much CPU as the advisory's prediction.

Fail safe (the advisory's contract, :class:`rescue_craft_sim.live.stages.WindowPublication`):
``launch_window`` is published with ``qos.window_qos()`` (2 s deadline, liveliness with a
2 s lease) and re-published at 1 Hz (a heartbeat, ``heartbeat_s`` and ``age_s``); STALE
(checked every ``check_period_s`` by the core's rules, on ROS time and, so that a stopped
/clock cannot hold a window, on the steady clock too) when the input stopped or holds only
NaN, when "now" is outside the predictable zone, when the window aged past its zone, its
validity or its best start, or when a search failed — never a stale "launch now"; no search
starts on stale input, an input outage drops the window and discards every search running
(STALE until a search on the fresh input completes); an orderly shutdown publishes STALE
last. Scans are validated before any work (layout and size by the decoder, contents, age
and future stamps by the planner's intake), refused ones counted on /diagnostics
(``launch_window/inputs``). The radar geometry (r_min, range, spacing) is read from the
scans themselves.

With ``wave_direction_input: topic`` the sea's directions come from ``fpso/heading`` (the gyro)
and ``wave_direction`` (true), as the advisor takes them (:class:`~rescue_craft_sim.live.window.WindowCore`):
STALE naming the one missing or old, a refused ``wave_direction`` counted
(``wave_direction_refused_<kind>``, ``heading_refused_non_finite`` on ``launch_window/inputs``),
a turn over ``direction_change_deg`` searched again on the new relative directions.

Each finished search is also reported on ``/diagnostics`` (status ``launch_window/search``:
the search's ``stamp_s``, the newest input it used, ``radar_scan_stamp_s`` and
``motion_stamp_s``, ``search_wall_s`` (the fit and the search, in the worker; ``fit_wall_s``
the fit's share), ``published``: whether it changed the window
message, sent just before, and ``discarded``: its input went stale while it ran), so the
latency from a radar scan to the window resting on it can be measured in the live graph
(scripts/bench_window.py ``--graph``) without changing the ``launch_window`` message the
replay harness reproduces.
"""
from __future__ import annotations

import sys
from concurrent.futures import CancelledError, Future
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Dict, Optional, Sequence, Tuple

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rclpy.node import Node
from sensor_msgs.msg import PointCloud2

from rescue_craft_sim.decision.advisory import stamp_text
from rescue_craft_sim.live.window import (NAME, SearchJob, SearchReport, WindowCore, WindowStep, newest_inputs,
                                          parameter_schemas, window_directions, window_parameters, window_topic)
from rescue_craft_sim.windows.launch_window import NODE_WINDOW_KEYS, WindowPlanner, plan_window
from rescue_craft_sim.ros import conversions, qos
from rescue_craft_sim.ros.prediction_worker import FOLLOW_UP_NICENESS, WORKER_NICENESS, PredictionWorker
from rescue_craft_sim.ros.motion_input import FpsoMotionInput
from rescue_craft_sim.ros.runtime import (CoreTimers, NodeClock, ValidatedParameters, run_node, specs_from_schema,
                                          status_name)
from rescue_craft_sim.ros.sea_parameters import DIRECTION_PARAMETERS, SEA_PARAMETERS, launch_side_parameter
from rescue_craft_sim.ros.sim_progress import SimProgressReporter
from rescue_craft_sim.ros.ship_sensor_messages import true_directions
from rescue_craft_sim.settings import topics
from rescue_craft_sim.live.message_fields import fpso_heading_deg   # the replay harness's reader too

WINDOW_KEYS = NODE_WINDOW_KEYS
PARAMETERS = SEA_PARAMETERS + DIRECTION_PARAMETERS + tuple(
    spec for group in parameter_schemas() for spec in specs_from_schema(group.cls, group.base, group.source)) + (
    launch_side_parameter(),)


class WorkerSearches:
    """The core's :class:`~rescue_craft_sim.live.window.SearchJobs`: each search in the
    worker process (the launch_advisor's pool, so callbacks keep flowing); a finished one
    wakes the executor (``wake``) to publish its window at once, not at the next check. The
    worker starts with :meth:`start`, at the priority of the window's operation: the lift
    window's below the launch window's (:func:`worker_niceness`)."""

    def __init__(self, wake: Any) -> None:
        self._pool: Optional[PredictionWorker] = None
        self.niceness = WORKER_NICENESS
        self._wake = wake
        self._future: Optional[Future] = None

    def start(self, niceness: int) -> None:
        """The worker process (the advisor's kind: warmed up, dies with this node)."""
        self.niceness = niceness
        self._pool = PredictionWorker(niceness=niceness)

    @property
    def pool(self) -> PredictionWorker:
        assert self._pool is not None, 'started by the node\'s first parameters, in __init__'
        return self._pool

    def kill(self) -> None:
        if self._pool is not None:
            self._pool.kill()

    def submit(self, job: SearchJob) -> None:
        try:
            self._future = self.pool.submit(plan_window, job.inputs, job.now_s)
        except BrokenProcessPool:   # the worker died (killed, out of memory): a new one
            self.start(self.niceness)
            self._future = self.pool.submit(plan_window, job.inputs, job.now_s)
        self._future.add_done_callback(self._woken)

    def _woken(self, _future: Future) -> None:
        """In the worker pool's thread: wake the executor."""
        try:
            self._wake()
        except Exception:   # noqa: BLE001 - the node is shutting down; its timers check anyway
            pass

    def result(self, job: SearchJob) -> Optional[Tuple[Any, Optional[BaseException]]]:
        future = self._future
        if future is None or not future.done():
            return None
        self._future = None
        error = CancelledError() if future.cancelled() else future.exception()
        if isinstance(error, BrokenProcessPool):
            self.start(self.niceness)
        return (None, error) if error is not None else (future.result(), None)


def worker_niceness(operation: str) -> int:
    """The search worker's niceness: the lift window is a follow-up of the launch (the recovery
    comes after it) and yields the CPU to the launch advisory and the launch window."""
    return FOLLOW_UP_NICENESS if operation == 'recovery' else WORKER_NICENESS


class LaunchWindowNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._core: Optional[WindowCore] = None
        # A finished search is checked (and its window published) at once, in the executor's
        # thread, not at the next check_period_s tick (0.25 s later on average).
        self._search_finished = self.create_guard_condition(self._check)
        self._searches = WorkerSearches(self._search_finished.trigger)
        self._core_timers = CoreTimers(self, self._run)
        self._pub_diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
        self.params = ValidatedParameters(self, PARAMETERS, self._apply, self._validate)
        # the topic by the (read-only) operation: launch_window, or lift_window for a recovery
        self._pub = self.create_publisher(DiagnosticStatus, window_topic(self.core.settings.operation),
                                          qos.window_qos())
        self.progress = SimProgressReporter(self)
        self._motion = FpsoMotionInput(self, self.core.config.fpso.cog_z_m, self._on_motion,
                                       progress=self.progress, launch_side=self.params['launch_side'])
        self.create_subscription(PointCloud2, 'wave_radar/scan', self._on_scan, qos.SENSOR)
        self.create_subscription(DiagnosticStatus, 'sea_state', self._on_sea_state, qos.LATCHED)
        # the sea's directions with wave_direction_input: topic (heard always: the setting may change)
        self.create_subscription(QuaternionStamped, topics.FPSO_HEADING, self._on_heading, qos.SENSOR)
        self.create_subscription(Vector3Stamped, topics.WAVE_DIRECTION, self._on_wave_direction, qos.LATCHED)
        self._run(self.core.on_start())

    @property
    def core(self) -> WindowCore:
        assert self._core is not None, 'made by the first _apply, in __init__'
        return self._core

    @property
    def _planner(self) -> WindowPlanner:
        return self.core.planner

    @property
    def searches(self) -> int:
        return self.core.searches

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _validate(self, values: Dict[str, Any], changed: set) -> None:
        window_parameters(values)

    def _apply(self, values: Dict[str, Any], changed: set) -> None:
        settings, sea = window_parameters(values)
        directions = window_directions(values)
        if self._core is None:
            self._searches.start(worker_niceness(settings.operation))   # operation is read-only
            self._core = WindowCore(settings, sea, NodeClock(self), jobs=self._searches, directions=directions,
                                    launch_side=values['launch_side'])
        else:
            self._run(self._core.on_parameters(settings, sea, changed, directions))
        self._core_timers.sync(self._core.timers())   # made again only when their period changed

    # inputs ---------------------------------------------------------------------
    def _on_scan(self, msg: PointCloud2) -> None:
        """A scan, line or polar, decoded (layout, size, the polar grid) and handed to the core
        (contents, bearings, age, future stamps); a refused one is counted and logged, never raised."""
        core = self.core
        stamp_ns = conversions.stamp_to_ns(msg.header.stamp)
        try:
            scan = conversions.radar_cloud_scan(msg, self.params['launch_side'])
        except conversions.ConversionError as error:
            core.on_malformed_scan(str(error))
            accepted = False
        else:
            accepted = core.on_scan(scan)
        if not accepted:
            self.get_logger().warning(f'wave_radar/scan refused: {core.planner.last_rejection}',
                                      throttle_duration_sec=5.0)
            now_ns = self.get_clock().now().nanoseconds
            if now_ns > 0:   # done with it; a stamp ahead of the clock is no progress
                stamp_ns = min(stamp_ns, now_ns)
        self.progress.note(stamp_ns)

    def _on_motion(self, t_s: float, displacement, velocity, acceleration) -> None:
        self.core.on_motion(t_s, displacement, velocity, acceleration)

    def _on_heading(self, msg: QuaternionStamped) -> None:
        self._run(self.core.on_heading(fpso_heading_deg(msg)))

    def _on_wave_direction(self, msg: Vector3Stamped) -> None:
        step, refused = self.core.on_wave_direction(true_directions(msg))
        if refused is not None:   # counted on /diagnostics (launch_window/inputs); never used
            self.get_logger().warning(f'{topics.WAVE_DIRECTION} refused ({refused})', throttle_duration_sec=10.0)
        self._run(step)

    def _on_sea_state(self, msg: DiagnosticStatus) -> None:
        try:
            sea, _seed = conversions.status_to_sea_state(msg)
        except (conversions.ConversionError, ValueError) as error:
            self.get_logger().warning(f'sea_state ignored: {error}')
            return
        self.core.on_sea_state(sea)

    # publication ------------------------------------------------------------------
    def _check(self) -> None:
        self._run(self.core.on_check())

    def _run(self, step: WindowStep) -> None:
        """Publish what the core said: each window (and the input counters with it), then
        each finished search's report."""
        for output in step.outputs:
            self._pub.publish(conversions.window_to_status(output, status_name(self)))
            self._publish_inputs()
        for report in step.reports:
            self._report_search(report)

    def _publish_inputs(self) -> None:
        """``launch_window/inputs`` on /diagnostics, with each window message (at least 1 Hz):
        the inputs accepted and refused by cause, the newest refusal, discarded searches."""
        planner = self.core.planner
        rejected = sum(planner.rejected.values())
        status = conversions.diagnostic_status(
            f'{status_name(self)}/inputs', 'WARN' if rejected else 'OK',
            f'{rejected} inputs refused, the newest: {planner.last_rejection}' if rejected
            else 'window input counters', self.core.inputs_values())
        self._pub_diagnostics.publish(conversions.diagnostic_array(max(self._now_s(), 0.0), [status]))

    def _report_search(self, report: SearchReport) -> None:
        """``launch_window/search`` on /diagnostics: what the search just finished rested on,
        and whether it changed the ``launch_window`` message (published with this report) or
        was discarded (its inputs went stale while it ran)."""
        job, error = report.job, report.error
        values: Dict[str, Any] = {key: stamp_text(value) for key, value in {'stamp_s': job.now_s,
                                                                             **job.newest}.items()}
        if 'fit_s' in report.timings:   # the radar fit's share of the search, in the worker
            values['fit_wall_s'] = report.timings['fit_s']
        values.update({'search_wall_s': report.wall_s, 'published': report.published,
                       'discarded': report.discarded, 'searches': report.searches, 'source': self.params['source']})
        status = conversions.diagnostic_status(
            f'{status_name(self)}/search', 'ERROR' if error is not None else 'OK',
            f'search failed: {type(error).__name__}' if error is not None else
            'search discarded: its input went stale' if report.discarded else 'search done', values)
        self._pub_diagnostics.publish(conversions.diagnostic_array(max(self._now_s(), 0.0), [status]))

    def close(self) -> None:
        """Orderly shutdown: publish STALE (a reader must not keep the last window), then stop
        the worker process at once (the advisor's teardown)."""
        if self.context.ok() and self._core is not None:
            try:
                self._run(self._core.on_shutdown())
            except Exception as error:  # noqa: BLE001 - shutting down: say it, do not mask the exit
                self.get_logger().warning(f'STALE on shutdown not published: {error}')
        elif self._core is not None:
            self._core.closing = True
        self._searches.kill()


__all__ = ['LaunchWindowNode', 'PARAMETERS', 'WINDOW_KEYS', 'newest_inputs', 'main']


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(LaunchWindowNode, args, signals_after_close=True)


if __name__ == '__main__':
    sys.exit(main())
