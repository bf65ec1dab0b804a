"""The contact complementarity problem of one mesh position (a convex QP).

Unknowns: point forces F (n,) N and the rigid approach delta (m). Given a symmetric
positive definite compliance A (n, n) m/N, initial gaps g (n,) m and the total load P (N):

    w = A F + g - delta >= 0,   F >= 0,   F_i w_i = 0,   sum(F) = P.

These are the optimality conditions of min 1/2 F'AF + g'F subject to F >= 0, sum F = P,
with delta the multiplier of the load constraint. Solved by a primal active-set method
(Lawson-Hanson NNLS adapted to the load constraint): the iterate stays feasible, each
step solves the equality-constrained problem on the active set, steps back to keep
F >= 0, and adds the most penetrating point. It terminates in finitely many steps.

Tolerance: a point out of contact may penetrate by at most ``RTOL`` times the elastic
approach (delta - min g); forces of inactive points are exactly 0; active points have
w = 0 to round-off; sum(F) = P to round-off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from geometry.errors import InputError

#: Allowed penetration of inactive points, relative to the elastic approach.
RTOL = 1e-10


@dataclass(frozen=True)
class ContactSolution:
    """force : (n,) N; approach : m; separation : (n,) m (w); iterations : active-set steps."""

    force: np.ndarray
    approach: float
    separation: np.ndarray
    iterations: int


def _equality_solve(A: np.ndarray, gap: np.ndarray, total: float, idx: np.ndarray) -> tuple[np.ndarray, float]:
    """Forces on ``idx`` and delta with w = 0 on ``idx`` and sum = total."""
    sub = A[np.ix_(idx, idx)]
    rhs = np.column_stack([np.ones(idx.size), gap[idx]])
    u, v = np.linalg.solve(sub, rhs).T
    delta = (total + v.sum()) / u.sum()
    return delta * u - v, float(delta)


def solve_contact(
    A: np.ndarray, gap: np.ndarray, total: float, active: np.ndarray | None = None, max_iter: int | None = None
) -> ContactSolution:
    """Solve the contact problem (module docstring).

    A : (n, n) float, m/N, symmetric positive definite
    gap : (n,) float, m
    total : N, > 0
    active : (n,) bool, a guess of the points in contact (warm start); default: the
        point(s) of smallest gap
    """
    n = gap.size
    if total <= 0.0 or n == 0:
        raise InputError("ltca.load", f"need a positive load and at least one point, got {total:g} N, {n} points")
    if active is None or not active.any():
        active = gap <= gap.min()
    in_set = active.copy()
    force = np.where(in_set, total / in_set.sum(), 0.0)
    limit = max_iter or 10 * n + 50
    for iteration in range(1, limit + 1):
        idx = np.flatnonzero(in_set)
        z, delta = _equality_solve(A, gap, total, idx)
        if np.all(z > 0.0):
            force = np.zeros(n)
            force[idx] = z
            w = A @ force + gap - delta
            w[idx] = 0.0
            scale = max(delta - gap.min(), np.finfo(float).tiny)
            j = int(np.argmin(np.where(in_set, np.inf, w)))
            if in_set.all() or w[j] >= -RTOL * scale:
                return ContactSolution(force, delta, w, iteration)
            in_set[j] = True
            continue
        f = force[idx]
        shrink = z <= 0.0
        steps = f[shrink] / (f[shrink] - z[shrink])
        alpha = steps.min()
        force[idx] = f + alpha * (z - f)
        leaving = idx[shrink][steps <= alpha * (1.0 + 1e-12)]
        force[leaving] = 0.0
        in_set[leaving] = False
        in_set &= force > 0.0
    raise InputError("ltca.solver", f"active-set method did not converge in {limit} steps")
