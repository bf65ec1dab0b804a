"""Strength benchmark: the cost of the fillet stress influence in the FE stage, the warm
``asymgear strength`` time, and (optional) the fillet-stress convergence table.

    .venv/bin/python benchmarks/bench_strength.py                 # FE overhead (pinion, default mesh) + warm CLI
    .venv/bin/python benchmarks/bench_strength.py --set fem.refinement=0.6   # the same on a coarser mesh
    .venv/bin/python benchmarks/bench_strength.py --convergence   # 3 refinement levels + Richardson (slow)

Figures:
- FE stage of the paper pinion with the stress influence (fillets of teeth -1..1 at
  0.15 m_n and the section's slower size growth near them, Gauss-point recovery) beside
  the baseline in the same run (fillets at the ``fillet`` size 0.3 m_n and the ordinary
  growth, stress time left out), alternated, the faster of two runs each: DOFs, wall
  seconds, ratio (goal <= 1.2); peak RSS of the process;
- warm ``asymgear strength`` (FE and LTCA in the cache), median of 3 (goal <= 2 s);
- convergence: max principal stress on tooth 0's drive fillet and min on its coast fillet
  under a line load across the face at the tip row and at the second row from the root, at
  refinement 1, 1.5, 2 (10 mm face, 4 x 4 grid, teeth -2..2), the Richardson extrapolation from the two finest
  levels (observed order from all three, bounded to [1, 4]) and the default's distance to it
  (goal <= 3 %).
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import asymgear.fem.compliance as fc  # noqa: E402
from timing import median_time  # noqa: E402
from asymgear.fem.compliance import FemSettings, compliance  # noqa: E402
from asymgear.fem.stress import principal  # noqa: E402
from asymgear.geometry import build_pair  # noqa: E402
from asymgear.pipelines.stages.fem import settings as case_settings  # noqa: E402
from asymgear.pipelines.case import load_case  # noqa: E402
from asymgear.pipelines.specs import pair_spec  # noqa: E402

CASE = ROOT / "cases" / "paper_asymmetric_25.toml"
SMALL = ["fem.refinement=0.5", "fem.profile_points=6", "fem.axial_points=4", "fem.max_offset=1",
         "fem.teeth_each_side=2", "pair.face_width_mm=10"]


def _fe(gear, settings: FemSettings, fillet: float, e: float, nu: float, grading: float | None = None):
    """(FemRun, wall seconds) with the stress fillets' element size ``fillet`` (in normal
    modules) and the section's size growth near them ``grading`` (None: as shipped)."""
    old, old_grading = fc.SIZES_IN_MODULE["stress_fillet"], fc.GRADING["stress_fillet"]
    fc.SIZES_IN_MODULE["stress_fillet"] = fillet
    fc.GRADING["stress_fillet"] = old_grading if grading is None else grading
    try:
        t0 = time.perf_counter()
        run = compliance(gear, settings, e, nu)
        return run, time.perf_counter() - t0
    finally:
        fc.SIZES_IN_MODULE["stress_fillet"], fc.GRADING["stress_fillet"] = old, old_grading


