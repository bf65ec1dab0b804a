"""The FE stage's compliance record and the mirror map of grid data (import-light: the stages
after fem read these records from the cache without loading the mesher or the solver).

The mirror is the gear turned by pi about tooth 0's centre line (x -> -x, z -> -z in the
tooth's frame): a rotation, so the helix hand is kept, and the coast flank becomes the drive
flank of the gear with drive and coast data swapped (:mod:`asymgear.ltca.flanks`). On grid data it is
tooth offsets k -> -k and axial grid index iz -> nz - 1 - iz.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import ClassVar, TypeVar

import numpy as np

#: The flanks that get a load grid (one record each); their loads are solved in this order, drive columns first.
FLANKS = ("drive", "coast")


R = TypeVar("R", bound="ArrayRecord")


class ArrayRecord:
    """Mixin for a record dataclass of str and array fields: to and from the plain arrays the
    cache stores (str fields as 0-d string arrays). ``DTYPES`` names each array field's dtype."""

    DTYPES: ClassVar[dict[str, type]] = {}

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Plain arrays, field by field."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}  # type: ignore[arg-type]
        return {name: np.str_(v) if isinstance(v, str) else v for name, v in values.items()}

    @classmethod
    def from_arrays(cls: type[R], d: dict[str, np.ndarray]) -> R:
        """Inverse of :meth:`to_arrays`."""
        dtypes = cls.DTYPES  # type: ignore[attr-defined]
        return cls(**{f.name: np.asarray(d[f.name], dtype=dtypes[f.name]) if f.name in dtypes else str(d[f.name])
                      for f in fields(cls)})  # type: ignore[arg-type]

def mirror_order(axial: np.ndarray, n_points: int) -> np.ndarray:
    """Grid point order seen in the mirror: point (ir, iz) becomes (ir, nz - 1 - iz), i.e.
    z -> -z, on an axial grid symmetric about z = 0 (checked; point i = ir nz + iz of
    ``n_points``, axial positions in m). Its own inverse."""
    axial = np.asarray(axial, dtype=float)
    if not np.allclose(axial, -axial[::-1], rtol=0.0, atol=1e-12 * max(float(np.ptp(axial)), 1e-300)):
        raise ValueError("mirror_order: the axial grid is not symmetric about z = 0")
    return np.arange(n_points).reshape(-1, axial.size)[:, ::-1].ravel()


def mirror_grid(axial: np.ndarray, offsets: np.ndarray, matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(offsets, matrix) of a grid compliance seen from the gear turned by pi about tooth 0's
    centre line (:meth:`Compliance.mirrored`): offsets k -> -k (ascending again) and the axial
    grid index iz -> nz - 1 - iz of every point (point i = ir nz + iz), which is z -> -z on
    an axial grid symmetric about z = 0 (checked)."""
    offsets = np.asarray(offsets)
    order = mirror_order(axial, matrix.shape[1])
    flip = np.argsort(-offsets)
    return -offsets[flip], matrix[flip][:, order][:, :, order]


@dataclass(frozen=True)
class Compliance(ArrayRecord):
    """FE far-field compliance of one gear body on the grid of one flank (docs/CONTRACTS.md).

    gear : "pinion" or "gear"
    flank : "drive" or "coast"; the record is in the gear's own frame (tooth offsets
        counter-clockwise about +z, z as in the gear frame) whichever the flank
    radii : (nr,) m; roll_angles : (nr,) rad (sqrt(r^2 - r_b^2) / r_b, that flank's base radius)
    axial : (nz,) m in [-b/2, b/2]
    offsets : (no,) int tooth offsets
    matrix : (no, np, np) m/N, np = nr nz, point i = ir nz + iz; matrix[k, i, j] = inward
        normal displacement at point i of tooth offsets[k] per newton inward at point j of
        tooth 0, far field only
    """

    gear: str
    flank: str
    radii: np.ndarray
    roll_angles: np.ndarray
    axial: np.ndarray
    offsets: np.ndarray
    matrix: np.ndarray

    DTYPES = {"radii": float, "roll_angles": float, "axial": float, "offsets": int, "matrix": float}

    def mirrored(self) -> "Compliance":
        """The same compliance seen after turning the gear by pi about its tooth 0's centre
        line (x -> -x, z -> -z: a rotation, so the helix hand is kept). The coast flank
        becomes the drive flank of the gear with drive and coast data swapped (and the drive
        flank that gear's coast flank): tooth offsets k -> -k, axial positions z -> -z.
        The grid's axial positions are symmetric (equal tiles over [-b/2, b/2]), so only the
        point order and the offsets change."""
        offsets, matrix = mirror_grid(self.axial, self.offsets, self.matrix)
        return replace(self, flank="coast" if self.flank == "drive" else "drive", offsets=offsets, matrix=matrix)

    def diagonal(self) -> np.ndarray:
        """(nr, nz) m/N: point compliance of tooth 0 (matrix[offset 0] diagonal)."""
        k0 = int(np.flatnonzero(self.offsets == 0)[0])
        return np.diag(self.matrix[k0]).reshape(len(self.radii), len(self.axial))

    def point_compliance(self, radius: float, axial: float = 0.0) -> float:
        """Diagonal compliance interpolated (bilinear in roll radius and z) at a flank point, m/N."""
        d = self.diagonal()
        along_z = np.array([np.interp(axial, self.axial, row) for row in d])
        return float(np.interp(radius, self.radii, along_z))
