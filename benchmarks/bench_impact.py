"""Meshing-in impact of the paper cases, new (bounded) beside old (Eq. 9 half sine), their
sensitivity to the LTCA resolution, their cost and peak memory.

Run: .venv/bin/python benchmarks/bench_impact.py [--fe]

Without --fe the tooth compliance is ltca.synthetic (ISO-like 2.8e10 N/m per m of line per
tooth, not a FE model): the trends between cases and the impact chain are real, the
absolute stiffness is not. With --fe it uses the fem stage (slow the first time, cached).
Printed beside: the paper's peak meshing-impact loads (Fig. 10 text; dynamic loads with
the impact, so a trend to compare with, not the same quantity as F_s).
"""

from __future__ import annotations

import math
import sys
import tempfile
import tracemalloc
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from asymgear.geometry.errors import InputError  # noqa: E402
from timing import median_time  # noqa: E402
from asymgear.ltca import impact  # noqa: E402
from asymgear.ltca.plane import plane_of_action  # noqa: E402
from asymgear.ltca.synthetic import pair_compliances  # noqa: E402
from asymgear.pipelines.context import StageContext  # noqa: E402
from asymgear.pipelines.stages import geometry as geometry_stage  # noqa: E402
from asymgear.pipelines.stages import ltca as ltca_stage  # noqa: E402
from asymgear.pipelines.case import load_case  # noqa: E402

CASES = ["paper_symmetric_20", "paper_asymmetric_25", "paper_asymmetric_30", "paper_asymmetric_35", "paper_asymmetric_40"]
PAPER_PEAK_N = {"paper_asymmetric_30": 713.41, "paper_asymmetric_35": 537.22, "paper_asymmetric_40": 1481.67}


def synthetic(case, ctx, flank="drive"):
    """ltca.synthetic compliance on the case's flank grid (stands in for the FE)."""
    return pair_compliances(plane_of_action(geometry_stage.result(case, ctx)), flank)


def _impact(case, ctx, positions: int, model: str = "bounded") -> impact.ImpactResult:
    pair = geometry_stage.result(case, ctx)
    res = ltca_stage.result(case, ctx, positions)
    inertia = (pair.pinion.polar_inertia, pair.gear.polar_inertia)
    return impact.impact_from_ltca(pair, ltca_stage.model(case, ctx), res, case.operating.pinion_speed, inertia, model)


def _admissible(r: impact.ImpactResult) -> float:
    """F_s q_s / delta_n (<= 1: the entering pair compresses no more than it overlaps)."""
    return r.impact_force * r.q_s / r.normal_approach if r.normal_approach > 0 else 0.0


def cases(ctx) -> None:
    print("new = [impact] model 'bounded' (1-DOF against the overlap ramp, D to B); old = 'paper' (Eq. 9 half sine from B)")
    print(f"{'case':22s} {'K_m mean':>9s} {'approach':>8s} {'v_s':>6s} | {'F_s old':>8s} {'pulse':>6s} {'Fq/d':>6s} "
          f"| {'F_s new':>8s} {'pulse':>6s} {'Fq/d':>6s} {'Eq. 9':>8s} {'d/q_s':>7s} {'cross':>6s} {'J/mv':>6s}  paper peak")
    print(f"{'':22s} {'N/m':>9s} {'um':>8s} {'m/s':>6s} | {'N':>8s} {'T_m':>6s} {'':>6s} | {'N':>8s} {'T_m':>6s} {'':>6s} "
          f"{'N':>8s} {'N':>7s} {'rpm':>6s} {'':>6s}  N")
    for name in CASES:
        case = load_case(ROOT / "cases" / f"{name}.toml")
        try:
            old, new = (_impact(case, ctx, case.ltca.positions, m) for m in ("paper", "bounded"))
        except InputError as exc:
            print(f"{name:22s} not computed: {exc}")
            continue
        k_mean = ltca_stage.result(case, ctx).mesh_stiffness.mean()
        paper = PAPER_PEAK_N.get(name)
        m_v = new.equivalent_mass * new.impact_velocity
        print(f"{name:22s} {k_mean:9.3g} {new.approach * 1e6:8.3f} {new.impact_velocity:6.3f} | {old.impact_force:8.1f} "
              f"{old.impact_duration / old.mesh_period:6.3f} {_admissible(old):6.2f} | {new.impact_force:8.1f} "
              f"{new.impact_duration / new.mesh_period:6.3f} {_admissible(new):6.3f} {new.eq9_force:8.1f} {new.bound_force:7.1f} "
              f"{new.crossover_speed * 30 / math.pi:6.0f} {new.impulse / m_v:6.3f}  {paper if paper else '-'}")
    print("(T_m = mesh periods; Fq/d = F_s q_s / delta_n; J/mv = impulse / (m v_s); the paper's peak is a dynamic load)")


def resolution(ctx) -> None:
    case = load_case(ROOT / "cases" / "paper_asymmetric_25.toml")
    print("\nLTCA resolution (paper_asymmetric_25): old q_s = entering pair at its first loaded position, new q_s = FE at the entry corner")
    for n in (8, 16, 32, 64):
        old, new = (_impact(case, ctx, n, m) for m in ("paper", "bounded"))
        print(f"  {n:3d} positions: old q_s {old.q_s:.3e} m/N F_s {old.impact_force:7.1f} N | new q_s {new.q_s:.3e} m/N "
              f"F_s {new.impact_force:7.1f} N; q_q {new.q_q:.3e} m/N")


def cost(ctx) -> None:
    case = load_case(ROOT / "cases" / "paper_asymmetric_25.toml")
    pair = geometry_stage.result(case, ctx)
    model = ltca_stage.model(case, ctx)
    res = ltca_stage.result(case, ctx)
    speed, inertia = case.operating.pinion_speed, (pair.pinion.polar_inertia, pair.gear.polar_inertia)
    one_position, _ = median_time(lambda: model.solve(0.0), 5)
    print(f"\ncost (one LTCA position of the other pairs included), against one LTCA position {one_position * 1e3:.1f} ms (median of 5):")
    for kind in ("paper", "bounded"):
        tracemalloc.start()
        chain, _ = median_time(lambda: impact.impact_from_ltca(pair, model, res, speed, inertia, kind), 21)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        print(f"  {'old' if kind == 'paper' else 'new'} ({kind:7s}): {chain * 1e3:7.2f} ms (median of 21), x{chain / one_position:.3f}; "
              f"peak Python memory {peak / 1e6:.1f} MB")
    r = impact.impact_from_ltca(pair, model, res, speed, inertia)
    resweep, _ = median_time(lambda: impact.at_speed(r, 0.5 * speed), 21)
    print(f"  new pulse at another speed (a sweep point, ltca.impact.at_speed): {resweep * 1e3:.2f} ms")


def main() -> None:
    if "--fe" not in sys.argv:
        ltca_stage.compliances = synthetic
    with tempfile.TemporaryDirectory() as tmp:
        ctx = StageContext(Path(tmp) / "runs", Path(tmp) / "c.sqlite") if "--fe" not in sys.argv else StageContext()
        cases(ctx)
        resolution(ctx)
        cost(ctx)


if __name__ == "__main__":
    main()
