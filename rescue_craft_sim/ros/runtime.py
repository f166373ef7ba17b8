"""What every node shares: start-up from ``--ros-args``, clean shutdown, validated parameters.

- :func:`run_node` initialises rclpy with the process arguments (params files, remaps,
  ``use_sim_time``), spins, and ends with exit status 0 on Ctrl-C / SIGINT / SIGTERM, without a
  traceback. A bad parameter at start-up exits with status 2 and one line naming it.
- :class:`ValidatedParameters` declares the node's parameters and checks every change in
  ``add_on_set_parameters_callback``: a bad value is rejected with a reason that names the
  parameter, and the node keeps its last good value (the core object is only rebuilt from
  a value set that passed every check).
"""
from __future__ import annotations

import difflib
import math
import os
import signal
import sys
import time
from dataclasses import dataclass
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Set, Tuple

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from rescue_craft_sim.settings.config_io import (ParameterError, check_setting, parameters_for_node, read_ros_params,
                         ros_parameter_value, schema)
from rescue_craft_sim.supervisor.graph import end_with_parent

Check = Callable[[Any], Optional[str]]


class StartupError(RuntimeError):
    """A node cannot start (bad parameter, missing file); the message names the cause."""


# ----------------------------------------------------------------------------- checks

def finite_number(value: Any) -> Optional[str]:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f'must be a number, got {value!r}'
    if not math.isfinite(float(value)):
        return f'must be finite, got {value}'
    return None


def at_least(low: float) -> Check:
    def check(value: Any) -> Optional[str]:
        return finite_number(value) or (None if float(value) >= low else f'= {value} must be >= {low}')
    return check


def greater_than(low: float) -> Check:
    def check(value: Any) -> Optional[str]:
        return finite_number(value) or (None if float(value) > low else f'= {value} must be > {low}')
    return check


def in_range(low: float, high: float) -> Check:
    def check(value: Any) -> Optional[str]:
        bad = finite_number(value)
        if bad:
            return bad
        return None if low <= float(value) <= high else f'= {value} must be in [{low}, {high}]'
    return check


def integer_at_least(low: int) -> Check:
    def check(value: Any) -> Optional[str]:
        if isinstance(value, bool) or not isinstance(value, int):
            return f'must be an integer, got {value!r}'
        return None if value >= low else f'= {value} must be >= {low}'
    return check


def integer_in(low: int, high: int) -> Check:
    def check(value: Any) -> Optional[str]:
        if isinstance(value, bool) or not isinstance(value, int):
            return f'must be an integer, got {value!r}'
        return None if low <= value <= high else f'= {value} must be an integer in [{low}, {high}]'
    return check


def one_of(choices: Sequence[str]) -> Check:
    def check(value: Any) -> Optional[str]:
        return None if value in choices else f'= {value!r} is not one of {list(choices)}'
    return check


def any_string(value: Any) -> Optional[str]:
    return None if isinstance(value, str) else f'must be a string, got {value!r}'


def boolean(value: Any) -> Optional[str]:
    return None if isinstance(value, bool) else f'must be true or false, got {value!r}'


# ----------------------------------------------------------------------------- parameters

ROS_OWNED = ('use_sim_time', 'start_type_description_service')   # rclpy declares these itself (booleans)


def read_only_reason(name: str) -> str:
    """Why a run-time set of the read-only parameter ``name`` is rejected."""
    return f'{name} is a safety setting: read-only at run time'