def overhead(case_path: Path, overrides: list[str]) -> None:
    case = load_case(case_path, overrides)
    gear = build_pair(pair_spec(case)).pinion
    s, m = case_settings(case), case.material
    # alternated, fastest of two each: the first FE run of the process also compiles the near field
    runs: dict[str, list] = {"new": [], "base": []}
    for _ in range(2):
        runs["base"].append(_fe(gear, s, fc.SIZES_IN_MODULE["fillet"], m.youngs_modulus, m.poisson_ratio,
                                fc.GRADING["other"]))
        runs["new"].append(_fe(gear, s, fc.SIZES_IN_MODULE["stress_fillet"], m.youngs_modulus, m.poisson_ratio))
    new, t_new = min(runs["new"], key=lambda r: r[1])
    base, t_base = min(runs["base"], key=lambda r: r[1] - r[0].stress_s)
    t_base -= base.stress_s
    fine, plain = fc.SIZES_IN_MODULE["stress_fillet"], fc.SIZES_IN_MODULE["fillet"]
    print(f"FE stage, {case.name} pinion, {' '.join(overrides) or 'default mesh'} ({new.solver}); "
          f"load average {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print(f"{'':<46} {'DOFs':>8} {'stress s':>9} {'total s':>8}")
    print(f"{f'baseline (fillets {plain:g} m_n, no stress)':<46} {base.dofs:>8d} {'-':>9} {t_base:8.1f}")
    print(f"{f'with stress (fillets {fine:g} m_n, slow grading)':<46} {new.dofs:>8d} {new.stress_s:9.2f} {t_new:8.1f}")
    print(f"ratio {t_new / t_base:.3f} (goal <= 1.2); fillet points {len(new.stress.tooth)}, "
          f"influence {new.stress.stress.nbytes / 1e6:.1f} MB")
    print(f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6:.2f} GB")


def warm_cli() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        argv = [str(ROOT / ".venv" / "bin" / "asymgear"), "strength", str(CASE), "--runs", f"{tmp}/runs",
                "--cache", f"{tmp}/c.sqlite", "--json"]
        for o in SMALL:
            argv += ["--set", o]
        t0 = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True)
        cold = time.perf_counter() - t0
        warm, _ = median_time(lambda: subprocess.run(argv, check=True, capture_output=True), 3)
    print(f"asymgear strength (small FE model): cold {cold:.1f} s, warm median of 3 {warm:.2f} s (goal <= 2 s)")


def _fillet_extremes(run) -> list[float]:
    st = run.stress
    drive, coast = st.aligned("drive"), st.aligned("coast")
    k0 = list(drive.offsets).index(0)
    nr, nz = run.grid.shape
    out = []
    for ir in (nr - 1, 1):
        load = np.zeros(nr * nz)
        load[ir * nz:(ir + 1) * nz] = 1.0
        out.append(float(principal(drive.stress[k0] @ load)[0].max()))
        out.append(float(principal(coast.stress[k0] @ load)[1].min()))
    return out


def convergence(case_path: Path) -> None:
    case = load_case(case_path, ["pair.face_width_mm=10", "fem.profile_points=4", "fem.axial_points=4",
                                 "fem.max_offset=1", "fem.teeth_each_side=2"])
    gear = build_pair(pair_spec(case)).pinion
    base, m = case_settings(case), case.material
    levels = (1.0, 1.5, 2.0)
    values, dofs = [], []
    for r in levels:
        s = FemSettings(**{**base.__dict__, "refinement": r})
        run, _ = _fe(gear, s, fc.SIZES_IN_MODULE["stress_fillet"], m.youngs_modulus, m.poisson_ratio)
        values.append(_fillet_extremes(run))
        dofs.append(run.dofs)
    v = np.array(values)
    names = ["drive max, tip row", "coast min, tip row", "drive max, row 1", "coast min, row 1"]
    print(f"fillet stress (Pa per N of line load) of tooth 0, {case.name} pinion, 10 mm face")
    print(f"{'quantity':<20} " + " ".join(f"{f'ref {r:g} ({d} DOFs)':>22}" for r, d in zip(levels, dofs))
          + f" {'extrapolated':>13} {'default vs ext':>15}")
    for j, name in enumerate(names):
        f1, f2, f3 = v[:, j]
        h = 1.0 / np.array(levels)
        d1, d2 = f2 - f1, f3 - f2
        order = math.log(abs(d1 / d2)) / math.log(h[1] / h[2]) if d2 != 0 and d1 * d2 > 0 else 2.0
        order = min(max(order, 1.0), 4.0)
        ext = f3 + (f3 - f2) / ((h[1] / h[2]) ** order - 1.0)
        print(f"{name:<20} " + " ".join(f"{x:22.5g}" for x in (f1, f2, f3)) + f" {ext:13.5g} {f1 / ext - 1.0:+15.2%}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default=str(CASE))
    ap.add_argument("--convergence", action="store_true", help="fillet-stress refinement table (slow)")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="SECTION.KEY=VALUE",
                    help="case override for the FE overhead run (e.g. fem.refinement=0.6)")
    args = ap.parse_args()
    if args.convergence:
        convergence(Path(args.case))
        return 0
    warm_cli()
    overhead(Path(args.case), args.overrides)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
