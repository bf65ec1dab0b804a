"""``asymgear run CASE``: one case through every stage, with a time table at the end.

A case with an [optimize] section also runs ``optimize`` after the last stage (not with
``--until``); its before/after table follows the time table.
"""

from __future__ import annotations

import argparse
import sys

from tqdm import tqdm

from asymgear.pipelines import orchestrate
from asymgear.pipelines.commands import common








def _run(args: argparse.Namespace) -> int:
    stages = orchestrate.stages_until(args.until)
    spec = orchestrate.CaseSpec(args.case, tuple(args.overrides))
    case = spec.load()  # bad case file: one line, exit 2, before any progress bar
    if args.until is None and case.optimize.enabled:
        stages = (*stages, orchestrate.OPTIMIZE)
    with tqdm(total=len(stages), desc=spec.label, unit="stage", file=sys.stderr, disable=True if args.json else None) as bar:
        def progress(case: str, stage: str) -> None:
            bar.set_postfix_str(stage)
            bar.update()

        run = orchestrate.run_case(spec, args.runs, args.cache, stages, force=args.force, progress=progress)
    if args.json:
        common.emit_json(run.as_dict())
    else:
        print(orchestrate.time_table([run]))
        optimized = next((s.summary for s in run.stages if s.stage == "optimize" and s.summary), None)
        if optimized:
            print(f"micro-geometry optimisation ({optimized['evaluations']} designs):\n{optimized['table']}")
    return 0 if run.ok else common.report_failure(run)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run one case through every stage, and optimize when it has [optimize] (resumes; skips up-to-date stages)")
    common.add_case_arguments(p)
    common.add_run_options(p)
    p.set_defaults(func=_run)
