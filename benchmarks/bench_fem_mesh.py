"""FE mesh convergence: the section and the layers refined apart and together.

    .venv/bin/python benchmarks/bench_fem_mesh.py                       # paper 25/20, pinion refined
    .venv/bin/python benchmarks/bench_fem_mesh.py --levels 1:1,1.5:1,1:2,1.5:2
    .venv/bin/python benchmarks/bench_fem_mesh.py --body both          # refine both bodies (slower)

A level ``S:L`` divides every section size (and the section's size growth) by S, as
``fem.refinement = S`` does, and the axial layer size by L instead of S, so 1:2 splits
every grid interval into two layers on the default section, 1.5:1 refines the section only
and 1.5:2 both at once. Only ``--body`` is refined (``pinion`` by default; the other body
keeps the default mesh): each level is one FE run of each body, then the LTCA of the case,
in its own fresh process with its own temporary cache (the cache keys do not see a
refinement made here). Printed per level: DOFs of the refined body, far-field compliance at
the pitch point (drive and coast flank, mid face), K_m drive and coast (``asymgear stiffness``
``mean_N_per_m``), the refined body's fillet stress (``asymgear strength``: drive-fillet max,
coast-fillet min), wall seconds and peak RSS; then, for each quantity, the Richardson
extrapolation of the three finest section-only levels and of the layer-only levels (observed
order bounded to [1, 4]; order 2 assumed where a direction has two levels), the default's
distance to it, the levels refined both ways against the sum of the one-way changes, and the
default against both extrapolated corrections added.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "paper_asymmetric_25.toml"

#: Child process: argv = case, body ("pinion" | "gear" | "both"), S, L, cache path, runs folder.
_CHILD = r"""
import contextlib, io, json, resource, sys, time
from dataclasses import replace
import asymgear.fem.compliance as fc
from asymgear.pipelines.cli import main
case, body, s, l, cache, runs = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), sys.argv[5], sys.argv[6]
plain, axial = fc.ring_mesh, fc.AXIAL_SIZE_IN_MODULE
def refined(gear, settings):
    if body not in ("both", gear.name):
        return plain(gear, settings)
    fc.AXIAL_SIZE_IN_MODULE = axial * s / l
    try:
        return plain(gear, replace(settings, refinement=settings.refinement * s))
    finally:
        fc.AXIAL_SIZE_IN_MODULE = axial
fc.ring_mesh = refined
t0 = time.perf_counter()
out = {}
for command in ("fem", "stiffness", "strength"):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = main([command, case, "--json", "--cache", cache, "--runs", runs])
    if rc != 0:
        raise SystemExit(f"{command} failed with exit code {rc}")
    out[command] = json.loads(buf.getvalue())
