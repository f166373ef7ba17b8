"""Which test modules talk DDS, on which ROS_DOMAIN_IDs, and so on which pytest-xdist group.

The suite runs on three xdist workers (scripts/run_tests.sh, ``--dist loadgroup``). A DDS module
(its text names a domain, starts rclpy or uses a helper that starts nodes) owns fixed
ROS_DOMAIN_IDs, written in its text (``ROS_DOMAIN_ID 120``, ``DOMAIN_ID = 173``, ``domain_id=62``,
``'--domain-id', '55'``), and some modules share one. Two DDS modules may run at the same time
only if their domains differ. A module whose text carries the markers but talks no DDS (its
examples or strings name them, as test/test_domain_ids.py's do) says so on a line of its own,
:data:`NO_DDS_LINE`; test_domain_ids holds that such a module imports neither rclpy nor a DDS
helper. By default the DDS modules are three groups (:data:`GROUP_SPLITS`), one per worker of
scripts/run_tests.sh's three: a module belongs to the group of its lowest domain, and modules of
different groups share no domain (test/test_domain_ids.py checks it for every group count), so
two groups never talk on one domain. Every other module is a group of its own (its
module-scoped fixtures are built once). Most DDS tests wait on real time (the suite used about
1.6 of the 2 cores with two workers), so a third worker shortens the run.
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
from typing import Dict, Optional, Set, Tuple

DDS_HELPERS = ('bag_helpers', 'trace_session', 'console_process', 'advisory_standin')
"""The test helpers (test/*.py) that start nodes or talk DDS."""
DDS_MARKERS = re.compile(r'ROS_DOMAIN_ID|--domain-id|rclpy\.init|GraphUnderTest|run_main|' + '|'.join(DDS_HELPERS))
NO_DDS_LINE = '# domain_ids: no DDS'
"""This line, alone on a line of a module, makes it no DDS module whatever its text names."""
_NO_DDS = re.compile(r'^' + re.escape(NO_DDS_LINE) + r'$', re.MULTILINE)
GROUP_SPLITS: Dict[int, Tuple[int, ...]] = {1: (), 2: (150,), 3: (90, 160)}
"""The lowest domain that begins each DDS group after the first, per number of groups: a module
belongs to the group its lowest domain falls in (test/test_domain_ids.py holds that modules of
different groups share no domain). Three groups ran 314, 307 and 341 s of the suite's time in a
fresh clone (two: 551 and 411 s)."""
GROUP_SPLIT_DOMAIN_ID = GROUP_SPLITS[2][0]
"""The two-group split: a new DDS module's domains lie all below it or all from it."""
DEFAULT_DDS_GROUPS = 3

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
    """How many DDS groups: ``RESCUE_CRAFT_SIM_TEST_DDS_GROUPS`` (1, 2 or 3, the default)."""
    value = os.environ.get('RESCUE_CRAFT_SIM_TEST_DDS_GROUPS', str(DEFAULT_DDS_GROUPS))
    if not value.isdigit() or int(value) not in GROUP_SPLITS:
        raise ValueError(f'RESCUE_CRAFT_SIM_TEST_DDS_GROUPS must be one of {sorted(GROUP_SPLITS)}, got {value!r}')
    return int(value)


def xdist_group(path: Path, groups: Optional[int] = None) -> str:
    """The module's xdist group: its own, or ``dds`` (one DDS group), ``dds-K-of-N``."""
    domains = dds_domains(path)
    if domains is None:
        return path.stem
    count = groups or dds_groups()
    if count == 1:
        return 'dds'
    index = sum(min(domains, default=0) >= split for split in GROUP_SPLITS[count])
    return f'dds-{index + 1}-of-{count}'
