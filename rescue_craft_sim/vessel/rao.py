"""FPSO response amplitude operators (RAOs) and the near-field wave, from plain-text tables.

File format (``config/rao/*.rao``; see docs/rao.md): UTF-8 text, ``#`` starts a comment
line, the first other line is the header, whitespace-separated, naming exactly these
columns (any order)::

    omega_rad_s sway_amp_m_per_m sway_phase_deg heave_amp_m_per_m heave_phase_deg roll_amp_deg_per_m roll_phase_deg

then one row per frequency, strictly increasing ``omega_rad_s``. Phases are leads on the
wave elevation at the FPSO CoG in the ``cos(ωt + ε + α)`` convention (MODEL.md §3), in
degrees on any branch: they are unwrapped on loading. Roll is in degrees per metre of wave
amplitude in the file and radians per metre in memory.

Interpolation is linear in ω on amplitude and unwrapped phase; outside the table the RAO is
zero unless ``extrapolate=True`` (then the end values are held).

Directional tables (MODEL.md §12.3-12.4, formats in docs/rao.md §7):
:func:`load_directional_rao_table` reads six-DoF RAOs per frequency and wave direction ``mu_deg``
(``config/rao/generic_fpso_6dof.rao``; a v4 beam table reads as "90° only"), and
:func:`load_near_field_table` the total wave (elevation and water velocity along y) beside the
side shell at the davit station (``config/rao/generic_fpso_near_field.tf``). Both interpolate
linearly in ω and μ on real and imaginary parts and mirror μ -> -μ for a table of 0-180°.
"""
from __future__ import annotations

import cmath
import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional, Sequence, cast

import numpy as np
from numpy.typing import ArrayLike

from rescue_craft_sim.sea.waves import GRAVITY_M_S2
from rescue_craft_sim.settings.config_io import config_dir

DOFS = ('sway', 'heave', 'roll')
COLUMNS = ('omega_rad_s', 'sway_amp_m_per_m', 'sway_phase_deg', 'heave_amp_m_per_m',
           'heave_phase_deg', 'roll_amp_deg_per_m', 'roll_phase_deg')
DEFAULT_RAO_FILE = 'rao/generic_fpso_beam_seas.rao'


class RaoFormatError(ValueError):
    """The RAO file is malformed; the message names the file and the line."""


@dataclass(frozen=True)
class RaoTable:
    """Tabulated RAOs. ``amplitude``: (3, n) in m/m, m/m, rad/m; ``phase_rad``: (3, n) unwrapped."""

    omega_rad_s: np.ndarray
    amplitude: np.ndarray
    phase_rad: np.ndarray
    source: str = ''
    extrapolate: bool = False

    def transfer(self, omega_rad_s: np.ndarray) -> np.ndarray:
        """Complex RAOs ``|H_j| exp(i α_j)`` at ``omega_rad_s``: array (3, len(omega))."""
        omega = np.atleast_1d(np.asarray(omega_rad_s, dtype=float))
        out = np.zeros((3, omega.size), dtype=complex)
        for j in range(3):
            amp = np.interp(omega, self.omega_rad_s, self.amplitude[j])
            phase = np.interp(omega, self.omega_rad_s, self.phase_rad[j])
            out[j] = amp * np.exp(1j * phase)
        if not self.extrapolate:
            outside = (omega < self.omega_rad_s[0]) | (omega > self.omega_rad_s[-1])
            out[:, outside] = 0.0
        return out

    def peak_frequency_rad_s(self, dof: str) -> float:
        j = DOFS.index(dof)
        return float(self.omega_rad_s[int(np.argmax(self.amplitude[j]))])


def _parse_float(token: str, path: Path, line_no: int, column: str) -> float:
    try:
        value = float(token)
    except ValueError:
        raise RaoFormatError(f'{path}:{line_no}: column {column!r}: '
                             f'malformed number {token!r}') from None
    if not math.isfinite(value):
        raise RaoFormatError(f'{path}:{line_no}: column {column!r}: {token!r} is not finite')
    return value


