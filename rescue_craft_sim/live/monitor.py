"""The ``limit_monitor`` node's core: every rule the node applies, with time injected.

:class:`MonitorCore` owns a :class:`~rescue_craft_sim.decision.limits.LimitMonitor` and its
phase handling and summary (:class:`~rescue_craft_sim.live.stages.LimitReport`), and applies
around them:

- the ``acceleration_source`` routing: ``accel`` judges ``craft/accel`` (kinematic, no
  gravity), ``imu`` judges ``craft/imu`` (specific force: a real craft IMU); the other input
  is ignored; an IMU sample without an estimate is counted ``no_estimate``;
- the node's parameters (:class:`MonitorNodeSettings`): a new design or limits file makes a
  new monitor (one that does not load is refused before anything changes, with the launch
  phase carried over);
- the summary on ``limit_status`` every ``1 / publish_rate_hz`` (:meth:`MonitorCore.timers`),
  stamped with the ROS time of the injected clock.
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, List, Mapping, Optional, Sequence, Set, Tuple

from rescue_craft_sim.craft.parameters import DESIGNS
from rescue_craft_sim.decision.limits import LimitMonitor, LimitPolicy, load_limit_policy
from rescue_craft_sim.live.clock import Clock, ParameterSchema, TimerSpec
from rescue_craft_sim.live.stages import LimitReport, LimitSummary
from rescue_craft_sim.settings.config_io import (choice, config_dir, from_mapping, num, params_file_parameters,
                                                 text)

NAME = 'limit_monitor'
ACCELERATION_SOURCES = ('accel', 'imu')


@dataclass(frozen=True)
class MonitorNodeSettings:
    """The limit_monitor node's parameters (config/nodes/limit_monitor.yaml)."""

    design: str = choice('conventional', DESIGNS, 'davit design whose criteria apply')
    acceleration_source: str = choice('accel', ACCELERATION_SOURCES, 'accel: craft/accel (kinematic); imu: '
                                      'craft/imu (specific force, e.g. a real craft IMU)')
    limits_file: str = text('limits.yaml', 'limit policy, relative to config/ or absolute')
    publish_rate_hz: float = num(2.0, 'Hz', 'status publication rate', lo=0.01, hi=100.0)


NODE_SETTINGS_NAMES = tuple(f.name for f in fields(MonitorNodeSettings))


def parameter_schemas() -> Tuple[ParameterSchema, ...]:
    return (ParameterSchema(MonitorNodeSettings, MonitorNodeSettings(), f'config/nodes/{NAME}.yaml'),)


def monitor_parameters(values: Mapping[str, Any]) -> MonitorNodeSettings:
    return from_mapping(MonitorNodeSettings, {k: values[k] for k in NODE_SETTINGS_NAMES}, f'{NAME} parameters')


def load_monitor_node_settings(path: Optional[Path | str] = None) -> MonitorNodeSettings:
    """What the node runs with from its params file (default config/nodes/limit_monitor.yaml)."""
    path = Path(path) if path is not None else config_dir() / 'nodes' / f'{NAME}.yaml'
    values = params_file_parameters(path, NAME) if path.exists() else {}
    return from_mapping(MonitorNodeSettings, {k: v for k, v in values.items() if k in NODE_SETTINGS_NAMES},
                        str(path), partial=True, base=MonitorNodeSettings())


def prepare_monitor(settings: MonitorNodeSettings, policy: Optional[LimitPolicy] = None) -> LimitMonitor:
    """The monitor of ``settings``' design and limits file (``policy``: one given instead);
    a file that does not load raises (the node refuses the parameter change)."""
    if policy is None:
        path = Path(settings.limits_file)
        policy = load_limit_policy(path if path.is_absolute() else config_dir() / path)
    return LimitMonitor(policy, settings.design)


class MonitorCore:
    """The limit_monitor's rules (module doc) on an injected :class:`Clock`."""

    def __init__(self, settings: MonitorNodeSettings, clock: Clock, monitor: Optional[LimitMonitor] = None) -> None:
        self.settings = settings
        self.clock = clock
        self.report = LimitReport(monitor if monitor is not None else prepare_monitor(settings), settings.design,
                                  settings.acceleration_source)

    @property
    def monitor(self) -> LimitMonitor:
        monitor: LimitMonitor = self.report.monitor
        return monitor

    def timers(self) -> List[TimerSpec]:
        return [TimerSpec('publish', 1.0 / self.settings.publish_rate_hz, self.on_publish)]

    # -------------------------------------------------------------------- events
    def on_parameters(self, settings: MonitorNodeSettings, changed: Set[str],
                      prepared: Optional[LimitMonitor] = None) -> None:
        """A parameter set that passed every check (``prepared``: the monitor made while
        checking a new design or limits file)."""
        if changed & {'design', 'limits_file'}:
            self.report.replace_monitor(prepared if prepared is not None else prepare_monitor(settings),
                                        settings.design)
        self.report.acceleration_source = settings.acceleration_source
        self.settings = settings

    def uses(self, source: str) -> bool:
        return self.report.acceleration_source == source

    def on_accel(self, t_s: float, accel_y_m_s2: float, accel_z_m_s2: float) -> bool:
        """``craft/accel``: judged with ``acceleration_source: accel`` (True), else ignored."""
        if not self.uses('accel'):
            return False
        self.monitor.update_acceleration(t_s, accel_y_m_s2, accel_z_m_s2)
        return True

    def on_imu(self, t_s: float, orientation_xyzw: Sequence[float], specific_force_xyz: Sequence[float]) -> bool:
        """``craft/imu``: judged with ``acceleration_source: imu`` (True), else ignored."""
        if not self.uses('imu'):
            return False
        self.monitor.update_imu(t_s, orientation_xyzw, specific_force_xyz)
        return True

    def on_imu_without_estimate(self) -> bool:
        """An IMU sample flagged "no estimate": counted (True) when the IMU is the source."""
        if not self.uses('imu'):
            return False
        self.monitor.rejected['no_estimate'] += 1
        return True

    def on_tension(self, t_s: float, tension_n: float) -> None:
        self.monitor.update_tension(t_s, tension_n)

    def on_phase(self, phase: str) -> Optional[str]:
        """``launch/phase``; the reason it is ignored (an unknown phase), else None."""
        try:
            self.report.set_phase(phase)
        except ValueError as error:
            return str(error)
        return None

    def on_reset(self) -> None:
        """``~/reset``: the peaks cleared."""
        self.monitor.reset()

    def on_publish(self) -> LimitSummary:
        """The publish timer: the summary at ROS time now."""
        return self.report.summary(self.clock.now_s())
