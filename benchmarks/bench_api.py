"""Python API benchmark: a warm ``asymgear.stiffness(case)`` beside the warm CLI call
``asymgear stiffness CASE --json`` (the same case, the same warm cache), in one process.

    .venv/bin/python benchmarks/bench_api.py            # the small FE model of tests/test_api.py
    .venv/bin/python benchmarks/bench_api.py --repeats 9

Figures: the median wall seconds of ``--repeats`` calls (>= 5) of each, alternated, after one
cold call that fills the cache; the peak of the Python heap during a call (tracemalloc, in
an untimed call: numpy arrays included); the ratio API / CLI (goal <= 1). Both write their run folder
(``runs=`` the same temporary folder), as the command does.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import io
import statistics
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import asymgear  # noqa: E402

CASE = ROOT / "cases" / "paper_asymmetric_25.toml"
SMALL = {
    "fem.refinement": 0.5, "fem.profile_points": 6, "fem.axial_points": 4, "fem.max_offset": 1, "fem.teeth_each_side": 2,
    "pair.face_width_mm": 10.0, "ltca.axial_points": 12, "ltca.positions": 8,
}


def measured(fn: Callable[[], object]) -> tuple[float, float]:
    """(wall seconds of one call of ``fn``, peak Python heap MB of another, traced: tracing
    slows a call, so it is not the timed one)."""
    start = time.perf_counter()
    fn()
    seconds = time.perf_counter() - start
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1] / 1e6
    tracemalloc.stop()
    return seconds, peak


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5, help="warm calls of each (>= 5)")
    repeats = max(5, ap.parse_args().repeats)
    with tempfile.TemporaryDirectory() as tmp:
        runs, cache = Path(tmp) / "runs", Path(tmp) / "c.sqlite"
        argv = ["stiffness", str(CASE), *(x for k, v in SMALL.items() for x in ("--set", f"{k}={v!r}")),
                "--runs", str(runs), "--cache", str(cache), "--json"]

        def cli() -> None:
            with contextlib.redirect_stdout(io.StringIO()):
                assert asymgear.main(argv) == 0

        def api() -> None:
            asymgear.stiffness(asymgear.load_case(CASE, **SMALL), runs=runs, cache=cache)

        cold = time.perf_counter()
        cli()  # fills the cache (FE, LTCA, dense LTCA, fits) and imports every stage
        cold = time.perf_counter() - cold
        api()
        rows: dict[str, list[tuple[float, float]]] = {"CLI (asymgear.main)": [], "API (asymgear.stiffness)": []}
        calls = {"CLI (asymgear.main)": cli, "API (asymgear.stiffness)": api}
        for i in range(repeats):  # alternated, each first every other time, so drift hits both alike
            for name in sorted(calls, reverse=bool(i % 2)):
                gc.collect()
                rows[name].append(measured(calls[name]))
    print(f"warm stiffness, small FE model of {CASE.name} (cold call {cold:.1f} s), median of {repeats}:")
    medians = {}
    for name, values in rows.items():
        t, peak = statistics.median(v[0] for v in values), statistics.median(v[1] for v in values)
        medians[name] = t
        print(f"  {name:<26} {t * 1e3:8.1f} ms   peak heap {peak:7.1f} MB")
    ratio = medians["API (asymgear.stiffness)"] / medians["CLI (asymgear.main)"]
    print(f"  API / CLI {ratio:.3f} (goal <= 1)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
