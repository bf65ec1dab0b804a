"""``asymgear pipeline``: the paper's case study end to end, and its report.

Every case goes through every stage (cache and stamps make a second run cheap); the run
folders land in ``--runs`` (default ``runs/paper``) together with ``report.html``.
"""

from __future__ import annotations

import argparse
import glob
import os
import time
from pathlib import Path

from asymgear.pipelines import orchestrate
from asymgear.pipelines.commands import common
from asymgear.pipelines.paper import PAPER_CASES
from asymgear.pipelines.context import DEFAULT_RUNS, StageContext
from asymgear.pipelines.config import CaseError
from asymgear.pipelines.io import atomic_write_json, atomic_write_text



def case_files(patterns: list[str]) -> list[str]:
    """Files matching the glob patterns, sorted, each once."""
    found: list[str] = []
    for pattern in patterns:
        hits = sorted(glob.glob(pattern)) or ([pattern] if os.path.isfile(pattern) else [])
        if not hits:
            raise CaseError(pattern, "file", "no case file matches")
        found += [h for h in hits if h not in found]
    return found




def _run(args: argparse.Namespace) -> int:
    specs = [orchestrate.CaseSpec(path, tuple(args.overrides)) for path in case_files(args.cases)]
    cases = [s.load() for s in specs]  # bad case file: one line, exit 2, before any work
    start = time.perf_counter()
    runs = common.run_specs(specs, args)
    stage_seconds = time.perf_counter() - start
    from asymgear.pipelines import report  # matplotlib: not needed by ``study``, which shares this module

    out = Path(args.runs)
    start = time.perf_counter()
    ctx = StageContext(out, args.cache)
    text = report.paper_report(cases, runs, ctx)
    atomic_write_text(out / "report.html", text)
    report_seconds = time.perf_counter() - start
    summary = {
        "cases": [r.as_dict() for r in runs],
        "report": str(out / "report.html"),
        "seconds": {"stages": stage_seconds, "report": report_seconds},
    }
    atomic_write_json(out / "pipeline.json", common.to_jsonable(summary))
    if args.json:
        common.emit_json(summary)
    else:
        print(orchestrate.time_table(runs))
        print(f"wall time: stages {stage_seconds:.2f} s, report {report_seconds:.2f} s -> {out / 'report.html'}")
    return max([0, *(common.report_failure(r) for r in runs if not r.ok)])




def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("pipeline", help="the paper case study through every stage, and report.html")
    p.add_argument("--cases", nargs="+", default=list(PAPER_CASES), metavar="GLOB",
                   help="case files (default: the five paper cases cases/paper_{symmetric_20,asymmetric_25,30,35,40}.toml)")
    common.add_runs_argument(p, os.path.join(DEFAULT_RUNS, "paper"), "run folder root, and the report (default: runs/paper)")
    common.add_batch_arguments(p, "case")
    p.set_defaults(func=_run)
