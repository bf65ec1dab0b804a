"""Stress recovery at surface points of an FE body, and the fillet stress influence of a gear.

Recovery (pure functions of the mesh, its basis and a displacement block):

- the stress of a quadratic element is sampled where it is most accurate and extrapolated
  to the element's corner nodes: for 20-node hexahedra the 2 x 2 x 2 Gauss points (the
  superconvergent points of the quadratic serendipity element), extrapolated by the
  trilinear polynomial through them; for 10-node tetrahedra on affine cells the strain is
  linear, so its value at the corner is that extrapolation already;
- the corner values of all elements sharing a node are averaged (nodal averaging).

This is the usual Gauss-point extrapolation of FE codes; it converges at the surface where
the raw element values at the surface do not (tests/test_fem_stress.py: cantilever root
stress 6 F L / (b h^2), a plate with a hole against Howland's K_t).

Only tangential components are kept: on a traction-free surface the stress is a plane
state in the tangent plane, given by sigma_tt, sigma_ll, sigma_tl in the frame
(t, l, n) of each point (t along the transverse profile, l = n x t, n the outward normal).
Everything is linear in the displacement, so the recovery is one sparse operator
``R (3 P, N)`` applied to the whole block of unit-load solutions.

Fillet influence: the corner nodes of the ``drive_fillet`` and ``coast_fillet`` groups of
teeth -m..m, with their tooth offset, radius and z; ``stress[p, c, j]`` (Pa/N) is
component c of point p under unit load j of the loaded flank of tooth 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from asymgear.fem.record import ArrayRecord, mirror_order
from asymgear.geometry.errors import InputError

if TYPE_CHECKING:  # the recovery needs the FE packages; the records (read by ltca) do not
    import scipy.sparse as sp
    from skfem import Basis

    from asymgear.fem.mesh import BodyMesh

#: Fillet groups of the body mesh and the side code stored per point.
SIDES = ("drive", "coast")
#: Tangential stress components kept per point (frame t, l, n: module docstring).
COMPONENTS = ("tt", "ll", "tl")


def _sampling(mesh) -> tuple[np.ndarray, np.ndarray]:
    """Reference sample points (3, ns) and the extrapolation matrix (ncorner, ns) to the corners."""
    from skfem import MeshHex1

    corners = np.asarray(mesh.elem.doflocs, dtype=float)  # (nc, 3) reference vertices
    if isinstance(mesh, MeshHex1):
        a = 0.5 / math.sqrt(3.0)
        g1 = np.array([0.5 - a, 0.5 + a])
        gauss = np.array(np.meshgrid(g1, g1, g1, indexing="ij")).reshape(3, -1)  # (3, 8)

        def lagrange(x: np.ndarray, k: int) -> np.ndarray:
            other = g1[1 - k]
            return (x - other) / (g1[k] - other)

        side = (gauss > 0.5).astype(int)  # which of the two 1D points each sample is
        weights = np.ones((len(corners), gauss.shape[1]))
        for d in range(3):
            weights *= lagrange(corners[:, d][:, None], side[d][None, :])
        return gauss, weights
    return corners.T.copy(), np.eye(len(corners))


def recovery_operator(
    basis: Basis, nodes: np.ndarray, frames: np.ndarray, youngs_modulus: float, poisson_ratio: float
) -> sp.csr_matrix:
    """Sparse ``R (3 P, N)``: tangential stresses (Pa) at mesh vertices from the dof vector (m).

    basis : vector basis of the body (local dof 3 a + i = component i of scalar function a)
    nodes : (P,) int mesh vertex indices
    frames : (P, 3, 3) float, rows t, l, n (unit vectors) of each point
    Row 3 p + c is component :data:`COMPONENTS` [c] of point p, Gauss-point extrapolated and
    averaged over the elements that share the vertex.
    """
    import scipy.sparse as sp
    from skfem import Basis

    from asymgear.fem.elasticity import lame

    mesh = basis.mesh
    nodes = np.asarray(nodes, dtype=np.int64)
    where = np.full(mesh.p.shape[1], -1, dtype=np.int64)
    where[nodes] = np.arange(len(nodes))
    hit = where[mesh.t] >= 0  # (nc, nel)
    corner, elem = np.nonzero(hit)
    point = where[mesh.t[corner, elem]]
    used, local_elem = np.unique(elem, return_inverse=True)
    sample, extrap = _sampling(mesh)
    sb = Basis(mesh, basis.elem.elem, quadrature=(sample, np.ones(sample.shape[1])), elements=used)
    grads = np.stack([phi[0].grad for phi in sb.basis])  # (nloc, 3, nused, ns)
    # gradient of each scalar shape function at the corner of each (point, element) pair
    g = np.einsum("ajes,cs->ecaj", grads, extrap)  # (nused, nc, nloc, 3)
    g = g[local_elem, corner]  # (npairs, nloc, 3)
    lam, mu = lame(youngs_modulus, poisson_ratio)
    f = frames[point]  # (npairs, 3, 3)
    t, l = f[:, 0], f[:, 1]
    gt = np.einsum("paj,pj->pa", g, t)
    gl = np.einsum("paj,pj->pa", g, l)
    # coefficient of dof (a, i): sigma_tt = lam div + 2 mu t_i (t . grad phi_a), etc.
    coef = np.stack([
        lam * g + 2.0 * mu * t[:, None, :] * gt[:, :, None],
        lam * g + 2.0 * mu * l[:, None, :] * gl[:, :, None],
        mu * (t[:, None, :] * gl[:, :, None] + l[:, None, :] * gt[:, :, None]),
    ], axis=1)  # (npairs, 3, nloc, 3)
    count = np.bincount(point, minlength=len(nodes)).astype(float)
    coef /= count[point][:, None, None, None]
    dofs = basis.element_dofs[:, elem].T.reshape(len(elem), -1, 3)  # (npairs, nloc, 3)
    rows = (3 * point[:, None] + np.arange(3)[None, :])[:, :, None, None]
    rows = np.broadcast_to(rows, coef.shape)
    cols = np.broadcast_to(dofs[:, None, :, :], coef.shape)
    return sp.csr_matrix((coef.ravel(), (rows.ravel(), cols.ravel())), shape=(3 * len(nodes), basis.N))


def surface_nodes(body: BodyMesh, group: str) -> tuple[np.ndarray, np.ndarray]:
    """Corner nodes of a boundary group and their outward unit normals (area-weighted mean of
    the facets around each node): (nodes (P,) int, normals (P, 3))."""
    mesh = body.mesh
    facets = np.asarray(mesh.boundaries.get(group, []), dtype=np.int64)
    if len(facets) == 0:
        raise InputError("fem.stress", f"the body has no {group} surface: stress recovery needs it (a gear body with fillets)")
    verts = mesh.facets[:, facets]  # (nv, nf)
    p = mesh.p[:, verts]  # (3, nv, nf)
    if verts.shape[0] == 4:
        # skfem sorts quad vertices; the diagonals of any ordering span the same plane
        c = p.mean(axis=1, keepdims=True)
        d = p - c
        n = np.zeros((3, p.shape[2]))
        for i in range(4):
            n += np.cross(d[:, i].T, d[:, (i + 1) % 4].T).T
        n = np.where(np.sum(n * n, axis=0) > 0, n, np.cross((p[:, 2] - p[:, 0]).T, (p[:, 3] - p[:, 1]).T).T)
    else:
        n = np.cross((p[:, 1] - p[:, 0]).T, (p[:, 2] - p[:, 0]).T).T
    inside = mesh.p[:, mesh.t[:, mesh.f2t[0, facets]]].mean(axis=1)
    n *= np.sign(np.sum(n * (p.mean(axis=1) - inside), axis=0))
    nodes, inverse = np.unique(verts.ravel(), return_inverse=True)
    acc = np.zeros((len(nodes), 3))
    np.add.at(acc, inverse, np.repeat(n.T[None], verts.shape[0], axis=0).reshape(-1, 3))
    return nodes, acc / np.linalg.norm(acc, axis=1, keepdims=True)


def tangent_frames(normals: np.ndarray) -> np.ndarray:
    """(P, 3, 3) rows t, l, n: t = e_z x n normalized (along the transverse profile), l = n x t."""
    n = np.asarray(normals, dtype=float)
    t = np.cross(np.array([0.0, 0.0, 1.0]), n)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    return np.stack([t, np.cross(n, t), n], axis=1)


def principal(stress: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Largest and smallest principal stress (Pa) of tangential states ``stress (..., 3)``
    (components :data:`COMPONENTS`)."""
    s = np.asarray(stress)
    mean = 0.5 * (s[..., 0] + s[..., 1])
    radius = np.hypot(0.5 * (s[..., 0] - s[..., 1]), s[..., 2])
    return mean + radius, mean - radius


