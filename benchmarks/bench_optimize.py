"""Micro-geometry optimisation: cost of a design evaluation, a 4-variable search, the Harris map.

Run: .venv/bin/python benchmarks/bench_optimize.py [CASE] [--fe] [--set SECTION.KEY=VALUE ...]

Default CASE cases/paper_asymmetric_35.toml. Without --fe the tooth compliance is
ltca.synthetic (the bench_impact one); with --fe the fem stage's, from the default cache
(computed the first time). Printed side by side, measured in this run:
- one design's LTCA (8 positions);
- a search over 4 variables (tip relief amount and length of both gears), objectives
  te_pp + impact_force, at most 200 designs: wall time against the 120 s target;
- the 20 x 10 Harris map on a fresh evaluator: wall time against the 120 s target;
- peak resident memory of the process.
"""

from __future__ import annotations

import resource
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench_impact import synthetic  # noqa: E402
from timing import median_time  # noqa: E402
from asymgear.ltca.analysis import analyse  # noqa: E402
from asymgear.pipelines import optimize as opt  # noqa: E402
from asymgear.pipelines.context import StageContext  # noqa: E402
from asymgear.pipelines.stages import ltca as ltca_stage  # noqa: E402
from asymgear.pipelines.case import load_case  # noqa: E402
from asymgear.pipelines.sections.optimize import check  # noqa: E402

SECTION = {
    "objectives": {"te_pp": 1.0, "impact_force": 1.0},
    "max_evaluations": 200,
    "variables": {"pinion_tip_relief_um": [0.0, 30.0], "gear_tip_relief_um": [0.0, 30.0],
                  "pinion_tip_relief_length_mm": [0.5, 4.0], "gear_tip_relief_length_mm": [0.5, 4.0]},
}


def main() -> None:
    args = [a for a in sys.argv[1:] if a != "--fe"]
    overrides = [args[i + 1] for i, a in enumerate(args) if a == "--set"]
    files = [a for i, a in enumerate(args) if a != "--set" and (i == 0 or args[i - 1] != "--set")]
    path = files[0] if files else str(ROOT / "cases" / "paper_asymmetric_35.toml")
    if "--fe" not in sys.argv:
        ltca_stage.compliances = synthetic
    case = load_case(path, overrides)
    _, spec = check(path, SECTION)
    with tempfile.TemporaryDirectory() as tmp:
        ctx = StageContext() if "--fe" in sys.argv else StageContext(Path(tmp) / "runs", Path(tmp) / "c.sqlite")
        ev = opt.Evaluator(case, ctx, spec)
        design = opt.Design((10e-6, 10e-6, 2e-3, 2e-3), "linear")
        mods = ev.modifications(design)
        n = case.ltca.positions
        one, _ = median_time(lambda: analyse(replace(ev.model, modifications=mods), n), 5)
        print(f"{case.name}, {'FE' if '--fe' in sys.argv else 'synthetic'} compliance, {n} positions, {case.ltca.axial_points} axial points")
        print(f"one design's LTCA: {one:.3f} s (median of 5)")

        start = time.perf_counter()
        search = opt.Evaluator(case, ctx, spec)
        outcome = opt.optimise(search)
        t_search = time.perf_counter() - start
        rec = opt.in_units(search.measure(outcome.best))
        before = opt.in_units(search.measure(outcome.before))
        print(f"search, 4 variables: {t_search:.1f} s (target 120 s), {outcome.evaluations} designs, {search.ltcas} LTCAs, "
              f"grid {outcome.levels} levels; te_pp {before['te_pp']:.3f} -> {rec['te_pp']:.3f} um, "
              f"impact_force {before['impact_force']:.0f} -> {rec['impact_force']:.0f} N")

        start = time.perf_counter()
        harris = opt.harris_map(opt.Evaluator(case, ctx, spec), outcome.best)
        t_map = time.perf_counter() - start
        print(f"Harris map {len(harris['relief_um'])} x {len(harris['torque_Nm'])}: {t_map:.1f} s (target 120 s)")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak resident memory {peak:.0f} MB")


if __name__ == "__main__":
    main()
