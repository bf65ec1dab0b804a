"""Stiffness database: hit and store times against plain .npz files, and a warm ``asymgear stiffness``.

Run: .venv/bin/python benchmarks/bench_cache.py [--fe] [--baseline OLD_CACHE_PY] [--no-warm]

1. fetch() of a compliance-sized entry (5 x 600 x 600 float64, 14 MB) and of a small one,
   side by side with np.savez / np.load of the same arrays to a file (the baseline). Keyed
   with ``code=`` (the source digest) and checked with a ``validate`` of the kind, as the
   stages call it. With ``--baseline`` (e.g. ``git show OLD:pipelines/cache.py > /tmp/old.py``)
   the same store and hit of that older cache module run beside it, in the same process.
2. Wall time of a warm ``asymgear stiffness`` of the paper 25/20 case in a fresh process
   (target <= 2 s), beside ``asymgear db list`` (the CLI's start-up alone). The cache is
   filled first; without --fe the FE compliance is replaced by ltca.synthetic (the warm
   path reads the same cache entries either way: the LTCAs and the fit).
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from asymgear.pipelines import cache  # noqa: E402
from timing import median_time  # noqa: E402
from asymgear.pipelines.io import npz_bytes, read_npz  # noqa: E402

REPEAT = 7
CASE = ROOT / "cases" / "paper_asymmetric_25.toml"


def _median(f, repeat: int = REPEAT) -> float:
    return median_time(f, repeat)[0]


def _baseline(path: str | None):
    """The cache module at ``path`` (an older pipelines/cache.py), or None."""
    if path is None:
        return None
    import importlib.util

    spec = importlib.util.spec_from_file_location("baseline_cache", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def storage(folder: Path, old) -> None:
    rng = np.random.default_rng(0)
    for label, arrays, record in [
        ("compliance 14 MB", {"matrix": rng.random((5, 600, 600)), "axial": rng.random(20)}, {"matrix": "f o P P", "axial": "f z"}),
        ("fit 1 kB", {"mean": np.array(7e8), "cos": rng.random(8), "sin": rng.random(8)}, {"mean": "f", "cos": "f H", "sin": "f H"}),
    ]:
        db, npz = folder / f"{label[:4]}.sqlite", folder / f"{label[:4]}.npz"
        counter = iter(range(10**9))
        keyed = {"code": "asymgear.pipelines.stages.fem", "validate": lambda a, r=record: cache.check_record(a, r)}
        store = _median(lambda: cache.fetch(db, "bench", {"i": next(counter)}, lambda: arrays, **keyed))
        hit = _median(lambda: cache.fetch(db, "bench", {"i": 0}, lambda: arrays, **keyed))
        write = _median(lambda: npz.write_bytes(npz_bytes(arrays)))
        read = _median(lambda: read_npz(npz.read_bytes()))
        print(f"{label:17s}  cache store {store * 1e3:8.2f} ms  (npz write {write * 1e3:7.2f} ms, x{store / write:5.2f})   "
              f"cache hit {hit * 1e3:7.2f} ms  (npz read {read * 1e3:6.2f} ms, x{hit / read:5.2f})")
        if old is not None:  # new and old alternate call by call, so the machine's load hits both alike
            db_old = folder / f"{label[:4]}-old.sqlite"
            pairs = {
                "store": (lambda: cache.fetch(db, "bench", {"i": next(counter)}, lambda: arrays, **keyed),
                          lambda: old.fetch(db_old, "bench", {"i": next(counter)}, lambda: arrays)),
                "hit": (lambda: cache.fetch(db, "bench", {"i": 0}, lambda: arrays, **keyed),
                        lambda: old.fetch(db_old, "bench", {"i": 0}, lambda: arrays)),
            }
            old.fetch(db_old, "bench", {"i": 0}, lambda: arrays)
            for what, (new_fn, old_fn) in pairs.items():
                times = [(median_time(new_fn, 1)[0], median_time(old_fn, 1)[0]) for _ in range(3 * REPEAT)]
                t_new, t_old = (statistics.median(t[k] for t in times) for k in (0, 1))
                print(f"{'':17s}  {what:5s} new {t_new * 1e3:8.2f} ms, baseline {t_old * 1e3:8.2f} ms: new/old x{t_new / t_old:5.2f} "
                      f"(medians of {3 * REPEAT} alternating calls)")


_FILL = """
import sys
import numpy as np
from asymgear.ltca.plane import plane_of_action
from asymgear.ltca.synthetic import pair_compliances
from asymgear.pipelines.context import StageContext; from asymgear.pipelines.stages import geometry as geometry_stage, ltca as ltca_stage, stiffness
from asymgear.pipelines.case import load_case

def synthetic(case, ctx, flank="drive"):
    return pair_compliances(plane_of_action(geometry_stage.result(case, ctx)), flank)

if sys.argv[3] == "synthetic":
    ltca_stage.compliances = synthetic
stiffness.run_stage(load_case(sys.argv[1]), StageContext(sys.argv[2] + "/runs", sys.argv[2] + "/c.sqlite"))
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
        args = sys.argv[1:]
        storage(folder, _baseline(args[args.index("--baseline") + 1] if "--baseline" in args else None))
        if "--no-warm" not in args:
            warm_stiffness(folder, "--fe" in args)
    import resource

    print(f"peak memory of this process: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")


if __name__ == "__main__":
    main()
