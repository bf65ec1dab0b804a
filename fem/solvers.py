"""Sparse direct solvers for symmetric positive definite systems, as pluggable backends.

A backend is ``factorize(upper) -> Factor`` (``upper``: the upper triangle of K with its
diagonal, CSR); ``Factor.solve(B)`` takes a dense (n,) or (n, m)
right-hand side and returns the solution of the same shape (factorize once, solve every
load as block right-hand sides); ``Factor.release()`` frees the factor's memory.

- ``"superlu"``: SciPy's SuperLU (always available), symmetric minimum-degree ordering;
- ``"pardiso"``: Intel MKL PARDISO (:mod:`asymgear.fem.pardiso`, Cholesky), where MKL is
  installed; several times faster on 3D quadratic models.

``"auto"`` picks PARDISO when it imports, else SuperLU.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from asymgear.fem.options import SOLVER_CHOICES
from asymgear.fem.pardiso import PRECISIONS, Pardiso, PardisoError, available
from asymgear.fem.threads import fe_threads


class SingularMatrixError(RuntimeError):
    """The factorization met a zero pivot: the system has no unique solution."""


@dataclass(frozen=True)
class Factor:
    """A factorized matrix: ``solve(rhs (n,) or (n, m)) -> same shape``; ``release()``."""

    solve: Callable[[np.ndarray], np.ndarray]
    release: Callable[[], None]


Backend = Callable[[sp.spmatrix], Factor]


def superlu(upper: sp.spmatrix) -> Factor:
    """Factorize the SPD matrix whose upper triangle is ``upper`` with SuperLU."""
    full = sp.csc_matrix(upper + sp.triu(upper, k=1, format="csr").T)
    try:
        lu = spla.splu(full, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except RuntimeError as exc:  # "Factor is exactly singular"
        raise SingularMatrixError(str(exc)) from None
    return Factor(solve=lu.solve, release=lambda: None)


def pardiso(upper: sp.spmatrix, precision: str = "double") -> Factor:
    """Factorize the SPD matrix whose upper triangle is ``upper`` with MKL PARDISO
    (:mod:`asymgear.fem.pardiso`: Cholesky, METIS ordering, no iterative refinement) on
    :func:`asymgear.fem.threads.fe_threads` threads, in ``precision``."""
    solver = Pardiso(sp.csr_matrix(upper), threads=fe_threads(), precision=precision)
    try:
        solver.analyse()
        solver.factorize()
    except PardisoError as exc:
        solver.release()
        raise SingularMatrixError(str(exc)) from None
    return Factor(solve=solver.solve, release=solver.release)


def pardiso_available() -> bool:
    """Whether MKL PARDISO loads here."""
    return available()


def backend(name: str, precision: str = "double") -> tuple[str, Backend]:
    """(resolved name, factorize function) for ``name`` in :data:`SOLVER_CHOICES` and a
    factor ``precision`` in :data:`asymgear.fem.pardiso.PRECISIONS` (SuperLU: double only).

    Raises ValueError for an unknown name or precision, when ``"pardiso"`` is asked for but
    missing, or for a single-precision SuperLU.
    """
    if name not in SOLVER_CHOICES:
        raise ValueError(f"must be one of {', '.join(SOLVER_CHOICES)}, got {name!r}")
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")
    if name == "auto":
        name = "pardiso" if pardiso_available() else "superlu"
    if name == "pardiso" and not pardiso_available():
        raise ValueError("MKL is not installed here (pip install mkl), use superlu")
    if name == "superlu":
        if precision != "double":
            raise ValueError("SuperLU factorizes in double precision only")
        return name, superlu
    return name, lambda upper: pardiso(upper, precision)
