"""What /proc says of the processes a run started, by PID: resident memory, children, session
(pure: no rclpy; Linux). Used by scripts/soak.py, scripts/chaos.py and scripts/bench_window.py."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Iterator, List, Optional, Tuple


def rss_mb(pid: int) -> Optional[float]:
    """VmRSS of ``pid`` in MB (10^6 bytes), or None if it is gone."""
    try:
        for line in Path(f'/proc/{pid}/status').read_text().splitlines():
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) * 1024 / 1e6
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        return None
    return 0.0  # a zombie has no VmRSS line


def children_of(pid: int) -> List[int]:
    """Direct and indirect children of ``pid`` (from /proc/<pid>/task/*/children)."""
    found: List[int] = []
    todo = [pid]
    while todo:
        parent = todo.pop()
        for task in Path(f'/proc/{parent}/task').glob('*'):
            try:
                kids = [int(x) for x in (task / 'children').read_text().split()]
            except (FileNotFoundError, ProcessLookupError, ValueError):
                continue
            found += kids
            todo += kids
    return found


def _stats() -> Iterator[Tuple[int, str, List[str]]]:
    """(pid, command name, the fields of /proc/<pid>/stat after the name) of every process."""
    for entry in Path('/proc').iterdir():
        if not entry.name.isdigit():
            continue
        try:
            text = (entry / 'stat').read_text()
        except (FileNotFoundError, ProcessLookupError, PermissionError):
            continue
        yield int(entry.name), text[text.find('(') + 1:text.rfind(')')], text[text.rfind(')') + 2:].split()


def sessions() -> Iterator[Tuple[int, int, str]]:
    """(pid, session id, command name) of every process of this machine that is not a zombie
    (a node started with ``start_new_session`` leads a session whose id is its PID, and its
    children keep it after the node died)."""
    for pid, name, fields in _stats():
        if fields and fields[0] != 'Z':
            yield pid, int(fields[3]), name


def session_cpu_s(session_id: int) -> float:
    """CPU seconds (user + system) used so far by the live processes of session ``session_id``
    (a node started with ``start_new_session`` and its worker processes)."""
    ticks = sum(int(fields[11]) + int(fields[12])   # utime, stime (fields 14 and 15 of stat)
                for _pid, _name, fields in _stats() if len(fields) > 12 and int(fields[3]) == session_id)
    return ticks / os.sysconf('SC_CLK_TCK')
