"""``launch_window`` node: the deterministic launch window (MODEL.md §11).

Wraps :class:`rescue_craft_sim.launch_window.WindowPlanner`. Holds the recent radar scans
(``wave_radar/scan``, PointCloud2) and FPSO CoG motion (``fpso/odom`` + ``fpso/accel``);
every ``period_s`` runs a window search in a worker process (the launch_advisor's pool, so
callbacks keep flowing) on a snapshot, and publishes the window on ``launch_window``
(DiagnosticStatus, latched): level OK / WARN / ERROR for a best start that is GO / CAUTION /
NO-GO, message "launch now" / "wait N s" / "no window in the next 90 s"; values
``best_start_in_s``, ``best_start_s``, ``p_exceed_best``, ``p_exceed_now``,
``predictable_s``, ``source``, ``valid_until_s``, ``candidates`` (JSON). With
``timed_entry`` (the timed water entry): "launch now, hold, enter the water in N s", plus
``best_entry_s``, ``best_entry_in_s``, ``hold_height_m`` and each candidate's ``entry_s``;
launch_dynamics (``timed_entry`` too) enters the water on the newest such window.

Fail safe: STALE (checked every ``check_period_s`` by the core's rules with the node's
clock) when the input stopped or holds only NaN, when "now" is outside the predictable
zone, when the window aged past its zone or its best start passed, or when a search failed
— never a stale "launch now". The radar geometry (r_min, range, spacing) is read from the
scans themselves.
"""
from __future__ import annotations

import sys
from concurrent.futures import Future
from typing import Any, Dict, Optional, Sequence

from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.node import Node
from rclpy.timer import Timer
from sensor_msgs.msg import PointCloud2

from ..launch_window import NODE_WINDOW_KEYS, WindowPlanner, load_window_settings, node_planner, plan_window
from ..parameters import load_launch_config
from ..sea_states import SeaState
from ..stages import WindowPublication
from ..wave_prediction import load_prediction_settings
from ..wave_radar import RadarScan
from . import conversions, qos
from .launch_advisor import PredictionWorker
from .motion_input import FpsoMotionInput
from .runtime import (ParamSpec, ValidatedParameters, boolean, in_range, integer_at_least, one_of, run_node,
                      status_name)
from .sea_parameters import SEA_PARAMETERS, launch_side_parameter, sea_from_parameters
from .sim_progress import SimProgressReporter

NAME = 'launch_window'
_BASE = load_window_settings()
_PREDICTION = load_prediction_settings()
WINDOW_KEYS = NODE_WINDOW_KEYS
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
    ParamSpec('timed_entry', _BASE.timed_entry, 'timed water entry (MODEL.md §11 option): the winch starts now, '
              'the candidates are water-entry times after a hold; publishes best_entry_s', boolean),
    ParamSpec('history_s', _PREDICTION.history_s, 'radar scans fitted: the last ... s (a search '
              'waits until the scans span it)', in_range(0.0, 3600.0)),
    launch_side_parameter(),
)


class LaunchWindowNode(Node):
    def __init__(self) -> None:
        super().__init__(NAME)
        self._planner: Optional[WindowPlanner] = None
        self._pool = PredictionWorker()   # the advisor's worker: warmed up, dies with this node
        self._pending: Optional[Future] = None
        self._publication: Optional[WindowPublication] = None
        self._timer: Optional[Timer] = None
        self._check_timer: Optional[Timer] = None
        self._topic_sea: Optional[SeaState] = None
        self._pub = self.create_publisher(DiagnosticStatus, 'launch_window', qos.LATCHED)
        self.params = ValidatedParameters(self, PARAMETERS, self._apply)
        self._config = load_launch_config(self.params['design'])
        self.progress = SimProgressReporter(self)
        self._motion = FpsoMotionInput(self, self._config.fpso.cog_z_m, self._on_motion,
                                       progress=self.progress, launch_side=self.params['launch_side'])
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
        planner = node_planner(config, sea, self._now_s, values['source'], values['seed'],
                               values, values['history_s'])
        if base is not None and base.source == planner.source:   # keep the inputs held
            planner.scans, planner.motion = base.scans, base.motion
            planner.radar_settings = base.radar_settings
            planner.keeper.last_valid_input_s = base.keeper.last_valid_input_s
        self._planner = planner
        if self._publication is None:
            self._publication = WindowPublication(planner)
        else:
            self._publication.reset(planner)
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
            stamp, ranges, elevation = conversions.cloud_to_radar_scan(msg, self.params['launch_side'])
        except conversions.ConversionError as error:
            self.get_logger().warning(str(error))
            return
        self._active_planner().adopt_scan(RadarScan(stamp, ranges, elevation))
        self.progress.note(int(round(stamp * 1e9)))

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

    # search and publication (the rules: stages.WindowPublication, shared with the harness)
    def _search(self) -> None:
        if self._pending is not None and not self._pending.done():
            return
        assert self._publication is not None, 'set by the first _apply, in __init__'
        if not self._publication.wants_search():
            return
        self._pending = self._pool.submit(plan_window, self._active_planner().snapshot(), self._now_s())

    def _check(self) -> None:
        if self._pending is not None and self._pending.done():
            future, self._pending = self._pending, None
            error = future.exception()
            assert self._publication is not None, 'set by the first _apply, in __init__'
            self._publication.search_done(None if error is not None else future.result(), error)
        assert self._publication is not None, 'set by the first _apply, in __init__'
        output = self._publication.check(self._now_s())
        if output is not None:
            self._pub.publish(conversions.window_to_status(output, status_name(self)))

    def close(self) -> None:
        """Stop the worker process at once (the advisor's teardown)."""
        self._pool.kill()


def main(args: Optional[Sequence[str]] = None) -> int:
    return run_node(LaunchWindowNode, args)


if __name__ == '__main__':
    sys.exit(main())
