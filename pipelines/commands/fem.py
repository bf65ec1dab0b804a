"""``asymgear fem CASE [--json] [--solver NAME]``: FE tooth compliance of the pinion and the gear."""

from __future__ import annotations

import argparse

from asymgear.fem.options import SOLVER_CHOICES
from asymgear.pipelines.commands import common
from asymgear.pipelines.stages import fem as stage




def _run(args: argparse.Namespace) -> int:
    case = common.load_with_solver(args)
    return common.report(args, stage.run_stage(case, common.context(args)), lambda summary: "\n".join(
        f"{name}: {s['dofs']} dofs, {s['elements']} elements (min scaled Jacobian {s['min_scaled_jacobian']:.2f}), "
        f"{s['solver']}: assemble {s['assemble_s']:.1f} s, factor {s['factor_s']:.1f} s, solve {s['solve_s']:.1f} s "
        f"({s['load_points']} loads), near field {s['near_field_s']:.1f} s, peak {s['peak_rss_MB']:.0f} MB; "
        f"pitch-point compliance {s['pitch_point_compliance_m_per_N']:.4g} m/N"
        for name, s in ((n, summary[n]) for n in stage.GEARS)
    ))


def register(subparsers: argparse._SubParsersAction) -> None:
    """``asymgear fem``."""
    p = subparsers.add_parser("fem", help="FE tooth compliance of both bodies (cached)", description=__doc__)
    common.add_case_arguments(p)
    p.add_argument("--solver", choices=SOLVER_CHOICES, help="override [fem] solver")
    p.set_defaults(func=_run)
