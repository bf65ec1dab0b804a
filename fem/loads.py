"""Surface loads as quadrature: tractions over facets to nodal load vectors, and back.

:func:`surface_quadrature` samples a set of boundary facets at Gauss points and builds the
sparse operator ``M`` (N dofs x Q points) with ``M[:, q] = N(x_q)^T d_q w_q``, where
``d_q`` is the load direction at point q (the inward normal by default) and ``w_q`` the
quadrature weight (area, m^2). Then

- a traction of magnitude ``p`` (Pa, along ``d``) sampled at the points gives the nodal
  load vector ``F = M p`` (N);
- for a displacement ``u`` (m), ``M^T u`` holds ``w_q d_q . u(x_q)``: the same weights
  measure the displacement, so ``p_i^T M^T K^-1 M p_j`` is symmetric in i, j (reciprocity
  by construction).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from skfem import Basis, FacetBasis


@dataclass(frozen=True)
class SurfaceQuadrature:
    """Gauss points of a facet set and the load operator.

    points : (Q, 3) float, m
    normals : (Q, 3) float, outward unit normals
    weights : (Q,) float, m^2
    operator : (N, Q) sparse, M[:, q] = N(x_q)^T d_q w_q (dimensionless shape values x m^2)
    """

    points: np.ndarray
    normals: np.ndarray
    weights: np.ndarray
    operator: sp.csc_matrix


def surface_quadrature(
    basis: Basis, facets: np.ndarray, intorder: int, direction: np.ndarray | None = None
) -> SurfaceQuadrature:
    """The :class:`SurfaceQuadrature` of ``facets`` for the vector ``basis``.

    facets : (k,) int, boundary facet indices of ``basis.mesh``
    intorder : Gauss order on each facet
    direction : (3,) float unit load direction; None for the inward normal (-n)
    """
    fb = FacetBasis(basis.mesh, basis.elem, facets=np.asarray(facets), intorder=intorder)
    x = fb.global_coordinates().value  # (3, nf, nq)
    n = fb.normals  # (3, nf, nq), outward
    dx = fb.dx  # (nf, nq)
    nf, nq = dx.shape
    d = -n if direction is None else np.broadcast_to(np.asarray(direction, float)[:, None, None], n.shape)
    cols = np.arange(nf * nq).reshape(nf, nq)
    rows, vals, cidx = [], [], []
    for i, phi in enumerate(fb.basis):
        v = np.einsum("cfq,cfq->fq", phi[0].value, d) * dx
        rows.append(np.broadcast_to(fb.element_dofs[i][:, None], (nf, nq)).ravel())
        cidx.append(cols.ravel())
        vals.append(v.ravel())
    op = sp.csc_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cidx))), shape=(basis.N, nf * nq)
    )
    return SurfaceQuadrature(
        points=x.reshape(3, -1).T, normals=n.reshape(3, -1).T, weights=dx.ravel(), operator=op
    )
