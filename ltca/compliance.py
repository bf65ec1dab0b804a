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


def linear_weights(grid: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(n, len(grid)) weights of piecewise-linear interpolation; x is clamped to the grid."""
    x = np.clip(np.asarray(x, dtype=float), grid[0], grid[-1])
    weights = np.zeros((x.size, grid.size))
    if grid.size == 1:
        weights[:, 0] = 1.0
        return weights
    j = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2)
    t = (x - grid[j]) / (grid[j + 1] - grid[j])
    rows = np.arange(x.size)
    weights[rows, j] = 1.0 - t
    weights[rows, j + 1] = t
    return weights


def grid_weights(comp: GridCompliance, roll: np.ndarray, z: np.ndarray) -> np.ndarray:
    """(n, nr*nz) bilinear weights of points (roll rad, z m) on the grid of ``comp``."""
    wr = linear_weights(comp.roll_angles, roll)
    wz = linear_weights(comp.axial, z)
    return (wr[:, :, None] * wz[:, None, :]).reshape(roll.size, -1)


def body_matrix(comp: GridCompliance, roll: np.ndarray, z: np.ndarray, tooth: np.ndarray) -> np.ndarray:
    """(n, n) m/N: compliance of one body between points on the given teeth, symmetrized.

    roll : (n,) rad; z : (n,) m; tooth : (n,) int tooth offset of each point
    The FE matrix is symmetric only to discretization error (reciprocity): the mean of it
    and its transpose is used, which keeps the contact problem convex.
    """
    weights = grid_weights(comp, roll, z)
    by_offset = {int(o): k for k, o in enumerate(np.asarray(comp.offsets))}
    out = np.zeros((roll.size, roll.size))
    teeth = np.unique(tooth)
    for a in teeth:
        ia = np.flatnonzero(tooth == a)
        for b in teeth:
            k = by_offset.get(int(a - b))
            if k is None:
                continue
            ib = np.flatnonzero(tooth == b)
            out[np.ix_(ia, ib)] = weights[ia] @ comp.matrix[k] @ weights[ib].T
    return 0.5 * (out + out.T)
