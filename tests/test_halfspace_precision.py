"""The half-space rectangle integral keeps its precision for slender strips (light loads).

Reference: the textbook 16-corner sum of the primitive F, evaluated in 60-digit decimal
arithmetic, where its cancellation costs nothing.
"""

from __future__ import annotations

from decimal import Decimal, getcontext

import numpy as np
import pytest

from fem.halfspace import rectangle_integral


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
