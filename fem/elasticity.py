"""Linear elasticity on skfem bases: quadratic elements, a chosen quadrature, fast assembly.

The stiffness is the bilinear form of ``skfem.models.elasticity.linear_elasticity``,
``a(u, v) = int lambda div u div v + 2 mu eps(u):eps(v) dx``, evaluated on the skfem basis
(its shape-function gradients and quadrature weights) but contracted element by element
with batched matrix products instead of skfem's per-entry loop: same matrix (the tests
compare the two to round-off), about an order of magnitude faster on 20-node hexahedra.

Quadrature: skfem's default for ``ElementHexS2`` is 2 * maxdeg = 8 (125 points). The
20-node hexahedron's stiffness integrand on a trilinear map is not polynomial, so no rule
is exact; we use ``intorder = 4`` (27 points, 3 x 3 x 3 Gauss, the standard full rule for
quadratic hexahedra: no spurious zero-energy modes). The 8-point reduced rule is faster
but has zero-energy modes; it is not offered. Tetrahedra are affine, so 4 (11 points,
exact for the degree-2 integrand of P2) is exact.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from skfem import Basis, ElementHexS2, ElementTetP2, ElementVector, MeshHex1, MeshTet1

#: Quadrature order per mesh kind (see the module docstring).
INTORDER: dict[str, int] = {"hex": 4, "tet": 2}

#: Elements assembled per batch (bounds the temporary memory).
_CHUNK = 4000


def lame(youngs_modulus: float, poisson_ratio: float) -> tuple[float, float]:
    """Lame constants (lambda, mu), Pa, from E (Pa) and nu (3D, not plane stress)."""
    E, nu = youngs_modulus, poisson_ratio
    return E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), E / (2.0 * (1.0 + nu))


def vector_basis(mesh: MeshHex1 | MeshTet1, intorder: int | None = None) -> Basis:
    """The quadratic vector basis of ``mesh`` (20-node serendipity hex or 10-node tet)."""
    kind = "hex" if isinstance(mesh, MeshHex1) else "tet"
    element = ElementHexS2() if kind == "hex" else ElementTetP2()
    return Basis(mesh, ElementVector(element), intorder=INTORDER[kind] if intorder is None else intorder)


def stiffness(basis: Basis, youngs_modulus: float, poisson_ratio: float) -> sp.csr_matrix:
    """Global stiffness matrix, N/m, of an isotropic body on a vector ``basis``.

    basis : skfem Basis of an ``ElementVector`` (local dof 3 a + i is component i of
        scalar shape function a), as from :func:`vector_basis`
    returns : (N, N) CSR, symmetric
    """
    lam, mu = lame(youngs_modulus, poisson_ratio)
    scalar = basis.elem.elem
    sb = Basis(basis.mesh, scalar, quadrature=basis.quadrature)
    grads = np.stack([phi[0].grad for phi in sb.basis])  # (nloc, 3, nel, nq)
    nloc = grads.shape[0]
    dofs = basis.element_dofs  # (3 nloc, nel)
    rows, cols, vals = [], [], []
    eye = np.eye(3)
    for start in range(0, basis.nelems, _CHUNK):
        sl = slice(start, start + _CHUNK)
        g = np.ascontiguousarray(grads[:, :, sl, :].transpose(2, 3, 0, 1))  # (ne, nq, nloc, 3)
        w = basis.dx[sl]  # (ne, nq)
        ne, nq = w.shape
        gf = g.reshape(ne, nq, 3 * nloc)
        t = np.matmul(gf.transpose(0, 2, 1) * w[:, None, :], gf)  # (ne, 3nloc, 3nloc): G_ai G_bj
        t4 = t.reshape(ne, nloc, 3, nloc, 3)
        s = np.einsum("eaibi->eab", t4)  # grad a . grad b
        ke = lam * t4 + mu * t4.transpose(0, 1, 4, 3, 2) + mu * s[:, :, None, :, None] * eye[None, None, :, None, :]
        d = dofs[:, sl]
        rows.append(np.repeat(d.T, 3 * nloc, axis=1).ravel())
        cols.append(np.tile(d.T, (1, 3 * nloc)).ravel())
        vals.append(ke.reshape(ne, -1).ravel())
    n = basis.N
    k = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)).tocsr()
    k.sum_duplicates()
    return k


def rigid_body_modes(points: np.ndarray) -> np.ndarray:
    """The six rigid-body displacement fields at ``points``.

    points : (n, 3) float, m
    returns : (3 n, 6) float, dof 3 p + i (translations, then rotations about x, y, z)
    """
    n = len(points)
    modes = np.zeros((n, 3, 6))
    modes[:, :, :3] = np.eye(3)[None]
    x, y, z = points.T
    modes[:, 1, 3], modes[:, 2, 3] = -z, y
    modes[:, 0, 4], modes[:, 2, 4] = z, -x
    modes[:, 0, 5], modes[:, 1, 5] = -y, x
    return modes.reshape(3 * n, 6)
