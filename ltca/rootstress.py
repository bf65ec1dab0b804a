"""Root stress over the mesh cycle: LTCA contact forces superposed on the FE fillet influence.

The FE stage gives, per body, the tangential stress at the fillet nodes of teeth -m..m per
unit load at each grid point of the loaded flank of tooth 0 (:class:`asymgear.fem.stress.FilletField`).
At an LTCA position the force of each contact point is spread onto the grid by the same
bilinear stencil the LTCA used to interpolate the compliance (its transpose: the work-
conjugate grid loads), so the stress is exactly what the FE model gives under the loads the
LTCA compliance saw. Teeth are identical: a load on tooth m stresses tooth n as a load on
tooth 0 stresses tooth n - m. Pair k loads pinion tooth -k and gear tooth +k
(:data:`asymgear.ltca.compliance.TOOTH_DIRECTION`).

Age: the tooth seen as tooth T at LTCA phase tau is, in mesh periods since it entered the
mesh, ``tau + T / d`` (d = -1 pinion, +1 gear); one physical tooth's stress history is
the set of (age, stress) over all positions and observed teeth.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from asymgear.fem.stress import FilletField, principal
from asymgear.ltca.compliance import TOOTH_DIRECTION, GridCompliance, grid_stencil
from asymgear.ltca.result import LTCAResult


def pair_grid_loads(
    grid: GridCompliance, roll: Callable[[np.ndarray], np.ndarray], res: LTCAResult, position: int, pairs: int
) -> np.ndarray:
    """(pairs, np) N: grid loads of each pair at one LTCA position.

    roll : the body's roll angle (rad) of a roll distance s (m) on the plane of action
    """
    on = res.point_pair[position] >= 0
    s, z = res.point_s[position, on], res.point_z[position, on]
    force, pair = res.point_force[position, on], res.point_pair[position, on]
    index, weight = grid_stencil(grid, roll(s), z)
    out = np.zeros((pairs, grid.roll_angles.size * grid.axial.size))
    np.add.at(out, (np.repeat(pair, 4), index.ravel()), (weight * force[:, None]).ravel())
    return out


def observed_stress(field: FilletField, loads: np.ndarray, direction: int) -> tuple[np.ndarray, np.ndarray]:
    """Stress on every observed tooth from the pair loads of one position.

    loads : (K, np) N, pair k on tooth ``direction * k``
    returns : (teeth (T,) int, stress (T, R, Z, 3) Pa) for every tooth within the field's
        offsets of a loaded tooth
    """
    offsets = [int(o) for o in field.offsets]
    loaded = direction * np.arange(loads.shape[0])
    teeth = np.arange(min(loaded) + min(offsets), max(loaded) + max(offsets) + 1)
    out = np.zeros((len(teeth),) + field.stress.shape[1:-1])
    for t, tooth in enumerate(teeth):
        for k, on in enumerate(loaded):
            o = int(tooth - on)
            if o in offsets:
                out[t] += field.stress[offsets.index(o)] @ loads[k]
    return teeth, out


@dataclass(frozen=True)
class FilletHistory:
    """Root stress of one fillet of one body over the mesh cycle.

    side : fillet ("drive" / "coast"); tension : True for the largest principal stress (the
        loaded side), False for the smallest (compression)
    radius : (R,) m, z : (Z,) m, the fillet nodes
    age : (N,) mesh periods since the tooth entered the mesh, sorted
    value : (N,) Pa, extreme principal stress over the fillet at each age
    extreme : Pa, the extreme over all ages (max if tension, min otherwise)
    at_radius, at_z : m, where it occurs; at_age : mesh periods
    envelope : (R, Z) Pa, extreme over all ages at each node (the fillet map)
    """

    side: str
    tension: bool
    radius: np.ndarray
    z: np.ndarray
    age: np.ndarray
    value: np.ndarray
    extreme: float
    at_radius: float
    at_z: float
    at_age: float
    envelope: np.ndarray


def fillet_history(
    field: FilletField, grid: GridCompliance, roll: Callable[[np.ndarray], np.ndarray], res: LTCAResult,
    body: str, tension: bool,
) -> FilletHistory:
    """Superpose the LTCA forces of every position on ``field`` (module docstring).

    body : "pinion" or "gear" (tooth direction of the pairs); tension : track the largest
        principal stress (True) or the smallest (False)
    """
    d = TOOTH_DIRECTION[body]
    pairs = res.pair_force.shape[1]
    ages, values, maps = [], [], []
    for i, tau in enumerate(res.tau):
        teeth, stress = observed_stress(field, pair_grid_loads(grid, roll, res, i, pairs), d)
        s1, s2 = principal(stress)
        ages.append(tau + teeth / d)
        maps.append(s1 if tension else s2)
    age = np.concatenate(ages)
    maps_all = np.concatenate(maps)  # (N, R, Z)
    pick = np.max if tension else np.min
    values = pick(maps_all.reshape(len(age), -1), axis=1)
    order = np.argsort(age)
    flat = (np.argmax if tension else np.argmin)(maps_all)
    n, r, z = np.unravel_index(flat, maps_all.shape)
    return FilletHistory(
        side=field.side, tension=tension, radius=field.radius, z=field.z, age=age[order], value=values[order],
        extreme=float(maps_all[n, r, z]), at_radius=float(field.radius[r]), at_z=float(field.z[z]),
        at_age=float(age[n]), envelope=pick(maps_all, axis=0),
    )
