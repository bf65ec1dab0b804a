"""``asymgear sweep CASE [--speed-rpm START:STOP:STEP]``: the response over a speed range"""

from __future__ import annotations

import argparse
import numpy as np


from asymgear.pipelines import options
from asymgear.pipelines.commands import common
from asymgear.pipelines.stages import sweep as stage


def _run(args: argparse.Namespace) -> int:
    args.overrides += options.sweep(args.speed_rpm, args.periods, False if args.no_impact else None)
    case = common.load(args)
    def text(summary: dict) -> str:
        df = np.array(summary["dynamic_factor"], dtype=float)  # null (NaN here) where a speed diverged
        i = int(np.nanargmax(df)) if np.any(np.isfinite(df)) else -1
        largest = f"largest dynamic factor {df[i]:.3f} at {summary['speed_rpm'][i]:.0f} rpm" if i >= 0 else "no finite dynamic factor"
        return (f"{case.name}: {df.size} speeds, {largest}; periodicity: {', '.join(sorted(set(summary['periodicity'])))}; "
                f"contact lost at {summary['contact_loss_speeds']} speeds, unstable at {summary['unstable_speeds']} "
                f"({sum(summary['diverged'])} diverged)")

    return common.report(args, stage.run_stage(case, common.context(args)), text)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="dynamic response over a speed range: bifurcation diagram, dynamic factor")
    common.add_case_arguments(p)
    p.add_argument("--speed-rpm", metavar="START:STOP:STEP", help="pinion speeds, rpm (default: dynamics.sweep_speeds_rpm)")
    p.add_argument("--periods", type=int, metavar="N", help="mesh periods per speed (overrides dynamics.sweep_periods)")
    p.add_argument("--no-impact", action="store_true", help="leave out the meshing-in impact pulse")
    p.set_defaults(func=_run)
