"""``asymgear fem CASE [--json] [--solver NAME]``: FE tooth compliance of the pinion and the gear.

Stage module: ``result(case, ctx, flank)`` -> (pinion, gear) :class:`asymgear.fem.compliance.Compliance`
of the drive or coast flank from the cache (computed on a miss: one FE solve gives both flanks,
stored as one cache entry per flank), ``stress_result(case, ctx, flank)`` -> (pinion, gear)
:class:`asymgear.fem.stress.StressInfluence` of that flank's loads from the same entry;
``run_stage(case, ctx)`` writes ``compliance_<gear>.npz`` (drive) and
``compliance_<gear>_coast.npz`` into ``ctx.stage_dir(case, "fem")``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from asymgear.fem.record import FLANKS, Compliance
from asymgear.fem.stress import StressInfluence
from asymgear.geometry import GearGeometry, build_pair
from asymgear.pipelines.cache import check_record, fetch, store
from asymgear.pipelines.context import StageContext
from asymgear.pipelines.config import Case
from asymgear.pipelines.io import atomic_write_npz
from asymgear.pipelines.specs import pair_spec
from asymgear.pipelines.stages import GEOMETRY_SECTIONS

if TYPE_CHECKING:  # the FE driver (mesher, solver) is imported only to compute: cache reads stay light
    from asymgear.fem.compliance import FemRun, FemSettings

GEARS = ("pinion", "gear")
#: Cache entry kind (its key also holds the digest of the code that computes it).
KIND = "fem.compliance"
#: Run statistics stored beside each compliance in the cache entry.
_STATS = ("dofs", "elements", "mesh_s", "assemble_s", "factor_s", "solve_s", "near_field_s", "stress_s",
          "min_scaled_jacobian", "peak_rss_MB")
#: Prefix of the fillet stress influence arrays in the cache entry.
STRESS = "stress."
#: The arrays of one body in the entry (``pinion.*``, ``gear.*``), see :func:`asymgear.pipelines.cache.check_record`.
_BODY = {
    "gear": "U", "radii": "f r", "roll_angles": "f r", "axial": "f z", "offsets": "i o", "matrix": "f o P P",
    "solver": "U", **{k: "i" if k in ("dofs", "elements") else "f" for k in _STATS},
    **{f"{STRESS}{k}": v for k, v in {"gear": "U", "loaded_flank": "U", "points": "f S 3", "tooth": "i S", "side": "i S",
                                        "stress": "f S 3 P"}.items()},
}


def settings(case: Case) -> FemSettings:
    """The FE settings of ``case`` (its ``[fem]`` section)."""
    from asymgear.fem.compliance import FemSettings

    f = case.fem
    return FemSettings(
        refinement=f.refinement, element=f.element, solver=f.solver, profile_points=f.profile_points,
        axial_points=f.axial_points, max_offset=f.max_offset, teeth_each_side=f.teeth_each_side,
        support=f.support, precision=f.precision,
    )


def cache_inputs(case: Case, flank: str = "drive") -> dict[str, Any]:
    """Every case value that affects the compliance of ``flank`` (the solver only changes the speed)."""
    fem_raw = {k: v for k, v in case.raw["fem"].items() if k != "solver"}
    sections = {name: case.raw[name] for name in GEOMETRY_SECTIONS}
    return {**sections, "fem": fem_raw, "flank": flank}


def compute_body(case: Case, gear: GearGeometry) -> FemRun:
    """The FE run of one body of ``case`` (no cache)."""
    from asymgear.fem.compliance import compliance

    m = case.material
    return compliance(gear, settings(case), m.youngs_modulus, m.poisson_ratio)


def _compute(case: Case, flank: str, ctx: StageContext) -> dict[str, np.ndarray]:
    """Both bodies, both flanks; stores the other flank's entry and returns ``flank``'s."""
    pair = build_pair(pair_spec(case))
    arrays: dict[str, dict[str, np.ndarray]] = {side: {} for side in FLANKS}
    for name in GEARS:
        run = compute_body(case, getattr(pair, name))
        ctx.note(f"fem {name}: {run.dofs} dofs, mesh+assemble {run.mesh_s + run.assemble_s:.0f} s, "
                 f"factor {run.factor_s:.0f} s, solve {run.solve_s:.0f} s, peak {run.peak_rss_MB:.0f} MB")
        for side, c in (("drive", run.compliance), ("coast", run.coast)):
            arrays[side].update({f"{name}.{k}": v for k, v in c.to_arrays().items()})
            arrays[side].update({f"{name}.{k}": np.asarray(getattr(run, k)) for k in _STATS})
            arrays[side][f"{name}.solver"] = np.str_(run.solver)
            arrays[side].update({f"{name}.{STRESS}{k}": v for k, v in run.stresses[side].to_arrays().items()})
    for side in FLANKS:
        if side != flank:
            store(ctx.cache, KIND, cache_inputs(case, side), arrays[side], code=__name__,
                  validate=lambda a, side=side: _validate(a, side))
    return arrays[flank]


def _split(arrays: dict[str, np.ndarray], name: str) -> dict[str, np.ndarray]:
    prefix = f"{name}."
    return {k[len(prefix):]: v for k, v in arrays.items() if k.startswith(prefix)}


def _validate(arrays: dict[str, np.ndarray], flank: str = "drive") -> None:
    """Raise ValueError unless ``arrays`` is the ``flank`` entry of both bodies (compliance
    and the fillet stress influence of that flank's loads)."""
    if {k.split(".", 1)[0] for k in arrays} != set(GEARS):
        raise ValueError(f"expected the arrays of {' and '.join(GEARS)}")
    for name in GEARS:
        check_record(_split(arrays, name), {**_BODY, "flank": "U"})  # each body on its own grid
        c = Compliance.from_arrays(_split(arrays, name))
        if c.gear != name or c.flank != flank or c.matrix.shape[1] != c.radii.size * c.axial.size:
            raise ValueError(f"{name}: not the {flank}-flank compliance of the {name} on its grid")
        if str(arrays[f"{name}.{STRESS}loaded_flank"]) != flank:
            raise ValueError(f"{name}: the fillet stress influence is not that of {flank}-flank loads")


def _fetch(case: Case, ctx: StageContext, flank: str = "drive") -> tuple[dict[str, np.ndarray], str]:
    return fetch(ctx.cache, KIND, cache_inputs(case, flank), lambda: _compute(case, flank, ctx), code=__name__,
                 validate=lambda arrays: _validate(arrays, flank))


def result(case: Case, ctx: StageContext, flank: str = "drive") -> tuple[Compliance, Compliance]:
    """(pinion, gear) far-field compliance of ``case`` on ``flank`` ("drive" | "coast"), in
    each gear's own frame, cached; raises InputError."""
    arrays, _ = _fetch(case, ctx, flank)
    return tuple(Compliance.from_arrays(_split(arrays, name)) for name in GEARS)  # type: ignore[return-value]


def stress_result(case: Case, ctx: StageContext, flank: str = "drive") -> tuple[StressInfluence, StressInfluence]:
    """(pinion, gear) fillet stress influence of unit loads on ``flank`` of ``case`` (the FE
    cache entry of that flank), in each gear's own frame; raises InputError."""
    arrays, _ = _fetch(case, ctx, flank)
    return tuple(StressInfluence.from_arrays(_split(_split(arrays, name), STRESS[:-1])) for name in GEARS)  # type: ignore[return-value]


def body_summary(c: Compliance, stats: dict[str, np.ndarray], pitch_radius: float) -> dict[str, Any]:
    """JSON summary of one body (keys of issue 3)."""
    return {
        "dofs": int(stats["dofs"]),
        "elements": int(stats["elements"]),
        "solver": str(stats["solver"]),
        "mesh_s": float(stats["mesh_s"]),
        "assemble_s": float(stats["assemble_s"]),
        "factor_s": float(stats["factor_s"]),
        "solve_s": float(stats["solve_s"]),
        "near_field_s": float(stats["near_field_s"]),
        "stress_s": float(stats["stress_s"]),
        "min_scaled_jacobian": float(stats["min_scaled_jacobian"]),
        "peak_rss_MB": float(stats["peak_rss_MB"]),
        "load_points": int(c.matrix.shape[1]),
        "grid": [len(c.radii), len(c.axial)],
        "offsets": c.offsets.tolist(),
        "pitch_point_compliance_m_per_N": c.point_compliance(pitch_radius, 0.0),
    }


def run_stage(case: Case, ctx: StageContext) -> dict[str, Any]:
    """Compliance of both bodies and flanks, written as ``compliance_<gear>.npz`` (drive) and
    ``compliance_<gear>_coast.npz`` (nothing when ``ctx`` writes no files); returns the summary
    (the coast flank under ``coast``)."""
    pair = build_pair(pair_spec(case))
    out = ctx.stage_dir(case, "fem")
    summary: dict[str, Any] = {}
    for flank in FLANKS:
        arrays, source = _fetch(case, ctx, flank)
        part_summary: dict[str, Any] = {"source": source}
        for name in GEARS:
            part = _split(arrays, name)
            c = Compliance.from_arrays(part)
            suffix = "" if flank == "drive" else f"_{flank}"
            if out is not None:
                atomic_write_npz(out / f"compliance_{name}{suffix}.npz", c.to_arrays())
            part_summary[name] = body_summary(c, part, getattr(pair, name).pitch_radius)
        if flank == "drive":
            summary.update(part_summary)
        else:
            summary[flank] = {"source": source, **{
                name: {k: part_summary[name][k] for k in ("load_points", "grid", "offsets", "pitch_point_compliance_m_per_N")}
                for name in GEARS
            }}
    return summary
