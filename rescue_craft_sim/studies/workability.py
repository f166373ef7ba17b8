"""Workability study: sea states × designs × seeds → exceedance probabilities, decisions and
the workability weighted by the sea-state probabilities (MODEL.md §2, §8).

A *cell* is one (study variant, design, sea state). Each cell runs one ensemble with the
same seeds (:func:`rescue_craft_sim.craft.simulation.simulate_ensemble`); its peaks are cached as JSON
in ``<out>/cells/`` under a key made of everything that determines them (design, sea state,
overrides, seeds, model version), so an interrupted study resumes where it stopped and a
changed input is never served from a stale cache. Cells run in parallel processes (one
numba thread each); every number in the tables comes from these peaks through the same
:func:`~rescue_craft_sim.decision.prediction.summarise_ensemble` and
:func:`~rescue_craft_sim.decision.advisory.decide` as the live advisor.

Workability = Σ probability of the sea states whose decision is GO / Σ probability of the
sea states studied (also given counting CAUTION as workable). It needs the table's sea
states; a user's Hs-Tp grid has no probabilities and gets none.
"""
from __future__ import annotations

import csv
import dataclasses
import hashlib
import json
import math
import multiprocessing
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from rescue_craft_sim import MODEL_VERSION
from rescue_craft_sim.decision.advisory import decide
from rescue_craft_sim.decision.levels import Level
from rescue_craft_sim.settings.choices import STUDIES  # its home is the light choices module (the CLI's parser)
from rescue_craft_sim.settings.config_io import ParameterError
from rescue_craft_sim.decision.limits import JUDGED_STATUSES, LimitPolicy
from rescue_craft_sim.decision.prediction import policy_minimum_runs_for_go, summarise_ensemble
from rescue_craft_sim.sea.sea_states import SeaState, load_sea_state_table, sea_state_key
from rescue_craft_sim.craft.parameters import load_launch_config
from rescue_craft_sim.studies.cluster import dask_client, map_on_cluster
from rescue_craft_sim.studies.polar import direction_label, direction_name

# The sensitivity study (docs/studies/sensitivity/sensitivity.md): each variant moves ONE uncertain
# input from the shipped configuration, to the other end of its plausible range.
SENSITIVITY_VARIANTS = (
    ('added_mass_momentum', 'added mass: momentum form (V-bottom)', {'craft': {'added_mass': 'momentum'}}),
    ('added_mass_none', 'added mass: none (reference study)', {'craft': {'added_mass': 'none'}}),
    ('slam_coef_x10', 'slamming coefficient 0.2 (x10)', {'craft': {'slamming_coefficient': 0.2}}),
    ('painter_on', 'painter line on', {'restraints': {'painter_line': True}}),
    ('davit_friction', 'davit friction, swing damping +0.05', {'restraints': {'davit_friction_damping_ratio': 0.05}}),
    ('gusts_x0', 'steady wind (no gusts)', {'environment': {'gust_std_factor': 0.0}}),
    ('gusts_x2', 'gust std x2', {'environment': {'gust_std_factor': 2.0}}),
    ('fender_soft', 'fender stiffness x0.5', {'fender': {'stiffness_n_m': 1.25e6}}),
    ('fender_stiff', 'fender stiffness x2', {'fender': {'stiffness_n_m': 5.0e6}}),
    ('release_1s', 'hook release 1 s after contact', {'sequence': {'release_after_contact_s': 1.0}}),
    ('release_6s', 'hook release 6 s after contact', {'sequence': {'release_after_contact_s': 6.0}}),
    ('rao_roll5pct', 'RAO table: roll damping 5 % (user file)',
     {'fpso': {'rao_file': 'rao/generic_fpso_beam_seas_roll5pct.rao'}}),
)


@dataclass(frozen=True)
class Variant:
    """One configuration of a study: a label and the overrides for load_launch_config."""

    name: str
    label: str
    overrides: Mapping[str, Mapping[str, Any]] = field(default_factory=dict, compare=False)
    """Not part of equality/hash (a dict is unhashable): variant names are unique in a study."""
    direction_deg: Optional[float] = field(default=None, compare=False)
    """The wind sea's relative direction, deg, of a directional study's variant (None: not one)."""
    spreading_n: Optional[float] = field(default=None, compare=False)


