"""Contact solver and Hertz line contact: checks against NNLS and Hertz theory."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import nnls

from ltca import hertz
from ltca.solver import RTOL, solve_contact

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


def _flamant_axis(s: np.ndarray, depth: float) -> np.ndarray:
    """Displacement into a half-plane at depth ``depth`` on the axis x = 0 under a unit
    surface line load at x = s (plane strain, Johnson Sec. 2.2), up to the rigid constant."""
    r, th = np.hypot(s, depth), np.arctan2(-s, depth)
    k = 2.0 * (1 + NU) * (1 - 2 * NU) / (math.pi * E)
    ur = -(2 * (1 - NU**2) / (math.pi * E)) * np.cos(th) * np.log(r) + 0.5 * k * (np.cos(th) - th * np.sin(th))
    ut = 2 * NU * (1 + NU) * np.sin(th) / (math.pi * E) + (2 * (1 - NU**2) / (math.pi * E)) * np.sin(th) * np.log(r) - 0.5 * k * th * np.cos(th)
    return ur * np.cos(th) - ut * np.sin(th)


def _log_antiderivative(t: np.ndarray) -> np.ndarray:
    """t ln|t| - t (0 at t = 0)."""
    return t * np.log(np.where(t == 0, 1.0, np.abs(t))) - t


def _half_plane_matrix(x: np.ndarray, h: float, depth: float) -> np.ndarray:
    """(n, n) m per N/m: surface displacement at x_i, relative to the datum at ``depth``,
    under a uniform unit line load (N/m) spread over strip j of width h."""
    lo, hi = x[None, :] - 0.5 * h - x[:, None], x[None, :] + 0.5 * h - x[:, None]
    surface = -(2 * (1 - NU**2) / (math.pi * E)) * (_log_antiderivative(hi) - _log_antiderivative(lo)) / h - 2 * NU * (1 + NU) / (math.pi * E)
    return surface - _flamant_axis(x, depth)[None, :]


@pytest.mark.parametrize("strips", [81, 161])
def test_hertz_cylinders_through_the_solver(strips: int) -> None:
    """Two cylinders in line contact, the half-planes discretized across the contact: the
    active-set solver gives Hertz's half-width and peak pressure, and the approach of the
    datum points is Weber's formula (the local compliance the LTCA adds)."""
    R1, R2, q, d1, d2 = 10e-3, 25e-3, 3e5, 3e-3, 4e-3
    R = R1 * R2 / (R1 + R2)
    a = float(hertz.half_width(q, R, E, NU))
    x = np.linspace(-1.6 * a, 1.6 * a, strips)
    h = x[1] - x[0]
    A = _half_plane_matrix(x, h, d1) + _half_plane_matrix(x, h, d2)  # m per N/m of strip load
    A = 0.5 * (A + A.T)
    gap = x**2 / (2 * R)
    sol = solve_contact(A, gap, q)  # strip loads (N/m) summing to q
    pressure = sol.force / h
    on = np.flatnonzero(sol.force > 0)
    a_num = 0.5 * (x[on[-1]] - x[on[0]]) + 0.5 * h
    assert abs(a_num - a) <= h
    p0 = float(hertz.max_pressure(q, R, E, NU))
    assert pressure.max() == pytest.approx(p0, rel=0.02)
    inside = np.abs(x) < 0.8 * a
    np.testing.assert_allclose(pressure[inside], p0 * np.sqrt(1 - (x[inside] / a) ** 2), rtol=0.03)
    approach = float(hertz.approach(q, R, d1, d2, E, NU))
    assert sol.approach == pytest.approx(approach, rel=5e-3)


def test_hertz_slope_is_derivative() -> None:
    q = np.array([1e4, 1e5, 1e6])
    args = (8e-3, 2e-3, 3e-3, E, NU)
    step = 1e-6 * q
    numeric = (hertz.approach(q + step, *args) - hertz.approach(q - step, *args)) / (2 * step)
    np.testing.assert_allclose(hertz.approach_slope(q, *args), numeric, rtol=1e-6)
