"""Generic bounded search on the unit cube [0, 1]^n: a seeding grid, a restarted bounded
Nelder-Mead and the nondominated (Pareto) set of two objectives.

No gear physics: the micro-geometry optimiser (``asymgear.pipelines.optimize``) maps its
design variables (LTCA flank deviations) onto the cube. It lives in ``ltca`` because the
leftmost stage whose inputs it searches is the LTCA's.
"""

from __future__ import annotations

import itertools
from typing import Callable

import numpy as np
from scipy.optimize import minimize

#: Nelder-Mead stops when the simplex is this small in the unit cube ...
XATOL = 2e-3
#: ... and the scalar objective varies by less than this (it is O(1): values / before).
FATOL = 1e-4


def grid(dim: int, levels: int) -> list[np.ndarray]:
    """Every point of a grid with ``levels`` levels per axis on [0, 1]^dim."""
    axis = np.linspace(0.0, 1.0, levels)
    return [np.array(p) for p in itertools.product(axis, repeat=dim)]


def _simplex(start: np.ndarray, step: float) -> np.ndarray:
    """start and one point ``step`` along each axis (inwards where a bound is nearer)."""
    simplex = [start.copy()]
    for i in range(start.size):
        p = start.copy()
        p[i] = p[i] + step if p[i] + step <= 1.0 else p[i] - step
        simplex.append(p)
    return np.array(simplex)


class Exhausted(Exception):
    """Raised by an objective when its evaluation budget is spent (the search then stops)."""


def nelder_mead(f: Callable[[np.ndarray], float], start: np.ndarray, step: float, budget: int) -> np.ndarray:
    """Minimise ``f`` on [0, 1]^n by bounded Nelder-Mead from ``start``; at most ``budget`` calls.

    step : edge of the initial simplex (the seeding grid's spacing)
    A simplex squeezed against a bound loses a dimension, so the search restarts from its
    best point with a fresh simplex of half the previous edge until a restart gains less
    than FATOL or the budget is spent. ``f`` may raise :class:`Exhausted` to stop it.
    returns : the best point found
    """
    n = start.size
    seen: list[tuple[float, np.ndarray]] = []

    def tracked(u: np.ndarray) -> float:
        value = f(u)
        seen.append((value, np.clip(u, 0.0, 1.0)))
        return value

    best, f_best, calls = start, None, 0
    try:
        while budget - calls > n + 1 and step > XATOL:
            res = minimize(tracked, best, method="Nelder-Mead", bounds=[(0.0, 1.0)] * n,
                           options={"initial_simplex": _simplex(best, step), "maxfev": budget - calls, "xatol": XATOL, "fatol": FATOL})
            calls += res.nfev
            gain = None if f_best is None else f_best - res.fun
            if f_best is None or res.fun < f_best:
                best, f_best = np.clip(res.x, 0.0, 1.0), float(res.fun)
            if gain is not None and gain < FATOL:
                break
            step *= 0.5
    except Exhausted:
        if seen:
            best = min(seen, key=lambda s: s[0])[1]
    return best


def nondominated(points: np.ndarray) -> np.ndarray:
    """Indices of the rows of ``points`` (n, 2) that no other row dominates (both <=, one <), sorted by the first."""
    keep = [i for i, p in enumerate(points) if not np.any(np.all(points <= p, axis=1) & np.any(points < p, axis=1))]
    return np.array(sorted(keep, key=lambda i: (points[i, 0], points[i, 1])), dtype=int)
