"""Batch progress on stderr: a line per finished case when stderr is not a terminal."""

from __future__ import annotations

import io

from pipelines.progress import CaseProgress


def test_a_line_per_case_with_eta_when_not_a_terminal() -> None:
    out = io.StringIO()
    p = CaseProgress(3, ["geometry", "fem", "ltca"], stream=out)
    for stage in ("geometry", "fem", "ltca"):
        p("a", stage)
    p("b", "geometry")  # b fails after its first stage: counted when c starts
    for stage in ("geometry", "fem"):
        p("c", stage)  # c fails at fem: counted by close()
    p.close()
    lines = out.getvalue().splitlines()
    assert [ln.split(":")[0] for ln in lines] == ["[1/3] a", "[2/3] b", "[3/3] c"]
    assert all("ETA" in ln and "elapsed" in ln for ln in lines)
    assert lines[-1].endswith("ETA 0:00")


def test_cluster_runs_report_each_case_once() -> None:
    out = io.StringIO()
    p = CaseProgress(2, ["geometry", "fem"], stream=out)
    p("x", "")
    p("y", "")
    p.close()
    assert len(out.getvalue().splitlines()) == 2
