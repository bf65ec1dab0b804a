"""Names of the FE stage's choices (kept import-light: the case schema reads them)."""

#: Element layouts (see fem.mesh).
MESH_KINDS: tuple[str, ...] = ("hex", "tet")
#: Sparse direct solver backends (see fem.solvers).
SOLVER_CHOICES: tuple[str, ...] = ("auto", "pardiso", "superlu")
#: Factor precisions (see fem.pardiso; SuperLU: double only).
PRECISION_CHOICES: tuple[str, ...] = ("double", "single")
#: Supports of the FE body (see fem.compliance).
SUPPORTS: tuple[str, ...] = ("bore", "bore_shoulder")