# The sensitivity study in directional seas (docs/studies/sensitivity_directional/sensitivity.md):
# its baseline is MODEL.md §12.2's wind sea, not v4's worst case: beam from the launch side (90°),
# cos^4 spreading, the incident wave at the craft, the davit at the shipped station (-100 m).
# Each variant moves ONE directional input from that baseline.
DIRECTIONAL_BASELINE_WAVES: Mapping[str, Any] = {'direction_deg': 90.0, 'spreading_n': 4.0}
SENSITIVITY_DIRECTIONAL_VARIANTS = (
    # a turret-moored unit weathervanes: the wind sea comes from within some 30° of the bow, so a
    # beam sea is turned 30° either way (forward and abaft the beam) and to the head sea itself
    ('dir_60', 'wind sea from 60° (30° forward of the beam)', {'waves': {'direction_deg': 60.0}}),
    ('dir_120', 'wind sea from 120° (30° abaft the beam)', {'waves': {'direction_deg': 120.0}}),
    ('dir_0', 'head sea (0°)', {'waves': {'direction_deg': 0.0}}),
    # spreading: n = 2 a broad young wind sea, n = 10 the swell's value (DNV-RP-C205 >= 6),
    # long-crested the v4 limit (MODEL.md §12.2)
    ('spread_2', 'spreading cos^2', {'waves': {'spreading_n': 2.0}}),
    ('spread_10', 'spreading cos^10', {'waves': {'spreading_n': 10.0}}),
    ('long_crested', 'long-crested (the v4 sea)', {'waves': {'spreading_n': None}}),
    # the station is an ASSUMPTION (MODEL.md §12.1): half-way to amidships, and further aft
    ('station_m50', 'davit station -50 m', {'fpso': {'davit_station_m': -50.0}}),
    ('station_m150', 'davit station -150 m', {'fpso': {'davit_station_m': -150.0}}),
    # MODEL.md §12.4's two options: the hull's diffracted and radiated wave (BEM) at the craft
    ('near_field_bem', 'near field: BEM wave at the craft', {'waves': {'near_field': 'bem'}}),
)


def _directional_variant(name: str, label: str, overrides: Mapping[str, Mapping[str, Any]]) -> Variant:
    """One variant of the directional sensitivity study: the baseline sea under its own overrides."""
    merged: Dict[str, Dict[str, Any]] = {'waves': dict(DIRECTIONAL_BASELINE_WAVES)}
    for section, values in overrides.items():
        merged.setdefault(section, {}).update(values)
    waves = merged['waves']
    return Variant(name, label, merged, float(waves['direction_deg']), waves['spreading_n'])


def study_variants(study: str, constant_tension_speed_m_min: float = 120.0) -> List[Variant]:
    """The configurations an appendix study compares (the reference study's, MODEL.md §8).

    Override keys are those of config/wire.yaml and config/winch.yaml.
    """
    if study == 'baseline':
        return [Variant('baseline', 'baseline (config/ as shipped)')]
    if study == 'shock_absorber':   # the reference study compared it at a 0.5 m/s pay-out
        slow = {'winch': {'payout_speed_m_s': 0.5}}
        return [Variant('absorber_on', 'shock absorber on, pay-out 0.5 m/s',
                        {'wire': {'shock_absorber': True}, **slow}),
                Variant('absorber_off', 'shock absorber off, pay-out 0.5 m/s',
                        {'wire': {'shock_absorber': False}, **slow})]
    if study == 'payout_speed':
        return [Variant('payout_0.5', 'pay-out 0.5 m/s', {'winch': {'payout_speed_m_s': 0.5}}),
                Variant('payout_0.8', 'pay-out 0.8 m/s', {'winch': {'payout_speed_m_s': 0.8}})]
    if study == 'constant_tension':
        if not (constant_tension_speed_m_min > 0 and math.isfinite(constant_tension_speed_m_min)):
            raise ParameterError(f'--ct-speed-m-min must be > 0, got {constant_tension_speed_m_min}')
        speed = constant_tension_speed_m_min / 60.0
        return [Variant('payout_then_brake', 'pay-out then brake', {'winch': {'mode': 'payout_then_brake'}}),
                Variant('constant_tension', f'constant tension ({constant_tension_speed_m_min:g} m/min)',
                        {'winch': {'mode': 'constant_tension', 'constant_tension_speed_m_s': speed}})]
    if study == 'sensitivity':
        return [Variant('baseline', 'baseline (config/ as shipped)')] + [
            Variant(name, label, overrides) for name, label, overrides in SENSITIVITY_VARIANTS]
    if study == 'sensitivity_directional':
        return [_directional_variant('baseline', 'baseline: beam sea (90°), cos^4, incident wave, station -100 m',
                                     {})] + [
            _directional_variant(name, label, overrides)
            for name, label, overrides in SENSITIVITY_DIRECTIONAL_VARIANTS]
    raise ParameterError(f'study {study!r} is not one of {STUDIES}')


