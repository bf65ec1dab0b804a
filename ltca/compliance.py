"""FE tooth compliance on the contact points: bilinear interpolation of a grid compliance.

A grid compliance (``fem.Compliance`` or anything with the same attributes) gives, for a
grid of points on the drive flank (roll angle x axial position, point i = ir * nz + iz),
``matrix[k, i, j]`` (m/N): the inward normal displacement of grid point i on tooth
``offsets[k]`` under a unit inward normal force at grid point j on tooth 0. Teeth are
identical, so a force on tooth m displaces tooth n as tooth (n - m) does under a force on
tooth 0; offsets outside the grid are uncoupled.

Tooth numbering of a pair: in the pinion frame tooth offsets count counter-clockwise; the
driving pinion turns clockwise (its drive flank, on +x of a tooth on +y, leads), so the
tooth of pair k (k periods older than pair 0) is pinion tooth -k. The driven gear turns
counter-clockwise in its own frame: the tooth of pair k is gear tooth +k.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

#: Tooth of pair k on each body is ``TOOTH_DIRECTION[body] * k``.
TOOTH_DIRECTION = {"pinion": -1, "gear": 1}


class GridCompliance(Protocol):
    """What ltca reads from an FE compliance (``fem.Compliance`` satisfies it).

    roll_angles : (nr,) rad, increasing
    axial : (nz,) m, increasing
    offsets : (no,) int
    matrix : (no, nr*nz, nr*nz) m/N
    """

    roll_angles: np.ndarray
    axial: np.ndarray
    offsets: np.ndarray
    matrix: np.ndarray


def linear_stencil(grid: np.ndarray, x: np.ndarray, extend: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Piecewise-linear interpolation on ``grid`` (x clamped to it, except where ``extend``).

    extend : (n,) bool, points extrapolated linearly from the end interval instead (a tip
        edge lies half a tile beyond the last grid point, which sits at a tile centre)
    returns : (index (n, 2) int, weight (n, 2) float) of the two grid nodes of each x
    """
    x = np.asarray(x, dtype=float)
    clamped = np.clip(x, grid[0], grid[-1])
    x = clamped if extend is None else np.where(extend, x, clamped)
    if grid.size == 1:
        return np.zeros((x.size, 2), int), np.column_stack([np.ones(x.size), np.zeros(x.size)])
    j = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2)
    t = (x - grid[j]) / (grid[j + 1] - grid[j])
    return np.column_stack([j, j + 1]), np.column_stack([1.0 - t, t])


def grid_stencil(comp: GridCompliance, roll: np.ndarray, z: np.ndarray, tip: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Bilinear stencil of points (roll rad, z m): (index (n, 4) into the nr*nz grid, weight (n, 4)).

    tip : (n,) bool, points at the tip edge: extrapolated in roll beyond the grid
    """
    ir, wr = linear_stencil(comp.roll_angles, roll, tip)
    iz, wz = linear_stencil(comp.axial, z)
    nz = comp.axial.size
    index = (ir[:, :, None] * nz + iz[:, None, :]).reshape(-1, 4)
    return index, (wr[:, :, None] * wz[:, None, :]).reshape(-1, 4)


def body_matrix(comp: GridCompliance, roll: np.ndarray, z: np.ndarray, tooth: np.ndarray, tip: np.ndarray | None = None) -> np.ndarray:
    """(n, n) m/N: compliance of one body between points on the given teeth, symmetrized.

    roll : (n,) rad; z : (n,) m; tooth : (n,) int tooth offset of each point
    tip : (n,) bool, points on the tip edge (extrapolated to it, :func:`linear_stencil`); the
        extrapolated matrix W M W' stays positive semi-definite
    The FE matrix is symmetric only to discretization error (reciprocity): the mean of it
    and its transpose is used, which keeps the contact problem convex.
    """
    index, weight = grid_stencil(comp, roll, z, tip)
    by_offset = {int(o): k for k, o in enumerate(np.asarray(comp.offsets))}
    offset = tooth[:, None] - tooth[None, :]
    out = np.zeros((roll.size, roll.size))
    for o in np.unique(offset):
        k = by_offset.get(int(o))
        if k is None:
            continue
        rows, cols = np.nonzero(offset == o)
        m = comp.matrix[k]
        for a in range(4):
            for b in range(4):
                out[rows, cols] += weight[rows, a] * weight[cols, b] * m[index[rows, a], index[cols, b]]
    return 0.5 * (out + out.T)
