"""Benchmark: the paper case study and the pressure-angle study, cold (empty cache and run
folder) and warm (everything there).

    .venv/bin/python benchmarks/bench_pipeline.py [--dask local:2] [--warm-repeats 3] [--set KEY=VALUE ...]
    .venv/bin/python benchmarks/bench_pipeline.py --study studies/pressure_angle.toml   # + the study
    .venv/bin/python benchmarks/bench_pipeline.py --skip-pipeline --study studies/pressure_angle.toml

Each run is a fresh ``asymgear pipeline`` process (imports and numba loading included).
Prints wall times beside the goals (cold <= 600 s, warm <= 30 s) and the per-stage table of
the cold run; the warm figure is the median of the repeats. The baseline beside the warm
figure is the cold run of the same session: warm/cold is the saving of cache and stamps. Load average
is printed because the machine is shared.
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
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GOAL_COLD_S = 180.0
GOAL_WARM_S = 30.0
GOAL_STUDY_COLD_S = 1200.0
GOAL_STUDY_WARM_S = 10.0


def pipeline(out: Path, extra: list[str], study: str | None = None) -> tuple[float, dict]:
    """Wall time (s) of one ``asymgear pipeline`` (or ``study``) process and its JSON summary."""
    command = ["study", study] if study else ["pipeline"]
    cmd = [sys.executable, "-m", "pipelines.cli", *command, "--out", str(out / "runs"),
           "--cache", str(out / "cache.sqlite"), "--json", *extra]
    start = time.perf_counter()
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        sys.stderr.write(done.stderr[-4000:])
        raise SystemExit(f"pipeline failed with exit code {done.returncode}")
    return wall, json.loads(done.stdout)


def stage_table(summary: dict) -> str:
    """Seconds per stage summed over the cases."""
    totals: dict[str, float] = {}
    for case in summary["cases"]:
        for name, s in case["stages"].items():
            totals[name] = totals.get(name, 0.0) + s["seconds"]
    return "\n".join(f"  {name:<10} {sec:8.2f} s" for name, sec in totals.items())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dask", default=None, help="pass --dask to the pipeline (e.g. local:2)")
    parser.add_argument("--warm-repeats", type=int, default=3)
    parser.add_argument("--set", dest="overrides", action="append", default=[], help="override for every case")
    parser.add_argument("--study", default=None, help="also time this study file cold and warm")
    parser.add_argument("--skip-pipeline", action="store_true", help="only the study")
    args = parser.parse_args()
    extra = [x for o in args.overrides for x in ("--set", o)] + (["--dask", args.dask] if args.dask else [])
    if args.study:
        with tempfile.TemporaryDirectory(prefix="bench_study_") as tmp:
            cold, summary = pipeline(Path(tmp), extra, args.study)
            warm = [pipeline(Path(tmp), extra, args.study)[0] for _ in range(args.warm_repeats)]
        median = statistics.median(warm)
        print(f"study {args.study}: {len(summary['rows'])} variants")
        print(f"  cold: {cold:8.1f} s   (goal <= {GOAL_STUDY_COLD_S:.0f} s) {'OK' if cold <= GOAL_STUDY_COLD_S else 'OVER'}")
        print(f"  warm: {median:8.1f} s   (goal <= {GOAL_STUDY_WARM_S:.0f} s) {'OK' if median <= GOAL_STUDY_WARM_S else 'OVER'}"
              f"  median of {len(warm)}: {', '.join(f'{w:.1f}' for w in warm)}")
        print(f"  load average at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
        if args.skip_pipeline:
            return
    with tempfile.TemporaryDirectory(prefix="bench_pipeline_") as tmp:
        out = Path(tmp)
        cold, summary = pipeline(out, extra)
        warm = [pipeline(out, extra)[0] for _ in range(args.warm_repeats)]
    median = statistics.median(warm)
    print(f"load average at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print(f"paper case study, {len(summary['cases'])} cases{' on ' + args.dask if args.dask else ', serial'}")
    print(f"  cold: {cold:8.1f} s   (goal <= {GOAL_COLD_S:.0f} s) {'OK' if cold <= GOAL_COLD_S else 'OVER'}")
    print(f"  warm: {median:8.1f} s   (goal <= {GOAL_WARM_S:.0f} s) {'OK' if median <= GOAL_WARM_S else 'OVER'}"
          f"  median of {len(warm)}: {', '.join(f'{w:.1f}' for w in warm)} (min {min(warm):.1f})")
    print("  (a warm run re-runs the stages, from the cache, when stage source changed since the last run)")
    print(f"  warm / cold = {median / cold:.3f}")
    print(f"  report build (cold run): {summary['seconds']['report']:.1f} s")
    print("cold run, seconds per stage over all cases:")
    print(stage_table(summary))


if __name__ == "__main__":
    main()
