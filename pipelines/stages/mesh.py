"""``asymgear mesh CASE [--json]``: the FE ring meshes of both bodies as ``.msh`` and ``.vtu``.

A mesh with a folded element stops with one line naming the body and where (:mod:`asymgear.fem.quality`).

Writes ``body_<gear>.msh`` (gmsh 2.2, physical groups named) and ``body_<gear>.vtu``
(ParaView; cell data ``gmsh:physical`` tags the groups) into ``<runs>/<case>/fem/``.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path
from typing import Any

import meshio

from asymgear.fem.compliance import ring_mesh
from asymgear.fem.elasticity import vector_basis
from asymgear.geometry import build_pair
from asymgear.pipelines.context import StageContext
from asymgear.pipelines.stages.fem import GEARS, settings
from asymgear.pipelines.config import Case
from asymgear.pipelines.specs import pair_spec

FORMATS = {"msh": "gmsh22", "vtu": "vtu"}


def _atomic_meshio(mesh: meshio.Mesh, path: Path, file_format: str) -> None:
    """Write ``mesh`` to ``path`` via a temporary file in the same folder and a rename."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:
        meshio.write(tmp, mesh, file_format=file_format, **({"binary": False} if file_format == "gmsh22" else {}))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def run_stage(case: Case, ctx: StageContext) -> dict[str, Any]:
    """Mesh both bodies, write the files (none when ``ctx`` writes no files); the summary per
    body (nodes, elements, dofs, groups)."""
    pair = build_pair(pair_spec(case))
    out = ctx.stage_dir(case, "fem")
    summary: dict[str, Any] = {}
    for name in GEARS:
        t0 = time.perf_counter()
        body, _ = ring_mesh(getattr(pair, name), settings(case))
        mesh_s = time.perf_counter() - t0
        m = body.to_meshio()
        files = []
        for ext, fmt in FORMATS.items() if out is not None else ():
            path = out / f"body_{name}.{ext}"
            _atomic_meshio(m, path, fmt)
            files.append(path.name)
        summary[name] = {
            "element": body.kind,
            "nodes": int(body.mesh.p.shape[1]),
            "elements": int(body.mesh.t.shape[1]),
            "dofs": int(vector_basis(body.mesh, intorder=0).N),  # the dof map only
            "mesh_s": mesh_s,
            "min_scaled_jacobian": float(body.scaled_jacobian.min()),
            "groups": {g: int(len(body.facets(g))) for g in sorted(body.mesh.boundaries)},
            "files": files,
        }
    return summary
