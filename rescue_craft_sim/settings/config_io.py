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
import re
import sys
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Type, TypeVar, cast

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
    here = Path(__file__).resolve().parent.parent   # the package folder (this module is in settings/)
    checkout = here.parent / 'config'
    if checkout.is_dir():
        return checkout
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory(PACKAGE_NAME)) / 'config'
    except Exception:  # noqa: BLE001 - fall through to a clear error below
        pass
    raise ParameterError('cannot find the config/ folder: set RESCUE_CRAFT_SIM_CONFIG')


def read_text(path: Path | str) -> str:
    """The UTF-8 text of a config file; a missing file, a folder, an unreadable file or bytes
    that are not UTF-8 are a :class:`ParameterError` naming the file (one line)."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError as error:
        raise ParameterError(f'{path}: file not found') from error
    except IsADirectoryError as error:
        raise ParameterError(f'{path}: is a folder, not a file') from error
    except OSError as error:
        raise ParameterError(f'{path}: cannot be read: {error.strerror or error}') from error
    try:
        return data.decode('utf-8')
    except UnicodeDecodeError as error:
        raise ParameterError(f'{path}: not UTF-8 text (byte 0x{data[error.start]:02x} at offset '
                             f'{error.start})') from error


def load_yaml(path: Path | str) -> Dict[str, Any]:
    """Read a YAML file whose top level is a mapping."""
    path = Path(path)
    text = read_text(path)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ParameterError(f'{path}: not valid YAML: {_one_line(error)}') from error
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ParameterError(f'{path}: top level must be a mapping of key: value')
    return data


def _one_line(error: Exception) -> str:
    return ' '.join(str(error).split())


def number_text(value: float) -> str:
    """A bound as a person writes it: 100000 (not 1e+05), 0.05, 1e-05."""
    if float(value).is_integer() and abs(value) < 1e16:
        return str(int(value))
    return f'{value:g}'


def range_rule(meta: Mapping[str, Any]) -> str:
    """A field's range as the messages and the help say it: '>= 1 and <= 30 s'."""
    low, high = meta.get('min'), meta.get('max')
    parts = []
    if low is not None:
        parts.append(f'{">" if meta.get("min_exclusive") else ">="} {number_text(low)}')
    if high is not None:
        parts.append(f'{"<" if meta.get("max_exclusive") else "<="} {number_text(high)}')
    unit = meta.get('unit', '')
    return ' and '.join(parts) + (f' {unit}' if parts and unit and unit != '-' else '')


def _fail(source: str, key: str, problem: str) -> ParameterError:
    head = ': '.join(part for part in (source, key) if part)
    return ParameterError(f'{head} {problem}' if head else problem)


def _check_number(value: Any, key: str, source: str, meta: Mapping[str, Any]) -> float:
    if isinstance(value, str):
        try:  # YAML 1.1 reads '1.0e11' (no sign in the exponent) as a string
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _fail(source, key, f'must be a number, got {value!r}')
    value = float(value)
    if not math.isfinite(value):
        raise _fail(source, key, f'must be finite, got {value}')
    low, high = meta.get('min'), meta.get('max')
    if (low is not None and (value < low or (meta.get('min_exclusive') and value == low))) \
            or (high is not None and (value > high or (meta.get('max_exclusive') and value == high))):
        raise _fail(source, key, f'must be {range_rule(meta)}, got {value:g}')
    return cast(float, value)


def _check_integer(raw: Any, key: str, source: str, meta: Mapping[str, Any], what: str) -> int:
    if isinstance(raw, bool) or not isinstance(raw, int):
        raise _fail(source, key, f'must be {what}, got {raw!r}')
    low, high = meta.get('min'), meta.get('max')
    if (low is not None and raw < low) or (high is not None and raw > high):
        raise _fail(source, key, f'must be {range_rule(meta)}, got {raw}')
    return int(raw)


