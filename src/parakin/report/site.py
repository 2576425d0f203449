"""Build the static report site: ``index.html``, ``robots/<name>.html``, one shared ``plotly.min.js``.

Layout of ``output``::

    index.html            the catalog and every seed example (published vs computed)
    plotly.min.js         the plotly library, written once and shared by every page
    report.json           the same content as data (self-describing)
    robots/<name>.html    one page per robot
    robots/<name>/*.png   its static workspace figures

Workspace sweeps are run at a reduced resolution (``ReportOptions.resolution``
points per axis, default 15) so that the whole catalog builds in well under a
minute; the pages say so and give the command for a full sweep. Each robot page then
gets its family's sections (:mod:`parakin.report.sections`: planned maneuvers as
animations with their leg lengths, family figures; ``ReportOptions.sections``). A section that
raises is shown as an error on its page (and counted in ``report.json``) rather
than stopping the report.
"""

from __future__ import annotations

import shutil
import tempfile
import time
from dataclasses import asdict, dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Callable, Sequence

from parakin import __version__
from parakin.fileio import atomic_path, write_text_atomic
from parakin.geometry.pose import TaskSpace
from parakin.report import pages
from parakin.report.figures import scene_figure, workspace_figure
from parakin.report.scene import robot_scene
from parakin.robots.protocols import RobotKind

Progress = Callable[[int, int, str], None]


@dataclass(frozen=True)
class ReportOptions:
    """Parameters of a report (written on every page)."""

    resolution: int = 15
    singularity_threshold: float = 0.01
    frames: int = 21
    workspace: bool = True
    static_figures: bool = False
    sections: bool = True

    def __post_init__(self) -> None:
        if not 2 <= self.resolution <= 200:
            raise ValueError(f"resolution must be in [2, 200], got {self.resolution}")
        if not 0.0 <= self.singularity_threshold <= 1.0:
            raise ValueError(f"singularity_threshold must be in [0, 1], got {self.singularity_threshold}")
        if not 1 <= self.frames <= 200:
            raise ValueError(f"frames must be in [1, 200], got {self.frames}")


def write_plotly(output: Path) -> Path:
    """Write the one shared copy of the plotly library into ``output``."""
    from plotly.offline import get_plotlyjs

    return write_text_atomic(output / "plotly.min.js", get_plotlyjs())


def evaluate_examples() -> list[dict[str, Any]]:
    """Every registered seed example evaluated; one that raises is a red row with its error."""
    from parakin.examples import examples

    rows = []
    for key, ex in sorted(examples().items()):
        start = time.perf_counter()
        try:
            row = ex.evaluate()
            row["error"] = ""
        except Exception as exc:  # a broken example must show up red, not hide the others
            row = {"id": ex.id, "seed": ex.seed, "section": ex.section, "quantity": ex.quantity,
                   "published": ex.published, "computed": None, "tolerance": ex.tolerance, "agrees": False,
                   "note": ex.note, "robot": ex.robot, "error": f"{type(exc).__name__}: {exc}"}
        row["seconds"] = round(time.perf_counter() - start, 4)
        rows.append(row)
    return rows


def _workspace(robot: Any, options: ReportOptions, folder: Path, rel: str) -> dict[str, Any]:
    """A reduced-resolution sweep: the family's own (custom) one, or the generic pose-grid sweep."""
    from parakin.analysis.workspace import WorkspaceRequest, custom_workspace

    n = options.resolution
    full = f"`parakin workspace {robot.name} --resolution 31` runs the full sweep."
    special = custom_workspace(robot.architecture)
    if special is not None:
        pngs = []
        with tempfile.TemporaryDirectory() as tmp:
            where = Path(tmp) if options.static_figures else None
            payload = special(robot, WorkspaceRequest(n, options.singularity_threshold, where, None, {}))
            for path in sorted(Path(tmp).glob("*.png")):
                target = folder / path.name
                with atomic_path(target) as out:
                    shutil.copyfile(path, out)
                pngs.append(f"{rel}/{path.name}")
        note = f"The family's own workspace sweep at a reduced resolution ({n} points per axis). {full}"
        if not options.static_figures:
            note += f" Its figures are not drawn here (`parakin workspace {robot.name} -o DIR` draws them)."
        return {"summary": payload.get("summary"), "png": pngs, "note": note, "figure": None}
    target, what = robot, ""
    if robot.kind is RobotKind.SWITCHED:
        mode = robot.modes()[0]
        target, what = robot.mode(mode), f" of mode {mode}"
    if target.kind is not RobotKind.HOLONOMIC:
        return {"note": f"No pose-grid workspace sweep for {robot.kind.value} robots.", "figure": None, "png": []}
    import parakin.cli.main  # noqa: F401  (cli.workspace needs the app defined first)
    from parakin.cli.workspace import run_workspace

    if options.static_figures:
        from parakin.viz.workspace_plots import plot_slices

    sweep = "orientation" if target.task_space is TaskSpace.SO3 else "position"
    result = run_workspace(target, sweep, n, options.singularity_threshold, show_progress=False)
    pngs = []
    if options.static_figures:
        pngs.append(f"{rel}/{plot_slices(result, folder / 'workspace.png', dpi=80).name}")
    held = "at the home orientation" if sweep == "position" else "at the home position"
    note = (
        f"{result.sweep} workspace{what} {held}, at a reduced resolution: {n} points per axis "
        f"({n ** 3} poses) over the default box. {full}"
    )
    return {"summary": result.summary(), "figure": workspace_figure(result), "png": pngs, "note": note}


