"""Geometry benchmark: build_pair + profile + solid export at the default resolution, side by
side with a dense baseline (10x profile points, 4x solid points and layers), same run.

Prints median wall times of 5 repeats (STEP: 3), their ratio, and the relative volume error of each
STL solid against the exact section integral (what the resolution buys).
Run: .venv/bin/python benchmarks/bench_geometry.py [CASE]
"""

from __future__ import annotations

import sys
from pathlib import Path

from asymgear.geometry import build_pair
from timing import median_time
from asymgear.geometry.cad import step_bytes
from asymgear.geometry.solid import solid_mesh, stl_bytes
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec

ROOT = Path(__file__).resolve().parents[1]
REPEATS = 5


def main() -> None:
    case = load_case(sys.argv[1] if len(sys.argv) > 1 else ROOT / "cases" / "paper_asymmetric_25.toml")
    spec = pair_spec(case)
    t_build, pair = median_time(lambda: build_pair(spec), REPEATS)
    print(f"case {case.name}: build_pair (all radii, checks, contact ratios) {t_build * 1e3:.2f} ms")
    default = {"profile": (120, 40), "solid": (16, 8, 11), "step": (16, 8)}
    dense = {"profile": (1200, 400), "solid": (64, 32, 41), "step": (64, 32)}
    print(f"{'task':34} {'default s':>10} {'dense s':>10} {'dense/default':>14}  volume error default / dense")
    for g in (pair.pinion, pair.gear):
        exact = g.section[0] * g.face_width
        rows = []
        for task, run in (
            ("profile", lambda r: g.profile(*r)),
            ("STL solid + export", lambda r: stl_bytes(solid_mesh(g, *r))),
            ("STEP (gmsh OCC loft)", lambda r: step_bytes(g, *r)),
        ):
            key = {"profile": "profile", "STL solid + export": "solid", "STEP (gmsh OCC loft)": "step"}[task]
            reps = 3 if key == "step" else REPEATS
            t0, _ = median_time(lambda: run(default[key]), reps)
            t1, _ = median_time(lambda: run(dense[key]), reps)
            extra = ""
            if key == "solid":
                e0 = solid_mesh(g, *default["solid"]).volume / exact - 1
                e1 = solid_mesh(g, *dense["solid"]).volume / exact - 1
                extra = f"  {e0:+.2e} / {e1:+.2e}"
            rows.append(f"{g.name + ' ' + task:34} {t0:10.4f} {t1:10.4f} {t1 / t0:14.1f}{extra}")
        print("\n".join(rows))
    print(f"(default: profile {default['profile']}, STL {default['solid']} (involute, fillet, layers), STEP {default['step']};"
          f" dense: {dense['profile']}, {dense['solid']}, {dense['step']}; medians of {REPEATS}, STEP of 3)")


if __name__ == "__main__":
    main()