@dataclass(frozen=True)
class ParamSpec:
    """One node parameter: name, default (its type is the parameter's type), unit/meaning,
    check; ``minimum``/``maximum``: the range the descriptor shows (the check enforces it).

    ``read_only``: a safety setting, taken at start-up only (loosening it at run time would
    weaken a fail-safe): its bounds are checked at start-up like any other's, and
    :class:`ValidatedParameters` rejects every run-time set of it with
    :func:`read_only_reason`, the node running on. The descriptor then carries the range and
    "read-only at run time" as text, not as rclpy's ``read_only`` / range fields: rclpy would
    reject first with its own reason, one that does not say why."""

    name: str
    default: Any
    description: str
    check: Optional[Check] = None
    read_only: bool = False
    minimum: Optional[float] = None
    maximum: Optional[float] = None

    def coerce(self, value: Any) -> Any:
        """Params files write ``3`` for ``3.0``: accept an integer for a float parameter; and
        a shell strips the quotes of ``-p sea_state:='5'``: accept 5 for a text parameter."""
        if isinstance(self.default, float) and isinstance(value, int) and not isinstance(value, bool):
            return float(value)
        if isinstance(self.default, str) and isinstance(value, int) and not isinstance(value, bool):
            return str(value)
        return value

    def problem(self, value: Any) -> Optional[str]:
        # the default's type first (bool before int: a bool is an int), then the spec's own check
        for kind, typed in ((float, finite_number), (bool, boolean), (int, integer_at_least(-sys.maxsize)),
                            (str, any_string)):
            if isinstance(self.default, kind):
                bad = typed(value)
                if bad:
                    return bad
                break
        return self.check(value) if self.check else None

    def descriptor(self) -> ParameterDescriptor:
        descriptor = ParameterDescriptor(description=self.description, dynamic_typing=True)
        if self.read_only:
            bounds = ('' if self.minimum is None and self.maximum is None else
                      f'; range [{"-inf" if self.minimum is None else self.minimum}, '
                      f'{"inf" if self.maximum is None else self.maximum}]')
            descriptor.additional_constraints = f'safety setting: read-only at run time{bounds}'
        elif self.minimum is not None or self.maximum is not None:
            low = -sys.float_info.max if self.minimum is None else float(self.minimum)
            high = sys.float_info.max if self.maximum is None else float(self.maximum)
            if isinstance(self.default, float):
                descriptor.floating_point_range = [FloatingPointRange(from_value=low, to_value=high, step=0.0)]
            elif isinstance(self.default, int) and not isinstance(self.default, bool):
                descriptor.integer_range = [IntegerRange(from_value=int(max(low, -2**63)),
                                                         to_value=int(min(high, 2**63 - 1)), step=0)]
        return descriptor


def specs_from_schema(cls: type, base: Any, source: str) -> Tuple[ParamSpec, ...]:
    """One ParamSpec per setting of dataclass ``cls`` (config_io schema), defaults from
    ``base``: the checks, ranges, read-only flags and descriptions are the schema's own."""
    specs = []
    for item in schema(cls):
        def check(value: Any, name: str = item.name) -> Optional[str]:
            try:
                check_setting(cls, name, value, source)
            except ParameterError as error:
                return f'rejected: {error}'
            return None
        specs.append(ParamSpec(item.name, getattr(base, item.name), f'{item.description} ({source})', check,
                               item.read_only, item.minimum, item.maximum))
    return tuple(specs)


def _check_params_files(argv: Sequence[str]) -> None:
    """Before rclpy starts: every params file read as rcl reads it (not found, a folder, not
    UTF-8, not the params-file shape, YAML anchors ...), and rclpy's own parameters typed
    as rclpy declares them, in files and ``-p``: each fault one line naming it (rcl would
    fail with an error of its own and rclpy with a traceback)."""
    for source, sections in _ros_arguments(argv):
        for params in sections.values():
            for name in ROS_OWNED:   # rclpy's Node() would end with a traceback before any check of ours
                if name in params and not isinstance(params[name], bool):
                    raise StartupError(f'{source}: parameter {name} must be true or false, got {params[name]!r}')


Sections = Dict[Optional[str], Dict[str, Any]]
"""Node name or pattern (None: a ``-p`` without one) -> {parameter name: value}."""


def _ros_arguments(args: Sequence[str]) -> List[Tuple[str, Sections]]:
    """(source, sections) of each params file (its sections, :func:`read_ros_params`) and
    each ``-p [node:]name:=value`` (one section) of the ``--ros-args`` in ``args``, values
    typed as rcl types them; a malformed file or value is a :class:`StartupError`."""
    found: List[Tuple[str, Sections]] = []
    in_ros = False
    items = list(args)
    k = 0
    while k < len(items):
        arg = items[k]
        if arg == '--ros-args':
            in_ros = True
        elif arg == '--':
            in_ros = False
        elif in_ros and arg == '--params-file' and k + 1 < len(items):
            path = items[k + 1]
            k += 1
            try:
                sections: Sections = {pattern: params for pattern, params in read_ros_params(path).items()}
            except ParameterError as error:
                raise StartupError(str(error)) from error
            found.append((path, sections))
        elif in_ros and arg in ('-p', '--param') and k + 1 < len(items):
            assignment = items[k + 1]
            k += 1
            name, sep, text = assignment.partition(':=')
            if sep:
                node, colon, short = name.rpartition(':')
                # quoted when it holds a line break or another control character: an error stays one line
                source = f'-p {assignment if assignment.isprintable() else repr(assignment)}'
                try:
                    value = ros_parameter_value(text)
                except ParameterError as error:
                    raise StartupError(f'{source}: {error}') from error
                found.append((source, {node if colon else None: {short if colon else name: value}}))
        k += 1
    return found