def with_user_overrides(variants: Sequence[Variant],
                        overrides: Mapping[str, Mapping[str, Any]]) -> List[Variant]:
    """The variants with the user's model-parameter overrides (``--set``) under each one's own.

    A key that a variant itself sets is refused (the study compares that key's values, so
    the user's value would be silently lost in some variants)."""
    if not overrides:
        return list(variants)
    out = []
    for variant in variants:
        merged = {section: dict(values) for section, values in overrides.items()}
        for section, values in variant.overrides.items():
            for key, value in values.items():
                if key in merged.get(section, {}):
                    raise ParameterError(f'--set {section}.{key}: the study variant {variant.name!r} sets it '
                                         f'(to {value!r}); choose another --study or drop the --set')
                merged.setdefault(section, {})[key] = value
        out.append(dataclasses.replace(variant, overrides=merged))
    return out


def with_directions(variants: Sequence[Variant], directions_deg: Sequence[float],
                    spreading_n: Optional[float] = None) -> List[Variant]:
    """Each variant at each relative direction of the wind sea (the operability polar,
    MODEL.md §12.7): ``waves.direction_deg`` and ``waves.spreading_n`` set under the
    variant's own overrides (None: long-crested). The wind follows the wind sea's direction
    (``waves.wind_direction_deg`` null, MODEL.md §12.2) unless the user sets it."""
    out = []
    for variant in variants:
        for direction in directions_deg:
            waves = {'direction_deg': float(direction), 'spreading_n': spreading_n}
            overrides = {section: dict(values) for section, values in variant.overrides.items()}
            for key in waves:
                if key in overrides.get('waves', {}):
                    raise ParameterError(f'--directions: the study variant {variant.name!r} sets waves.{key}')
            overrides.setdefault('waves', {}).update(waves)
            name = direction_name(direction, spreading_n)
            label = direction_label(direction, spreading_n)
            if variant.name != 'baseline':
                name, label = f'{variant.name}_{name}', f'{variant.label}, {label}'
            out.append(Variant(name, label, overrides, float(direction), spreading_n))
    return out


@dataclass(frozen=True)
class Cell:
    variant: Variant
    design: str
    sea_key: str
    sea: SeaState
    config_digest: str = ''
    """Hash of the full launch configuration and the RAO table the cell runs with."""
    operation: str = 'launch'
    """'launch' or 'recovery' (MODEL.md §13; docs/recovery.md)."""

    def cache_key(self, seeds: Sequence[int], config_dir: Optional[str]) -> str:
        key: Dict[str, Any] = {'design': self.design, 'sea': _sea_dict(self.sea),
                               'overrides': self.variant.overrides, 'seeds': list(seeds),
                               'model_version': MODEL_VERSION, 'config_dir': config_dir or '',
                               'config': self.config_digest}
        if self.operation != 'launch':   # a launch's key as before: its cached cells stay valid
            key['operation'] = self.operation
        return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]

    def file_stem(self, seeds: Sequence[int], config_dir: Optional[str]) -> str:
        operation = '' if self.operation == 'launch' else f'{self.operation}_'
        return f'{operation}{self.variant.name}_{self.design}_{self.sea_key}_{self.cache_key(seeds, config_dir)}'


