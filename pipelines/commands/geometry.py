"""``asymgear geometry CASE [-o DIR]``: profiles (CSV), solids (STL, STEP) and a PNG of the pair in mesh."""

from __future__ import annotations

import argparse
from pathlib import Path

from asymgear.pipelines.commands import common
from asymgear.pipelines.stages import geometry as stage


def _run(args: argparse.Namespace) -> int:
    case = common.load(args)
    ctx = common.context(args)
    pair = stage.result(case, ctx)
    out = Path(args.output) if args.output else ctx.stage_dir(case, "geometry")
    info = stage.write_outputs(case, pair, out)
    if args.json:
        common.emit_json(info)
    else:
        print(f"{case.path}: geometry written to {out}/")
        for f in info["files"]:
            print(f"  {f}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """``asymgear geometry``."""
    p = subparsers.add_parser("geometry", help="write profiles (CSV), solids (STL, STEP) and a PNG of the pair in mesh")
    common.add_case_arguments(p)
    p.add_argument("-o", "--output", metavar="DIR", default=None, help="write the files into DIR instead of <runs>/<case>/geometry")
    p.set_defaults(func=_run)
