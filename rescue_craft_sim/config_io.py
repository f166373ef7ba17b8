"""Loading typed parameters from YAML with precise errors.

Every parameter object in the package is a frozen dataclass whose fields carry their
unit, valid range and source in ``field(metadata=...)``. :func:`from_mapping` builds one
from a YAML mapping and rejects unknown keys, missing keys, wrong types, NaN and
out-of-range values with a :class:`ParameterError` that names the file and the key.
"""
from __future__ import annotations

import dataclasses
import difflib
import math
import os
from pathlib import Path
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple, Type, TypeVar

import yaml

T = TypeVar('T')

PACKAGE_NAME = 'rescue_craft_sim'


class ParameterError(ValueError):
    """A parameter is unknown, missing, malformed or out of range.

    The message always names where the value came from and which key is wrong.
    """


def config_dir() -> Path:
    """The folder holding the shipped config/ files.

    Order: ``$RESCUE_CRAFT_SIM_CONFIG``; the source checkout (editable install);
    ``share/rescue_craft_sim/config`` of an installed package (colcon / pip).
    """
    env = os.environ.get('RESCUE_CRAFT_SIM_CONFIG')
    if env:
        return Path(env)
    here = Path(__file__).resolve().parent
    checkout = here.parent / 'config'
    if checkout.is_dir():
        return checkout
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory(PACKAGE_NAME)) / 'config'
    except Exception:  # noqa: BLE001 - fall through to a clear error below
        pass
    raise ParameterError('cannot find the config/ folder: set RESCUE_CRAFT_SIM_CONFIG')


def load_yaml(path: Path | str) -> dict:
    """Read a YAML file whose top level is a mapping."""
    path = Path(path)
    try:
        with open(path, encoding='utf-8') as stream:
            data = yaml.safe_load(stream)
    except FileNotFoundError as error:
        raise ParameterError(f'{path}: file not found') from error
    except yaml.YAMLError as error:
        raise ParameterError(f'{path}: not valid YAML: {error}') from error
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ParameterError(f'{path}: top level must be a mapping of key: value')
    return data


def _check_number(value: Any, key: str, source: str, meta: Mapping) -> float:
    if isinstance(value, str):
        try:  # YAML 1.1 reads '1.0e11' (no sign in the exponent) as a string
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f'{source}: {key} must be a number, got {value!r}')
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(f'{source}: {key} must be finite, got {value}')
    low, high = meta.get('min'), meta.get('max')
    if low is not None and (value < low or (meta.get('min_exclusive') and value == low)):
        rel = '>' if meta.get('min_exclusive') else '>='
        raise ParameterError(f'{source}: {key} = {value} is out of range: must be {rel} {low}')
    if high is not None and value > high:
        raise ParameterError(f'{source}: {key} = {value} is out of range: must be <= {high}')
    return value


def _check_field(fld: 'dataclasses.Field[Any]', raw: Any, key: str, source: str) -> Any:
    """The one check of one value against its field's kind and range (every path uses it)."""
    kind = fld.metadata.get('kind', 'float')
    if kind == 'float':
        return _check_number(raw, key, source, fld.metadata)
    if kind == 'int':
        if isinstance(raw, bool) or not isinstance(raw, int):
            raise ParameterError(f'{source}: {key} must be an integer, got {raw!r}')
        _check_number(raw, key, source, fld.metadata)
        return int(raw)
    if kind == 'bool':
        if not isinstance(raw, bool):
            raise ParameterError(f'{source}: {key} must be true or false, got {raw!r}')
        return raw
    if kind == 'choice':
        choices = fld.metadata['choices']
        if raw not in choices:
            raise ParameterError(f'{source}: {key} = {raw!r} is not one of {list(choices)}')
        return raw
    if kind == 'str':
        if not isinstance(raw, str):
            raise ParameterError(f'{source}: {key} must be a string, got {raw!r}')
        return raw
    if kind == 'float_or_none':
        return None if raw is None else _check_number(raw, key, source, fld.metadata)
    raise TypeError(f'unknown field kind {kind!r} for {key}')  # pragma: no cover - a definition error


