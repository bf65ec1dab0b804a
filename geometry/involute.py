"""Involute helpers: the involute function and flank points of one side, in the transverse plane."""

from __future__ import annotations

import numpy as np


def inv(alpha: np.ndarray | float) -> np.ndarray | float:
    """Involute function tan(alpha) - alpha; alpha in rad."""
    return np.tan(alpha) - alpha


def roll(radii: np.ndarray, base_radius: float) -> np.ndarray:
    """Roll angle u = sqrt((r / r_b)^2 - 1) of involute points at ``radii`` (m); rad."""
    ratio = np.asarray(radii, dtype=float) / base_radius
    return np.sqrt(np.maximum(ratio * ratio - 1.0, 0.0))


def right_flank(u: np.ndarray, base_radius: float, base_angle: float) -> tuple[np.ndarray, np.ndarray]:
    """Points and outward unit normals of an involute flank on the x > 0 side of a tooth on +y.

    u : (n,) roll angles, rad
    base_radius : r_b, m
    base_angle : clockwise angle from +y of the involute's start on the base circle, rad
    Returns points (n, 2) m and normals (n, 2) (pointing out of the tooth material).
    The normal at roll u is (P - B)/|P - B| with B the base-circle tangent point.
    """
    u = np.asarray(u, dtype=float)
    c, s = np.cos(u), np.sin(u)
    local = base_radius * np.stack([c + u * s, s - u * c], axis=-1)
    normal = np.stack([s, -c], axis=-1)
    rot = np.pi / 2.0 - base_angle
    return rotate(local, rot), rotate(normal, rot)


def rotate(points: np.ndarray, angle: float | np.ndarray) -> np.ndarray:
    """Rotate (n, 2) points counter-clockwise by ``angle`` rad (scalar or (n,))."""
    c, s = np.cos(angle), np.sin(angle)
    x, y = points[..., 0], points[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


def mirror(points: np.ndarray) -> np.ndarray:
    """Mirror (n, 2) points about the y axis (x -> -x): the drive side to the coast side."""
    out = np.array(points, dtype=float, copy=True)
    out[..., 0] *= -1.0
    return out
