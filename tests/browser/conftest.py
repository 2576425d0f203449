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


@pytest.fixture(scope="session")
def site() -> Path:
    """The report of the whole catalog at a low resolution, built once into out/browser-report/.

    Every page is opened (issue #10: "every page loads from file://"); the low resolution only
    thins the sweeps, the page structure is the one `make run` writes.
    """
    from parakin.model import catalog
    from parakin.report import ReportOptions, build_site

    target = OUT / "browser-report"
    if target.exists():
        shutil.rmtree(target)
    build_site(catalog.names(), target, ReportOptions(resolution=7, frames=9), command="tests/browser")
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
