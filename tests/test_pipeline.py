"""Orchestration: resume after an interruption, skip of up-to-date stages, failure isolation."""

from __future__ import annotations

import json
import sys
import types
from pathlib import Path

import pytest

from geometry.errors import InputError
from pipelines import orchestrate
from pipelines.io import atomic_write_json

CASES = Path(__file__).resolve().parents[1] / "cases"
SYM = str(CASES / "paper_symmetric_20.toml")
ASYM = str(CASES / "paper_asymmetric_25.toml")


class Recorder:
    """Fake stages: each writes one file holding its input and counts its calls."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, str]] = []
        self.fail: dict[tuple[str, str], BaseException] = {}

    def module(self, name: str, upstream: str | None) -> str:
        mod = types.ModuleType(f"_fake_stage_{name}")

        def run_stage(case, ctx):
            self.calls.append((case.name, name))
            err = self.fail.get((case.name, name))
            if err is not None:
                raise err
            prior = 0.0
            if upstream is not None:  # read the previous stage's output from the run folder
                prior = json.loads((ctx.stage_dir(case, upstream) / "out.json").read_text())["value"]
            value = prior + case.rack.pressure_angle_drive
            atomic_write_json(ctx.stage_dir(case, name) / "out.json", {"value": value})
            return {"value": value}

        mod.run_stage = run_stage
        sys.modules[mod.__name__] = mod
        return mod.__name__

    def stages(self) -> tuple[orchestrate.Stage, ...]:
        names = ("one", "two", "three")
        return tuple(orchestrate.Stage(n, self.module(n, names[i - 1] if i else None)) for i, n in enumerate(names))


@pytest.fixture
def rec() -> Recorder:
    return Recorder()


def test_resume_skips_finished_stages(tmp_path: Path, rec: Recorder) -> None:
    stages = rec.stages()
    spec = orchestrate.CaseSpec(SYM)
    rec.fail[("paper_symmetric_20", "two")] = RuntimeError("power cut")
    first = orchestrate.run_case(spec, tmp_path, tmp_path / "c.sqlite", stages)
    assert not first.ok and not first.input_error and first.error.startswith("two: RuntimeError")
    assert [s.status for s in first.stages] == ["ran", "failed"]
    rec.fail.clear()
    rec.calls.clear()
    second = orchestrate.run_case(spec, tmp_path, tmp_path / "c.sqlite", stages)
    assert second.ok
    assert [s.status for s in second.stages] == ["skipped", "ran", "ran"]
    assert rec.calls == [("paper_symmetric_20", "two"), ("paper_symmetric_20", "three")]
    # the skipped stage hands back the summary it stored
    assert second.stages[0].summary == first.stages[0].summary
    rec.calls.clear()
    third = orchestrate.run_case(spec, tmp_path, tmp_path / "c.sqlite", stages)
    assert [s.status for s in third.stages] == ["skipped"] * 3 and rec.calls == []
    assert third.stages[2].summary == second.stages[2].summary


def test_changed_input_or_lost_file_reruns(tmp_path: Path, rec: Recorder) -> None:
    stages = rec.stages()
    orchestrate.run_case(orchestrate.CaseSpec(SYM), tmp_path, tmp_path / "c", stages)
    rec.calls.clear()
    changed = orchestrate.run_case(orchestrate.CaseSpec(SYM, ("operating.pinion_torque_Nm=50",)), tmp_path, tmp_path / "c", stages)
    assert [s.status for s in changed.stages] == ["ran"] * 3
    (tmp_path / "paper_symmetric_20" / "two" / "out.json").unlink()
    rec.calls.clear()
    again = orchestrate.run_case(orchestrate.CaseSpec(SYM, ("operating.pinion_torque_Nm=50",)), tmp_path, tmp_path / "c", stages)
    assert [s.status for s in again.stages] == ["skipped", "ran", "ran"]
    forced = orchestrate.run_case(orchestrate.CaseSpec(SYM, ("operating.pinion_torque_Nm=50",)), tmp_path, tmp_path / "c", stages, force=True)
    assert [s.status for s in forced.stages] == ["ran"] * 3


def test_failing_case_loses_no_other(tmp_path: Path, rec: Recorder) -> None:
    stages = rec.stages()
    rec.fail[("paper_asymmetric_25", "one")] = InputError("rack.pressure_angle_drive_deg", "tip is pointed")
    specs = [orchestrate.CaseSpec(ASYM), orchestrate.CaseSpec(SYM), orchestrate.CaseSpec(str(tmp_path / "missing.toml"))]
    runs = orchestrate.run_cases(specs, tmp_path, tmp_path / "c", stages)
    assert [r.name for r in runs] == ["paper_asymmetric_25", "paper_symmetric_20", "missing"]
    bad, good, missing = runs
    assert bad.input_error and bad.failed_field == "rack.pressure_angle_drive_deg" and "tip is pointed" in bad.error
    assert good.ok and good.stages[-1].summary["value"] == pytest.approx(3 * 20 * 3.141592653589793 / 180)
    assert missing.input_error and "no such case file" in missing.error
    table = orchestrate.time_table(runs)
    assert "paper_symmetric_20" in table and "!" in table.splitlines()[2]


def test_distributed_equals_serial_on_fake_stages(tmp_path: Path, rec: Recorder) -> None:
    distributed = pytest.importorskip("distributed")
    stages = rec.stages()
    specs = [orchestrate.CaseSpec(SYM), orchestrate.CaseSpec(ASYM), orchestrate.CaseSpec(SYM, ("operating.pinion_torque_Nm=50",), "sym_50")]
    serial = orchestrate.run_cases(specs, tmp_path / "serial", tmp_path / "c1", stages)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            dist = orchestrate.run_cases(specs, tmp_path / "dist", tmp_path / "c2", stages, client=client)
    assert [r.name for r in dist] == [r.name for r in serial]
    assert [[s.summary for s in r.stages] for r in dist] == [[s.summary for s in r.stages] for r in serial]


def test_ctrl_c_stops_and_the_rerun_resumes_there(tmp_path: Path, rec: Recorder) -> None:
    stages = rec.stages()
    spec = orchestrate.CaseSpec(SYM)
    rec.fail[("paper_symmetric_20", "three")] = KeyboardInterrupt()
    with pytest.raises(KeyboardInterrupt):  # an interruption is not a stage failure: it stops the run
        orchestrate.run_case(spec, tmp_path, tmp_path / "c", stages)
    assert not (tmp_path / "paper_symmetric_20" / "three" / ".stage-three.json").exists()
    rec.fail.clear()
    rec.calls.clear()
    again = orchestrate.run_case(spec, tmp_path, tmp_path / "c", stages)
    assert [s.status for s in again.stages] == ["skipped", "skipped", "ran"]
    assert rec.calls == [("paper_symmetric_20", "three")]
