"""The report site builder and `parakin report`: files, one shared plotly, tables, errors shown not hidden."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

import parakin.cli.report  # noqa: F401  (registers `report` on the app)
from parakin import __version__
from parakin.cli.main import app
from parakin.examples import registry
from parakin.examples.registry import SeedExample
from parakin.report import ReportOptions, build_site

FAST = ReportOptions(resolution=5, frames=4)
NO_SECTIONS = ReportOptions(resolution=5, frames=4, sections=False)  # tests/report/test_sections.py has those


@pytest.fixture
def fake_examples(monkeypatch):
    """Three examples only: one agreeing, one disagreeing, one whose computation raises (the built-in
    ones are left out: some take tens of seconds; the browser tests check the full table)."""
    import parakin.examples.catalog  # noqa: F401  (load the built-in ones first, then hide them)

    monkeypatch.setattr(registry, "_REGISTRY", {})

    def boom():
        raise RuntimeError("solver exploded")

    for ex in (
        SeedExample("test-agree", "thesis", "sec. 0", "two", 2.0, lambda: 1.0 + 1.0, 1e-12, robot="hexapod"),
        SeedExample("test-disagree", "thesis", "sec. 0", "three", 3.0, lambda: 2.5, 1e-3, robot="hexapod"),
        SeedExample("test-raises", "par4", "sec. 1", "x", 1.0, boom, 1e-3),
    ):
        monkeypatch.setitem(registry._REGISTRY, ex.id, ex)
    return registry.examples()


def _rows(html: str) -> list[str]:
    body = html.split('<table id="examples">', 1)[1].split("<tbody>", 1)[1].split("</tbody>", 1)[0]
    return re.findall(r'<tr class="(agree|disagree)" data-example-id="([^"]+)"', body)


def test_site_layout_and_shared_plotly(tmp_path, fake_examples):
    summary = build_site(["hexapod", "ns2ups", "3nspu"], tmp_path, NO_SECTIONS, command="test")
    assert (tmp_path / "index.html").is_file()
    for name in ("hexapod", "ns2ups", "3nspu"):
        assert (tmp_path / "robots" / f"{name}.html").is_file()
    # Plotly exactly once, at the root; pages load it relatively (offline from file://), nothing remote.
    scripts = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.js"))
    assert scripts == ["plotly.min.js"]
    assert (tmp_path / "plotly.min.js").stat().st_size > 1_000_000
    for page in tmp_path.rglob("*.html"):
        html = page.read_text()
        srcs = re.findall(r'<script src="([^"]+)"', html)
        assert srcs == ([] if page.parent == tmp_path else ["../plotly.min.js"])  # the index has no figure
        assert "cdn.plot.ly" not in html
        assert page.stat().st_size < 2_000_000  # small pages: the library is not inlined
        # Self-describing footer.
        assert f"parakin {__version__}" in html and summary["created"] in html and 'resolution=5' in html
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["parakin_version"] == __version__ and report["parameters"]["resolution"] == 5
    assert [r["robot"] for r in report["robots"]] == ["hexapod", "ns2ups", "3nspu"]


def test_examples_tables_one_row_per_example_green_or_red(tmp_path, fake_examples):
    summary = build_site(["hexapod"], tmp_path, FAST)
    rows = _rows((tmp_path / "index.html").read_text())
    assert sorted(i for _, i in rows) == sorted(fake_examples)
    verdict = dict((i, c) for c, i in rows)
    assert verdict["test-agree"] == "agree"
    assert verdict["test-disagree"] == "disagree"
    assert verdict["test-raises"] == "disagree"
    assert "RuntimeError: solver exploded" in (tmp_path / "index.html").read_text()
    # The robot page holds its own examples only.
    own = _rows((tmp_path / "robots" / "hexapod.html").read_text())
    assert sorted(i for _, i in own) == sorted(k for k, e in fake_examples.items() if e.robot == "hexapod")
    assert summary["errors"] == 1 and summary["examples_agreeing"] == sum(r["agrees"] for r in summary["examples"])


def test_workspace_section_says_it_is_reduced(tmp_path, no_examples):
    summary = build_site(["stewart-6-3", "ns2ups"], tmp_path, NO_SECTIONS)
    html = (tmp_path / "robots" / "stewart-6-3.html").read_text()
    assert "reduced resolution: 5 points per axis (125 poses)" in html
    assert 'id="workspace"' in html and 'id="scene"' in html
    ws = summary["robots"][0]["workspace"]
    assert ws["points"] == 125 and ws["grid"]["x"]["count"] == 5
    # A family with its own sweep (nS-2UPS, thesis sec. 7.6.1) reports its summary.
    assert summary["robots"][1]["workspace"]["sweep"] == "orientation-ex-ey-gamma"
    assert "reduced resolution (5 points per axis)" in (tmp_path / "robots" / "ns2ups.html").read_text()


def test_a_robot_that_fails_to_load_is_an_error_row(tmp_path, no_examples):
    bad = tmp_path / "broken.yaml"
    bad.write_text("name: broken\narchitecture: no-such-family\n")
    summary = build_site([str(bad), "s-3sps"], tmp_path / "site", FAST)
    assert summary["robots"][0]["errors"] and summary["robots"][0]["errors"][0].startswith("load: ")
    assert not summary["robots"][1]["errors"]
    assert "could not be loaded" in (tmp_path / "site" / "robots" / "broken.html").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken.yaml", "site"]  # nothing written beside the file
    assert "section error" in (tmp_path / "site" / "index.html").read_text()


def test_options_are_checked():
    with pytest.raises(ValueError, match="resolution"):
        ReportOptions(resolution=1)
    with pytest.raises(ValueError, match="singularity_threshold"):
        ReportOptions(singularity_threshold=2.0)


runner = CliRunner()


def test_cli_report_json(tmp_path, no_examples):
    result = runner.invoke(app, ["report", "hexapod", "delta", "-o", str(tmp_path), "--resolution", "4",
                                 "--frames", "3", "--json"])
    assert result.exit_code == 0, result.output
    body = json.loads(result.stdout)
    assert body["parakin_version"] == __version__
    assert set(body) >= {"output", "index", "created", "parameters", "seconds", "errors", "robots", "examples"}
    assert [r["robot"] for r in body["robots"]] == ["hexapod", "delta"]
    assert body["robots"][0]["scene_frames"] == 3
    assert Path(body["index"]).is_file()


def test_cli_report_bad_robot_is_exit_2(tmp_path):
    result = runner.invoke(app, ["report", "no-such-robot", "-o", str(tmp_path)])
    assert result.exit_code == 2
    assert not (tmp_path / "index.html").exists()


def test_every_catalog_robot_builds_without_section_errors(tmp_path, no_examples):
    """Each catalog robot gets its page with a 3-D view; the only errors allowed are files that do not load."""
    from parakin.model import catalog

    names = catalog.names()
    summary = build_site(names, tmp_path, ReportOptions(resolution=4, frames=3))
    assert [r["robot"] for r in summary["robots"]] == names
    for row in summary["robots"]:
        assert (tmp_path / row["page"]).is_file()
        if row["errors"]:
            assert len(row["errors"]) == 1 and row["errors"][0].startswith("load: "), row
        else:
            assert row["scene_frames"] >= 1, row


def test_static_figures_are_written_and_shown(tmp_path, no_examples):
    build_site(["s-3sps"], tmp_path, ReportOptions(resolution=4, frames=2, static_figures=True))
    png = tmp_path / "robots" / "s-3sps" / "workspace.png"
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert 'src="s-3sps/workspace.png"' in (tmp_path / "robots" / "s-3sps.html").read_text()
