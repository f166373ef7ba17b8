#!/usr/bin/env python3
"""Bridge-side example consumer of the launch advisory (a terminal view).

The console is installed as ``rescue-craft-sim-console`` (rescue_craft_sim/ros/nodes/advisory_console.py);
this file only runs it from a checkout: ``.venv/bin/python scripts/advisory_console.py [options]``.
It needs the package (its QoS profile ``qos.advisory_qos()`` and its message conversions).
It shows STALE when the advisor's liveliness is lost or the advisory's deadline is missed.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from rescue_craft_sim.ros.nodes.advisory_console import main  # noqa: E402

if __name__ == '__main__':
    sys.exit(main())