def _read_rows(path: Path, columns: Sequence[str], kind: str, text_columns: Sequence[str] = ()
               ) -> tuple[int, list[tuple[int, dict[str, Any]]]]:
    """Header line number and ``(line number, {column: value})`` rows of a whitespace table.

    ``#`` lines and blank lines are skipped; the first other line is the header, which must name
    exactly ``columns`` (any order). Values are finite floats, except in ``text_columns`` (raw tokens).
    """
    try:
        lines = path.read_text(encoding='utf-8').splitlines()
    except FileNotFoundError:
        raise RaoFormatError(f'{path}: {kind} file not found') from None
    except UnicodeDecodeError as error:
        raise RaoFormatError(f'{path}: not UTF-8 text ({error})') from None
    header, header_line, rows = None, 0, []
    for line_no, raw in enumerate(lines, start=1):
        line = raw.strip()
        if not line or line.startswith('#'):
            continue
        tokens = line.split()
        if header is None:
            header, header_line = tokens, line_no
            missing = [c for c in columns if c not in header]
            if missing:
                raise RaoFormatError(f'{path}:{line_no}: header lacks column {missing[0]!r} '
                                     f'(needs: {" ".join(columns)})')
            unknown = [c for c in header if c not in columns]
            if unknown or len(set(header)) != len(header):
                raise RaoFormatError(f'{path}:{line_no}: unexpected or repeated column '
                                     f'{(unknown or header)[0]!r}')
            continue
        if len(tokens) != len(header):
            raise RaoFormatError(f'{path}:{line_no}: {len(tokens)} values, '
                                 f'header has {len(header)} columns')
        rows.append((line_no, {c: (t if c in text_columns else _parse_float(t, path, line_no, c))
                               for c, t in zip(header, tokens)}))
    if header is None:
        raise RaoFormatError(f'{path}: no header line')
    return header_line, rows


def _first_header(path: Path) -> list[str]:
    """The header tokens of a table file ([] if unreadable or empty: the loader then says why)."""
    try:
        for raw in path.read_text(encoding='utf-8').splitlines():
            line = raw.strip()
            if line and not line.startswith('#'):
                return line.split()
    except (OSError, UnicodeDecodeError):
        pass
    return []


def load_rao_table(path: Optional[Path | str] = None, extrapolate: bool = False) -> RaoTable:
    """Read an RAO table (default: the shipped generic FPSO table)."""
    path = Path(path) if path is not None else config_dir() / DEFAULT_RAO_FILE
    header_line, rows = _read_rows(path, COLUMNS, 'RAO')
    if len(rows) < 2:
        raise RaoFormatError(f'{path}:{header_line}: need at least two frequency rows')
    omega = np.array([r['omega_rad_s'] for _, r in rows])
    for (line_no, _), step in zip(rows[1:], np.diff(omega)):
        if step <= 0:
            raise RaoFormatError(f'{path}:{line_no}: omega_rad_s must be strictly increasing')
    if omega[0] <= 0:
        raise RaoFormatError(f'{path}:{rows[0][0]}: omega_rad_s must be > 0')
    amplitude, phase = np.empty((3, omega.size)), np.empty((3, omega.size))
    units = {'sway': 1.0, 'heave': 1.0, 'roll': math.pi / 180.0}
    amp_cols = {'sway': 'sway_amp_m_per_m', 'heave': 'heave_amp_m_per_m',
                'roll': 'roll_amp_deg_per_m'}
    for j, dof in enumerate(DOFS):
        amps = np.array([r[amp_cols[dof]] for _, r in rows])
        bad = np.flatnonzero(amps < 0)
        if bad.size:
            raise RaoFormatError(f'{path}:{rows[bad[0]][0]}: {amp_cols[dof]} must be >= 0')
        amplitude[j] = amps * units[dof]
        phase[j] = np.unwrap(np.radians([r[f'{dof}_phase_deg'] for _, r in rows]))
    return RaoTable(omega, amplitude, phase, str(path), extrapolate)


# --- directional tables (MODEL.md §12.3-12.4) --------------------------------------------------

DOFS6 = ('surge', 'sway', 'heave', 'roll', 'pitch', 'yaw')
#: mu -> -mu on a hull symmetric about its centreplane: surge, heave, pitch equal; sway, roll, yaw flip.
MIRROR_SIGNS6 = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
_ROTATIONS6 = ('roll', 'pitch', 'yaw')
_AMP_COLUMNS6 = {d: f'{d}_amp_{"deg" if d in _ROTATIONS6 else "m"}_per_m' for d in DOFS6}
COLUMNS6 = ('omega_rad_s', 'mu_deg') + tuple(c for d in DOFS6 for c in (_AMP_COLUMNS6[d], f'{d}_phase_deg'))
NEAR_FIELD_COLUMNS = ('omega_rad_s', 'mu_deg', 'side', 'd_m', 'x_m', 'y_m', 'elevation_re', 'elevation_im',
                      'velocity_y_re_m_s_per_m', 'velocity_y_im_m_s_per_m')
