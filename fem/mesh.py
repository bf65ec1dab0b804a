"""Helical solids meshed by gmsh: a transverse outline swept along the face width with a twist.

Two element layouts, one refinement parameter each way:

- ``"hex"``: the 2D outline is meshed with quadrilaterals (recombined), then extruded in
  structured layers with a combined translation and rotation (gmsh ``geo.twist``), so the
  mesh follows the helix exactly and nodes sit on constant-z layers;
- ``"tet"``: the same twisted solid meshed with unstructured tetrahedra.

The meshes are linear in geometry (corner nodes on the true surfaces); the quadratic
fields live in the finite element (20-node serendipity hexahedra, 10-node tetrahedra) that
:mod:`fem.elasticity` puts on them. Every outline curve becomes a physical group (its
lateral surface), plus the two end faces ``face_minus`` (z = -b/2) and ``face_plus``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import gmsh
import meshio
import numpy as np
from skfem import MeshHex1, MeshTet1
from skfem.io.meshio import from_meshio

from fem.gmsh_session import gmsh_session

CurveKind = Literal["spline", "line", "arc"]
MeshKind = Literal["hex", "tet"]
MESH_KINDS: tuple[str, ...] = ("hex", "tet")


@dataclass(frozen=True)
class Outline:
    """A closed transverse outline (z = 0 section), counter-clockwise, as labelled curves.

    curves : tuple of (k_i, 2) float arrays, m; curve i ends where curve i + 1 starts,
        the last ends where the first starts
    kinds : "spline" (through the points), "line" (two points) or "arc" (circle arc about
        the origin from the first to the last point) per curve
    groups : physical group name per curve (several curves may share one)
    sizes : target element size per curve, m (interpolated along and into the section)
    """

    curves: tuple[np.ndarray, ...]
    kinds: tuple[CurveKind, ...]
    groups: tuple[str, ...]
    sizes: tuple[float, ...]

    def __post_init__(self) -> None:
        n = len(self.curves)
        if not (len(self.kinds) == len(self.groups) == len(self.sizes) == n) or n < 3:
            raise ValueError("outline: curves, kinds, groups and sizes must have the same length >= 3")
        for a, b in zip(self.curves, self.curves[1:] + self.curves[:1]):
            if not np.allclose(a[-1], b[0], rtol=0.0, atol=1e-12):
                raise ValueError("outline: curves are not connected end to start")


@dataclass(frozen=True)
class BodyMesh:
    """A meshed solid.

    mesh : skfem MeshHex1 or MeshTet1 (linear geometry), points in m,
        ``mesh.boundaries`` maps each physical group name to its boundary facets
    kind : "hex" or "tet"
    """

    mesh: MeshHex1 | MeshTet1
    kind: str

    def facets(self, group: str) -> np.ndarray:
        """Boundary facet indices of physical group ``group``."""
        return np.asarray(self.mesh.boundaries[group])

    def to_meshio(self) -> meshio.Mesh:
        """The volume mesh with one ``group`` cell block per physical surface (for .msh/.vtu)."""
        m = self.mesh
        volume = "hexahedron" if self.kind == "hex" else "tetra"
        t = m.t.T
        if self.kind == "hex":
            from skfem.io.meshio import HEX_MAPPING

            t = t[:, HEX_MAPPING[:8]]
        facet_type = "quad" if self.kind == "hex" else "triangle"
        cells = [meshio.CellBlock(volume, t)]
        tags = [np.zeros(len(t), dtype=np.int32)]
        for k, name in enumerate(sorted(m.boundaries), start=1):
            f = m.facets[:, self.facets(name)].T
            if self.kind == "hex":
                f = _quad_cycle(m.p, f)
            cells.append(meshio.CellBlock(facet_type, f))
            tags.append(np.full(len(f), k, dtype=np.int32))
        field_data = {name: np.array([k, 2]) for k, name in enumerate(sorted(m.boundaries), start=1)}
        field_data["body"] = np.array([0, 3])
        return meshio.Mesh(m.p.T, cells, cell_data={"gmsh:physical": tags}, field_data=field_data)


def _quad_cycle(p: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """Quadrilateral facets (n, 4) reordered to go round their perimeter (skfem sorts them)."""
    c = p[:, quads].mean(axis=2)  # (3, n)
    v = p[:, quads] - c[:, :, None]  # (3, n, 4)
    e1 = v[:, :, 0]
    nrm = np.cross(v[:, :, 0].T, v[:, :, 1].T).T
    nrm = np.where(np.linalg.norm(nrm, axis=0) > 0, nrm, np.cross(v[:, :, 0].T, v[:, :, 2].T).T)
    e2 = np.cross(nrm.T, e1.T).T
    ang = np.arctan2(np.einsum("in,ink->nk", e2, v), np.einsum("in,ink->nk", e1, v))
    return np.take_along_axis(quads, np.argsort(ang, axis=1), axis=1)


def _rotate(xy: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return xy @ np.array([[c, s], [-s, c]])


def mesh_solid(
    outline: Outline,
    face_width: float,
    twist: float,
    layers: int,
    kind: MeshKind = "hex",
) -> BodyMesh:
    """Mesh the outline swept from z = -b/2 to +b/2 while rotating by ``twist`` about +z.

    face_width : b, m
    twist : rotation of the z = +b/2 section relative to z = -b/2, rad (|twist| < pi);
        the z = 0 section is the outline itself
    layers : element layers along the face width ("hex"); for "tet" the axial size follows
        the outline sizes and ``layers`` caps it at b / layers
    """
    if kind not in MESH_KINDS:
        raise ValueError(f"mesh kind must be one of {MESH_KINDS}, got {kind!r}")
    if not abs(twist) < np.pi:
        raise ValueError("twist must be below pi in magnitude")
    with gmsh_session("solid"):
        geo = gmsh.model.geo
        start = -0.5 * twist
        tags: list[int] = []
        first_point: int | None = None
        prev_point: int | None = None
        centre = geo.addPoint(0.0, 0.0, -0.5 * face_width)
        for i, (pts, ck, size) in enumerate(zip(outline.curves, outline.kinds, outline.sizes)):
            p = _rotate(np.asarray(pts, dtype=float), start)
            ids = [prev_point] if prev_point is not None else []
            last = len(p) - 1
            for j in range(len(ids), len(p)):
                if i == len(outline.curves) - 1 and j == last:
                    ids.append(first_point)
                    break
                ids.append(geo.addPoint(p[j, 0], p[j, 1], -0.5 * face_width, size))
            if first_point is None:
                first_point = ids[0]
            prev_point = ids[-1]
            if ck == "line":
                tags.append(geo.addLine(ids[0], ids[-1]))
            elif ck == "arc":
                tags.append(geo.addCircleArc(ids[0], centre, ids[-1]))
            else:
                tags.append(geo.addSpline(ids))
        loop = geo.addCurveLoop(tags)
        surface = geo.addPlaneSurface([loop])
        hex_layers = kind == "hex"
        out = geo.twist(
            [(2, surface)], 0.0, 0.0, -0.5 * face_width, 0.0, 0.0, face_width, 0.0, 0.0, 1.0, twist,
            numElements=[layers] if hex_layers else [], recombine=hex_layers,
        )
        geo.synchronize()
        top, volume, lateral = out[0][1], out[1][1], [t for d, t in out[2:] if d == 2]
        if len(lateral) != len(tags):
            raise RuntimeError("gmsh twist returned an unexpected number of lateral surfaces")
        for name in dict.fromkeys(outline.groups):
            members = [s for s, g in zip(lateral, outline.groups) if g == name]
            gmsh.model.addPhysicalGroup(2, members, name=name)
        gmsh.model.addPhysicalGroup(2, [surface], name="face_minus")
        gmsh.model.addPhysicalGroup(2, [top], name="face_plus")
        gmsh.model.addPhysicalGroup(3, [volume], name="body")
        opt = gmsh.option.setNumber
        opt("Mesh.MeshSizeExtendFromBoundary", 1)
        opt("Mesh.MeshSizeFromPoints", 1)
        opt("Mesh.MeshSizeFromCurvature", 0)
        if hex_layers:
            opt("Mesh.RecombineAll", 1)
            opt("Mesh.Algorithm", 8)  # frontal-Delaunay for quads
            opt("Mesh.RecombinationAlgorithm", 3)  # blossom full-quad: no triangles left
            opt("Mesh.SubdivisionAlgorithm", 0)
        else:
            opt("Mesh.MeshSizeMax", face_width / layers)
            opt("Mesh.Algorithm3D", 10)  # HXT
        gmsh.model.mesh.generate(3)
        return _collect(kind, volume)


def _collect(kind: str, volume: int) -> BodyMesh:
    """Read the generated mesh out of gmsh into skfem with its physical groups."""
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    index = np.zeros(int(node_tags.max()) + 1, dtype=np.int64)
    index[node_tags.astype(np.int64)] = np.arange(len(node_tags))
    points = coords.reshape(-1, 3)
    vol_type = 5 if kind == "hex" else 4
    fac_type = 3 if kind == "hex" else 2
    nper = 8 if kind == "hex" else 4
    types = set(gmsh.model.mesh.getElementTypes(3, volume))
    if types != {vol_type}:
        raise RuntimeError(f"gmsh produced element types {sorted(types)} for a {kind} mesh (check the outline and sizes)")
    _, enodes = gmsh.model.mesh.getElementsByType(vol_type, volume)
    cells = [meshio.CellBlock("hexahedron" if kind == "hex" else "tetra", index[enodes.astype(np.int64)].reshape(-1, nper))]
    sets: dict[str, list[np.ndarray | None]] = {}
    blocks: list[np.ndarray] = []
    for dim, ptag in gmsh.model.getPhysicalGroups(2):
        name = gmsh.model.getPhysicalName(dim, ptag)
        conn = [
            gmsh.model.mesh.getElementsByType(fac_type, ent)[1]
            for ent in gmsh.model.getEntitiesForPhysicalGroup(dim, ptag)
        ]
        nf = 4 if kind == "hex" else 3
        conn_arr = index[np.concatenate(conn).astype(np.int64)].reshape(-1, nf)
        blocks.append(conn_arr)
        sets[name] = [None, np.arange(len(conn_arr))]
    offsets = np.cumsum([0] + [len(b) for b in blocks])
    facet_type = "quad" if kind == "hex" else "triangle"
    cells.append(meshio.CellBlock(facet_type, np.concatenate(blocks)))
    cell_sets = {
        name: [np.array([], dtype=np.int64), np.arange(offsets[k], offsets[k + 1])]
        for k, name in enumerate(sets)
    }
    used = np.unique(cells[0].data)
    renumber = np.full(len(points), -1, dtype=np.int64)
    renumber[used] = np.arange(len(used))
    cells = [meshio.CellBlock(c.type, renumber[c.data]) for c in cells]
    m = meshio.Mesh(points[used], cells, cell_sets=cell_sets)
    return BodyMesh(mesh=from_meshio(m, ignore_orientation=True), kind=kind)
