"""Load and validate robot files; errors name the file, the field path and the bad value."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from parakin.model import catalog, registry
from parakin.model.errors import RobotFileError
from parakin.model.schema import RobotFile


def resolve(source: str | Path) -> Path:
    """The file behind a catalog name or a path.

    Raises
    ------
    RobotFileError
        When ``source`` is neither a catalog name nor an existing file.
    """
    text = str(source)
    candidate = Path(text)
    if candidate.suffix in {".yaml", ".yml"} or candidate.exists():
        if not candidate.is_file():
            raise RobotFileError(text, [("", "no such file", text)])
        return candidate
    found = catalog.path_of(text)
    if found is None:
        raise RobotFileError(
            text, [("", f"not a catalog robot (known: {', '.join(catalog.names())}) nor a file", text)]
        )
    return found


def _field_path(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def validate(data: Any, source: str) -> RobotFile:
    """Validate already-parsed YAML against the schema its ``architecture`` names."""
    if not isinstance(data, dict):
        raise RobotFileError(source, [("", "a robot file must be a mapping of fields", data)])
    arch_name = data.get("architecture")
    if arch_name is None:
        raise RobotFileError(source, [("architecture", "Field required", ...)])
    arch = registry.get(str(arch_name))
    if arch is None:
        known = ", ".join(sorted(registry.architectures()))
        raise RobotFileError(source, [("architecture", f"unknown architecture (known: {known})", arch_name)])
    try:
        return arch.schema.model_validate(data)
    except ValidationError as exc:
        problems = [
            (_field_path(err["loc"]), err["msg"], ... if err["type"] == "missing" else err.get("input"))
            for err in exc.errors(include_url=False)
        ]
        raise RobotFileError(source, problems) from None


def load_description(source: str | Path) -> RobotFile:
    """Read and validate a robot file given as a catalog name or a path."""
    path = resolve(source)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise RobotFileError(str(path), [("", f"not valid YAML: {exc}", None)]) from None
    except OSError as exc:
        raise RobotFileError(str(path), [("", f"cannot read file: {exc.strerror}", str(path))]) from None
    return validate(data, str(path))


def build(description: RobotFile) -> Any:
    """Build the robot object of a validated description."""
    arch = registry.get(description.architecture)
    assert arch is not None  # validate() guarantees it
    return arch.build(description)


def load_robot(source: str | Path) -> Any:
    """Load a robot from a catalog name or a YAML path (validated, in SI units)."""
    return build(load_description(source))
