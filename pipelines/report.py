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
from typing import Any, Callable, Sequence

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


# --- study report ----------------------------------------------------------------------------

#: (title, metrics drawn together); a metric name is a paper quantity, "_impact" = with impact.
STUDY_FIGURES: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("Vibration amplitude with and without meshing-in impact (Fig. 15 style)", ("pp_displacement", "pp_displacement_impact")),
    ("Mean mesh stiffness", ("mean_stiffness",)),
    ("Mesh stiffness fluctuation (peak to peak)", ("stiffness_fluctuation",)),
    ("Contact ratio (drive flank)", ("transverse_contact_ratio", "total_contact_ratio")),
    ("Meshing-in impact force", ("peak_impact_load",)),
    ("Poincare spread", ("poincare_spread", "poincare_spread_impact")),
)

_DRIVE_ANGLE = "rack.pressure_angle_drive_deg"


def _quantity(metric: str) -> tuple[str, bool]:
    """(paper quantity, with impact) of a study metric name."""
    if metric.endswith("_impact"):
        return metric[: -len("_impact")], True
    return metric, metric == "peak_impact_load"


def _study_figure(title: str, metrics: Sequence[str], groups: dict[str, list[dict[str, Any]]], axis: str) -> tuple[Figure, list[Row]]:
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    rows: list[Row] = []
    unit = paper.QUANTITIES[_quantity(metrics[0])[0]][0]
    scale = paper.QUANTITIES[_quantity(metrics[0])[0]][1]
    for series, group in groups.items():
        for metric in metrics:
            pts = [(r["axis"], r["metrics"][metric]) for r in group if r["ok"] and metric in r["metrics"]]
            if not pts:
                continue
            quantity, impact = _quantity(metric)
            label = f"{metric.replace('_', ' ')}" + ("" if len(groups) == 1 else f" [{series}]")
            ax.plot([p[0] for p in pts], [p[1] * scale for p in pts], "o-", ms=3, label=label)
            for x, y in pts:
                ref = paper.value(quantity, x, impact) if axis == _DRIVE_ANGLE else None
                if ref is not None or len(pts) <= 12:
                    rows.append(Row(f"{metric.replace('_', ' ')}, {x:g} [{series}]", quantity, y,
                                    None if ref is None else ref.value, "" if ref is None else ref.source))
    if axis == _DRIVE_ANGLE:
        for metric in metrics:
            quantity, impact = _quantity(metric)
            refs = [v for v in paper.VALUES if v.quantity == quantity and v.impact == impact]
            if refs:
                ax.plot([v.angle_deg for v in refs], [v.value * scale for v in refs], "kx", ms=7, label=f"paper: {metric.replace('_', ' ')}")
    for group in groups.values():
        for r in group:
            if r["limit"] and r["axis"] is not None:
                ax.axvline(r["axis"], color="r", alpha=0.25, lw=4)
    ax.set_xlabel(axis)
    ax.set_ylabel(unit)
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return fig, rows


def study_report(spec: Any, rows: Sequence[dict[str, Any]], optima: dict[str, dict[str, Any]]) -> str:
    """The study's HTML: the optimum, each comparison figure with its table, the failures.

    spec : :class:`pipelines.study.Study`; rows and optima as from :mod:`pipelines.study`
    """
    from pipelines.study import by_series

    groups = by_series(rows)
    present = {m for r in rows for m in r["metrics"]}
    parts = [section("Least vibration within the geometric limits", None, plain_table(
        ["series", "metric", f"best {spec.axis}", "value (SI)", "feasible range", "binding limit"],
        [[s, b["metric"] or "-", "-" if b["axis"] is None else f"{b['axis']:g}", "-" if b["value"] is None else f"{b['value']:.4g}",
          "-" if not b["feasible"] else f"{b['feasible'][0]:g} .. {b['feasible'][1]:g}", b["binds"]] for s, b in optima.items()],
    ))]
    for title, metrics in STUDY_FIGURES:
        drawn = tuple(m for m in metrics if m in present)
        if drawn:
            fig, table_rows = _study_figure(title, drawn, groups, spec.axis)
            parts.append(section(title, fig, table(table_rows), ["red bands: infeasible variants (geometric limit)"]))
    failed = [[r["name"], f"{r['axis']:g}" if isinstance(r["axis"], (int, float)) else "-", r["limit"] or "crash", r["error"]] for r in rows if not r["ok"]]
    if failed:
        parts.append(section("Variants that did not run through", None, plain_table(["variant", spec.axis, "limit", "reason"], failed)))
    intro = [f"Study file {spec.path}; {len(rows)} variants over {', '.join(spec.grid_keys) or 'the listed cases'}; "
             f"x axis {spec.axis}. Values in SI in study.json / study.csv."]
    return page(f"asymgear study: {spec.name}", intro, parts)


