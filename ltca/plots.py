"""Figures of the ltca and stiffness stages (matplotlib Figure objects; the pipeline saves them).

Axes in engineering units: stiffness N/m, TE um (and arcsec), lengths mm, pressure MPa. The
strength stage's are in :mod:`asymgear.ltca.strength_plots`. No cache key follows a figure
module (:data:`asymgear.pipelines.sources.PLUMBING`): a changed figure redraws, it recomputes
no record.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from asymgear.ltca.fourier import PeriodicFit
from asymgear.ltca.result import ARCSEC, LTCAResult

UM, MM, MPA = 1e6, 1e3, 1e-6


def stiffness_figure(res: LTCAResult, fit: PeriodicFit, title: str, dense: LTCAResult | None = None) -> Figure:
    """K_m over one mesh period: LTCA samples, the periodic fit and (optionally) a dense LTCA."""
    fig = Figure(figsize=(6.4, 3.8))
    ax = fig.subplots()
    fine = np.linspace(0.0, 1.0, 400)
    if dense is not None:
        ax.plot(dense.tau, dense.mesh_stiffness, ".", ms=3, color="0.6", label=f"LTCA, {dense.tau.size} positions")
    ax.plot(fine, fit(fine), "-", label=f"fit, {fit.harmonics} harmonics")
    ax.plot(res.tau, res.mesh_stiffness, "o", label=f"LTCA, {res.tau.size} positions")
    ax.set(xlabel="mesh phase tau (periods)", ylabel="K_m (N/m)", title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def load_sharing_figure(res: LTCAResult) -> Figure:
    """Load share L_k of each pair over the mesh phase, and the single-pair stiffness K_s over a pair's age (Eq. 2)."""
    fig = Figure(figsize=(9.6, 3.8))
    a1, a2 = fig.subplots(1, 2)
    for c, k in enumerate(res.pair_index):
        if res.load_share[:, c].any():
            a1.plot(res.tau, res.load_share[:, c], "o-", label=f"pair {k}" + (" (before its start)" if k < 0 else ""))
    a1.set(xlabel="mesh phase tau (periods)", ylabel="load share L_k", title="load sharing (pair 0 enters at tau = 0)")
    a1.legend(fontsize=8)
    age, k_s = res.single_pair()
    a2.plot(age, k_s, "o-")
    a2.set(xlabel="age of one pair (mesh periods)", ylabel="K_s = K_m L_k (N/m)", title="single-pair stiffness (Eq. 2)")
    fig.tight_layout()
    return fig


def transmission_error_figure(res: LTCAResult, title: str) -> Figure:
    """Unloaded and loaded TE over the mesh phase (um along the line of action, arcsec beside)."""
    fig = Figure(figsize=(6.4, 3.8))
    ax = fig.subplots()
    ax.plot(res.tau, res.te_unloaded * UM, "o-", label="T_G unloaded")
    ax.plot(res.tau, res.te_loaded * UM, "s-", label="T_L loaded")
    ax.set(xlabel="mesh phase tau (periods)", ylabel="TE along the line of action (um)", title=title)
    um_per_arcsec = res.base_radius * ARCSEC * UM
    sec = ax.secondary_yaxis("right", functions=(lambda um: um / um_per_arcsec, lambda arcsec: arcsec * um_per_arcsec))
    sec.set_ylabel("arcsec")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def contact_pressure_figure(res: LTCAResult, title: str) -> Figure:
    """Hertz peak pressure of every contact point over all positions on the plane of action (tip-edge points marked)."""
    fig = Figure(figsize=(6.4, 4.2))
    ax = fig.subplots()
    on = np.isfinite(res.point_s)
    zone = on & (res.point_side == 0)
    edge = on & (res.point_side != 0) & (res.point_force > 0.0)
    scale = dict(cmap="viridis", vmin=0.0, vmax=float(np.nanmax(res.point_pressure[zone | edge])) * MPA)
    sc = ax.scatter(res.point_s[zone] * MM, res.point_z[zone] * MM, c=res.point_pressure[zone] * MPA, s=6, **scale)
    if edge.any():
        ax.scatter(res.point_s[edge] * MM, res.point_z[edge] * MM, c=res.point_pressure[edge] * MPA, s=14, marker="^",
                   edgecolors="r", linewidths=0.4, label=f"tip edge (radius {res.edge_radius * MM:g} mm), loaded", **scale)
        ax.legend(fontsize=8, loc="upper center")
    for s in (res.zone_start, res.zone_end):
        ax.axvline(s * MM, color="0.4", lw=0.8, ls="--")
    fig.colorbar(sc, ax=ax, label="Hertz peak pressure (MPa)")
    ax.set(xlabel="roll distance from T1 along the line of action (mm); dashed: theoretical zone", ylabel="axial position z (mm)",
           title=title)
    fig.tight_layout()
    return fig
