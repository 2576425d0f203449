"""The report in chromium from file://: no console errors, every plot drawn, animations play, tables complete."""

from __future__ import annotations

from pathlib import Path


RENDERED = """() => Array.from(document.querySelectorAll('div.plot')).map(d => ({
    id: d.id,
    kind: d.dataset.kind,
    ready: d.dataset.ready === '1',
    canvas: d.querySelectorAll('canvas').length,
    svg: d.querySelectorAll('svg.main-svg').length,
}))"""


def _open(page, path: Path) -> list[dict]:
    page.goto(path.as_uri(), wait_until="load")
    page.wait_for_function(
        "() => Array.from(document.querySelectorAll('div.plot')).every(d => d.dataset.ready === '1')", timeout=120_000
    )
    return page.evaluate(RENDERED)


def test_every_page_loads_without_errors_and_draws_its_plots(site, page, out_dir):
    """Also checks that each robot page lists its own seed examples, and saves the CI artifacts
    out/screenshots/index.png and hexapod.png (no second load of a page)."""
    from parakin.examples import examples

    registry = examples()
    pages = [site / "index.html"] + sorted((site / "robots").glob("*.html"))
    assert len(pages) >= 2
    shots = out_dir / "screenshots"
    shots.mkdir(parents=True, exist_ok=True)
    problems = []
    drawn = 0
    for path in pages:
        page.errors.clear()
        plots = _open(page, path)
        if path.name in ("index.html", "hexapod.html"):
            page.screenshot(path=str(shots / f"{path.stem}.png"), full_page=False)
            assert (shots / f"{path.stem}.png").stat().st_size > 10_000
        problems += [f"{path.name}: {e}" for e in page.errors]
        for p in plots:
            # WebGL figures need their canvas; every plotly figure has its SVG layer.
            ok = p["ready"] and p["svg"] > 0 and (p["canvas"] > 0 or p["kind"] != "3d")
            if not ok:
                problems.append(f"{path.name}: plot #{p['id']} not rendered: {p}")
            drawn += ok
        if path.parent.name == "robots":
            if "scene" not in [p["id"] for p in plots] and not page.locator("text=could not be loaded").count():
                problems.append(f"{path.name}: no 3-D view")
            own = page.eval_on_selector_all("table#examples tbody tr", "rows => rows.map(r => r.dataset.exampleId)")
            expected = sorted(k for k, e in registry.items() if e.robot == path.stem)
            if sorted(own) != expected:
                problems.append(f"{path.name}: examples {sorted(own)} != {expected}")
    assert not problems, "\n".join(problems)
    assert drawn > 0


def test_examples_table_has_one_row_per_registered_example(site, page):
    from parakin.examples import examples

    _open(page, site / "index.html")
    ids = page.eval_on_selector_all("table#examples tbody tr", "rows => rows.map(r => r.dataset.exampleId)")
    assert sorted(ids) == sorted(examples())
    colours = page.eval_on_selector_all(
        "table#examples tbody td.verdict", "cells => cells.map(c => getComputedStyle(c).backgroundColor)"
    )
    assert set(colours) <= {"rgb(200, 239, 200)", "rgb(246, 196, 196)"}  # green or red, nothing else


def test_animation_plays_and_moves_the_platform(site, page):
    _open(page, site / "robots" / "hexapod.html")
    assert int(page.get_attribute("#scene", "data-frames")) > 1
    before = page.evaluate("() => document.getElementById('scene').data.map(t => t.z.slice())")
    page.evaluate(
        "() => { window.__frames = []; document.getElementById('scene')"
        ".on('plotly_animatingframe', e => window.__frames.push(e.name)); }"
    )
    page.locator("#scene .updatemenu-button", has_text="play").click()
    page.wait_for_function("() => window.__frames.length >= 3", timeout=120_000)
    after = page.evaluate("() => document.getElementById('scene').data.map(t => t.z.slice())")
    assert after != before  # the platform moved
    assert not page.errors, page.errors


def test_maneuver_animation_plays(site, page):
    """A planned maneuver (nS-2UPS, thesis ch. 8) is an animation whose play button moves the platform."""
    pages = [p for p in sorted((site / "robots").glob("*.html")) if 'id="maneuver-' in p.read_text()]
    assert pages, "no robot page of the browser report has a maneuver animation"
    path = next((p for p in pages if p.stem.startswith("ns2ups")), pages[0])
    _open(page, path)
    div = page.evaluate("() => document.querySelector('div.plot[id^=\"maneuver-\"]').id")
    assert int(page.get_attribute(f"#{div}", "data-frames")) > 1
    before = page.evaluate(f"() => document.getElementById('{div}').data.map(t => t.x.slice())")
    page.evaluate(
        f"() => {{ window.__mframes = []; document.getElementById('{div}')"
        ".on('plotly_animatingframe', e => window.__mframes.push(e.name)); }"
    )
    page.locator(f"#{div} .updatemenu-button", has_text="play").click()
    page.wait_for_function("() => window.__mframes.length >= 3", timeout=120_000)
    after = page.evaluate(f"() => document.getElementById('{div}').data.map(t => t.x.slice())")
    assert after != before  # the platform turned
    assert page.locator("section.family table.parameters").count() >= 1  # the page says what it used
    assert not page.errors, page.errors
