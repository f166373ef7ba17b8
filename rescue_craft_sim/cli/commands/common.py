"""Arguments shared by several subcommands: the sea state, the config folder, ``--set``, and
the shipped config's values that help texts quote as defaults.

Light at import (no numpy): every command's parser is built from it, ``--help`` included.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from typing import Any, Tuple

import yaml

from rescue_craft_sim.settings.config_io import ParameterError, config_dir, load_yaml
from rescue_craft_sim.sea.sea_states import SeaState, sea_state_by_number
from rescue_craft_sim.cli.commands.options import SettingType, setting_help


SEA_STATE_HELP = ('sea state number 1-9 from config/sea_states.yaml: 1 is the table\'s row "0-1" '
                  '(0 and 0-1 name it too: a calm, Hs 0.05 m), 9 its row ">8"')


def add_sea_arguments(parser: argparse.ArgumentParser) -> None:
    """The sea-state options, each checked by its SeaState field (the one rule for a sea)."""
    group = parser.add_argument_group('sea state (a table number, or Hs and Tp)')
    group.add_argument('--sea-state', metavar='N', help=SEA_STATE_HELP)
    group.add_argument('--hs', type=SettingType(SeaState, 'hs_m'), metavar='M', help=setting_help(SeaState, 'hs_m'))
    group.add_argument('--tp', type=SettingType(SeaState, 'tp_s'), metavar='S', help=setting_help(SeaState, 'tp_s'))
    group.add_argument('--gamma', type=SettingType(SeaState, 'gamma'), metavar='G',
                       help=setting_help(SeaState, 'gamma', 'selects JONSWAP; default spectrum ITTC'))
    group.add_argument('--wind-kn', type=SettingType(SeaState, 'wind_mean_kn'), metavar='W',
                       help=setting_help(SeaState, 'wind_mean_kn', 'default: the table row\'s mean wind '
                                         'with --sea-state, 0 with --hs/--tp (a note on stderr says so)'))
    group.add_argument('--wind-std-kn', type=SettingType(SeaState, 'wind_std_kn'), metavar='W',
                       help=setting_help(SeaState, 'wind_std_kn', 'default: a quarter of the table range, '
                                         'or 0 with --hs/--tp'))
    group.add_argument('--regular', action='store_true',
                       help='a regular wave of height Hs and period Tp instead of a spectrum')


WAVES = 'rescue_craft_sim.sea.waves:WaveSettings'    # light at import: named, loaded when an option is given
LONG_CRESTED = 'long-crested'


class SpreadingType(SettingType):
    """``--spreading N|long-crested``: a cos^n exponent checked by its setting, or no spreading."""

    def __call__(self, text: str):
        if text.strip().lower() in (LONG_CRESTED, 'long_crested', 'none', 'null'):
            return None
        return super().__call__(text)


DIRECTION_OPTIONS = (
    # (option, waves setting, metavar, help)
    ('--wave-dir', 'direction_deg', 'DEG', 'where the wind sea comes from, deg from the bow towards the launch '
     'side: 0 head, 90 beam from the launch side, 180 following, 270 beam from the far side (MODEL.md §12.1)'),
    ('--spreading', 'spreading_n', 'N|long-crested', 'the wind sea\'s cos^n spreading exponent (MODEL.md §12.2 '
     'names 4 for a wind sea), or long-crested'),
    ('--swell-hs', 'swell_hs_m', 'M', 'a swell of this Hs, m (0: none)'),
    ('--swell-tp', 'swell_tp_s', 'S', 'the swell\'s peak period, s'),
    ('--swell-dir', 'swell_direction_deg', 'DEG', 'where the swell comes from, deg from the bow'),
    ('--swell-spreading', 'swell_spreading_n', 'N|long-crested', 'the swell\'s cos^n exponent, or long-crested'),
    ('--wind-dir', 'wind_direction_deg', 'DEG', 'where the wind comes from, deg from the bow (default: the wind '
     'sea\'s)'),
    ('--near-field', 'near_field', 'incident|bem', 'the wave at the craft: incident (v4) or bem (the hull\'s near '
     'field, MODEL.md §12.4)'),
)


def add_direction_arguments(parser: argparse.ArgumentParser) -> None:
    """The sea's directions (MODEL.md §12): each option sets its ``waves.*`` setting (the same
    as ``--set waves.KEY=VALUE``; defaults config/waves.yaml, the v4 case: a long-crested beam
    sea from the launch side, the incident wave at the craft)."""
    group = parser.add_argument_group('directions (MODEL.md §12; defaults config/waves.yaml: the v4 case)')
    for option, key, metavar, words in DIRECTION_OPTIONS:
        kind = SpreadingType if key.endswith('spreading_n') else SettingType
        group.add_argument(option, dest=f'waves_{key}', type=kind(WAVES, key), metavar=metavar,
                           default=argparse.SUPPRESS, help=f'{words} (waves.{key} of config/waves.yaml)')


def direction_overrides(args: argparse.Namespace, overrides: dict) -> dict:
    """``overrides`` with the direction options given on the command line (they win over --set)."""
    for _option, key, _metavar, _words in DIRECTION_OPTIONS:
        if hasattr(args, f'waves_{key}'):
            overrides.setdefault('waves', {})[key] = getattr(args, f'waves_{key}')
    return overrides


def shipped_default(filename: str, key: str) -> str:
    """Help-text words for the default of ``key`` of config/``filename``: "n_runs of
    config/advisor.yaml, 400" (its value read from the file, so a help text cannot drift from
    the config); without the number when the file cannot be read (``--help`` still works)."""
    where = f'{key} of config/{filename}'
    try:
        value = load_yaml(config_dir() / filename).get(key)
    except ParameterError:
        return where
    return where if value is None else f'{where}, {value:g}' if isinstance(value, float) else f'{where}, {value}'


SET_HELP = ('override a model parameter, e.g. --set winch.payout_speed_m_s=0.5 or '
            '--set fpso.rao_file=/path/my.rao, or a key of the limit policy, e.g. --set limits.nogo_probability=0.05 '
            '(repeatable; checked against the schema of config/SECTION.yaml)')


def add_set_argument(parser: argparse.ArgumentParser) -> None:
    """``--set SECTION.KEY=VALUE``: the model-parameter overrides of :func:`parse_overrides`."""
    parser.add_argument('--set', action='append', default=[], metavar='SECTION.KEY=VALUE', help=SET_HELP)


def parse_overrides(items: list) -> dict:
    """``['winch.mode=continuous', 'wire.shock_absorber=false']`` -> nested overrides (YAML
    scalars), for ``load_launch_config``, which checks each against its section's schema."""
    overrides: dict = {}
    for item in items:
        key, sep, value = item.partition('=')
        section, dot, name = key.partition('.')
        if not sep or not dot or not section or not name:
            raise ValueError(f'--set {item!r}: expected SECTION.KEY=VALUE')
        try:
            overrides.setdefault(section, {})[name] = yaml.safe_load(value)
        except yaml.YAMLError:
            raise ValueError(f'--set {item!r}: the value is not a YAML scalar') from None
    return overrides


