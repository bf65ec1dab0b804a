"""The [fem] section of a case file (owned by the fem stage)."""

from asymgear.fem.options import MESH_KINDS, PRECISION_CHOICES, SOLVER_CHOICES, SUPPORTS
from asymgear.pipelines.config import Field

SECTION: dict[str, Field] = {
    "refinement": Field(float, default=1.0, ge=0.25, le=4.0, doc="mesh density: every element size is divided by it (1 = default, converged mesh)"),
    "element": Field(str, default="hex", choices=MESH_KINDS, doc="hex: 20-node hexahedra in twisted layers; tet: 10-node tetrahedra"),
    "solver": Field(str, default="auto", choices=SOLVER_CHOICES, doc="sparse direct solver; auto = MKL PARDISO where MKL loads, else SuperLU"),
    "precision": Field(str, default="double", choices=PRECISION_CHOICES, doc="PARDISO factor precision; single: float32 factor (half its memory) + one double-precision refinement step per solve (docs/fem.md)"),
    "profile_points": Field(int, default=12, ge=2, le=40, doc="grid points along the drive flank, form radius .. tip (tile centres, equal roll steps)"),
    "axial_points": Field(int, default=12, ge=2, le=40, doc="grid points across the face width (tile centres)"),
    "max_offset": Field(int, default=2, ge=0, le=5, doc="tooth offsets -max_offset..max_offset are measured"),
    "teeth_each_side": Field(int, default=3, ge=1, le=8, doc="the FE body (full ring) carries teeth -m..m; the rim elsewhere is the root circle"),
    "support": Field(str, default="bore", choices=SUPPORTS, doc="bore: clamp the bore; bore_shoulder: bore held in x, y, axially only at its z = -b/2 edge"),
}