def _check_names(raw: Any, key: str, source: str, meta: Mapping[str, Any]) -> Optional[Tuple[str, ...]]:
    """A list of names, each one of the field's choices (None too when the field allows it)."""
    if raw is None and meta.get('optional'):
        return None
    choices = meta['choices']
    items = raw if isinstance(raw, (list, tuple)) else [raw]
    bad = [item for item in items if not (isinstance(item, str) and item in choices)]
    if bad or not isinstance(raw, (list, tuple)):
        raise _fail(source, key, f'must list names of {", ".join(choices)}; got {(bad or [raw])[0]!r}')
    return tuple(items)


def _check_numbers_or_name(raw: Any, key: str, source: str) -> Any:
    """A name (str, resolved by the caller) or a non-empty list of finite numbers (a tuple of floats)."""
    if isinstance(raw, str):
        return raw
    if not isinstance(raw, (list, tuple)) or not raw:
        raise _fail(source, key, f'must be a name or a non-empty list of numbers, got {raw!r}')
    for value in raw:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise _fail(source, key, f'must be finite numbers, got {value!r}')
    return tuple(float(value) for value in raw)


def _check_field(fld: 'dataclasses.Field[Any]', raw: Any, key: str, source: str) -> Any:
    """The one check of one value against its field's kind and range (every path uses it)."""
    kind = fld.metadata.get('kind', 'float')
    if kind == 'float':
        return _check_number(raw, key, source, fld.metadata)
    if kind == 'int':
        return _check_integer(raw, key, source, fld.metadata, 'an integer')
    if kind == 'bool':
        if not isinstance(raw, bool):
            raise _fail(source, key, f'must be true or false, got {raw!r}')
        return raw
    if kind == 'choice':
        choices = fld.metadata['choices']
        if raw not in choices:
            raise _fail(source, key, f'= {raw!r} is not one of {list(choices)}')
        return raw
    if kind == 'str':
        if not isinstance(raw, str):
            raise _fail(source, key, f'must be a string, got {raw!r}')
        return raw
    if kind == 'float_or_none':
        return None if raw is None else _check_number(raw, key, source, fld.metadata)
    if kind == 'int_or_none':
        return None if raw is None else _check_integer(raw, key, source, fld.metadata, 'null or an integer')
    if kind == 'names':
        return _check_names(raw, key, source, fld.metadata)
    if kind == 'mapping':
        if raw is None:   # YAML's empty value: no entries
            return {}
        if not isinstance(raw, Mapping):
            raise _fail(source, key, f'must be a mapping of name: value, got {raw!r}')
        return dict(raw)
    if kind == 'numbers_or_name':
        return _check_numbers_or_name(raw, key, source)
    raise TypeError(f'unknown field kind {kind!r} for {key}')  # pragma: no cover - a definition error