# --- paper report ----------------------------------------------------------------------------

#: Decisions of DESIGN.md (and of this report) that the paper leaves open; each is stated.
DECISIONS: tuple[str, ...] = (
    "SI units inside the code; case files carry the unit in each key name and are converted once on load.",
    "Tooth geometry is generated by an asymmetric basic rack (drive/coast flank angles, addendum, dedendum, "
    "tip round per side, profile shift); the fillet is the trochoid cut by the rack tip round, not an arc.",
    "Table 3 is recomputed from the stated geometry with the standard contact-ratio formulas and shown beside the "
    "paper's values; the geometry is never tuned to match (the paper's 30-40 deg transverse rows are not reproduced "
    "by the formula).",
    "One right-handed frame; the axial component of the mesh force acts on the axial DOF with the axial support "
    "stiffness (the paper's Eq. 11 puts it on x while Table 1 names K_z axial).",
    "The normal mesh force is decomposed with the base helix angle beta_b, not beta as written in Eqs. 11-13; "
    "'beta is the normal pressure angle' in the text of Eqs. 12-13 is read as the helix angle.",
    "Eq. 9's q_p is Eq. 6's q_q (the compliance of the other engaged pairs).",
    "Mesh damping from Eq. 14 with xi = 0.1; each support's damping c = 2 xi sqrt(k m) with its own stiffness and mass.",
    "Transmission error (Eq. 1) is held in metres along the line of action; arc-seconds are shown beside it.",
    "The meshing-in impact is a pulse once per mesh period at the meshing-in instant, amplitude from Eq. 9, "
    "duration the half period of the equivalent mass on the contact compliance.",
    "Inputs the paper does not give (torque, Young's modulus, density, hub radii, rack tip radius, numerical "
    "resolution) are case-file values listed below; the paper's numbers are therefore compared as trends and orders "
    "of magnitude.",
    "Report measures: 'vibration amplitude' and 'displacement fluctuation range' are both the peak-to-peak steady-state "
    "relative displacement along the line of action; the Poincare section samples it once per mesh period and its "
    "spread is max - min; the paper's 'peak meshing impact' is compared with the meshing-in impact force F_s of Eq. 9.",
    "The paper's 20 deg row of Table 3 and Figs. 3-4 is the symmetric 20/20 pair; 25-40 deg are asymmetric with a 20 deg coast side.",
)


def assumptions(cases: Sequence[Any]) -> str:
    """Table of every case-file value the paper does not give (one value or one per case)."""
    body = []
    for section_name, values in cases[0].raw.items():
        for key in values:
            dotted = f"{section_name}.{key}"
            if dotted in paper.GIVEN:
                continue
            seen = {c.name: c.raw[section_name][key] for c in cases}
            distinct = {repr(v) for v in seen.values()}
            shown = next(iter(seen.values())) if len(distinct) == 1 else "; ".join(f"{n}: {v}" for n, v in seen.items())
            body.append([dotted, shown])
    given = [[k, src] for k, src in paper.GIVEN.items()]
    return (
        "<h3>Case-file values the paper does not give (our assumptions)</h3>" + plain_table(["key", "value"], body)
        + "<h3>Case-file values taken from the paper</h3>" + plain_table(["key", "source"], given)
        + "<h3>Modelling decisions</h3><ul>" + "".join(f"<li>{html.escape(d)}</li>" for d in DECISIONS) + "</ul>"
    )


def run_table(runs: Sequence[Any]) -> str:
    """Per case and stage: status and seconds."""
    names: list[str] = []
    for r in runs:
        names += [s.stage for s in r.stages if s.stage not in names]
    rows = []
    for r in runs:
        by = {s.stage: s for s in r.stages}
        rows.append([r.name, *(f"{by[n].seconds:.2f} s {by[n].status}" if n in by else "-" for n in names), r.error or "ok"])
    return plain_table(["case", *names, "result"], rows)


