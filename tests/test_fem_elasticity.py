"""FE core: assembly against skfem, Timoshenko cantilever with its convergence rate, supports,
solver backends, the half-space closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest
from skfem import MeshHex, asm
from skfem.models.elasticity import linear_elasticity

from asymgear.fem.elasticity import lame, stiffness, vector_basis
from asymgear.fem.halfspace import patch_compliance, rectangle_integral
from asymgear.fem.loads import surface_quadrature
from asymgear.fem.mesh import Outline, mesh_solid
from asymgear.fem.solvers import pardiso_available
from asymgear.fem.static import solve_fixed
from asymgear.geometry.errors import InputError

E, NU = 200e9, 0.3
W, H, L = 0.01, 0.01, 0.1  # cantilever cross-section (x, y) and length (z), m
P = 1000.0  # tip shear force, N


def _box(size: float, layers: int, twist: float = 0.0, kind: str = "hex"):
    corners = np.array([[0, 0], [W, 0], [W, H], [0, H], [0, 0]], dtype=float)
    curves = tuple(corners[i : i + 2] for i in range(4))
    outline = Outline(curves, ("line",) * 4, ("bottom", "right", "top", "left"), (size,) * 4)
    return mesh_solid(outline, L, twist, np.linspace(-L / 2, L / 2, layers + 1), kind)  # type: ignore[arg-type]


def _tip_deflection(n: int, solver: str = "auto") -> float:
    """Mean vertical deflection of the loaded end (work-conjugate to the uniform shear), m.

    Structured n x n x 10 n mesh of 20-node hexahedra, clamped at z = 0, sheared at z = L.
    """
    mesh = MeshHex.init_tensor(np.linspace(0, W, n + 1), np.linspace(0, H, n + 1), np.linspace(0, L, 10 * n + 1))
    basis = vector_basis(mesh)
    k = stiffness(mesh, E, NU)
    end = surface_quadrature(basis, mesh.facets_satisfying(lambda x: np.isclose(x[2], L)), 4, direction=np.array([0.0, 1.0, 0.0]))
    area = end.weights.sum()
    load = end.operator @ np.full(len(end.weights), P / area)
    fixed = basis.get_dofs(mesh.facets_satisfying(lambda x: np.isclose(x[2], 0.0))).all()
    u = solve_fixed(k, load[:, None], fixed, basis.doflocs[:, ::3].T, solver).displacement[:, 0]
    return float((end.operator.T @ u).sum() / area)


def _timoshenko() -> float:
    """Bending plus shear deflection of the cantilever (Cowper's shear coefficient), m."""
    inertia = W * H**3 / 12.0
    shear_modulus = E / (2.0 * (1.0 + NU))
    kappa = 10.0 * (1.0 + NU) / (12.0 + 11.0 * NU)
    return P * L**3 / (3.0 * E * inertia) + P * L / (kappa * shear_modulus * W * H)


@pytest.mark.parametrize("kind", ["hex", "tet"])
def test_fast_stiffness_equals_skfem_linear_elasticity(kind: str) -> None:
    body = _box(H / 2, 4, twist=0.4, kind=kind)
    basis = vector_basis(body.mesh)
    ours = stiffness(body.mesh, E, NU)
    ref = asm(linear_elasticity(*lame(E, NU)), basis)
    assert abs(ours - ref).max() <= 1e-12 * abs(ref).max()


def test_timoshenko_cantilever_and_convergence_rate() -> None:
    deflections = np.array([_tip_deflection(n) for n in (1, 2, 4)])
    exact = _timoshenko()
    # the fully clamped root makes the 3D body slightly stiffer than Timoshenko's beam
    assert abs(deflections[-1] / exact - 1.0) < 0.01
    # the FE compliance is a lower bound that rises monotonically with refinement
    assert np.all(np.diff(deflections) > 0)
    d1, d2 = np.diff(deflections)
    rate = math.log2(d1 / d2)
    # observed order of the end-load work: quadratic elements would give 4 on a smooth
    # solution; the clamped edges' corner singularity (r^0.71) caps it near 2 x 0.71.
    # Measured 2.0 at h = H, H/2, H/4 (1.6 and 1.5 on finer triples, tending to 1.4).
    assert 1.3 < rate < 2.6, rate


def test_body_without_support_is_an_input_error() -> None:
    body = _box(H, 4)
    basis = vector_basis(body.mesh)
    k = stiffness(body.mesh, E, NU)
    points = basis.doflocs[:, ::3].T
    load = np.ones((basis.N, 1))
    with pytest.raises(InputError, match="not supported"):
        solve_fixed(k, load, np.array([], dtype=int), points)
    # clamping one straight edge leaves the rotation about it free
    edge = np.flatnonzero((np.abs(points[:, 0]) < 1e-12) & (np.abs(points[:, 1]) < 1e-12))
    fixed = (3 * edge[:, None] + np.arange(3)).ravel()
    with pytest.raises(InputError, match="1 rigid-body motion"):
        solve_fixed(k, load, fixed, points)


@pytest.mark.skipif(not pardiso_available(), reason="MKL not installed")
def test_pardiso_and_superlu_agree() -> None:
    assert _tip_deflection(2, "pardiso") == pytest.approx(_tip_deflection(2, "superlu"), rel=1e-9)


def test_halfspace_rectangle_integral() -> None:
    # unit square on itself: (4/3)(1 - sqrt 2) + 4 asinh(1)
    self_term = rectangle_integral(np.array(0.0), np.array(0.0), 1.0, 1.0, 1.0, 1.0)
    assert self_term == pytest.approx(4.0 / 3.0 * (1.0 - math.sqrt(2.0)) + 4.0 * math.asinh(1.0), rel=1e-12)
    # far apart: A_i A_j / distance, up to the (size / distance)^2 correction
    far = rectangle_integral(np.array(30.0), np.array(40.0), 1.0, 2.0, 0.5, 1.0)
    assert far == pytest.approx(2.0 * 0.5 / 50.0, rel=1e-3)
    # split a rectangle in two: the pieces' responses add up (linearity of the exact integral)
    whole = rectangle_integral(np.array(3.0), np.array(0.0), 1.0, 1.0, 2.0, 1.0)
    halves = sum(rectangle_integral(np.array(3.0 - s), np.array(0.0), 1.0, 1.0, 1.0, 1.0) for s in (-0.5, 0.5))
    assert whole == pytest.approx(halves, rel=1e-10)
    w = patch_compliance(np.array(0.0), np.array(0.0), 1e-3, 1e-3, 1e-3, 1e-3, E, NU)
    assert w == pytest.approx((1 - NU**2) / (math.pi * E) * self_term / 1e-3, rel=1e-12)