def _sea_dict(sea: SeaState) -> Dict[str, Any]:
    return {'name': sea.name, 'hs_m': sea.hs_m, 'tp_s': sea.tp_s, 'wind_mean_kn': sea.wind_mean_kn,
            'wind_std_kn': sea.wind_std_kn, 'spectrum': sea.spectrum, 'gamma': sea.gamma,
            'probability_pct': sea.probability_pct}


def parse_sea_state_list(text: str) -> List[str]:
    """'1-8', '2,4,6' or '3-5,7' → ['1', ..]."""
    numbers: List[str] = []
    for part in str(text).split(','):
        part = part.strip()
        if not part:
            continue
        if '-' in part:
            low, high = part.split('-', 1)
            try:
                numbers += [str(n) for n in range(int(low), int(high) + 1)]
            except ValueError:
                raise ParameterError(f'--sea-states: cannot read range {part!r}') from None
        else:
            numbers.append(part)
    if not numbers:
        raise ParameterError('--sea-states: no sea state given')
    return numbers


def table_sea_states(numbers: Sequence[str], table_path: Optional[Path] = None,
                     spectrum: str = 'ittc', gamma: float = 3.3) -> List[Tuple[str, SeaState]]:
    table = load_sea_state_table(table_path)
    out: List[Tuple[str, SeaState]] = []
    for n in numbers:
        key = sea_state_key(n)   # 0 names row "0-1", table key 1 (as --sea-state does)
        if key not in table:
            raise ParameterError(f'--sea-states: unknown sea state {n!r} (known: {", ".join(table)}; '
                                 '0 names 1)')
        if f'ss{key}' not in dict(out):   # "0-1" reads as 0 and 1: one row, studied once
            out.append((f'ss{key}', table[key].with_changes(spectrum=spectrum, gamma=gamma)))
    return out


def grid_sea_states(hs_values: Sequence[float], tp_values: Sequence[float],
                    wind_kn: Optional[float] = None, table_path: Optional[Path] = None) -> List[Tuple[str, SeaState]]:
    """A user's Hs × Tp grid. Wind: ``wind_kn`` if given, else that of the table's sea state
    whose mean Hs is nearest (an assumption, documented in docs/decision.md)."""
    table = [s for s in load_sea_state_table(table_path).values()]
    out = []
    for hs in hs_values:
        nearest = min(table, key=lambda s: abs(s.hs_m - hs))
        for tp in tp_values:
            wind = nearest.wind_mean_kn if wind_kn is None else wind_kn
            std = nearest.wind_std_kn if wind_kn is None else 0.0
            sea = SeaState(hs_m=float(hs), tp_s=float(tp), wind_mean_kn=wind, wind_std_kn=std,
                           name=f'Hs {hs:g} m Tp {tp:g} s')
            out.append((f'hs{hs:g}_tp{tp:g}', sea))
    return out


# --------------------------------------------------------------------------- running

def _peaks_to_dict(peaks: Any) -> Dict[str, Any]:
    if hasattr(peaks, 'to_dict'):
        return peaks.to_dict()
    return dict(vars(peaks))


def _init_worker() -> None:
    try:  # one numba thread per process: the processes share the cores
        # lazy: numba only in a worker process
        import numba
        numba.set_num_threads(1)
    except Exception:  # noqa: BLE001 - numba absent or fixed thread count: run as is
        pass


def run_cell(task: Tuple[Cell, Tuple[int, ...], Optional[str]]) -> Tuple[Cell, List[Dict[str, Any]], float]:
    """Simulate one cell (in a worker process). Returns the peaks as plain dicts."""
    cell, seeds, config_dir = task
    # lazy: numba loads in the process that simulates (a --scheduler client does not)
    from rescue_craft_sim.craft.simulation import simulate_ensemble
    started = time.perf_counter()
    config = load_launch_config(cell.design, config_dir, overrides=dict(cell.variant.overrides) or None)
    if cell.operation == 'launch':
        peaks = simulate_ensemble(config, cell.sea, list(seeds))
        return cell, [_peaks_to_dict(p) for p in peaks], time.perf_counter() - started
    # a recovery: its peaks, with its own outcome beside them (re-contacts, snaps, the DNV check)
    results = simulate_ensemble(config, cell.sea, list(seeds), operation=cell.operation)
    return cell, [{**_peaks_to_dict(r.peaks), 'recovery': r.recovery.to_dict()} for r in results], \
        time.perf_counter() - started


