"""Solids of a whole gear or a sector of teeth: a twisted prism of the transverse section.

The transverse outline is swept along the helix (turned by ``twist_rate * z`` about +z) and
triangulated as a watertight :class:`trimesh.Trimesh`: outer wall, bore wall (inner radius),
two end caps (rings between the outline and the bore at the same polar angles), and for a
sector the two radial end walls. Coordinates in m.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import trimesh

from asymgear.geometry.errors import InputError
from asymgear.geometry.gear import GearGeometry
from asymgear.geometry.involute import rotate


def sector_chain(gear: GearGeometry, offsets: Sequence[int], n_involute: int, n_fillet: int) -> np.ndarray:
    """Outer boundary of consecutive teeth ``offsets`` (int), clockwise, as one open chain (n, 2) m."""
    ks = sorted(set(int(k) for k in offsets), reverse=True)
    if ks != list(range(ks[0], ks[0] - len(ks), -1)) or len(ks) >= gear.teeth:
        raise InputError(f"{gear.name}.offsets", "a sector needs consecutive tooth offsets, fewer than the teeth")
    p = gear.profile(n_involute, n_fillet).points
    pitch_angle = 2 * math.pi / gear.teeth
    parts = [rotate(p if i == 0 else p[1:], k * pitch_angle) for i, k in enumerate(ks)]
    return np.concatenate(parts)


def solid_mesh(
    gear: GearGeometry,
    n_involute: int = 30,
    n_fillet: int = 12,
    n_axial: int = 11,
    offsets: Sequence[int] | None = None,
) -> trimesh.Trimesh:
    """Watertight triangulated solid of the whole gear (``offsets=None``) or of a tooth sector.

    n_involute, n_fillet : profile resolution per flank; n_axial : layers along the face width.
    A sector of teeth ``offsets`` is bounded by radial walls through the root-space middles.
    Vertices (n, 3) float, m; z in [-b/2, b/2].
    """
    closed = offsets is None
    chain = gear.outline(n_involute, n_fillet) if closed else sector_chain(gear, offsets, n_involute, n_fillet)
    angles = np.arctan2(chain[:, 1], chain[:, 0])
    step = np.diff(np.unwrap(angles))
    if np.any(step >= 0):
        raise InputError(f"{gear.name}.profile", "the outline is not star-shaped about the axis; cannot build its solid")
    inner = gear.inner_radius * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    z = np.linspace(-0.5 * gear.face_width, 0.5 * gear.face_width, n_axial)
    n = len(chain)
    # vertex (layer j, point i) at j * n + i: outer points first, then the bore
    vertices = np.concatenate([gear.sweep(c, z).transpose(1, 0, 2).reshape(-1, 3) for c in (chain, inner)])

    def vo(j: np.ndarray | int, i: np.ndarray | int) -> np.ndarray:
        return np.asarray(j) * n + np.asarray(i) % n

    def vi(j: np.ndarray | int, i: np.ndarray | int) -> np.ndarray:
        return n * n_axial + vo(j, i)

    seg = np.arange(n if closed else n - 1)
    faces = []
    for j in range(n_axial - 1):
        a, b, c, d = vo(j, seg), vo(j, seg + 1), vo(j + 1, seg + 1), vo(j + 1, seg)
        faces += [np.column_stack([a, d, c]), np.column_stack([a, c, b])]
        a, b, c, d = vi(j, seg), vi(j, seg + 1), vi(j + 1, seg + 1), vi(j + 1, seg)
        faces += [np.column_stack([a, b, c]), np.column_stack([a, c, d])]
    for j, flip in ((0, False), (n_axial - 1, True)):
        o0, o1, i0, i1 = vo(j, seg), vo(j, seg + 1), vi(j, seg), vi(j, seg + 1)
        tri = [np.column_stack([o0, o1, i0]), np.column_stack([o1, i1, i0])]
        faces += [t[:, ::-1] for t in tri] if flip else tri
    if not closed:
        for j in range(n_axial - 1):
            for i, flip in ((0, False), (n - 1, True)):
                quad = [np.array([[vo(j, i), vi(j, i), vi(j + 1, i)]]), np.array([[vo(j, i), vi(j + 1, i), vo(j + 1, i)]])]
                faces += [q[:, ::-1] for q in quad] if flip else quad
    return trimesh.Trimesh(vertices=vertices, faces=np.concatenate(faces), process=False)


def stl_bytes(mesh: trimesh.Trimesh, scale: float = 1e3) -> bytes:
    """Binary STL of ``mesh`` with coordinates times ``scale`` (default: m -> mm)."""
    scaled = mesh.copy()
    scaled.apply_scale(scale)
    return scaled.export(file_type="stl")
