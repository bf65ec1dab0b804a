"""The loaded flank: the drive flanks, or the coast flanks under a reverse torque.

An asymmetric tooth turned by pi about its centre line (x -> -x, z -> -z in its own frame)
is the tooth of the same gear with its drive and coast data swapped. That is a rotation,
not a reflection, so the helix hands stay as they are; tooth offsets and axial positions
change sign. The whole pair turned by pi about its centre line therefore meshes on its
coast flanks exactly as the swapped pair meshes on its drive flanks. So the coast-side
plane of action, contact lines, loaded TE, load sharing, K_m and the meshing-in impact are
those of the drive-side code run on the mirrored view: the swapped pair geometry
(:meth:`geometry.spec.PairSpec.mirrored`), the coast-flank FE compliances turned with it
(:meth:`fem.Compliance.mirrored`) and the modifications seen in that frame (a helix slope
changes sign with z; crowning, reliefs and pitch deviations do not).

Conventions of the coast view (documented in docs/ltca.md):
- the pinion drives through its coast flanks (a reversing drive: rotation and torque both
  reversed). Frictionless quasi-static contact does not depend on the sense of rotation, so
  K_m, TE and load sharing also hold for a braking torque at unchanged rotation, the mesh
  phase then running the other way;
- axial positions (``point_z``) of a coast result are in the mirrored frame (z -> -z);
- ``mods`` are the loaded flank's own modifications (the coast flanks' reliefs and crowning
  for the coast view; the pipelines pick the case keys).

Relative phase of the two meshes (:func:`back_phase`): each flank's mesh phase tau is tied
to the pinion's rotation in its own view by ``ltca.plane.reference_angle``. The mirrored
view turns the pinion the other way, so at unchanged rotation the other flank pair's phase
runs backwards and, with phi_l, phi_b the two views' reference angles,

    tau_b = tau_0 - tau,     tau_0 = -(z1 / 2 pi) (phi_l + phi_b)   (mod 1),

tau the loaded flanks' phase. tau_0 is symmetric in the two flanks: the drive run's back
mesh and the coast run's back mesh have the same offset.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from geometry import PairGeometry, build_pair
from geometry.errors import InputError
from geometry.spec import PairSpec
from ltca.modifications import Modifications

FLANKS: tuple[str, ...] = ("drive", "coast")


def mirrored_modifications(mods: Modifications) -> Modifications:
    """``mods`` in the mirrored frame (z -> -z): the helix slope f z / b changes sign."""
    return replace(mods, helix_slope=-mods.helix_slope)


def loaded_view(flank: str, spec: PairSpec, pinion: Any, gear: Any, mods: Modifications) -> tuple[PairGeometry, Any, Any, Modifications]:
    """(pair, pinion compliance, gear compliance, modifications) that the drive-side LTCA and
    impact code take for the loaded ``flank`` (module docstring).

    spec : the pair as designed; pinion, gear : that flank's compliance records
    (``fem.Compliance``, in each gear's own frame); mods : the loaded flank's modifications
    """
    if flank not in FLANKS:
        raise InputError("operating.loaded_flank", f"must be one of {', '.join(FLANKS)}, got {flank!r}")
    if flank == "drive":
        return build_pair(spec), pinion, gear, mods
    for c in (pinion, gear):
        if c.flank != "coast":
            raise InputError("operating.loaded_flank", f"coast view needs the coast-flank compliance, got the {c.flank} flank's")
    return build_pair(spec.mirrored()), pinion.mirrored(), gear.mirrored(), mirrored_modifications(mods)


def back_phase(loaded_angle: float, back_angle: float, teeth: int) -> float:
    """tau_0 in [0, 1) (module docstring): the back flanks' own mesh phase when the loaded
    flanks' is 0, from the reference angles (rad, ``ltca.plane.reference_angle`` of each
    flank's view) and the pinion's tooth count z1. At loaded phase tau the back flanks are at
    their phase tau_0 - tau (zero-backlash geometry: a backlash B moves the back contact
    within +-B / 2 along its line, by which gear and how it is made: at most B / (2 p_bn) period)."""
    return float((-(loaded_angle + back_angle) * teeth / (2.0 * math.pi)) % 1.0)