SIDES = ('launch', 'far')
DEFAULT_RAO6_FILE = 'rao/generic_fpso_6dof.rao'
DEFAULT_NEAR_FIELD_FILE = 'rao/generic_fpso_near_field.tf'
_DIRECTION_MATCH_DEG = 1e-9


def _directions(rows: list[tuple[int, dict[str, Any]]], path: Path) -> tuple[np.ndarray, str]:
    """Sorted distinct directions of a table and how they cover the circle.

    ``'single'``: one direction (valid there and, if within 0-180 deg, at its mirror);
    ``'mirror'``: within 0-180 deg including both ends (the other half is the mirror image);
    ``'full'``: the full circle, including 0 deg, periodic at 360 deg.
    """
    for line_no, row in rows:
        if not 0.0 <= row['mu_deg'] < 360.0:
            raise RaoFormatError(f"{path}:{line_no}: mu_deg must be in [0, 360), got {row['mu_deg']:g}")
    mu = np.unique([row['mu_deg'] for _, row in rows])
    if mu.size == 1:
        return mu, 'single'
    if mu[-1] <= 180.0:
        if mu[0] != 0.0 or mu[-1] != 180.0:
            raise RaoFormatError(f'{path}: directions within 0-180 deg must include 0 and 180 (the other '
                                 f'half is their mirror image); or give the full circle from 0 deg')
        return mu, 'mirror'
    if mu[0] != 0.0:
        raise RaoFormatError(f'{path}: a full-circle table must include mu_deg = 0')
    return mu, 'full'


def _grid_index(path: Path, rows: list[tuple[int, dict[str, Any]]], keys: Sequence[str], kind: str
                ) -> dict[tuple[Any, ...], tuple[int, dict[str, Any]]]:
    """``{key tuple: row}`` for a table that must hold every combination of the keys' values once."""
    seen: dict[tuple[Any, ...], tuple[int, dict[str, Any]]] = {}
    for line_no, row in rows:
        key = tuple(row[k] for k in keys)
        if key in seen:
            raise RaoFormatError(f'{path}:{line_no}: repeats the {kind} row of line {seen[key][0]} ('
                                 + ', '.join(f'{k}={v}' for k, v in zip(keys, key)) + ')')
        seen[key] = (line_no, row)
    levels = [sorted({key[i] for key in seen}) for i in range(len(keys))]
    for combination in itertools.product(*levels):
        if combination not in seen:
            raise RaoFormatError(f'{path}: no row for ' + ', '.join(f'{k}={v}' for k, v in zip(keys, combination))
                                 + ' (every direction and point needs every frequency: a full grid)')
    return seen


def _omega_levels(path: Path, rows: list[tuple[int, dict[str, Any]]]) -> np.ndarray:
    omega = np.array(sorted({r['omega_rad_s'] for _, r in rows}))
    if omega.size < 2:
        raise RaoFormatError(f'{path}: need at least two frequencies')
    if omega[0] <= 0:
        first = next(n for n, r in rows if r['omega_rad_s'] == omega[0])
        raise RaoFormatError(f'{path}:{first}: omega_rad_s must be > 0')
    return omega