def check_setting(cls: type, name: str, value: Any, source: str) -> Any:
    """``value`` checked as setting ``name`` of dataclass ``cls`` (kind, range); returns it
    as the field holds it. Cross-field rules are checked when the whole object is built."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    if name not in fields:
        check_known_keys({name: value}, fields, source)
    return _check_field(fields[name], value, name, source)


def setting_from_text(cls: type, name: str, text: str) -> Any:
    """Command-line ``text`` read as setting ``name`` of dataclass ``cls`` and checked against
    its kind and range; a :class:`ParameterError` says why (without naming the option: the
    caller does). The one check the YAML loader and the node parameters use too."""
    fld = {f.name: f for f in dataclasses.fields(cls)}[name]
    kind = fld.metadata.get('kind', 'float')
    value: Any = text
    if kind in ('float', 'float_or_none'):
        try:
            value = float(text)
        except ValueError:
            raise ParameterError(f'must be a number, got {text!r}') from None
    elif kind == 'int':
        try:
            value = int(text, 10)
        except ValueError:
            raise ParameterError(f'must be an integer, got {text!r}') from None
    elif kind == 'bool':
        value = {'true': True, 'false': False}.get(text.strip().lower(), text)
    return _check_field(fld, value, '', '')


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


def num(default: Any, unit: str, source: str = '', *, lo: Optional[float] = None,
        hi: Optional[float] = None, lo_exclusive: bool = False, hi_exclusive: bool = False,
        read_only: bool = False) -> Any:
    """A float field with unit, range and source (for the dataclass definitions); a
    ``default`` of ``dataclasses.MISSING`` makes it a required field.
    ``read_only``: a live node takes it at start-up only (changing it at run time could
    weaken a fail-safe, or needs a restart)."""
    metadata = {'kind': 'float', 'unit': unit, 'source': source, 'min': lo, 'max': hi,
                'min_exclusive': lo_exclusive, 'read_only': read_only}
    if hi_exclusive:   # only where used: ROS parameter ranges are closed
        metadata['max_exclusive'] = True
    return dataclasses.field(default=default, metadata=metadata)


def integer(default: int, source: str = '', *, lo: Optional[int] = None,
            hi: Optional[int] = None, read_only: bool = False) -> Any:
    return dataclasses.field(default=default, metadata={
        'kind': 'int', 'unit': '-', 'source': source, 'min': lo, 'max': hi, 'read_only': read_only})


def flag(default: bool, source: str = '', *, read_only: bool = False) -> Any:
    return dataclasses.field(default=default, metadata={'kind': 'bool', 'source': source,
                                                        'read_only': read_only})


def choice(default: Any, choices: Tuple[str, ...], source: str = '', *, read_only: bool = False) -> Any:
    return dataclasses.field(default=default, metadata={
        'kind': 'choice', 'choices': choices, 'source': source, 'read_only': read_only})


def text(default: str, source: str = '', *, read_only: bool = False) -> Any:
    return dataclasses.field(default=default, metadata={'kind': 'str', 'source': source,
                                                        'read_only': read_only})


def optional_integer(default: Optional[int], source: str = '', *, lo: Optional[int] = None,
                     hi: Optional[int] = None) -> Any:
    """An integer field that may be null (YAML ``null``: the rule it names is off)."""
    return dataclasses.field(default=default, metadata={
        'kind': 'int_or_none', 'unit': '-', 'source': source, 'min': lo, 'max': hi})


def names(default: Any, choices: Tuple[str, ...], source: str = '', *, optional: bool = False) -> Any:
    """A list of names out of ``choices`` (held as a tuple); ``optional``: null is allowed too."""
    return dataclasses.field(default=default, metadata={
        'kind': 'names', 'choices': tuple(choices), 'source': source, 'optional': optional})


def mapping(source: str = '', *, required: bool = False) -> Any:
    """A mapping of name: value whose entries the owner checks (default: empty; ``required``: no default)."""
    metadata = {'kind': 'mapping', 'source': source}
    if required:
        return dataclasses.field(metadata=metadata)
    return dataclasses.field(default_factory=dict, metadata=metadata)


def numbers_or_name(source: str = '') -> Any:
    """A required field holding a name (which the owner resolves) or a non-empty list of finite numbers."""
    return dataclasses.field(metadata={'kind': 'numbers_or_name', 'source': source})
def field_like(cls: type, name: str, default: Any = dataclasses.MISSING) -> Any:
    """A field with the schema of ``cls``'s field ``name`` (kind, unit, range, source), for a
    settings class that takes that setting over (a node's parameters): one range, not two.
    ``default``: another default (else the field's)."""
    fld = next(f for f in dataclasses.fields(cls) if f.name == name)
    return dataclasses.field(default=fld.default if default is dataclasses.MISSING else default,
                             metadata=fld.metadata)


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
    choices: Tuple[str, ...] = ()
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
# rcl (rcl_yaml_param_parser) reads a params file, and the value of ``-p name:=value``, with
# YAML rules of its own (``1e308`` is a double to it, a string to PyYAML): the check before
# rclpy starts reads them as rcl does, so that it sees the values the node will get, and
# turns everything rcl would refuse (or fail on later) into one line naming the file.

_RCL_TRUE = frozenset('Y y yes Yes YES true True TRUE on On ON'.split())
_RCL_FALSE = frozenset('N n no No NO false False FALSE off Off OFF'.split())
_RCL_INT = re.compile(r'[+-]?(?:0[xX](?P<hex>[0-9a-fA-F]+)|0(?P<oct>[0-7]*)|(?P<dec>[1-9][0-9]*))')
_RCL_DECIMAL = re.compile(r'[+-]?(?P<mantissa>[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?')
_RCL_HEX_FLOAT = re.compile(r'[+-]?0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][+-]?[0-9]+)?')
_RCL_NAMED_FLOAT = re.compile(r'[+-]?(?:inf|infinity|nan(?:\([0-9A-Za-z_]*\))?)', re.IGNORECASE)
_YAML_SPECIAL_FLOAT = re.compile(r'[+-]?\.(?:inf|Inf|INF|nan|NaN|NAN)')
_NODE_TOKEN = re.compile(r'\*\*?|[A-Za-z0-9_]+')
_QUOTED = ("'", '"', '|', '>')
_INT64 = (-2 ** 63, 2 ** 63 - 1)


class _Map(List[Any]):
    """A YAML mapping as (key event, value) pairs, in file order."""

    def __init__(self, line: int) -> None:
        super().__init__()
        self.line = line
        self.key: Optional[yaml.ScalarEvent] = None


class _Seq(List[Any]):
    def __init__(self, line: int) -> None:
        super().__init__()
        self.line = line


def _line(event: Any) -> int:
    return event.start_mark.line + 1 if getattr(event, 'start_mark', None) is not None else 0


def _yaml_tree(text: str, where: str) -> Any:
    """The one document of ``text`` as _Map / _Seq / ScalarEvent (styles and tags kept: rcl
    types a scalar by them); anchors and aliases, which rcl refuses, are an error."""
    try:
        events = list(yaml.parse(text, Loader=yaml.SafeLoader))
    except yaml.YAMLError as error:
        raise ParameterError(f'{where}: not valid YAML: {_one_line(error)}') from error
    stack: List[Any] = []
    root: Any = None
    documents = 0
    for event in events:
        if isinstance(event, yaml.AliasEvent) or getattr(event, 'anchor', None) is not None:
            raise ParameterError(f'{where}: line {_line(event)}: YAML anchors and aliases (&, *, <<) are not '
                                 'supported in ROS 2 params files')
        if isinstance(event, yaml.DocumentStartEvent):
            documents += 1
            if documents > 1:
                raise ParameterError(f'{where}: line {_line(event)}: a params file holds one YAML document')
            continue
        if isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            stack.pop()
            continue
        if not isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent, yaml.ScalarEvent)):
            continue
        node: Any = (_Map(_line(event)) if isinstance(event, yaml.MappingStartEvent) else
                     _Seq(_line(event)) if isinstance(event, yaml.SequenceStartEvent) else event)
        if not stack:
            root = node
        elif isinstance(stack[-1], _Seq):
            stack[-1].append(node)
        elif stack[-1].key is None:
            if not isinstance(node, yaml.ScalarEvent):
                raise ParameterError(f'{where}: line {_line(event)}: a key must be a name, not a list or mapping')
            stack[-1].key = node
        else:
            stack[-1].append((stack[-1].key, node))
            stack[-1].key = None
        if isinstance(node, (_Map, _Seq)):
            stack.append(node)
    return root


