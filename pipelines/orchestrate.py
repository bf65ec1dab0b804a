"""Run cases through the stages: resumable, timed, serial or on a Dask cluster.

A stage is a command module of ``pipelines.commands`` with ``run_stage(case, ctx) -> dict``.
After a stage returns, a stamp ``.stage-<name>.json`` is written atomically into its folder:
the fingerprint of its inputs (the case sections it reads and the source it runs), its
summary, and the size of every file it wrote. A later run skips a stage whose stamp matches,
whose files are all there and whose predecessors were all skipped, so an interrupted pipeline
resumes at the stage it was in; the expensive results also come from the SQLite cache
(``pipelines.cache``).

A study needs each variant's numbers, not its files: :func:`measure_case` calls each
stage's typed ``result(case, ctx)`` (cached) and a ``collect`` function, and stamps the
metrics it returns per case.

Cases are independent. :func:`run_cases` runs them one after the other, or on a Dask
``distributed.Client``; a case that fails (bad geometry, a crash) is recorded in its
:class:`CaseRun` and never stops the others.
"""

from __future__ import annotations

import hashlib
import importlib
import json
import logging
import time
import traceback
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Sequence

from geometry.errors import InputError
from pipelines.commands.common import StageContext, to_jsonable
from pipelines.config import Case, CaseError, load_case
from pipelines.io import atomic_write_json


@dataclass(frozen=True)
class Stage:
    """One pipeline stage.

    name : stage name (CLI subcommand)
    module : dotted module exposing ``run_stage(case, ctx) -> dict`` and ``result(case, ctx)``
    folder : run sub-folder it writes (its name unless the stage shares another's)
    """

    name: str
    module: str
    folder: str = ""

    @property
    def stamp(self) -> str:
        """File name of its stamp inside :attr:`folder`."""
        return f"{STAMP_PREFIX}{self.name}.json"

    def directory(self, ctx: StageContext, case: Case) -> Path:
        """``<runs>/<case>/<folder>/``, created."""
        return ctx.stage_dir(case, self.folder or self.name)

    def run(self, case: Case, ctx: StageContext) -> dict[str, Any]:
        """The stage's JSON summary; its files go to ``ctx.stage_dir(case, name)``."""
        return importlib.import_module(self.module).run_stage(case, ctx)

    def result(self, case: Case, ctx: StageContext) -> Any:
        """The stage's typed record (from the cache where the stage has one); no files."""
        return importlib.import_module(self.module).result(case, ctx)

    @property
    def has_result(self) -> bool:
        """Whether the stage makes a record (``mesh`` only writes files)."""
        return hasattr(importlib.import_module(self.module), "result")


STAMP_PREFIX = ".stage-"

#: The stages in pipeline order (each reads its predecessors via their cached results).
#: ``mesh`` writes the FE meshes into the fem folder; the stages after it need only fem's result.
STAGES: tuple[Stage, ...] = (
    Stage("geometry", "pipelines.commands.geometry"),
    Stage("mesh", "pipelines.commands.mesh", "fem"),
    *(Stage(name, f"pipelines.commands.{name}") for name in ("fem", "ltca", "stiffness", "impact", "dynamics", "strength")),
)

_ROOT = Path(__file__).resolve().parents[1]
#: The stage packages in import order: each imports only from those before it.
PACKAGES = ("geometry", "fem", "ltca", "dynamics")
#: How many of :data:`PACKAGES` a stage's code draws on (a stage not listed: all).
STAGE_PACKAGES: dict[str, int] = {"geometry": 1, "mesh": 2, "fem": 2, "ltca": 3, "stiffness": 3, "impact": 3, "strength": 3}
#: Modules of ``pipelines`` that no stage imports (orchestration, reports, other commands).
_NOT_STAGE_SOURCE = frozenset({"orchestrate.py", "report.py", "study.py", "paper.py", "cli.py"})


