"""``asymgear dynamics CASE``: the 8-DOF (7 after eliminating the rigid-body mode) response."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from asymgear.pipelines import options
from asymgear.pipelines.commands import common
from asymgear.pipelines.stages import dynamics as stage


def _contact_note(summary: dict[str, Any]) -> str:
    """', CONTACT LOST in N periods' when the run loses contact (these numbers then hold for a mesh in tension), else ''."""
    n = summary["contact_loss_periods"]
    return f", CONTACT LOST in {n} periods" if summary["contact_loss"] else ""


def _run(args: argparse.Namespace) -> int:
    args.overrides += options.dynamics(args.speed_rpm, args.periods, False if args.no_impact else None)
    case = common.load(args)
    return common.report(args, stage.run_stage(case, common.context(args)), lambda summary: (
        f"{case.name}: pp {summary['displacement_pp_um']:.3f} um, rms {summary['displacement_rms_um']:.3f} um, "
        f"Poincare spread {summary['poincare_spread_um']:.2e} um, F max {summary['dynamic_load_max_N']:.0f} N "
        f"(factor {summary['dynamic_factor']:.3f}), {summary['periodicity']} (Floquet {summary['stability']['floquet_max']:.4f})"
        f"{_contact_note(summary)}; "
        f"f_mesh {summary['mesh_frequency_hz']:.0f} Hz -> {Path(args.runs) / case.name / 'dynamics'}"
    ))


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("dynamics", help="8-DOF gear-pair dynamics: time history, phase portrait, Poincare map, spectra")
    common.add_case_arguments(p)
    p.add_argument("--speed-rpm", type=float, metavar="N", help="pinion speed (overrides operating.pinion_speed_rpm)")
    p.add_argument("--no-impact", action="store_true", help="leave out the meshing-in impact pulse")
    p.add_argument("--periods", type=int, metavar="N", help="mesh periods to simulate (overrides dynamics.periods)")
    p.set_defaults(func=_run)
