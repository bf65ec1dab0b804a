"""``asymgear impact CASE [--json]``: the meshing-in impact (paper Eqs. 4-9) from the LTCA."""

from __future__ import annotations

import argparse

from asymgear.pipelines.commands import common
from asymgear.pipelines.stages import impact as stage


def _run(args: argparse.Namespace) -> int:
    case = common.load(args)
    return common.report(args, stage.run_stage(case, common.context(args)), lambda out: (
        f"{case.name}: F_s {out['impact_force_N']:.4g} N ({out['model']}; Eq. 9 {out['eq9_force_N']:.4g} N, "
        f"bound {out['bound_force_N']:.4g} N) over {out['impact_duration_s'] * 1e6:.4g} us, "
        f"v_s {out['impact_velocity_m_per_s']:.4g} m/s, E_k {out['kinetic_energy_J']:.4g} J, "
        f"theta {out['theta_deg']:.3g} deg, approach {out['approach_um']:.3g} um ({out['source']})"
    ))


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("impact", help="meshing-in impact: off-line point, impact velocity, bounded pulse and Eq. 9 force (Eqs. 4-9)")
    common.add_case_arguments(p)
    p.set_defaults(func=_run)
