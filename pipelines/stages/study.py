"""The study stage: the files of a finished study (``study.json``, ``study.csv`` and a
self-contained ``study.html``), written only when the result or the code that writes them
changed (a stamp beside them, :data:`REPORT_STAMP`, holds both digests)."""

from __future__ import annotations

import csv
import hashlib
import io
import json
from pathlib import Path

from asymgear.pipelines import study
from asymgear.pipelines.io import atomic_write_json, atomic_write_text, to_jsonable
from asymgear.pipelines.orchestrate import read_stamp
from asymgear.pipelines.sources import code_digest


#: Stamp of the written study files in ``--runs``; see :func:`write_outputs`.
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


def write_outputs(out: Path, spec: study.Study, result: dict) -> bool:
    """Write study.json, study.csv and study.html of ``result`` into ``out`` unless the stamp
    says they hold this result from this code already (the variants' run times aside: the
    files keep those of the run that wrote them); True when written."""
    result = to_jsonable(result)
    timeless = {**result, "rows": [{k: v for k, v in r.items() if k != "seconds"} for r in result["rows"]]}
    fingerprint = hashlib.sha256(json.dumps({"result": timeless, "code": code_digest(__name__)}, sort_keys=True).encode()).hexdigest()
    if read_stamp(out / REPORT_STAMP, fingerprint) is not None:
        return False
    from asymgear.pipelines import report  # matplotlib: only when there are figures to draw

    atomic_write_json(out / "study.json", result)
    atomic_write_text(out / "study.csv", csv_text(result["rows"]))
    atomic_write_text(out / "study.html", report.study_report(spec, result["rows"], result["optimum"]))
    files = {name: (out / name).stat().st_size for name in OUTPUTS}
    atomic_write_json(out / REPORT_STAMP, {"fingerprint": fingerprint, "summary": {}, "files": files})
    return True
