"""Static solution with fixed dofs: check the support, condense, factorize once, solve blocks."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from asymgear.fem.elasticity import rigid_body_modes, upper_free
from asymgear.fem.memory import release_free_heap
from asymgear.fem.solvers import SingularMatrixError, backend
from asymgear.geometry.errors import InputError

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


def condense(stiffness: sp.spmatrix, fixed: np.ndarray, points: np.ndarray) -> tuple[sp.csr_matrix, np.ndarray]:
    """(upper, free): the upper triangle of the stiffness of the free dofs (U = 0 on
    ``fixed``, :func:`asymgear.fem.elasticity.upper_free`) and the (N,) bool mask of the free dofs,
    after :func:`check_support`. The caller may drop ``stiffness`` before factorizing."""
    check_support(points, fixed)
    free = np.ones(stiffness.shape[0], dtype=bool)
    free[fixed] = False
    return upper_free(stiffness, free), free


class FixedFactor:
    """The factorized stiffness of the free dofs (U = 0 on the fixed ones).

    upper, free : from :func:`condense`; solver : backend name (:func:`asymgear.fem.solvers.backend`)
    precision : "double" or "single" (PARDISO only, :mod:`asymgear.fem.pardiso`)
    factor_s : wall seconds of the ordering and factorization
    :meth:`solve` takes loads on all N dofs and returns displacements on all N dofs;
    :meth:`release` frees the factor.
    """

    def __init__(self, upper: sp.csr_matrix, free: np.ndarray, solver: str = "auto", precision: str = "double") -> None:
        self.solver, factorize = backend(solver, precision)
        self.n = len(free)
        self.free = np.flatnonzero(free)
        t0 = time.perf_counter()
        release_free_heap()  # the assembly's temporaries, before the factor's peak
        try:
            self._factor = factorize(upper)
        except SingularMatrixError as exc:
            raise InputError("fem.support", f"the stiffness matrix is singular ({exc}); check the support") from None
        self.factor_s = time.perf_counter() - t0

    def solve(self, loads: np.ndarray | sp.spmatrix) -> np.ndarray:
        """(N, m) m: displacements under the loads (N, m) N (dense or sparse; entries at fixed
        dofs are reactions and are ignored)."""
        rhs = loads[self.free]
        rhs = rhs.toarray() if sp.issparse(rhs) else np.asarray(rhs, dtype=float)
        u_free = self._factor.solve(rhs)
        del rhs
        if not np.all(np.isfinite(u_free)):
            raise InputError("fem.support", "the solution is not finite; the body is not supported")
        u = np.zeros((self.n,) + u_free.shape[1:])
        u[self.free] = u_free
        return u

    def release(self) -> None:
        """Free the factor's memory."""
        self._factor.release()


def solve_fixed(
    stiffness: sp.spmatrix,
    loads: np.ndarray,
    fixed: np.ndarray,
    points: np.ndarray,
    solver: str = "auto",
) -> BlockSolution:
    """Solve K U = F with U = 0 on ``fixed``, for every column of ``loads`` at once
    (:class:`FixedFactor`, then one block solve, then the factor is released).

    stiffness : (N, N) sparse SPD once constrained, N/m
    loads : (N, m) float, N (the entries at fixed dofs are reactions and are ignored)
    fixed : (k,) int, fixed dofs
    points : (N / 3, 3) float, m, node of each dof triple (for the support check)
    solver : "auto", "pardiso" or "superlu"
    """
    factor = FixedFactor(*condense(stiffness, fixed, points), solver)
    t1 = time.perf_counter()
    try:
        u = factor.solve(loads)
    finally:
        factor.release()
    return BlockSolution(displacement=u, solver=factor.solver, factor_s=factor.factor_s, solve_s=time.perf_counter() - t1)
