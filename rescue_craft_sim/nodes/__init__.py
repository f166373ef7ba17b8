"""rclpy nodes: thin wrappers over the pure core (the only rclpy users in the package).

One module per node (``fpso_motion``, ``launch_dynamics``, ``limit_monitor``,
``launch_advisor``, ``wave_radar``, ``launch_window``; ``graph_driver`` runs a ``rescue-craft-sim graph`` session), plus
:mod:`.conversions` (the one place messages meet the core), :mod:`.qos`, :mod:`.runtime`
(start-up, shutdown, validated parameters) and :mod:`.testing` (graph tests and benchmarks).
Topics, types, QoS, frames, units, services and parameters: docs/ros_interface.md.
"""

import os as _os
import signal as _signal
import sys as _sys

from ..node_names import NODE_PROCESSES as _ENTRY_POINTS


def _started_as_node() -> bool:
    """True in a node process (console script or ``python -m rescue_craft_sim.nodes.<node>``)."""
    script = _os.path.basename(_sys.argv[0]) if _sys.argv else ''
    if script in _ENTRY_POINTS:
        return True
    argv = getattr(_sys, 'orig_argv', [])
    return any(arg in (f'rescue_craft_sim.nodes.{name}' for name in _ENTRY_POINTS) for arg in argv)


def _exit_quietly(_signum, _frame) -> None:
    _os._exit(0)


if _started_as_node():
    # Ctrl-C or SIGTERM while the node is still importing (seconds on a loaded machine):
    # nothing to clean up yet, so leave at once with status 0 instead of a traceback.
    # runtime.run_node hands the signals to rclpy before it creates anything.
    _signal.signal(_signal.SIGINT, _exit_quietly)
    _signal.signal(_signal.SIGTERM, _exit_quietly)
