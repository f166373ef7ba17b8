"""The names a command line offers before any numerics load: designs, limit policies, studies.

Their one home. They live here, apart from :mod:`rescue_craft_sim.craft.parameters`,
:mod:`rescue_craft_sim.decision.limits` and
:mod:`rescue_craft_sim.studies.workability` (which re-export them), so that building the ``rescue-craft-sim``
parser, ``--help`` included, imports neither numpy nor numba (start-up).
"""
from __future__ import annotations

from typing import Dict

DESIGNS = ('conventional', 'concept')
"""The davit designs: a conventional davit and the hinged-boom concept."""

SHIPPED_POLICIES: Dict[str, str] = {'v4': 'limits.yaml', 'v3': 'limits_v3.yaml'}
"""Shipped limit policies by name: file in config/."""
DEFAULT_POLICY = 'v4'
POLICY_HELP = ('limit policy: a shipped name, v4 (default, config/limits.yaml) or v3 '
               '(config/limits_v3.yaml), or a policy YAML file')
"""The help text of every command's ``--limits`` option."""

STUDIES = ('baseline', 'shock_absorber', 'payout_speed', 'constant_tension', 'sensitivity',
           'sensitivity_directional')
"""The workability studies: the baseline and the appendix / sensitivity variants."""

SIDE_CHOICES = ('launch', 'both')
"""``predict --sides`` (MODEL.md §12.7): the davit on the launch side only, or on each side."""
MAX_HEADING_OFFSET_DEG = 180.0
"""The largest heading offset ``predict --heading-offsets`` and decision.lee accept (deg)."""
