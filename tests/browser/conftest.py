"""A real browser on the report: Debian's chromium driven headless by Playwright (never a downloaded browser).

``.ci/run`` installs ``chromium`` when ``/usr/bin/chromium`` is missing; without it (or without
the ``playwright`` package of the test extra) these tests fail with a message saying so: they
are never skipped silently.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

CHROMIUM = Path("/usr/bin/chromium")
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "out"


@pytest.fixture(scope="session")
def out_dir() -> Path:
    """The repository's out/ (CI artifacts: the browser report and the screenshots)."""
    return OUT


def _variant(robot) -> tuple:
    """What decides how a robot's page is drawn: kind, task space, workspace sweep, scene geometry."""
    from parakin.analysis.workspace import custom_workspace
    from parakin.robots.protocols import RobotKind

    target = robot.mode(robot.modes()[0]) if robot.kind is RobotKind.SWITCHED else robot
    geometry = "describe"
    if target.kind is RobotKind.HOLONOMIC:
        details = target.inverse_kinematics(target.home).details
        geometry = next((k for k in ("platform_points_world", "actuator_points") if k in details), "describe")
    return (robot.kind.value, robot.task_space.value, custom_workspace(robot.architecture) is not None, geometry)


def representatives() -> list[str]:
    """One catalog robot per page variant (:func:`_variant`): the hexapod, else one with seed examples.

    A page with WebGL figures costs seconds of software rendering, so the browser opens one
    page of each kind; the builder tests (tests/report) cover every robot.
    """
    from parakin.model import catalog
    from parakin.robots import load_robot

    from parakin.examples import examples

    with_examples = sorted({e.robot for e in examples().values() if e.robot in catalog.names()})
    chosen: dict[tuple, str] = {}
    for name in ["hexapod"] + with_examples + catalog.names():  # prefer robots whose pages have examples
        try:
            variant = _variant(load_robot(name))
        except Exception:  # a file whose family is not registered: its error page is one more variant
            variant = ("unloadable",)
        chosen.setdefault(variant, name)
    return sorted(chosen.values())


@pytest.fixture(scope="session")
def site() -> Path:
    """The report of :func:`representatives` at a low resolution, built once into out/browser-report/."""
    from parakin.report import ReportOptions, build_site

    target = OUT / "browser-report"
    if target.exists():
        shutil.rmtree(target)
    build_site(representatives(), target, ReportOptions(resolution=7, frames=9), command="tests/browser")
    return target


@pytest.fixture(scope="session")
def browser():
    if not CHROMIUM.exists():
        pytest.fail(f"{CHROMIUM} is missing: install Debian's chromium (`apt-get install -y chromium`; .ci/run does)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.fail("the playwright package is missing: `pip install -e '.[test]'` installs it")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=FLAGS, headless=True)
        yield b
        b.close()


@pytest.fixture
def page(browser):
    """A fresh page that records console errors and uncaught exceptions in ``page.errors``."""
    context = browser.new_context(viewport={"width": 1200, "height": 900})
    pg = context.new_page()
    # Generous: software WebGL on a shared 2-core machine; an idle one renders a page in about a second.
    pg.set_default_timeout(120_000)
    pg.errors = []
    pg.on("console", lambda m: pg.errors.append(f"console {m.type}: {m.text}") if m.type == "error" else None)
    pg.on("pageerror", lambda e: pg.errors.append(f"page error: {e}"))
    yield pg
    context.close()