@dataclass(frozen=True)
class StressInfluence(ArrayRecord):
    """Fillet stress per unit load on one gear body (module docstring), SI.

    gear : "pinion" or "gear"; loaded_flank : the flank the unit loads act on ("drive" or "coast")
    points : (P, 3) m, each point in its own tooth's frame (turned back by its tooth offset
        and by the helix to z = 0: x, y of the transverse profile of tooth 0; z kept)
    tooth : (P,) int tooth offset; side : (P,) int index into :data:`SIDES`
    stress : (P, 3, np) Pa/N, components :data:`COMPONENTS` at point p under unit inward load j
        (the grid points of that flank's :class:`asymgear.fem.compliance.Compliance`, j = ir nz + iz)
        on tooth 0
    """

    gear: str
    loaded_flank: str
    points: np.ndarray
    tooth: np.ndarray
    side: np.ndarray
    stress: np.ndarray

    DTYPES = {"points": float, "tooth": int, "side": int, "stress": float}

    def seen_mirrored(self, axial: np.ndarray) -> "StressInfluence":
        """The same influence seen from the gear turned by pi about tooth 0's centre line (the
        loaded view of a coast flank, :mod:`asymgear.ltca.flanks`): points x -> -x, z -> -z in their
        tooth's frame, tooth offsets k -> -k, load grid points in the mirrored order
        (:func:`mirror_order` of the load grid's ``axial`` positions, m). The fillets and the
        loaded flank keep their names (the coast fillet stays the coast fillet), and the
        tangential components do not change: the frame (t, l, n) of a point turns with it
        except that t and l both change sign."""
        order = mirror_order(axial, self.stress.shape[-1])
        return replace(self, points=self.points * np.array([-1.0, 1.0, -1.0]), tooth=-self.tooth,
                       stress=self.stress[..., order])

    def aligned(self, side: str) -> "FilletField":
        """The influence of fillet ``side`` on every tooth offset, on the nodes of tooth 0.

        Each tooth's fillet nodes form a grid of profile nodes x layers (the same z levels on
        every tooth); the profile position is the normalized arc length along the fillet
        from the root circle up, and other teeth are interpolated linearly in it onto the
        nodes of tooth 0 (the identical fillets of teeth -1..1 match node for node).
        Raises InputError for an unknown side, a body without that fillet, or fillet nodes
        that are not in layers (the ``tet`` mesh).
        """
        if side not in SIDES:
            raise InputError("strength.flank", f"unknown fillet {side!r}: must be one of {', '.join(SIDES)}")
        on = self.side == SIDES.index(side)
        if not np.any(on & (self.tooth == 0)):
            raise InputError("fem.stress", f"the {self.gear} has no {side} fillet points on tooth 0")
        offsets = np.unique(self.tooth[on])
        ref = _profile_grid(self.points[on & (self.tooth == 0)])
        field = np.empty((len(offsets), len(ref.arc), len(ref.z)) + self.stress.shape[1:])
        for k, off in enumerate(offsets):
            sel = np.flatnonzero(on & (self.tooth == off))
            grid = _profile_grid(self.points[sel])
            if len(grid.z) != len(ref.z) or not np.allclose(grid.z, ref.z, rtol=0.0, atol=1e-12):
                raise InputError("fem.element", "fillet stress needs the same element layers on every tooth (hex mesh)")
            values = self.stress[sel][grid.order].reshape((len(grid.arc), len(grid.z)) + self.stress.shape[1:])
            j = np.clip(np.searchsorted(grid.arc, ref.arc, side="right") - 1, 0, len(grid.arc) - 2)
            t = ((ref.arc - grid.arc[j]) / (grid.arc[j + 1] - grid.arc[j]))[:, None, None, None]
            field[k] = (1.0 - t) * values[j] + t * values[j + 1]
        return FilletField(side, offsets, ref.radius, ref.z, field)