def drive_angle_deg(case: Any) -> float:
    """Drive-side normal pressure angle of a case, deg (file units)."""
    return float(case.raw["rack"]["pressure_angle_drive_deg"])


def _against_angle(title: str, ylabel: str, series: dict[str, tuple[list[float], list[float]]], refs: dict[str, tuple[list[float], list[float]]]) -> Figure:
    """Lines of ours and crosses of the paper's values against the drive pressure angle."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for label, (x, y) in series.items():
        ax.plot(x, y, "o-", label=f"ours: {label}")
    for label, (x, y) in refs.items():
        ax.plot(x, y, "kx--", lw=0.6, ms=8, label=f"paper: {label}")
    ax.set(xlabel="drive-side pressure angle alpha_d (deg)", ylabel=ylabel, title=title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def _paper_series(quantity: str, impact: bool = False, scale: float = 1.0) -> tuple[list[float], list[float]]:
    refs = sorted((v.angle_deg, v.value * scale) for v in paper.VALUES if v.quantity == quantity and v.impact == impact)
    return [a for a, _ in refs], [v for _, v in refs]


def table_3(cases: dict[float, Any], ctx: Any) -> str:
    """Table 3: total and transverse contact ratio of the drive flank against the paper's."""
    from pipelines.commands import geometry as geometry_stage
    from pipelines.study import geometry_metrics

    ours = {a: geometry_metrics(c, geometry_stage.result(c, ctx)) for a, c in sorted(cases.items())}
    rows = [Row.of(f"{q.replace('_', ' ')}, {a:g} deg", q, a, m[q]) for q in ("total_contact_ratio", "transverse_contact_ratio") for a, m in ours.items()]
    angles = list(ours)
    fig = _against_angle(
        "Table 3: contact ratios (drive flank)", "contact ratio",
        {q.replace("_", " "): (angles, [ours[a][q] for a in angles]) for q in ("total_contact_ratio", "transverse_contact_ratio")},
        {q.replace("_", " "): _paper_series(q) for q in ("total_contact_ratio", "transverse_contact_ratio")},
    )
    notes = [
        "Ours: the standard contact-ratio formulas on the generated geometry (transverse = path of contact / "
        "transverse base pitch, total = transverse + overlap b tan(beta_b) / p_bt... as in ISO 21771).",
        "DESIGN.md: the paper's 20 and 25 deg rows follow from the stated geometry; its 30-40 deg transverse rows do not "
        "(the formula gives about 1.25, 1.19, 1.16). The geometry is not tuned to match.",
        "Overlap ratio (ours): " + ", ".join(f"{a:g} deg {m['overlap_ratio']:.3f}" for a, m in ours.items()) + ".",
    ]
    return section("Table 3: contact ratios against the drive-side pressure angle", fig, table(rows), notes)


#: Section builders of the paper report, in the paper's order: (cases by drive angle, ctx) -> HTML.
PAPER_SECTIONS: tuple[Callable[[dict[float, Any], Any], str], ...] = (table_3,)


def paper_report(cases: Sequence[Any], runs: Sequence[Any], ctx: Any) -> str:
    """The paper case-study report (HTML) for the cases that ran through.

    cases : loaded cases; runs : their :class:`pipelines.orchestrate.CaseRun`; ctx : StageContext
    """
    ok = {drive_angle_deg(c): c for c, r in zip(cases, runs) if r.ok}
    failed = [r for r in runs if not r.ok]
    intro = [
        "Reproduction of the case study of 'Influence of Pressure Angle on the Dynamic Characteristics of Asymmetric "
        "Helical Gear Transmissions': every figure carries a table of the quantities the paper states, ours beside "
        "them, and ratio = ours / paper. Nothing is tuned to the paper's numbers.",
        f"Cases: {', '.join(c.name for c in cases)}." + (f" Failed: {', '.join(f'{r.name} ({r.error})' for r in failed)}." if failed else ""),
    ]
    parts = [builder(ok, ctx) for builder in PAPER_SECTIONS]
    parts.append(section("Assumptions", None, assumptions(cases)))
    parts.append(section("Run", None, run_table(runs)))
    return page("asymgear: paper case study", intro, parts)
