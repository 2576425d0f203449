"""Run every ``benchmarks/bench_*.py`` and write one markdown table (``make bench``).

Each module defines ``run(quick: bool) -> list[dict[str, str]]`` with the keys
``benchmark, parakin, baseline, ratio, target, met``; rows of one module are
measured side by side in one run.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import platform
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

HERE = Path(__file__).resolve().parent
COLUMNS = ["benchmark", "parakin", "baseline", "ratio", "target", "met"]


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import numpy

    load = ", load average at start %.2f" % os.getloadavg()[0] if hasattr(os, "getloadavg") else ""
    blas = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    return (f"{cpu}, {os.cpu_count()} cores{load}, Python {platform.python_version()}, numpy {numpy.__version__}, "
            f"OPENBLAS_NUM_THREADS={blas}")


def load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    # Registered under its name so that its functions pickle for worker processes.
    sys.modules[path.stem] = module
    spec.loader.exec_module(module)
    return module


def calibration_ms() -> float:
    """Best of 5 timings (ms) of a fixed mixed workload: a Python float loop and batched 6x6 LAPACK.

    This machine's speed drifts (the CPU time of identical work has varied by 1.7x between
    minutes), so every section states the calibration measured before and after it: compare
    sections and runs through it (lower is a faster machine state).
    """
    import numpy as np

    a = np.random.default_rng(0).normal(size=(2000, 6, 6))
    gram = a @ np.swapaxes(a, -1, -2)
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        x = 0.0
        for k in range(100_000):
            x += k * 1e-9
        np.linalg.eigvalsh(gram)
        best = min(best, time.perf_counter() - t0)
    return 1e3 * best


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--output", type=Path, default=HERE / "results.md")
    parser.add_argument("--quick", action="store_true", help="small sizes (smoke test)")
    parser.add_argument("--only", default=None, help="run only bench_<ONLY>.py")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(HERE.parent / "src"))
    from parakin import __version__
    from parakin.fileio import write_text_atomic

    lines = [
        "# parakin benchmarks",
        "",
        f"parakin {__version__}, {datetime.now(timezone.utc).isoformat(timespec='seconds')}, {machine()}.",
        "Each section is one module, measured side by side in one run (`make bench`). The calibration of"
        " each section (a fixed workload, see `calibration_ms` in benchmarks/run.py) shows the machine's"
        " speed at the time: it drifts by up to 1.7x, so compare runs through it.",
        "",
    ]
    failures = 0
    for path in sorted(HERE.glob("bench_*.py")):
        if args.only and path.stem != f"bench_{args.only}":
            continue
        before = calibration_ms()
        t0 = time.perf_counter()
        try:
            rows = load(path).run(quick=args.quick)
        except Exception as exc:  # a broken benchmark is reported, the others still run
            failures += 1
            lines += [f"## {path.stem}", "", f"FAILED: {type(exc).__name__}: {exc}", ""]
            print(f"{path.stem}: FAILED {exc}", file=sys.stderr)
            continue
        elapsed = time.perf_counter() - t0
        after = calibration_ms()
        lines += [f"## {path.stem} ({elapsed:.1f} s; calibration {before:.1f} ms before, {after:.1f} ms after)", "", "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
        for row in rows:
            lines.append("| " + " | ".join(str(row.get(c, "-")) for c in COLUMNS) + " |")
        lines.append("")
        print(f"{path.stem}: {len(rows)} rows in {elapsed:.1f} s", file=sys.stderr)
    write_text_atomic(args.output, "\n".join(lines) + "\n")
    print(f"wrote {args.output}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