def _rcl_number(text: str) -> Any:
    """``text`` as rcl's strtoll / strtod read it, or None (then it is a string)."""
    match = _RCL_INT.fullmatch(text)
    if match:
        digits, base = ((match['hex'], 16) if match['hex'] is not None else
                        (match['oct'] or '0', 8) if match['oct'] is not None else (match['dec'], 10))
        whole = int(digits, base) * (-1 if text.startswith('-') else 1)
        if _INT64[0] <= whole <= _INT64[1]:
            return whole          # out of int64 range strtoll fails (ERANGE): strtod's turn
    if _YAML_SPECIAL_FLOAT.fullmatch(text):
        return float(text.replace('.', '', 1))
    if _RCL_NAMED_FLOAT.fullmatch(text):
        return float(text.split('(')[0])
    decimal = _RCL_DECIMAL.fullmatch(text)
    if decimal:
        value = float(text)
    elif _RCL_HEX_FLOAT.fullmatch(text):
        body = text.lstrip('+-')
        value = float.fromhex(('-' if text.startswith('-') else '') + (body if 'p' in body.lower() else body + 'p0'))
    else:
        return None
    # strtod sets ERANGE on overflow and on underflow (below the normal range): rcl then reads a string
    if math.isinf(value) or (abs(value) < sys.float_info.min and (
            value != 0.0 or (decimal is not None and any(c in '123456789' for c in decimal['mantissa'])))):
        return None
    return value


