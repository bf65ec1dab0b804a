"""The paper report on synthetic stage files: read-back of the dynamics runs, Fig. 15, the tables."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from pipelines import paper, report
from pipelines.commands.common import StageContext
from pipelines.config import load_case
from pipelines.io import atomic_write_json, atomic_write_npz
from pipelines.orchestrate import CaseRun, StageRun

ROOT = Path(__file__).resolve().parents[1]
F_MESH = 4000.0  # Hz
STEPS = 64  # nodes per mesh period
PERIODS = 40


def _harmonic(amplitude: float, mean: float, phase: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.arange(PERIODS * STEPS + 1) / (STEPS * F_MESH)
    w = 2 * math.pi * F_MESH
    return t, mean + amplitude * np.sin(w * t + phase), amplitude * w * np.cos(w * t + phase)


def _write_dynamics(ctx: StageContext, case, pp_without: float, pp_with: float) -> None:
    """A settled period-1 response: y = mean + A sin(w t + phase), as the dynamics stage stores it."""
    folder = ctx.stage_dir(case, "dynamics")
    t, y, dy = _harmonic(pp_with / 2, 40e-6, 0.3)
    tw, yw, _ = _harmonic(pp_without / 2, 40e-6, 0.7)
    first = 5
    steady = {"displacement_pp_um": pp_with * 1e6, "poincare_spread_um": 0.0, "periodicity": "period-1",
              "settled_after_periods": first, "dynamic_load_max_N": 4000.0, "dynamic_load_mean_N": 3900.0, "contact_loss": False, "contact_loss_periods": 0,
              "stability": {"floquet_max": 0.8, "class": "period-1"}}
    summary = {**steady, "mesh_frequency_hz": F_MESH,
               "without_impact": {**steady, "displacement_pp_um": pp_without * 1e6, "settled_after_periods": first}}
    atomic_write_json(folder / "summary.json", summary)
    atomic_write_npz(folder / "response.npz", {
        "t_s": t, "y_m": y, "dy_m_per_s": dy, "force_N": 4000 + 0 * t, "poincare": np.column_stack([y, dy])[:-1:STEPS],
        "t_without_impact_s": tw, "y_without_impact_m": yw, "force_without_impact_N": 4000 + 0 * tw,
    })


@pytest.fixture
def setup(tmp_path: Path):
    ctx = StageContext(tmp_path, tmp_path / "c.sqlite")
    cases = {a: load_case(ROOT / "cases" / f"paper_asymmetric_{a}.toml") for a in (25, 30)}
    _write_dynamics(ctx, cases[25], 0.5e-6, 1.0e-6)
    _write_dynamics(ctx, cases[30], 0.4e-6, 0.9e-6)
    return ctx, {float(a): c for a, c in cases.items()}


def test_motion_without_impact_is_rebuilt_from_the_stored_displacement(setup) -> None:
    ctx, cases = setup
    m = report.motion(cases[25.0], ctx, impact=False)
    # finite-difference velocity of a 64-step sinusoid: error ~ (2 pi / 64)^2 / 6 of the amplitude
    w = 2 * math.pi * F_MESH
    exact = 0.25e-6 * w * np.cos(w * m.t + 0.7)
    assert np.max(np.abs(m.dy - exact)) < 3e-3 * 0.25e-6 * w
    # Poincare points of a period-1 response: one point, y(0) = mean + A sin(phase)
    assert np.allclose(m.poincare[:, 0], 40e-6 + 0.25e-6 * math.sin(0.7), atol=1e-15)
    assert m.poincare.shape[0] == PERIODS - 5
    # the shown window: history_periods periods from the settled period
    shown = cases[25.0].dynamics.history_periods
    assert m.t[-1] - m.t[0] == pytest.approx(shown / F_MESH)
    assert m.t[0] == pytest.approx(5 / F_MESH)


def test_fig_15_table_puts_ours_beside_the_paper(setup) -> None:
    ctx, cases = setup
    text = report.fig_15(cases, ctx)
    rows = re.findall(r"<tr><td[^>]*>([^<]*)</td><td>um</td><td>([^<]*)</td><td>([^<]*)</td><td>([^<]*)</td>", text)
    by = {r[0]: r[1:] for r in rows}
    paper_25 = paper.value("pp_displacement", 25, True).value
    assert by["peak-to-peak, with impact, 25 deg"] == (f"{paper_25 * 1e6:.4g}", "1", f"{1.0 / (paper_25 * 1e6):.4g}")
    assert by["peak-to-peak, without impact, 30 deg"] == (f"{0.81:.4g}", "0.4", f"{0.4 / 0.81:.4g}")
    assert "least amplitude at 30 deg without impact and 30 deg with impact" in text
    assert "data:image/png;base64," in text


def test_report_lists_sections_it_cannot_build(setup) -> None:
    ctx, cases = setup
    runs = [CaseRun(c.name, c.path, (StageRun("dynamics", "ran", 0.1),)) for c in cases.values()]
    text = report.paper_report(list(cases.values()), runs, ctx)
    assert "Not built (stages not run): Table 3 (needs geometry)" in text
    assert "Fig. 15: vibration amplitude" in text and "Figs. 11-14" in text
    assert "operating.pinion_torque_Nm" in text  # an assumption, listed with its value
    assert text.count("<section>") == len(re.findall(r"<h2>", text))


def test_every_paper_value_has_a_source_and_a_known_quantity() -> None:
    for v in paper.VALUES:
        assert v.quantity in paper.QUANTITIES and v.source
        assert paper.value(v.quantity, v.angle_deg, v.impact) is v
    assert json.dumps(paper.CLAIMS)
