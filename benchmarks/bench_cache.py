"""Stiffness database: hit and store times against plain .npz files, and a warm ``asymgear stiffness``.

Run: .venv/bin/python benchmarks/bench_cache.py [--fe]

1. fetch() of a compliance-sized entry (5 x 600 x 600 float64, 14 MB) and of a small one,
   side by side with np.savez / np.load of the same arrays to a file (the baseline).
2. Wall time of a warm ``asymgear stiffness`` of the paper 25/20 case in a fresh process
   (target <= 2 s), beside ``asymgear db list`` (the CLI's start-up alone). The cache is
   filled first; without --fe the FE compliance is replaced by ltca.synthetic (the warm
   path reads the same cache entries either way: the LTCAs and the fit).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pipelines import cache  # noqa: E402
from timing import median_time  # noqa: E402
from pipelines.io import npz_bytes, read_npz  # noqa: E402

REPEAT = 7
CASE = ROOT / "cases" / "paper_asymmetric_25.toml"


def _median(f, repeat: int = REPEAT) -> float:
    return median_time(f, repeat)[0]


def storage(folder: Path) -> None:
    rng = np.random.default_rng(0)
    for label, arrays in [
        ("compliance 14 MB", {"matrix": rng.random((5, 600, 600)), "axial": rng.random(20)}),
        ("fit 1 kB", {"mean": np.array(7e8), "cos": rng.random(8), "sin": rng.random(8)}),
    ]:
        db, npz = folder / f"{label[:4]}.sqlite", folder / f"{label[:4]}.npz"
        counter = iter(range(10**9))
        store = _median(lambda: cache.fetch(db, "bench", {"i": next(counter)}, lambda: arrays))
        hit = _median(lambda: cache.fetch(db, "bench", {"i": 0}, lambda: arrays))
        write = _median(lambda: npz.write_bytes(npz_bytes(arrays)))
        read = _median(lambda: read_npz(npz.read_bytes()))
        print(f"{label:17s}  cache store {store * 1e3:8.2f} ms  (npz write {write * 1e3:7.2f} ms, x{store / write:5.2f})   "
              f"cache hit {hit * 1e3:7.2f} ms  (npz read {read * 1e3:6.2f} ms, x{hit / read:5.2f})")


_FILL = """
import sys
import numpy as np
from ltca.plane import plane_of_action
from ltca.synthetic import pair_compliances
from pipelines.commands import common, geometry as geometry_stage, ltca as ltca_stage, stiffness
from pipelines.config import load_case

def synthetic(case, ctx, flank="drive"):
    return pair_compliances(plane_of_action(geometry_stage.result(case, ctx)), flank)

if sys.argv[3] == "synthetic":
    ltca_stage.compliances = synthetic
stiffness.run_stage(load_case(sys.argv[1]), common.StageContext(sys.argv[2] + "/runs", sys.argv[2] + "/c.sqlite"))
"""


def warm_stiffness(folder: Path, fe: bool) -> None:
    cli = str(ROOT / ".venv" / "bin" / "asymgear")
    t = time.perf_counter()
    subprocess.run([sys.executable, "-c", _FILL, str(CASE), str(folder), "fe" if fe else "synthetic"], cwd=ROOT, check=True)
    print(f"cold fill ({'FE' if fe else 'synthetic compliance'}): {time.perf_counter() - t:.1f} s")
    args = ["--cache", str(folder / "c.sqlite")]

    def run(cmd: list[str]) -> None:
        subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)

    warm = _median(lambda: run([cli, "stiffness", str(CASE), "--json", "--runs", str(folder / "runs"), *args]), 5)
    startup = _median(lambda: run([cli, "db", "list", *args]), 5)
    verdict = "ok" if warm <= 2.0 else "OVER the 2 s target"
    print(f"warm `asymgear stiffness`: {warm:.2f} s wall (median of 5; target <= 2 s: {verdict}); "
          f"`asymgear db list` (CLI start-up): {startup:.2f} s; stiffness work beyond start-up: {warm - startup:.2f} s")


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        storage(folder)
        warm_stiffness(folder, "--fe" in sys.argv)


if __name__ == "__main__":
    main()
