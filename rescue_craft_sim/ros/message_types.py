"""The rclpy message class of a ROS type name, for topics known by name only (a bag's, a recording's)."""
from __future__ import annotations

import importlib


def message_class(type_name: str):
    """The rclpy message class of ``pkg/msg/Type``."""
    package, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)
