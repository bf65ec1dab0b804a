"""Batch progress on stderr: a line per finished case when stderr is not a terminal."""

from __future__ import annotations

import io

from asymgear.pipelines.progress import CaseProgress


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


def test_a_log_gets_slow_stages_and_stage_notes(monkeypatch) -> None:
    """In a log, a stage of SLOW_STAGE_S or more has its own line, and a running stage's notes
    (the FE's per-body lines) appear as they come; a fast stage has none."""
    import asymgear.pipelines.progress as progress

    clock = iter([0.0, 1.0, 20.0, 21.0])  # start, geometry done, fem done, ltca done
    monkeypatch.setattr(progress.time, "perf_counter", lambda: next(clock))
    out = io.StringIO()
    p = CaseProgress(1, ["geometry", "fem", "ltca"], stream=out)
    p("a", "geometry")
    p.note("a", "fem pinion: 1000 dofs")
    p("a", "fem")
    p("a", "ltca")
    p.close()
    assert out.getvalue().splitlines() == ["  a: fem pinion: 1000 dofs", "  a: fem 19.0 s", "[1/1] a: 21.0 s; elapsed 0:21, ETA 0:00"]
