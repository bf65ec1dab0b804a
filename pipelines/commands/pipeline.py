"""``asymgear pipeline``: the paper's case study end to end, and its report.

Every case goes through every stage (cache and stamps make a second run cheap); the run
folders land in ``--out`` (default ``runs/paper``) together with ``report.html``.
"""

from __future__ import annotations

import argparse
import glob
import os
import time
from pathlib import Path

from pipelines import orchestrate
from pipelines.commands import common
from pipelines.commands.run import add_run_options, report_failure, stages_until
from pipelines.config import CaseError
from pipelines.io import atomic_write_json, atomic_write_text
from pipelines.progress import CaseProgress

#: The paper's five cases (other files in cases/, e.g. an optimized design, are not the paper's).
PAPER_CASES = tuple(f"cases/paper_{name}.toml" for name in ("symmetric_20", "asymmetric_25", "asymmetric_30", "asymmetric_35", "asymmetric_40"))


def case_files(patterns: list[str]) -> list[str]:
    """Files matching the glob patterns, sorted, each once."""
    found: list[str] = []
    for pattern in patterns:
        hits = sorted(glob.glob(pattern)) or ([pattern] if os.path.isfile(pattern) else [])
        if not hits:
            raise CaseError(pattern, "file", "no case file matches")
        found += [h for h in hits if h not in found]
    return found


def run_specs(specs: list[orchestrate.CaseSpec], args: argparse.Namespace, collect=None) -> list[orchestrate.CaseRun]:
    """Run the specs serially or on ``args.dask``, with progress on stderr
    (:class:`pipelines.progress.CaseProgress`: a bar on a terminal, else a line per case)."""
    stages = stages_until(args.until)
    if collect is not None:  # measure mode leaves out the stages that only write files
        stages = tuple(s for s in stages if s.has_result)
    client = orchestrate.client_for(args.dask)
    progress = CaseProgress(len(specs), [s.name for s in stages])
    try:
        return orchestrate.run_cases(
            specs, args.out, args.cache, stages, client=client, collect=collect, force=args.force, progress=progress,
            note=progress.note,
        )
    finally:
        progress.close()
        orchestrate.close_client(client)


def _run(args: argparse.Namespace) -> int:
    specs = [orchestrate.CaseSpec(path, tuple(args.overrides)) for path in case_files(args.cases)]
    cases = [s.load() for s in specs]  # bad case file: one line, exit 2, before any work
    start = time.perf_counter()
    runs = run_specs(specs, args)
    stage_seconds = time.perf_counter() - start
    from pipelines import report  # matplotlib: not needed by ``study``, which shares this module

    out = Path(args.out)
    start = time.perf_counter()
    ctx = common.StageContext(out, args.cache)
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
    return max([0, *(report_failure(r) for r in runs if not r.ok)])


def add_batch_arguments(parser: argparse.ArgumentParser, what: str) -> None:
    """``--cache``, ``--set`` (every ``what``), ``--json``, ``--dask``, ``--until``, ``--force``."""
    parser.add_argument(
        "--cache", default=os.environ.get("ASYMGEAR_CACHE", common.DEFAULT_CACHE), metavar="PATH",
        help="stiffness database (default: $ASYMGEAR_CACHE or .asymgear/cache.sqlite)",
    )
    parser.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="SECTION.KEY=VALUE",
        help=f"override a key in every {what} (validated like the file); repeatable",
    )
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object")
    parser.add_argument(
        "--dask", metavar="ADDRESS", default=None,
        help=f"run the {what}s on a Dask cluster: a scheduler address, or local:N for N local worker processes",
    )
    add_run_options(parser)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("pipeline", help="the paper case study through every stage, and report.html")
    p.add_argument("--cases", nargs="+", default=list(PAPER_CASES), metavar="GLOB",
                   help="case files (default: the five paper cases cases/paper_{symmetric_20,asymmetric_25,30,35,40}.toml)")
    p.add_argument("--out", default=os.path.join(common.DEFAULT_RUNS, "paper"), metavar="DIR", help="run folder root and report (default: runs/paper)")
    add_batch_arguments(p, "case")
    p.set_defaults(func=_run)