def _rcl_scalar(event: yaml.ScalarEvent, where: str, name: str) -> Any:
    text = event.value
    if event.style in _QUOTED or event.tag in ('!!str', 'tag:yaml.org,2002:str'):
        return text
    if text == '':
        raise ParameterError(f'{where}: line {_line(event)}: {name} has no value')
    if text in _RCL_TRUE:
        return True
    if text in _RCL_FALSE:
        return False
    number = _rcl_number(text)
    return text if number is None else number


def _rcl_value(node: Any, where: str, name: str) -> Any:
    if isinstance(node, yaml.ScalarEvent):
        return _rcl_scalar(node, where, name)
    if isinstance(node, _Map):
        raise ParameterError(f'{where}: line {node.line}: {name}: a mapping is not a parameter value')
    if not node:
        return None               # rcl: an empty array leaves the parameter unset
    if not all(isinstance(item, yaml.ScalarEvent) for item in node):
        raise ParameterError(f'{where}: line {node.line}: {name}: arrays of arrays or of mappings are not '
                             'parameter values')
    values = [_rcl_scalar(item, where, name) for item in node]
    if len({type(v) for v in values}) > 1:
        raise ParameterError(f'{where}: line {node.line}: array {name} must hold values of one type '
                             '(all integers, all decimals, all booleans or all strings)')
    return values


def _flatten(mapping: _Map, prefix: str, where: str, into: Dict[str, Any]) -> None:
    """Nested parameter mappings become dotted names, as rcl makes them."""
    for key, value in mapping:
        name = prefix + key.value
        if isinstance(value, _Map):
            _flatten(value, name + '.', where, into)
        else:
            into[name] = _rcl_value(value, where, name)


def _node_sections(mapping: _Map, names: List[str], where: str, sections: Dict[str, Dict[str, Any]]) -> None:
    keys = [key.value for key, _ in mapping]
    node = '/' + '/'.join(n.strip('/') for n in names)
    if 'ros__parameters' in keys:
        others = [k for k in keys if k != 'ros__parameters']
        if not names:
            raise ParameterError(f'{where}: line {mapping.line}: ros__parameters must be under a node name '
                                 '(/** for every node)')
        if others:
            raise ParameterError(f'{where}: line {mapping.line}: {node}: {others[0]!r} beside ros__parameters '
                                 '(a node\'s section holds only its ros__parameters)')
        value = mapping[keys.index('ros__parameters')][1]
        if not isinstance(value, _Map):
            raise ParameterError(f'{where}: line {_line(value) if not isinstance(value, _Seq) else value.line}: '
                                 f'{node}: ros__parameters must be a mapping of name: value')
        for part in node.strip('/').split('/'):
            if not _NODE_TOKEN.fullmatch(part):
                raise ParameterError(f'{where}: line {mapping.line}: node name {node!r}: each part must hold only '
                                     'letters, digits and _, or be * or **')
        _flatten(value, '', where, sections.setdefault(node, {}))
        return
    for key, value in mapping:
        if not isinstance(value, _Map):
            raise ParameterError(
                f'{where}: line {_line(key)}: ' + (
                    f'{node}: {key.value!r} is a value, not ros__parameters (parameters go under '
                    f'{node}: ros__parameters:)' if names else
                    f'{key.value!r} is a value, not a node name (a params file is node: ros__parameters: '
                    'name: value, /** for every node)'))
        _node_sections(value, [*names, key.value], where, sections)


