"""Geometry physics checked against independent relations (involute, envelope, ISO 21771, integrals)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from asymgear.geometry import LABELS, build_pair
from asymgear.geometry.gear import SIDES
from asymgear.geometry.involute import rotate
from asymgear.geometry.pair import mesh_rotations, place
from asymgear.geometry.solid import sector_chain, solid_mesh
from asymgear.geometry.spec import PairSpec
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec

CASES = Path(__file__).resolve().parents[1] / "cases"
REL = 1e-9


def _pair(name: str = "paper_asymmetric_25", *overrides: str):
    return build_pair(pair_spec(load_case(CASES / f"{name}.toml", list(overrides))))


@pytest.fixture(scope="module")
def asym():
    return _pair()


def _tangents(gear, side, radii, h=1e-7):
    """Unit tangents of the flank by central differences in radius (independent of the code's normals)."""
    fwd, _ = gear.flank(side, radii * (1 + h))
    bwd, _ = gear.flank(side, radii * (1 - h))
    t = fwd - bwd
    return t / np.linalg.norm(t, axis=1, keepdims=True)


@pytest.mark.parametrize("which", ["pinion", "gear"])
@pytest.mark.parametrize("side", SIDES)
def test_involute_normal_tangent_to_base_circle(asym, which, side) -> None:
    g = getattr(asym, which)
    radii = np.linspace(g.form_radius(side), g.tip_radius, 50)
    pts, nrm = g.flank(side, radii)
    t = _tangents(g, side, radii)
    # distance from the axis to the normal line = |P . t| must be the flank's base radius
    dist = np.abs(np.einsum("ij,ij->i", pts, t))
    assert np.max(np.abs(dist / g.base_radius(side) - 1)) < REL
    assert np.max(np.abs(np.einsum("ij,ij->i", nrm, t))) < 1e-7
    assert np.allclose(np.linalg.norm(nrm, axis=1), 1.0)
    # outward: towards the space (clockwise of the tooth for drive, counter-clockwise for coast)
    towards_space = np.stack([pts[:, 1], -pts[:, 0]], axis=1) * (1 if side == "drive" else -1)
    assert np.all(np.einsum("ij,ij->i", nrm, towards_space) > 0)
    assert np.allclose(np.linalg.norm(pts, axis=1), radii, rtol=1e-13)


@pytest.mark.parametrize("side", SIDES)
def test_rack_flank_envelope_is_the_involute(asym, side) -> None:
    """The straight rack flank, rolled on the pitch circle (Willis), generates flank()."""
    from asymgear.geometry.rack import envelope

    g = asym.pinion
    s = g.spec
    at, r = g.transverse_pressure_angle(side), g.pitch_radius
    y = np.linspace(r - 1.0e-3, r + s.addendum_coefficient * s.normal_module, 40)
    half = math.pi * g.transverse_module / 4 + s.profile_shift_coefficient * s.normal_module * math.tan(at)
    line = np.stack([half - (y - r) * math.tan(at), y], axis=1)
    normal = np.tile([-math.cos(at), -math.sin(at)], (len(y), 1))
    gen = envelope(line, normal, r)
    if side == "coast":
        gen[:, 0] *= -1
    expected, _ = g.flank(side, np.linalg.norm(gen, axis=1))
    assert np.max(np.linalg.norm(gen - expected, axis=1)) < 1e-12 * r


def _ellipse_level(gear, side, pts, phi):
    """((X - xc)/a)^2 + ((Y - yc)/b)^2 of gear points in the rack frame at rolling angle phi."""
    r = gear.pitch_radius
    p = pts.copy()
    if side == "coast":
        p[:, 0] *= -1
    c, s = math.cos(phi), math.sin(phi)
    X = c * p[:, 0] - s * p[:, 1] + r * phi
    Y = s * p[:, 0] + c * p[:, 1]
    rho = gear.normal_module * getattr(gear.spec, f"tip_radius_coefficient_{side}")
    xc, yc = gear.round_centre(side)
    return ((X - xc) * math.cos(gear.helix_angle) / rho) ** 2 + ((Y - yc) / rho) ** 2


@pytest.mark.parametrize("helical", [False, True])
@pytest.mark.parametrize("side", SIDES)
def test_fillet_is_the_envelope_of_the_rack_tip_round(helical, side) -> None:
    """Spur: every fillet point is exactly rho from the path of the tip-round centre.
    Helical: the transverse tip round is an ellipse; its level function is exactly 1 there.
    Either way the moving round never enters the fillet (level >= 1 at every instant)."""
    pair = _pair("paper_asymmetric_25", *([] if helical else ["pair.helix_angle_deg=0"]))
    g = pair.pinion
    pts = g.fillet(side, 25)
    phis = np.linspace(-0.6, 0.6, 2401)
    levels = np.array([_ellipse_level(g, side, pts, ph) for ph in phis])
    assert levels.min() > 1 - 1e-9
    for k in range(len(pts)):
        j = int(np.argmin(levels[:, k]))
        res = minimize_scalar(lambda ph: _ellipse_level(g, side, pts[k : k + 1], ph)[0],
                              bracket=(phis[j - 1], phis[j], phis[j + 1]), tol=1e-12)
        assert abs(res.fun - 1) < 1e-9
        if not helical:  # distance to the trochoid of the centre == rho
            assert abs(math.sqrt(res.fun) - 1) < 1e-9
    # the fillet starts at the involute's form point and ends on the root circle
    form, _ = g.flank(side, [g.form_radius(side)])
    assert np.linalg.norm(pts[0] - form[0]) < 1e-12
    assert abs(np.linalg.norm(pts[-1]) - g.root_radius) < 1e-12


def _iso_contact_ratio(z1, z2, mn, beta, alpha_n, ha, x1, x2, b):
    """ISO 21771 closed form for a symmetric rack (independent of the code)."""
    mt = mn / math.cos(beta)
    at = math.atan(math.tan(alpha_n) / math.cos(beta))
    d1, d2 = z1 * mt, z2 * mt
    db1, db2 = d1 * math.cos(at), d2 * math.cos(at)
    da1, da2 = d1 + 2 * mn * (ha + x1), d2 + 2 * mn * (ha + x2)
    inv_w = math.tan(at) - at + 2 * math.tan(alpha_n) * (x1 + x2) / (z1 + z2)
    aw_t = brentq(lambda a: math.tan(a) - a - inv_w, 1e-6, 1.5)
    a_w = 0.5 * (d1 + d2) * math.cos(at) / math.cos(aw_t)
    eps_a = (0.5 * math.sqrt(da1**2 - db1**2) + 0.5 * math.sqrt(da2**2 - db2**2) - a_w * math.sin(aw_t)) / (math.pi * mt * math.cos(at))
    return a_w, eps_a, b * math.sin(beta) / (math.pi * mn)


@pytest.mark.parametrize("x1, x2", [(0.0, 0.0), (0.3, 0.2), (0.25, -0.25)])
def test_symmetric_contact_ratio_iso21771(x1, x2) -> None:
    pair = _pair("paper_symmetric_20", f"rack.pinion_profile_shift_coefficient={x1}", f"rack.gear_profile_shift_coefficient={x2}")
    a_w, eps_a, eps_b = _iso_contact_ratio(26, 75, 2e-3, math.radians(21.5), math.radians(20), 1.0, x1, x2, 30e-3)
    assert pair.centre_distance == pytest.approx(a_w, rel=1e-12)
    for side in SIDES:
        assert pair.transverse_contact_ratio[side] == pytest.approx(eps_a, rel=1e-10)
        assert pair.total_contact_ratio[side] == pytest.approx(eps_a + eps_b, rel=1e-10)
    assert pair.overlap_ratio == pytest.approx(eps_b, rel=1e-12)


def test_paper_table3_20_degree_row() -> None:
    """Table 3 of the paper, 20/20 row (given to 3 decimals): 1.550 transverse, 3.300 total."""
    pair = _pair("paper_symmetric_20")
    assert abs(pair.transverse_contact_ratio["drive"] - 1.550) < 5e-4
    # the paper adds the rounded parts: 1.550 + 1.750 (ours 1.54957 + 1.74991 = 3.29949)
    assert round(pair.transverse_contact_ratio["drive"], 3) + round(pair.overlap_ratio, 3) == pytest.approx(3.300, abs=1e-12)


def test_table3_trend_drive_contact_ratio_falls_with_pressure_angle() -> None:
    """Table 3's trend: the drive-flank transverse contact ratio falls as alpha_d grows; the
    coast flank (20 deg) keeps the symmetric value. Tip rounds small enough for the 40 deg rack."""
    rows = [_pair("paper_asymmetric_25", f"rack.pressure_angle_drive_deg={a}", "rack.tip_radius_coefficient_drive=0.05",
                  "rack.tip_radius_coefficient_coast=0.05") for a in (20, 25, 30, 35, 40)]
    drive = [p.transverse_contact_ratio["drive"] for p in rows]
    assert all(b < a for a, b in zip(drive, drive[1:]))
    assert all(p.transverse_contact_ratio["coast"] == pytest.approx(drive[0], rel=1e-12) for p in rows)


def _backlash_on_coast_line(pair) -> float:
    """Gap along the coast line of action between pinion tooth 0 and gear tooth -1 with drive flanks touching."""
    phi1, phi2 = mesh_rotations(pair)
    a, rw1 = pair.centre_distance, pair.working_pitch_radius("pinion")
    aw = pair.working_pressure_angle("coast")
    d = np.array([-math.cos(aw), math.sin(aw)])
    origin = np.array([0.0, rw1])
    normal = np.array([-d[1], d[0]])

    def hit(g, phi, centre, offset):
        def f(r):
            p, _ = g.flank("coast", np.array([r]))
            q = place(rotate(p, offset * 2 * math.pi / g.teeth), phi, centre)[0]
            return float((q - origin) @ normal), float((q - origin) @ d)

        r = brentq(lambda rr: f(rr)[0], g.base_radius("coast") * (1 + 1e-9), g.tip_radius)
        return f(r)[1]

    return hit(pair.pinion, phi1, (0.0, 0.0), 0) - hit(pair.gear, phi2, (0.0, a), -1)


@pytest.mark.parametrize("x1, x2", [(0.0, 0.0), (0.4, 0.1), (0.3, -0.1)])
def test_zero_backlash_centre_distance_asymmetric(x1, x2) -> None:
    """With the drive flanks in contact, the coast flanks touch too (no backlash) at the computed a."""
    pair = _pair("paper_asymmetric_25", f"rack.pinion_profile_shift_coefficient={x1}", f"rack.gear_profile_shift_coefficient={x2}")
    assert abs(_backlash_on_coast_line(pair)) < 1e-12
    # and the drive flanks do touch at the pitch point
    phi1, phi2 = mesh_rotations(pair)
    rw1, rw2 = pair.working_pitch_radius("pinion"), pair.working_pitch_radius("gear")
    p, _ = pair.pinion.flank("drive", [rw1])
    q, _ = pair.gear.flank("drive", [rw2])
    assert np.linalg.norm(place(p, phi1, (0, 0)) - place(q, phi2, (0, pair.centre_distance))) < 1e-12


def test_line_of_action_ends_on_the_tip_circles(asym) -> None:
    for side in SIDES:
        aw = asym.working_pressure_angle(side)
        rw1 = asym.working_pitch_radius("pinion")
        d = np.array([math.cos(aw), math.sin(aw)])
        t1 = np.array([0.0, rw1]) - rw1 * math.sin(aw) * d
        assert np.linalg.norm(t1) == pytest.approx(asym.pinion.base_radius(side), rel=1e-12)
        start = t1 + getattr(asym, f"line_of_action_start_{side}") * d
        end = t1 + getattr(asym, f"line_of_action_end_{side}") * d
        assert np.linalg.norm(start - [0, asym.centre_distance]) == pytest.approx(asym.gear.tip_radius, rel=1e-12)
        assert np.linalg.norm(end) == pytest.approx(asym.pinion.tip_radius, rel=1e-12)
        assert asym.path_of_contact[side] / asym.base_pitch_drive == pytest.approx(
            asym.transverse_contact_ratio[side] * getattr(asym, f"base_pitch_{side}") / asym.base_pitch_drive)


@pytest.mark.parametrize("x", [0.0, 0.35])
def test_pitch_thickness(x) -> None:
    g = _pair("paper_asymmetric_25", f"rack.pinion_profile_shift_coefficient={x}", f"rack.gear_profile_shift_coefficient={-x}").pinion
    r = g.pitch_radius
    pd, _ = g.flank("drive", [r])
    pc, _ = g.flank("coast", [r])
    arc = r * (math.atan2(pc[0, 1], pc[0, 0]) - math.atan2(pd[0, 1], pd[0, 0]))
    s = g.spec
    expected = math.pi * g.transverse_module / 2 + x * s.normal_module * sum(math.tan(g.transverse_pressure_angle(k)) for k in SIDES)
    assert arc == pytest.approx(expected, rel=1e-12)
    if x == 0:
        assert arc == pytest.approx(math.pi * g.transverse_module / 2, rel=1e-12)


def test_pointed_tip_radius_is_where_the_flanks_meet(asym) -> None:
    for g in (asym.pinion, asym.gear):
        rp = g.pointed_tip_radius
        assert rp > g.tip_radius
        pd, _ = g.flank("drive", [rp])
        pc, _ = g.flank("coast", [rp])
        assert np.linalg.norm(pd - pc) < REL * rp
        below_d, _ = g.flank("drive", [0.999 * rp])
        below_c, _ = g.flank("coast", [0.999 * rp])
        assert math.atan2(below_c[0, 1], below_c[0, 0]) > math.atan2(below_d[0, 1], below_d[0, 0])
        # tip thickness reported is the arc between the flanks at r_a
        td, _ = g.flank("drive", [g.tip_radius])
        tc, _ = g.flank("coast", [g.tip_radius])
        arc = g.tip_radius * (math.atan2(tc[0, 1], tc[0, 0]) - math.atan2(td[0, 1], td[0, 0]))
        assert g.tip_thickness == pytest.approx(arc, rel=1e-12)


def test_profile_is_ordered_labelled_and_tiles(asym) -> None:
    for g in (asym.pinion, asym.gear):
        prof = g.profile(40, 15)
        ang = np.unwrap(np.arctan2(prof.points[:, 1], prof.points[:, 0]))
        assert np.all(np.diff(ang) < 0)  # clockwise, coast side first
        assert ang[0] - ang[-1] == pytest.approx(2 * math.pi / g.teeth, rel=1e-12)
        order = [LABELS[k] for k in prof.labels]
        runs = [order[0]] + [b for a, b in zip(order, order[1:]) if a != b]
        assert runs == ["root", "coast_fillet", "coast_involute", "tip", "drive_involute", "drive_fillet", "root"]
        r = np.linalg.norm(prof.points, axis=1)
        assert r.min() == pytest.approx(g.root_radius, rel=1e-12) and r.max() == pytest.approx(g.tip_radius, rel=1e-12)


def test_surface_normals_and_base_helix(asym) -> None:
    for g in (asym.pinion, asym.gear):
        for side in SIDES:
            radii = np.linspace(g.form_radius(side), g.tip_radius, 7)
            z = np.linspace(-g.face_width / 2, g.face_width / 2, 5)
            pts, nrm = g.surface(side, radii, z)
            h = 1e-7
            du = g.surface(side, radii * (1 + h), z)[0] - g.surface(side, radii * (1 - h), z)[0]
            dz = g.surface(side, radii, z + h * g.face_width)[0] - g.surface(side, radii, z - h * g.face_width)[0]
            for t in (du, dz):
                t /= np.linalg.norm(t, axis=-1, keepdims=True)
                assert np.max(np.abs(np.einsum("ijk,ijk->ij", nrm, t))) < 1e-7
            # involute helicoid: the normal is inclined to the transverse plane by the base helix angle
            beta_b = getattr(g, f"base_helix_angle_{side}")
            assert np.allclose(np.abs(nrm[..., 2]), math.sin(beta_b), rtol=1e-12)
            # the helix turns the section by b tan(beta) / r over the face width
            turn = np.arctan2(pts[0, -1, 1], pts[0, -1, 0]) - np.arctan2(pts[0, 0, 1], pts[0, 0, 0])
            assert abs(turn) == pytest.approx(g.face_width * math.tan(g.helix_angle) / g.pitch_radius, rel=1e-12)
            # ISO 1122-1 / AGMA 1012: a right-hand helix winds clockwise as it moves away from an
            # observer looking along the axis. Seen from z = -inf towards +z the plane is mirrored
            # (x -> -x), so the angle that observer sees is atan2(y, -x); clockwise = decreasing.
            seen = np.unwrap(np.arctan2(pts[0, :, 1], -pts[0, :, 0]))
            assert np.all(np.diff(seen) < 0) == (g.hand == "right")
            assert np.all(np.diff(seen) > 0) == (g.hand == "left")


def _polar_integrals(chain: np.ndarray, inner: float) -> tuple[float, float]:
    """Area and int r^2 dA by trapezoidal quadrature of the profile in polar form R(theta)."""
    theta = -np.unwrap(np.arctan2(chain[:, 1], chain[:, 0]))
    R = np.linalg.norm(chain, axis=1)
    area = np.trapezoid((R**2 - inner**2) / 2, theta)
    second = np.trapezoid((R**4 - inner**4) / 4, theta)
    return area, second


def test_mass_and_inertia_from_the_solid(asym) -> None:
    for g in (asym.pinion, asym.gear):
        # numerical integration of a dense profile in polar coordinates
        p = g.profile(800, 400).points
        area_t, second_t = _polar_integrals(p, g.inner_radius)
        mass = g.density * g.face_width * g.teeth * area_t
        inertia = g.density * g.face_width * g.teeth * second_t
        assert g.mass == pytest.approx(mass, rel=2e-6)
        assert g.polar_inertia == pytest.approx(inertia, rel=2e-6)
        # between the disks of the root and tip circles
        def disk(r: float) -> tuple[float, float]:
            return (g.density * math.pi * g.face_width * (r**2 - g.inner_radius**2),
                    0.5 * g.density * math.pi * g.face_width * (r**4 - g.inner_radius**4))

        assert disk(g.root_radius)[0] < g.mass < disk(g.tip_radius)[0]
        assert disk(g.root_radius)[1] < g.polar_inertia < disk(g.tip_radius)[1]
        assert g.polar_inertia_disk == pytest.approx(disk(g.base_radius_drive)[1], rel=1e-14)


@pytest.mark.parametrize("offsets", [None, (-1, 0, 1)])
def test_triangulated_solid_converges_to_profile_integration(asym, offsets) -> None:
    """Volume and polar inertia of the twisted, triangulated solid (trimesh) against the polar
    integration of its profile: the chords of the helix make the error O(dz^2)."""
    g = asym.pinion
    chain = g.outline(60, 25) if offsets is None else sector_chain(g, offsets, 60, 25)
    if offsets is None:
        chain = np.concatenate([chain, chain[:1]])
    area, second = _polar_integrals(chain, g.inner_radius)
    layers = [5, 9, 17, 33]
    err_v, err_j = [], []
    for n in layers:
        mesh = solid_mesh(g, 60, 25, n, offsets=offsets)
        assert mesh.is_watertight and mesh.is_winding_consistent
        mesh.density = g.density
        err_v.append(abs(mesh.volume / (area * g.face_width) - 1))
        if offsets is None:
            err_j.append(abs(mesh.moment_inertia[2, 2] / (g.density * g.face_width * second) - 1))
            assert np.allclose(mesh.center_mass, 0.0, atol=1e-9)
    dz = [1.0 / (n - 1) for n in layers]
    for err in (err_v, err_j) if offsets is None else (err_v,):
        slope = np.polyfit(np.log(dz[:3]), np.log(err[:3]), 1)[0]
        assert 1.7 < slope < 2.3
        assert err[-1] < 2e-4


def test_step_sector_volume(asym, tmp_path) -> None:
    """STEP of a 3-tooth sector (gmsh OCC loft), read back, has the volume of the triangulated sector."""
    import gmsh

    from asymgear.geometry.cad import step_bytes

    g = asym.pinion
    data = step_bytes(g, 16, 8, offsets=(-1, 0, 1))
    path = tmp_path / "sector.step"
    path.write_bytes(data)
    gmsh.initialize(readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        tags = gmsh.model.occ.importShapes(str(path))
        gmsh.model.occ.synchronize()
        vol = sum(gmsh.model.occ.getMass(d, t) for d, t in tags if d == 3) * 1e-9
    finally:
        gmsh.finalize()
    assert vol == pytest.approx(solid_mesh(g, 40, 16, 33, offsets=(-1, 0, 1)).volume, rel=5e-4)


def test_spec_checks_raise_input_error() -> None:
    from asymgear.geometry.errors import InputError

    spec = pair_spec(load_case(CASES / "paper_asymmetric_25.toml"))
    bad = PairSpec(pinion=replace(spec.pinion, face_width=-1.0), gear=spec.gear, min_tip_thickness=spec.min_tip_thickness)
    with pytest.raises(InputError, match="pair.face_width_mm"):
        build_pair(bad)
    bad = PairSpec(pinion=spec.pinion, gear=replace(spec.gear, hand="right"), min_tip_thickness=spec.min_tip_thickness)
    with pytest.raises(InputError, match="opposite hands"):
        build_pair(bad)
