"""Sea states: the North Atlantic table of MODEL.md §2 and direct (Hs, Tp, wind) input.

Units: ``hs_m`` significant wave height in m, ``tp_s`` peak period in s, wind in knots
(``wind_*_kn``; :data:`KNOT_M_S` converts). A :class:`SeaState` is what every other part
of the package takes as "the sea that is running".
"""
from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, fields, replace
from pathlib import Path
from typing import Any, Dict, Optional

from rescue_craft_sim.settings.config_io import ParameterError, check_setting, choice, config_dir, load_yaml, num, text

KNOT_M_S = 0.514444
"""One knot in m/s."""

SPECTRA = ('ittc', 'jonswap', 'regular')
HS_RANGE_M = (0.0, 30.0)
"""Significant wave heights a sea state may have, m (0: a flat calm)."""
TP_RANGE_S = (1.0, 30.0)
"""Peak periods a sea state may have, s."""
WIND_MAX_KN = 150.0
"""Highest mean wind, kn (the table's sea state 9: 63-71 kn)."""
WIND_STD_MAX_KN = 50.0
"""Highest gust standard deviation, kn."""


@dataclass(frozen=True)
class SeaState:
    """The sea and wind that are running.

    ``spectrum`` is ``ittc`` (default), ``jonswap`` (uses ``gamma``) or ``regular``
    (one wave of height ``hs_m`` and period ``tp_s``, the reference study's splash-zone set-up).
    ``wind_std_kn`` is the standard deviation of the 1 s gust draws.

    The fields' ranges are the one rule for a sea state, wherever it comes from (the table,
    the command line, node parameters, a ``sea_state`` message): the physical seas of
    MODEL.md §2 with a margin (the table's Tp lies in 3.3-23.7 s, its Hs up to 14 m, its
    wind up to 71 kn). Outside them a "sea" is not one the model means: Tp 1e308 s puts
    every wave outside the band (no waves at all, and so a GO), Tp 1e-300 s overflows.
    """

    hs_m: float = num(MISSING, 'm', 'significant wave height', lo=HS_RANGE_M[0], hi=HS_RANGE_M[1])
    tp_s: float = num(MISSING, 's', 'peak period', lo=TP_RANGE_S[0], hi=TP_RANGE_S[1])
    wind_mean_kn: float = num(0.0, 'kn', 'mean wind speed', lo=0.0, hi=WIND_MAX_KN)
    wind_std_kn: float = num(0.0, 'kn', 'gust standard deviation', lo=0.0, hi=WIND_STD_MAX_KN)
    spectrum: str = choice('ittc', SPECTRA, 'wave spectrum')
    gamma: float = num(3.3, '-', 'JONSWAP peak enhancement', lo=1.0, hi=10.0)
    name: str = text('custom', 'what the sea is called in the outputs')
    probability_pct: Optional[float] = None

    def __post_init__(self) -> None:
        for fld in fields(self):
            if 'kind' in fld.metadata:
                check_setting(SeaState, fld.name, getattr(self, fld.name), 'sea state')

    @property
    def omega_peak_rad_s(self) -> float:
        return 2.0 * math.pi / self.tp_s

    @property
    def wind_mean_m_s(self) -> float:
        return self.wind_mean_kn * KNOT_M_S

    @property
    def wind_std_m_s(self) -> float:
        return self.wind_std_kn * KNOT_M_S

    def with_changes(self, **changes: Any) -> 'SeaState':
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


CUSTOM_SEA_NAMES = ('', 'custom')
"""Sea-state names (any case) that mean "the custom Hs / Tp / wind numbers", not a table row."""


def is_custom_sea(name: object) -> bool:
    """Whether ``name`` asks for the custom sea (:data:`CUSTOM_SEA_NAMES`) rather than a table row."""
    return isinstance(name, str) and name.strip().lower() in CUSTOM_SEA_NAMES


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