class Progress:
    """A one-line progress bar on stderr."""

    def __init__(self, total: int, stream=None) -> None:
        self.total, self.done, self.started = total, 0, time.perf_counter()
        self.stream = stream if stream is not None else sys.stderr

    def step(self, label: str, cached: bool = False) -> None:
        self.done += 1
        width = 30
        filled = int(round(width * self.done / max(self.total, 1)))
        elapsed = time.perf_counter() - self.started
        eta = elapsed / self.done * (self.total - self.done) if self.done else 0.0
        end = '\n' if (self.done == self.total or not self.stream.isatty()) else ''
        self.stream.write(f'\r[{"#" * filled}{"." * (width - filled)}] {self.done}/{self.total} cells '
                          f'{elapsed:.0f} s elapsed, ~{eta:.0f} s left  {label}{" (cached)" if cached else ""}'
                          f'\x1b[K{end}' if self.stream.isatty() else
                          f'[{self.done}/{self.total}] {label}{" (cached)" if cached else ""} '
                          f'{elapsed:.0f} s{end}')
        self.stream.flush()


def run_cells(cells: Sequence[Cell], seeds: Sequence[int], out_dir: Path, *,
              workers: int = 1, config_dir: Optional[str] = None,
              progress: Optional[Progress] = None,
              scheduler: Optional[str] = None) -> Dict[Cell, List[Dict[str, Any]]]:
    """Peaks of every cell: from the cache where present, simulated otherwise (in parallel:
    a local process pool of ``workers``, or on Dask with ``scheduler`` 'local' or
    'tcp://host:port', see :mod:`rescue_craft_sim.studies.cluster`). A cell is cached as soon as it
    finishes, so an interrupted study resumes where it stopped."""
    cache = Path(out_dir) / 'cells'
    cache.mkdir(parents=True, exist_ok=True)
    seeds = tuple(int(s) for s in seeds)
    results: Dict[Cell, List[Dict[str, Any]]] = {}
    todo = []
    for cell in cells:
        path = cache / f'{cell.file_stem(seeds, config_dir)}.json'
        if path.is_file():
            try:
                results[cell] = json.loads(path.read_text(encoding='utf-8'))['peaks']
                if progress:
                    progress.step(f'{cell.variant.name} {cell.design} {cell.sea_key}', cached=True)
                continue
            except (ValueError, KeyError):
                pass  # a damaged cache file (e.g. killed mid-write before rename): redo the cell
        todo.append((cell, seeds, config_dir))

    def store(cell: Cell, peaks: List[Dict[str, Any]], wall_s: float) -> None:
        path = cache / f'{cell.file_stem(seeds, config_dir)}.json'
        tmp = path.with_suffix('.tmp')
        tmp.write_text(json.dumps({'cell': {'variant': cell.variant.name, 'design': cell.design,
                                            'sea_key': cell.sea_key, 'sea': _sea_dict(cell.sea),
                                            'overrides': cell.variant.overrides},
                                   'seeds': list(seeds), 'model_version': MODEL_VERSION,
                                   'wall_time_s': wall_s, 'peaks': peaks}), encoding='utf-8')
        os.replace(tmp, path)  # atomic: a killed study never leaves a half cell behind
        results[cell] = peaks
        if progress:
            progress.step(f'{cell.variant.name} {cell.design} {cell.sea_key}')

    if scheduler is not None and todo:
        with dask_client(scheduler, workers) as client:
            map_on_cluster(client, run_cell, todo, on_result=lambda _index, result: store(*result),
                           label=lambda i: todo[i][0].sea_key, progress_lines=progress is None)
    elif workers <= 1 or len(todo) <= 1:
        for task in todo:
            store(*run_cell(task))
    else:
        context = multiprocessing.get_context('spawn')  # numba's threads do not survive fork
        with context.Pool(min(workers, len(todo)), initializer=_init_worker) as pool:
            for cell, peaks, wall_s in pool.imap_unordered(run_cell, todo):
                store(cell, peaks, wall_s)
    return results


# --------------------------------------------------------------------------- tables

