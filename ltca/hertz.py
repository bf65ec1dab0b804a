"""Hertzian line contact of two bodies of the same material (plane strain).

q : line load, N/m (force per unit length of contact line)
R : effective radius 1/R = 1/R1 + 1/R2, m
E, nu : Young's modulus (Pa) and Poisson's ratio of both bodies

The local approach is Weber's (Johnson, Contact Mechanics, Sec. 5.6): the displacement of
the contact surface relative to a datum on the load axis at depth d in each body,

    delta = 2 q (1 - nu^2) / (pi E) * sum_i [ln(2 d_i / a) - nu / (2 (1 - nu))],

with ``a`` the Hertz half-width. It is nonlinear (a grows with sqrt(q)), so the LTCA
iterates on it (Newton: :func:`approach_slope` is d delta / d q). The FE compliance supplies the rest of the deflection (the far field).
"""

from __future__ import annotations

import math

import numpy as np


def contact_modulus(E: float, nu: float) -> float:
    """E* (Pa) of two bodies of the same material: 1/E* = 2 (1 - nu^2) / E."""
    return E / (2.0 * (1.0 - nu * nu))


def half_width(q: np.ndarray, R: np.ndarray, E: float, nu: float) -> np.ndarray:
    """Hertz half-width a = sqrt(4 q R / (pi E*)), m."""
    return np.sqrt(4.0 * np.asarray(q) * R / (math.pi * contact_modulus(E, nu)))


def max_pressure(q: np.ndarray, R: np.ndarray, E: float, nu: float) -> np.ndarray:
    """Hertz peak pressure p0 = sqrt(q E* / (pi R)), Pa."""
    return np.sqrt(np.asarray(q) * contact_modulus(E, nu) / (math.pi * R))


def approach(q: np.ndarray, R: np.ndarray, d1: np.ndarray, d2: np.ndarray, E: float, nu: float) -> np.ndarray:
    """Weber approach (m) of the two datum points at depths d1, d2 (m) under line load q."""
    q = np.asarray(q, dtype=float)
    a = half_width(q, R, E, nu)
    bracket = np.log(2.0 * d1 / a) + np.log(2.0 * d2 / a) - nu / (1.0 - nu)
    return 2.0 * q * (1.0 - nu * nu) / (math.pi * E) * bracket


def approach_slope(q: np.ndarray, R: np.ndarray, d1: np.ndarray, d2: np.ndarray, E: float, nu: float) -> np.ndarray:
    """d(approach)/dq (m per N/m) = approach / q - 2 (1 - nu^2) / (pi E), from a ~ sqrt(q)."""
    q = np.asarray(q, dtype=float)
    return approach(q, R, d1, d2, E, nu) / q - 2.0 * (1.0 - nu * nu) / (math.pi * E)
