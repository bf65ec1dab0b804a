"""Benchmark: the paper case study (``asymgear pipeline``) and a parameter study
(``asymgear study``), cold (empty cache and run folder) and warm (everything there), with peak
RSS, for this tree and a baseline git ref side by side in one run.

    .venv/bin/python benchmarks/bench_pipeline.py                                 # both, baseline main
    .venv/bin/python benchmarks/bench_pipeline.py --angles 20,30,40 --set fem.refinement=0.5
    .venv/bin/python benchmarks/bench_pipeline.py --skip-pipeline --no-baseline   # the full study, this tree
    .venv/bin/python benchmarks/bench_pipeline.py --cases cases/paper_asymmetric_25.toml --skip-study

Each run is a fresh CLI process (imports and numba loading included) with its own
temporary cache and run folder; the baseline is ``git archive <ref>`` of this repository
run with this interpreter (its working directory first on the import path), the two trees
alternating. Printed: wall time of the cold run and the median of ``--warm-repeats`` warm
runs beside the goals, the peak RSS (largest process of the run's process tree, from
``wait4``), the ratio this tree / baseline, and the seconds per stage of the cold runs.
``--angles`` (and ``--torques``) run a subset of the study's grid: a cold study at the
default mesh takes tens of minutes; ``--set`` applies to every case and variant (e.g.
``fem.refinement=0.3`` for a quick, coarse run). Any run at fem.refinement >= 0.6 builds
full-size FE models: run the benchmark alone on the machine. The load average is printed.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from bench_fem import export  # noqa: E402  (benchmarks/ is on the path of a script run from it)
from timing import TREE_CLI  # noqa: E402
from asymgear.pipelines.config import toml_literal  # noqa: E402
from asymgear.pipelines.study import DEFAULT_AXIS  # noqa: E402

STUDY = ROOT / "studies" / "pressure_angle.toml"
TORQUE = "operating.pinion_torque_Nm"
GOALS = {"pipeline": (180.0, 30.0), "study": (1200.0, 10.0)}  # (cold, warm) seconds


@dataclass(frozen=True)
class Run:
    """One CLI process: wall time (s), peak RSS (MB) and its JSON output."""

    wall: float
    rss_mb: float
    out: dict[str, Any]


def cli(tree: Path, argv: list[str]) -> Run:
    """``asymgear ARGV --json`` on the code of ``tree``, timed, with its peak RSS."""
    start = time.perf_counter()
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        proc = subprocess.Popen([sys.executable, "-c", TREE_CLI, str(tree), *argv, "--json"], cwd=tree, stdout=out, stderr=err, text=True)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - start
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0), err.seek(0)
        text, log = out.read(), err.read()
    try:  # exit code 1 or 2 with a JSON result: a case crashed or failed (e.g. a mesh folds at a coarse --set)
        result = json.loads(text)
    except ValueError:
        raise SystemExit(f"{tree}: {' '.join(argv[:2])} failed with exit code {proc.returncode}:\n{log[-3000:]}") from None
    return Run(wall, usage.ru_maxrss / 1024.0, result)


def _toml_value(value: Any) -> str:
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {toml_literal(v)}" for k, v in value.items()) + " }"
    return toml_literal(value)


def subset_study(path: Path, angles: list[float] | None, torques: list[float] | None, into: Path) -> Path:
    """A copy of the study file ``path`` with the grid's axis (pressure angle) and torque
    values replaced by ``angles`` / ``torques`` where given; case paths made absolute."""
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    head = data.setdefault("study", {})
    head["cases"] = [str((path.parent / c).resolve()) for c in head.get("cases", [])]
    grid = data.setdefault("grid", {})
    axis = head.get("axis", DEFAULT_AXIS)
    for key, values in ((axis, angles), (TORQUE, torques)):
        if values is not None:
            grid[key] = values
    lines = []
    for section, table in data.items():
        lines.append(f"[{section}]")
        lines += [f'"{k}" = {_toml_value(v)}' if "." in k else f"{k} = {_toml_value(v)}" for k, v in table.items()]
    out = into / path.name
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return out


def measure(tree: Path, argv: list[str], work: Path, repeats: int) -> tuple[Run, list[Run]]:
    """The cold run of ``argv`` in the empty folder ``work``, then ``repeats`` warm runs there."""
    argv = [*argv, "--cache", str(work / "cache.sqlite")]
    cold = cli(tree, argv)
    return cold, [cli(tree, argv) for _ in range(repeats)]


def stage_seconds(summary: dict[str, Any]) -> dict[str, float]:
    """Seconds per stage summed over the cases of a pipeline summary."""
    totals: dict[str, float] = {}
    for case in summary.get("cases", []):
        for name, s in case["stages"].items():
            totals[name] = totals.get(name, 0.0) + s["seconds"]
    return totals


def _ratio(new: float, old: float | None) -> str:
    return f"{new / old:8.3f}" if old else "       -"


def table(what: str, results: dict[str, tuple[Run, list[Run]]]) -> list[str]:
    """Cold, warm median and peak RSS of each tree, the goals and this tree / baseline."""
    goal_cold, goal_warm = GOALS[what]
    labels = list(results)
    lines = [f"{what}: " + f"{'':<14}" + "".join(f"{label:>16}" for label in labels) + ("   ratio" if len(labels) > 1 else "") + "   goal"]
    rows = {
        "cold s": ([r[0].wall for r in results.values()], f"<= {goal_cold:.0f}"),
        "warm s (median)": ([statistics.median(w.wall for w in r[1]) for r in results.values()], f"<= {goal_warm:.0f}"),
        "warm s (all)": (None, ""),
        "peak RSS MB": ([max([r[0].rss_mb, *(w.rss_mb for w in r[1])]) for r in results.values()], ""),
    }
    for name, (values, goal) in rows.items():
        if values is None:
            cells = "".join(f"{', '.join(f'{w.wall:.1f}' for w in r[1]):>16}" for r in results.values())
            lines.append(f"  {name:<20}{cells}")
            continue
        ratio = _ratio(values[-1], values[0]) if len(values) > 1 else ""
        lines.append(f"  {name:<20}" + "".join(f"{v:16.1f}" for v in values) + ratio + f"   {goal}")
    cold = {label: stage_seconds(r[0].out) for label, r in results.items()}
    names = [n for n in next(iter(cold.values()))] if what == "pipeline" else []
    for n in names:
        lines.append(f"    {n:<18}" + "".join(f"{cold[label].get(n, 0.0):16.1f}" for label in labels))
    if what == "pipeline":
        lines.append("  cases run through: " + ", ".join(
            f"{label} {sum(c['ok'] for c in r[0].out['cases'])}/{len(r[0].out['cases'])}" for label, r in results.items()))
    if what == "study":
        for label, (run, _) in results.items():
            rows_ = run.out.get("rows", [])
            lines.append(f"  {label}: {len(rows_)} variants, {sum(r['ok'] for r in rows_)} ran through; "
                         f"warm per variant {statistics.median(w.wall for w in results[label][1]) / max(len(rows_), 1) * 1e3:.0f} ms")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline-ref", default="main", help="git ref of the baseline (default main)")
    parser.add_argument("--no-baseline", action="store_true", help="this tree only")
    parser.add_argument("--warm-repeats", type=int, default=3)
    parser.add_argument("--dask", default=None, help="pass --dask (e.g. local:2)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], help="override for every case and variant")
    parser.add_argument("--cases", nargs="+", default=None, help="pipeline case files (default: the five paper cases)")
    parser.add_argument("--study", default=str(STUDY), help="study file (default studies/pressure_angle.toml)")
    parser.add_argument("--angles", default=None, help="comma-separated values of the study's axis (a subset of the grid)")
    parser.add_argument("--torques", default=None, help=f"comma-separated {TORQUE} values")
    parser.add_argument("--skip-pipeline", action="store_true")
    parser.add_argument("--skip-study", action="store_true")
    args = parser.parse_args()
    extra = [x for o in args.overrides for x in ("--set", o)] + (["--dask", args.dask] if args.dask else [])
    numbers = lambda text: None if text is None else [float(v) for v in text.split(",")]  # noqa: E731
    with tempfile.TemporaryDirectory(prefix="bench_pipeline_") as tmp:
        work = Path(tmp)
        trees = {"this tree": ROOT} if args.no_baseline else {f"baseline {args.baseline_ref}": export(args.baseline_ref, work), "this tree": ROOT}
        study = Path(args.study).resolve().relative_to(ROOT)  # each tree runs its own copy of the file and cases
        cases = [str(Path(c).resolve().relative_to(ROOT)) for c in args.cases or []]

        def argv(what: str, tree: Path, folder: Path) -> list[str]:
            if what == "pipeline":
                return ["pipeline", *(["--cases", *cases] if cases else []), "--runs", str(folder / "runs"), *extra]
            subset = subset_study(tree / study, numbers(args.angles), numbers(args.torques), folder)
            return ["study", str(subset), "--runs", str(folder / "runs"), *extra]

        jobs = [w for w, skip in (("pipeline", args.skip_pipeline), ("study", args.skip_study)) if not skip]
        angles = args.angles or "every angle"
        print(f"load average at the start: {', '.join(f'{x:.1f}' for x in os.getloadavg())}"
              f"{'; ' + ' '.join(args.overrides) if args.overrides else ''}"
              f"{f'; study {study} at {angles}' if 'study' in jobs else ''}")
        for what in jobs:
            results: dict[str, tuple[Run, list[Run]]] = {}
            for i, (label, tree) in enumerate(trees.items()):
                folder = work / f"{what}-{i}"
                folder.mkdir()
                results[label] = measure(tree, argv(what, tree, folder), folder, args.warm_repeats)
            print("\n".join(table(what, results)))
        print(f"load average at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
