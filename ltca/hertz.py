"""Hertzian line contact of two bodies of the same material (plane strain).

q : line load, N/m (force per unit length of contact line)
R : effective radius 1/R = 1/R1 + 1/R2, m
E, nu : Young's modulus (Pa) and Poisson's ratio of both bodies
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