# the node process's arguments (run_node sets them; a node made in a test reads sys.argv)
_PROCESS_ARGS: Optional[List[str]] = None


def ros_argument_parameters(args: Sequence[str], node_name: str,
                            fqn: Optional[str] = None) -> List[Tuple[str, Dict[str, Any]]]:
    """(source, {name: value}) of every params file and ``-p`` of the ``--ros-args`` in
    ``args`` that applies to ``node_name`` (fully qualified name ``fqn``, default
    ``/node_name``), in order; a missing or malformed file, or one whose sections all name
    other nodes, is a :class:`StartupError` naming it."""
    fqn = fqn or '/' + node_name
    found: List[Tuple[str, Dict[str, Any]]] = []
    for source, sections in _ros_arguments(args):
        if source.startswith('-p '):
            ((node, params),) = sections.items()
            if node is None or node in (node_name, '/' + node_name, fqn):
                found.append((source, params))
            continue
        try:
            found.append((source, parameters_for_node({k: v for k, v in sections.items() if k}, fqn, source)))
        except ParameterError as error:
            raise StartupError(str(error)) from error
    return found


class ParameterRejected(StartupError):
    """A start-up parameter a node refuses: where it came from (``source``: a file or
    ``-p ...``), its ``name``, and ``detail`` ("parameter n_runs = 0 must be >= 1")."""

    def __init__(self, source: str, name: str, detail: str) -> None:
        super().__init__(f'{source}: {detail}')
        self.source = source
        self.name = name
        self.detail = detail


def check_node_arguments(specs: Mapping[str, ParamSpec], args: Sequence[str], node_name: str,
                         fqn: Optional[str] = None) -> None:
    """Every params file and ``-p`` in ``args`` for this node checked against its ``specs``
    (what the node does at start-up, and ``rescue-craft-sim graph`` before it starts any
    process): an unknown key, a wrong type or a value out of range is a
    :class:`ParameterRejected` naming the file (or ``-p``) and the key."""
    for source, params in ros_argument_parameters(args, node_name, fqn):
        for name, raw in params.items():
            if name in ROS_OWNED or name.startswith('qos_overrides.'):
                continue
            spec = specs.get(name)
            if spec is None:
                close = difflib.get_close_matches(name, list(specs), n=1)
                hint = f' (did you mean {close[0]!r}?)' if close else ''
                raise ParameterRejected(source, name, f'unknown parameter {name!r} for {node_name}{hint}')
            reason = spec.problem(spec.coerce(raw))
            if reason:
                raise ParameterRejected(source, name, f'parameter {name} {reason}')


