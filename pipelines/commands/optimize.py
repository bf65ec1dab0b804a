"""``asymgear optimize CASE [--json]``: micro-geometry optimisation driven by the case's [optimize] section."""

from __future__ import annotations

import argparse
from pathlib import Path

from asymgear.pipelines.commands import common
from asymgear.pipelines.stages import optimize as stage


def _run(args: argparse.Namespace) -> int:
    case = common.load(args)
    ctx = common.context(args)
    return common.report(args, stage.run_stage(case, ctx, show=True), lambda out: "\n".join([
        f"{case.name}: best " + ", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}" for k, v in out["best"].items()),
        out["table"],
        f"{out['evaluations']} designs, {out['ltca_runs']} LTCAs ({out['source']}) -> {Path(args.runs) / case.name / 'optimize'}",
    ]))


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("optimize", help="micro-geometry optimisation ([optimize]): best relief/crowning, Harris map, Pareto front")
    common.add_case_arguments(p)
    p.set_defaults(func=_run)
