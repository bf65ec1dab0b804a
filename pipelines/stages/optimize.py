"""``asymgear optimize CASE [--json]``: micro-geometry optimisation driven by the case's [optimize] section.

Stage module (``asymgear run`` adds it when the case has [optimize]): ``result(case, ctx)``
-> the cached JSON record of :mod:`asymgear.pipelines.optimize`, ``run_stage(case, ctx)`` writes into
``<runs>/<case>/optimize/``: ``optimize.json``, ``<case>_optimized.toml`` (the best design,
ready to run), ``harris_map.png``, ``objective_map.png`` (two or more variables),
``pareto.png`` (two Pareto objectives) and ``robustness.png`` (relief amounts varied).
The FE is the fem stage's (cached); only the LTCA and what follows run.
"""

from __future__ import annotations

import json
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from asymgear.pipelines import cache
from asymgear.pipelines import optimize as opt
from asymgear.pipelines.context import StageContext
from asymgear.pipelines.io import to_jsonable
from asymgear.pipelines.stages import ltca as ltca_stage
from asymgear.pipelines.config import Case, CaseError, case_toml
from asymgear.pipelines.io import atomic_write_bytes, atomic_write_json, save_figure


def cache_inputs(case: Case) -> dict[str, Any]:
    """Every input of an optimisation: the LTCA's, speed, [impact], [dynamics], [optimize]."""
    return {
        "ltca": ltca_stage.cache_inputs(case, case.ltca.positions),
        "harmonics": case.ltca.harmonics,
        "operating": case.raw["operating"],
        "supports": case.raw["supports"],
        "impact": case.raw["impact"],
        "dynamics": case.raw["dynamics"],
        "optimize": case.raw["optimize"],
    }


def compute(case: Case, ctx: StageContext, show: bool = True) -> dict[str, Any]:
    """Search, Harris map, objective map, robustness: the record (progress bar on stderr when ``show``)."""
    from tqdm import tqdm

    spec = case.optimize
    if not spec.enabled:
        raise CaseError(case.path, "optimize", "the case has no [optimize] section (see docs/optimize.md)")
    opt.check_design_space(case, ctx, spec)
    with tqdm(total=spec.max_evaluations, desc=f"{case.name}: optimize", unit="design", file=sys.stderr,
              disable=None if show else True) as bar:
        ev = opt.Evaluator(case, ctx, spec, bar.update)
        outcome = opt.optimise(ev)
        bar.set_description(f"{case.name}: maps")
        harris = opt.harris_map(ev, outcome.best)
        objective = opt.objective_map(ev, outcome)
        robust = opt.robustness(ev, outcome.best)
    return opt.record(outcome, harris, objective, robust)


def fetch(case: Case, ctx: StageContext, show: bool = True) -> tuple[dict[str, Any], str]:
    """(the optimisation record of ``case``, "cache" | "computed")."""
    def stored() -> dict[str, np.ndarray]:
        text = json.dumps(compute(case, ctx, show), sort_keys=True)
        return {"record_json": np.frombuffer(text.encode(), dtype=np.uint8)}

    arrays, source = cache.fetch(ctx.cache, "optimize", cache_inputs(case), stored, code=__name__, validate=_validate)
    return _decode(arrays), source


def _decode(arrays: dict[str, np.ndarray]) -> dict[str, Any]:
    return json.loads(arrays["record_json"].tobytes().decode())


def _validate(arrays: dict[str, np.ndarray]) -> None:
    """ValueError unless ``arrays`` hold one optimisation record (JSON with its parts)."""
    if set(arrays) != {"record_json"} or arrays["record_json"].dtype != np.uint8:
        raise ValueError("expected one uint8 array record_json")
    missing = {"best", "objectives", "evaluations"} - set(_decode(arrays))
    if missing:
        raise ValueError(f"optimisation record without {', '.join(sorted(missing))}")


def result(case: Case, ctx: StageContext) -> dict[str, Any]:
    """The optimisation record of ``case`` (cached)."""
    return fetch(case, ctx, show=False)[0]


