"""Intel MKL PARDISO through ctypes, for symmetric positive definite matrices.

Direct control of ``iparm`` is what a wrapper such as pypardiso does not give: its default
table asks for up to two steps of iterative refinement per solve, each a residual and one
more block solve, which made the 144-load block solve cost as much as the factorization.
A Cholesky factorization of an SPD matrix has no perturbed pivots, so refinement adds
nothing here: it is off (``iparm[7] = 0``). The matrix is passed once, zero-based
(``iparm[34] = 1``), and never copied or hashed again.

Threads: every call runs on ``threads`` OpenMP threads (MKL's thread-local setting, restored
after the call), so the caller decides (:func:`asymgear.fem.threads.fe_threads`).

Precision: ``"double"`` factorizes in float64. ``"single"`` (``iparm[27] = 1``) factorizes
and solves in float32: half the factor's memory and about two thirds of its time. Its bare
solution carries the float32 factor's error, cond(K) times 6e-8: 0.6 % of the bending
compliance of a slender cantilever, 8e-4 of the far-field diagonal of a gear body. So each
single-precision solve is followed by :data:`REFINEMENT_STEPS` steps of iterative
refinement with the residual in double precision (``x += K^-1 (b - K x)``, the matrix kept
in float64 for it), which squares that relative error; they cost a residual product and
one more float32 solve each, about the time the float32 factor saved (docs/fem.md).

The library is the ``mkl_rt`` that the ``mkl`` wheel installs into the environment.
"""

from __future__ import annotations

import ctypes
import glob
import sys
from ctypes.util import find_library
from contextlib import contextmanager
from functools import lru_cache
from typing import Iterator

import numpy as np
import scipy.sparse as sp

#: Matrix type: real symmetric positive definite.
MTYPE_SPD = 2
#: iparm (0-based index: value) that differ from MKL's defaults for mtype 2.
IPARM = {
    0: 1,  # use the values below, not the defaults
    1: 2,  # METIS nested-dissection ordering
    7: 0,  # no iterative refinement (exact Cholesky, no perturbed pivots)
    9: 8,  # pivot perturbation 1e-8 (not used by a Cholesky of an SPD matrix)
    17: -1,  # report the factor's non-zeros in iparm[17]
    34: 1,  # zero-based ia, ja
}
#: Factor precisions (:data:`asymgear.fem.options.PRECISION_CHOICES`) -> (iparm[27], numpy dtype
#: of the matrix, right-hand sides and solutions).
PRECISIONS: dict[str, tuple[int, type]] = {"double": (0, np.float64), "single": (1, np.float32)}
#: Double-precision refinement steps after each single-precision solve.
REFINEMENT_STEPS = 1


class PardisoError(RuntimeError):
    """PARDISO returned an error code (e.g. -4: zero pivot, the matrix is not positive definite)."""


@lru_cache(maxsize=1)
def library() -> ctypes.CDLL:
    """The loaded ``mkl_rt`` (raises OSError when it is not installed)."""
    names = [find_library("mkl_rt")] + sorted(glob.glob(f"{sys.prefix}/lib/libmkl_rt.so*"), key=len)
    for name in filter(None, names):
        try:
            lib = ctypes.CDLL(name)
        except OSError:
            continue
        lib.pardiso.restype = None
        lib.MKL_Set_Num_Threads_Local.restype = ctypes.c_int
        return lib
    raise OSError("MKL (libmkl_rt) not found: pip install mkl")


def available() -> bool:
    """Whether MKL PARDISO loads here."""
    try:
        library()
    except OSError:
        return False
    return True


@contextmanager
def mkl_threads(lib: ctypes.CDLL, threads: int) -> Iterator[None]:
    """MKL calls of this thread run on ``threads`` threads inside the block."""
    previous = lib.MKL_Set_Num_Threads_Local(ctypes.c_int(max(1, threads)))
    try:
        yield
    finally:
        lib.MKL_Set_Num_Threads_Local(ctypes.c_int(previous))


