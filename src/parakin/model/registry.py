"""Which architectures exist: the schema of their files and how to build the robot.

Robot families register themselves when :mod:`parakin.robots` is imported, so
adding a robot family touches neither the loader nor the CLI.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any, Callable

from parakin.model.schema import RobotFile


@dataclass(frozen=True)
class Architecture:
    """A registered architecture: its file schema, its builder and a one-line summary."""

    name: str
    schema: type[RobotFile]
    build: Callable[[Any], Any]
    summary: str


_ARCHITECTURES: dict[str, Architecture] = {}


def register(name: str, schema: type[RobotFile], build: Callable[[Any], Any], summary: str) -> None:
    """Register an architecture; the last registration of a name wins (useful for plugins)."""
    _ARCHITECTURES[name] = Architecture(name, schema, build, summary)


def _ensure_builtin() -> None:
    # The built-in families live one layer up; importing them fills the registry.
    importlib.import_module("parakin.robots")


def architectures() -> dict[str, Architecture]:
    """All registered architectures by name."""
    _ensure_builtin()
    return dict(_ARCHITECTURES)


def get(name: str) -> Architecture | None:
    _ensure_builtin()
    return _ARCHITECTURES.get(name)
