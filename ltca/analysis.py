"""Loaded tooth contact analysis: one pair, positions over one mesh period.

At a phase tau: contact points on the lines (ltca.plane), initial gaps (ltca.modifications),
compliance = pinion FE + gear FE (ltca.compliance) + Hertz (ltca.hertz, local to each point,
nonlinear in its line load), contact problem (ltca.solver). The Hertz part is handled by
Newton's method on the complementarity problem: each step solves the linear problem with
the tangent compliance and the gap shifted by the linearization offset, warm-started
from the previous active set, until the nonlinear residual is below HERTZ_RTOL.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from geometry.errors import InputError
from ltca import hertz
from ltca.compliance import TOOTH_DIRECTION, GridCompliance, body_matrix
from ltca.modifications import Modifications, gaps
from ltca.plane import ContactPoints, PlaneOfAction, contact_points
from ltca.result import LTCAResult
from ltca.solver import ContactSolution, solve_contact

#: Convergence of the Hertz iteration: nonlinear residual relative to the elastic approach.
HERTZ_RTOL = 1e-9
HERTZ_MAX_ITER = 50
#: Line loads below this fraction of the mean are evaluated at it (the log of Hertz at 0).
LINE_LOAD_FLOOR = 1e-3


@dataclass(frozen=True)
class PositionResult:
    """One position: the points, their gaps and the converged contact solution.

    points : ContactPoints; gap : (n,) m; solution : ContactSolution (forces N, approach m)
    line_load : (n,) N/m; pressure : (n,) Pa; residual : complementarity violation relative
    to the elastic approach; hertz_iterations : int
    """

    points: ContactPoints
    gap: np.ndarray
    solution: ContactSolution
    line_load: np.ndarray
    pressure: np.ndarray
    residual: float
    hertz_iterations: int

    @property
    def elastic_approach(self) -> float:
        """delta - min(gap), m (normal)."""
        return self.solution.approach - float(self.gap.min())


@dataclass(frozen=True)
class LTCAModel:
    """Everything an LTCA needs.

    plane : PlaneOfAction; pinion, gear : GridCompliance (FE far field, m/N)
    modifications : Modifications; youngs_modulus : Pa; poisson_ratio
    normal_force : N; axial_points : points across the face width per contact line
    hertz : add the Hertzian local compliance (False: FE only, for tests)
    """

    plane: PlaneOfAction
    pinion: GridCompliance
    gear: GridCompliance
    modifications: Modifications
    youngs_modulus: float
    poisson_ratio: float
    normal_force: float
    axial_points: int
    hertz: bool = True

    def __post_init__(self) -> None:
        if self.plane.transverse_contact_ratio + self.plane.overlap_ratio < 1.0:
            raise InputError("ltca.plane", "total contact ratio below 1: the pair cannot transmit motion continuously")
        if self.normal_force <= 0.0:
            raise InputError("operating.pinion_torque_Nm", "the normal force must be > 0")

    def fe_matrix(self, points: ContactPoints) -> np.ndarray:
        """(n, n) m/N: pinion plus gear FE compliance between the points."""
        p = self.plane
        pin = body_matrix(self.pinion, p.pinion_roll(points.s), points.z, TOOTH_DIRECTION["pinion"] * points.pair)
        gear = body_matrix(self.gear, p.gear_roll(points.s), points.z, TOOTH_DIRECTION["gear"] * points.pair)
        return pin + gear

    def _hertz(self, points: ContactPoints, line_load: np.ndarray, slope: bool = False) -> np.ndarray:
        """(n,) Weber approach (m) of each point under its line load, or its slope d/dq."""
        r1, r2 = self.plane.curvature_radii(points.s)
        d1, d2 = self.plane.depths(points.s)
        f = hertz.approach_slope if slope else hertz.approach
        return f(line_load, r1 * r2 / (r1 + r2), d1, d2, self.youngs_modulus, self.poisson_ratio)

    def hertz_approach(self, points: ContactPoints, force: np.ndarray) -> np.ndarray:
        """(n,) m: Hertz approach of each point under its force (0 where unloaded or hertz off)."""
        if not self.hertz:
            return np.zeros_like(force)
        q = force / points.length
        return np.where(q > 0, self._hertz(points, np.maximum(q, np.finfo(float).tiny)), 0.0)

    def solve(self, tau: float, pairs: tuple[int, ...] | None = None) -> PositionResult:
        """Contact at phase ``tau``; ``pairs`` restricts it to those pair indices (None: all)."""
        points = contact_points(self.plane, tau, self.axial_points)
        if pairs is not None:
            keep = np.isin(points.pair, pairs)
            points = ContactPoints(points.s[keep], points.z[keep], points.length[keep], points.pair[keep])
        gap = gaps(self.plane, points, self.modifications)
        fe = self.fe_matrix(points)
        floor = LINE_LOAD_FLOOR * self.normal_force / points.length.sum()
        force = np.full(len(points), self.normal_force / len(points))
        active = None
        for iteration in range(1, HERTZ_MAX_ITER + 1):
            tangent, offset = np.zeros(len(points)), np.zeros(len(points))
            if self.hertz:
                q = np.maximum(force / points.length, floor)
                tangent = self._hertz(points, q, slope=True) / points.length
                offset = self.hertz_approach(points, force) - tangent * force
            sol = solve_contact(fe + np.diag(tangent), gap + offset, self.normal_force, active)
            force = sol.force
            residual = self._residual(fe, points, gap, sol)
            if residual <= HERTZ_RTOL:
                break
            active = force > 0.0
        else:
            raise InputError("ltca.solver", f"Hertz iteration did not converge (residual {residual:.1e})")
        line_load = force / points.length
        r1, r2 = self.plane.curvature_radii(points.s)
        pressure = hertz.max_pressure(line_load, r1 * r2 / (r1 + r2), self.youngs_modulus, self.poisson_ratio)
        return PositionResult(points, gap, sol, line_load, pressure, residual, iteration)

    def _residual(self, fe: np.ndarray, points: ContactPoints, gap: np.ndarray, sol: ContactSolution) -> float:
        """Violation of the nonlinear complementarity conditions, relative to the elastic approach."""
        w = fe @ sol.force + self.hertz_approach(points, sol.force) + gap - sol.approach
        scale = sol.approach - gap.min()
        on = sol.force > 0
        violation = max(np.abs(w[on]).max(initial=0.0), (-w[~on]).max(initial=0.0))
        return float(violation / scale)


def analyse(model: LTCAModel, positions: int) -> LTCAResult:
    """LTCA at tau_i = i / positions, i = 0 .. positions - 1 (module docstring)."""
    if positions < 1:
        raise InputError("ltca.positions", f"must be >= 1, got {positions}")
    plane = model.plane
    cos_b = math.cos(plane.base_helix_angle)
    tau = np.arange(positions) / positions
    results = [model.solve(float(t)) for t in tau]
    width = max(len(r.points) for r in results)
    pairs = plane.pairs

    def padded(values: list[np.ndarray], fill: float) -> np.ndarray:
        out = np.full((positions, width), fill)  # int for fill -1, float for NaN
        for i, v in enumerate(values):
            out[i, : v.size] = v
        return out

    te_g = np.array([r.gap.min() for r in results]) / cos_b
    te_l = np.array([r.solution.approach for r in results]) / cos_b
    deformation = np.abs(te_l - te_g)
    k_m = model.normal_force / (deformation * cos_b)
    pair_force = np.array([np.bincount(r.points.pair, r.solution.force, minlength=pairs) for r in results])
    engaged = np.array([np.bincount(r.points.pair, minlength=pairs) > 0 for r in results])
    share = pair_force / model.normal_force
    return LTCAResult(
        tau=tau,
        positions_rad=tau * plane.mesh_angle,
        normal_force=model.normal_force,
        base_radius=plane.pinion_base_radius,
        base_helix_angle=plane.base_helix_angle,
        base_pitch=plane.base_pitch,
        transverse_contact_ratio=plane.transverse_contact_ratio,
        overlap_ratio=plane.overlap_ratio,
        tau_mesh_in=0.0,
        te_unloaded=te_g,
        te_loaded=te_l,
        deformation=deformation,
        mesh_stiffness=k_m,
        load_share=share,
        pair_force=pair_force,
        pair_stiffness=k_m[:, None] * share,
        pair_engaged=engaged,
        point_pair=padded([r.points.pair for r in results], -1),
        point_s=padded([r.points.s for r in results], np.nan),
        point_z=padded([r.points.z for r in results], np.nan),
        point_length=padded([r.points.length for r in results], np.nan),
        point_gap=padded([r.gap for r in results], np.nan),
        point_force=padded([r.solution.force for r in results], np.nan),
        point_pressure=padded([r.pressure for r in results], np.nan),
        complementarity=np.array([r.residual for r in results]),
    )