def summarise(cells: Sequence[Cell], results: Mapping[Cell, List[Dict[str, Any]]],
              policy: LimitPolicy, seeds: Sequence[int]) -> List[Dict[str, Any]]:
    """One row per cell: exceedance probabilities and bounds of every criterion, decision."""
    rows = []
    for cell in cells:
        peaks = [SimpleNamespace(**p) for p in results[cell]]
        prediction = summarise_ensemble(peaks, policy, cell.design, cell.sea, seeds, operation=cell.operation)
        decision = decide(prediction, policy)
        row: Dict[str, Any] = {
            'variant': cell.variant.name, 'variant_label': cell.variant.label, 'design': cell.design,
            **({} if cell.variant.direction_deg is None else
               {'direction_deg': cell.variant.direction_deg, 'spreading_n': cell.variant.spreading_n}),
            'sea_key': cell.sea_key,
            'sea_state': cell.sea_key[2:] if cell.sea_key.startswith('ss') else '',
            'hs_m': cell.sea.hs_m, 'tp_s': cell.sea.tp_s, 'wind_mean_kn': cell.sea.wind_mean_kn,
            'probability_pct': cell.sea.probability_pct, 'n_runs': prediction.n_runs,
            'n_valid': prediction.n_valid, 'n_failed': prediction.n_runs - prediction.n_valid,
            'decision': decision.level,
            'limiting_criterion': decision.limiting or '', 'reason': decision.reason,
            'ensemble_too_small': decision.ensemble_too_small,
            'min_runs_for_go': policy_minimum_runs_for_go(policy, cell.design),
            'nogo_probability': policy.nogo_probability,
        }
        if cell.operation != 'launch':   # a launch's rows as before
            row.update(_recovery_columns(cell.operation, peaks))
        valid = [p for p in peaks if p.status in JUDGED_STATUSES]
        for key in ('slack_events', 'snap_events', 'collision_count', 'constant_tension_saturated_s'):
            values = [float(getattr(p, key)) for p in valid if hasattr(p, key)]
            row[f'{key}.mean'] = sum(values) / len(values) if values else None  # what the appendix studies compare
        for name, item in prediction.criteria.items():
            row[f'{name}.p_exceed'] = item.p_exceed
            row[f'{name}.p_upper'] = item.p_upper
            row[f'{name}.caution_p_exceed'] = item.p_caution if item.caution_threshold is not None else None
            row[f'{name}.p90'] = item.p90
        rows.append(row)
    return rows


def _recovery_columns(operation: str, peaks: Sequence[Any]) -> Dict[str, Any]:
    """A recovery row's own columns: the DNV lift-off cross-check and what the runs simulated
    (craft.recovery.recovery_ensemble_summary)."""
    # lazy: the recovery's module loads numpy with the craft model
    from rescue_craft_sim.craft.recovery import RecoveryOutcome, recovery_ensemble_summary
    outcomes = [RecoveryOutcome(**p.recovery) for p in peaks if getattr(p, 'recovery', None)]
    summary = recovery_ensemble_summary(outcomes)
    return {'operation': operation, **{f'recovery.{key}': value for key, value in summary.items()}}


def workability(rows: Sequence[Mapping[str, Any]], workable: Iterable[str] = (Level.GO,)) -> Optional[float]:
    """Σ probability of sea states whose decision is in ``workable`` / Σ probability studied (%).

    None when a row has no probability (a user's grid) or all probabilities are zero.
    """
    workable = set(workable)
    total = 0.0
    good = 0.0
    for row in rows:
        p = row.get('probability_pct')
        if p is None:
            return None
        total += p
        if row['decision'] in workable:
            good += p
    return 100.0 * good / total if total > 0 else None


def criteria_columns(rows: Sequence[Mapping[str, Any]]) -> List[str]:
    names: List[str] = []
    for row in rows:
        for key in row:
            if key.endswith('.p_exceed') and not key.endswith('caution_p_exceed'):
                name = key[:-len('.p_exceed')]
                if name not in names:
                    names.append(name)
    return names


