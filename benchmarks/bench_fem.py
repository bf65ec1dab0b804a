"""FE compliance benchmark: today's path (a baseline git ref on its PARDISO call, and
optionally on SuperLU) against this tree (double and single-precision factor), per body
and phase, with peak RSS, side by side.

    flock /tmp/asymgear-fe.lock nice .venv/bin/python benchmarks/bench_fem.py   # paper 25/20, baseline main
    .venv/bin/python benchmarks/bench_fem.py --set fem.refinement=0.6 --repeats 3
    .venv/bin/python benchmarks/bench_fem.py --baseline-ref HEAD~5 --superlu    # + SuperLU (slow)
    .venv/bin/python benchmarks/bench_fem.py --convergence                      # this tree: refinement table

Each body of each path runs in its own fresh process (so its peak RSS is its own), the
paths alternating, after one untimed tiny run per tree (numba's compilation is not timed);
the baseline is ``git archive <ref>`` of this repository, run with this interpreter. Every process gets the environment the CLI gives (OpenBLAS on one thread, MKL
and numba on their defaults), so each path uses the threads it would use in
``asymgear fem``. Printed per body and path: DOFs, elements, wall seconds of mesh, assembly
(stiffness + load operators), factorization (with ordering and condensing), block solve
of both flanks' loads, near field, stress recovery and total, the CPU seconds, the peak
RSS, and the smallest scaled Jacobian. Then each new path's compliance matrices against
the baseline's, both flanks: max |G_new - G_old| / max |G_old| per offset (the max-norm
relative to the largest entry). Medians over ``--repeats``; the load average is printed,
since the machine is shared. Goals: <= 30 s per case for both bodies, <= 3 GB peak RSS.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

import numpy as np

from timing import TREE_IMPORTS  # benchmarks/ is on the path of a script run from it

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "paper_asymmetric_25.toml"
GOAL_CASE_S, GOAL_RSS_MB = 30.0, 3072.0

#: Child process: one FE body of a case on the tree at argv[1]; JSON on the last stdout line.
_CHILD = TREE_IMPORTS + r"""
import json, resource, sys, time
import numpy as np
from asymgear.fem.compliance import compliance
from asymgear.geometry import build_pair
from asymgear.pipelines.stages.fem import settings
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec
case = load_case(sys.argv[2], json.loads(sys.argv[5]))
gear = getattr(build_pair(pair_spec(case)), sys.argv[3])
c0 = time.process_time()
t0 = time.perf_counter()
run = compliance(gear, settings(case), case.material.youngs_modulus, case.material.poisson_ratio)
wall, cpu = time.perf_counter() - t0, time.process_time() - c0
np.save(sys.argv[4], np.stack([run.compliance.matrix, run.coast.matrix]))
out = {k: getattr(run, k, None) for k in ("dofs", "elements", "solver", "mesh_s", "assemble_s", "factor_s",
                                         "solve_s", "near_field_s", "stress_s", "min_scaled_jacobian")}
out.update(total_s=wall, cpu_s=cpu, peak_rss_MB=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
           pitch=run.compliance.point_compliance(gear.pitch_radius, 0.0))
