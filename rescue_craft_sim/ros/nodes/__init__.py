"""The node executables: one module per node, wiring only, each ``main`` a console script.

``fpso_motion``, ``launch_dynamics``, ``limit_monitor``, ``launch_advisor``, ``wave_radar``,
``launch_window``, ``bag_recorder``, ``bridge_display``, ``mru_adapter``, ``bridge_alerts``,
``ship_sensors``; ``graph_driver``
runs a ``rescue-craft-sim graph`` session and ``advisory_console`` is the bridge-side example
consumer. What they share (message conversions, QoS, parameters, the spin loop, the
prediction worker) is in :mod:`rescue_craft_sim.ros`; no executable imports another.
Topics, types, QoS, frames, units, services and parameters: docs/ros_interface.md.
"""

import os as _os
import signal as _signal
import sys as _sys

from rescue_craft_sim.settings.node_names import NODE_PROCESSES as _ENTRY_POINTS


def _started_as_node() -> bool:
    """True in a node process (console script or ``python -m rescue_craft_sim.ros.nodes.<node>``)."""
    script = _os.path.basename(_sys.argv[0]) if _sys.argv else ''
    if script in _ENTRY_POINTS:
        return True
    argv = getattr(_sys, 'orig_argv', [])
    return any(arg in (f'rescue_craft_sim.ros.nodes.{name}' for name in _ENTRY_POINTS) for arg in argv)


def _exit_quietly(_signum, _frame) -> None:
    _os._exit(0)


if _started_as_node():
    # Ctrl-C or SIGTERM while the node is still importing (seconds on a loaded machine):
    # nothing to clean up yet, so leave at once with status 0 instead of a traceback.
    # runtime.run_node hands the signals to rclpy before it creates anything.
    _signal.signal(_signal.SIGINT, _exit_quietly)
    _signal.signal(_signal.SIGTERM, _exit_quietly)