@dataclass(frozen=True)
class _ProfileGrid:
    order: np.ndarray  # point order: profile node major, layer minor
    arc: np.ndarray  # (R,) normalized arc length from the root circle up
    radius: np.ndarray  # (R,) m
    z: np.ndarray  # (Z,) m


def _profile_grid(points: np.ndarray) -> _ProfileGrid:
    """Sort fillet points (own-tooth frame) into profile nodes x layers."""
    z_levels, layer = np.unique(np.round(points[:, 2], 12), return_inverse=True)
    radius = np.hypot(points[:, 0], points[:, 1])
    n_layers = len(z_levels)
    if len(points) % n_layers or np.any(np.bincount(layer) != len(points) // n_layers) or len(points) == n_layers:
        raise InputError("fem.element", "fillet stress needs fillet nodes in element layers (the hex mesh, fem.element = \"hex\")")
    # layer major, radius minor, then transposed to profile node major
    order = np.lexsort((radius, layer)).reshape(n_layers, -1).T.ravel()
    xy = points[order, :2].reshape(-1, n_layers, 2)[:, 0]
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    return _ProfileGrid(order, arc / arc[-1], np.hypot(xy[:, 0], xy[:, 1]), points[order[:n_layers], 2])


@dataclass(frozen=True)
class FilletField:
    """Influence of one fillet on the nodes of tooth 0, for every tooth offset.

    side : "drive" or "coast"; offsets : (no,) int
    radius : (R,) m of the profile nodes (root circle up); z : (Z,) m of the layers
    stress : (no, R, Z, 3, np) Pa/N: components at node (r, z) of tooth offsets[k] under unit load j on tooth 0
    """

    side: str
    offsets: np.ndarray
    radius: np.ndarray
    z: np.ndarray
    stress: np.ndarray


@dataclass(frozen=True)
class FilletPoints:
    """Fillet corner nodes of the measured teeth: vertex index, frame (t, l, n), tooth, side,
    position in the own-tooth frame."""

    nodes: np.ndarray
    frames: np.ndarray
    tooth: np.ndarray
    side: np.ndarray
    points: np.ndarray


def fillet_points(body: BodyMesh, teeth: int, twist_rate: float, max_offset: int) -> FilletPoints:
    """The fillet nodes of teeth -max_offset..max_offset of a gear body mesh.

    teeth : number of teeth z (tooth k is centred at pi/2 + k 2 pi / z at z = 0)
    twist_rate : rad/m, rotation of the section per unit z (the mesh's helix)
    """
    parts = []
    pitch = 2.0 * math.pi / teeth
    for code, side in enumerate(SIDES):
        nodes, normals = surface_nodes(body, f"{side}_fillet")
        x, y, z = body.mesh.p[:, nodes]
        rel = np.angle(np.exp(1j * (np.arctan2(y, x) - twist_rate * z - 0.5 * math.pi))) / pitch
        # tooth k's drive fillet spans k - 1/2 .. k pitches (x > 0 side), its coast fillet k .. k + 1/2
        tooth = (np.ceil(rel - 1e-9) if side == "drive" else np.floor(rel + 1e-9)).astype(int)
        keep = np.abs(tooth) <= max_offset
        turn = -(twist_rate * z + tooth * pitch)
        c, s = np.cos(turn), np.sin(turn)
        own = np.column_stack([c * x - s * y, s * x + c * y, z])
        parts.append((nodes[keep], normals[keep], tooth[keep], np.full(int(keep.sum()), code), own[keep]))
    nodes, normals, tooth, side, own = (np.concatenate(v) for v in zip(*parts))
    return FilletPoints(nodes, tangent_frames(normals), tooth, side, own)


@dataclass(frozen=True)
class FilletRecovery:
    """The fillet points of a body and their recovery operator, applied block by block.

    points : the fillet points (:func:`fillet_points`); operator : (3 P, N) sparse, Pa per m
    (:func:`recovery_operator`)
    """

    points: FilletPoints
    operator: sp.csr_matrix

    def stress(self, displacement: np.ndarray) -> np.ndarray:
        """(P, 3, c) tangential stresses, Pa (per N), of a displacement block (N, c), m (per N)."""
        return np.asarray(self.operator @ displacement).reshape(len(self.points.nodes), 3, -1)

    def influence(self, gear: str, stress: np.ndarray, loaded_flank: str = "drive") -> StressInfluence:
        """The :class:`StressInfluence` of ``gear`` from the stacked blocks (P, 3, np), Pa/N."""
        pts = self.points
        return StressInfluence(gear, loaded_flank, pts.points, pts.tooth, pts.side, stress)


def fillet_recovery(
    basis: Basis, body: BodyMesh, teeth: int, twist_rate: float, max_offset: int,
    youngs_modulus: float, poisson_ratio: float,
) -> FilletRecovery:
    """The recovery at the fillet points of teeth -max_offset..max_offset.

    teeth, twist_rate (rad/m), max_offset : see :func:`fillet_points`; E (Pa), nu of the body
    """
    pts = fillet_points(body, teeth, twist_rate, max_offset)
    return FilletRecovery(pts, recovery_operator(basis, pts.nodes, pts.frames, youngs_modulus, poisson_ratio))


def fillet_stress(
    gear: str, basis: Basis, body: BodyMesh, displacement: np.ndarray, teeth: int, twist_rate: float,
    max_offset: int, youngs_modulus: float, poisson_ratio: float, loaded_flank: str = "drive",
) -> StressInfluence:
    """Fillet stress influence from a solved displacement block (N, np) of unit loads (m/N),
    in one piece (:func:`fillet_recovery` for the block-wise use of the FE solve)."""
    rec = fillet_recovery(basis, body, teeth, twist_rate, max_offset, youngs_modulus, poisson_ratio)
    return rec.influence(gear, rec.stress(displacement), loaded_flank)
