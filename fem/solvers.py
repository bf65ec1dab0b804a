"""Sparse direct solvers for symmetric positive definite systems, as pluggable backends.

A backend is ``factorize(K) -> Factor``; ``Factor.solve(B)`` takes a dense (n,) or (n, m)
right-hand side and returns the solution of the same shape (factorize once, solve every
load as block right-hand sides); ``Factor.release()`` frees the factor's memory.

- ``"superlu"``: SciPy's SuperLU (always available), symmetric minimum-degree ordering;
- ``"pardiso"``: Intel MKL PARDISO through ``pypardiso`` (SPD mode, upper triangle), where
  it is installed; several times faster on 3D quadratic models.

``"auto"`` picks PARDISO when it imports, else SuperLU.
"""

from __future__ import annotations

import importlib.util
from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from fem.options import SOLVER_CHOICES




class SingularMatrixError(RuntimeError):
    """The factorization met a zero pivot: the system has no unique solution."""


@dataclass(frozen=True)
class Factor:
    """A factorized matrix: ``solve(rhs (n,) or (n, m)) -> same shape``; ``release()``."""

    solve: Callable[[np.ndarray], np.ndarray]
    release: Callable[[], None]


Backend = Callable[[sp.spmatrix], Factor]


def superlu(matrix: sp.spmatrix) -> Factor:
    """Factorize an SPD ``matrix`` with SuperLU."""
    try:
        lu = spla.splu(sp.csc_matrix(matrix), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
    except RuntimeError as exc:  # "Factor is exactly singular"
        raise SingularMatrixError(str(exc)) from None
    return Factor(solve=lu.solve, release=lambda: None)


def pardiso(matrix: sp.spmatrix) -> Factor:
    """Factorize an SPD ``matrix`` with MKL PARDISO (mtype 2, METIS ordering)."""
    import pypardiso

    upper = sp.triu(matrix, format="csr")
    solver = pypardiso.PyPardisoSolver(mtype=2)
    try:
        solver.factorize(upper)
    except pypardiso.pardiso_wrapper.PyPardisoError as exc:
        raise SingularMatrixError(str(exc)) from None

    def solve(rhs: np.ndarray) -> np.ndarray:
        # column-major right-hand sides: MKL's block solve is about 3x faster on them
        return solver.solve(upper, np.asfortranarray(rhs, dtype=float))

    return Factor(solve=solve, release=lambda: solver.free_memory(everything=True))


def pardiso_available() -> bool:
    """Whether ``pypardiso`` (and so MKL) imports here."""
    if importlib.util.find_spec("pypardiso") is None:
        return False
    try:
        import pypardiso  # noqa: F401
    except (ImportError, OSError):
        return False
    return True


def backend(name: str) -> tuple[str, Backend]:
    """(resolved name, factorize function) for ``name`` in :data:`SOLVER_CHOICES`.

    Raises ValueError for an unknown name or when ``"pardiso"`` is asked for but missing.
    """
    if name not in SOLVER_CHOICES:
        raise ValueError(f"must be one of {', '.join(SOLVER_CHOICES)}, got {name!r}")
    if name == "auto":
        name = "pardiso" if pardiso_available() else "superlu"
    if name == "pardiso" and not pardiso_available():
        raise ValueError("pypardiso is not installed here (pip install pypardiso), use superlu")
    return name, {"pardiso": pardiso, "superlu": superlu}[name]
