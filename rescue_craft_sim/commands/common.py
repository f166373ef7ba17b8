"""Arguments shared by several subcommands: the sea state and the config folder.

Light at import (no numpy): every command's parser is built from it, ``--help`` included.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from typing import Any

from ..config_io import ParameterError
from ..sea_states import SeaState, sea_state_by_number


SEA_STATE_HELP = ('sea state number 1-9 from config/sea_states.yaml: 1 is the table\'s row "0-1" '
                  '(0 and 0-1 name it too: a calm, Hs 0.05 m), 9 its row ">8"')


def add_sea_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group('sea state (a table number, or Hs and Tp)')
    group.add_argument('--sea-state', metavar='N', help=SEA_STATE_HELP)
    group.add_argument('--hs', type=float, metavar='M', help='significant wave height, m')
    group.add_argument('--tp', type=float, metavar='S', help='peak period, s')
    group.add_argument('--gamma', type=float, metavar='G',
                       help='JONSWAP peak enhancement (selects JONSWAP; default spectrum ITTC)')
    group.add_argument('--wind-kn', type=float, metavar='W', help='mean wind speed, knots')
    group.add_argument('--wind-std-kn', type=float, metavar='W',
                       help='gust standard deviation, knots (default: a quarter of the table range, '
                            'or 0 with --hs/--tp)')
    group.add_argument('--regular', action='store_true',
                       help='a regular wave of height Hs and period Tp instead of a spectrum')


def sea_from_args(args: argparse.Namespace) -> SeaState:
    """The sea state the arguments name; errors name the argument."""
    from ..waves import load_wave_settings  # numpy: only once a command runs
    settings = load_wave_settings()
    spectrum = 'jonswap' if args.gamma is not None else settings.spectrum
    gamma = args.gamma if args.gamma is not None else settings.gamma
    if args.regular:
        spectrum = 'regular'
    for name in ('hs', 'tp', 'gamma', 'wind_kn', 'wind_std_kn'):
        value = getattr(args, name)
        if value is not None and not math.isfinite(value):
            raise ParameterError(f'--{name.replace("_", "-")} must be a finite number, got {value}')
    if args.sea_state is not None:
        if args.hs is not None or args.tp is not None:
            raise ParameterError('give either --sea-state or --hs/--tp, not both')
        sea = sea_state_by_number(args.sea_state, spectrum=spectrum, gamma=gamma)
    else:
        if args.hs is None or args.tp is None:
            raise ParameterError('give --sea-state N, or both --hs and --tp')
        if args.hs < 0:
            raise ParameterError(f'--hs must be >= 0, got {args.hs}')
        if args.tp <= 0:
            raise ParameterError(f'--tp must be > 0, got {args.tp}')
        sea = SeaState(hs_m=args.hs, tp_s=args.tp, spectrum=spectrum, gamma=gamma,
                       name=f'Hs {args.hs} m Tp {args.tp} s')
    changes: dict = {}
    if args.wind_kn is not None:
        if args.wind_kn < 0:
            raise ParameterError(f'--wind-kn must be >= 0, got {args.wind_kn}')
        changes['wind_mean_kn'] = args.wind_kn
    if args.wind_std_kn is not None:
        if args.wind_std_kn < 0:
            raise ParameterError(f'--wind-std-kn must be >= 0, got {args.wind_std_kn}')
        changes['wind_std_kn'] = args.wind_std_kn
    return sea.with_changes(**changes) if changes else sea


def check_new_file(path: str, option: str) -> None:
    """Raise ValueError (one line naming ``option``) unless ``path`` can be created as a new
    file: not there yet, its folder existing and writable. Checked before a long run, so
    that the run's results are not lost to a typo in the path."""
    if os.path.lexists(path):
        raise ValueError(f'{option} {path} exists: refusing to overwrite it')
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        missing = 'is not a folder' if os.path.exists(folder) else 'does not exist'
        raise ValueError(f'{option} {path}: {folder} {missing}')
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f'{option} {path}: folder {folder} is not writable')


def sea_to_dict(sea: SeaState) -> dict:
    return {'name': sea.name, 'hs_m': sea.hs_m, 'tp_s': sea.tp_s, 'spectrum': sea.spectrum,
            'gamma': sea.gamma, 'wind_mean_kn': sea.wind_mean_kn, 'wind_std_kn': sea.wind_std_kn}


def print_json(obj: Any) -> None:
    text = json.dumps(obj, indent=2, allow_nan=False)  # whole text first: no half-printed object
    sys.stdout.write(text + '\n')
