"""Tooth compliance of a gear body: FE far field on a grid of the drive flank.

Method (after Andersson & Vedmar, J. Sound Vib. 260 (2003); Vijayakar's split of FE far
field and analytic near field):

1. A sector of teeth -m..m is meshed (:mod:`fem.sector`, :mod:`fem.mesh`), clamped at its
   inner radius (``support = "bore"``; ``"bore_and_cuts"`` also clamps the cut faces).
2. Load j is a uniform inward pressure of total force 1 N on tile j of tooth 0's drive
   flank (tiles: :class:`fem.sector.FlankGrid`). The tiles of tooth 0 are mesh-aligned, so
   the load integrates exactly. The displacement is measured with the same weights: the
   mean inward normal displacement over tile i of tooth k. Hence
   ``G_FE[k] = W_k^T K^-1 W_0`` and ``G_FE[0]`` is symmetric (Maxwell-Betti) to solver
   round-off.
3. The local (near-field) part of ``G_FE[0]`` is the Boussinesq half-space response of the
   same tiles (:mod:`fem.halfspace`, closed form, E and nu of the body); it is what a coarse
   mesh cannot resolve and what the contact model adds analytically. The result is the far
   field ``G[0] = G_FE[0] - G_hs`` (``G[k] = G_FE[k]`` for k != 0, other teeth have no
   near field). It converges under mesh refinement (the half-space part is exact, and the
   FE resolves the tile scale) and is smooth, so the ltca stage may interpolate it.

The LTCA must therefore add, for points of one contact on tooth 0, the half-space (or
Hertzian) approach of the local pressure, and nothing of it is in :class:`Compliance`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from fem.elasticity import stiffness, vector_basis
from fem.halfspace import patch_compliance
from fem.loads import SurfaceQuadrature, surface_quadrature
from fem.mesh import MESH_KINDS, BodyMesh, mesh_solid
from fem.sector import FlankGrid, SectorSizes, flank_grid, sector_outline
from fem.solvers import SOLVER_CHOICES
from fem.static import solve_fixed
from geometry import GearGeometry
from geometry.errors import InputError

SUPPORTS: tuple[str, ...] = ("bore", "bore_and_cuts")

#: Element sizes at refinement 1, in normal modules (see :class:`fem.sector.SectorSizes`).
SIZES_IN_MODULE = {"loaded_flank": 0.25, "loaded_tooth": 0.4, "measured": 0.6, "other": 1.0, "body": 3.0}
#: Axial element length at refinement 1, in normal modules (layers are whole per tile).
AXIAL_SIZE_IN_MODULE = 1.25
#: Gauss order on the loaded flank's facets (tile-aligned: load and measurement exact).
FLANK_INTORDER = 4
#: Profile resolution taken from the geometry for the outline splines (involute, fillet).
PROFILE_POINTS = (60, 20)


@dataclass(frozen=True)
class FemSettings:
    """Inputs of the FE model (the ``[fem]`` case section, SI).

    refinement : scales every element size by 1 / refinement (1 = default mesh)
    element : "hex" (20-node, structured twisted layers) or "tet" (10-node)
    solver : "auto", "pardiso" or "superlu"
    profile_points, axial_points : grid size nr x nz on the drive flank
    max_offset : tooth offsets -max_offset..max_offset are measured
    teeth_each_side : the sector holds teeth -m..m
    support : "bore" or "bore_and_cuts"
    """

    refinement: float = 1.0
    element: str = "hex"
    solver: str = "auto"
    profile_points: int = 12
    axial_points: int = 12
    max_offset: int = 2
    teeth_each_side: int = 3
    support: str = "bore"

    def check(self, teeth: int) -> None:
        """Raise InputError for settings that cannot be meshed for a gear of ``teeth``."""
        if self.element not in MESH_KINDS:
            raise InputError("fem.element", f"must be one of {', '.join(MESH_KINDS)}")
        if self.solver not in SOLVER_CHOICES:
            raise InputError("fem.solver", f"must be one of {', '.join(SOLVER_CHOICES)}")
        if self.support not in SUPPORTS:
            raise InputError("fem.support", f"must be one of {', '.join(SUPPORTS)}")
        if self.max_offset > self.teeth_each_side:
            raise InputError("fem.max_offset", f"{self.max_offset} exceeds fem.teeth_each_side = {self.teeth_each_side}")
        if 2 * self.teeth_each_side + 1 > teeth // 2:
            raise InputError("fem.teeth_each_side", f"a sector of {2 * self.teeth_each_side + 1} teeth is more than half of {teeth}")


@dataclass(frozen=True)
class Compliance:
    """FE far-field compliance of one gear body on its drive-flank grid (docs/CONTRACTS.md).

    gear : "pinion" or "gear"
    radii : (nr,) m; roll_angles : (nr,) rad (sqrt(r^2 - r_b^2) / r_b, drive base radius)
    axial : (nz,) m in [-b/2, b/2]
    offsets : (no,) int tooth offsets
    matrix : (no, np, np) m/N, np = nr nz, point i = ir nz + iz; matrix[k, i, j] = inward
        normal displacement at point i of tooth offsets[k] per newton inward at point j of
        tooth 0, far field only
    """

    gear: str
    radii: np.ndarray
    roll_angles: np.ndarray
    axial: np.ndarray
    offsets: np.ndarray
    matrix: np.ndarray

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Plain arrays (the gear name as a 0-d string array)."""
        return {
            "gear": np.str_(self.gear),
            "radii": self.radii,
            "roll_angles": self.roll_angles,
            "axial": self.axial,
            "offsets": self.offsets,
            "matrix": self.matrix,
        }

    @classmethod
    def from_arrays(cls, d: dict[str, np.ndarray]) -> "Compliance":
        """Inverse of :meth:`to_arrays`."""
        return cls(
            gear=str(d["gear"]),
            radii=np.asarray(d["radii"], dtype=float),
            roll_angles=np.asarray(d["roll_angles"], dtype=float),
            axial=np.asarray(d["axial"], dtype=float),
            offsets=np.asarray(d["offsets"], dtype=int),
            matrix=np.asarray(d["matrix"], dtype=float),
        )

    def diagonal(self) -> np.ndarray:
        """(nr, nz) m/N: point compliance of tooth 0 (matrix[offset 0] diagonal)."""
        k0 = int(np.flatnonzero(self.offsets == 0)[0])
        return np.diag(self.matrix[k0]).reshape(len(self.radii), len(self.axial))

    def point_compliance(self, radius: float, axial: float = 0.0) -> float:
        """Diagonal compliance interpolated (bilinear in roll radius and z) at a flank point, m/N."""
        d = self.diagonal()
        along_z = np.array([np.interp(axial, self.axial, row) for row in d])
        return float(np.interp(radius, self.radii, along_z))


