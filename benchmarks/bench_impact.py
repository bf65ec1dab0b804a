"""Meshing-in impact of the paper cases, its sensitivity to the LTCA resolution, and its cost.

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
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from geometry.errors import InputError  # noqa: E402
from timing import median_time  # noqa: E402
from ltca import impact  # noqa: E402
from ltca.plane import plane_of_action  # noqa: E402
from ltca.synthetic import pair_compliances  # noqa: E402
from pipelines.commands import common  # noqa: E402
from pipelines.commands import geometry as geometry_stage  # noqa: E402
from pipelines.commands import ltca as ltca_stage  # noqa: E402
from pipelines.config import load_case  # noqa: E402

CASES = ["paper_symmetric_20", "paper_asymmetric_25", "paper_asymmetric_30", "paper_asymmetric_35", "paper_asymmetric_40"]
PAPER_PEAK_N = {"paper_asymmetric_30": 713.41, "paper_asymmetric_35": 537.22, "paper_asymmetric_40": 1481.67}


def synthetic(case, ctx, flank="drive"):
    """ltca.synthetic compliance on the case's flank grid (stands in for the FE)."""
    return pair_compliances(plane_of_action(geometry_stage.result(case, ctx)), flank)


def _impact(case, ctx, positions: int) -> impact.ImpactResult:
    pair = geometry_stage.result(case, ctx)
    res = ltca_stage.result(case, ctx, positions)
    inertia = (pair.pinion.polar_inertia, pair.gear.polar_inertia)
    return impact.impact_from_ltca(pair, ltca_stage.model(case, ctx), res, case.operating.pinion_speed, inertia)


def cases(ctx) -> None:
    print(f"{'case':22s} {'K_m mean':>9s} {'approach':>9s} {'advance':>8s} {'theta':>6s} {'v_s':>6s} {'F_s':>8s} "
          f"{'F_s disk':>8s} {'pulse':>7s} {'E_k':>8s}   paper peak impact load")
    print(f"{'':22s} {'N/m':>9s} {'um':>9s} {'mm':>8s} {'deg':>6s} {'m/s':>6s} {'N':>8s} {'N':>8s} {'us':>7s} {'mJ':>8s}")
    for name in CASES:
        case = load_case(ROOT / "cases" / f"{name}.toml")
        try:
            r = _impact(case, ctx, case.ltca.positions)
        except InputError as exc:
            print(f"{name:22s} not computed: {exc}")
            continue
        pair = geometry_stage.result(case, ctx)
        disk = (pair.pinion.polar_inertia_disk, pair.gear.polar_inertia_disk)
        m_disk = impact.equivalent_mass(disk, (pair.pinion.base_radius_drive, pair.gear.base_radius_drive), pair.pinion.base_helix_angle_drive)
        k_mean = ltca_stage.result(case, ctx).mesh_stiffness.mean()
        paper = PAPER_PEAK_N.get(name)
        print(f"{name:22s} {k_mean:9.3g} {r.approach * 1e6:9.3f} {r.advance * 1e3:8.3f} {math.degrees(r.theta):6.2f} "
              f"{r.impact_velocity:6.3f} {r.impact_force:8.1f} {impact.impact_force(r.impact_velocity, m_disk, r.q_s, r.q_q, r.theta):8.1f} "
              f"{r.impact_duration * 1e6:7.1f} {r.kinetic_energy * 1e3:8.3f}   {paper if paper else '-'}")


def resolution(ctx) -> None:
    case = load_case(ROOT / "cases" / "paper_asymmetric_25.toml")
    print("\nLTCA resolution (paper_asymmetric_25): q_s is the entering pair's compliance at its first loaded position")
    for n in (8, 16, 32, 64):
        r = _impact(case, ctx, n)
        print(f"  {n:3d} positions: q_s {r.q_s:.3e} m/N, q_q {r.q_q:.3e} m/N, F_s {r.impact_force:7.1f} N, pulse {r.impact_duration * 1e6:6.1f} us")


def cost(ctx) -> None:
    case = load_case(ROOT / "cases" / "paper_asymmetric_25.toml")
    pair = geometry_stage.result(case, ctx)
    model = ltca_stage.model(case, ctx)
    res = ltca_stage.result(case, ctx)
    speed, inertia = case.operating.pinion_speed, (pair.pinion.polar_inertia, pair.gear.polar_inertia)

    chain, _ = median_time(lambda: impact.impact_from_ltca(pair, model, res, speed, inertia), 21)
    one_position, _ = median_time(lambda: model.solve(0.0), 5)
    print(f"\ncost: impact chain from an LTCAResult {chain * 1e3:.2f} ms (median of 21; one LTCA position of the other pairs included) "
          f"vs one LTCA position {one_position * 1e3:.1f} ms (median of 5): x{chain / one_position:.3f}")


def main() -> None:
    if "--fe" not in sys.argv:
        ltca_stage.compliances = synthetic
    with tempfile.TemporaryDirectory() as tmp:
        ctx = common.StageContext(Path(tmp) / "runs", Path(tmp) / "c.sqlite") if "--fe" not in sys.argv else common.StageContext()
        cases(ctx)
        resolution(ctx)
        cost(ctx)


if __name__ == "__main__":
    main()
