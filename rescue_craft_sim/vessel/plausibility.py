"""Physical plausibility of FPSO CoG motion samples (pure core: no rclpy).

A motion sample that no FPSO in any sea of MODEL.md §2 could produce — sway of 1e6 m, a
roll rate of 10 rad/s — is a broken sensor, a unit error or a spoofed publisher, and must
never feed a GO. :class:`MotionBounds` holds one symmetric bound per
quantity (``|value| <= bound``) from ``config/plausibility.yaml``; :class:`MotionPlausibility`
says which bounds a sample breaks and counts, per bound, how often.

The bounds are a garbage filter, not an operating limit: each is 10 × the significant
amplitude (2 √m_n of the response spectrum) of the largest sea state of the table (sea
state 9: Hs 14 m, Tp 20 s, ITTC) through the shipped RAO table, rounded up to two
significant figures. :func:`significant_motion_amplitudes` recomputes those figures (and
``python -m rescue_craft_sim.vessel.plausibility`` prints them), so the YAML's numbers can be
checked against their source, and re-derived for another hull's RAOs.

Quantities and units: sway η2 and heave η3 (m, from the mean position), roll η4 (rad);
their rates (m/s, rad/s) and accelerations (m/s², rad/s²) — the tuples the motion input
hands to the core: ``(sway, heave, roll)`` for displacement, velocity and acceleration.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence, Tuple, cast

from rescue_craft_sim.settings.config_io import ParameterError, config_dir, from_mapping, load_yaml

if TYPE_CHECKING:   # annotations only: numpy and the tables load when the bounds are derived
    from numpy.typing import ArrayLike

    from rescue_craft_sim.sea.sea_states import SeaState
    from rescue_craft_sim.vessel.rao import RaoTable

DOFS = ('sway', 'heave', 'roll')
KINDS = ('displacement', 'velocity', 'acceleration')


def _bound(unit: str, source: str) -> Any:
    """A required, positive bound field (no default: the YAML is the one source of numbers)."""
    return dataclasses.field(metadata={'kind': 'float', 'unit': unit, 'source': source,
                                       'min': 0.0, 'max': None, 'min_exclusive': True})


@dataclass(frozen=True)
class MotionBounds:
    """|value| <= bound for each FPSO CoG quantity (config/plausibility.yaml)."""

    sway_m: float = _bound('m', 'sway displacement from the mean position')
    heave_m: float = _bound('m', 'heave displacement from the still-water position')
    roll_rad: float = _bound('rad', 'roll angle')
    sway_rate_m_s: float = _bound('m/s', 'sway velocity')
    heave_rate_m_s: float = _bound('m/s', 'heave velocity')
    roll_rate_rad_s: float = _bound('rad/s', 'roll rate')
    sway_accel_m_s2: float = _bound('m/s^2', 'sway acceleration')
    heave_accel_m_s2: float = _bound('m/s^2', 'heave acceleration')
    roll_accel_rad_s2: float = _bound('rad/s^2', 'roll acceleration')

    def names(self) -> Tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(self))

    def unit(self, name: str) -> str:
        return cast(str, next(f.metadata['unit'] for f in dataclasses.fields(self) if f.name == name))

    def violation(self, row: Sequence[float]) -> Optional[str]:
        """None, or the reason of the first bound a ``(t_s, d3, v3, a3)`` row breaks (the
        row layout of the advisor's motion window; uncounted: for a caller that counts)."""
        for index, name in enumerate(BOUND_NAMES.values(), start=1):
            value = float(row[index])
            limit = getattr(self, name)
            if not abs(value) <= limit:  # NaN breaks it too
                return Violation(name, value, limit, self.unit(name)).reason
        return None


# (kind, dof) -> field name of MotionBounds, in the order a sample is checked.
BOUND_NAMES: Dict[Tuple[str, str], str] = {
    ('displacement', 'sway'): 'sway_m', ('displacement', 'heave'): 'heave_m',
    ('displacement', 'roll'): 'roll_rad',
    ('velocity', 'sway'): 'sway_rate_m_s', ('velocity', 'heave'): 'heave_rate_m_s',
    ('velocity', 'roll'): 'roll_rate_rad_s',
    ('acceleration', 'sway'): 'sway_accel_m_s2', ('acceleration', 'heave'): 'heave_accel_m_s2',
    ('acceleration', 'roll'): 'roll_accel_rad_s2',
}

DEFAULT_FILE = 'plausibility.yaml'


def load_motion_bounds(path: Optional[Path | str] = None) -> MotionBounds:
    """Bounds from ``path`` (default config/plausibility.yaml); a missing, unknown, non-numeric
    or non-positive key is a ParameterError naming the file and the key."""
    path = Path(path) if path is not None else config_dir() / DEFAULT_FILE
    data = load_yaml(path)
    extra = sorted(set(data) - {'bounds'})
    if extra or not isinstance(data.get('bounds'), dict):
        raise ParameterError(f'{path}: needs exactly one mapping "bounds" of name: value'
                             + (f' (unknown key {extra[0]!r})' if extra else ''))
    return from_mapping(MotionBounds, data['bounds'], f'{path}: bounds')


@dataclass(frozen=True)
class Violation:
    """One bound a sample breaks: the bound's name, the value, the bound and its unit."""

    bound: str
    value: float
    limit: float
    unit: str

    @property
    def reason(self) -> str:
        if not math.isfinite(self.value):
            return f'{self.bound} is not finite ({self.value})'
        return (f'|{self.bound}| = {self.value:.6g} {self.unit} exceeds the plausibility bound '
                f'{self.limit:g} {self.unit}')


class MotionPlausibility:
    """Checks FPSO CoG samples against :class:`MotionBounds` and counts what it rejects.

    ``check(displacement, velocity, acceleration)`` returns the list of broken bounds (empty:
    plausible). ``counts[bound]`` is how many samples broke that bound (a sample breaking
    two counts once under each), ``rejected`` how many samples broke at least one,
    ``checked`` how many were looked at; ``last_violation`` the first bound of the latest
    rejected sample (for a STALE reason).
    """

    def __init__(self, bounds: Optional[MotionBounds] = None) -> None:
        self.bounds = bounds if bounds is not None else load_motion_bounds()
        self.counts: Dict[str, int] = {name: 0 for name in self.bounds.names()}
        self.checked = 0
        self.rejected = 0
        self.last_violation: Optional[Violation] = None

    def violations(self, displacement: Sequence[float], velocity: Sequence[float],
                   acceleration: Sequence[float]) -> List[Violation]:
        """The bounds this sample breaks (no counting). NaN/inf break their bound."""
        found: List[Violation] = []
        for kind, values in zip(KINDS, (displacement, velocity, acceleration)):
            values = list(values)
            if len(values) != 3:
                raise ValueError(f'{kind} must have 3 components (sway, heave, roll), got {len(values)}')
            for dof, raw in zip(DOFS, values):
                name = BOUND_NAMES[(kind, dof)]
                limit = getattr(self.bounds, name)
                value = float(raw)
                if not abs(value) <= limit:  # written so that NaN breaks it too
                    found.append(Violation(name, value, limit, self.bounds.unit(name)))
        return found

    def check(self, displacement: Sequence[float], velocity: Sequence[float],
              acceleration: Sequence[float]) -> List[Violation]:
        """:meth:`violations`, counted."""
        found = self.violations(displacement, velocity, acceleration)
        self.checked += 1
        if found:
            self.rejected += 1
            for violation in found:
                self.counts[violation.bound] += 1
            self.last_violation = found[0]
        return found

    def is_plausible(self, displacement: Sequence[float], velocity: Sequence[float],
                     acceleration: Sequence[float]) -> bool:
        """:meth:`check` as a yes/no (still counted)."""
        return not self.check(displacement, velocity, acceleration)

    def counters(self) -> Dict[str, int]:
        """Counters for diagnostics: ``implausible_samples`` and ``implausible.<bound>``."""
        out = {'plausibility_checked': self.checked, 'implausible_samples': self.rejected}
        out.update({f'implausible.{name}': count for name, count in self.counts.items()})
        return out


# --------------------------------------------------------------------------- derivation

def significant_motion_amplitudes(sea: Optional[SeaState] = None, rao: Optional[RaoTable] = None,
                                  omega_rad_s: Optional[ArrayLike] = None) -> Dict[str, float]:
    """2 √m_n of the FPSO CoG response spectra |H_j|² S(ω) in ``sea`` (default: sea state 9
    of the table, ITTC), per bound name: n = 0, 2, 4 for displacement, rate, acceleration."""
    import numpy as np

    from rescue_craft_sim.vessel.rao import load_rao_table
    from rescue_craft_sim.sea.sea_states import sea_state_by_number
    from rescue_craft_sim.sea.spectra import spectrum_of

    sea = sea if sea is not None else sea_state_by_number(9)
    rao = rao if rao is not None else load_rao_table()
    omega = np.linspace(float(rao.omega_rad_s[0]), float(rao.omega_rad_s[-1]), 4000) \
        if omega_rad_s is None else np.asarray(omega_rad_s, dtype=float)
    response = np.abs(rao.transfer(omega)) ** 2 * spectrum_of(sea, omega)
    out = {}
    for (kind, dof), name in BOUND_NAMES.items():
        order = 2 * KINDS.index(kind)
        m_n = float(np.trapezoid(omega ** order * response[DOFS.index(dof)], omega))
        out[name] = 2.0 * math.sqrt(m_n)
    return out


def round_up_2sf(value: float) -> float:
    """``value`` rounded up to two significant figures (a bound never shrinks by rounding)."""
    if value <= 0:
        return value
    scale = 10.0 ** (math.floor(math.log10(value)) - 1)
    return math.ceil(round(value / scale, 9)) * scale


def derived_bounds(factor: float = 10.0, sea: Optional[SeaState] = None,
                   rao: Optional[RaoTable] = None) -> Dict[str, float]:
    """``factor`` × :func:`significant_motion_amplitudes`, rounded up to 2 significant figures."""
    return {name: float(f'{round_up_2sf(factor * value):.2g}')
            for name, value in significant_motion_amplitudes(sea, rao).items()}


if __name__ == '__main__':  # print the derivation next to the shipped bounds
    shipped = load_motion_bounds()
    significant = significant_motion_amplitudes()
    derived = derived_bounds()
    print(f'{"bound":<20} {"SS9 significant":>16} {"10x, rounded up":>16} {"shipped":>10}')
    for name, value in significant.items():
        print(f'{name:<20} {value:16.4g} {derived[name]:16.4g} {getattr(shipped, name):10.4g}')