@dataclass(frozen=True)
class FemRun:
    """A computed compliance and what it took.

    compliance : the result; body : the mesh; grid : the flank grid
    dofs, elements : model size; solver : backend used
    mesh_s, assemble_s, factor_s, solve_s : wall seconds of each phase
    """

    compliance: Compliance
    body: BodyMesh
    grid: FlankGrid
    dofs: int
    elements: int
    solver: str
    mesh_s: float
    assemble_s: float
    factor_s: float
    solve_s: float


def sector_mesh(gear: GearGeometry, settings: FemSettings) -> tuple[BodyMesh, FlankGrid]:
    """The meshed sector of ``gear`` and its drive-flank grid."""
    settings.check(gear.teeth)
    grid = flank_grid(gear, settings.profile_points, settings.axial_points)
    h = gear.normal_module / settings.refinement
    sizes = SectorSizes(**{k: v * h for k, v in SIZES_IN_MODULE.items()})
    outline = sector_outline(
        gear, gear.profile(*PROFILE_POINTS), grid, settings.teeth_each_side, settings.max_offset, sizes
    )
    tile = gear.face_width / settings.axial_points
    per_tile = max(1, math.ceil(tile / (AXIAL_SIZE_IN_MODULE * h) - 1e-9))
    body = mesh_solid(outline, gear.face_width, gear.twist_rate * gear.face_width,
                      settings.axial_points * per_tile, settings.element)  # type: ignore[arg-type]
    return body, grid


def _tile_weights(quad: SurfaceQuadrature, grid: FlankGrid, turn: float) -> sp.csr_matrix:
    """(Q, np) sparse: 1 / A_j for quadrature points in tile j of the tooth turned by ``turn``."""
    c, s = math.cos(-turn), math.sin(-turn)
    x, y, z = quad.points.T
    r = np.hypot(c * x - s * y, s * x + c * y)
    nr, nz = grid.shape
    ir = np.searchsorted(grid.radius_edges, r) - 1
    iz = np.clip(np.searchsorted(grid.axial_edges, z) - 1, 0, nz - 1)
    inside = (ir >= 0) & (ir < nr)
    q = np.flatnonzero(inside)
    tile = ir[inside] * nz + iz[inside]
    area = np.bincount(tile, weights=quad.weights[q], minlength=nr * nz)
    if np.any(area <= 0.0):
        raise RuntimeError("a flank tile received no quadrature point; refine the mesh")
    return sp.csr_matrix((1.0 / area[tile], (q, tile)), shape=(len(quad.weights), nr * nz))


