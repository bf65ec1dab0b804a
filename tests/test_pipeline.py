"""Orchestration: resume after an interruption, skip of up-to-date stages, failure isolation."""

from __future__ import annotations

import json
import sys
import types
from pathlib import Path

import pytest

from asymgear.geometry.errors import InputError
from asymgear.pipelines import orchestrate
from asymgear.pipelines.io import atomic_write_json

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


def _record_stages(calls: list[tuple[str, str]], fail: dict[str, BaseException]) -> tuple[orchestrate.Stage, ...]:
    """Fake record stages named like the real geometry, fem and ltca stages: each counts its
    calls; ``fail[stage]`` is raised by that stage for every case."""
    stages = []
    for name in ("geometry", "fem", "ltca"):
        mod = types.ModuleType(f"_fake_record_{name}")

        def result(case, ctx, name=name):
            calls.append((case.name, name))
            if name in fail:
                raise fail[name]
            return case.operating.pinion_torque

        mod.result = result
        sys.modules[mod.__name__] = mod
        stages.append(orchestrate.Stage(name, mod.__name__))
    return tuple(stages)


def _torques(*values: float) -> list[orchestrate.CaseSpec]:
    return [orchestrate.CaseSpec(ASYM, (f"operating.pinion_torque_Nm={t}",), f"t{t:g}") for t in values]


def _collect(case, ctx, records):
    return {"torque": records["ltca"]}


def test_an_fe_failure_is_shared_by_the_torques_and_stamped(tmp_path: Path) -> None:
    """A design whose FE stage fails for its input fails every torque: the FE stage runs once
    per design, and a rerun repeats no failed work; a crash is neither shared nor stamped."""
    calls: list[tuple[str, str]] = []
    fold = InputError("fem.refinement", "the gear mesh folds")
    stages = _record_stages(calls, {"fem": fold})
    specs = _torques(50, 100, 200)
    runs = orchestrate.run_cases(specs, tmp_path, tmp_path / "c", stages, collect=_collect)
    assert calls == [("t50", "geometry"), ("t50", "fem")]
    assert [r.name for r in runs] == ["t50", "t100", "t200"]
    assert all(r.input_error and r.error == "fem: fem.refinement: the gear mesh folds" and r.failed_field == "fem.refinement" for r in runs)
    assert [[s.status for s in r.stages] for r in runs] == [["ran", "failed"], ["skipped", "failed"], ["skipped", "failed"]]
    calls.clear()
    again = orchestrate.run_cases(specs, tmp_path, tmp_path / "c", stages, collect=_collect)
    assert calls == [] and [r.error for r in again] == [r.error for r in runs]
    assert [s.status for s in again[0].stages] == ["skipped", "failed"]
    # the stamp is bound to the inputs: another design computes
    other = orchestrate.run_cases([orchestrate.CaseSpec(ASYM, ("rack.pressure_angle_drive_deg=26.0",), "t50")], tmp_path, tmp_path / "c", stages, collect=_collect)
    assert calls == [("t50", "geometry"), ("t50", "fem")] and other[0].input_error
    # a failure after the FE (an [ltca] input) is each torque's own
    calls.clear()
    stages = _record_stages(calls, {"ltca": InputError("ltca.crowning_um", "negative")})
    orchestrate.run_cases(_torques(60, 70), tmp_path, tmp_path / "c", stages, collect=_collect)
    assert [c for c in calls if c[1] == "ltca"] == [("t60", "ltca"), ("t70", "ltca")]
    # a crash is not an input's failure: the next torque and the next run try again
    calls.clear()
    stages = _record_stages(calls, {"fem": MemoryError("out of memory")})
    orchestrate.run_cases(_torques(80, 90), tmp_path, tmp_path / "c", stages, collect=_collect)
    orchestrate.run_cases(_torques(80), tmp_path, tmp_path / "c", stages, collect=_collect)
    assert [c for c in calls if c[1] == "fem"] == [("t80", "fem"), ("t90", "fem"), ("t80", "fem")]


def test_record_flags_match_the_stage_modules(tmp_path: Path) -> None:
    """The stages' record flags are declared, and right: choosing a study's stages imports nothing."""
    import importlib

    for stage in orchestrate.STAGES:
        assert stage.has_result == hasattr(importlib.import_module(stage.module), "result"), stage.name


