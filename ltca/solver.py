"""The contact complementarity problem of one mesh position (a convex QP).

Unknowns: point forces F (n,) N and the rigid approach delta (m). Given a symmetric
positive definite compliance A (n, n) m/N, initial gaps g (n,) m and the total load P (N):

    w = A F + g - delta >= 0,   F >= 0,   F_i w_i = 0,   sum(F) = P.

These are the optimality conditions of min 1/2 F'AF + g'F subject to F >= 0, sum F = P,
with delta the multiplier of the load constraint. Solved by block principal pivoting
(Judice & Pires 1994; Kim & Park's NNLS variant): guess the contact set, solve the
equality-constrained problem on it, then move every infeasible point across at once
(active with F < 0 out, inactive with w < 0 in); when that stops reducing the number of
infeasible points for BACKUP steps in a row, move only the last one (Murty's rule, which
terminates finitely). Warm starts from a previous contact set make it one or two solves.

Tolerance: a point out of contact may penetrate by at most ``RTOL`` times the elastic
approach (delta - min g); forces of inactive points are exactly 0; active points have
w = 0 to round-off; sum(F) = P to round-off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asymgear.geometry.errors import ConvergenceError, InputError

#: Allowed penetration of inactive points, relative to the elastic approach.
RTOL = 1e-10
#: Full exchanges allowed without fewer infeasible points before single (Murty) exchanges.
BACKUP = 3


@dataclass(frozen=True)
class ContactSolution:
    """force : (n,) N; approach : m; separation : (n,) m (w); iterations : pivoting steps."""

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


def solve_contact(A: np.ndarray, gap: np.ndarray, total: float, active: np.ndarray | None = None) -> ContactSolution:
    """Solve the contact problem (module docstring).

    A : (n, n) float, m/N, symmetric positive definite
    gap : (n,) float, m
    total : N, > 0
    active : (n,) bool, a guess of the points in contact (warm start); default: all points
    """
    n = gap.size
    if total <= 0.0 or n == 0:
        raise InputError("ltca.load", f"need a positive load and at least one point, got {total:g} N, {n} points")
    in_set = np.ones(n, bool) if active is None or not active.any() else active.copy()
    best, backup = n + 1, BACKUP
    limit = 10 * n + 50
    for iteration in range(1, limit + 1):
        idx = np.flatnonzero(in_set)
        z, delta = _equality_solve(A, gap, total, idx)
        force = np.zeros(n)
        force[idx] = z
        w = A @ force + gap - delta
        w[idx] = 0.0
        tol = RTOL * max(delta - gap.min(), np.finfo(float).tiny)
        wrong = (in_set & (force < 0.0)) | (~in_set & (w < -tol))
        count = int(wrong.sum())
        if count == 0:
            return ContactSolution(force, delta, w, iteration)
        if count < best:
            best, backup = count, BACKUP
        elif backup > 0:
            backup -= 1
        else:
            wrong[: np.flatnonzero(wrong)[-1]] = False
        in_set ^= wrong  # a point with F > 0 is never wrong: the set never empties (sum F = P > 0)
    raise ConvergenceError("ltca.solver", f"block pivoting did not converge in {limit} steps")
