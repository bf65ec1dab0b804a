"""Contact solver and Hertz line contact: checks against NNLS and Hertz theory."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import nnls

from asymgear.fem.halfspace import patch_compliance
from asymgear.ltca import hertz, nearfield
from asymgear.ltca.solver import RTOL, solve_contact

E, NU = 206e9, 0.3


def _random_problem(seed: int, n: int) -> tuple[np.ndarray, np.ndarray, float]:
    rng = np.random.default_rng(seed)
    B = rng.normal(size=(n, n))
    A = (B @ B.T / n + np.eye(n)) * 1e-9
    gap = np.abs(rng.normal(size=n)) * 2e-6
    return A, gap, 1000.0


def _nnls_reference(A: np.ndarray, gap: np.ndarray, total: float) -> np.ndarray:
    """min 1/2 F'AF + g'F, F >= 0, sum F = total via NNLS with a heavily weighted load row."""
    L = np.linalg.cholesky(A)
    rhs = -np.linalg.solve(L, gap)
    weight = 1e4 * math.sqrt(np.abs(A).max())
    M = np.vstack([L.T, weight * np.ones(A.shape[0])])
    force, _ = nnls(M, np.append(rhs, weight * total), maxiter=50 * A.shape[0])
    return force


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_solver_kkt_and_nnls(seed: int) -> None:
    A, gap, total = _random_problem(seed, 40)
    sol = solve_contact(A, gap, total)
    F, w, delta = sol.force, sol.separation, sol.approach
    scale = delta - gap.min()
    assert abs(F.sum() - total) <= 1e-9 * total  # equilibrium
    assert F.min() >= 0.0
    assert (w >= -RTOL * scale).all()  # no penetration
    np.testing.assert_allclose((A @ F + gap - delta)[F > 0], 0.0, atol=1e-9 * scale)  # complementarity
    assert 0 < (F > 0).sum() < F.size  # a genuinely mixed active set
    np.testing.assert_allclose(F, _nnls_reference(A, gap, total), atol=1e-5 * total)


def test_solver_warm_start_same_answer() -> None:
    A, gap, total = _random_problem(5, 30)
    cold = solve_contact(A, gap, total)
    warm = solve_contact(A, gap, total, active=np.ones(30, bool))
    np.testing.assert_allclose(warm.force, cold.force, atol=1e-9 * total)
    assert warm.approach == pytest.approx(cold.approach, rel=1e-12)


def _resolved_cylinders(R: float, length: float, total: float, nx: int, ny: int, half: float):
    """Two half-spaces pressed by a gap x^2 / (2R), tiled across (nx over +-half) and along (ny)
    the contact, uniform pressure per tile (Boussinesq, closed form): the reference."""
    hx, hy = 2 * half / nx, length / ny
    x = -half + (np.arange(nx) + 0.5) * hx
    y = -0.5 * length + (np.arange(ny) + 0.5) * hy
    X, Y = (g.ravel() for g in np.meshgrid(x, y, indexing="ij"))
    A = 2 * patch_compliance(X[:, None] - X[None, :], Y[:, None] - Y[None, :], hx, hy, hx, hy, E, NU)
    sol = solve_contact(0.5 * (A + A.T), X**2 / (2 * R), total)
    return x, hx, hy, sol.force.reshape(nx, ny) / (hx * hy), sol.approach


def test_hertz_line_contact_resolved_against_theory_and_the_strip_model() -> None:
    """Cylinders (R1 = 10, R2 = 25 mm) in line contact over 8 mm, resolved across the band:
    the solver gives Hertz's half-width and pressure at mid-length, and the LTCA's strip
    near field (ltca.nearfield, one strip across the band) gives the same approach."""
    R1, R2, length, q = 10e-3, 25e-3, 8e-3, 3e5
    R = R1 * R2 / (R1 + R2)
    a = float(hertz.half_width(q, R, E, NU))
    ny = 16
    x, hx, hy, p, approach = _resolved_cylinders(R, length, q * length, 40, ny, 1.5 * a)
    mid = p[:, ny // 2]
    q_mid = mid.sum() * hx
    a_mid = float(hertz.half_width(q_mid, R, E, NU))
    on = np.flatnonzero(mid > 0)
    assert abs(0.5 * (x[on[-1]] - x[on[0]] + hx) - a_mid) <= hx
    assert mid.max() == pytest.approx(float(hertz.max_pressure(q_mid, R, E, NU)), rel=0.02)
    along = -0.5 * length + (np.arange(ny) + 0.5) * hy
    strips = nearfield.LineStrips(along, np.full(ny, hy), np.full(ny, R), np.zeros(ny, int), E, NU)
    line = nearfield.solve(np.zeros((ny, ny)), np.zeros(ny), q * length, strips)
    assert line.residual <= nearfield.RTOL
    assert line.solution.approach == pytest.approx(approach, rel=0.01)
    np.testing.assert_allclose(line.solution.force / hy, p.sum(axis=0) * hx, rtol=0.04)  # same end effects
