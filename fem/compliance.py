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
from fem.mesh import BodyMesh, mesh_solid
from fem.options import MESH_KINDS, SOLVER_CHOICES, SUPPORTS
from fem.sector import FlankGrid, SectorSizes, flank_grid, sector_outline

from fem.static import solve_fixed
from geometry import GearGeometry
from geometry.errors import InputError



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
    body = mesh_solid(outline, gear.face_width, gear.twist_rate * gear.face_width,
                      layer_levels(grid, AXIAL_SIZE_IN_MODULE * h), settings.element)  # type: ignore[arg-type]
    return body, grid


def layer_levels(grid: FlankGrid, size: float) -> np.ndarray:
    """z of the element layer boundaries, m: the face ends and every grid point's z (the
    kinks of the axial load shapes), each interval split evenly to at most ``size``."""
    knots = np.concatenate([grid.axial_edges[:1], grid.axial, grid.axial_edges[-1:]])
    parts = [np.linspace(a, b, max(1, math.ceil((b - a) / size - 1e-9)) + 1)[:-1] for a, b in zip(knots[:-1], knots[1:])]
    return np.concatenate([*parts, knots[-1:]])


def _tile_weights(quad: SurfaceQuadrature, grid: FlankGrid, turn: float) -> sp.csr_matrix:
    """(Q, np) sparse load shapes: p_j(q) = box_r(ir) tent_z(iz) / (its integral), 1/m^2.

    Point j = ir nz + iz of the tooth turned by ``turn``: uniform across its profile tile,
    a hat function in z peaking at the grid point and vanishing at the next grid points
    (cut by the face ends), normalized to a total of 1 over the flank.
    """
    c, s = math.cos(-turn), math.sin(-turn)
    x, y, z = quad.points.T
    r = np.hypot(c * x - s * y, s * x + c * y)
    nr, nz = grid.shape
    ir = np.searchsorted(grid.radius_edges, r) - 1
    q = np.flatnonzero((ir >= 0) & (ir < nr))
    rows, cols, vals = [], [], []
    for iz in range(nz):
        shape = grid.axial_shape(iz, z[q])
        hit = shape > 0
        rows.append(q[hit])
        cols.append(ir[q[hit]] * nz + iz)
        vals.append(shape[hit])
    rows_a, cols_a, vals_a = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    force = np.bincount(cols_a, weights=vals_a * quad.weights[rows_a], minlength=nr * nz)
    if np.any(force <= 0.0):
        raise RuntimeError("a flank grid point received no quadrature point; refine the mesh")
    return sp.csr_matrix((vals_a / force[cols_a], (rows_a, cols_a)), shape=(len(quad.weights), nr * nz))


#: Steps of the piecewise-constant stand-in for each axial hat in the half-space sums.
HAT_STEPS = 16


