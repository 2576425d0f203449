"""Per-family sections of the robot pages: planned maneuvers, their leg lengths, family figures.

A family adds sections to its robots' pages without editing the report's
other modules: a module ``parakin.report.sections_<family>`` calls
:func:`register_section` at import, and :data:`FAMILY_MODULES` lists it::

    register_section("ns2ups", ns2ups_sections)

    def ns2ups_sections(robot, options) -> list[dict]:
        return [{
            "title": "Sec. 8.6: three maneuvers",      # the h3 heading
            "note": "how it was computed (cost, reductions)",
            "parameters": {"method": "two-move", ...},  # shown in a table: what was used
            "figures": [{"id": "maneuver-86", "figure": {...plotly dict...}, "kind": "3d" | "2d"}],
            "table": {"columns": [...], "rows": [[...], ...]},   # optional
        }]

Figures are plotly figures as plain dicts (``data``, ``layout``, optional
``frames``), drawn by :func:`parakin.report.pages.plot` with the shared
``plotly.min.js``. Everything is computed through the public API of the
family at report time (cheap: reduced samples or a stored warm start, said in
``note``). A section function that raises becomes a red note on the page (and
an entry of the robot's ``"errors"``); the other sections are still drawn.
"""

from __future__ import annotations

import importlib
import time
from typing import Any, Callable

SectionFunction = Callable[[Any, Any], list[dict[str, Any]]]

#: The modules registering the built-in sections (imported on first use).
FAMILY_MODULES = (
    "parakin.report.sections_ns2ups",
    "parakin.report.sections_brrps",
    "parakin.report.sections_3nspu",
    "parakin.report.sections_linapod",
    "parakin.report.sections_par4",
    "parakin.report.sections_schoenflies",
    "parakin.report.sections_redundant",
)

_SECTIONS: dict[str, list[SectionFunction]] = {}
_LOADED = False


def register_section(architecture: str, fn: SectionFunction) -> None:
    """Add ``fn(robot, options) -> list of section dicts`` to the pages of ``architecture``'s robots."""
    if not callable(fn):
        raise TypeError(f"register_section: fn must be callable, got {fn!r}")
    entries = _SECTIONS.setdefault(str(architecture), [])
    if fn not in entries:
        entries.append(fn)


def _load() -> None:
    global _LOADED
    if not _LOADED:
        _LOADED = True
        for name in FAMILY_MODULES:
            importlib.import_module(name)


def sections_for(architecture: str) -> list[SectionFunction]:
    """The section functions registered for ``architecture`` (in registration order)."""
    _load()
    return list(_SECTIONS.get(str(architecture), []))


def _check(section: Any, where: str) -> dict[str, Any]:
    if not isinstance(section, dict) or not isinstance(section.get("title"), str):
        raise ValueError(f"{where}: a section must be a dict with a 'title' string, got {type(section).__name__}")
    for k, fig in enumerate(section.get("figures", [])):
        if not isinstance(fig, dict) or "id" not in fig or not isinstance(fig.get("figure"), dict):
            raise ValueError(f"{where}: figures[{k}] must be a dict with 'id' and 'figure'")
        if "data" not in fig["figure"] or "layout" not in fig["figure"]:
            raise ValueError(f"{where}: figures[{k}].figure needs 'data' and 'layout'")
    return section


def run_sections(robot: Any, options: Any) -> tuple[list[dict[str, Any]], list[str]]:
    """Every registered section of ``robot``, and the errors (``"section <fn>: <Exc>: msg"``) of those that raised.

    A failing function gives one section with an ``"error"`` (a red note on the page).
    """
    out: list[dict[str, Any]] = []
    errors: list[str] = []
    for fn in sections_for(robot.architecture):
        start = time.perf_counter()
        name = getattr(fn, "__name__", "section")
        try:
            got = fn(robot, options)
            sections = [_check(s, name) for s in got]
        except Exception as exc:  # shown red on the page, the other sections still run
            msg = f"section {name}: {type(exc).__name__}: {exc}"
            errors.append(msg)
            sections = [{"title": name.replace("_", " "), "error": msg, "figures": []}]
        seconds = round(time.perf_counter() - start, 3)
        for s in sections:
            s.setdefault("seconds", seconds)
        out += sections
    return out, errors
