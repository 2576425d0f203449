"""The main job (issue #10): the report of the whole catalog, as `make run` builds it."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from parakin.model import catalog
from parakin.report import ReportOptions, build_site


def _size(root: Path) -> int:
    return sum(p.stat().st_size for p in root.rglob("*") if p.is_file())


def run(quick: bool = False) -> list[dict[str, str]]:
    names = catalog.names()[:3] if quick else catalog.names()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "report"
        t0 = time.perf_counter()
        summary = build_site(names, out, ReportOptions(), command="benchmarks/bench_report.py")
        seconds = time.perf_counter() - t0
        size = _size(out)
        pages = len(list((out / "robots").glob("*.html")))
        shared = (out / "plotly.min.js").stat().st_size if (out / "plotly.min.js").exists() else 0
    errors = summary.get("errors", 0)
    errors = len(errors) if isinstance(errors, list) else errors
    return [
        {
            "benchmark": f"`make run`: report of the catalog ({len(names)} robots, default options)",
            "parakin": f"{seconds:.1f} s, {pages} robot pages, {errors} errors",
            "baseline": "-",
            "ratio": "-",
            "target": "< 180 s on 2 cores",
            "met": "yes" if seconds < 180 else "no",
        },
        {
            "benchmark": "report size on disk (out/report)",
            "parakin": f"{size / 1e6:.1f} MB ({shared / 1e6:.1f} MB of it the one shared plotly.min.js)",
            "baseline": "-",
            "ratio": "-",
            "target": "-",
            "met": "-",
        },
    ]