def _near_field(gear: GearGeometry, grid: FlankGrid, youngs_modulus: float, poisson_ratio: float) -> np.ndarray:
    """(np, np) half-space compliance of tooth 0's load shapes, m/N (see the module docstring).

    Each load shape is a row of :data:`HAT_STEPS` rectangles (its profile arc length by a
    step of the axial hat, stretched by the helix) carrying the hat's force fractions; the
    rectangles of a pair are compared in the tangent frame of the loaded one, their offsets
    being the chords between their centres. Symmetrized.
    """
    nr, nz = grid.shape
    npts = nr * nz
    # steps of each axial hat: centres (nz, K), force fractions (nz, K), widths (nz, K)
    zc, frac, width = [], [], []
    for iz in range(nz):
        lo, hi = grid.axial_support(iz)
        e = np.linspace(lo, hi, HAT_STEPS + 1)
        mid = 0.5 * (e[1:] + e[:-1])
        f = grid.axial_shape(iz, mid) * np.diff(e)
        zc.append(mid)
        frac.append(f / f.sum())
        width.append(np.diff(e))
    zc_a, frac_a, width_a = np.array(zc), np.array(frac), np.array(width)
    radii = grid.radii
    pts, nrm = gear.surface("drive", radii, zc_a.ravel())  # (nr, nz K, 3)
    pts = pts.reshape(nr, nz, HAT_STEPS, 3)
    nrm = nrm.reshape(nr, nz, HAT_STEPS, 3)
    dr = 1e-6 * gear.normal_module
    ahead = gear.surface("drive", radii + dr, zc_a.ravel())[0].reshape(pts.shape)
    e1 = ahead - pts
    e1 -= np.sum(e1 * nrm, axis=-1, keepdims=True) * nrm
    e1 /= np.linalg.norm(e1, axis=-1, keepdims=True)
    e2 = np.cross(nrm, e1)
    dz = 1e-6 * gear.normal_module
    along = (gear.surface("drive", radii, zc_a.ravel() + dz)[0].reshape(pts.shape) - pts) / dz
    stretch = np.linalg.norm(along - np.sum(along * e1, axis=-1, keepdims=True) * e1, axis=-1)
    a = np.broadcast_to(grid.profile_lengths[:, None, None], stretch.shape)
    b = width_a[None, :, :] * stretch
    x = pts.reshape(npts, HAT_STEPS, 3)
    f = np.broadcast_to(frac_a[None], (nr, nz, HAT_STEPS)).reshape(npts, HAT_STEPS)
    a, b = a.reshape(npts, HAT_STEPS), b.reshape(npts, HAT_STEPS)
    # frame of each loaded shape: that of its centre step
    e1j = e1.reshape(npts, HAT_STEPS, 3)[:, HAT_STEPS // 2]
    e2j = e2.reshape(npts, HAT_STEPS, 3)[:, HAT_STEPS // 2]
    out = np.empty((npts, npts))
    for i in range(npts):
        d = x[i][None, :, None, :] - x[:, None, :, :]  # (j, k, l, 3)
        d1 = np.einsum("jklc,jc->jkl", d, e1j)
        d2 = np.einsum("jklc,jc->jkl", d, e2j)
        chord = np.linalg.norm(d, axis=-1)
        planar = np.hypot(d1, d2)
        scale = np.where(planar > 0, chord / np.where(planar > 0, planar, 1.0), 1.0)
        w = patch_compliance(d1 * scale, d2 * scale, a[i][None, :, None], b[i][None, :, None],
                             a[:, None, :], b[:, None, :], youngs_modulus, poisson_ratio)
        out[i] = np.einsum("k,jl,jkl->j", f[i], f, w)
    return 0.5 * (out + out.T)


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
    # the other teeth's flank facets span several tiles: enough Gauss points for each tile
    coarse = SIZES_IN_MODULE["measured"] * gear.normal_module / settings.refinement
    coarse_order = max(FLANK_INTORDER, math.ceil(6.0 * coarse / grid.profile_lengths.min()))
    for off in offsets:
        order = FLANK_INTORDER if off == 0 else coarse_order
        quad = surface_quadrature(basis, body.facets(f"drive_flank_{off}"), order)
        weights = _tile_weights(quad, grid, off * pitch)
        measures.append(sp.csc_matrix(quad.operator @ weights))
    loads = measures[int(np.flatnonzero(offsets == 0)[0])].toarray()
    sol = solve_fixed(k, loads, fixed, basis.doflocs[:, ::3].T, settings.solver)
    t3 = time.perf_counter()
    matrix = np.stack([np.asarray(m.T @ sol.displacement) for m in measures])
    matrix[offsets == 0] -= _near_field(gear, grid, youngs_modulus, poisson_ratio)
    result = Compliance(
        gear=gear.name, radii=grid.radii, roll_angles=grid.roll_angles, axial=grid.axial,
        offsets=offsets, matrix=matrix,
    )
    return FemRun(
        compliance=result, body=body, grid=grid, dofs=int(basis.N), elements=int(body.mesh.t.shape[1]),
        solver=sol.solver, mesh_s=t1 - t0, assemble_s=t2 - t1 + (t3 - t2 - sol.factor_s - sol.solve_s),
        factor_s=sol.factor_s, solve_s=sol.solve_s,
    )
