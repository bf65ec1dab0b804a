"""Figures of the strength stage (matplotlib Figure objects; the pipeline saves them). Stress MPa, lengths mm."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from asymgear.ltca.strength import BODIES, Strength

MM, MPA = 1e3, 1e-6


def root_stress_figure(s: Strength, title: str) -> Figure:
    """Fillet stress of pinion and gear against the age of a tooth, ISO 6336-3 sigma_F0 beside it."""
    fig = Figure(figsize=(10.0, 3.8))
    axes = fig.subplots(1, 2, sharey=True)
    for ax, body in zip(axes, BODIES):
        for h in s.root[body]:
            label = f"{h.side} fillet, {'max principal' if h.tension else 'min principal'}"
            ax.plot(h.age, h.value * MPA, "o-", ms=3, label=label)
        ax.axhline(s.iso.sigma_F0[body] * MPA, ls="--", color="0.4", label="ISO 6336-3 sigma_F0")
        ax.set(xlabel="age of the tooth (mesh periods since it entered the mesh)", title=f"{title}: {body}")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("fillet stress (MPa)")
    fig.tight_layout()
    return fig


def fillet_map_figure(s: Strength) -> Figure:
    """The envelope over the mesh cycle of each fillet's stress (radius x z), its extreme marked."""
    fig = Figure(figsize=(10.0, 6.4))
    axes = fig.subplots(2, 2)
    for row, body in zip(axes, BODIES):
        for ax, h in zip(row, s.root[body]):
            mesh = ax.pcolormesh(h.z * MM, h.radius * MM, h.envelope * MPA, shading="nearest",
                                 cmap="inferno" if h.tension else "viridis")
            fig.colorbar(mesh, ax=ax, label="MPa")
            ax.plot([h.at_z * MM], [h.at_radius * MM], "c+", ms=12)
            ax.set(xlabel="z (mm)" + (", mirrored frame (z -> -z)" if s.flank == "coast" else ""), ylabel="radius (mm)",
                   title=f"{body} {h.side} fillet: {'max' if h.tension else 'min'} over the mesh cycle")
    fig.tight_layout()
    return fig


def contact_stress_figure(s: Strength, title: str) -> Figure:
    """Largest line and edge Hertz pressure over the mesh phase, ISO 6336-2 sigma_H0 beside them."""
    fig = Figure(figsize=(6.4, 3.8))
    ax = fig.subplots()
    c = s.contact
    tau = np.arange(c.line.size) / c.line.size
    ax.plot(tau, c.line * MPA, "o-", label="line pressure (max)")
    ax.plot(tau, c.edge * MPA, "s--", label="edge pieces: face ends, tip corners (max)")
    ax.axhline(s.iso.sigma_H0 * MPA, ls=":", color="0.4", label="ISO 6336-2 sigma_H0")
    ax.set(xlabel="mesh phase tau (periods)", ylabel="Hertz pressure (MPa)", title=title)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
