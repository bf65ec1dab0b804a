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
_CHUNK = 2000


def lame(youngs_modulus: float, poisson_ratio: float) -> tuple[float, float]:
    """Lame constants (lambda, mu), Pa, from E (Pa) and nu (3D, not plane stress)."""
    E, nu = youngs_modulus, poisson_ratio
    return E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), E / (2.0 * (1.0 + nu))


def vector_basis(mesh: MeshHex1 | MeshTet1, intorder: int | None = None) -> Basis:
    """The quadratic vector basis of ``mesh`` (20-node serendipity hex or 10-node tet).

    Its dof numbering is that of :func:`stiffness`. Building it evaluates all 3 x 20 shape
    functions at every quadrature point of every element (about 1 GB and 5 s on the gear
    body at the stiffness quadrature): for dof maps and facet loads alone use
    ``intorder=0`` (one point per element).
    """
    kind = "hex" if isinstance(mesh, MeshHex1) else "tet"
    element = ElementHexS2() if kind == "hex" else ElementTetP2()
    return Basis(mesh, ElementVector(element), intorder=INTORDER[kind] if intorder is None else intorder)


def stiffness(mesh: MeshHex1 | MeshTet1, youngs_modulus: float, poisson_ratio: float,
              intorder: int | None = None) -> sp.bsr_matrix:
    """Global stiffness matrix, N/m, of an isotropic body meshed by ``mesh``.

    The dofs are those of :func:`vector_basis` on the same mesh: dof 3 s + i is component i
    at scalar dof s (skfem's ``ElementVector`` numbering). Assembled in 3 x 3 node blocks:
    the element blocks of scalar dof pairs (s, t) are summed onto the pattern of distinct
    pairs by one sort of the pair keys and ``bincount`` per block component, which needs
    about a ninth of the index memory of a dof-level COO.

    intorder : quadrature order (default :data:`INTORDER` of the mesh kind)
    returns : (N, N) BSR with 3 x 3 blocks, symmetric, sorted indices
    """
    lam, mu = lame(youngs_modulus, poisson_ratio)
    kind = "hex" if isinstance(mesh, MeshHex1) else "tet"
    sb = Basis(mesh, ElementHexS2() if kind == "hex" else ElementTetP2(),
               intorder=INTORDER[kind] if intorder is None else intorder)
    grads = np.stack([phi[0].grad for phi in sb.basis])  # (nloc, 3, nel, nq)
    nloc = grads.shape[0]
    sdofs = sb.element_dofs  # (nloc, nel)
    ns = sb.N
    keys = (sdofs[:, None, :].astype(np.int64) * ns + sdofs[None, :, :]).transpose(2, 0, 1).ravel()  # (nel nloc^2,)
    pattern, slot = np.unique(keys, return_inverse=True)
    del keys
    blocks = np.zeros((9, len(pattern)))
    eye = np.eye(3)
    per = nloc * nloc
    for start in range(0, sb.nelems, _CHUNK):
        sl = slice(start, start + _CHUNK)
        g = np.ascontiguousarray(grads[:, :, sl, :].transpose(2, 3, 0, 1))  # (ne, nq, nloc, 3)
        w = sb.dx[sl]  # (ne, nq)
        ne, nq = w.shape
        gf = g.reshape(ne, nq, 3 * nloc)
        t = np.matmul(gf.transpose(0, 2, 1) * w[:, None, :], gf)  # (ne, 3nloc, 3nloc): G_ai G_bj
        t4 = t.reshape(ne, nloc, 3, nloc, 3)
        s = np.einsum("eaibi->eab", t4)  # grad a . grad b
        ke = lam * t4 + mu * t4.transpose(0, 1, 4, 3, 2) + mu * s[:, :, None, :, None] * eye[None, None, :, None, :]
        kb = ke.transpose(0, 1, 3, 2, 4).reshape(ne * per, 9)  # block (a, b), entry (i, j)
        where = slot[start * per:(start + ne) * per]
        for c in range(9):
            blocks[c] += np.bincount(where, weights=kb[:, c], minlength=len(pattern))
    rows, cols = np.divmod(pattern, ns)
    indptr = np.searchsorted(rows, np.arange(ns + 1))
    data = blocks.T.reshape(-1, 3, 3)
    return sp.bsr_matrix((data, cols, indptr), shape=(3 * ns, 3 * ns))


def upper_free(matrix: sp.spmatrix, free: np.ndarray) -> sp.csr_matrix:
    """Upper triangle (diagonal included) of ``matrix[free][:, free]`` as CSR with sorted
    columns and int32 indices (the input of a symmetric PARDISO factorization).

    matrix : (N, N) sparse, N = 3 n; read in its 3 x 3 block form
    free : (N,) bool, the dofs kept (in their order)
    """
    b = sp.bsr_matrix(matrix, blocksize=(3, 3))
    b.sort_indices()
    n_rows = b.shape[0] // 3
    counts = np.diff(b.indptr)
    brow = np.repeat(np.arange(n_rows), counts)
    bcol = b.indices.astype(np.int64)
    first = b.indptr[brow]  # first block of each block's row
    within = np.arange(len(bcol)) - first
    i = np.arange(3)[None, :, None]
    j = np.arange(3)[None, None, :]
    # position in row-major dof order: row block A, dof i, then its blocks in column order, j
    pos = 9 * first[:, None, None] + 3 * counts[brow][:, None, None] * i + 3 * within[:, None, None] + j
    r = np.empty(9 * len(bcol), dtype=np.int64)
    c = np.empty_like(r)
    v = np.empty(9 * len(bcol))
    r[pos.ravel()] = (3 * brow[:, None, None] + i + 0 * j).ravel()
    c[pos.ravel()] = (3 * bcol[:, None, None] + j + 0 * i).ravel()
    v[pos.ravel()] = b.data.ravel()
    keep = (r <= c) & free[r] & free[c]
    renumber = np.cumsum(free) - 1
    r, c, v = renumber[r[keep]], renumber[c[keep]], v[keep]
    n = int(free.sum())
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(np.bincount(r, minlength=n), out=indptr[1:])
    return sp.csr_matrix((v, c.astype(np.int32), indptr), shape=(n, n))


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
