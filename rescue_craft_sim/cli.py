"""The ``rescue-craft-sim`` command line: one entry point, one module per subcommand.

Each module in :mod:`rescue_craft_sim.commands` provides ``NAME``, ``HELP``,
``add_arguments(parser)`` and ``run(args) -> int``. Errors in the user's input
(:class:`~rescue_craft_sim.config_io.ParameterError` and other ``ValueError``) print one
clear line and exit with status 2; nothing is half-written.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import List, Optional

from . import __version__

SUBCOMMANDS = ('motion', 'simulate', 'predict', 'workability', 'graph', 'record', 'replay',
               'window')


def _available_commands() -> list:
    modules = []
    for name in SUBCOMMANDS:
        try:
            modules.append(importlib.import_module(f'rescue_craft_sim.commands.{name}'))
        except ModuleNotFoundError as error:
            if error.name != f'rescue_craft_sim.commands.{name}':
                raise
    return modules


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='rescue-craft-sim',
        description='Rescue craft launch decision support for FPSO davits. '
                    'Frames: y outboard, z up, roll positive launch side up; SI units.')
    parser.add_argument('--version', action='version', version=f'%(prog)s {__version__}')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND', required=True)
    for module in _available_commands():
        # argparse %-formats help strings: a literal '%' in a HELP must be doubled
        child = sub.add_parser(module.NAME, help=module.HELP.replace('%', '%%'),
                               description=module.HELP)
        module.add_arguments(child)
        child.set_defaults(_run=module.run)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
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


if __name__ == '__main__':
    sys.exit(main())
