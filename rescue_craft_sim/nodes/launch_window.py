"""``launch_window`` node: the deterministic launch window (MODEL.md §11).

Wraps :class:`rescue_craft_sim.launch_window.WindowPlanner`. Holds the recent radar scans
(``wave_radar/scan``, PointCloud2) and FPSO CoG motion (``fpso/odom`` + ``fpso/accel``);
every ``period_s`` runs a window search in a worker process (the launch_advisor's pool, so
callbacks keep flowing) on a snapshot, and publishes the window on ``launch_window``
(DiagnosticStatus, latched): level OK / WARN / ERROR for a best start that is GO / CAUTION /
NO-GO, message "launch now" / "wait N s" / "no window in the next 90 s"; values
``best_start_in_s``, ``best_start_s``, ``p_exceed_best``, ``p_exceed_now``,
``predictable_s``, ``source``, ``valid_until_s``, ``candidates`` (JSON).

Fail safe: STALE (checked every ``check_period_s`` by the core's rules with the node's
clock) when the input stopped or holds only NaN, when "now" is outside the predictable
zone, when the window aged past its zone or its best start passed, or when a search failed
— never a stale "launch now". The radar geometry (r_min, range, spacing) is read from the
scans themselves.
"""
from __future__ import annotations

import dataclasses
import json
import sys
from concurrent.futures import Future
from typing import Any, Dict, Optional, Sequence

import numpy as np
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.node import Node
from rclpy.timer import Timer
from sensor_msgs.msg import PointCloud2

from ..launch_window import LaunchWindow, WindowPlanner, WindowSettings, load_window_settings, plan_window
from ..parameters import load_launch_config
from ..sea_states import SeaState
from ..wave_prediction import RadarHistoryError, load_prediction_settings
from ..wave_radar import RadarScan, RadarSettings
from . import conversions, qos
from .launch_advisor import PredictionWorker
from .motion_input import FpsoMotionInput
from .runtime import ParamSpec, ValidatedParameters, in_range, integer_at_least, one_of, run_node
from .sea_parameters import SEA_PARAMETERS, sea_from_parameters

NAME = 'launch_window'
_BASE = load_window_settings()
_PREDICTION = load_prediction_settings()
WINDOW_KEYS = ('horizon_s', 'candidate_step_s', 'ensemble_runs', 'ensemble_candidates')
PARAMETERS = SEA_PARAMETERS + (
    ParamSpec('seed', 1, 'seed of the nominal runs\' gusts', integer_at_least(0)),
    ParamSpec('design', 'conventional', 'conventional | concept', one_of(('conventional', 'concept'))),
    ParamSpec('source', 'radar', 'radar (wave_radar/scan) or motion (fpso/odom + fpso/accel)',
              one_of(('radar', 'motion'))),
    ParamSpec('sea_state_input', 'topic', 'topic: follow the latched sea_state, the parameters until '
              'it speaks; parameters: the parameters only', one_of(('topic', 'parameters'))),
    ParamSpec('period_s', 10.0, 'search period, s', in_range(0.5, 600.0)),
    ParamSpec('check_period_s', 0.5, 'staleness check period, s', in_range(0.05, 1.0)),
    ParamSpec('horizon_s', _BASE.horizon_s, 'candidate starts over the next ... s', in_range(0.0, 600.0)),
    ParamSpec('candidate_step_s', _BASE.candidate_step_s, 'candidate spacing, s', in_range(0.5, 60.0)),
    ParamSpec('ensemble_runs', _BASE.ensemble_runs, 'runs per ensemble candidate', integer_at_least(1)),
    ParamSpec('ensemble_candidates', _BASE.ensemble_candidates, 'ensembles besides now', integer_at_least(0)),
    ParamSpec('history_s', _PREDICTION.history_s, 'radar scans fitted: the last ... s (a search '
              'waits until the scans span it)', in_range(0.0, 3600.0)),
)


def window_to_status(window: Optional[LaunchWindow], stale_reason: str, now_s: float,
                     source: str) -> DiagnosticStatus:
    """The ``launch_window`` message: the window, or STALE with its reason."""
    if window is None or stale_reason:
        return conversions.diagnostic_status(NAME, 'STALE', stale_reason or 'STALE: no window',
                                             {'level': 'STALE', 'source': source, 'stamp_s': now_s})
    assert window.best_start_s is not None, 'plan_window always sets a best start'
    values = window.to_dict()
    candidates = [{'start_s': c['start_s'], 'p_exceed': c['p_exceed'], 'level': c['level']}
                  for c in values['candidates']]
    return conversions.diagnostic_status(NAME, window.level_best, window_message_now(window, now_s), {
        'level': window.level_best, 'source': window.source, 'stamp_s': window.stamp_s,
        'best_start_s': window.best_start_s, 'best_start_in_s': window.best_start_s - now_s,
        'p_exceed_best': window.p_exceed_best, 'p_exceed_now': window.p_exceed_now,
        'level_now': window.level_now, 'predictable_s': window.predictable_s,
        'valid_until_s': window.valid_until_s, 'candidates': json.dumps(candidates)}, window.design)


def window_message_now(window: LaunchWindow, now_s: float) -> str:
    from ..launch_window import window_message
    assert window.best_start_s is not None, 'plan_window always sets a best start'
    return window_message(window.best_start_s - now_s, window.level_best, window.horizon_s)


class LaunchWindowNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._planner: Optional[WindowPlanner] = None
        self._pool = PredictionWorker()   # the advisor's worker: warmed up, dies with this node
        self._pending: Optional[Future] = None
        self._error = ''
        self._published: Optional[tuple] = None
        self._timer: Optional[Timer] = None
        self._check_timer: Optional[Timer] = None
        self._topic_sea: Optional[SeaState] = None
        self._pub = self.create_publisher(DiagnosticStatus, 'launch_window', qos.LATCHED)
        self.params = ValidatedParameters(self, PARAMETERS, self._apply)
        self._config = load_launch_config(self.params['design'])
        self._motion = FpsoMotionInput(self, self._config.fpso.cog_z_m, self._on_motion)
        self.create_subscription(PointCloud2, 'wave_radar/scan', self._on_scan, qos.SENSOR)
        self.create_subscription(DiagnosticStatus, 'sea_state', self._on_sea_state, qos.LATCHED)
        self._check()

    def _active_planner(self) -> WindowPlanner:
        """The planner, set by ValidatedParameters' first ``_apply`` in ``__init__``."""
        assert self._planner is not None, 'the parameters are applied in __init__'
        return self._planner

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _apply(self, values: Dict[str, Any], changed: set) -> None:
        config = load_launch_config(values['design'])
        self._config = config
        base = self._planner
        sea = self._topic_sea if (values['sea_state_input'] == 'topic' and self._topic_sea) \
            else sea_from_parameters(values)
        settings = WindowSettings(**{**{f: getattr(_BASE, f) for f in WindowSettings.__dataclass_fields__},
                                     **{k: values[k] for k in WINDOW_KEYS}})
        prediction = dataclasses.replace(_PREDICTION, history_s=values['history_s'])
        planner = WindowPlanner(config, sea, self._now_s, values['source'], settings,
                                prediction_settings=prediction, nominal_seed=values['seed'])
        if base is not None and base.source == planner.source:   # keep the inputs held
            planner.scans, planner.motion = base.scans, base.motion
            planner.radar_settings = base.radar_settings
            planner.keeper.last_valid_input_s = base.keeper.last_valid_input_s
        self._planner = planner
        self._published = None
        if 'period_s' in changed:
            if self._timer is not None:
                self.destroy_timer(self._timer)
            self._timer = self.create_timer(values['period_s'], self._search)
        if 'check_period_s' in changed:
            if self._check_timer is not None:
                self.destroy_timer(self._check_timer)
            self._check_timer = self.create_timer(values['check_period_s'], self._check)

    # inputs ---------------------------------------------------------------------
    def _on_scan(self, msg: PointCloud2) -> None:
        try:
            stamp, ranges, elevation = conversions.cloud_to_radar_scan(msg)
        except conversions.ConversionError as error:
            self.get_logger().warning(str(error))
            return
        planner = self._active_planner()
        if ranges.size > 2 and planner.radar_settings.ranges_m.size != ranges.size \
                or ranges.size > 2 and planner.radar_settings.r_min_m != ranges[0]:
            spacing = float(ranges[1] - ranges[0])
            planner.radar_settings = RadarSettings(planner.radar_settings.scan_period_s,
                                                   float(ranges[-1]), float(ranges[0]), spacing, 0.0)
        planner.add_scan(RadarScan(stamp, ranges, elevation))
        # the scan period is not in a scan: the shortest interval between the scans held
        # (what "need N scans" counts; a dropped scan only lengthens one interval)
        stamps = np.array([s.stamp_s for s in planner.scans])
        steps = np.diff(stamps)
        steps = steps[steps > 1e-6]
        if steps.size and abs(float(np.min(steps)) - planner.radar_settings.scan_period_s) > 1e-6:
            planner.radar_settings = dataclasses.replace(planner.radar_settings,
                                                         scan_period_s=float(np.min(steps)))

    def _on_motion(self, t_s: float, displacement, velocity, acceleration) -> None:
        self._active_planner().add_motion(t_s, displacement, velocity, acceleration)

    def _on_sea_state(self, msg: DiagnosticStatus) -> None:
        try:
            sea, _seed = conversions.status_to_sea_state(msg)
        except (conversions.ConversionError, ValueError) as error:
            self.get_logger().warning(f'sea_state ignored: {error}')
            return
        self._topic_sea = sea
        if self.params['sea_state_input'] == 'topic':
            self._active_planner().sea = sea

    # search and publication -----------------------------------------------------
    def _search(self) -> None:
        if self._pending is not None and not self._pending.done():
            return
        planner = self._active_planner()
        if planner.status().stale and planner.keeper.last_valid_input_s is None:
            return
        if planner.keeper.window is None and planner.history_shortfall():
            return   # STALE with that reason (planner.status): a search could not stand on it
        self._pending = self._pool.submit(plan_window, planner.snapshot(), self._now_s())

    def _check(self) -> None:
        planner = self._active_planner()
        if self._pending is not None and self._pending.done():
            future, self._pending = self._pending, None
            error = future.exception()
            if error is None:
                planner.set_window(future.result())
                self._error = ''
            elif isinstance(error, RadarHistoryError):   # an expected state, said plainly
                planner.keeper.window = None
                self._error = f'STALE: {error}'
            else:
                planner.keeper.window = None
                self._error = f'STALE: window search failed ({type(error).__name__}: {error})'
        status = planner.status()
        reason = self._error or (status.reason if status.stale else '')
        window = planner.keeper.window
        now = self._now_s()
        message = window_to_status(window, reason, now, planner.source)
        key = (message.level, message.message)
        if key != self._published:
            self._published = key
            self._pub.publish(message)

    def close(self) -> None:
        """Stop the worker process at once (the advisor's teardown)."""
        self._pool.kill()


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(LaunchWindowNode, args)


if __name__ == '__main__':
    sys.exit(main())
