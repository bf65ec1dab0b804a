"""Contact stress over the mesh cycle from an LTCA: Hertz pressure along the lines, line and edge apart.

Each LTCA point carries the Hertz peak pressure of its line load (``LTCAResult.point_pressure``).
A contact line ends either at a face end (|z| = b/2) or where it leaves the zone of action
at a tip corner; the end pieces of every line inside the zone of action are **edge contact**
(on unmodified flanks the half-space near field concentrates load there), and so is every
tip-edge point outside the zone (the extended contact of :mod:`asymgear.ltca.edge`, Hertz of the edge
round on the flank); the other pieces are the **line pressure**. Both are reported apart, so
that one corner does not stand for the working stress.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asymgear.ltca.plane import ZONE
from asymgear.ltca.result import LTCAResult


def edge_points(res: LTCAResult) -> np.ndarray:
    """(n, m) bool: the first and last zone point of every contact line (pair) at each
    position, and every tip-edge point outside the zone."""
    used = res.point_pair >= 0
    zone = used & (res.point_side == ZONE)
    edge = used & ~zone
    for i in range(res.point_pair.shape[0]):
        for k in np.unique(res.point_pair[i][zone[i]]):
            idx = np.flatnonzero(zone[i] & (res.point_pair[i] == k))
            order = idx[np.argsort(res.point_z[i, idx])]
            edge[i, order[[0, -1]]] = True
    return edge


@dataclass(frozen=True)
class ContactStress:
    """Hertz pressure of the LTCA, Pa.

    line : (n,) max line pressure per position (end pieces excluded); edge : (n,) max over
    the end pieces per position; line_max, edge_max : over all positions
    line_at_s, line_at_z : m, roll distance from T1 and z of the line maximum; line_at_tau : phase
    """

    line: np.ndarray
    edge: np.ndarray
    line_max: float
    edge_max: float
    line_at_s: float
    line_at_z: float
    line_at_tau: float


def contact_stress(res: LTCAResult) -> ContactStress:
    """Line and edge contact pressure of ``res`` (module docstring)."""
    p = np.where(res.point_pair >= 0, res.point_pressure, np.nan)
    edge = edge_points(res)
    line_p = np.where(edge, np.nan, p)
    edge_p = np.where(edge, p, np.nan)
    if np.all(np.isnan(line_p)):
        line_p = p  # lines of two pieces only: no interior
    i, j = np.unravel_index(np.nanargmax(line_p), line_p.shape)
    return ContactStress(
        line=_row_max(line_p), edge=_row_max(edge_p), line_max=float(line_p[i, j]),
        edge_max=float(np.nanmax(edge_p)), line_at_s=float(res.point_s[i, j]), line_at_z=float(res.point_z[i, j]),
        line_at_tau=float(res.tau[i]),
    )


def _row_max(values: np.ndarray) -> np.ndarray:
    """Largest non-NaN value of each row, 0 for a row without any (Pa)."""
    return np.max(np.where(np.isnan(values), 0.0, values), axis=1)