def robot_section(name: str, options: ReportOptions, output: Path) -> dict[str, Any]:
    """Everything a robot page shows, computed (errors are recorded per section)."""
    from parakin.robots import load_robot

    start = time.perf_counter()
    try:
        robot = load_robot(name)
        described = robot.describe()
    except Exception as exc:  # e.g. a catalog file whose family is not registered: show it, go on
        error = f"load: {type(exc).__name__}: {exc}"
        return {"name": str(name), "slug": pages.slug(str(name)), "architecture": "?", "kind": "?", "task_space": "?", "dof": "?",
                "description": "This robot could not be loaded.", "reference": None, "describe": {},
                "scene": {"figure": None, "error": error, "note": "", "frames": 0},
                "workspace": {"figure": None, "png": []}, "sections": [], "errors": [error],
                "seconds": round(time.perf_counter() - start, 3)}
    errors: list[str] = []
    section: dict[str, Any] = {
        "name": robot.name,
        "slug": pages.slug(robot.name),
        "architecture": robot.architecture,
        "kind": robot.kind.value,
        "task_space": robot.task_space.value,
        "dof": robot.dof,
        "description": str(described.get("description", "") or ""),
        "reference": described.get("reference"),
        "describe": described,
    }
    try:
        scene = robot_scene(robot, options.frames)
        section["scene"] = {"figure": scene_figure(scene, f"{robot.name}"), "note": scene["note"],
                            "frames": len(scene["frames"])}
    except Exception as exc:
        errors.append(f"scene: {type(exc).__name__}: {exc}")
        section["scene"] = {"figure": None, "error": errors[-1], "note": "", "frames": 0}
    if options.workspace:
        try:
            section["workspace"] = _workspace(robot, options, output / "robots" / section["slug"], section["slug"])
        except Exception as exc:
            errors.append(f"workspace: {type(exc).__name__}: {exc}")
            section["workspace"] = {"figure": None, "png": [], "error": errors[-1]}
    else:
        section["workspace"] = {"figure": None, "png": [], "note": "Workspace sweeps were not run (--no-workspace)."}
    if options.sections:
        from parakin.report.sections import run_sections

        section["sections"], failed = run_sections(robot, options)
        errors += failed
    else:
        section["sections"] = []
    section["errors"] = errors
    section["seconds"] = round(time.perf_counter() - start, 3)
    return section


def build_site(
    names: Sequence[str],
    output: str | Path,
    options: ReportOptions = ReportOptions(),
    command: str = "parakin report",
    progress: Progress | None = None,
) -> dict[str, Any]:
    """Write the site for the robots ``names`` into ``output``; return its self-describing summary.

    ``progress(done, total, label)`` is called after each step (the library never prints).
    """
    output = Path(output)
    start = time.perf_counter()
    meta = {
        "parakin_version": __version__,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "parameters": asdict(options),
        "command": command,
    }
    total = len(names) + 2
    write_plotly(output)
    rows = evaluate_examples()
    if progress:
        progress(1, total, "seed examples")
    robots = []
    for k, name in enumerate(names):
        section = robot_section(name, options, output)
        own = [r for r in rows if r.get("robot") == section["name"]]
        html = pages.page(f"{section['name']}: {section['architecture']}", pages.robot_body(section, own, meta), "../", meta)
        write_text_atomic(output / "robots" / f"{section['slug']}.html", html)
        robots.append(section)
        if progress:
            progress(k + 2, total, section["name"])
    write_text_atomic(output / "index.html", pages.page("parakin report", pages.index_body(robots, rows, meta), "", meta, plots=False))
    summary = {
        **meta,
        "output": str(output),
        "index": str(output / "index.html"),
        "robots": [
            {
                "robot": r["name"],
                "page": f"robots/{r['slug']}.html",
                "scene_frames": r["scene"]["frames"],
                "sections": [s["title"] for s in r.get("sections", [])],
                "workspace": r["workspace"].get("summary"),
                "errors": r["errors"],
                "seconds": r["seconds"],
            }
            for r in robots
        ],
        "examples": rows,
        "examples_agreeing": sum(bool(r["agrees"]) for r in rows),
        "errors": sum(len(r["errors"]) for r in robots) + sum(bool(r["error"]) for r in rows),
    }
    summary["seconds"] = round(time.perf_counter() - start, 3)
    write_text_atomic(output / "report.json", pages.to_json(summary, indent=2) + "\n")
    if progress:
        progress(total, total, "index")
    return summary
