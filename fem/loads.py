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
from skfem import Basis, ElementVector, FacetBasis
from skfem.mapping import MappingIsoparametric
from skfem.quadrature import get_quadrature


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
    x, n, dx, phis, element_dofs = _facet_fields(basis, np.asarray(facets), intorder)
    nf, nq = dx.shape
    d = -n if direction is None else np.broadcast_to(np.asarray(direction, float)[:, None, None], n.shape)
    cols = np.arange(nf * nq).reshape(nf, nq)
    rows, vals, cidx = [], [], []
    for i, phi in enumerate(phis):
        v = np.einsum("cfq,cfq->fq", phi, d) * dx
        rows.append(np.broadcast_to(element_dofs[i][:, None], (nf, nq)).ravel())
        cidx.append(cols.ravel())
        vals.append(v.ravel())
    op = sp.csc_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cidx))), shape=(basis.N, nf * nq)
    )
    return SurfaceQuadrature(
        points=x.reshape(3, -1).T, normals=n.reshape(3, -1).T, weights=dx.ravel(), operator=op
    )


def _vector_values(elem: ElementVector, ref: np.ndarray) -> list[np.ndarray]:
    """Values (3, nf, nq) of every local dof 3 a + i of a vector H1 element at reference
    points ``ref`` (3, nf, nq): component i of scalar shape function a. The values of an H1
    element need no inverse Jacobian (which skfem's ``gbasis`` computes once per dof)."""
    out = []
    for a in range(len(elem.elem.doflocs)):
        phi = elem.elem.lbasis(ref, a)[0]
        for i in range(elem.dim):
            v = np.zeros((elem.dim,) + phi.shape)
            v[i] = phi
            out.append(v)
    return out


def _facet_fields(
    basis: Basis, facets: np.ndarray, intorder: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[np.ndarray], np.ndarray]:
    """Gauss points x (3, nf, nq), outward normals (3, nf, nq), weights dx (nf, nq), shape
    values [(3, nf, nq)] per local dof and element dofs (Nbfun, nf) of boundary ``facets``.

    On a mesh with an isoparametric geometry of vertices only (``MeshHex1``) a facet is a
    face of its element's reference cube, and its trilinear map restricted there is the
    facet's own bilinear map: the element reference coordinates of the facet Gauss points
    are the facet shape functions applied to the reference coordinates of the facet's
    vertices in that element. That gives them exactly, where skfem's ``FacetBasis`` recovers
    them by a Newton inverse of the element map, which can stall at round-off above its
    fixed 1e-12 tolerance on thin elements. Other meshes (affine tetrahedra, whose inverse
    is direct) keep ``FacetBasis``.
    """
    mesh = basis.mesh
    mapping = mesh._mapping()
    direct = (
        isinstance(mapping, MappingIsoparametric)
        and mapping.bndelem is not None
        and mesh.dofs.element_dofs.shape[0] == mesh.t.shape[0]
        and len(mesh.dofs.edge_dofs) == 0
        and len(mesh.dofs.facet_dofs) == 0
    )
    if not direct:
        fb = FacetBasis(mesh, basis.elem, facets=facets, intorder=intorder)
        phis = [np.array(phi[0]) for phi in fb.basis]
        return np.array(fb.global_coordinates()), np.array(fb.normals), fb.dx, phis, fb.element_dofs
    find = mesh.normalize_facets(facets)
    tind = mesh.f2t[0, find]
    if np.any(mesh.f2t[1, find] != -1):
        raise ValueError("surface_quadrature needs boundary facets")
    X, W = get_quadrature(mesh.brefdom, intorder)
    # local vertex index, in element tind, of each facet vertex: (nv_facet, nf)
    fverts = mesh.facets[:, find]
    tverts = mesh.t[:, tind]
    match = tverts[None, :, :] == fverts[:, None, :]  # (nvf, nvt, nf)
    if not np.all(match.sum(axis=1) == 1):
        raise RuntimeError("a facet vertex is not a vertex of its element")
    local = np.argmax(match, axis=1)  # (nvf, nf)
    ref = mesh.elem.doflocs.T  # (dim, nvt) reference vertex coordinates
    Y = np.zeros((mesh.dim(), len(find), X.shape[1]))
    for k in range(fverts.shape[0]):
        phi, _ = mapping.bndelem.lbasis(X, k)  # (nq,)
        Y += ref[:, local[k]][:, :, None] * phi[None, None, :]
    x = mapping.G(X, find=find)
    err = np.abs(mapping.F(Y, tind) - x).max()
    scale = np.ptp(mesh.p, axis=1).max()
    if not err <= 1e-10 * scale:
        raise RuntimeError(f"facet Gauss points off their element faces by {err:.3g} m")
    normals = mapping.normals(Y, tind, find, mesh.t2f)
    phis = _vector_values(basis.elem, Y) if isinstance(basis.elem, ElementVector) else [
        np.array(basis.elem.gbasis(mapping, Y, j, tind=tind)[0]) for j in range(basis.Nbfun)
    ]
    dx = np.abs(mapping.detDG(X, find=find)) * np.broadcast_to(W, (len(find), W.shape[-1]))
    return x, normals, dx, phis, basis.element_dofs[:, tind]