def write_csv(rows: Sequence[Mapping[str, Any]], path: Path) -> Path:
    keys: List[str] = []
    for row in rows:
        keys += [k for k in row if k not in keys]
    with open(path, 'w', newline='', encoding='utf-8') as stream:
        writer = csv.DictWriter(stream, fieldnames=keys, restval='')
        writer.writeheader()
        for row in rows:
            writer.writerow({k: _csv_value(v) for k, v in row.items()})
    return Path(path)


def _csv_value(value: Any) -> Any:
    if isinstance(value, float):
        return '' if not math.isfinite(value) else f'{value:.6g}'
    return '' if value is None else value


def _pct_cell(value: Optional[float]) -> str:
    return '–' if value is None or not math.isfinite(value) else f'{100.0 * value:.0f}'


def _mean_cell(value: Optional[float]) -> str:
    return '–' if value is None or not math.isfinite(value) else f'{value:.2g}'


def too_small_note(n_runs: int, n_min: int) -> str:
    """Why a study of ``n_runs`` per cell gives no GO: the one wording of the warning and the table."""
    return (f'ensemble too small: {n_runs} runs per cell, a GO needs at least {n_min} '
            '(every cell NO-GO or CAUTION, workability 0 %)')


def limiting_note(row: Mapping[str, Any]) -> str:
    """The 'limiting' cell of a row that names no criterion: failed runs, or too few runs."""
    if row['n_failed']:
        return f'{row["n_failed"]} of {row["n_runs"]} runs failed'
    if row.get('ensemble_too_small'):
        return f'ensemble too small ({row["n_valid"]} runs < {row["min_runs_for_go"]})'
    return ''


def markdown_table(rows: Sequence[Mapping[str, Any]], seeds: Sequence[int], command: str = '') -> str:
    """The study as Markdown: one table per variant and design, workability lines."""
    names = criteria_columns(rows)
    lines = ['# Workability study', '']
    if command:
        lines += [f'Made by `{command}`.', '']
    recovery = bool(rows) and rows[0].get('operation') == 'recovery'
    runs, run = ('recoveries', 'a recovery') if recovery else ('launches', 'a launch')
    lines += [f'{len(seeds)} {runs} per cell (seeds {seeds[0]}..{seeds[-1]}), model version {MODEL_VERSION}. '
              f'Entries: probability (%) that {run} reaches the criterion\'s NO-GO level; '
              'the decision applies the Wilson upper bound (config/limits.yaml) as the live advisor does; '
              'slack/run, snap/run: mean slack-wire and snap events per launch; CT limit s/run: mean time '
              'a constant-tension winch ran at its speed limit.', '']
    for variant in dict.fromkeys(r['variant'] for r in rows):
        for design in dict.fromkeys(r['design'] for r in rows if r['variant'] == variant):
            mine = [r for r in rows if r['variant'] == variant and r['design'] == design]
            lines.append(f'## {design} — {mine[0]["variant_label"]}')
            lines.append('')
            header = ['sea state', 'Hs (m)', 'Tp (s)', 'wind (kn)', 'P(ss) %'] + names + \
                ['decision', 'limiting', 'slack/run', 'snap/run', 'CT limit s/run']
            small = [r for r in mine if r.get('ensemble_too_small')]
            if small:   # said before the table: its NO-GOs are the ensemble's size, not the sea
                lines += [f'**{too_small_note(small[0]["n_runs"], small[0]["min_runs_for_go"])}** '
                          f'in {len(small)} of {len(mine)} sea states.', '']
            lines.append('| ' + ' | '.join(header) + ' |')
            lines.append('|' + '|'.join(['---'] * len(header)) + '|')
            for r in mine:
                prob = '' if r['probability_pct'] is None else f'{r["probability_pct"]:g}'
                cells = [r['sea_state'] or r['sea_key'], f'{r["hs_m"]:g}', f'{r["tp_s"]:g}',
                         f'{r["wind_mean_kn"]:g}', prob]
                cells += [_pct_cell(r.get(f'{n}.p_exceed')) for n in names]
                limiting = r['limiting_criterion'] or limiting_note(r)
                cells += [r['decision'], limiting]
                cells += [_mean_cell(r.get(f'{k}.mean')) for k in
                          ('slack_events', 'snap_events', 'constant_tension_saturated_s')]
                lines.append('| ' + ' | '.join(cells) + ' |')
            go = workability(mine, (Level.GO,))
            go_caution = workability(mine, (Level.GO, Level.CAUTION))
            lines.append('')
            if go is None:
                lines.append('Workability: not available (the sea states have no probabilities).')
            else:
                lines.append(f'Workability (GO): **{go:.1f} %** of the time in the sea states studied; '
                             f'GO or CAUTION: {go_caution:.1f} %.')
            lines.append('')
    return '\n'.join(lines) + '\n'