class ValidatedParameters:
    """Declares ``specs`` on ``node`` and keeps ``values`` = the last set that passed.

    At start-up every params file and ``-p`` given to this node is checked first: an
    unknown key (a typo), a wrong type or a value out of range is a :class:`StartupError`
    naming the file (or ``-p``) and the key. At run time ``add_on_set_parameters_callback``
    checks a change (types, ranges, then ``validate(candidate, changed)``, which raises
    ``ValueError`` to reject it: the node keeps its last good values) and
    ``add_post_set_parameters_callback`` applies it (``apply(values, changed)``: the side
    effects). Without ``validate``, ``apply`` runs in the check (it must then raise before
    changing anything). Both run once at start-up with every name in ``changed``.
    """

    def __init__(self, node: Node, specs: Iterable[ParamSpec],
                 apply: Callable[[Dict[str, Any], Set[str]], None],
                 validate: Optional[Callable[[Dict[str, Any], Set[str]], None]] = None) -> None:
        self._node = node
        self._specs = {spec.name: spec for spec in specs}
        self._apply = apply
        self._validate = validate
        self._pending: Optional[Tuple[Dict[str, Any], Set[str]]] = None
        self.rejected_count = 0
        self._check_arguments(node.get_name())
        values = {}
        for spec in self._specs.values():
            value = node.declare_parameter(spec.name, spec.default, spec.descriptor()).value
            values[spec.name] = spec.coerce(value)
        for name, value in values.items():
            reason = self._specs[name].problem(value)
            if reason:
                raise StartupError(f'parameter {name} {reason}')
        try:
            if self._validate is not None:
                self._validate(dict(values), set(values))
            apply(dict(values), set(values))
        except ValueError as error:
            raise StartupError(f'parameters rejected: {error}') from error
        self.values: Dict[str, Any] = values
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._on_post_set)

    def _check_arguments(self, node_name: str) -> None:
        args = _PROCESS_ARGS if _PROCESS_ARGS is not None else sys.argv
        check_node_arguments(self._specs, args, node_name, self._node.get_fully_qualified_name())

    def __getitem__(self, name: str) -> Any:
        return self.values[name]

    def _on_set(self, parameters: List[Parameter]) -> SetParametersResult:
        candidate = dict(self.values)
        changed = set()
        for parameter in parameters:
            spec = self._specs.get(parameter.name)
            if spec is None:  # use_sim_time and other rclpy-owned parameters
                continue
            value = spec.coerce(parameter.value)
            if spec.read_only and not _same(value, candidate[parameter.name]):
                return self._reject(read_only_reason(parameter.name))
            reason = spec.problem(value)
            if reason:
                return self._reject(f'parameter {parameter.name} {reason}')
            if value != candidate[parameter.name]:
                candidate[parameter.name] = value
                changed.add(parameter.name)
        if not changed:
            return SetParametersResult(successful=True)
        try:
            if self._validate is not None:
                self._validate(candidate, changed)
            else:
                self._apply(candidate, changed)
        except ValueError as error:
            return self._reject(f'parameters {", ".join(sorted(changed))} rejected: {error}')
        self._pending = (candidate, changed)
        return SetParametersResult(successful=True)

    def _on_post_set(self, _parameters: List[Parameter]) -> None:
        if self._pending is None:
            return
        candidate, changed = self._pending
        self._pending = None
        self.values = candidate
        if self._validate is not None:
            self._apply(candidate, changed)
        self._node.get_logger().info(
            'parameters changed: ' + ', '.join(f'{name}={candidate[name]!r}' for name in sorted(changed)))

    def _reject(self, reason: str) -> SetParametersResult:
        self.rejected_count += 1
        self._node.get_logger().warning(reason + ' (keeping the last good value)')
        return SetParametersResult(successful=False, reason=reason)


def _same(value: Any, current: Any) -> bool:
    """``value`` is ``current`` again (a set that changes nothing; True is not 1)."""
    return type(value) is type(current) and value == current


# ----------------------------------------------------------------------------- running

class SteppedEventsExecutor:
    """rclpy's experimental EventsExecutor, spun by ``spin_once`` steps.

    In rclpy 7.1.6 here, ``EventsExecutor.spin()`` runs no timer callback at all and does
    not return after ``rclpy.shutdown()`` (so fpso_motion, a timer-driven node, published
    nothing and ignored SIGINT), while ``spin_once`` runs timers, subscriptions and
    services normally (``scripts/events_executor_repro.py``: 0 vs ~390 callbacks of a
    200 Hz timer in 2 s). Stepping it keeps its lower per-message cost and makes the node's
    timers and Ctrl-C work: the loop ends when rclpy's signal handler shuts the context
    down (the step's timeout bounds how long that takes)."""

    STEP_S = 0.1

    def __init__(self) -> None:
        self._executor = EventsExecutor()
        self._context = rclpy.get_default_context()

    def add_node(self, node: Node) -> Any:
        return self._executor.add_node(node)

    def remove_node(self, node: Node) -> None:
        self._executor.remove_node(node)

    def spin(self) -> None:
        while self._context.ok():
            self._executor.spin_once(timeout_sec=self.STEP_S)

    def spin_once(self, timeout_sec: Optional[float] = None) -> None:
        self._executor.spin_once(timeout_sec=timeout_sec)

    def shutdown(self, timeout_sec: Optional[float] = None) -> Any:
        return self._executor.shutdown(timeout_sec)


def events_executor_selected() -> bool:
    """``RESCUE_CRAFT_SIM_EXECUTOR=events`` asks for the EventsExecutor."""
    return os.environ.get('RESCUE_CRAFT_SIM_EXECUTOR', 'single') == 'events'


