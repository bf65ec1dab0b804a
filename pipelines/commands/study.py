"""``asymgear study STUDY.toml``: run a parameter study and compare the variants.

Writes ``study.json`` (every variant, its metrics or its failure, the optimum per series),
``study.csv`` and a self-contained ``study.html`` into ``--out`` (default
``runs/studies/<name>``); the variants' run folders go there too. A stamp beside them
(:data:`REPORT_STAMP`) holds the digest of the result and of the code that writes them: a
warm run whose result is unchanged leaves the three files as they are (no figures drawn).
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import io
import json
import os
import sys
from dataclasses import replace
from pathlib import Path

from pipelines import study
from pipelines.commands import common
from pipelines.commands.pipeline import add_batch_arguments, run_specs
from pipelines.io import atomic_write_json, atomic_write_text
from pipelines.orchestrate import read_stamp
from pipelines.sources import code_digest

#: Stamp of the written study files in ``--out``; see :func:`write_outputs`.
REPORT_STAMP = ".stage-study.json"
OUTPUTS = ("study.json", "study.csv", "study.html")


def csv_text(rows: list[dict]) -> str:
    """The rows as CSV: identity columns, then one column per metric (SI)."""
    metrics = sorted({k for r in rows for k in r["metrics"]})
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["name", "series", "axis", "ok", "limit", "error", *metrics])
    for r in rows:
        writer.writerow([r["name"], r["series"], r["axis"], r["ok"], r["limit"] or "", r["error"] or "",
                         *(r["metrics"].get(m, "") for m in metrics)])
    return buf.getvalue()


def _text_summary(spec: study.Study, rows: list[dict], optima: dict[str, dict]) -> str:
    lines = [f"study {spec.name}: {len(rows)} variants, {sum(r['ok'] for r in rows)} feasible, axis {spec.axis}"]
    for r in rows:
        if not r["ok"]:
            lines.append(f"  {r['name']}: {'infeasible (' + r['limit'] + ')' if r['limit'] else 'FAILED'}: {r['error']}")
    for series, best in optima.items():
        if best["axis"] is None:
            lines.append(f"  [{series}] no optimum: {best['binds']}")
        else:
            lines.append(f"  [{series}] least {best['metric']} at {spec.axis} = {best['axis']:g} "
                         f"({best['value']:.4g} SI; feasible {best['feasible'][0]:g}..{best['feasible'][1]:g}); binds: {best['binds']}")
    return "\n".join(lines)


def _run(args: argparse.Namespace) -> int:
    spec = study.load_study(args.study)
    if args.overrides:
        spec = replace(spec, variants=tuple(replace(v, overrides=v.overrides + tuple(args.overrides)) for v in spec.variants))
    args.out = args.out or os.path.join(common.DEFAULT_RUNS, "studies", spec.name)
    collect = study.Collector(spec.axis)
    runs = run_specs(list(spec.variants), args, collect)
    rows = study.rows_of(spec, runs)
    optima = {name: study.optimum(group) for name, group in study.by_series(rows).items()}
    out = Path(args.out)
    result = {"study": spec.name, "file": spec.path, "axis": spec.axis, "rows": rows, "optimum": optima}
    write_outputs(out, spec, result)
    if args.json:
        common.emit_json(result)
    else:
        print(_text_summary(spec, rows, optima))
        print(f"-> {out / 'study.html'}")
    crashed = [r for r in rows if not r["ok"] and r["crash"]]
    for r in crashed:
        print(r["crash"], file=sys.stderr)
    return 1 if crashed else 0


def write_outputs(out: Path, spec: study.Study, result: dict) -> bool:
    """Write study.json, study.csv and study.html of ``result`` into ``out`` unless the stamp
    says they hold this result from this code already (the variants' run times aside: the
    files keep those of the run that wrote them); True when written."""
    result = common.to_jsonable(result)
    timeless = {**result, "rows": [{k: v for k, v in r.items() if k != "seconds"} for r in result["rows"]]}
    fingerprint = hashlib.sha256(json.dumps({"result": timeless, "code": code_digest(__name__)}, sort_keys=True).encode()).hexdigest()
    if read_stamp(out / REPORT_STAMP, fingerprint) is not None:
        return False
    from pipelines import report  # matplotlib: only when there are figures to draw

    atomic_write_json(out / "study.json", result)
    atomic_write_text(out / "study.csv", csv_text(result["rows"]))
    atomic_write_text(out / "study.html", report.study_report(spec, result["rows"], result["optimum"]))
    files = {name: (out / name).stat().st_size for name in OUTPUTS}
    atomic_write_json(out / REPORT_STAMP, {"fingerprint": fingerprint, "summary": {}, "files": files})
    return True


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("study", help="a parameter study (case list or grid), comparison figures and the optimum")
    p.add_argument("study", metavar="STUDY", help="study file (TOML)")
    p.add_argument("--out", default=None, metavar="DIR", help="output folder (default: runs/studies/<name>)")
    add_batch_arguments(p, "variant")
    p.set_defaults(func=_run)
