"""``asymgear mesh CASE [--json]``: the FE ring meshes of both bodies as ``.msh`` and ``.vtu``."""

from __future__ import annotations

import argparse

from asymgear.pipelines.commands import common
from asymgear.pipelines.stages import mesh as stage


def _run(args: argparse.Namespace) -> int:
    case = common.load_with_solver(args)
    return common.report(args, stage.run_stage(case, common.context(args)), lambda summary: "\n".join(
        f"{name}: {s['elements']} {s['element']} elements, {s['nodes']} nodes, {s['dofs']} dofs -> {', '.join(s['files'])}"
        for name, s in ((n, summary[n]) for n in stage.GEARS)
    ))


def register(subparsers: argparse._SubParsersAction) -> None:
    """``asymgear mesh``."""
    p = subparsers.add_parser("mesh", help="FE ring meshes of both bodies (.msh, .vtu)", description=__doc__)
    common.add_case_arguments(p)
    p.set_defaults(func=_run)