class Pardiso:
    """The Cholesky factor of an SPD matrix given by its upper triangle.

    upper : (n, n) CSR, upper triangle with the diagonal, sorted column indices
    threads : OpenMP threads of every phase; precision : a key of :data:`PRECISIONS`
    Phases: :meth:`analyse` (ordering, symbolic), :meth:`factorize` (numeric),
    :meth:`solve` (any number of right-hand sides), :meth:`release`.
    """

    def __init__(self, upper: sp.csr_matrix, threads: int = 1, precision: str = "double") -> None:
        if precision not in PRECISIONS:
            raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")
        self._lib = library()
        self.n = upper.shape[0]
        self.threads = threads
        single, self.dtype = PRECISIONS[precision]
        self._data = np.ascontiguousarray(upper.data, dtype=self.dtype)
        # the float64 matrix for the residuals of the single-precision refinement
        self._upper = sp.csr_matrix(upper, dtype=np.float64) if single else None
        self._ia = np.ascontiguousarray(upper.indptr, dtype=np.int32)
        self._ja = np.ascontiguousarray(upper.indices, dtype=np.int32)
        self._pt = np.zeros(64, dtype=np.int64)
        self.iparm = np.zeros(64, dtype=np.int32)
        for k, v in IPARM.items():
            self.iparm[k] = v
        self.iparm[27] = single
        self._live = False

    def _call(self, phase: int, rhs: np.ndarray | None = None, out: np.ndarray | None = None) -> None:
        nrhs = 1 if rhs is None else (1 if rhs.ndim == 1 else rhs.shape[1])
        dummy = np.zeros(1, dtype=self.dtype)
        b = dummy if rhs is None else rhs
        x = dummy if out is None else out
        error = ctypes.c_int32(0)
        i32 = ctypes.POINTER(ctypes.c_int32)
        real = ctypes.c_void_p  # float64 or float32 arrays, as iparm[27] says
        with mkl_threads(self._lib, self.threads):
            self._lib.pardiso(
                self._pt.ctypes.data_as(ctypes.POINTER(ctypes.c_int64)),
                ctypes.byref(ctypes.c_int32(1)), ctypes.byref(ctypes.c_int32(1)),
                ctypes.byref(ctypes.c_int32(MTYPE_SPD)), ctypes.byref(ctypes.c_int32(phase)),
                ctypes.byref(ctypes.c_int32(self.n)), self._data.ctypes.data_as(real),
                self._ia.ctypes.data_as(i32), self._ja.ctypes.data_as(i32), None,
                ctypes.byref(ctypes.c_int32(nrhs)), self.iparm.ctypes.data_as(i32),
                ctypes.byref(ctypes.c_int32(0)), b.ctypes.data_as(real), x.ctypes.data_as(real),
                ctypes.byref(error),
            )
        if error.value != 0:
            raise PardisoError(f"PARDISO phase {phase} failed with error {error.value}")

    def analyse(self) -> None:
        """Ordering and symbolic factorization (phase 11)."""
        self._live = True
        self._call(11)

    def factorize(self) -> None:
        """Numeric Cholesky factorization (phase 22)."""
        self._call(22)

    @property
    def factor_nonzeros(self) -> int:
        """Non-zeros of the factor (after :meth:`analyse`)."""
        return int(self.iparm[17])

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """K^-1 rhs for rhs (n,) or (n, m) (phase 33; column-major blocks)."""
        x = self._solve(rhs)
        if self._upper is None:
            return x
        for _ in range(REFINEMENT_STEPS):
            x += self._solve(rhs - self._product(x))
        return x

    def _solve(self, rhs: np.ndarray) -> np.ndarray:
        """One phase-33 solve in the factor's precision, float64 out."""
        b = np.asfortranarray(rhs, dtype=self.dtype)
        x = np.zeros_like(b, order="F")
        self._call(33, b, x)
        del b
        return x.astype(np.float64, copy=False)

    def _product(self, x: np.ndarray) -> np.ndarray:
        """K x in float64 from the upper triangle U: U x + U^T x - diag(U) x."""
        u = self._upper
        assert u is not None
        diagonal = u.diagonal()
        return u @ x + u.T @ x - (diagonal[:, None] * x if x.ndim == 2 else diagonal * x)

    def release(self) -> None:
        """Free the factor (phase -1); the object cannot solve afterwards."""
        if self._live:
            self._call(-1)
            self._live = False
