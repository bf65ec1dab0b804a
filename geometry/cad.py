"""STEP export through gmsh's OpenCASCADE kernel; gmsh's global state lives in :func:`gmsh_session`."""

from __future__ import annotations

import contextlib
import math
import os
import sys
import tempfile
from typing import Iterator

import numpy as np

from geometry.gear import LABELS, GearGeometry
from geometry.involute import rotate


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


def step_bytes(gear: GearGeometry, n_involute: int = 30, n_fillet: int = 12, n_sections: int = 5, scale: float = 1e3) -> bytes:
    """STEP file (bytes) of the whole helical gear with its bore, coordinates times ``scale`` (m -> mm).

    Each smooth run of the profile (fillet + root, involute, tip land) is a spline; the solid
    is lofted (OCC ThruSections) through ``n_sections`` turned copies of the outline along
    the face width, then the bore cylinder is cut out.
    """
    pieces = _pieces(gear, n_involute, n_fillet)
    pitch_angle = 2 * math.pi / gear.teeth
    z = np.linspace(-0.5 * gear.face_width, 0.5 * gear.face_width, n_sections)
    with gmsh_session("gear") as gmsh:
        occ = gmsh.model.occ
        wires = []
        for zz in z:
            turn = gear.twist_rate * zz
            curves = []
            first_tag = None
            prev_tag = None
            for k in range(gear.teeth):
                for j, run in enumerate(pieces):
                    pts = rotate(run, turn - k * pitch_angle) * scale
                    tags = []
                    for m_i, (x, y) in enumerate(pts):
                        if m_i == 0 and prev_tag is not None:
                            tags.append(prev_tag)
                            continue
                        last_overall = k == gear.teeth - 1 and j == len(pieces) - 1 and m_i == len(pts) - 1
                        tags.append(first_tag if last_overall else occ.addPoint(x, y, zz * scale))
                    if first_tag is None:
                        first_tag = tags[0]
                    prev_tag = tags[-1]
                    curves.append(occ.addSpline(tags) if len(tags) > 2 else occ.addLine(*tags))
            wires.append(occ.addWire(curves, checkClosed=True))
        body = occ.addThruSections(wires, makeSolid=True, makeRuled=False)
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
