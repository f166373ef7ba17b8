"""The ``rescue-craft-sim`` command line: one entry point, one module per subcommand.

Each module in :mod:`rescue_craft_sim.commands` provides ``NAME``, ``HELP``,
``add_arguments(parser)`` and ``run(args) -> int``, and optionally ``KERNELS`` (True, or a
function of the parsed arguments): whether the command runs the compiled dynamics kernels.
The modules are light at import — stdlib, yaml, the names of :mod:`rescue_craft_sim.choices`
and other numpy-free modules — and import numpy, numba, scipy, rosbags or rclpy inside ``run``:
building the parser (``--help``, a typo, every command's start) takes 0.10 s of CPU, where the
old one, importing every command's numerics, took 1.65 s (README "Benchmarks"; issue 13;
test/test_cli.py checks that it stays light).

Errors in the user's input (:class:`~rescue_craft_sim.config_io.ParameterError` and other
``ValueError``) print one clear line and exit with status 2; an OSError (a file that cannot be
written, say) prints one line and exits with status 1; nothing is half-written.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
from types import ModuleType
from typing import List, NoReturn, Optional

from . import __version__

SUBCOMMANDS = ('motion', 'simulate', 'predict', 'workability', 'graph', 'record', 'replay',
               'window', 'bag_verify', 'worker')

COMPILING_NOTICE = 'compiling numerical kernels (one-off, ~20 s)'
"""Said on stderr before a command runs the kernels on an empty numba cache."""


def _available_commands() -> List[ModuleType]:
    modules = []
    for name in SUBCOMMANDS:
        try:
            modules.append(importlib.import_module(f'rescue_craft_sim.commands.{name}'))
        except ModuleNotFoundError as error:
            if error.name != f'rescue_craft_sim.commands.{name}':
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
        child.set_defaults(_run=module.run, _kernels=getattr(module, 'KERNELS', False))
    return parser


def limit_blas_threads() -> None:
    """One OpenBLAS thread unless the user chose otherwise. Threaded BLAS on two busy cores
    made the motion synthesis 7x slower (README "Performance"); OpenBLAS reads the variable
    once, when numpy loads, so this runs before any command imports numpy."""
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')


def _announce_compilation(args: argparse.Namespace) -> None:
    """One line on stderr when the command is about to compile the kernels (an empty cache),
    so that a ~20 s pause is not taken for a hang."""
    kernels = args._kernels(args) if callable(args._kernels) else args._kernels
    if not kernels:
        return
    from .kernel_cache import kernel_cache_empty  # light: no numba before the command needs it
    if kernel_cache_empty():
        print(f'rescue-craft-sim {args.command}: {COMPILING_NOTICE}', file=sys.stderr, flush=True)


def main(argv: Optional[List[str]] = None, use_worker: bool = True) -> int:
    """Run one command; ``use_worker`` lets a running warm worker run ``simulate`` and
    ``motion`` (:mod:`rescue_craft_sim.warm_worker`; the same output, faster)."""
    limit_blas_threads()
    if use_worker:
        from .warm_worker import run_in_worker   # stdlib only: costs ~1 ms when no worker runs
        status = run_in_worker(list(sys.argv[1:] if argv is None else argv))
        if status is not None:
            return status
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        _announce_compilation(args)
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


if __name__ == '__main__':
    sys.exit(main())
