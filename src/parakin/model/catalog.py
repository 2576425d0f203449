"""The bundled catalog of robot files (``parakin/catalog/*.yaml``)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def catalog_dir() -> Path:
    """Directory of the bundled robot files."""
    return Path(str(resources.files("parakin") / "catalog"))


def names() -> list[str]:
    """Names of the bundled robots, sorted."""
    return sorted(p.stem for p in catalog_dir().glob("*.yaml"))


def path_of(name: str) -> Path | None:
    """Path of a bundled robot file, or None when ``name`` is not in the catalog."""
    path = catalog_dir() / f"{name}.yaml"
    return path if path.is_file() else None