def optimized_case(case: Case, best: dict[str, Any], record: dict[str, Any]) -> str:
    """The case file of the best design: the case's values with the variables set, no [optimize]."""
    raw = {name: dict(values) for name, values in case.raw.items() if name != "optimize"}
    raw["ltca"].update(best)
    after = record["objectives"]["after"]
    head = [
        f"# {case.name}, micro-geometry optimised by `asymgear optimize {case.path}`.",
        "# Objectives after (before): " + ", ".join(
            f"{n} {after[n]:.4g} ({record['objectives']['before'][n]:.4g}) {opt.unit_of(n)}" for n in after),
        f"# {record['evaluations']} designs evaluated, {record['ltca_runs']} LTCAs on the cached FE compliance.",
        "",
    ]
    return "\n".join(head) + case_toml(raw)


@contextmanager
def _figure(path: Path, *grid: int, figsize: tuple[float, float]) -> Iterator[tuple[Any, Any]]:
    """(figure, axes) of ``plt.subplots(*grid)``; laid out and written to ``path`` as PNG at the end."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(*grid, figsize=figsize)
    yield fig, axes
    fig.tight_layout()
    save_figure(path, fig)
    plt.close(fig)


def _harris_figure(path: Path, record: dict[str, Any], title: str) -> str:
    h = record["harris_map"]
    relief, torque, te = np.array(h["relief_um"]), np.array(h["torque_Nm"]), np.array(h["te_pp_um"])
    with _figure(path, 1, 2, figsize=(11.0, 4.2)) as (fig, (a1, a2)):
        cs = a1.contourf(relief, torque, te.T, levels=20, cmap="viridis")
        fig.colorbar(cs, ax=a1, label="loaded TE peak-to-peak (um)")
        a1.plot(h["deflection_um"], torque, "w--", label="mesh deflection (Harris's relief)")
        best = record["best"]
        tips = [best[k] for k in ("pinion_tip_relief_um", "gear_tip_relief_um") if k in best]
        tol = record["robustness"]["tolerance_um"]
        if tips:
            a = float(np.mean(tips))
            a1.axvspan(a - tol, a + tol, color="w", alpha=0.25, label=f"best tip relief +-{tol:g} um")
            a2.axvspan(a - tol, a + tol, color="0.8", label=f"best +-{tol:g} um")
        a1.set(xlabel="tip relief amount, both gears (um)", ylabel="pinion torque (N m)", title=f"{title}: Harris map")
        a1.legend(fontsize=7, loc="upper left")
        for k in sorted({0, torque.size // 2, torque.size - 1}):
            a2.plot(relief, te[:, k], "o-", ms=3, label=f"{torque[k]:.0f} N m")
        a2.set(xlabel="tip relief amount, both gears (um)", ylabel="loaded TE peak-to-peak (um)", title="TE p-p against relief")
        a2.legend(fontsize=7)
    return path.name


def _objective_figure(path: Path, record: dict[str, Any], title: str) -> str:
    from matplotlib.patches import Rectangle

    m = record["objective_map"]
    with _figure(path, figsize=(6.4, 4.8)) as (fig, ax):
        cs = ax.contourf(m["x_values"], m["y_values"], np.array(m["objective"], dtype=float).T, levels=20, cmap="viridis")
        fig.colorbar(cs, ax=ax, label=f"weighted objective (case as given: {record['scalar']['before']:.3g})")
        bx, by = record["best"][m["x"]], record["best"][m["y"]]
        tol = record["robustness"]["tolerance_um"]
        ax.plot([bx], [by], "r*", ms=12, label="best")
        if m["x"].endswith("_relief_um") or m["y"].endswith("_relief_um"):
            dx = tol if m["x"].endswith("_relief_um") else 0.0
            dy = tol if m["y"].endswith("_relief_um") else 0.0
            ax.add_patch(Rectangle((bx - dx, by - dy), 2 * dx, 2 * dy, fill=False, ec="r", ls="--", label=f"+-{tol:g} um"))
        ax.set(xlabel=m["x"], ylabel=m["y"], title=f"{title}: objective over the two most influential variables")
        ax.legend(fontsize=8)
    return path.name


def _pareto_figure(path: Path, record: dict[str, Any], title: str) -> str:
    p = record["pareto"]
    a, b = p["objectives"]
    with _figure(path, figsize=(6.4, 4.6)) as (fig, ax):
        pts = np.array(p["evaluated"])
        ax.plot(pts[:, 0], pts[:, 1], ".", color="0.7", ms=4, label="evaluated designs")
        front = np.array([[f["objectives"][a], f["objectives"][b]] for f in p["front"]])
        if front.size:
            ax.plot(front[:, 0], front[:, 1], "o-", label="Pareto front")
        before, after = record["objectives"]["before"], record["objectives"]["after"]
        ax.plot([before[a]], [before[b]], "ks", label="case as given")
        ax.plot([after[a]], [after[b]], "r*", ms=12, label="best")
        ax.set(xlabel=f"{a} ({opt.unit_of(a)})", ylabel=f"{b} ({opt.unit_of(b)})", title=f"{title}: Pareto front")
        ax.legend(fontsize=8)
    return path.name


def _robustness_figure(path: Path, record: dict[str, Any], title: str) -> str:
    r = record["robustness"]
    after = record["objectives"]["after"]
    names = list(after)
    variables = list(r["shifted"])
    with _figure(path, figsize=(7.2, 4.2)) as (fig, ax):
        width = 0.8 / max(len(names), 1)
        for k, n in enumerate(names):
            scale = after[n] or record["objectives"]["before"][n] or 1.0
            lo = [r["shifted"][v]["minus"][n] / scale for v in variables]
            hi = [r["shifted"][v]["plus"][n] / scale for v in variables]
            x = np.arange(len(variables)) + (k - (len(names) - 1) / 2) * width
            ax.vlines(x, np.minimum(lo, hi), np.maximum(lo, hi), lw=6, color=f"C{k}", alpha=0.6, label=n)
            ax.plot(x, lo, "v", color=f"C{k}", ms=5)
            ax.plot(x, hi, "^", color=f"C{k}", ms=5)
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xticks(np.arange(len(variables)), variables, fontsize=7)
        ax.set(ylabel="objective / its optimum (/ before where that is 0)", title=f"{title}: each relief amount -/+ {r['tolerance_um']:g} um")
        ax.legend(fontsize=8)
    return path.name


def table(record: dict[str, Any]) -> str:
    """Before / after of every objective, as text."""
    before, after = record["objectives"]["before"], record["objectives"]["after"]
    lines = [f"{'objective':<24} {'before':>12} {'after':>12}  unit   change"]
    for n in after:
        change = f"{after[n] / before[n] - 1.0:+.1%}" if before[n] else "-"
        lines.append(f"{n:<24} {before[n]:>12.4g} {after[n]:>12.4g}  {opt.unit_of(n):<5}  {change}")
    return "\n".join(lines)


def run_stage(case: Case, ctx: StageContext, show: bool = False) -> dict[str, Any]:
    """Optimise (cached), write the files (none when ``ctx`` writes no files); the summary
    (best, objectives, evaluations, files, source)."""
    record, source = fetch(case, ctx, show)
    folder = ctx.stage_dir(case, "optimize")
    files = []
    if folder is not None:
        case_file = f"{case.name}_optimized.toml"
        atomic_write_bytes(folder / case_file, optimized_case(case, {k: v for k, v in record["best"].items()}, record).encode())
        files = [case_file, _harris_figure(folder / "harris_map.png", record, case.name), "optimize.json"]
        if record["objective_map"]:
            files.append(_objective_figure(folder / "objective_map.png", record, case.name))
        if record["pareto"]:
            files.append(_pareto_figure(folder / "pareto.png", record, case.name))
        if record["robustness"]["shifted"]:
            files.append(_robustness_figure(folder / "robustness.png", record, case.name))
    summary = {
        "best": record["best"],
        "objectives": record["objectives"],
        "evaluations": record["evaluations"],
        "files": sorted(files),
        "source": source,
        "feasible": record["feasible"],
        "ltca_runs": record["ltca_runs"],
        "robustness": record["robustness"],
        "table": table(record),
    }
    if folder is not None:
        atomic_write_json(folder / "optimize.json", to_jsonable({**record, "source": source, "files": summary["files"]}))
    return summary
