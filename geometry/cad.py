"""STEP export through gmsh's OpenCASCADE kernel; gmsh's global state lives in :func:`gmsh_session`."""

from __future__ import annotations

import contextlib
import math
import os
import sys
import tempfile
from typing import Iterator, Sequence

import numpy as np

from asymgear.geometry.gear import LABELS, GearGeometry
from asymgear.geometry.involute import rotate


@contextlib.contextmanager
def gmsh_session(name: str = "asymgear", verbosity: int = 0) -> Iterator[object]:
    """Initialise gmsh, open a fresh model, and finalise on exit (also on errors).

    Yields the ``gmsh`` module. Sessions do not nest: gmsh has one global state.
    """
    import gmsh

    if gmsh.isInitialized():
        raise RuntimeError("gmsh is already initialised: sessions do not nest")
    gmsh.initialize(readConfigFiles=False, interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.Verbosity", verbosity)
        gmsh.model.add(name)
        yield gmsh
    finally:
        gmsh.finalize()


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Send the process's file descriptor 1 to /dev/null (OpenCASCADE's STEP writer prints there)."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def _pieces(gear: GearGeometry, n_involute: int, n_fillet: int) -> list[np.ndarray]:
    """Tooth 0's profile cut at its corners (tip edges) into smooth runs of points (m)."""
    prof = gear.profile(n_involute, n_fillet)
    labels = prof.labels
    tip = LABELS.index("tip")
    cuts = [0]
    for i in range(1, len(labels)):
        if (labels[i] == tip) != (labels[i - 1] == tip):
            cuts.append(i - 1 if labels[i] == tip else i)
    cuts.append(len(labels) - 1)
    return [prof.points[a : b + 1] for a, b in zip(cuts[:-1], cuts[1:])]


def boundary_runs(gear: GearGeometry, n_involute: int, n_fillet: int, offsets: Sequence[int] | None = None) -> list[np.ndarray]:
    """Closed transverse boundary as smooth runs of points (m), each ending where the next starts.

    Whole gear (``offsets=None``): the outer outline, clockwise (the bore is cut separately).
    Sector of consecutive teeth ``offsets``: their outline, a radial line down to
    ``gear.inner_radius``, the inner arc back, and a radial line up to the start.
    """
    pieces = _pieces(gear, n_involute, n_fillet)
    pitch_angle = 2 * math.pi / gear.teeth
    ks = range(0, -gear.teeth, -1) if offsets is None else sorted(set(int(k) for k in offsets), reverse=True)
    runs = [rotate(run, k * pitch_angle) for k in ks for run in pieces]
    if offsets is not None:
        start, end = runs[0][0], runs[-1][-1]
        a0, a1 = math.atan2(start[1], start[0]), math.atan2(end[1], end[0])
        a0 += 2 * math.pi * (a0 < a1)
        ri = gear.inner_radius
        arc = ri * np.stack([np.cos(t := np.linspace(a1, a0, max(8, 4 * len(ks)))), np.sin(t)], axis=-1)
        runs += [np.array([end, arc[0]]), arc, np.array([arc[-1], start])]
    return runs


def step_bytes(
    gear: GearGeometry,
    n_involute: int = 30,
    n_fillet: int = 12,
    n_sections: int = 5,
    offsets: Sequence[int] | None = None,
    scale: float = 1e3,
) -> bytes:
    """STEP file (bytes) of the whole helical gear with its bore, or of a sector of teeth
    ``offsets`` down to the inner radius; coordinates times ``scale`` (m -> mm).

    Each smooth run of the boundary (:func:`boundary_runs`) is a spline; the solid is lofted
    (OCC ThruSections) through ``n_sections`` turned copies along the face width; for the
    whole gear the bore cylinder is then cut out. The loft re-approximates the sections:
    its volume is within about 1e-3 of the exact section integral (a few um on the flanks);
    use :meth:`GearGeometry.surface` for exact flank points.
    """
    runs = boundary_runs(gear, n_involute, n_fillet, offsets)
    z = np.linspace(-0.5 * gear.face_width, 0.5 * gear.face_width, n_sections)
    with gmsh_session("gear") as gmsh:
        occ = gmsh.model.occ
        wires = []
        for zz in z:
            turn = gear.twist_rate * zz
            first = prev = None
            curves = []
            for j, run in enumerate(runs):
                pts = rotate(run, turn) * scale
                tags = [prev] if prev is not None else []
                for x, y in pts[len(tags) : len(pts) - (j == len(runs) - 1)]:
                    tags.append(occ.addPoint(x, y, zz * scale))
                if j == len(runs) - 1:
                    tags.append(first)
                first = tags[0] if first is None else first
                prev = tags[-1]
                curves.append(occ.addSpline(tags) if len(tags) > 2 else occ.addLine(*tags))
            wires.append(occ.addWire(curves, checkClosed=True))
        body = occ.addThruSections(wires, makeSolid=True, makeRuled=False)
        if offsets is None:
            bore = occ.addCylinder(0, 0, (z[0] - gear.face_width) * scale, 0, 0, 3 * gear.face_width * scale, gear.inner_radius * scale)
            occ.cut(body, [(3, bore)])
        occ.synchronize()
        fd, path = tempfile.mkstemp(suffix=".step")
        os.close(fd)
        try:
            with quiet_stdout():
                gmsh.write(path)
            with open(path, "rb") as fh:
                return fh.read()
        finally:
            os.unlink(path)
