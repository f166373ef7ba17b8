"""The bridge console (``rescue-craft-sim-console``) as a child process of a DDS test: its
output lines with their arrival time (test_advisory_console.py, test_reader_faults.py)."""
from __future__ import annotations

import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import List, Tuple

from rescue_craft_sim.ros.testing import GraphUnderTest


def console_command() -> List[str]:
    script = Path(sys.executable).parent / 'rescue-craft-sim-console'  # the installed console script
    if script.is_file():
        return [str(script)]
    return [sys.executable, '-m', 'rescue_craft_sim.ros.nodes.advisory_console']


class Console:
    """The console as a child process; its output lines with their arrival time."""

    def __init__(self, graph: GraphUnderTest) -> None:
        self.lines: List[Tuple[float, str]] = []
        self.process = graph.supervisor.start(
            'console', console_command() + ['--no-colour', '--domain-id', str(graph.domain_id)],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for raw in self.process.popen.stdout:
            self.lines.append((time.monotonic(), raw.decode(errors='replace').rstrip()))

    def text(self) -> str:
        return '\n'.join(line for _, line in self.lines)

    def wait_for(self, needle: str, timeout_s: float, after: float = 0.0) -> float:
        """Arrival time of the first line after ``after`` containing ``needle``."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for at, line in list(self.lines):
                if at >= after and needle in line:
                    return at
            time.sleep(0.02)
        raise AssertionError(f'console did not show {needle!r} within {timeout_s} s:\n{self.text()}')

    def levels_after(self, after: float) -> List[str]:
        return [line.split()[2] for at, line in self.lines
                if at >= after and line.startswith('LAUNCH ADVISORY: ')]