def default_executor() -> Any:
    """The SingleThreadedExecutor; ``RESCUE_CRAFT_SIM_EXECUTOR=events`` picks rclpy's
    experimental EventsExecutor instead, stepped (:class:`SteppedEventsExecutor`: its own
    ``spin()`` runs no timers in rclpy 7.1.6). Not the default: it saves ~0.5 ms per round
    trip (docs/ros_interface.md) and is experimental upstream."""
    if events_executor_selected():
        try:
            return SteppedEventsExecutor()
        except ImportError:
            pass
    return SingleThreadedExecutor()


def steady_timer(node: Node, period_s: float, callback: Callable[[], Any]) -> Any:
    """A timer of ``node`` on the steady clock: it fires every ``period_s`` s of wall time
    whatever /clock does (a timer on the node's clock under ``use_sim_time`` stops when
    /clock stops or repeats one value)."""
    return node.create_timer(period_s, callback, clock=Clock(clock_type=ClockType.STEADY_TIME))


_SIGNALLED = False
"""Set by this module's signal handlers: a shutdown by signal is under way."""

SIGNAL_POLL_S = 0.2
"""The spin loop looks at ``_SIGNALLED`` at least this often (s of steady time)."""


def _note_signal(_signum: int, _frame: Any) -> None:
    """SIGINT / SIGTERM: only note it. The spin loop ends at its next step, a safe point.
    (Raising KeyboardInterrupt here, at whatever bytecode the main thread is at, once
    interrupted rclpy's Task.__init__ mid-way; the half-made Task's __del__ then printed an
    "Exception ignored" traceback on Ctrl-C.)"""
    global _SIGNALLED
    _SIGNALLED = True


def _spin(executor: Any) -> None:
    """``executor.spin()`` that a signal ends between two callbacks: each step waits at most
    SIGNAL_POLL_S, then the loop looks at the signal flag and the context. An executor
    stand-in without ``spin_once`` (graph_driver's) runs its own loop, which ends when
    rclpy's handler shuts the context down."""
    step = getattr(executor, 'spin_once', None)
    if step is None:
        executor.spin()
        return
    while not _SIGNALLED and rclpy.ok():
        step(timeout_sec=SIGNAL_POLL_S)


