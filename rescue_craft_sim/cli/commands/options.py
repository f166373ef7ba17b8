"""The command-line options' one validation path: an option's text is read and checked against
the schema of the setting it sets (:mod:`rescue_craft_sim.settings.config_io`), by argparse, before the
command does any work.

An option that sets a model, node or study setting takes that setting's own field (``--tp``
:class:`~rescue_craft_sim.sea.sea_states.SeaState`'s ``tp_s``, ``window --step`` the window
search's ``candidate_step_s`` ...); :class:`CommandOptions` holds the bounds of the options
that set nothing else. Light at import (no numpy): a heavy owner is named ``'module:Class'``
and imported only when its option is given.
"""
from __future__ import annotations

import argparse
import dataclasses
import importlib
from dataclasses import dataclass
from typing import Any, List, Union

from rescue_craft_sim.settings.config_io import ParameterError, integer, num, number_text, range_rule, setting_from_text
from rescue_craft_sim.supervisor.graph import ROS_DOMAIN_IDS

Owner = Union[type, str]


@dataclass(frozen=True)
class CommandOptions:
    """Options that set no model, node or study setting: their bounds."""

    seed: int = integer(1, 'realisation seed', lo=0, hi=2 ** 63 - 1)   # a node parameter is an int64
    domain_id: int = integer(0, 'ROS_DOMAIN_ID', lo=ROS_DOMAIN_IDS[0], hi=ROS_DOMAIN_IDS[1])
    workers: int = integer(1, 'worker processes', lo=1, hi=1024)
    study_runs: int = integer(50, 'launches per study cell', lo=1, hi=1_000_000)
    motion_duration_s: float = num(1800.0, 's', 'motion record length', lo=1.0, hi=86400.0)
    motion_rate_hz: float = num(10.0, 'Hz', 'motion sample rate', lo=0.1, hi=1000.0)
    at_s: float = num(600.0, 's', 'model time of "now"', lo=0.0, hi=1e6)
    ct_speed_m_min: float = num(120.0, 'm/min', 'constant-tension winch speed limit', lo=0.06, hi=600.0)
    replay_rate: float = num(1.0, '-', 'simulated seconds per wall second', lo=0.01, hi=1000.0)
    clock_hz: float = num(100.0, 'Hz', '/clock messages per wall second', lo=1.0, hi=2000.0)
    clock_subscribers: int = integer(0, 'nodes to wait for on /clock', lo=0, hi=1000)
    wait_timeout_s: float = num(30.0, 's', 'longest wait for subscribers', lo=0.0, hi=86400.0)
    hold_s: float = num(0.0, 's', '/clock after the last message', lo=0.0, hi=86400.0)
    max_file_size_mb: float = num(0.0, 'MB', 'storage file size limit (0: none)', lo=0.0, hi=1e6)
    max_file_duration_s: float = num(0.0, 's', 'storage file duration limit (0: none)', lo=0.0, hi=1e6)
    idle_timeout_s: float = num(1800.0, 's', 'worker idle timeout', lo=1.0, hi=7 * 86400.0)


MAX_MOTION_SAMPLES = 2_000_000
"""Longest ``motion`` record, samples (duration x rate): its arrays take ~0.3 GB."""


def _owner_class(owner: Owner) -> type:
    if isinstance(owner, str):
        module, _, name = owner.partition(':')
        return getattr(importlib.import_module(module), name)
    return owner


class SettingType:
    """argparse ``type=``: the option's text read and checked as setting ``name`` of dataclass
    ``owner``; a bad value is argparse's one-line error naming the option and why."""

    def __init__(self, owner: Owner, name: str) -> None:
        self.owner = owner
        self.name = name
        self.__name__ = name   # what argparse calls the type in its messages

    def __call__(self, text: str) -> Any:
        try:
            return setting_from_text(_owner_class(self.owner), self.name, text)
        except ParameterError as error:
            raise argparse.ArgumentTypeError(str(error)) from None


class SettingListType(SettingType):
    """argparse ``type=`` for a comma-separated list of values of one setting."""

    def __call__(self, text: str) -> List[Any]:
        items = [item.strip() for item in text.split(',') if item.strip()]
        if not items:
            raise argparse.ArgumentTypeError('no value given')
        values = []
        for item in items:
            try:
                values.append(setting_from_text(_owner_class(self.owner), self.name, item))
            except ParameterError as error:
                raise argparse.ArgumentTypeError(f'{item!r}: {error}') from None
        return values


def setting_help(owner: type, name: str, words: str = '') -> str:
    """Help text of an option from its setting: 'peak period, s, 1 to 30' (and ``words``)."""
    fld = {f.name: f for f in dataclasses.fields(owner)}[name]
    meta = fld.metadata
    low, high = meta.get('min'), meta.get('max')
    unit = meta.get('unit', '')
    parts = [meta.get('source', name)] + ([unit] if unit and unit != '-' else [])
    if low is not None and high is not None and not meta.get('min_exclusive'):
        parts.append(f'{number_text(low)} to {number_text(high)}')
    elif low is not None or high is not None:
        parts.append(range_rule({k: v for k, v in meta.items() if k != 'unit'}))
    return ', '.join(parts) + (f' ({words})' if words else '')
