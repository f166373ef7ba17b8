"""The ``rescue-craft-sim`` command line: one entry point, one module per subcommand.

Each module in :mod:`rescue_craft_sim.cli.commands` provides ``NAME``, ``HELP``,
``add_arguments(parser)`` and ``run(args) -> int``. A command that runs the compiled dynamics
kernels calls :func:`~rescue_craft_sim.craft.kernel_cache.announce_compilation` itself, once its
input is checked, so that a refused input stays one line and ``--help`` never announces.
The modules are light at import — stdlib, yaml, the names of :mod:`rescue_craft_sim.settings.choices`
and other numpy-free modules — and import numpy, numba, scipy, rosbags or rclpy inside ``run``:
building the parser (``--help``, a typo, every command's start) takes 0.10 s of CPU, where the
old one, importing every command's numerics, took 1.65 s (docs/benchmarks.md "Command-line start-up";
test/test_cli.py checks that it stays light).

Errors in the user's input (:class:`~rescue_craft_sim.settings.config_io.ParameterError` and other
``ValueError``) print one clear line and exit with status 2; an OSError (a file that cannot be
written, say) prints one line and exits with status 1; nothing is half-written. Every option's
value is checked by the parser against the schema of the setting it sets
(:mod:`rescue_craft_sim.cli.commands.options`), before the command does any work.
"""
from __future__ import annotations

import argparse
import importlib
import os
import re
import sys
from types import ModuleType
from typing import List, NoReturn, Optional

from rescue_craft_sim import __version__
from rescue_craft_sim.cli.warm_worker import run_in_worker  # stdlib only: ~1 ms when no worker runs
from rescue_craft_sim.craft.kernel_cache import COMPILING_NOTICE  # noqa: F401 - stdlib only; re-exported

SUBCOMMANDS = ('motion', 'simulate', 'predict', 'workability', 'graph', 'record', 'replay',
               'window', 'bag_verify', 'worker')



def _available_commands() -> List[ModuleType]:
    modules = []
    for name in SUBCOMMANDS:
        try:
            modules.append(importlib.import_module(f'rescue_craft_sim.cli.commands.{name}'))
        except ModuleNotFoundError as error:
            if error.name != f'rescue_craft_sim.cli.commands.{name}':
                raise
    return modules


class OneLineErrorParser(argparse.ArgumentParser):
    """argparse, but a usage error is one line naming the argument (no usage block) and exit
    status 2, like every other bad input; the subcommands' parsers are of this class too."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f'{self.prog}: error: {message} (see {self.prog} --help)\n')


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineErrorParser(
        prog='rescue-craft-sim',
        description='Rescue craft launch decision support for FPSO davits. '
                    'Frames: y outboard, z up, roll positive launch side up; SI units.',
        epilog='Exit status: 0 done, 2 bad input (one line naming the argument), 1 another error '
               '(e.g. a file that cannot be written), 130 interrupted; `simulate` also 3 (the run '
               'cannot be judged: see `simulate --help`), `bag-verify` 1 (a damaged bag).')
    parser.add_argument('--version', action='version', version=f'%(prog)s {__version__}')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND', required=True)
    for module in _available_commands():
        # argparse %-formats help strings: a literal '%' in a HELP must be doubled
        child = sub.add_parser(module.NAME, help=module.HELP.replace('%', '%%'),
                               description=module.HELP)
        module.add_arguments(child)
        child.set_defaults(_run=module.run)
    return parser


def limit_blas_threads() -> None:
    """One OpenBLAS thread unless the user chose otherwise. Threaded BLAS on two busy cores
    made the motion synthesis 7x slower (docs/benchmarks.md); OpenBLAS reads the variable
    once, when numpy loads, so this runs before any command imports numpy."""
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')


NUMBER_LIST_OPTIONS = ('--heading-offsets',)
"""Options whose value is a comma-separated list of numbers that may start with a minus sign."""
_NUMBER_LIST = re.compile(r'^-\d*\.?\d+(,\s*[-+]?\d*\.?\d+)*$')


def attach_number_lists(argv: List[str]) -> List[str]:
    """``--heading-offsets -30,30`` as ``--heading-offsets=-30,30``: argparse reads a value that
    starts with '-' and is not one number as an option of its own (and stops with "expected one
    argument"); a list of numbers after one of :data:`NUMBER_LIST_OPTIONS` is that option's value."""
    joined: List[str] = []
    index = 0
    while index < len(argv):
        item = argv[index]
        if item in NUMBER_LIST_OPTIONS and index + 1 < len(argv) and _NUMBER_LIST.match(argv[index + 1]):
            joined.append(f'{item}={argv[index + 1]}')
            index += 2
            continue
        joined.append(item)
        index += 1
    return joined


def main(argv: Optional[List[str]] = None, use_worker: bool = True) -> int:
    """Run one command; ``use_worker`` lets a running warm worker run ``simulate`` and
    ``motion`` (:mod:`rescue_craft_sim.cli.warm_worker`; the same output, faster)."""
    limit_blas_threads()
    if use_worker:
        status = run_in_worker(list(sys.argv[1:] if argv is None else argv))
        if status is not None:
            return status
    parser = build_parser()
    try:
        # every option's value is checked here (cli/commands/options.py)
        args = parser.parse_args(attach_number_lists(list(sys.argv[1:] if argv is None else argv)))
    except SystemExit as stop:   # --help, --version, or a bad option's one line: its status
        return stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 2)
    try:
        return int(args._run(args) or 0)
    except KeyboardInterrupt:
        print('interrupted', file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `rescue-craft-sim predict ... | head`: the reader left
        sys.stdout = None
        return 0
    except ValueError as error:  # ParameterError, RaoFormatError, bag errors ...
        print(f'rescue-craft-sim {args.command}: error: {error}', file=sys.stderr)
        return 2
    except OSError as error:  # a file that cannot be read or written: one line, no traceback
        print(f'rescue-craft-sim {args.command}: error: {error}', file=sys.stderr)
        return 1

