"""Figures of the geometry stage (matplotlib Figure objects; the pipeline saves them). Lengths in mm."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from asymgear.geometry.pair import PairGeometry, mesh_rotations, place
from asymgear.geometry.solid import sector_chain

MM = 1e3


def mesh_figure(pair: PairGeometry, n_involute: int, n_fillet: int, teeth_each_side: int = 2) -> Figure:
    """The teeth around the pitch point in the transverse section at mid face, drive flanks in
    contact at the pitch point, both paths of contact and the working pitch circles drawn.

    n_involute, n_fillet : outline points per involute and fillet; teeth_each_side : teeth drawn
    on each side of tooth 0. At 150 dpi.
    """
    phi1, phi2 = mesh_rotations(pair)
    a = pair.centre_distance
    fig = Figure(figsize=(7, 6), dpi=150)
    ax = fig.subplots()
    offs = range(-teeth_each_side, teeth_each_side + 1)
    for g, phi, centre, colour in ((pair.pinion, phi1, (0.0, 0.0), "tab:blue"), (pair.gear, phi2, (0.0, a), "tab:red")):
        chain = place(sector_chain(g, offs, n_involute, n_fillet), phi, centre) * MM
        ax.plot(chain[:, 0], chain[:, 1], color=colour, lw=0.9, label=f"{g.name} (z = {g.teeth})")
    rw1 = pair.working_pitch_radius("pinion")
    for side, sign, style in (("drive", 1.0, "k-"), ("coast", -1.0, "k--")):
        aw = pair.working_pressure_angle(side)
        direction = np.array([sign * math.cos(aw), math.sin(aw)])
        start = getattr(pair, f"line_of_action_start_{side}")
        end = getattr(pair, f"line_of_action_end_{side}")
        t1 = np.array([0.0, rw1]) - rw1 * math.sin(aw) * direction
        seg = np.array([t1 + start * direction, t1 + end * direction]) * MM
        ax.plot(seg[:, 0], seg[:, 1], style, lw=1.2, label=f"path of contact, {side}")
    t = np.linspace(0.4 * math.pi, 0.6 * math.pi, 200)
    for centre, radius, sign in ((0.0, rw1, 1.0), (a, pair.working_pitch_radius("gear"), -1.0)):
        ax.plot(radius * np.cos(t) * MM, (centre + sign * radius * np.sin(t)) * MM, ":", color="grey", lw=0.8)
    half = 1.8 * pair.pinion.transverse_module * MM * (teeth_each_side + 0.5)
    ax.set_xlim(-half, half)
    ax.set_ylim(rw1 * MM - 0.7 * half, rw1 * MM + 0.7 * half)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title("transverse section at mid face, drive flanks in contact at the pitch point")
    ax.legend(loc="lower right", fontsize=7)
    return fig
