"""Static solution with fixed dofs: condense, check the support, factorize once, block-solve."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from fem.elasticity import rigid_body_modes, upper_free
from fem.solvers import SingularMatrixError, backend
from geometry.errors import InputError

#: Smallest singular value (relative) of the rigid-body modes on the fixed dofs that
#: still counts as a support: below it some rigid motion is left free.
SUPPORT_RANK_TOL = 1e-8


@dataclass(frozen=True)
class BlockSolution:
    """Displacements for a block of loads.

    displacement : (N, m) float, m, one column per load column
    solver : backend name that ran
    factor_s, solve_s : wall seconds of factorization and of the block solve
    """

    displacement: np.ndarray
    solver: str
    factor_s: float
    solve_s: float


def check_support(points: np.ndarray, fixed: np.ndarray, field: str = "fem.support") -> None:
    """Raise InputError unless the fixed dofs suppress all six rigid-body motions.

    points : (n, 3) float, m, the node of each dof triple (dof 3 p + i)
    fixed : (k,) int, fixed dof indices
    """
    if len(fixed) < 6:
        raise InputError(field, f"the body is not supported: {len(fixed)} fixed dofs cannot stop its rigid-body motion")
    centred = points - points.mean(axis=0)
    scale = np.sqrt((centred**2).sum(axis=1).mean()) or 1.0
    modes = rigid_body_modes(centred)
    modes[:, 3:] /= scale
    s = np.linalg.svd(modes[fixed], compute_uv=False)
    if s[-1] < SUPPORT_RANK_TOL * s[0]:
        free = int(np.sum(s < SUPPORT_RANK_TOL * s[0]))
        raise InputError(field, f"the body is not supported: {free} rigid-body motion(s) left free by the fixed dofs")


def solve_fixed(
    stiffness: sp.spmatrix,
    loads: np.ndarray,
    fixed: np.ndarray,
    points: np.ndarray,
    solver: str = "auto",
) -> BlockSolution:
    """Solve K U = F with U = 0 on ``fixed``, for every column of ``loads`` at once.

    stiffness : (N, N) sparse SPD once constrained, N/m, N = 3 n (read in 3 x 3 blocks)
    loads : (N, m) float, N (the entries at fixed dofs are reactions and are ignored)
    fixed : (k,) int, fixed dofs
    points : (N / 3, 3) float, m, node of each dof triple (for the support check)
    solver : "auto", "pardiso" or "superlu"
    """
    check_support(points, fixed)
    name, factorize = backend(solver)
    is_free = np.ones(stiffness.shape[0], dtype=bool)
    is_free[fixed] = False
    free = np.flatnonzero(is_free)
    t0 = time.perf_counter()
    k = upper_free(stiffness, is_free)
    try:
        factor = factorize(k)
    except SingularMatrixError as exc:
        raise InputError("fem.support", f"the stiffness matrix is singular ({exc}); check the support") from None
    t1 = time.perf_counter()
    del k
    u_free = factor.solve(np.asarray(loads, dtype=float)[free])
    t2 = time.perf_counter()
    factor.release()
    if not np.all(np.isfinite(u_free)):
        raise InputError("fem.support", "the solution is not finite; the body is not supported")
    u = np.zeros((stiffness.shape[0],) + np.shape(loads)[1:])
    u[free] = u_free
    return BlockSolution(displacement=u, solver=name, factor_s=t1 - t0, solve_s=t2 - t1)