def read_ros_params(path: Path | str) -> Dict[str, Dict[str, Any]]:
    """Every node section of a ROS 2 params file: node name or pattern (``/**``, ``/ns/node``;
    a leading ``/`` always) -> its parameters (nested names dotted), typed as rcl types
    them. Anything rcl would refuse is a :class:`ParameterError` naming the file (one line)."""
    where = str(path)
    tree = _yaml_tree(read_text(path), where)
    if tree is None:
        return {}
    if not isinstance(tree, _Map):
        raise ParameterError(f'{where}: top level must be a mapping of node names to their ros__parameters')
    sections: Dict[str, Dict[str, Any]] = {}
    _node_sections(tree, [], where, sections)
    return sections


def ros_parameter_value(text: str) -> Any:
    """The value of ``-p name:=text`` as rcl reads it (a ParameterError says why not)."""
    tree = _yaml_tree(text, 'value')
    return '' if tree is None else _rcl_value(tree, 'value', 'the value')


def node_name_matches(pattern: str, fqn: str) -> bool:
    """Whether a params-file section ``pattern`` applies to the node of fully qualified name
    ``fqn`` (``*`` stands for one name, ``**`` for any number, as rcl matches them)."""
    parts = pattern.strip('/').split('/')
    regex = ''.join('(?:/[^/]+)*' if p == '**' else '/[^/]+' if p == '*' else '/' + re.escape(p) for p in parts)
    return re.fullmatch(regex, '/' + fqn.strip('/')) is not None


def parameters_for_node(sections: Mapping[str, Dict[str, Any]], fqn: str, where: str) -> Dict[str, Any]:
    """The parameters the ``sections`` of params file ``where`` (:func:`read_ros_params`)
    give the node of fully qualified name ``fqn``: every section that applies, in file
    order (a later one wins, as in rcl). A file whose sections all name other nodes is a
    ParameterError naming the names found (rclpy would ignore it without a word)."""
    merged: Dict[str, Any] = {}
    applied = False
    for pattern, parameters in sections.items():
        if node_name_matches(pattern, fqn):
            merged.update(parameters)
            applied = True
    if sections and not applied:
        raise ParameterError(f'{where}: no parameters for {fqn}: the file has them only for '
                             f'{", ".join(sections)} (put them under /** or the node\'s name)')
    return merged


def params_file_parameters(path: Path | str, node_name: str, fqn: Optional[str] = None) -> Dict[str, Any]:
    """The parameters a ROS 2 params file gives node ``node_name`` (fully qualified name
    ``fqn``, default ``/node_name``): :func:`parameters_for_node`."""
    return parameters_for_node(read_ros_params(path), fqn or '/' + node_name.strip('/'), str(path))


def check_known_keys(mapping: Mapping[str, Any], known: Iterable[str], source: str) -> None:
    """An unknown key (a typo) is a :class:`ParameterError` naming ``source`` and the key."""
    names = set(known)
    unknown = sorted(set(mapping) - names)
    if unknown:
        close = difflib.get_close_matches(unknown[0], sorted(names), n=1)
        hint = f' (did you mean {close[0]!r}?)' if close else ''
        raise ParameterError(f'{source}: unknown key {unknown[0]!r}{hint}')


def to_mapping(obj: Any) -> Dict[str, Any]:
    """Plain-dict view of a parameter dataclass (for JSON / YAML / bag metadata)."""
    return dataclasses.asdict(obj)
