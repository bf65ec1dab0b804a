"""An analytic grid compliance standing in for the FE one in tests and benchmarks.

Not a tooth model: a point force at (roll u_j, z_j) on tooth 0 displaces (u_i, z_i) on
tooth n by

    c_n * exp(-|z_i - z_j| / lambda) * (1 + tip_growth * u_i * u_j) / (2 lambda k),

times ``(1 + tilt 2 z_i / b)(1 + tilt 2 z_j / b)`` (a tooth softer towards one face end, which
makes the kernel change under the mirror z -> -z of ltca.flanks),
u the roll angle normalized to [0, 1] over the grid, c_0 = 1, c_(+-1) = neighbour. A line
load q on tooth 0, far from the face ends and at u = 0, deflects it by q / k: ``k`` is the
stiffness per unit length of line (N/m per m). The kernel is positive definite (product of
positive definite kernels; neighbour <= 1/2 keeps the tooth sequence so).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from asymgear.fem.record import mirror_grid
from asymgear.geometry.errors import InputError


@dataclass(frozen=True)
class SyntheticCompliance:
    """Same attributes as fem.Compliance (see ltca.compliance.GridCompliance), with its flank
    label and its :meth:`mirrored` view (ltca.flanks)."""

    roll_angles: np.ndarray
    axial: np.ndarray
    offsets: np.ndarray
    matrix: np.ndarray
    flank: str = "drive"

    def mirrored(self) -> "SyntheticCompliance":
        """As :meth:`asymgear.fem.Compliance.mirrored`: offsets and z reversed, the other flank's label."""
        offsets, matrix = mirror_grid(self.axial, self.offsets, self.matrix)
        return replace(self, offsets=offsets, matrix=matrix, flank="coast" if self.flank == "drive" else "drive")


def exponential_compliance(
    roll_angles: np.ndarray, face_width: float, axial_points: int, stiffness_per_length: float,
    decay_length: float, tip_growth: float = 0.0, neighbour: float = 0.0, tilt: float = 0.0,
) -> SyntheticCompliance:
    """The grid compliance of the module docstring.

    roll_angles : (nr,) rad, increasing; face_width : m; axial_points : nz grid points
    stiffness_per_length : k, Pa (N/m per m); decay_length : lambda, m
    tip_growth : >= 0; neighbour : coupling to teeth +-1, in [0, 1/2] (0: none)
    tilt : in (-1, 1), linear growth of the compliance across the face (0: none)
    """
    if not 0.0 <= neighbour <= 0.5 or tip_growth < 0.0 or not -1.0 < tilt < 1.0:
        raise InputError("synthetic", "need 0 <= neighbour <= 1/2, tip_growth >= 0 and -1 < tilt < 1")
    roll = np.asarray(roll_angles, dtype=float)
    axial = np.linspace(-0.5 * face_width, 0.5 * face_width, axial_points)
    u = (roll - roll[0]) / (roll[-1] - roll[0])
    uu = np.repeat(u, axial.size)
    zz = np.tile(axial, roll.size)
    base = np.exp(-np.abs(zz[:, None] - zz[None, :]) / decay_length) * (1.0 + tip_growth * uu[:, None] * uu[None, :])
    base /= 2.0 * decay_length * stiffness_per_length
    lean = 1.0 + tilt * 2.0 * zz / face_width
    base *= lean[:, None] * lean[None, :]
    if neighbour == 0.0:
        return SyntheticCompliance(roll, axial, np.array([0]), base[None])
    return SyntheticCompliance(roll, axial, np.array([-1, 0, 1]), np.stack([neighbour * base, base, neighbour * base]))


def pair_compliances(
    plane: Any, flank: str = "drive", roll_points: int = 9, axial_points: int = 31, tilt: float = 0.0
) -> tuple[SyntheticCompliance, SyntheticCompliance]:
    """(pinion, gear) synthetic compliances over a plane of action's zone (k = 2.8e10 Pa,
    lambda = 2 mm, tip growth 2, neighbour 0.2, ``tilt``), standing in for the FE of a
    symmetric pair: for ``flank = "coast"`` the drive flank's seen in the mirror (ltca.flanks),
    which is what a symmetric tooth's coast flank is.

    plane : ltca.plane.PlaneOfAction of the pair
    """
    rolls = [(plane.start / plane.pinion_base_radius, plane.end / plane.pinion_base_radius),
             (float(plane.gear_roll(plane.end)), float(plane.gear_roll(plane.start)))]
    drive = tuple(
        exponential_compliance(np.linspace(lo, hi, roll_points), plane.face_width, axial_points, 2.8e10, 2e-3, 2.0, 0.2, tilt)
        for lo, hi in rolls
    )
    return drive if flank == "drive" else (drive[0].mirrored(), drive[1].mirrored())  # type: ignore[return-value]
