"""``python -m rescue_craft_sim.cli``: the ``rescue-craft-sim`` command."""
import sys

from rescue_craft_sim.cli import main

sys.exit(main())