def split_overrides(items: list) -> Tuple[dict, dict]:
    """(model-parameter overrides, limit-policy overrides) of ``--set`` items: ``limits.KEY=VALUE``
    sets a top-level key of the policy file (checked by its schema, decision.limits.PolicyFile),
    every other section is the launch configuration's."""
    overrides = parse_overrides(items)
    return overrides, overrides.pop('limits', {})


def no_wind_note() -> str:
    """What a command that uses the wind says on stderr when --hs/--tp leave it at 0 kn (the
    table's wind quoted from config/sea_states.yaml)."""
    example = sea_state_by_number('4')
    return (f'--hs/--tp without --wind-kn: no wind (0 kn); a table sea state has its row\'s mean wind '
            f'(--sea-state 4: {example.wind_mean_kn:g} kn): give --wind-kn W for one')


def sea_from_args(args: argparse.Namespace, uses_wind: bool = True) -> SeaState:
    """The sea state the arguments name (their values are checked by the parser already).

    With --hs/--tp and no --wind-kn the wind is 0 kn (the table rows carry the wind; an
    Hs-Tp pair has none): when ``uses_wind``, a one-line note on stderr says so, so that a
    calm-air result is not read as the table's."""
    from rescue_craft_sim.sea.waves import load_wave_settings  # numpy: only once a command runs
    settings = load_wave_settings()
    spectrum = 'jonswap' if args.gamma is not None else settings.spectrum
    gamma = args.gamma if args.gamma is not None else settings.gamma
    if args.regular:
        spectrum = 'regular'
    if args.sea_state is not None:
        if args.hs is not None or args.tp is not None:
            raise ParameterError('give either --sea-state or --hs/--tp, not both')
        sea = sea_state_by_number(args.sea_state, spectrum=spectrum, gamma=gamma)
    else:
        if args.hs is None or args.tp is None:
            raise ParameterError('give --sea-state N, or both --hs and --tp')
        sea = SeaState(hs_m=args.hs, tp_s=args.tp, spectrum=spectrum, gamma=gamma,
                       name=f'Hs {args.hs} m Tp {args.tp} s')
    changes: dict = {}
    if args.wind_kn is not None:
        changes['wind_mean_kn'] = args.wind_kn
    elif args.sea_state is None and uses_wind:
        print(f'{_prog(args)}: note: {no_wind_note()}', file=sys.stderr)
    if args.wind_std_kn is not None:
        changes['wind_std_kn'] = args.wind_std_kn
    return sea.with_changes(**changes) if changes else sea


def _prog(args: argparse.Namespace) -> str:
    command = getattr(args, 'command', None)
    return f'rescue-craft-sim {command}' if command else 'rescue-craft-sim'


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


def criterion_value_text(value: float, unit: str, quantity: str) -> str:
    """A criterion's value as a person reads it: limits.format_value, and a fraction of an MBL
    (unit '-') as "0.167 x MBL", so that it does not read as a bare number beside the kN."""
    # lazy: numpy loads when the command runs, never with the parser (test/test_cli.py)
    from rescue_craft_sim.decision.limits import format_value
    if quantity.endswith('_mbl_ratio'):
        return f'{value:.3f} x MBL'
    return format_value(value, unit)


def print_json(obj: Any) -> None:
    text = json.dumps(obj, indent=2, allow_nan=False)  # whole text first: no half-printed object
    sys.stdout.write(text + '\n')


OPERATIONS = ('launch', 'recovery')


def add_operation_argument(parser: argparse.ArgumentParser, what: str, also: str = '') -> None:
    """``--operation launch|recovery`` (MODEL.md §13; docs/recovery.md); ``what``: what a
    recovery does in this command; ``also``: 'launch-recovery' and what it does, where a
    command offers it."""
    choices = OPERATIONS + (('launch-recovery',) if also else ())
    parser.add_argument('--operation', choices=choices, default='launch',
                        help=f'launch (default) or recovery: {what}'
                             + (f'; launch-recovery: {also}' if also else '')
                             + ' (config/recovery.yaml, docs/recovery.md)')
