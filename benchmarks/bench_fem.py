"""FE compliance benchmark: model size and phase times of the paper pinion and gear, PARDISO
against SuperLU on the same model, and (optional) the mesh-convergence and body-size tables.

    .venv/bin/python benchmarks/bench_fem.py                 # default mesh, both bodies, PARDISO
    .venv/bin/python benchmarks/bench_fem.py --superlu       # + SuperLU on the pinion model
    .venv/bin/python benchmarks/bench_fem.py --convergence   # refinement ladder (slow)
    .venv/bin/python benchmarks/bench_fem.py --teeth         # teeth_each_side m vs m + 1

Figures: DOFs, elements, wall seconds of mesh / assembly / factorization / block solve and
the total per body (goal: <= 60 s per body with PARDISO on the 2-core machine); the far-field
compliance at the pitch point, mid face, and its change against the finest mesh tested.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fem.compliance import FemSettings, compliance, ring_mesh, support_dofs  # noqa: E402
from fem.elasticity import stiffness, vector_basis  # noqa: E402
from fem.solvers import pardiso_available  # noqa: E402
from fem.static import solve_fixed  # noqa: E402
from geometry import build_pair  # noqa: E402
from pipelines.commands.fem import settings as case_settings  # noqa: E402
from pipelines.config import load_case  # noqa: E402
from pipelines.specs import pair_spec  # noqa: E402

CASE = Path(__file__).resolve().parents[1] / "cases" / "paper_asymmetric_25.toml"
GOAL_S = 60.0


def _row(name: str, run, total: float, pitch: float) -> str:
    return (
        f"{name:<7} {run.solver:<8} {run.dofs:>8d} {run.elements:>7d} {run.mesh_s:6.1f} {run.assemble_s:6.1f} "
        f"{run.factor_s:6.1f} {run.solve_s:6.1f} {total:7.1f}  {pitch:.4e}"
    )


def _timed(gear, s: FemSettings, e: float, nu: float):
    """(FemRun, wall seconds, far-field compliance at the pitch point mid face m/N)."""
    t0 = time.perf_counter()
    run = compliance(gear, s, e, nu)
    return run, time.perf_counter() - t0, run.compliance.point_compliance(gear.pitch_radius, 0.0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default=str(CASE))
    ap.add_argument("--superlu", action="store_true", help="also factorize the pinion model with SuperLU")
    ap.add_argument("--convergence", action="store_true", help="pinion refinement ladder")
    ap.add_argument("--teeth", action="store_true", help="teeth_each_side m against m + 1, both bodies")
    ap.add_argument("--refinements", default="0.75,1,1.25,1.5")
    args = ap.parse_args()

    case = load_case(args.case)
    pair = build_pair(pair_spec(case))
    e, nu = case.material.youngs_modulus, case.material.poisson_ratio
    base = case_settings(case)
    print(f"case {Path(args.case).name}; pardiso available: {pardiso_available()}")
    print("body    solver       dofs  elems   mesh    asm factor  solve   total  pitch compliance m/N")
    for name in ("pinion", "gear"):
        run, total, pitch = _timed(getattr(pair, name), base, e, nu)
        print(_row(name, run, total, pitch) + ("" if total <= GOAL_S else f"   (goal {GOAL_S:.0f} s missed)"))

    if args.superlu:
        gear = pair.pinion
        body, _ = ring_mesh(gear, base)
        basis = vector_basis(body.mesh)
        k = stiffness(basis, e, nu)
        fixed = support_dofs(basis, body, base.support)
        rhs = np.random.default_rng(0).standard_normal((basis.N, base.profile_points * base.axial_points))
        print("\nsame pinion model, 144 random right-hand sides:")
        sols = {}
        for solver in ("pardiso", "superlu"):
            sol = solve_fixed(k, rhs, fixed, basis.doflocs[:, ::3].T, solver)
            sols[solver] = sol.displacement
            print(f"  {solver:<8} dofs {basis.N}  factor {sol.factor_s:7.1f} s  solve {sol.solve_s:7.1f} s")
        diff = np.abs(sols["pardiso"] - sols["superlu"]).max() / np.abs(sols["superlu"]).max()
        print(f"  max relative difference of the solutions: {diff:.1e}")

    if args.convergence:
        levels = [float(x) for x in args.refinements.split(",")]
        gear = pair.pinion
        rows = []
        for r in levels:
            rows.append((r, *_timed(gear, dataclasses.replace(base, refinement=r), e, nu)))
        finest, finest_pitch = rows[-1][1].compliance, rows[-1][3]
        print("\npinion mesh convergence (far field; change against the finest mesh tested):")
        print("refinement     dofs  total s  pitch m/N    pitch %   max |diag| %   rms diag %")
        for r, run, total, pitch in rows:
            rel = run.compliance.diagonal() / finest.diagonal() - 1.0
            print(f"{r:10.2f} {run.dofs:8d} {total:8.1f}  {pitch:.4e} {100 * (pitch / finest_pitch - 1):8.2f}"
                  f" {100 * np.abs(rel).max():12.2f} {100 * np.sqrt(np.mean(rel**2)):12.2f}")

    if args.teeth:
        print("\nbody size: teeth_each_side m -> m + 1 (centre tooth, far field, default mesh):")
        for name in ("pinion", "gear"):
            gear = getattr(pair, name)
            a, _, pa = _timed(gear, base, e, nu)
            b, _, pb = _timed(gear, dataclasses.replace(base, teeth_each_side=base.teeth_each_side + 1), e, nu)
            ca, cb = a.compliance, b.compliance
            k0 = int(np.flatnonzero(ca.offsets == 0)[0])
            rel = np.abs(ca.matrix[k0] - cb.matrix[k0]).max() / np.abs(cb.matrix[k0]).max()
            pitch = pa / pb - 1.0
            nb = [np.abs(ca.matrix[k] - cb.matrix[k]).max() / np.abs(cb.matrix[k0]).max() for k in range(len(ca.offsets))]
            print(f"  {name}: pitch {100 * pitch:+.3f} %, max |dG0| / max G0 {100 * rel:.3f} %, "
                  f"per offset {', '.join(f'{100 * x:.3f}' for x in nb)} %")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
