"""Solver options: PARDISO threads and single precision against the double-precision path,
the thread count, the one-point dof basis."""

from __future__ import annotations

import os

import numpy as np
import pytest
from skfem import MeshHex

import asymgear.fem.pardiso as pardiso
from asymgear.fem.compliance import FemSettings
from asymgear.fem.elasticity import stiffness, vector_basis
from asymgear.fem.solvers import pardiso_available
from asymgear.fem.static import FixedFactor, condense
from asymgear.fem.halfspace import shape_pair_compliance
from asymgear.fem.threads import fe_threads, numba_threads
from asymgear.geometry.errors import InputError

E, NU = 200e9, 0.3


def _cantilever(n: int = 3):
    """Stiffness, fixed dofs, dof points and an end load of an n x n x 8 n hex beam (10 x 10 x 80 mm)."""
    mesh = MeshHex.init_tensor(np.linspace(0, 0.01, n + 1), np.linspace(0, 0.01, n + 1), np.linspace(0, 0.08, 8 * n + 1))
    basis = vector_basis(mesh, intorder=0)
    k = stiffness(mesh, E, NU)
    fixed = basis.get_dofs(mesh.facets_satisfying(lambda x: np.isclose(x[2], 0.0))).all()
    end = basis.get_dofs(mesh.facets_satisfying(lambda x: np.isclose(x[2], 0.08))).all()
    loads = np.zeros((basis.N, 3))
    for c in range(3):  # the end pulled along x, y, z
        loads[end[end % 3 == c], c] = 1.0
    return k, fixed, basis.doflocs[:, ::3].T, loads


def _solve(solver: str, precision: str = "double") -> np.ndarray:
    k, fixed, points, loads = _cantilever()
    factor = FixedFactor(*condense(k, fixed, points), solver, precision)
    try:
        return factor.solve(loads)
    finally:
        factor.release()


@pytest.mark.skipif(not pardiso_available(), reason="MKL not installed")
def test_single_precision_factor_with_refinement_agrees_with_double(monkeypatch: pytest.MonkeyPatch) -> None:
    k, fixed, points, loads = _cantilever()
    double = _solve("pardiso")
    work = np.sum(loads * double, axis=0)  # compliance: each load's work on its own solution

    def error(steps: int) -> float:
        monkeypatch.setattr(pardiso, "REFINEMENT_STEPS", steps)
        single = _solve("pardiso", "single")
        assert single.dtype == np.float64
        return float(np.abs(np.sum(loads * single, axis=0) / work - 1.0).max())

    # the bare float32 factor: cond(K) eps_32, 0.56 % on this slender beam's bending;
    # each double-precision refinement step squares it (measured 3.3e-5, then 1.9e-7)
    bare, once, twice = error(0), error(1), error(2)
    assert 1e-3 < bare < 2e-2
    assert once < 1e-4 and twice < 1e-6
    assert once < 0.05 * bare and twice < 0.05 * once


@pytest.mark.skipif(not pardiso_available(), reason="MKL not installed")
def test_pardiso_threads_give_the_same_solution(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MKL_NUM_THREADS", "1")
    one = _solve("pardiso")
    monkeypatch.delenv("MKL_NUM_THREADS")
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    many = _solve("pardiso")
    assert np.abs(many - one).max() <= 1e-10 * np.abs(one).max()  # summation order only
    assert np.abs(_solve("superlu") - one).max() <= 1e-9 * np.abs(one).max()


def test_thread_count_follows_affinity_and_caps(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("MKL_NUM_THREADS", raising=False)
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    cpus = len(os.sched_getaffinity(0))
    assert fe_threads() == cpus
    monkeypatch.setenv("OMP_NUM_THREADS", "1")  # as a Dask worker's environment
    assert fe_threads() == 1
    monkeypatch.setenv("MKL_NUM_THREADS", str(cpus + 5))  # never more than the CPUs
    assert fe_threads() == cpus


def test_single_precision_superlu_is_an_input_error() -> None:
    with pytest.raises(InputError, match="fem.precision"):
        FemSettings(solver="superlu", precision="single").check(40)
    with pytest.raises(InputError, match="fem.precision"):
        FemSettings(precision="half").check(40)


def test_dof_basis_has_one_point_and_the_same_dofs() -> None:
    mesh = MeshHex.init_tensor(*(np.linspace(0, 1, 3),) * 3)
    full, dofs = vector_basis(mesh), vector_basis(mesh, intorder=0)
    assert dofs.X.shape == (3, 1) and dofs.N == full.N
    assert np.array_equal(dofs.element_dofs, full.element_dofs)
    assert np.array_equal(dofs.doflocs, full.doflocs)


def test_near_field_sums_do_not_depend_on_the_thread_count() -> None:
    rng = np.random.default_rng(3)
    shapes, rects = 6, 9
    centres = rng.normal(size=(shapes, rects, 3)) * 1e-3
    fractions = np.full((shapes, rects), 1.0 / rects)
    sides = rng.uniform(1e-4, 3e-4, size=(2, shapes, rects))
    axis_1 = np.tile([1.0, 0.0, 0.0], (shapes, 1))
    axis_2 = np.tile([0.0, 1.0, 0.0], (shapes, 1))
    pi, pj = (a.ravel() for a in np.meshgrid(np.arange(shapes), np.arange(shapes), indexing="ij"))
    args = (centres, fractions, sides[0], sides[1], axis_1, axis_2, pi, pj, 1.0)
    with numba_threads(1):
        one = shape_pair_compliance(*args)
    with numba_threads(2):
        two = shape_pair_compliance(*args)
    assert np.array_equal(one, two) and np.all(one > 0.0)