print(json.dumps(out))
"""


def export(ref: str, into: Path) -> Path:
    """``git archive ref`` of this repository unpacked into ``into``."""
    tar = into / "baseline.tar"
    subprocess.run(["git", "archive", "-o", str(tar), ref], cwd=ROOT, check=True)
    with tarfile.open(tar) as t:
        t.extractall(into / "tree", filter="data")
    return into / "tree"


def body_run(tree: Path, case: Path, body: str, overrides: list[str], out: Path) -> dict:
    """One body on ``tree`` in a fresh process, with the CLI's thread settings (module doc)."""
    env = {**os.environ, "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS", "1")}
    done = subprocess.run([sys.executable, "-c", _CHILD, str(tree), str(case), body, str(out), json.dumps(overrides)],
                          capture_output=True, text=True, env=env, cwd=tree)
    if done.returncode != 0:
        raise SystemExit(f"{tree} {body} failed with exit code {done.returncode} (-9: killed, e.g. out of memory):\n"
                         f"{done.stderr[-3000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def _median(runs: list[dict]) -> dict:
    return {k: (statistics.median(r[k] for r in runs) if isinstance(runs[0][k], float) else runs[0][k]) for k in runs[0]}


#: A tiny model run once per tree before the timed runs: its numba kernels compile then.
WARM_UP = ["fem.refinement=0.3", "fem.profile_points=4", "fem.axial_points=4", "fem.teeth_each_side=2",
           "fem.max_offset=1"]
PHASES = ("mesh_s", "assemble_s", "factor_s", "solve_s", "near_field_s", "stress_s", "total_s", "cpu_s")


def _row(label: str, r: dict) -> str:
    cells = " ".join(f"{r[k]:7.1f}" if r.get(k) is not None else "      -" for k in PHASES)
    jac = f"{r['min_scaled_jacobian']:6.3f}" if r.get("min_scaled_jacobian") is not None else "     -"
    return f"{label:<18} {r['dofs']:>7d} {r['elements']:>6d} {cells} {r['peak_rss_MB']:8.0f} {jac}  {r['pitch']:.5e}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default=str(CASE))
    ap.add_argument("--baseline-ref", default="main", help="git ref of today's path (default main)")
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    help="case override for both paths, e.g. fem.refinement=0.7 (a smaller model)")
    ap.add_argument("--superlu", action="store_true", help="also run the baseline with fem.solver=superlu")
    ap.add_argument("--convergence", action="store_true", help="this tree only: refinement table of the pinion")
    ap.add_argument("--refinements", default="1,1.25,1.5", help="for --convergence")
    args = ap.parse_args()
    case = Path(args.case).resolve()
    print(f"case {case.name} {' '.join(args.overrides)}; load average at start {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print(f"{'body / path':<18} {'dofs':>7} {'elems':>6}    mesh     asm  factor   solve  nearf  stress   total     cpu  peakMB  minSJ  pitch m/N")
    with tempfile.TemporaryDirectory(prefix="bench_fem_") as tmp:
        work = Path(tmp)
        if args.convergence:
            for r in args.refinements.split(","):
                res = body_run(ROOT, case, "pinion", [f"fem.refinement={r}"], work / "m.npy")
                print(_row(f"pinion r={r}", res))
            return 0
        paths = {"old pardiso": (export(args.baseline_ref, work), [*args.overrides, "fem.solver=\"pardiso\""]),
                 "new": (ROOT, list(args.overrides)),
                 "new single": (ROOT, [*args.overrides, "fem.precision=\"single\""])}
        if args.superlu:
            paths["old superlu"] = (paths["old pardiso"][0], [*args.overrides, "fem.solver=\"superlu\""])
        for tree in {tree for tree, _ in paths.values()}:  # numba compiles into the tree's cache, untimed
            body_run(tree, case, "pinion", [*args.overrides, *WARM_UP], work / "warm_up.npy")
        per_case = {name: 0.0 for name in paths}
        peak = {name: 0.0 for name in paths}
        for body in ("pinion", "gear"):
            results: dict[str, list[dict]] = {name: [] for name in paths}
            for _ in range(max(1, args.repeats)):
                for name, (tree, extra) in paths.items():  # alternate the paths
                    results[name].append(body_run(tree, case, body, extra, work / f"{name.replace(' ', '_')}_{body}.npy"))
            for name in paths:
                med = _median(results[name])
                per_case[name] += med["total_s"]
                peak[name] = max(peak[name], med["peak_rss_MB"])
                print(_row(f"{body} {name}", med))
            old = np.load(work / f"old_pardiso_{body}.npy")
            for name in ("new", "new single"):
                new = np.load(work / f"{name.replace(' ', '_')}_{body}.npy")
                if old.shape != new.shape:
                    print(f"  {body} {name}: grid or offsets differ from the baseline's, not compared")
                    continue
                for f, flank in enumerate(("drive", "coast")):
                    scale = np.abs(old[f]).max()
                    per_offset = [np.abs(new[f, k] - old[f, k]).max() / scale for k in range(old.shape[1])]
                    print(f"  {body} {name} {flank}: max |G_new - G_old| / max |G_old| per offset: "
                          + ", ".join(f"{x:.1e}" for x in per_offset))
        print("\nper case (both bodies, medians):")
        for name in paths:
            ok = "OK" if per_case[name] <= GOAL_CASE_S else "over"
            print(f"  {name:<12} {per_case[name]:7.1f} s (goal {GOAL_CASE_S:.0f} s: {ok}), "
                  f"peak RSS {peak[name]:.0f} MB (goal {GOAL_RSS_MB:.0f}: {'OK' if peak[name] <= GOAL_RSS_MB else 'over'})")
        base = per_case["old pardiso"]
        for name in ("new", "new single"):
            print(f"  {name} / old pardiso = {per_case[name] / base:.2f} (wall; same run, alternating)")
    print(f"load average at end {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
