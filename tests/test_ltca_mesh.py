"""Contact lines, gaps, load sharing and equilibrium of the LTCA on synthetic compliances."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asymgear.ltca.analysis import LTCAModel, analyse
from asymgear.ltca.nearfield import RTOL
from asymgear.ltca.compliance import body_matrix
from asymgear.ltca.modifications import Modifications, Relief, gaps
from asymgear.ltca.plane import ContactPoints, PlaneOfAction, contact_points
from asymgear.ltca.result import LTCAResult
from asymgear.ltca.synthetic import exponential_compliance

E, NU = 206e9, 0.3
K_LINE = 2.8e10  # N/m per m of line, one tooth body (ISO-like 14 N/(mm um) per pair)


def standard_plane(z1: int, z2: int, mn: float, alpha_deg: float, beta_deg: float, b: float) -> PlaneOfAction:
    """Plane of action of a standard (x = 0, h_a* = 1) pair from textbook formulas."""
    beta, alpha_n = math.radians(beta_deg), math.radians(alpha_deg)
    alpha_t = math.atan(math.tan(alpha_n) / math.cos(beta))
    r1, r2 = z1 * mn / (2 * math.cos(beta)), z2 * mn / (2 * math.cos(beta))
    rb1, rb2 = r1 * math.cos(alpha_t), r2 * math.cos(alpha_t)
    length = (r1 + r2) * math.sin(alpha_t)
    end = math.sqrt((r1 + mn) ** 2 - rb1**2)
    start = length - math.sqrt((r2 + mn) ** 2 - rb2**2)
    beta_b = math.atan(math.tan(beta) * math.cos(alpha_t))
    return PlaneOfAction(rb1, rb2, length, start, end, 2 * math.pi * rb1 / z1, beta_b, b, z1, 1)


def synthetic_model(plane: PlaneOfAction, *, tip_growth: float = 2.0, neighbour: float = 0.2, hertz: bool = True,
                    mods: Modifications = Modifications(), axial_points: int = 30) -> LTCAModel:
    def body(lo: float, hi: float):
        return exponential_compliance(np.linspace(lo, hi, 9), plane.face_width, 31, K_LINE, 2e-3, tip_growth, neighbour)

    pinion = body(plane.start / plane.pinion_base_radius, plane.end / plane.pinion_base_radius)
    gear = body(float(plane.gear_roll(plane.end)), float(plane.gear_roll(plane.start)))
    force = 100.0 / (plane.pinion_base_radius * math.cos(plane.base_helix_angle))
    return LTCAModel(plane, pinion, gear, mods, E, NU, force, axial_points, hertz)


HELICAL = standard_plane(26, 75, 2e-3, 20.0, 21.5, 30e-3)
SPUR = standard_plane(26, 75, 2e-3, 20.0, 0.0, 30e-3)
TWIN = standard_plane(40, 40, 2e-3, 20.0, 0.0, 20e-3)  # identical teeth


def test_mean_contact_length_is_b_eps_alpha_over_cos_beta_b() -> None:
    """Textbook: the mean total length of the contact lines is b eps_alpha / cos(beta_b)."""
    for plane in (HELICAL, SPUR):
        totals = [contact_points(plane, t, 20).length.sum() for t in np.arange(4096) / 4096]
        expected = plane.face_width * plane.transverse_contact_ratio / math.cos(plane.base_helix_angle)
        assert np.mean(totals) == pytest.approx(expected, rel=3e-4)  # spur: a step function of tau


def test_contact_points_lie_in_the_zone_on_straight_lines() -> None:
    pts = contact_points(HELICAL, 0.37, 25)
    assert (pts.s >= HELICAL.start - 1e-15).all() and (pts.s <= HELICAL.end + 1e-15).all()
    assert (np.abs(pts.z) <= 0.5 * HELICAL.face_width).all()
    for k in np.unique(pts.pair):
        on = pts.pair == k
        slope = np.polyfit(pts.z[on], pts.s[on], 1)[0] if on.sum() > 1 else math.tan(HELICAL.base_helix_angle)
        assert slope == pytest.approx(math.tan(HELICAL.base_helix_angle), rel=1e-9)


def test_spur_share_one_in_single_contact() -> None:
    model = synthetic_model(SPUR)
    eps = SPUR.transverse_contact_ratio
    for tau in np.linspace(eps - 1 + 0.02, 0.98, 4):
        sol = model.solve(float(tau))
        assert set(np.unique(sol.points.pair)) == {0}
        assert sol.solution.force.sum() / model.normal_force == pytest.approx(1.0, rel=1e-12)


def test_identical_teeth_split_evenly_mid_double_contact() -> None:
    """z1 = z2 and identical (position-dependent) compliances: in the middle of double
    contact the two pairs are mirror images (pinion <-> gear), so they share 1/2 each."""
    model = synthetic_model(TWIN, tip_growth=3.0, neighbour=0.3)
    result = analyse(model, 2)  # tau = 0 lies in double contact
    tau_mid = 0.5 * (TWIN.transverse_contact_ratio - 1.0)
    sol = model.solve(tau_mid)
    share = np.bincount(sol.points.pair, sol.solution.force) / model.normal_force
    np.testing.assert_allclose(share, [0.5, 0.5], atol=1e-9)
    off_mid = model.solve(0.5 * tau_mid)  # not mirrored: the split is uneven
    assert abs(off_mid.solution.force[off_mid.points.pair == 0].sum() / model.normal_force - 0.5) > 1e-3
    assert result.load_share.sum(axis=1) == pytest.approx(np.ones(2), abs=1e-12)


def test_uniform_spur_teeth_stiffness_doubles_in_double_contact() -> None:
    """Linear, position-independent, uncoupled teeth: two full lines are twice as stiff as one."""
    model = synthetic_model(SPUR, tip_growth=0.0, neighbour=0.0, hertz=False)
    eps = SPUR.transverse_contact_ratio
    res = analyse(model, 20)
    double = res.tau < eps - 1 - 1e-9
    single = res.tau > eps - 1 + 1e-9
    assert double.any() and single.any()
    ratio = res.mesh_stiffness[double].mean() / res.mesh_stiffness[single].mean()
    assert ratio == pytest.approx(2.0, rel=1e-9)


@pytest.mark.parametrize("plane", [HELICAL, SPUR], ids=["helical", "spur"])
def test_equilibrium_complementarity_and_shares(plane: PlaneOfAction) -> None:
    res = analyse(synthetic_model(plane), 8)
    forces = np.nansum(res.point_force, axis=1)
    np.testing.assert_allclose(forces, res.normal_force, rtol=1e-9)
    np.testing.assert_allclose(res.load_share.sum(axis=1), 1.0, rtol=1e-9)
    assert (res.complementarity <= RTOL).all()
    assert (np.nan_to_num(res.point_force) >= 0).all()
    np.testing.assert_allclose(res.pair_stiffness.sum(axis=1), res.mesh_stiffness, rtol=1e-9)
    np.testing.assert_allclose(res.mesh_stiffness * res.normal_approach, res.normal_force, rtol=1e-12)


def test_gaps_of_modifications() -> None:
    p = SPUR
    mods = Modifications(
        pinion_tip=Relief(10e-6, 2e-3), gear_tip=Relief(4e-6, 1e-3), shape="parabolic",
        crowning=6e-6, helix_slope=2e-6, pitch_deviation=(0.0, 3e-6),
    )
    s = np.array([p.end, p.end - 1e-3, p.end - 2e-3, p.start, p.start + 0.5e-3, 0.5 * (p.start + p.end)])
    z = np.zeros_like(s)
    pts = ContactPoints(s, z, np.ones_like(s), np.zeros(s.size, int))
    np.testing.assert_allclose(gaps(p, pts, mods), [10e-6, 2.5e-6, 0, 4e-6, 1e-6, 0], atol=1e-15)
    mid = np.full(3, 0.5 * (p.start + p.end))
    edge = ContactPoints(mid, np.array([-0.5, 0.0, 0.5]) * p.face_width, np.ones(3), np.array([0, 1, 0]))
    np.testing.assert_allclose(gaps(p, edge, mods), [6e-6 - 1e-6, 3e-6, 6e-6 + 1e-6], atol=1e-15)


def test_helix_slope_sets_unloaded_te_and_crowning_centres_load() -> None:
    slope = analyse(synthetic_model(SPUR, mods=Modifications(helix_slope=4e-6)), 4)
    np.testing.assert_allclose(slope.te_unloaded, -2e-6 * (1 - 1 / 30), rtol=1e-9)  # point nearest z = -b/2, b/60 inside
    crowned = synthetic_model(SPUR, mods=Modifications(crowning=30e-6), axial_points=31)
    sol = crowned.solve(0.9)  # single contact, one line z = -b/2 .. b/2
    force = sol.solution.force
    np.testing.assert_allclose(force, force[::-1], atol=1e-9 * force.sum())  # symmetric about mid face
    assert force[0] == 0.0 and force[15] > 0.0  # ends lifted, centre loaded
    assert sol.gap.min() == pytest.approx(0.0, abs=1e-15)


def test_tip_relief_unloads_the_relieved_pair() -> None:
    eps = SPUR.transverse_contact_ratio
    tau = 0.5 * (eps - 1)  # double contact: pair 1 near the pinion tip
    plain = synthetic_model(SPUR).solve(tau)
    relief = synthetic_model(SPUR, mods=Modifications(pinion_tip=Relief(8e-6, 3e-3))).solve(tau)
    older = [sol.solution.force[sol.points.pair == 1].sum() / sol.solution.force.sum() for sol in (plain, relief)]
    assert older[1] < older[0] - 0.05


def test_single_pair_from_engagement_to_disengagement_and_round_trip() -> None:
    res = analyse(synthetic_model(HELICAL), 8)
    age, k_s = res.single_pair()
    assert np.all(np.diff(age) > 0)
    assert age[0] >= 0 and age[-1] < HELICAL.transverse_contact_ratio + HELICAL.overlap_ratio
    assert k_s.max() < res.mesh_stiffness.max()
    back = LTCAResult.from_arrays(res.to_arrays())
    for name, value in res.to_arrays().items():
        np.testing.assert_array_equal(np.asarray(getattr(back, name)), value)


def test_body_matrix_interpolates_the_grid_and_couples_teeth_by_offset() -> None:
    comp = exponential_compliance(np.linspace(0.2, 0.6, 5), 20e-3, 9, K_LINE, 3e-3, 1.5, 0.25)
    roll, z = np.repeat(comp.roll_angles, 9), np.tile(comp.axial, 5)
    np.testing.assert_allclose(body_matrix(comp, roll, z, np.zeros(45, int)), comp.matrix[1], rtol=1e-12)
    two = body_matrix(comp, np.tile(roll, 2), np.tile(z, 2), np.repeat([0, -1], 45))
    np.testing.assert_allclose(two[:45, 45:], comp.matrix[2], rtol=1e-12)  # tooth 0 seen from tooth -1: offset +1
    mid = body_matrix(comp, np.array([0.25, 0.25]), np.array([0.0, 0.0]), np.array([0, 0]))  # between roll nodes
    m = comp.matrix[1]  # roll 0.25 is halfway between nodes 0 and 1, z = 0 is node 4: points 4, 13
    assert mid[0, 1] == pytest.approx(0.25 * (m[4, 4] + m[4, 13] + m[13, 4] + m[13, 13]), rel=1e-12)
