"""Micro-geometry design helpers: relief lengths on the plane of action and Harris's rule.

Harris's result for a spur pair with linear long tip relief on both gears: with per-pair
stiffness k constant along the path, the two pairs in double contact carry gaps that sum
to the relief amount C (the entering pair's gear tip relief falls as the leaving pair's
pinion tip relief grows), so the approach there is (F / k + C) / 2, and in single contact
it is F / k. C = F / k, the deflection of one pair carrying the whole load, makes the
loaded TE constant: the TE peak-to-peak at that load is least at a relief equal to the
mesh deflection in single contact. "Long" relief starts at the end of single contact, a
length (eps_alpha - 1) p_bt from the tip along the line of action.

The same superposition without Harris's constant stiffness: a linear long relief C raises
the approach in double contact by C / 2 (the two gaps sum to C, two pairs share the load)
and leaves single contact alone. The loaded TE is flat when the unrelieved pair's
deflection in double contact plus C / 2 equals that in single contact:
C = 2 (largest - smallest deflection). This holds when teeth couple (a loaded tooth
deflecting its neighbours, which makes the double-contact deflection more than half the
single one) and when the pair stiffness varies along the path, where Harris's C = F / k
does not.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from asymgear.geometry.errors import InputError
from asymgear.ltca.modifications import Modifications, Relief
from asymgear.ltca.plane import PlaneOfAction
from asymgear.ltca.result import LTCAResult

#: The tip reliefs a Harris map varies (:func:`harris_map`).
TIPS = ("pinion_tip", "gear_tip")


def active_length(plane: PlaneOfAction) -> float:
    """Path of contact (m, transverse, along the line of action): the active profile a relief can span."""
    return plane.end - plane.start


def long_relief_length(plane: PlaneOfAction) -> float:
    """Length (m) of a long tip relief: from the tip to the start of single contact, (eps_alpha - 1) p_bt.

    Needs 1 < eps_alpha < 2 (a pair with single contact).
    """
    length = active_length(plane) - plane.base_pitch
    if not 0.0 < length < plane.base_pitch:
        raise InputError("ltca.plane", f"long relief needs 1 < eps_alpha < 2, got {plane.transverse_contact_ratio:.3f}")
    return length


def check_relief_length(plane: PlaneOfAction, key: str, length: float) -> None:
    """InputError naming ``key`` when a relief ``length`` (m) exceeds the active profile."""
    if length > active_length(plane):
        raise InputError(key, f"relief length {length * 1e3:.4g} mm is longer than the active profile "
                              f"(path of contact {active_length(plane) * 1e3:.4g} mm)")


def mesh_deflection(res: LTCAResult) -> float:
    """Largest transverse mesh deflection (m) over the positions: that of single contact
    for a spur pair, Harris's relief amount (module docstring)."""
    return float(res.deformation.max())


def flat_te_relief(res: LTCAResult) -> float:
    """Relief amount (m) that flattens the loaded TE of an unrelieved spur pair: 2 (max - min)
    of its transverse mesh deflection over the positions (module docstring)."""
    return float(2.0 * (res.deformation.max() - res.deformation.min()))


@dataclass(frozen=True)
class HarrisMap:
    """Loaded TE peak-to-peak over a tip relief amount of both gears x torque, SI.

    relief : (a,) m, the tip relief amount of both gears; torque : (t,) N m
    te_pp : (a, t) m, loaded TE peak-to-peak (transverse); deflection : (t,) m, the mesh
    deflection (:func:`mesh_deflection`) without tip relief at each torque
    relief_length : m, the length of each tip relief ({"pinion_tip": ..., "gear_tip": ...})
    """

    relief: np.ndarray
    torque: np.ndarray
    te_pp: np.ndarray
    deflection: np.ndarray
    relief_length: dict[str, float]


def harris_map(
    plane: PlaneOfAction, mods: Modifications, torques: np.ndarray, reliefs: int, largest_relief: float | None,
    ltca: Callable[[Modifications, float], LTCAResult],
) -> HarrisMap:
    """TE p-p over the tip relief amount of both gears x ``torques`` (N m), the rest of ``mods`` kept.

    The relief lengths are those of ``mods`` (a zero length: the long relief, or half the
    active profile when the pair has no single contact). ``reliefs`` amounts run from 0 to
    ``largest_relief`` (m; None: 2.5 x the mesh deflection without tip relief at the largest
    torque). ltca : the LTCA of the pair with given flank deviations at a torque (N m).
    """
    pe = plane.transverse_contact_ratio
    default_length = long_relief_length(plane) if 1.0 < pe < 2.0 else 0.5 * active_length(plane)
    lengths = {w: getattr(mods, w).length or default_length for w in TIPS}

    def tipped(amount: float) -> Modifications:
        return replace(mods, **{w: Relief(amount, lengths[w]) for w in lengths})

    deflection = np.array([mesh_deflection(ltca(tipped(0.0), float(t))) for t in torques])
    amounts = np.linspace(0.0, 2.5 * float(deflection.max()) if largest_relief is None else largest_relief, reliefs)
    te = np.array([[float(np.ptp(ltca(tipped(float(a)), float(t)).te_loaded)) for t in torques] for a in amounts])
    return HarrisMap(amounts, np.asarray(torques), te, deflection, lengths)