def run_node(make_node: Callable[[], Node], args: Optional[Sequence[str]] = None,
             executor_factory: Callable[[], Any] = default_executor,
             signals_after_close: bool = False) -> int:
    """Initialise rclpy with ``args`` (default ``sys.argv``), spin ``make_node()`` until
    Ctrl-C, SIGINT or SIGTERM, shut down cleanly. Returns the process exit status.

    ``signals_after_close``: SIGINT / SIGTERM end the spin in Python, so the node's
    ``close()`` still has a live context to publish a last message (the advisor's STALE);
    rclpy's own handlers would shut the context down first. A Python signal handler runs
    only when the executor's wait returns, so a steady-clock timer wakes it every 0.2 s: a
    timer on ROS time would not (under ``use_sim_time`` with /clock gone, e.g. the graph's
    driver stopped first, the node would wait until the supervisor's SIGKILL). Either way
    the handlers only note the signal and the spin loop ends at a safe point (:func:`_spin`)."""
    global _PROCESS_ARGS
    argv = list(sys.argv if args is None else args)
    _PROCESS_ARGS = argv
    node = None
    executor = None
    status = 0
    try:
        signal.signal(signal.SIGINT, _note_signal)  # undo ros/nodes/__init__'s start-up handler
        # The EventsExecutor is shut down with its context alive: rclpy's handlers shut the
        # context down under a running spin_once, and the events executor then at times never
        # returned (the supervisor's SIGKILL after 8 s: 2 of 14 test runs here).
        if signals_after_close or (executor_factory is default_executor and events_executor_selected()):
            signal.signal(signal.SIGTERM, _note_signal)
            options = SignalHandlerOptions.NO
        else:
            # rclpy's own handlers (SIGINT and SIGTERM) wake the executor's wait and shut the
            # context down; the spin then ends (or with ExternalShutdownException).
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            options = SignalHandlerOptions.ALL
        end_with_parent()   # a node of a supervisor that is killed ends too (no orphan on the domain)
        _check_params_files(argv)
        try:
            rclpy.init(args=argv, signal_handler_options=options)
        except RuntimeError as error:   # rcl refused an argument: one line, not status 0
            raise StartupError(' '.join(str(error).split())) from None
        node = make_node()
        if options == SignalHandlerOptions.NO:
            steady_timer(node, SIGNAL_POLL_S, lambda: None)
        executor = executor_factory()
        executor.add_node(node)
        _spin(executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except StartupError as error:
        print(f'{argv[0] if argv else "node"}: error: {error}', file=sys.stderr)
        status = 2
    except RuntimeError:   # after StartupError, which is one
        # A signal during rclpy's take_message surfaces as RuntimeError ("Unable to convert
        # call argument"), not as KeyboardInterrupt / ExternalShutdownException: pybind11
        # turns the Python exception raised in its argument conversion into one, or rclpy's
        # own handler has just shut the context down. Then it is the shutdown itself;
        # otherwise it is a real error.
        if rclpy.ok() and not _SIGNALLED:
            raise
    finally:
        # Ignore a second Ctrl-C while tidying up: the supervisor escalates if this hangs.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        if node is not None:
            close = getattr(node, 'close', None)
            if close is not None:
                close()
            if executor is not None:
                executor.remove_node(node)
            node.destroy_node()
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        rclpy.try_shutdown()
    return status


def status_name(node: Node) -> str:
    """A node's DiagnosticStatus name: its fully qualified name without the leading slash
    (``launch_advisor``; ``port/launch_advisor`` under ``--ros-args -r __ns:=/port``), so the
    statuses of two graphs in two namespaces on the one ``/diagnostics`` never collide."""
    return node.get_fully_qualified_name().lstrip('/')


def guarded(node: Node, what: str, callback: Callable[[Any], None],
            on_error: Optional[Callable[[str], None]] = None) -> Callable[[Any], None]:
    """``callback`` for a subscription that no message can make raise out of the executor
    (which would end the node, and under ``graph`` the whole graph): the error is logged
    naming ``what``, and ``on_error(reason)`` turns what the node shows STALE."""
    def run(message: Any) -> None:
        try:
            callback(message)
        except Exception as error:  # noqa: BLE001 - a malformed message must not end the node
            reason = f'{what}: message not usable ({type(error).__name__}: {error})'
            node.get_logger().error(reason + '; shown as STALE')
            if on_error is not None:
                on_error(reason)
    return run


# ----------------------------------------------------------------------------- a core's clock and timers

class NodeClock:
    """The :class:`rescue_craft_sim.live.clock.Clock` a node gives its core: the node's ROS
    clock (simulated under ``use_sim_time``) and ``time.monotonic``."""

    def __init__(self, node: Node) -> None:
        self._node = node

    def now_s(self) -> float:
        return self._node.get_clock().now().nanoseconds * 1e-9

    def steady_s(self) -> float:
        return time.monotonic()


def core_timers(node: Node, spec: Any, run: Callable[[Any], Any],
                before: Optional[Callable[[], None]] = None) -> Tuple[Any, ...]:
    """The ROS timers of one :class:`rescue_craft_sim.live.clock.TimerSpec`: every
    ``spec.period_s`` on the node's clock (and on the steady clock too, ``spec.steady_too``),
    each calling ``before()`` (the node's own inputs, e.g. counting publishers), then
    ``run(spec.callback())`` (the node publishes what the core returns)."""
    def fire() -> None:
        if before is not None:
            before()
        run(spec.callback())
    timers = (node.create_timer(spec.period_s, fire),)
    return timers + ((steady_timer(node, spec.period_s, fire),) if spec.steady_too else ())


class CoreTimers:
    """A node's ROS timers for its core's :class:`~rescue_craft_sim.live.clock.TimerSpec` list,
    made again only for a spec whose period changed (a parameter set asks the core again)."""

    def __init__(self, node: Node, run: Callable[[Any], Any], before: Optional[Callable[[], None]] = None) -> None:
        self._node, self._run, self._before = node, run, before
        self._sets: Dict[str, Tuple[float, Tuple[Any, ...]]] = {}   # spec name -> (period, its timers)

    def sync(self, specs: Iterable[Any]) -> None:
        for spec in specs:
            period, timers = self._sets.get(spec.name, (None, ()))
            if period == spec.period_s:
                continue
            for timer in timers:
                self._node.destroy_timer(timer)
            self._sets[spec.name] = (spec.period_s, core_timers(self._node, spec, self._run, self._before))
