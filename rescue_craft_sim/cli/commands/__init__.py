"""Subcommands of the ``rescue-craft-sim`` command line (see :mod:`rescue_craft_sim.cli`)."""
