"""Self-contained HTML reports: figures embedded as base64 PNG, a comparison table beside each.

:func:`paper_report` builds the paper case-study report (Table 3 and Figs. 3-15 of the
paper, ours beside the paper's numbers from :mod:`pipelines.paper`, and every assumption).
The helpers (:class:`Row`, :func:`figure_uri`, :func:`section`, :func:`page`) also serve
the study report.
"""

from __future__ import annotations

import base64
import html
import io
import math
from dataclasses import dataclass
from typing import Any, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from pipelines import paper  # noqa: E402


@dataclass(frozen=True)
class Row:
    """One line of a comparison table (values in SI; shown in ``paper.QUANTITIES`` units).

    label : what is compared, e.g. "mean stiffness, 25 deg"
    quantity : key of :data:`pipelines.paper.QUANTITIES` (gives unit and scale)
    ours : our value, SI (None when not computed)
    paper : the paper's value, SI (None when the paper gives none)
    source : where the paper states it
    """

    label: str
    quantity: str
    ours: float | None
    paper: float | None = None
    source: str = ""

    @classmethod
    def of(cls, label: str, quantity: str, angle_deg: float, ours: float | None, impact: bool = False) -> "Row":
        """A row with the paper's value for (quantity, angle, impact) filled in when it has one."""
        ref = paper.value(quantity, angle_deg, impact)
        return cls(label, quantity, ours, None if ref is None else ref.value, "" if ref is None else ref.source)

    @property
    def ratio(self) -> float | None:
        """ours / paper (None when either is missing or the paper's is 0)."""
        if self.ours is None or self.paper is None or self.paper == 0:
            return None
        return self.ours / self.paper


def _num(v: float | None, scale: float = 1.0) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "&ndash;"
    x = v * scale
    return f"{x:.4g}" if 1e-3 <= abs(x) < 1e5 or x == 0 else f"{x:.3e}"


def table(rows: Sequence[Row]) -> str:
    """HTML table with the columns quantity, paper, ours, ratio (and the paper's source)."""
    out = ["<table><tr><th>quantity</th><th>unit</th><th>paper</th><th>ours</th><th>ratio</th><th>source</th></tr>"]
    for r in rows:
        unit, scale, meaning = paper.QUANTITIES[r.quantity]
        out.append(
            f"<tr><td title='{html.escape(meaning)}'>{html.escape(r.label)}</td><td>{html.escape(unit)}</td>"
            f"<td>{_num(r.paper, scale)}</td><td>{_num(r.ours, scale)}</td><td>{_num(r.ratio)}</td>"
            f"<td>{html.escape(r.source)}</td></tr>"
        )
    out.append("</table>")
    return "".join(out)


def plain_table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """HTML table of already formatted cells."""
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def figure_uri(fig: Figure) -> str:
    """The figure as a ``data:image/png;base64`` URI; the figure is closed."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def section(title: str, fig: Figure | None, tables: str, notes: Sequence[str] = ()) -> str:
    """One report section: the figure on the left, its table(s) and notes on the right."""
    img = "" if fig is None else f"<img alt='{html.escape(title)}' src='{figure_uri(fig)}'>"
    items = "".join(f"<li>{html.escape(n)}</li>" for n in notes)
    return (
        f"<section><h2>{html.escape(title)}</h2><div class='pair'><div class='fig'>{img}</div>"
        f"<div class='tab'>{tables}{f'<ul>{items}</ul>' if items else ''}</div></div></section>"
    )


_CSS = (
    "body{font-family:sans-serif;margin:1.5em;max-width:1400px}"
    "table{border-collapse:collapse;margin:.5em 0;font-size:.9em}"
    "td,th{border:1px solid #bbb;padding:.2em .5em;text-align:right}"
    "td:first-child,th:first-child{text-align:left}"
    ".pair{display:flex;gap:1.5em;align-items:flex-start;flex-wrap:wrap}"
    ".fig img{max-width:760px}.tab{flex:1;min-width:380px}"
    "section{border-top:1px solid #ddd;margin-top:1em}"
)


def page(title: str, intro: Sequence[str], sections: Sequence[str]) -> str:
    """A complete self-contained HTML document."""
    paras = "".join(f"<p>{html.escape(p)}</p>" for p in intro)
    return (
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"<style>{_CSS}</style></head><body><h1>{html.escape(title)}</h1>{paras}{''.join(sections)}</body></html>\n"
    )
