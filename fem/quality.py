"""Element validity: scaled Jacobians of quadrilateral sections and hexahedral meshes.

The scaled Jacobian of a map x(xi) at a point is det(J) / (|J_1| |J_2| |J_3|) (columns of
J = dx/dxi; in 2D det / (|J_1| |J_2|)): 1 for a cube's right angles, 0 where the element
degenerates, negative where it folds (its map is no longer one-to-one). A folded element
integrates |det J| in skfem without complaint, so a fold is a silently wrong stiffness:
:func:`check_hexahedra` refuses it. For a trilinear hexahedron J varies over the element;
we sample it at the 8 corners (where J's columns are the three edges meeting there) and at
the 27 Gauss points of the stiffness quadrature.

CalculiX rejects a mesh with such an element; before this check, the 20/20 paper pinion
had 52 of them in its fillets (worst corner -0.94), making up most of ||K||.
"""

from __future__ import annotations

import numpy as np
from skfem import Mesh
from skfem.quadrature import get_quadrature

#: Gauss order of the points sampled (that of the hexahedral stiffness integration).
_INTORDER = 4


def quad_corner_quality(points: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """(m,) smallest scaled corner Jacobian of each counter-clockwise quad (1 square, <= 0 folded).

    points : (n, 2) m; quads : (m, 4) int, counter-clockwise corner order
    """
    p = points[quads]
    a = np.roll(p, -1, axis=1) - p
    b = np.roll(p, 1, axis=1) - p
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    norms = np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1)
    return np.min(cross / np.where(norms > 0, norms, 1.0), axis=1)


def scaled_jacobians(mesh: Mesh) -> np.ndarray:
    """(nel,) smallest scaled Jacobian of each element over its corners and Gauss points.

    mesh : skfem MeshHex1 or MeshTet1 (linear geometry; a tetrahedron's J is constant)
    The sign is taken relative to the mesh's orientation (the sign of det J at the centre
    of most elements), so a valid mesh gives values in (0, 1] whatever its vertex order.
    """
    mapping = mesh._mapping()
    gauss, _ = get_quadrature(mesh.refdom, _INTORDER)
    centre = mesh.elem.doflocs.mean(axis=0)[:, None]
    ref = np.hstack([gauss, mesh.elem.doflocs.T, centre])
    jac = np.moveaxis(mapping.DF(ref), (0, 1), (-2, -1))  # (nel, nq, 3, 3)
    det = np.linalg.det(jac)
    scaled = det / np.prod(np.linalg.norm(jac, axis=-2), axis=-1)
    orientation = 1.0 if np.median(det[:, -1]) >= 0.0 else -1.0
    return (orientation * scaled).min(axis=1)


def folded_elements(scaled: np.ndarray, tolerance: float = 0.0) -> np.ndarray:
    """Indices of elements whose smallest scaled Jacobian is at most ``tolerance``."""
    return np.flatnonzero(scaled <= tolerance)
