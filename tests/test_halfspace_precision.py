"""The half-space rectangle integral keeps its precision for slender strips (light loads).

Reference: the textbook 16-corner sum of the primitive F, evaluated in 60-digit decimal
arithmetic, where its cancellation costs nothing.
"""

from __future__ import annotations

from decimal import Decimal, getcontext

import numpy as np
import pytest

from asymgear.fem.halfspace import rectangle_integral


def _asinh(x: Decimal) -> Decimal:
    return (x + (x * x + 1).sqrt()).ln()


def _F(x: Decimal, y: Decimal) -> Decimal:
    x, y = abs(x), abs(y)
    r = (x * x + y * y).sqrt()
    t1 = x * x * y / 2 * _asinh(y / x) if x else Decimal(0)
    t2 = x * y * y / 2 * _asinh(x / y) if y else Decimal(0)
    return t1 + t2 - r**3 / 6


def _reference(dx: float, ai: float, bi: float, aj: float, bj: float) -> float:
    getcontext().prec = 60
    d, ai_, bi_, aj_, bj_ = (Decimal(repr(v)) for v in (dx, ai, bi, aj, bj))
    xs = [(d + ai_ / 2 + aj_ / 2, 1), (d + ai_ / 2 - aj_ / 2, -1), (d - ai_ / 2 + aj_ / 2, -1), (d - ai_ / 2 - aj_ / 2, 1)]
    ys = [(bi_ / 2 + bj_ / 2, 1), (bi_ / 2 - bj_ / 2, -1), (-bi_ / 2 + bj_ / 2, -1), (-bi_ / 2 - bj_ / 2, 1)]
    return float(sum(sx * sy * _F(x, y) for x, sx in xs for y, sy in ys))


@pytest.mark.parametrize("width", [1e-5, 1e-7, 1e-9])
@pytest.mark.parametrize("dx", [0.0, 0.75e-3, 10e-3])
def test_slender_strips_match_the_high_precision_sum(width: float, dx: float) -> None:
    """Strips 0.75 mm long and 1e-5..1e-9 m wide (Hertz bands from heavy to very light load):
    the double-precision result matches the 60-digit sum to 1e-9 (the plain double sum of F
    loses up to (l / w)^2 * 1e-16 of it, all of it at w = 1e-9 m)."""
    l = 0.75e-3
    got = float(rectangle_integral(np.array(dx), np.array(0.0), l, width, l, 1.3 * width))
    assert got == pytest.approx(_reference(dx, l, width, l, 1.3 * width), rel=1e-9, abs=0.0)


def test_compiled_shape_pairs_equal_the_array_form() -> None:
    """fem.halfspace.shape_pair_compliance (numba, used by the FE near field) against
    patch_compliance summed over the same rectangles, on random shapes and pairs."""
    import math

    from asymgear.fem.halfspace import patch_compliance, shape_pair_compliance

    rng = np.random.default_rng(3)
    ns, m = 5, 9
    cen = rng.normal(scale=1e-3, size=(ns, m, 3))
    frac = rng.uniform(0.1, 1.0, size=(ns, m))
    frac /= frac.sum(axis=1, keepdims=True)
    a, b = rng.uniform(1e-5, 1e-3, size=(2, ns, m))
    e1 = rng.normal(size=(ns, 3))
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(e1, rng.normal(size=(ns, 3)))
    e2 /= np.linalg.norm(e2, axis=1, keepdims=True)
    pi, pj = np.array([0, 1, 4, 2]), np.array([0, 3, 1, 2])
    E, nu = 206e9, 0.3
    got = shape_pair_compliance(cen, frac, a, b, e1, e2, pi, pj, (1 - nu**2) / (math.pi * E))
    for p, (i, j) in enumerate(zip(pi, pj)):
        d = cen[i][:, None, :] - cen[j][None, :, :]
        u, v = d @ e1[j], d @ e2[j]
        planar = np.hypot(u, v)
        scale = np.where(planar > 0, np.linalg.norm(d, axis=-1) / np.where(planar > 0, planar, 1.0), 1.0)
        w = patch_compliance(u * scale, v * scale, a[i][:, None], b[i][:, None], a[j][None, :], b[j][None, :], E, nu)
        assert got[p] == pytest.approx(np.einsum("k,l,kl->", frac[i], frac[j], w), rel=1e-12)