def _near_field(gear: GearGeometry, grid: FlankGrid, areas: np.ndarray, youngs_modulus: float, poisson_ratio: float) -> np.ndarray:
    """(np, np) half-space compliance of tooth 0's tiles, m/N (see the module docstring).

    Each tile is the rectangle of its profile arc length and of its true area; offsets are
    the chords between tile centres, resolved in the tangent frame of the loaded tile.
    """
    nr, nz = grid.shape
    pts, nrm = gear.surface("drive", grid.radii, grid.axial)
    dr = 1e-6 * gear.normal_module
    ahead = gear.surface("drive", grid.radii + dr, grid.axial)[0]
    x = pts.reshape(-1, 3)
    n = nrm.reshape(-1, 3)
    e1 = (ahead - pts).reshape(-1, 3)
    e1 -= np.sum(e1 * n, axis=1)[:, None] * n
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    e2 = np.cross(n, e1)
    a = np.repeat(grid.profile_lengths, nz)
    b = areas / a
    d = x[:, None, :] - x[None, :, :]  # (i, j, 3)
    d1 = np.einsum("ijc,jc->ij", d, e1)
    d2 = np.einsum("ijc,jc->ij", d, e2)
    chord = np.linalg.norm(d, axis=2)
    planar = np.hypot(d1, d2)
    scale = np.where(planar > 0, chord / np.where(planar > 0, planar, 1.0), 1.0)
    w = patch_compliance(d1 * scale, d2 * scale, a[:, None], b[:, None], a[None, :], b[None, :],
                         youngs_modulus, poisson_ratio)
    return 0.5 * (w + w.T)


def compliance(
    gear: GearGeometry, settings: FemSettings, youngs_modulus: float, poisson_ratio: float
) -> FemRun:
    """Mesh, assemble, factorize once and solve every tile load of ``gear`` (see module doc).

    youngs_modulus : E, Pa; poisson_ratio : nu
    """
    t0 = time.perf_counter()
    body, grid = sector_mesh(gear, settings)
    t1 = time.perf_counter()
    basis = vector_basis(body.mesh)
    k = stiffness(basis, youngs_modulus, poisson_ratio)
    t2 = time.perf_counter()
    support = ["bore"] + (["cut_faces"] if settings.support == "bore_and_cuts" else [])
    fixed = basis.get_dofs(np.concatenate([body.facets(g) for g in support])).all()
    pitch = 2.0 * math.pi / gear.teeth
    offsets = np.arange(-settings.max_offset, settings.max_offset + 1)
    measures = []
    areas = None
    # the other teeth's flank facets span several tiles: enough Gauss points for each tile
    coarse = SIZES_IN_MODULE["measured"] * gear.normal_module / settings.refinement
    coarse_order = max(FLANK_INTORDER, math.ceil(6.0 * coarse / grid.profile_lengths.min()))
    for off in offsets:
        order = FLANK_INTORDER if off == 0 else coarse_order
        quad = surface_quadrature(basis, body.facets(f"drive_flank_{off}"), order)
        weights = _tile_weights(quad, grid, off * pitch)
        measures.append(sp.csc_matrix(quad.operator @ weights))
        if off == 0:
            areas = 1.0 / weights.max(axis=0).toarray().ravel()
    loads = measures[int(np.flatnonzero(offsets == 0)[0])].toarray()
    sol = solve_fixed(k, loads, fixed, basis.doflocs[:, ::3].T, settings.solver)
    t3 = time.perf_counter()
    matrix = np.stack([np.asarray(m.T @ sol.displacement) for m in measures])
    assert areas is not None
    matrix[offsets == 0] -= _near_field(gear, grid, areas, youngs_modulus, poisson_ratio)
    result = Compliance(
        gear=gear.name, radii=grid.radii, roll_angles=grid.roll_angles, axial=grid.axial,
        offsets=offsets, matrix=matrix,
    )
    return FemRun(
        compliance=result, body=body, grid=grid, dofs=basis.N, elements=body.mesh.t.shape[1],
        solver=sol.solver, mesh_s=t1 - t0, assemble_s=t2 - t1 + (t3 - t2 - sol.factor_s - sol.solve_s),
        factor_s=sol.factor_s, solve_s=sol.solve_s,
    )
