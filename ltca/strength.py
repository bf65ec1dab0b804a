"""Tooth strength of a pair: FE root stress over the mesh cycle, LTCA contact stress, ISO 6336 beside them.

Inputs are the stage records (geometry, FE compliance grids and fillet stress influence,
the LTCA); everything is SI. The loaded flank is a parameter: the unit loads of the FE
influence act on it, its fillet is the tension side and the other fillet the compression
side. A coast-loaded pair is analysed in the loaded view of :mod:`asymgear.ltca.flanks` (the pair
turned by pi about its centre line, where the coast flanks are drive flanks): the pair, the
compliance grids and the LTCA come in that view, and the coast-load influence is turned into
it here (:meth:`asymgear.fem.stress.StressInfluence.seen_mirrored`), so one superposition serves both
flanks. Radii and ages do not depend on the view; axial positions of a coast result are in
the mirrored frame (z -> -z), as the coast LTCA's are.
"""

from __future__ import annotations

from dataclasses import dataclass

from asymgear.fem.stress import SIDES, StressInfluence
from asymgear.geometry import PairGeometry
from asymgear.geometry.errors import InputError
from asymgear.ltca.compliance import GridCompliance
from asymgear.ltca.contactstress import ContactStress, contact_stress
from asymgear.ltca.iso6336_strength import IsoStrength, nominal_stresses
from asymgear.ltca.plane import PlaneOfAction
from asymgear.ltca.result import LTCAResult
from asymgear.ltca.rootstress import FilletHistory, fillet_history

BODIES = ("pinion", "gear")


@dataclass(frozen=True)
class Strength:
    """Root stress histories {body: (tension, compression)}, contact stress and ISO 6336 values.

    flank : the loaded flank; root : body -> (tension-side FilletHistory, compression-side)
    """

    flank: str
    root: dict[str, tuple[FilletHistory, FilletHistory]]
    contact: ContactStress
    iso: IsoStrength


def check_flank(flank: str, influence: StressInfluence | None = None) -> None:
    """InputError unless ``flank`` is a flank name (and the FE ``influence``, when given, was computed for it)."""
    if flank not in SIDES:
        raise InputError("strength.flank", f"unknown flank {flank!r}: must be one of {', '.join(SIDES)}")
    if influence is not None and influence.loaded_flank != flank:
        raise InputError("strength.flank", f"the FE stress influence is computed for {influence.loaded_flank}-flank loads, not {flank}")


def strength(
    pair: PairGeometry, plane: PlaneOfAction, grids: dict[str, GridCompliance], influences: dict[str, StressInfluence],
    res: LTCAResult, pinion_torque: float, youngs_modulus: float, poisson_ratio: float, flank: str = "drive",
) -> Strength:
    """Root stress (both bodies, both fillets), contact stress and ISO nominal stresses of the
    pair loaded on ``flank`` (module docstring).

    pair, plane, grids, res : the loaded view (:func:`asymgear.ltca.flanks.loaded_view`): the pair,
        its plane of action, per body the compliance grid of ``flank`` (for the load
        stencil) and the LTCA in that view
    influences : per body, the fillet stress influence of unit loads on ``flank``, in the
        gear's own frame (the FE record); pinion_torque : N m; E (Pa), nu
    """
    rolls = {"pinion": plane.pinion_roll, "gear": plane.gear_roll}
    check_flank(flank)
    other = SIDES[1 - SIDES.index(flank)]
    root = {}
    for body in BODIES:
        inf = influences[body]
        check_flank(flank, inf)
        if flank == "coast":
            inf = inf.seen_mirrored(grids[body].axial)
        tension, compression = inf.aligned(flank), inf.aligned(other)
        root[body] = (
            fillet_history(tension, grids[body], rolls[body], res, body, tension=True),
            fillet_history(compression, grids[body], rolls[body], res, body, tension=False),
        )
    iso = nominal_stresses(pair, pinion_torque, youngs_modulus, poisson_ratio)
    return Strength(flank, root, contact_stress(res), iso)
