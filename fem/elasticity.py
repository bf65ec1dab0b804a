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

The numba kernels here are cached on disk (``cache=True``, beside this file in __pycache__),
keyed by this file's stamp and holding the module's import name (``asymgear.fem...``).
"""

from __future__ import annotations

import numba
import numpy as np
import scipy.sparse as sp
from skfem import Basis, ElementHexS2, ElementTetP2, ElementVector, MeshHex1, MeshTet1
from skfem.quadrature import get_quadrature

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
    ``intorder=0``, one point per element, the reference centroid (skfem's own order-0
    rule has 8 points on a hexahedron, 8 times the memory for nothing).
    """
    kind = "hex" if isinstance(mesh, MeshHex1) else "tet"
    element = ElementVector(ElementHexS2() if kind == "hex" else ElementTetP2())
    if intorder == 0:
        return Basis(mesh, element, quadrature=_centroid_rule(kind))
    return Basis(mesh, element, intorder=INTORDER[kind] if intorder is None else intorder)


def _centroid_rule(kind: str) -> tuple[np.ndarray, np.ndarray]:
    """One-point quadrature at the reference element's centroid (points (3, 1), weights (1,))."""
    return np.full((3, 1), 0.5 if kind == "hex" else 0.25), np.array([1.0 if kind == "hex" else 1.0 / 6.0])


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
    elem = ElementHexS2() if kind == "hex" else ElementTetP2()
    points, weights = get_quadrature(mesh.refdom, INTORDER[kind] if intorder is None else intorder)
    mapping = mesh._mapping()
    # skfem's gbasis per shape function recomputes the inverse Jacobian each time: once here
    inv_jac = mapping.invDF(points)  # (3, 3, nel, nq)
    dx = np.abs(mapping.detDF(points)) * weights[None, :]  # (nel, nq), m^3
    nloc = len(elem.doflocs)
    ref_grads = np.stack([elem.lbasis(points, a)[1] for a in range(nloc)])  # (nloc, 3, nq)
    grads = np.einsum("ijeq,aiq->ajeq", inv_jac, ref_grads)  # (nloc, 3, nel, nq), 1/m
    del inv_jac
    dofs = Basis(mesh, elem, quadrature=_centroid_rule(kind))  # the scalar dof map
    sdofs = dofs.element_dofs  # (nloc, nel)
    ns = dofs.N
    keys = (sdofs[:, None, :].astype(np.int64) * ns + sdofs[None, :, :]).transpose(2, 0, 1).ravel()  # (nel nloc^2,)
    pattern, slot = np.unique(keys, return_inverse=True)
    del keys
    blocks = np.zeros((len(pattern), 3, 3))
    for start in range(0, mesh.t.shape[1], _CHUNK):
        sl = slice(start, start + _CHUNK)
        g = np.ascontiguousarray(grads[:, :, sl, :].transpose(2, 3, 0, 1))  # (ne, nq, nloc, 3)
        w = dx[sl]  # (ne, nq)
        ne, nq = w.shape
        gf = g.reshape(ne, nq, 3 * nloc)
        t = np.matmul(gf.transpose(0, 2, 1) * w[:, None, :], gf)  # (ne, 3nloc, 3nloc): G_ai G_bj
        _add_element_blocks(t, slot, start, lam, mu, blocks)
    rows, cols = np.divmod(pattern, ns)
    indptr = np.searchsorted(rows, np.arange(ns + 1))
    return sp.bsr_matrix((blocks, cols, indptr), shape=(3 * ns, 3 * ns))


@numba.njit(cache=True)
def _add_element_blocks(t: np.ndarray, slot: np.ndarray, first: int, lam: float, mu: float, blocks: np.ndarray) -> None:
    """Add the 3 x 3 node blocks of elements first.. into ``blocks`` (npattern, 3, 3).

    t : (ne, 3 nloc, 3 nloc), t[e, 3a + i, 3b + j] = int G_ai G_bj dx (shape-function
    gradients); block (a, b) of element e, entry (i, j), is
    lam t[a i, b j] + mu t[a j, b i] + mu (grad a . grad b) delta_ij, added at
    ``slot[(first + e) nloc^2 + a nloc + b]`` (one pass, no element-matrix temporaries).
    """
    ne, nloc = t.shape[0], t.shape[1] // 3
    for e in range(ne):
        base = (first + e) * nloc * nloc
        for a in range(nloc):
            for b in range(nloc):
                k = slot[base + a * nloc + b]
                dot = t[e, 3 * a, 3 * b] + t[e, 3 * a + 1, 3 * b + 1] + t[e, 3 * a + 2, 3 * b + 2]
                for i in range(3):
                    for j in range(3):
                        v = lam * t[e, 3 * a + i, 3 * b + j] + mu * t[e, 3 * a + j, 3 * b + i]
                        if i == j:
                            v += mu * dot
                        blocks[k, i, j] += v


def upper_free(matrix: sp.spmatrix, free: np.ndarray) -> sp.csr_matrix:
    """Upper triangle (diagonal included) of ``matrix[free][:, free]`` as CSR with sorted
    columns and int32 indices (the input of a symmetric PARDISO factorization).

    matrix : (N, N) sparse; free : (N,) bool, the dofs kept (in their order)
    """
    k = sp.csr_matrix(matrix)
    k.sort_indices()
    renumber = (np.cumsum(free) - 1).astype(np.int32)
    n = int(free.sum())
    data, cols, indptr = _upper_free_csr(k.indptr, k.indices, k.data, free, renumber, n)
    return sp.csr_matrix((data, cols, indptr), shape=(n, n))


@numba.njit(cache=True)
def _upper_free_csr(indptr: np.ndarray, indices: np.ndarray, data: np.ndarray, free: np.ndarray,
                    renumber: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(data, int32 columns, int32 indptr) of :func:`upper_free` from a sorted CSR, in two passes."""
    out_ptr = np.zeros(n + 1, dtype=np.int32)
    for r in range(len(indptr) - 1):
        if free[r]:
            for p in range(indptr[r], indptr[r + 1]):
                c = indices[p]
                if c >= r and free[c]:
                    out_ptr[renumber[r] + 1] += 1
    for i in range(n):
        out_ptr[i + 1] += out_ptr[i]
    out_data = np.empty(out_ptr[n], dtype=data.dtype)
    out_cols = np.empty(out_ptr[n], dtype=np.int32)
    for r in range(len(indptr) - 1):
        if free[r]:
            q = out_ptr[renumber[r]]
            for p in range(indptr[r], indptr[r + 1]):
                c = indices[p]
                if c >= r and free[c]:
                    out_data[q] = data[p]
                    out_cols[q] = renumber[c]
                    q += 1
    return out_data, out_cols, out_ptr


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
