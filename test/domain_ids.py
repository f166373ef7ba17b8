"""Which test modules talk DDS, on which ROS_DOMAIN_IDs, and so on which pytest-xdist group.

The suite runs on two xdist workers (scripts/run_tests.sh, ``--dist loadgroup``). A DDS module
(its text names a domain, starts rclpy or uses a helper that starts nodes) owns fixed
ROS_DOMAIN_IDs, written in its text (``ROS_DOMAIN_ID 120``, ``DOMAIN_ID = 173``, ``domain_id=62``,
``'--domain-id', '55'``), and some modules share one. Two DDS modules may run at the same time
only if their domains differ. A module whose text carries the markers but talks no DDS (its
examples or strings name them, as test/test_domain_ids.py's do) says so on a line of its own,
:data:`NO_DDS_LINE`; test_domain_ids holds that such a module imports neither rclpy nor a DDS
helper. By default the DDS modules are two groups, split at
:data:`GROUP_SPLIT_DOMAIN_ID`, one per worker: every module's domains lie on one side of the
split (test/test_domain_ids.py checks it), so the two groups never share a domain. Every other
module is a group of its own (its module-scoped fixtures are built once).
``RESCUE_CRAFT_SIM_TEST_DDS_GROUPS=1`` puts all DDS modules in one group, run one after another
on one worker (12 min 22 s against 7 min 38 s for two groups). Two DDS tests then run at once on
the two cores; the one that failed so at load 12 (the live timed entry's water contact 4.9 s
after the advised entry) showed a defect, not a flaky test: a window that came too late for its
own best entry was taken, and the craft entered late. launch_dynamics no longer takes one.
"""
from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Dict, Optional, Set

DDS_HELPERS = ('bag_helpers', 'trace_session', 'console_process', 'advisory_standin')
"""The test helpers (test/*.py) that start nodes or talk DDS."""
DDS_MARKERS = re.compile(r'ROS_DOMAIN_ID|--domain-id|rclpy\.init|GraphUnderTest|run_main|' + '|'.join(DDS_HELPERS))
NO_DDS_LINE = '# domain_ids: no DDS'
"""This line, alone on a line of a module, makes it no DDS module whatever its text names."""
_NO_DDS = re.compile(r'^' + re.escape(NO_DDS_LINE) + r'$', re.MULTILINE)
GROUP_SPLIT_DOMAIN_ID = 150
"""Domains below it: group 'dds-low'; from it: 'dds-high' (the two run about 400 s and 340 s)."""

_NAMED = re.compile(r'(?i)domain[\w ]{0,12}?[ =:(\'"]*((?:\d+(?:\s*(?:-|–|,|and)\s*)?)+)')
_OPTION = re.compile(r"'--domain-id',\s*'(\d+)'")
_cache: Dict[str, Optional[Set[int]]] = {}


def domain_ids(text: str) -> Set[int]:
    """Every ROS_DOMAIN_ID a module's text names (ranges ``60-79`` expanded)."""
    found: Set[int] = set()
    for match in _NAMED.finditer(text):
        numbers = match.group(1)
        for low, high in re.findall(r'(\d+)\s*[-–]\s*(\d+)', numbers):
            found |= set(range(int(low), int(high) + 1))
        found |= {int(n) for n in re.findall(r'\d+', numbers)}
    found |= {int(n) for n in _OPTION.findall(text)}
    return found


def declares_no_dds(text: str) -> bool:
    """Whether a module's text has the line :data:`NO_DDS_LINE`."""
    return _NO_DDS.search(text) is not None


def dds_domains(path: Path) -> Optional[Set[int]]:
    """The domains of a DDS module; None for a module that talks no DDS."""
    key = str(path)
    if key not in _cache:
        text = path.read_text(encoding='utf-8')
        talks = DDS_MARKERS.search(text) is not None and not declares_no_dds(text)
        _cache[key] = domain_ids(text) if talks else None
    return _cache[key]


def dds_groups() -> int:
    """How many DDS groups: ``RESCUE_CRAFT_SIM_TEST_DDS_GROUPS`` (2, the default, or 1)."""
    value = os.environ.get('RESCUE_CRAFT_SIM_TEST_DDS_GROUPS', '2')
    if value not in ('1', '2'):
        raise ValueError(f'RESCUE_CRAFT_SIM_TEST_DDS_GROUPS must be 1 or 2, got {value!r}')
    return int(value)


def xdist_group(path: Path, groups: Optional[int] = None) -> str:
    """The module's xdist group: its own, 'dds' (one DDS group), or 'dds-low' / 'dds-high'."""
    domains = dds_domains(path)
    if domains is None:
        return path.stem
    if (groups or dds_groups()) == 1:
        return 'dds'
    return 'dds-low' if domains and max(domains) < GROUP_SPLIT_DOMAIN_ID else 'dds-high'