@lru_cache(maxsize=None)
def _digest(paths: tuple[str, ...]) -> str:
    digest = hashlib.sha256()
    for rel in paths:
        digest.update(rel.encode())
        digest.update((_ROOT / rel).read_bytes())
    return digest.hexdigest()


def stage_sources(stage: Stage) -> tuple[str, ...]:
    """Source files (relative to the repository) whose change can change what ``stage`` writes:
    its packages and those to their left, the case loader and helpers of ``pipelines``, and
    the command modules of the stages up to it."""
    names = [s.name for s in STAGES]
    upto = names[: names.index(stage.name) + 1] if stage.name in names else names
    packages = PACKAGES[: STAGE_PACKAGES.get(stage.name, len(PACKAGES))]
    files = [p for pkg in packages for p in sorted((_ROOT / pkg).rglob("*.py"))]
    files += [p for p in sorted((_ROOT / "pipelines").glob("*.py")) if p.name not in _NOT_STAGE_SOURCE]
    files += sorted((_ROOT / "pipelines" / "sections").glob("*.py"))
    files += [_ROOT / "pipelines" / "commands" / f"{n}.py" for n in ("common", *upto)]
    return tuple(str(p.relative_to(_ROOT)) for p in files if p.is_file())


def source_fingerprint(stage: Stage) -> str:
    """SHA-256 of :func:`stage_sources` (read once per process)."""
    return _digest(stage_sources(stage))


#: Sections that the FE compliance depends on; cases equal on these share its cache entry.
FE_SECTIONS = ("pair", "rack", "material", "bodies", "geometry", "fem")
#: Case sections each stage reads (directly or through the stages before it); a stage not
#: listed depends on every section.
STAGE_SECTIONS: dict[str, tuple[str, ...]] = {
    "geometry": ("pair", "rack", "material", "bodies", "geometry"),
    "mesh": FE_SECTIONS,
    "fem": FE_SECTIONS,
    "ltca": (*FE_SECTIONS, "operating", "ltca"),
    "stiffness": (*FE_SECTIONS, "operating", "ltca"),
    "impact": (*FE_SECTIONS, "operating", "ltca", "impact"),
    "strength": (*FE_SECTIONS, "operating", "ltca"),
}


