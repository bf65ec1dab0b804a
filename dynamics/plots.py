"""Figures of the dynamics stage (matplotlib Figure objects; the pipeline saves them).

Axes in engineering units: displacement um, velocity mm/s, time ms, force N, speed rpm.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

UM, MM_S, MS = 1e6, 1e3, 1e3


def response_figure(t: np.ndarray, y: np.ndarray, dy: np.ndarray, poincare: np.ndarray, title: str, note: str = "") -> Figure:
    """The paper's Figs. 4-5, 7-9, 11-14: a time history, b phase portrait, c Poincare map.

    t, y, dy : steady node histories (s, m, m/s); poincare : (k, 2) settled (m, m/s);
    note : shown under the Poincare map's title (e.g. periodicity and spread)
    """
    fig = Figure(figsize=(13, 4), constrained_layout=True)
    a, b, c = fig.subplots(1, 3)
    a.plot((t - t[0]) * MS, y * UM, lw=0.8)
    a.set(xlabel="time (ms)", ylabel="displacement along the line of action (um)", title="a - time history")
    b.plot(y * UM, dy * MM_S, lw=0.6)
    b.set(xlabel="displacement (um)", ylabel="velocity (mm/s)", title="b - phase portrait")
    c.plot(poincare[:, 0] * UM, poincare[:, 1] * MM_S, ".", ms=3)
    c.set(xlabel="displacement (um)", ylabel="velocity (mm/s)", title="c - Poincare map (once per mesh period)" + (f"\n{note}" if note else ""))
    c.locator_params(nbins=4)
    fig.suptitle(title)
    return fig


def load_figure(loads: dict[str, tuple[np.ndarray, np.ndarray]], static_load: float, title: str) -> Figure:
    """The paper's Fig. 10: dynamic normal mesh load against time; label -> (t s, F N),
    each from its own first steady node."""
    fig = Figure(figsize=(9, 4), constrained_layout=True)
    ax = fig.subplots()
    for label, (t, f) in loads.items():
        ax.plot((t - t[0]) * MS, f, lw=0.8, label=label)
    ax.axhline(static_load, color="k", ls="--", lw=0.8, label=f"static load W = {static_load:.0f} N")
    ax.set(xlabel="time (ms)", ylabel="dynamic mesh load (N)", title=title)
    ax.legend()
    return fig


def spectrum_figure(freq: np.ndarray, amp: np.ndarray, f_mesh: float, lines: list[tuple[int, float, float]], natural_hz: np.ndarray, title: str) -> Figure:
    """Amplitude spectrum of the displacement (um) with the mesh harmonics labelled and the
    natural frequencies of the mean system marked."""
    fig = Figure(figsize=(9, 4), constrained_layout=True)
    ax = fig.subplots()
    top = (len(lines) + 1.5) * f_mesh if lines else freq[-1]
    keep = freq <= top
    ax.semilogy(freq[keep] / 1e3, np.maximum(amp[keep] * UM, 1e-12), lw=0.8)
    for h, f, a in lines:
        ax.annotate(f"{h} f_m", (f / 1e3, a * UM), textcoords="offset points", xytext=(0, 5), ha="center", fontsize=8)
    for f in natural_hz:
        if f <= top:
            ax.axvline(f / 1e3, color="0.6", ls=":", lw=0.8)
    ax.set(xlabel="frequency (kHz)  [dotted: natural frequencies]", ylabel="amplitude (um)", title=title)
    return fig


def modes_figure(freq_hz: np.ndarray, shapes: np.ndarray, names: tuple[str, ...]) -> Figure:
    """Mode shapes of the mean system (each normalized to its largest component)."""
    fig = Figure(figsize=(9, 4), constrained_layout=True)
    ax = fig.subplots()
    x = np.arange(len(names))
    width = 0.8 / shapes.shape[1]
    for k in range(shapes.shape[1]):
        s = shapes[:, k] / np.max(np.abs(shapes[:, k]))
        ax.bar(x + (k - shapes.shape[1] / 2 + 0.5) * width, s, width, label=f"{freq_hz[k]:.0f} Hz")
    ax.set_xticks(x, names)
    ax.set(ylabel="normalized mode shape", title="natural modes of the mean system")
    ax.legend(fontsize=7, ncol=2)
    return fig


def sweep_figure(speed_rpm: np.ndarray, poincare: list[np.ndarray], dynamic_factor: np.ndarray, pp: np.ndarray,
                 contact_loss: np.ndarray, unstable: np.ndarray, resonance_rpm: np.ndarray, title: str) -> Figure:
    """Bifurcation diagram (settled Poincare displacements against speed), dynamic factor and
    peak-to-peak displacement against speed; dotted lines where f_mesh = f_natural, red
    marks on every panel where contact is lost (contact_loss, (m,) bool) and black crosses
    where the response grows (unstable, (m,) bool); a speed without finite values (NaN: its
    integration diverged) is crossed on the top edge of the panels."""
    fig = Figure(figsize=(10, 9), constrained_layout=True)
    a, b, c = fig.subplots(3, 1, sharex=True)
    for s, p in zip(speed_rpm, poincare):
        a.plot(np.full(p.size, s), p * UM, ",k")
    a.set(ylabel="Poincare displacement (um)", title=f"bifurcation diagram; contact lost at {int(np.count_nonzero(contact_loss))} "
          f"of {speed_rpm.size} speeds, unstable at {int(np.count_nonzero(unstable))}")
    b.plot(speed_rpm, dynamic_factor, lw=1)
    b.set(ylabel="dynamic factor F_max / W")
    c.plot(speed_rpm, pp * UM, lw=1)
    c.set(xlabel="pinion speed (rpm)", ylabel="peak-to-peak displacement (um)")
    for ax, values in ((b, dynamic_factor), (c, pp * UM)):
        if np.any(contact_loss):
            ax.plot(speed_rpm[contact_loss], values[contact_loss], "r.", ms=4, label="contact lost (delta_12 < 0 or load 0)")
        if np.any(unstable):
            ax.plot(speed_rpm[unstable], values[unstable], "kx", ms=4, label="unstable (growing)")
        off = unstable & ~np.isfinite(values)
        if np.any(off):  # diverged: no finite value, crossed on the top edge
            ax.plot(speed_rpm[off], np.ones(int(np.count_nonzero(off))), "kx", ms=6, clip_on=False,
                    transform=ax.get_xaxis_transform(), label="unstable (diverged, off scale)")
        if np.any(contact_loss) or np.any(unstable):
            ax.legend(fontsize=8)
    if np.any(contact_loss):
        a.plot(speed_rpm[contact_loss], np.zeros(int(np.count_nonzero(contact_loss))), "r|", ms=8)
    for ax in (a, b, c):
        for r in resonance_rpm:
            if speed_rpm.min() <= r <= speed_rpm.max():
                ax.axvline(r, color="0.6", ls=":", lw=0.8)
    fig.suptitle(title)
    return fig
