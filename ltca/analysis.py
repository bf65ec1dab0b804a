"""Loaded tooth contact analysis: one pair, positions over one mesh period.

At a phase tau: contact points on the lines (ltca.plane), initial gaps (ltca.modifications),
compliance = pinion FE + gear FE far field (ltca.compliance) + the half-space near field of
the Hertz bands along the lines (ltca.nearfield, nonlinear in the load), and the contact
problem (ltca.solver, inside the Newton loop of ltca.nearfield.solve).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from geometry.errors import InputError
from ltca import hertz, nearfield
from ltca.compliance import TOOTH_DIRECTION, GridCompliance, body_matrix
from ltca.modifications import Modifications, gaps
from ltca.plane import ContactPoints, PlaneOfAction, contact_points
from ltca.result import LTCAResult
from ltca.solver import ContactSolution


@dataclass(frozen=True)
class PositionResult:
    """One position: the points, their gaps and the converged contact solution.

    points : ContactPoints; gap : (n,) m; solution : ContactSolution (forces N, approach m)
    line_load : (n,) N/m; pressure : (n,) Pa, Hertz peak pressure; residual : complementarity
    violation relative to the elastic approach; iterations : Newton steps of the near field
    """

    points: ContactPoints
    gap: np.ndarray
    solution: ContactSolution
    line_load: np.ndarray
    pressure: np.ndarray
    residual: float
    iterations: int


@dataclass(frozen=True)
class Prepared:
    """What a position needs besides the gaps and the load.

    points : ContactPoints; fe : (n, n) m/N FE far field; strips : near-field strips (None
    without hertz); radius : (n,) m effective radius across the line
    """

    points: ContactPoints
    fe: np.ndarray
    strips: nearfield.LineStrips | None
    radius: np.ndarray


@dataclass(frozen=True)
class LTCAModel:
    """Everything an LTCA needs.

    plane : PlaneOfAction; pinion, gear : GridCompliance (FE far field, m/N)
    modifications : Modifications; youngs_modulus : Pa; poisson_ratio
    normal_force : N; axial_points : points across the face width per contact line
    hertz : add the near field of the Hertz bands (ltca.nearfield). False (FE only) is for
        compliances that are well conditioned by themselves (analytic ones in tests): an
        interpolated FE far field is smooth and nearly singular without it
    positions : memo of what a position needs that the flank deviations and the load do
        not change (its points, FE matrix and near-field strips), by (tau, pairs). Models
        made from this one with ``dataclasses.replace`` (other modifications or force)
        share it, so an optimisation or a torque sweep builds each position once.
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
    positions: dict[tuple[float, tuple[int, ...] | None], Prepared] = field(default_factory=dict, compare=False, repr=False)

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

    def strips(self, points: ContactPoints) -> nearfield.LineStrips | None:
        """The near-field strips of the points (None when hertz is off)."""
        if not self.hertz:
            return None
        along = points.z / math.cos(self.plane.base_helix_angle)
        radius = self.plane.effective_radius(points.s)
        return nearfield.LineStrips(along, points.length, radius, points.pair, self.youngs_modulus, self.poisson_ratio)

    def prepare(self, tau: float, pairs: tuple[int, ...] | None = None) -> Prepared:
        """The points, FE matrix and strips at phase ``tau`` (memoized in :attr:`positions`)."""
        key = (float(tau), pairs)
        if key not in self.positions:
            points = contact_points(self.plane, tau, self.axial_points)
            if pairs is not None:
                keep = np.isin(points.pair, pairs)
                points = ContactPoints(points.s[keep], points.z[keep], points.length[keep], points.pair[keep])
            radius = self.plane.effective_radius(points.s)
            self.positions[key] = Prepared(points, self.fe_matrix(points), self.strips(points), radius)
        return self.positions[key]

    def solve(self, tau: float, pairs: tuple[int, ...] | None = None) -> PositionResult:
        """Contact at phase ``tau``; ``pairs`` restricts it to those pair indices (None: all)."""
        prep = self.prepare(tau, pairs)
        points = prep.points
        gap = gaps(self.plane, points, self.modifications)
        out = nearfield.solve(prep.fe, gap, self.normal_force, prep.strips)
        line_load = out.solution.force / points.length
        pressure = hertz.max_pressure(line_load, prep.radius, self.youngs_modulus, self.poisson_ratio)
        return PositionResult(points, gap, out.solution, line_load, pressure, out.residual, out.iterations)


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