def _circle_grid(mu: np.ndarray, mode: str, values: np.ndarray, mirror: Callable[[np.ndarray], np.ndarray]
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Directions on the full circle, closed at 360 deg, and their values (direction on axis -2).

    ``mirror(values at mu)`` gives the values at ``-mu``; used for ``'mirror'`` tables.
    """
    if mode == 'mirror':
        inner = (mu > 0.0) & (mu < 180.0)
        mu = np.concatenate([mu, 360.0 - mu[inner][::-1]])
        values = np.concatenate([values, mirror(values[..., inner, :][..., ::-1, :])], axis=-2)
    return np.append(mu, 360.0), np.concatenate([values, values[..., :1, :]], axis=-2)


def _bracket(grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Left index and weight of linear interpolation on an increasing ``grid`` (weights clipped to [0, 1])."""
    i = np.clip(np.searchsorted(grid, x, side='right') - 1, 0, grid.size - 2)
    t = np.clip((x - grid[i]) / (grid[i + 1] - grid[i]), 0.0, 1.0)
    return i, t


def _bilinear(values: np.ndarray, mu_grid: np.ndarray, omega_grid: np.ndarray, mu_deg: np.ndarray,
              omega: np.ndarray) -> np.ndarray:
    """``values[..., mu, omega]`` interpolated linearly in both, on real and imaginary parts."""
    im, tm = _bracket(mu_grid, mu_deg)
    iw, tw = _bracket(omega_grid, omega)
    lo = values[..., im, iw] * (1.0 - tw) + values[..., im, iw + 1] * tw
    hi = values[..., im + 1, iw] * (1.0 - tw) + values[..., im + 1, iw + 1] * tw
    return cast(np.ndarray, lo * (1.0 - tm) + hi * tm)


def _query(omega_rad_s: ArrayLike, mu_deg: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (rad/s) and directions (deg, in [0, 360)) as 1-D arrays of one length (broadcast)."""
    omega, mu = np.broadcast_arrays(np.atleast_1d(np.asarray(omega_rad_s, dtype=float)),
                                    np.asarray(mu_deg, dtype=float))
    if not (np.all(np.isfinite(omega)) and np.all(np.isfinite(mu))):
        raise ValueError('omega_rad_s and mu_deg must be finite')
    return omega.ravel(), np.mod(mu.ravel(), 360.0)


def _match_single(mu: np.ndarray, allowed: Sequence[float], source: str) -> np.ndarray:
    """Index into ``allowed`` of every query direction; a direction not tabulated is an error."""
    gap = np.abs((mu[:, None] - np.asarray(allowed)[None, :] + 180.0) % 360.0 - 180.0)
    best = np.argmin(gap, axis=1)
    missing = gap[np.arange(mu.size), best] > _DIRECTION_MATCH_DEG
    if np.any(missing):
        raise ValueError(f'{source}: wave direction mu = {mu[missing][0]:g} deg is not in the table, which '
                         f'holds only mu = {", ".join(f"{a:g}" for a in allowed)} deg')
    return cast(np.ndarray, best)


@dataclass(frozen=True)
class DirectionalRaoTable:
    """Six-DoF RAOs at the CoG per frequency and wave direction ``mu`` (MODEL.md §12.1, §12.3).

    ``transfer(omega, mu)`` gives complex RAOs ``|H_j| exp(i α_j)`` (translations m/m, rotations
    rad/m), interpolated linearly in ω and μ on real and imaginary parts, periodic in μ. A table of
    directions 0-180° is mirrored for the other half (surge, heave, pitch equal; sway, roll, yaw
    change sign). Outside the frequency range the RAO is zero unless ``extrapolate`` (end values held).
    A v4 beam table read through :func:`load_directional_rao_table` is valid at μ = 90° (and its
    mirror 270°) only, interpolated exactly as :meth:`RaoTable.transfer` does (amplitude and
    unwrapped phase), with no surge, pitch or yaw (zero in beam seas on a fore-aft symmetric hull).
    """

    omega_rad_s: np.ndarray          # (n,)
    mu_deg: np.ndarray               # directions in the file, sorted
    coverage: str                    # 'single', 'mirror' or 'full' (see _directions)
    grid_mu_deg: np.ndarray          # the full circle closed at 360 (empty for 'single')
    grid: np.ndarray                 # (6, len(grid_mu_deg), n) complex (or (6, 1, n) for 'single')
    source: str = ''
    extrapolate: bool = False
    beam: Optional[RaoTable] = None  # set when read from a v4 beam table

    @property
    def directions_deg(self) -> tuple[float, ...]:
        """Directions at which the table holds values (all of them for 'mirror' and 'full')."""
        if self.coverage != 'single':
            return tuple(float(m) for m in self.grid_mu_deg[:-1])
        mu = float(self.mu_deg[0])
        return (mu,) if mu in (0.0, 180.0) or mu > 180.0 else (mu, 360.0 - mu)

    def transfer(self, omega_rad_s: ArrayLike, mu_deg: ArrayLike) -> np.ndarray:
        """Complex RAOs, array (6, N) (surge .. yaw), for frequencies (N,) and directions (N,) or scalar."""
        omega, mu = _query(omega_rad_s, mu_deg)
        if self.coverage == 'single':
            allowed = self.directions_deg
            mirrored = _match_single(mu, allowed, self.source) == 1
            if self.beam is not None:
                out = np.zeros((6, omega.size), dtype=complex)
                out[1:4] = self.beam.transfer(omega)
            else:
                iw, tw = _bracket(self.omega_rad_s, omega)
                out = self.grid[:, 0, iw] * (1.0 - tw) + self.grid[:, 0, iw + 1] * tw
                out = self._outside(out, omega)
            out[:, mirrored] *= MIRROR_SIGNS6[:, None]
            return out
        return self._outside(_bilinear(self.grid, self.grid_mu_deg, self.omega_rad_s, mu, omega), omega)

    def _outside(self, out: np.ndarray, omega: np.ndarray) -> np.ndarray:
        if not self.extrapolate:
            out[:, (omega < self.omega_rad_s[0]) | (omega > self.omega_rad_s[-1])] = 0.0
        return out


def is_directional_table(path: Path | str) -> bool:
    """True if the RAO file at ``path`` is a six-DoF directional table (its header names a column
    only such tables have), False for a v4 beam table."""
    return bool(set(_first_header(Path(path))) & (set(COLUMNS6) - set(COLUMNS)))


def load_directional_rao_table(path: Optional[Path | str] = None, extrapolate: bool = False
                               ) -> DirectionalRaoTable:
    """Read a six-DoF directional RAO table (default: the shipped one), or a v4 beam table as 90° only.

    File format (docs/rao.md): ``#`` comments, a header naming exactly :data:`COLUMNS6` (any order),
    one row per (frequency, direction) in any order, every direction with the same frequencies.
    """
    path = Path(path) if path is not None else config_dir() / DEFAULT_RAO6_FILE
    header = _first_header(path)
    six_dof_only = set(COLUMNS6) - set(COLUMNS)
    if header and not (set(header) & six_dof_only):
        beam = load_rao_table(path, extrapolate)
        return DirectionalRaoTable(beam.omega_rad_s, np.array([90.0]), 'single', np.empty(0),
                                   np.empty((6, 1, 0), dtype=complex), str(path), extrapolate, beam)
    _, rows = _read_rows(path, COLUMNS6, 'RAO')
    if not rows:
        raise RaoFormatError(f'{path}: no data rows')
    mu, coverage = _directions(rows, path)
    omega = _omega_levels(path, rows)
    index = _grid_index(path, rows, ('mu_deg', 'omega_rad_s'), 'RAO')
    values = np.empty((6, mu.size, omega.size), dtype=complex)
    for j, dof in enumerate(DOFS6):
        unit = math.pi / 180.0 if dof in _ROTATIONS6 else 1.0
        for a, m in enumerate(mu):
            for b, w in enumerate(omega):
                line_no, row = index[(m, w)]
                amp = row[_AMP_COLUMNS6[dof]]
                if amp < 0:
                    raise RaoFormatError(f'{path}:{line_no}: {_AMP_COLUMNS6[dof]} must be >= 0')
                values[j, a, b] = amp * unit * cmath.exp(1j * math.radians(row[f'{dof}_phase_deg']))
    if coverage == 'single':
        return DirectionalRaoTable(omega, mu, coverage, np.empty(0), values, str(path), extrapolate)
    grid_mu, grid = _circle_grid(mu, coverage, values, lambda v: v * MIRROR_SIGNS6[:, None, None])
    return DirectionalRaoTable(omega, mu, coverage, grid_mu, grid, str(path), extrapolate)


def incident_phase_factor(omega_rad_s: np.ndarray, mu_deg: np.ndarray, x_m: float, y_m: float) -> np.ndarray:
    """``exp(i k (x cos μ + y sin μ))``, deep water: the incident wave at (x, y) relative to the CoG (§12.2)."""
    k = np.asarray(omega_rad_s) ** 2 / GRAVITY_M_S2
    mu = np.radians(mu_deg)
    return cast(np.ndarray, np.exp(1j * k * (x_m * np.cos(mu) + y_m * np.sin(mu))))


@dataclass(frozen=True)
class NearFieldTable:
    """Total wave at points beside the side shell at the davit station (MODEL.md §12.4).

    ``transfer(omega, mu, side, d_m)`` gives the complex transfer functions of the surface elevation
    (m/m) and of the water velocity along +y at the surface ((m/s)/m), relative to the incident wave
    elevation at the CoG in the ``cos(ωt + ε + α)`` convention. Interpolation: linear in ω, μ
    (periodic) and d, on real and imaginary parts of ``T exp(-i k (x cos μ + y sin μ))``, the transfer
    function relative to the incident wave at the point; that part varies slowly, whereas the
    propagation phase from the CoG (k x_d ≈ 10 rad at 1 rad/s for the station 100 m aft) turns by
    radians between tabulated directions and frequencies. The factor is restored exactly.
    Outside the frequency range the end values of that local part are held (the wave does not stop
    there; at the low end it is the incident wave). ``d_m`` must lie within the tabulated distances.
    """

    omega_rad_s: np.ndarray      # (n,)
    mu_deg: np.ndarray           # directions in the file
    coverage: str
    grid_mu_deg: np.ndarray      # full circle closed at 360 (or the single direction and its mirror)
    distances_m: np.ndarray      # (p,) increasing
    station_x_m: float
    half_beam_m: float           # |y| = half_beam + d
    elevation: np.ndarray        # (2 sides, p, len(grid_mu_deg), n): local part, relative to the wave at the point
    velocity_y: np.ndarray       # same, (m/s)/m
    source: str = ''

    def point_y_m(self, side: str, d_m: float) -> float:
        return (1.0 if side == 'launch' else -1.0) * (self.half_beam_m + d_m)

    def transfer_local(self, omega_rad_s: ArrayLike, mu_deg: ArrayLike, side: str, d_m: float
                       ) -> tuple[np.ndarray, np.ndarray]:
        """Elevation and velocity_y transfer functions relative to the incident wave AT the point, (N,) each."""
        if side not in SIDES:
            raise ValueError(f'{self.source}: side must be one of {", ".join(SIDES)}, got {side!r}')
        d_lo, d_hi = float(self.distances_m[0]), float(self.distances_m[-1])
        if not d_lo <= d_m <= d_hi:
            raise ValueError(f'{self.source}: distance from the side shell {d_m:g} m is outside the table '
                             f'({d_lo:g}-{d_hi:g} m)')
        omega, mu = _query(omega_rad_s, mu_deg)
        s = SIDES.index(side)
        if self.distances_m.size == 1:
            p, tp = 0, 0.0
        else:
            ip, tpa = _bracket(self.distances_m, np.array([d_m]))
            p, tp = int(ip[0]), float(tpa[0])
        out = []
        for table in (self.elevation, self.velocity_y):
            pair = table[s, p:p + 2] if self.distances_m.size > 1 else table[s, :1]
            if self.coverage == 'single':
                which = _match_single(mu, tuple(self.grid_mu_deg), self.source)
                iw, tw = _bracket(self.omega_rad_s, omega)
                at = pair[:, which, iw] * (1.0 - tw) + pair[:, which, iw + 1] * tw
            else:
                at = _bilinear(pair, self.grid_mu_deg, self.omega_rad_s, mu, omega)
            out.append(at[0] * (1.0 - tp) + at[-1] * tp)
        return out[0], out[1]

    def transfer_local_tabulated(self, omega_rad_s: ArrayLike, mu_deg: ArrayLike, side: str
                                 ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`transfer_local` at every tabulated distance at once, (p, N) each: one interpolation
        per table instead of one per distance (the same values: there the distance weight is 0 or 1)."""
        if side not in SIDES:
            raise ValueError(f'{self.source}: side must be one of {", ".join(SIDES)}, got {side!r}')
        omega, mu = _query(omega_rad_s, mu_deg)
        s = SIDES.index(side)
        out = []
        for table in (self.elevation, self.velocity_y):
            if self.coverage == 'single':
                which = _match_single(mu, tuple(self.grid_mu_deg), self.source)
                iw, tw = _bracket(self.omega_rad_s, omega)
                out.append(table[s][:, which, iw] * (1.0 - tw) + table[s][:, which, iw + 1] * tw)
            else:
                out.append(_bilinear(table[s], self.grid_mu_deg, self.omega_rad_s, mu, omega))
        return out[0], out[1]

    def transfer(self, omega_rad_s: ArrayLike, mu_deg: ArrayLike, side: str, d_m: float
                 ) -> tuple[np.ndarray, np.ndarray]:
        """Elevation (m/m) and velocity_y ((m/s)/m) relative to the incident wave at the CoG, (N,) each."""
        omega, mu = _query(omega_rad_s, mu_deg)
        elevation, velocity = self.transfer_local(omega, mu, side, d_m)
        factor = incident_phase_factor(omega, mu, self.station_x_m, self.point_y_m(side, d_m))
        return elevation * factor, velocity * factor


def load_near_field_table(path: Optional[Path | str] = None) -> NearFieldTable:
    """Read a near-field transfer-function table (default: the shipped one); format in docs/rao.md."""
    path = Path(path) if path is not None else config_dir() / DEFAULT_NEAR_FIELD_FILE
    _, rows = _read_rows(path, NEAR_FIELD_COLUMNS, 'near-field', text_columns=('side',))
    if not rows:
        raise RaoFormatError(f'{path}: no data rows')
    station = rows[0][1]['x_m']
    half_beam = abs(rows[0][1]['y_m']) - rows[0][1]['d_m']
    for line_no, row in rows:
        if row['side'] not in SIDES:
            raise RaoFormatError(f"{path}:{line_no}: column 'side': {row['side']!r} is not one of "
                                 f"{', '.join(SIDES)}")
        if row['d_m'] <= 0:
            raise RaoFormatError(f'{path}:{line_no}: d_m must be > 0 (distance from the side shell)')
        if row['x_m'] != station:
            raise RaoFormatError(f'{path}:{line_no}: x_m {row["x_m"]:g} differs from the station '
                                 f'{station:g} m of line {rows[0][0]} (one station per table)')
        sign = 1.0 if row['side'] == 'launch' else -1.0
        if not (sign * row['y_m'] > 0 and abs(abs(row['y_m']) - row['d_m'] - half_beam) <= 1e-6):
            raise RaoFormatError(f"{path}:{line_no}: y_m {row['y_m']:g} does not match side {row['side']} "
                                 f"and d_m {row['d_m']:g} (|y_m| - d_m = {half_beam:g} m on line {rows[0][0]})")
    mu, coverage = _directions(rows, path)
    omega = _omega_levels(path, rows)
    index = _grid_index(path, rows, ('mu_deg', 'side', 'd_m', 'omega_rad_s'), 'near-field')
    distances = np.array(sorted({r['d_m'] for _, r in rows}))
    shape = (2, distances.size, mu.size, omega.size)
    elevation, velocity = np.empty(shape, dtype=complex), np.empty(shape, dtype=complex)
    for s, side in enumerate(SIDES):
        y_sign = 1.0 if side == 'launch' else -1.0
        for p, d in enumerate(distances):
            for a, m in enumerate(mu):
                _, row_list = zip(*(index[(m, side, d, w)] for w in omega))
                e = np.array([complex(r['elevation_re'], r['elevation_im']) for r in row_list])
                v = np.array([complex(r['velocity_y_re_m_s_per_m'], r['velocity_y_im_m_s_per_m']) for r in row_list])
                local = 1.0 / incident_phase_factor(omega, np.full(omega.size, m), station, y_sign * (half_beam + d))
                elevation[s, p, a], velocity[s, p, a] = e * local, v * local

    def mirror(values: np.ndarray, sign: float) -> np.ndarray:
        return sign * values[::-1]   # the far side at -mu is the launch side at mu, and vice versa

    if coverage == 'single':
        m0 = float(mu[0])
        if 0.0 < m0 < 180.0:
            grid_mu = np.array([m0, 360.0 - m0])
            elevation = np.concatenate([elevation, mirror(elevation, 1.0)], axis=2)
            velocity = np.concatenate([velocity, mirror(velocity, -1.0)], axis=2)
        else:
            grid_mu = mu
    else:
        grid_mu, elevation = _circle_grid(mu, coverage, elevation, lambda v: mirror(v, 1.0))
        _, velocity = _circle_grid(mu, coverage, velocity, lambda v: mirror(v, -1.0))
    return NearFieldTable(omega, mu, coverage, grid_mu, distances, float(station), float(half_beam),
                          elevation, velocity, str(path))