name = "gear" if body == "gear" else "pinion"
fem, st, sg = out["fem"], out["stiffness"], out["strength"]["root_stress_MPa"][name]
print(json.dumps({
    "dofs": fem[name]["dofs"], "pitch_drive": fem[name]["pitch_point_compliance_m_per_N"],
    "pitch_coast": fem["coast"][name]["pitch_point_compliance_m_per_N"],
    "km_drive": st["mean_N_per_m"], "km_coast": st["coast"]["mean_N_per_m"],
    "fillet_drive_max": sg["drive_fillet_max"], "fillet_coast_min": sg["coast_fillet_min"],
    "wall_s": time.perf_counter() - t0, "peak_rss_MB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
}))
"""

QUANTITIES = (("pitch_drive", "pitch far field drive m/N"), ("pitch_coast", "pitch far field coast m/N"),
              ("km_drive", "K_m drive N/m"), ("km_coast", "K_m coast N/m"),
              ("fillet_drive_max", "fillet drive max MPa"), ("fillet_coast_min", "fillet coast min MPa"))


def level_run(case: Path, body: str, s: float, layers: float, work: Path) -> dict:
    """One level in a fresh process (MKL/OpenBLAS on one thread, as the CLI)."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    tag = f"{s:g}_{layers:g}"
    done = subprocess.run([sys.executable, "-c", _CHILD, str(case), body, str(s), str(layers),
                           str(work / f"cache_{tag}.sqlite"), str(work / f"runs_{tag}")],
                          capture_output=True, text=True, env=env, cwd=ROOT)
    if done.returncode != 0:
        raise SystemExit(f"level {tag} failed with exit code {done.returncode} (-9: killed, e.g. out of memory):\n"
                         f"{done.stderr[-3000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def richardson(h: list[float], f: list[float]) -> tuple[float, float]:
    """(extrapolated value, observed order) from three levels of mesh size ``h`` (coarse first):
    the order from the two differences (bounded to [1, 4]; 2 where they change sign), then
    the extrapolation from the two finest."""
    d1, d2 = f[1] - f[0], f[2] - f[1]
    if d2 == 0.0:
        return f[2], float("nan")
    r1, r2 = h[0] / h[1], h[1] / h[2]
    order = 2.0
    if d1 * d2 > 0.0:
        # equal ratios give the closed form; else solve d1/d2 = (r2^p (r1^p - 1)) / (r2^p - 1) by bisection
        lo, hi = 1.0, 4.0
        target = abs(d1 / d2)

        def ratio(p: float) -> float:
            return (r1**p - 1.0) * r2**p / (r2**p - 1.0)

        if ratio(lo) >= target:
            order = lo
        elif ratio(hi) <= target:
            order = hi
        else:
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if ratio(mid) < target else (lo, mid)
            order = 0.5 * (lo + hi)
    return f[2] + d2 / (r2**order - 1.0), order


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default=str(CASE))
    ap.add_argument("--body", choices=("pinion", "gear", "both"), default="pinion", help="the body refined")
    ap.add_argument("--levels", default="1:1,1.25:1,1.5:1,1:2,1.5:2",
                    help="section:layer refinement pairs (default %(default)s)")
    args = ap.parse_args()
    case = Path(args.case).resolve()
    levels = [tuple(float(x) for x in item.split(":")) for item in args.levels.split(",")]
    print(f"case {case.name}, refined body {args.body}; load average at start "
          f"{', '.join(f'{x:.1f}' for x in os.getloadavg())}", flush=True)
    print(f"{'S:L':>8} {'dofs':>8} " + " ".join(f"{name:>13}" for name, _ in QUANTITIES) + f" {'wall s':>7} {'RSS MB':>7}",
          flush=True)
    results: dict[tuple[float, float], dict] = {}
    with tempfile.TemporaryDirectory(prefix="bench_fem_mesh_") as tmp:
        for s, layers in levels:
            r = level_run(case, args.body, s, layers, Path(tmp))
            results[(s, layers)] = r
            print(f"{f'{s:g}:{layers:g}':>8} {r['dofs']:>8d} " + " ".join(f"{r[q]:13.6g}" for q, _ in QUANTITIES)
                  + f" {r['wall_s']:7.0f} {r['peak_rss_MB']:7.0f}", flush=True)
    base = results.get((1.0, 1.0))
    if base is None:
        return 0
    corrections: dict[str, dict[str, float]] = {}
    for label, axis in (("section only", 0), ("layers only", 1)):
        series = sorted(k for k in results if k[1 - axis] == 1.0)
        if len(series) < 2:
            continue
        series = series[-3:] if len(series) >= 3 else series
        steps = [1.0 / k[axis] for k in series]
        how = "observed order" if len(series) == 3 else "order 2 assumed (two levels)"
        print(f"\n{label}: Richardson from {', '.join(f'{s:g}:{lay:g}' for s, lay in series)} ({how})")
        corrections[label] = {}
        for q, name in QUANTITIES:
            values = [results[k][q] for k in series]
            if len(series) == 3:
                ext, order = richardson(steps, values)
            else:
                order = 2.0
                ext = values[1] + (values[1] - values[0]) / ((steps[0] / steps[1]) ** order - 1.0)
            corrections[label][q] = ext - base[q]
            print(f"  {name:<28} extrapolated {ext:.6g} (order {order:.2f}); default {base[q] / ext - 1.0:+.3%}")
    for k in (k for k in results if k[0] > 1.0 and k[1] > 1.0):
        print(f"\nboth at once {k[0]:g}:{k[1]:g} against the default and against the default plus the section "
              "and the layer changes at that level (additivity):")
        for q, name in QUANTITIES:
            parts = [results.get((k[0], 1.0)), results.get((1.0, k[1]))]
            line = f"  {name:<28} {results[k][q]:.6g} ({results[k][q] / base[q] - 1.0:+.3%} vs default)"
            if all(parts):
                added = parts[0][q] + parts[1][q] - base[q]
                line += f"; sum of the two {added:.6g} ({results[k][q] / added - 1.0:+.3%})"
            print(line)
    if len(corrections) == 2:
        print("\nextrapolated both ways (default + both extrapolated corrections):")
        for q, name in QUANTITIES:
            ext = base[q] + sum(c[q] for c in corrections.values())
            print(f"  {name:<28} {ext:.6g}; default {base[q] / ext - 1.0:+.3%}")
    print(f"load average at end {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