def config_digest(design: str, variant: Variant, config_dir: Optional[str]) -> str:
    """Hash of every parameter a cell runs with (and of the RAO table's bytes), so an edited
    config file never serves a stale cached cell. Also validates the overrides early."""
    config = load_launch_config(design, config_dir, overrides=dict(variant.overrides) or None)
    data = dataclasses.asdict(config)
    # the davit's side only mirrors the messages (ship_frame): same physics, same cached cells
    data['fpso'].pop('launch_side', None)
    # the table is hashed by its bytes below; the folder's name changes no result
    data.pop('rao', None)
    data.pop('folder', None)
    text = json.dumps(data, sort_keys=True, default=str)
    digest = hashlib.sha256(text.encode())
    rao = Path(config.rao.source)
    if rao.is_file():
        digest.update(rao.read_bytes())
    return digest.hexdigest()[:16]


def build_cells(variants: Sequence[Variant], designs: Sequence[str],
                seas: Sequence[Tuple[str, SeaState]], config_dir: Optional[str] = None,
                operation: str = 'launch') -> List[Cell]:
    cells = []
    for v in variants:
        for d in designs:
            digest = config_digest(d, v, config_dir)
            cells += [Cell(v, d, key, sea, digest, operation) for key, sea in seas]
    return cells


def run_study(variants: Sequence[Variant], designs: Sequence[str], seas: Sequence[Tuple[str, SeaState]],
              seeds: Sequence[int], policy: LimitPolicy, out_dir: Path, *, workers: int = 1,
              config_dir: Optional[str] = None, progress_stream=None,
              command: str = '', scheduler: Optional[str] = None,
              operation: str = 'launch') -> Dict[str, Any]:
    """Run (or resume) the study and write ``workability.csv`` and ``workability.md``
    (``operation='recovery'``: of recoveries, MODEL.md §13)."""
    cells = build_cells(variants, designs, seas, config_dir, operation)   # checks every override before any output
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    progress = Progress(len(cells), progress_stream)
    results = run_cells(cells, seeds, out_dir, workers=workers, config_dir=config_dir, progress=progress,
                        scheduler=scheduler)
    rows = summarise(cells, results, policy, seeds)
    csv_path = write_csv(rows, out_dir / 'workability.csv')
    md_path = out_dir / 'workability.md'
    md_path.write_text(markdown_table(rows, list(seeds), command), encoding='utf-8')
    summary = {}
    for variant in variants:
        for design in designs:
            mine = [r for r in rows if r['variant'] == variant.name and r['design'] == design]
            summary[f'{variant.name}/{design}'] = {
                'workability_go_pct': workability(mine, (Level.GO,)),
                'workability_go_caution_pct': workability(mine, (Level.GO, Level.CAUTION))}
    return {'rows': rows, 'csv': csv_path, 'markdown': md_path, 'workability': summary, 'cells': cells,
            'results': results}


def sample_launch_series(variant: Variant, design: str, sea: SeaState, seed: int,
                         config_dir: Optional[str] = None, output_rate_hz: Optional[float] = None) -> Dict[str, Any]:
    """Time series of one launch of a cell (for the report plots): by default at the
    integration rate (``1 / time_step_s``), so that the plotted peaks are the judged ones."""
    # lazy: numba loads in the process that simulates
    from rescue_craft_sim.craft.simulation import simulate_launch
    config = load_launch_config(design, config_dir, overrides=dict(variant.overrides) or None)
    integration_hz = 1.0 / config.numerics.time_step_s
    result = simulate_launch(config, sea, int(seed), output_rate_hz=output_rate_hz or integration_hz)
    return {'series': result.series, 'peaks': result.peaks, 'integration_rate_hz': integration_hz}