def stage_fingerprint(case: Case, stage: Stage) -> str:
    """SHA-256 of what a stage's output depends on: its name, the case sections it reads
    (:data:`STAGE_SECTIONS`), its source (:func:`stage_sources`)."""
    sections = STAGE_SECTIONS.get(stage.name, tuple(case.raw))
    text = json.dumps({"stage": stage.name, "case": case.fingerprint(*sections), "source": source_fingerprint(stage)}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _files(folder: Path) -> dict[str, int]:
    """Relative path -> size in bytes of every file below ``folder`` except stamps."""
    return {
        str(p.relative_to(folder)): p.stat().st_size
        for p in sorted(folder.rglob("*"))
        if p.is_file() and not p.name.startswith(STAMP_PREFIX) and not p.name.endswith(".tmp")
    }


def read_stamp(path: Path, fingerprint: str) -> dict[str, Any] | None:
    """The stored summary when the stamp at ``path`` matches ``fingerprint`` and every file
    it lists (beside it) is there with its size; else None."""
    folder = path.parent
    try:
        stamp = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(stamp, dict) or stamp.get("fingerprint") != fingerprint:
        return None
    files = stamp.get("files", {})
    for name, size in files.items():
        path = folder / name
        if not path.is_file() or path.stat().st_size != size:
            return None
    return stamp.get("summary")


@dataclass(frozen=True)
class CaseSpec:
    """How to build a case anywhere (a worker reloads it; Case objects are not shipped).

    path : case file
    overrides : ``section.key=value`` strings applied on load
    name : run-folder name; the file's stem when None
    """

    path: str
    overrides: tuple[str, ...] = ()
    name: str | None = None

    def load(self) -> Case:
        case = load_case(self.path, list(self.overrides))
        return case if self.name is None else replace(case, name=self.name)

    @property
    def label(self) -> str:
        return self.name or Path(self.path).stem


@dataclass(frozen=True)
class StageRun:
    """What happened to one stage of one case.

    status : "ran", "skipped" (stamp matched) or "failed"
    seconds : wall time, s
    summary : the stage's JSON summary (empty when failed)
    error : one line when failed
    """

    stage: str
    status: str
    seconds: float
    summary: dict[str, Any] = field(default_factory=dict)
    error: str | None = None


@dataclass(frozen=True)
class CaseRun:
    """One case through the stages.

    error : None when every stage ran; else "<stage>: <reason>" of the first failure
    input_error : True when the failure is bad input (InputError/CaseError: an infeasible
        design or a wrong case file), False for a crash (traceback in ``detail``)
    metrics : what :func:`measure_case`'s ``collect`` returned (empty otherwise)
    """

    name: str
    path: str
    stages: tuple[StageRun, ...]
    error: str | None = None
    input_error: bool = False
    failed_field: str | None = None
    detail: str | None = None
    metrics: dict[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.error is None

    @property
    def seconds(self) -> float:
        """Total wall time of the stages, s."""
        return sum(s.seconds for s in self.stages)

    def as_dict(self) -> dict[str, Any]:
        """JSON form."""
        return to_jsonable(
            {
                "name": self.name,
                "path": self.path,
                "ok": self.ok,
                "error": self.error,
                "input_error": self.input_error,
                "failed_field": self.failed_field,
                "seconds": self.seconds,
                "stages": {s.stage: {"status": s.status, "seconds": s.seconds, "summary": s.summary, "error": s.error} for s in self.stages},
                "metrics": self.metrics,
            }
        )


Collect = Callable[[Case, StageContext, dict[str, Any]], dict[str, Any]]
Progress = Callable[[str, str], None]


def _failure(exc: BaseException) -> tuple[str, bool, str | None, str | None]:
    """(one line, is-bad-input, failed field, traceback or None)."""
    if isinstance(exc, InputError):
        return str(exc), True, getattr(exc, "field", None), None
    if isinstance(exc, CaseError):
        return str(exc), True, exc.key, None
    return f"{type(exc).__name__}: {exc}", False, None, traceback.format_exc()


def _load(spec: CaseSpec) -> Case | CaseRun:
    """The case, or a failed CaseRun when it does not load."""
    try:
        return spec.load()
    except (CaseError, InputError) as exc:
        line, bad, key, detail = _failure(exc)
        return CaseRun(spec.label, spec.path, (), f"load: {line}", bad, key, detail)


Step = Callable[[Stage], tuple[str, dict[str, Any]]]


def _through(case: Case, stages: Sequence[Stage], step: Step, progress: Progress | None) -> CaseRun:
    """Apply ``step`` (-> status, summary) to each stage in order, timed; stop at the first failure."""
    done: list[StageRun] = []
    for stage in stages:
        start = time.perf_counter()
        try:
            status, summary = step(stage)
        except Exception as exc:  # noqa: BLE001 - one case's failure must not stop the others
            line, bad, key, detail = _failure(exc)
            done.append(StageRun(stage.name, "failed", time.perf_counter() - start, {}, line))
            if progress:
                progress(case.name, stage.name)
            return CaseRun(case.name, case.path, tuple(done), f"{stage.name}: {line}", bad, key, detail)
        done.append(StageRun(stage.name, status, time.perf_counter() - start, summary))
        if progress:
            progress(case.name, stage.name)
    return CaseRun(case.name, case.path, tuple(done))


def run_case(
    spec: CaseSpec,
    runs: str | Path,
    cache: str | Path,
    stages: Sequence[Stage] = STAGES,
    *,
    force: bool = False,
    progress: Progress | None = None,
    after: Any = None,
) -> CaseRun:
    """Run one case's stages with their files (``run_stage``); never raises for a failure.

    runs : run folder root (the stage files go to ``<runs>/<case>/<stage>/``)
    cache : SQLite cache file
    force : ignore stamps and re-run every stage (the cache still answers)
    progress : called with (case name, stage name) after each stage
    after : ignored; lets a Dask task wait for another one (see :func:`run_cases`)
    """
    loaded = _load(spec)
    if isinstance(loaded, CaseRun):
        return loaded
    case, ctx = loaded, StageContext(runs, cache)
    rerun = [force]  # once a stage runs, the stages after it run too (their inputs may have changed)

    def step(stage: Stage) -> tuple[str, dict[str, Any]]:
        fingerprint = stage_fingerprint(case, stage)
        folder = stage.directory(ctx, case)
        summary = None if rerun[0] else read_stamp(folder / stage.stamp, fingerprint)
        if summary is not None:
            return "skipped", summary
        rerun[0] = True
        summary = to_jsonable(stage.run(case, ctx))
        atomic_write_json(folder / stage.stamp, {"fingerprint": fingerprint, "summary": summary, "files": _files(folder)})
        return "ran", summary

    return _through(case, stages, step, progress)


METRICS_STAMP = "metrics.json"


def measure_case(
    spec: CaseSpec,
    runs: str | Path,
    cache: str | Path,
    stages: Sequence[Stage],
    collect: Collect,
    *,
    force: bool = False,
    progress: Progress | None = None,
    after: Any = None,
) -> CaseRun:
    """One case's typed stage results (``result``: cached, no stage files) and their metrics.

    stages : those without a ``result`` (files only) are left out
    collect : (case, ctx, {stage name: record}) -> metrics dict (JSON-ready), run after the
        last stage. The metrics are stamped in ``<runs>/<case>/metrics.json``; a later call
        with the same case values, stage source, study source and stages returns them without computing.
    """
    loaded = _load(spec)
    if isinstance(loaded, CaseRun):
        return loaded
    case, ctx = loaded, StageContext(runs, cache)
    stages = [s for s in stages if s.has_result]
    stamp = ctx.runs / case.name / METRICS_STAMP
    fingerprint = hashlib.sha256(
        json.dumps({"stages": [s.name for s in stages], "case": case.raw, "study": _digest(("pipelines/study.py",)),
                    "source": [source_fingerprint(s) for s in stages]}, sort_keys=True).encode()
    ).hexdigest()
    if not force:
        try:
            stored = json.loads(stamp.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            stored = None
        if isinstance(stored, dict) and stored.get("fingerprint") == fingerprint:
            if progress:
                for stage in stages:
                    progress(case.name, stage.name)
            return CaseRun(case.name, case.path, tuple(StageRun(s.name, "skipped", 0.0) for s in stages), metrics=stored["metrics"])
    records: dict[str, Any] = {}

    def step(stage: Stage) -> tuple[str, dict[str, Any]]:
        records[stage.name] = stage.result(case, ctx)
        return "ran", {}

    run = _through(case, stages, step, progress)
    if not run.ok:
        return run
    try:
        metrics = to_jsonable(collect(case, ctx, records))
    except Exception as exc:  # noqa: BLE001
        line, bad, key, detail = _failure(exc)
        return replace(run, error=f"collect: {line}", input_error=bad, failed_field=key, detail=detail)
    atomic_write_json(stamp, {"fingerprint": fingerprint, "metrics": metrics})
    return replace(run, metrics=metrics)


def _leaders(specs: Sequence[CaseSpec]) -> list[int | None]:
    """For each spec, the index of an earlier spec with the same FE inputs (or None)."""
    first: dict[str, int] = {}
    out: list[int | None] = []
    for i, spec in enumerate(specs):
        try:
            key = spec.load().fingerprint(*FE_SECTIONS)
        except (CaseError, InputError):
            out.append(None)
            continue
        out.append(first.get(key))
        first.setdefault(key, i)
    return out


def run_cases(
    specs: Sequence[CaseSpec],
    runs: str | Path,
    cache: str | Path,
    stages: Sequence[Stage] = STAGES,
    *,
    client: Any = None,
    collect: Collect | None = None,
    force: bool = False,
    progress: Progress | None = None,
) -> list[CaseRun]:
    """Run every case (:func:`run_case`, or :func:`measure_case` when ``collect`` is given);
    results in the order of ``specs``.

    client : a ``distributed.Client``; None runs the cases serially in this process.
        On a cluster, a case whose FE inputs equal an earlier case's waits for that case
        (so the FE compliance is computed once and then read from the cache); the others
        run in parallel. Paths are made absolute: workers must share this file system.
    progress : called with (case name, stage name) after each stage (serial), or
        (case name, "") when a case finishes (cluster)
    """
    runs, cache = Path(runs).resolve(), Path(cache).resolve()
    if collect is None:
        task, args = run_case, (tuple(stages),)
    else:
        task, args = measure_case, (tuple(stages), collect)
    if client is None:
        return [task(s, runs, cache, *args, force=force, progress=progress) for s in specs]
    from distributed import as_completed

    specs = [replace(s, path=str(Path(s.path).resolve())) for s in specs]
    futures: list[Any] = []
    for spec, leader in zip(specs, _leaders(specs)):
        after = futures[leader] if leader is not None else None
        futures.append(
            client.submit(
                task, spec, runs, cache, *args, force=force, after=after,
                key=f"asymgear-{spec.label}-{hashlib.sha1(repr(spec).encode()).hexdigest()[:10]}", pure=False,
            )
        )
    index = {f.key: i for i, f in enumerate(futures)}
    results: list[CaseRun | None] = [None] * len(specs)
    for future in as_completed(futures):
        i = index[future.key]
        try:
            run = future.result()
        except Exception as exc:  # noqa: BLE001 - a lost worker loses this case only
            line, bad, key, detail = _failure(exc)
            run = CaseRun(specs[i].label, specs[i].path, (), f"cluster: {line}", bad, key, detail)
        results[i] = run
        if progress:
            progress(run.name, "")
    return [r for r in results if r is not None]


def client_for(address: str | None) -> Any:
    """A Dask client: None -> None (serial); ``local:N`` -> a new N-process LocalCluster; else connect."""
    if not address:
        return None
    from distributed import Client, LocalCluster

    if address.startswith("local:"):
        try:
            workers = int(address.split(":", 1)[1])
        except ValueError:
            raise CaseError("--dask", address, "expected local:N with an integer N") from None
        if workers < 1:
            raise CaseError("--dask", address, "N must be >= 1")
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
        )
        return Client(cluster)
    return Client(address)


def close_client(client: Any) -> None:
    """Close a client from :func:`client_for` and the local cluster it started."""
    if client is None:
        return
    cluster = getattr(client, "cluster", None)
    client.close()
    if cluster is not None:
        cluster.close()


def time_table(runs: Sequence[CaseRun]) -> str:
    """Plain-text table: one row per case, one column per stage (seconds; s = skipped, ! = failed)."""
    names: list[str] = []
    for run in runs:
        for s in run.stages:
            if s.stage not in names:
                names.append(s.stage)
    width = max([len("case"), *(len(r.name) for r in runs)])
    head = f"{'case':<{width}}  " + "  ".join(f"{n:>9}" for n in names) + f"  {'total':>9}"
    lines = [head, "-" * len(head)]
    for run in runs:
        by = {s.stage: s for s in run.stages}
        cells = []
        for n in names:
            s = by.get(n)
            mark = "" if s is None else {"ran": "", "skipped": "s", "failed": "!"}[s.status]
            cells.append(f"{'-' if s is None else f'{s.seconds:.2f}{mark}':>9}")
        lines.append(f"{run.name:<{width}}  " + "  ".join(cells) + f"  {run.seconds:>9.2f}")
    totals = [sum(s.seconds for r in runs for s in r.stages if s.stage == n) for n in names]
    lines.append("-" * len(head))
    lines.append(f"{'total':<{width}}  " + "  ".join(f"{t:>9.2f}" for t in totals) + f"  {sum(totals):>9.2f}")
    lines.append("seconds per stage; s = skipped (output up to date), ! = failed")
    return "\n".join(lines)
