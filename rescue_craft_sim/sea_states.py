"""Sea states: the North Atlantic table of MODEL.md §2 and direct (Hs, Tp, wind) input.

Units: ``hs_m`` significant wave height in m, ``tp_s`` peak period in s, wind in knots
(``wind_*_kn``; :data:`KNOT_M_S` converts). A :class:`SeaState` is what every other part
of the package takes as "the sea that is running".
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Dict, Optional

from .config_io import ParameterError, config_dir, load_yaml

KNOT_M_S = 0.514444
"""One knot in m/s."""

SPECTRA = ('ittc', 'jonswap', 'regular')


@dataclass(frozen=True)
class SeaState:
    """The sea and wind that are running.

    ``spectrum`` is ``ittc`` (default), ``jonswap`` (uses ``gamma``) or ``regular``
    (one wave of height ``hs_m`` and period ``tp_s``, the reference study's splash-zone set-up).
    ``wind_std_kn`` is the standard deviation of the 1 s gust draws.
    """

    hs_m: float
    tp_s: float
    wind_mean_kn: float = 0.0
    wind_std_kn: float = 0.0
    spectrum: str = 'ittc'
    gamma: float = 3.3
    name: str = 'custom'
    probability_pct: Optional[float] = None

    def __post_init__(self) -> None:
        for key in ('hs_m', 'tp_s', 'wind_mean_kn', 'wind_std_kn', 'gamma'):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value):
                raise ParameterError(f'sea state: {key} must be a finite number, got {value!r}')
        if self.hs_m < 0:
            raise ParameterError(f'sea state: hs_m = {self.hs_m} must be >= 0')
        if self.tp_s <= 0:
            raise ParameterError(f'sea state: tp_s = {self.tp_s} must be > 0')
        if self.wind_mean_kn < 0 or self.wind_std_kn < 0:
            raise ParameterError('sea state: wind_mean_kn and wind_std_kn must be >= 0')
        if self.spectrum not in SPECTRA:
            raise ParameterError(f'sea state: spectrum {self.spectrum!r} is not one of {SPECTRA}')
        if not 1.0 <= self.gamma <= 10.0:
            raise ParameterError(f'sea state: gamma = {self.gamma} must be in [1, 10]')

    @property
    def omega_peak_rad_s(self) -> float:
        return 2.0 * math.pi / self.tp_s

    @property
    def wind_mean_m_s(self) -> float:
        return self.wind_mean_kn * KNOT_M_S

    @property
    def wind_std_m_s(self) -> float:
        return self.wind_std_kn * KNOT_M_S

    def with_changes(self, **changes) -> 'SeaState':
        return replace(self, **changes)


def load_sea_state_table(path: Optional[Path | str] = None) -> Dict[str, SeaState]:
    """All sea states of the table, keyed by their number as a string ('1'..'9')."""
    path = Path(path) if path is not None else config_dir() / 'sea_states.yaml'
    data = load_yaml(path)
    rows = data.get('sea_states')
    if not isinstance(rows, dict) or not rows:
        raise ParameterError(f'{path}: needs a non-empty mapping "sea_states"')
    table = {}
    for number, row in rows.items():
        where = f'{path}: sea_states[{number}]'
        try:
            wind_low, wind_high = row['wind_range_kn']
            table[str(number)] = SeaState(
                hs_m=float(row['hs_mean_m']), tp_s=float(row['tp_most_probable_s']),
                wind_mean_kn=float(row['wind_mean_kn']),
                wind_std_kn=0.25 * (float(wind_high) - float(wind_low)),
                name=f'sea state {number}', probability_pct=float(row['probability_pct']))
        except KeyError as error:
            raise ParameterError(f'{where}: missing key {error.args[0]!r}') from error
        except (TypeError, ValueError) as error:
            raise ParameterError(f'{where}: {error}') from error
    return table


def sea_state_key(number: object) -> str:
    """The table key a sea-state name stands for: ``5``, ``"5"`` and ``" 5 "`` alike give
    ``'5'`` (a shell strips the quotes of ``-p sea_state:='5'``, and YAML then reads an
    integer); ``0`` / ``"0-1"`` give ``'1'``, ``">8"`` gives ``'9'``. Booleans and other types
    are a ParameterError (YAML reads ``yes`` as true)."""
    if isinstance(number, bool) or not isinstance(number, (int, str)):
        raise ParameterError(f'sea state must be a table number (5 or "5"), got {number!r}')
    key = str(number).strip()
    if key in ('0', '0-1'):
        return '1'
    if key == '>8':
        return '9'
    return key


def sea_state_by_number(number: int | str, table_path: Optional[Path | str] = None,
                        spectrum: str = 'ittc', gamma: float = 3.3) -> SeaState:
    """The sea state named by its number in the table (1 = sea state 0-1, 9 = '>8')."""
    table = load_sea_state_table(table_path)
    key = sea_state_key(number)
    if key not in table:
        aliases = ' (0 and "0-1" name 1, ">8" names 9)' if {'1', '9'} <= set(table) else ''
        raise ParameterError(f'unknown sea state {number!r}: known are {", ".join(table)}{aliases}')
    return replace(table[key], spectrum=spectrum, gamma=gamma)
