"""``asymgear strength CASE [--flank drive|coast] [--json]``: root and contact stress over the mesh cycle, ISO 6336 beside them.

The loaded flank is the case's ``operating.loaded_flank``; ``--flank F`` is the same as
``--set operating.loaded_flank=F``. Stage module: ``result(case, ctx)`` ->
:class:`asymgear.ltca.strength.Strength` of the case's loaded flank from the cached FE records
(compliance grids and fillet stress influence of that flank) and the cached LTCA (cheap: no
cache entry of its own); ``run_stage(case, ctx)`` writes ``strength.json`` and the figures
``root_stress.png`` (fillet stress against the age of a tooth), ``fillet_map.png`` (its
envelope over the fillets) and ``contact_stress.png`` into ``<runs>/<case>/strength/``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any


from asymgear.ltca.flanks import loaded_view
from asymgear.ltca.plane import plane_of_action
from asymgear.ltca.result import LTCAResult
from asymgear.ltca.rootstress import FilletHistory
from asymgear.ltca.strength import BODIES, Strength, strength
from asymgear.pipelines.context import StageContext
from asymgear.pipelines.io import to_jsonable, unchanged
from asymgear.pipelines.stages import fem as fem_stage
from asymgear.pipelines.stages import geometry as geometry_stage
from asymgear.pipelines.stages import ltca as ltca_stage
from asymgear.pipelines.config import Case
from asymgear.pipelines.specs import pair_spec
from asymgear.pipelines.io import atomic_write_json, save_figure

MPA, MM = 1e-6, 1e3


def result(case: Case, ctx: StageContext) -> Strength:
    """Root stress, contact stress and ISO values of ``case`` loaded on its ``operating.loaded_flank``; raises InputError."""
    return fetch(case, ctx)[0]


def fetch(case: Case, ctx: StageContext) -> tuple[Strength, str]:
    """(:func:`result`, the source of its LTCA: "cache" | "computed"); the strength itself has no
    cache entry (it is cheap on the cached FE and LTCA records)."""
    res, source = ltca_stage.fetch(case, ctx)
    return from_ltca(case, ctx, res), source


def from_ltca(case: Case, ctx: StageContext, res: LTCAResult) -> Strength:
    """The strength of ``case`` with the contact loads of an LTCA result ``res`` on the case's
    loaded flank (the stage's own, or a modified design's at the case torque: ``asymgear
    optimize``), from the cached FE records of that flank (compliance grids and fillet stress
    influence; no FE run when cached), in the loaded view of :mod:`asymgear.ltca.flanks`."""
    flank = case.operating.loaded_flank
    geometry_stage.result(case, ctx)  # the pair as designed must pass its checks
    pair, pinion, gear, _ = loaded_view(flank, pair_spec(case), *fem_stage.result(case, ctx, flank),
                                        ltca_stage.modifications(case))
    influences = dict(zip(BODIES, fem_stage.stress_result(case, ctx, flank)))
    m = case.material
    return strength(pair, plane_of_action(pair), {"pinion": pinion, "gear": gear}, influences, res,
                    case.operating.pinion_torque, m.youngs_modulus, m.poisson_ratio, flank)


def _where(h: FilletHistory) -> dict[str, float]:
    return {"radius_mm": h.at_radius * MM, "z_mm": h.at_z * MM, "age_periods": h.at_age}


def summary(s: Strength) -> dict[str, Any]:
    """The JSON of ``asymgear strength`` (keys of the interface, MPa and mm)."""
    other = "coast" if s.flank == "drive" else "drive"
    root = {
        body: {
            f"{s.flank}_fillet_max": t.extreme * MPA,
            f"{other}_fillet_min": c.extreme * MPA,
            "location": {f"{s.flank}_fillet_max": _where(t), f"{other}_fillet_min": _where(c)},
        }
        for body, (t, c) in s.root.items()
    }
    iso = s.iso
    factors: dict[str, Any] = {
        "F_t_N": iso.tangential_force, "Z_H": iso.Z_H, "Z_E_sqrt_MPa": iso.Z_E * math.sqrt(MPA), "Z_eps": iso.Z_eps,
        "Z_beta": iso.Z_beta, "Y_beta": iso.Y_beta, "Y_B": iso.Y_B, "Y_DT": iso.Y_DT,
    }
    for body, r in iso.root.items():
        factors[body] = {
            "Y_F": r.Y_F, "Y_S": r.Y_S, "z_n": r.z_n, "s_Fn_mm": r.s_Fn * MM, "h_Fe_mm": r.h_Fe * MM,
            "rho_F_mm": r.rho_F * MM, "alpha_Fen_deg": math.degrees(r.alpha_Fen),
            # the ISO factors of a coast run are those of the loaded view, whose drive side is the coast side
            "theta_30deg_tangent_deg": {s.flank: math.degrees(r.theta_drive), other: math.degrees(r.theta_coast)},
        }
    c = s.contact
    return {
        "flank": s.flank,
        "root_stress_MPa": root,
        "contact_stress_MPa": {
            "line_max": c.line_max * MPA, "edge_max": c.edge_max * MPA,
            "line_per_position": c.line * MPA, "edge_per_position": c.edge * MPA,
            "line_location": {"s_mm": c.line_at_s * MM, "z_mm": c.line_at_z * MM, "tau": c.line_at_tau},
        },
        "iso6336": {
            "sigma_F0_MPa": {body: v * MPA for body, v in iso.sigma_F0.items()},
            "sigma_H0_MPa": iso.sigma_H0 * MPA,
            "factors": factors,
        },
        "fe_over_iso": {
            **{f"root_{body}": s.root[body][0].extreme / iso.sigma_F0[body] for body in BODIES},
            "contact": c.line_max / iso.sigma_H0,
        },
    }


def figures(folder: Path, s: Strength, title: str) -> list[str]:
    """root_stress.png, fillet_map.png, contact_stress.png (:mod:`asymgear.ltca.strength_plots`); returns the file names."""
    from asymgear.ltca import strength_plots as plots  # matplotlib only where a figure is drawn

    return [
        save_figure(folder / "root_stress.png", plots.root_stress_figure(s, title)),
        save_figure(folder / "fillet_map.png", plots.fillet_map_figure(s)),
        save_figure(folder / "contact_stress.png", plots.contact_stress_figure(s, f"{title}: contact stress")),
    ]


def run_strength(case: Case, ctx: StageContext, fetched: tuple[Strength, str] | None = None) -> dict[str, Any]:
    """Strength of ``case`` on its loaded flank; writes strength.json and the figures (redrawn
    only when changed; nothing when ``ctx`` writes no files). ``fetched``: (:func:`result`, the
    LTCA's source) when done already."""
    s, source = fetched or fetch(case, ctx)
    out = summary(s)
    folder = ctx.stage_dir(case, "strength")
    out["figures"] = [] if folder is None else ["root_stress.png", "fillet_map.png", "contact_stress.png"]
    out["source"] = source
    if folder is None:
        return out
    summary_file = folder / "strength.json"
    if not unchanged(summary_file, out, *(folder / f for f in out["figures"])):
        figures(folder, s, case.name)
    atomic_write_json(summary_file, to_jsonable(out))
    return out


def run_stage(case: Case, ctx: StageContext) -> dict[str, Any]:
    """Pipeline stage: strength for loads on the case's loaded flank."""
    return run_strength(case, ctx)