def check_setting(cls: type, name: str, value: Any, source: str) -> Any:
    """``value`` checked as setting ``name`` of dataclass ``cls`` (kind, range); returns it
    as the field holds it. Cross-field rules are checked when the whole object is built."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    if name not in fields:
        check_known_keys({name: value}, fields, source)
    return _check_field(fields[name], value, name, source)


def from_mapping(cls: Type[T], mapping: Mapping[str, Any], source: str,
                 partial: bool = False, base: Optional[T] = None) -> T:
    """Build dataclass ``cls`` from ``mapping``.

    ``partial=True`` lets keys be missing (their defaults, or ``base``'s values, are kept),
    which is how command-line and ROS-parameter overrides are applied.
    """
    if not isinstance(mapping, Mapping):
        raise ParameterError(f'{source}: expected a mapping, got {type(mapping).__name__}')
    fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]  # cls is a dataclass
    check_known_keys(mapping, fields, source)
    values = {}
    for name, fld in fields.items():
        key = f'{name}'
        if name in mapping:
            raw = mapping[name]
        elif base is not None:
            values[name] = getattr(base, name)
            continue
        elif fld.default is not dataclasses.MISSING or fld.default_factory is not dataclasses.MISSING:
            continue
        elif partial:
            continue
        else:
            raise ParameterError(f'{source}: missing key {key!r}')
        values[name] = _check_field(fld, raw, key, source)
    return cls(**values)



def load_settings(cls: Type[T], filename: str, path: Optional[Path | str] = None,
                  overrides: Optional[Mapping[str, Any]] = None) -> T:
    """``cls`` from ``path`` (default ``config/<filename>``), then ``overrides`` applied on
    top through the same schema (errors name the file or "<stem> overrides" and the key)."""
    path = Path(path) if path is not None else config_dir() / filename
    settings = from_mapping(cls, load_yaml(path), str(path))
    if overrides:
        settings = from_mapping(cls, overrides, f'{Path(filename).stem} overrides', partial=True,
                                base=settings)
    return settings


def num(default: float, unit: str, source: str = '', *, lo: Optional[float] = None,
        hi: Optional[float] = None, lo_exclusive: bool = False, read_only: bool = False) -> Any:
    """A float field with unit, range and source (for the dataclass definitions).
    ``read_only``: a live node takes it at start-up only (changing it at run time could
    weaken a fail-safe, or needs a restart)."""
    return dataclasses.field(default=default, metadata={
        'kind': 'float', 'unit': unit, 'source': source, 'min': lo, 'max': hi,
        'min_exclusive': lo_exclusive, 'read_only': read_only})


def integer(default: int, source: str = '', *, lo: Optional[int] = None,
            hi: Optional[int] = None, read_only: bool = False) -> Any:
    return dataclasses.field(default=default, metadata={
        'kind': 'int', 'unit': '-', 'source': source, 'min': lo, 'max': hi, 'read_only': read_only})


def flag(default: bool, source: str = '', *, read_only: bool = False) -> Any:
    return dataclasses.field(default=default, metadata={'kind': 'bool', 'source': source,
                                                        'read_only': read_only})


def choice(default: str, choices: tuple, source: str = '', *, read_only: bool = False) -> Any:
    return dataclasses.field(default=default, metadata={
        'kind': 'choice', 'choices': choices, 'source': source, 'read_only': read_only})


def text(default: str, source: str = '', *, read_only: bool = False) -> Any:
    return dataclasses.field(default=default, metadata={'kind': 'str', 'source': source,
                                                        'read_only': read_only})


# ----------------------------------------------------------------------------- schema view

@dataclasses.dataclass(frozen=True)
class SettingSchema:
    """One setting as the schema states it: what ROS parameter descriptors, the command
    line and the docs are generated from (no second list of ranges anywhere)."""
    name: str
    kind: str                       # float | int | bool | choice | str | float_or_none
    default: Any
    description: str
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    min_exclusive: bool = False
    choices: tuple = ()
    read_only: bool = False


def schema(cls: type) -> Tuple[SettingSchema, ...]:
    """The settings of dataclass ``cls`` (fields made with :func:`num`, :func:`integer` ...)."""
    items = []
    for fld in dataclasses.fields(cls):
        meta = fld.metadata
        unit = meta.get('unit', '')
        words = [meta.get('source', '')]
        if unit and unit != '-':
            words.append(unit)
        low, high = meta.get('min'), meta.get('max')
        if low is not None or high is not None:
            words.append(f'range {"(" if meta.get("min_exclusive") else "["}'
                         f'{"-inf" if low is None else low}, {"inf" if high is None else high}]')
        if meta.get('read_only'):
            words.append('read-only at run time')
        items.append(SettingSchema(
            fld.name, meta.get('kind', 'float'), fld.default, ', '.join(w for w in words if w),
            low, high, bool(meta.get('min_exclusive')), tuple(meta.get('choices', ())),
            bool(meta.get('read_only'))))
    return tuple(items)


def parse_assignments(items: Sequence[str], option: str) -> Dict[str, Any]:
    """``KEY=VALUE`` command-line items -> dict (values read as YAML scalars); a malformed
    item is a :class:`ParameterError` naming it. Validate the result with :func:`from_mapping`."""
    result: Dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition('=')
        if not sep or not key.strip():
            raise ParameterError(f'{option} {item!r}: expected KEY=VALUE')
        try:
            result[key.strip()] = yaml.safe_load(raw)
        except yaml.YAMLError as error:
            raise ParameterError(f'{option} {item!r}: value is not a YAML scalar ({error})') from error
    return result


# ----------------------------------------------------------------------------- params files

def params_file_parameters(path: Path | str, node_name: str) -> Dict[str, Any]:
    """The ``ros__parameters`` a ROS 2 params file gives node ``node_name`` (its ``/**``
    section, then its own name's), checked for shape; errors name the file."""
    data = load_yaml(path)
    merged: Dict[str, Any] = {}
    for section_name in ('/**', node_name, '/' + node_name):
        section = data.get(section_name)
        if section is None:
            continue
        if not isinstance(section, Mapping) or not isinstance(section.get('ros__parameters', {}), Mapping):
            raise ParameterError(f'{path}: {section_name}: expected a mapping with ros__parameters')
        merged.update(section.get('ros__parameters') or {})
    return merged


def check_known_keys(mapping: Mapping[str, Any], known: Iterable[str], source: str) -> None:
    """An unknown key (a typo) is a :class:`ParameterError` naming ``source`` and the key."""
    names = set(known)
    unknown = sorted(set(mapping) - names)
    if unknown:
        close = difflib.get_close_matches(unknown[0], sorted(names), n=1)
        hint = f' (did you mean {close[0]!r}?)' if close else ''
        raise ParameterError(f'{source}: unknown key {unknown[0]!r}{hint}')


def to_mapping(obj: Any) -> dict:
    """Plain-dict view of a parameter dataclass (for JSON / YAML / bag metadata)."""
    return dataclasses.asdict(obj)