#: The cheapest FE model of the real stage (a few seconds for both bodies).
TINY_FE = ("fem.refinement=0.25", "fem.profile_points=2", "fem.axial_points=2", "fem.max_offset=0", "fem.teeth_each_side=1")


def _pitch_compliance(case, ctx, records):
    pinion, gear = records["fem"]
    return {"pinion": float(pinion.matrix[0, 0, 0]), "gear": float(gear.matrix[0, 0, 0])}


def test_a_torque_change_computes_no_fe(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The real fem stage: the FE of one design serves every torque (and both flanks); a
    change of the FE inputs computes."""
    from asymgear.pipelines.stages import fem as fem_stage

    computed: list[str] = []
    real = fem_stage.compute_body

    def counted(case, gear):
        computed.append(f"{case.name}:{gear.name}")
        return real(case, gear)

    monkeypatch.setattr(fem_stage, "compute_body", counted)
    stages = tuple(s for s in orchestrate.STAGES if s.name in ("geometry", "fem"))
    specs = [orchestrate.CaseSpec(ASYM, (*TINY_FE, f"operating.pinion_torque_Nm={t}"), f"t{t}") for t in (50, 200)]
    runs = orchestrate.run_cases(specs, tmp_path, tmp_path / "c", stages, collect=_pitch_compliance)
    assert all(r.ok for r in runs) and runs[0].metrics == runs[1].metrics
    assert computed == ["t50:pinion", "t50:gear"]
    computed.clear()
    late = orchestrate.CaseSpec(ASYM, (*TINY_FE, "operating.pinion_torque_Nm=75", 'operating.loaded_flank="coast"'), "t75")
    assert orchestrate.run_cases([late], tmp_path, tmp_path / "c", stages, collect=_pitch_compliance)[0].ok
    assert fem_stage.cache_inputs(late.load()) == fem_stage.cache_inputs(specs[0].load())
    assert computed == []
    orchestrate.run_cases([orchestrate.CaseSpec(ASYM, (*TINY_FE, "fem.axial_points=3"), "a3")], tmp_path, tmp_path / "c", stages,
                          collect=_pitch_compliance)
    assert computed == ["a3:pinion", "a3:gear"]


def test_on_a_cluster_the_torques_of_a_design_wait_for_its_fe(tmp_path: Path) -> None:
    """Two workers, three designs x three torques, a fake FE stage with its own cache: each
    design's FE is computed once (never twice at the same time), the designs in parallel."""
    distributed = pytest.importorskip("distributed")
    import threading
    import time

    lock = threading.Lock()
    cache: dict[float, float] = {}
    computed: list[tuple[float, float, float]] = []  # (design, start, end)
    mod = types.ModuleType("_fake_cluster_fem")

    def result(case, ctx):
        key = case.rack.pressure_angle_drive
        with lock:
            if key in cache:
                return cache[key]
        start = time.perf_counter()
        time.sleep(0.3)
        with lock:
            computed.append((key, start, time.perf_counter()))
            cache[key] = key
        return key

    mod.result = result
    sys.modules[mod.__name__] = mod
    stages = (orchestrate.Stage("fem", mod.__name__),)
    specs = [orchestrate.CaseSpec(ASYM, (f"rack.pressure_angle_drive_deg={a}", f"operating.pinion_torque_Nm={t}"), f"a{a}_t{t}")
             for a in (24.0, 25.0, 26.0) for t in (50, 100, 200)]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            runs = orchestrate.run_cases(specs, tmp_path, tmp_path / "c", stages, client=client,
                                         collect=lambda case, ctx, records: {"fem": records["fem"]})
    assert all(r.ok for r in runs) and [r.name for r in runs] == [s.name for s in specs]
    assert sorted(k for k, _, _ in computed) == sorted(cache) and len(computed) == 3
    first, second = sorted(computed, key=lambda c: c[1])[:2]
    assert second[1] < first[2]  # two designs computed side by side


def test_the_fe_mesher_runs_off_the_main_thread() -> None:
    """A Dask worker runs its tasks in a thread that is not the main one: gmsh must not set a
    signal handler there (``--dask local:N`` could not mesh any FE body)."""
    import threading

    from asymgear.fem.gmsh_session import gmsh_session

    errors: list[BaseException] = []

    def work() -> None:
        try:
            with gmsh_session("off-main"):
                pass
        except Exception as exc:  # noqa: BLE001 - handed to the main thread's assert
            errors.append(exc)

    thread = threading.Thread(target=work)
    thread.start()
    thread.join()
    assert errors == []
