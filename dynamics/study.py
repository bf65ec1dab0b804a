"""Steady metrics (SI, :func:`asymgear.dynamics.analysis.steady`) of simulated runs: one run,
every speed of a sweep, and the meshing-in models compared at one speed."""

from __future__ import annotations

from typing import Any, Mapping

from asymgear.dynamics import analysis
from asymgear.dynamics.discretize import Numerics
from asymgear.dynamics.model import System
from asymgear.dynamics.simulate import Response, Sweep, simulate
from asymgear.dynamics.stability import floquet_max


def run_steady(system: System, r: Response, settling_tol: float, periodicity_tol: float) -> dict[str, Any]:
    """The steady metrics of a run ``r`` of ``system``, classified with the largest Floquet
    multiplier of its bilateral mesh (linear when the pair has no backlash)."""
    return analysis.steady(r.poincare, r.stats, r.period, system.static_load, settling_tol, periodicity_tol,
                           floquet_max(r.discrete), system.pair.backlash == 0.0)


def sweep_steady(system: System, sw: Sweep, settling_tol: float, periodicity_tol: float, stability: bool = True) -> list[dict[str, Any] | None]:
    """The steady metrics of each speed of the sweep ``sw`` of ``system``; None where the
    integration diverged. stability : classify with the sweep's Floquet multipliers and the
    linearity of the pair (as :func:`run_steady`); False settles and classifies on the
    response alone (no multiplier, not linear)."""
    rows: list[dict[str, Any] | None] = []
    for i in range(sw.speeds.size):
        if sw.diverged[i]:
            rows.append(None)
            continue
        extra = (float(sw.floquet[i]), system.pair.backlash == 0.0) if stability else ()
        rows.append(analysis.steady(sw.poincare[i], sw.stats[i], float(sw.periods_s[i]), system.static_load, settling_tol,
                                    periodicity_tol, *extra))
    return rows


def meshing_in_models(
    systems: Mapping[str, System], bare: str, speed: float, periods: int, numerics: Numerics, settling_tol: float, periodicity_tol: float,
) -> dict[str, dict[str, Any]]:
    """:func:`run_steady` of each system of ``systems`` (meshing-in model name -> the system
    with that model's impact) run with its impact at ``speed`` (rad/s) over ``periods`` mesh
    periods, after "no impact": the system ``systems[bare]`` run without its pulse."""
    out = {"no impact": run_steady(systems[bare], simulate(systems[bare], speed, periods, numerics, impact=False), settling_tol, periodicity_tol)}
    for name, system in systems.items():
        out[name] = run_steady(system, simulate(system, speed, periods, numerics, impact=True), settling_tol, periodicity_tol)
    return out
