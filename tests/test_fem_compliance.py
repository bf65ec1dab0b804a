"""Gear-body compliance on small meshes: groups, reciprocity, near-field split, body size, CLI."""

from __future__ import annotations

import json
import math
from pathlib import Path

import meshio
import numpy as np
import pytest

import asymgear.fem.compliance as fc
from asymgear.fem.compliance import Compliance, FemSettings, compliance, ring_mesh
from asymgear.fem.solvers import pardiso_available
from asymgear.geometry import build_pair
from asymgear.geometry.errors import InputError
from asymgear.pipelines.cli import main
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec

CASE = Path(__file__).resolve().parents[1] / "cases" / "paper_asymmetric_25.toml"
E, NU = 206e9, 0.3
#: A small model that still has the physics: coarse mesh, 4 x 4 grid, 5 teeth on the ring.
SMALL = FemSettings(refinement=0.5, profile_points=4, axial_points=4, max_offset=1, teeth_each_side=2)
SMALL_KEYS = [
    "fem.refinement=0.5", "fem.profile_points=4", "fem.axial_points=4", "fem.max_offset=1", "fem.teeth_each_side=2",
]


@pytest.fixture(scope="module")
def pinion():
    return build_pair(pair_spec(load_case(CASE))).pinion


SOLVED: list = []


@pytest.fixture(scope="module")
def small_run(pinion):
    return compliance(pinion, SMALL, E, NU, on_solved=SOLVED.append)


def test_solved_blocks_reach_the_hook_and_give_the_matrix(small_run) -> None:
    """The hook sees every unit load of each flank once, and its displacements are the ones measured."""
    for side, result in (("drive", small_run.compliance), ("coast", small_run.coast)):
        blocks = [b for b in SOLVED if b.flank == side]
        columns = np.concatenate([b.columns for b in blocks])
        assert np.array_equal(np.sort(columns), np.arange(result.matrix.shape[1]))
        b = blocks[-1]
        assert b.grid is small_run.grids[side]
        assert b.displacement.shape == (b.basis.N, len(b.columns)) and np.all(b.displacement[b.fixed] == 0.0)
        offsets, measures = fc.flank_measures(b.gear, SMALL, b.basis, b.body, b.grid, side)
        k = list(offsets).index(1)
        measured = measures[k].T @ b.displacement  # tooth +1 has no near field subtracted
        np.testing.assert_allclose(measured, result.matrix[k][:, b.columns], rtol=1e-12, atol=0)


def test_ring_mesh_groups(pinion, tmp_path: Path) -> None:
    body, grids = ring_mesh(pinion, SMALL)
    assert set(grids) == {"drive", "coast"}
    names = set(body.mesh.boundaries)
    for k in range(-2, 3):
        assert {f"drive_flank_{k}", f"coast_flank_{k}"} <= names
    assert {"drive_fillet", "coast_fillet", "tip", "root", "rim", "bore", "face_minus", "face_plus"} <= names
    # bore facets lie on the inner radius, flank facets between the form and tip radii
    p = body.mesh.p
    bore = p[:, body.mesh.facets[:, body.facets("bore")]]
    assert np.allclose(np.hypot(bore[0], bore[1]), pinion.inner_radius, rtol=1e-9)
    flank = p[:, body.mesh.facets[:, body.facets("drive_flank_0")]]
    r = np.hypot(flank[0], flank[1])
    assert r.min() >= pinion.form_radius_drive * (1 - 1e-9) and r.max() <= pinion.tip_radius * (1 + 1e-9)
    # corner nodes sit on the true helical flank: radius-angle relation of the involute
    flank_pts = p[:, np.unique(body.mesh.facets[:, body.facets("drive_flank_0")])]
    rr = np.hypot(flank_pts[0], flank_pts[1])
    turn = pinion.twist_rate * flank_pts[2]
    ang = np.arctan2(flank_pts[1], flank_pts[0]) - turn
    true = pinion.flank("drive", rr)[0]
    assert np.allclose(ang, np.arctan2(true[:, 1], true[:, 0]), atol=1e-9)
    # export round trip
    m = body.to_meshio()
    for ext, fmt in (("vtu", "vtu"), ("msh", "gmsh22")):
        path = tmp_path / f"s.{ext}"
        meshio.write(path, m, file_format=fmt)
        back = meshio.read(path)
        assert sum(len(c.data) for c in back.cells) == sum(len(c.data) for c in m.cells)


def test_reciprocity_and_signs(small_run) -> None:
    c = small_run.compliance
    g0 = c.matrix[list(c.offsets).index(0)]
    assert np.abs(g0 - g0.T).max() <= 1e-6 * np.abs(g0).max()
    assert np.all(np.diag(g0) > 0)
    # a tooth deflects more under its own load than its neighbours do
    mid = c.matrix.shape[1] // 2
    assert np.all(c.matrix[:, mid, mid] <= g0[mid, mid])
    assert np.all(c.matrix > -1e-3 * g0.max())


def test_compliance_record_round_trip(small_run) -> None:
    c = small_run.compliance
    back = Compliance.from_arrays(c.to_arrays())
    assert back.gear == "pinion" and np.array_equal(back.matrix, c.matrix)
    assert np.allclose(np.sqrt(c.radii**2 / (1 + c.roll_angles**2)), c.radii[0] / math.sqrt(1 + c.roll_angles[0] ** 2))
    assert c.axial.min() >= -0.015 and c.axial.max() <= 0.015


def test_near_field_split_is_mesh_independent(pinion, small_run) -> None:
    """The near field taken out of the FE tile compliance is the analytic half-space of the
    tiles: identical on a finer FE mesh, so the split adds no mesh dependence, and the far
    field left (FE minus near field) changes little under refinement.

    Measured (refinement 0.5 -> 0.8, 32514 -> 86910 dofs, inner grid points): far field
    1.6 %, raw FE tile compliance 0.5 %; both change by the same m/N, the half-space part
    being exact. (With 9x smaller tiles, 12 x 12 instead of 4 x 4 on the 0.5 mesh, the far
    field changes by 30-40 %: this coarse mesh does not resolve such tiles.)
    """
    settings = FemSettings(**{**SMALL.__dict__, "refinement": 0.8})
    fine = compliance(pinion, settings, E, NU)
    assert fine.dofs > 1.3 * small_run.dofs
    near = [fc._near_field(pinion, ring_mesh(pinion, s)[1]["drive"], E, NU) for s in (SMALL, settings)]
    np.testing.assert_array_equal(near[0], near[1])
    k0 = list(fine.compliance.offsets).index(0)
    raw = [r.compliance.matrix[k0] + n for r, n in zip((small_run, fine), near)]
    assert np.median(np.diag(near[0]) / np.diag(raw[0])) > 0.3  # the near field is a large part (about 40 %) of it
    a, b = small_run.compliance.diagonal(), fine.compliance.diagonal()
    inner = (slice(None, -1), slice(1, -1))  # away from the tip and the face ends
    # with the fillets at 0.15 m_n (for the root stress) the root row converges non-monotonically:
    # 3.749e-10 / 3.635e-10 / 3.680e-10 m/N at refinement 0.5 / 0.8 / 1.2, both coarse levels
    # within 2 % of the finest; 1.3 % apart with 0.3 m_n fillets (which under-resolved the root row by 3 %)
    assert np.abs(a[inner] / b[inner] - 1).max() < 0.035


def test_one_more_tooth_each_side_changes_little(pinion, small_run) -> None:
    more = compliance(pinion, FemSettings(**{**SMALL.__dict__, "teeth_each_side": 3}), E, NU)
    # the option took effect: two more teeth on the ring (each at least a few elements)
    groups = set(more.body.mesh.boundaries)
    assert {"drive_flank_3", "drive_flank_-3"} <= groups and "drive_flank_3" not in small_run.body.mesh.boundaries
    assert more.elements > small_run.elements + 20
    a, b = small_run.compliance.matrix, more.compliance.matrix
    k0 = int(np.flatnonzero(small_run.compliance.offsets == 0)[0])
    change = np.abs(a[k0] - b[k0]).max() / np.abs(b[k0]).max()
    # ... and changed the loaded tooth's compliance, by far less than 1 %
    assert 1e-6 < change < 0.01


def test_bore_shoulder_support_is_softer(pinion, small_run) -> None:
    sliding = compliance(pinion, FemSettings(**{**SMALL.__dict__, "support": "bore_shoulder"}), E, NU)
    d0, d1 = small_run.compliance.diagonal(), sliding.compliance.diagonal()
    # the same mesh with constraints removed: no point is stiffer (energy argument) ...
    assert sliding.dofs == small_run.dofs
    assert np.all(d1 >= d0 * (1 - 1e-9))
    # ... and the freed axial bore motion makes the tooth measurably softer (not round-off)
    assert np.mean(d1 / d0 - 1.0) > 1e-4


def test_unsupported_settings_are_input_errors(pinion) -> None:
    with pytest.raises(InputError, match="fem.max_offset"):
        ring_mesh(pinion, FemSettings(max_offset=3, teeth_each_side=2))
    with pytest.raises(InputError, match="fem.teeth_each_side"):
        ring_mesh(pinion, FemSettings(teeth_each_side=7))


def test_cli_fem_json_and_cache(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["fem", str(CASE), "--json", "--runs", str(tmp_path / "runs"), "--cache", str(tmp_path / "c.sqlite")]
    for key in SMALL_KEYS:
        args += ["--set", key]
    solver = "pardiso" if pardiso_available() else "superlu"
    args += ["--set", "fem.teeth_each_side=1", "--set", "fem.refinement=0.4"]
    assert main(args + ["--solver", solver]) == 0
    first = json.loads(capsys.readouterr().out)
    for name in ("pinion", "gear"):
        s = first[name]
        assert {"dofs", "elements", "solver", "assemble_s", "factor_s", "solve_s", "near_field_s", "load_points",
                "pitch_point_compliance_m_per_N", "min_scaled_jacobian", "peak_rss_MB"} <= set(s)
        assert 0.0 < s["min_scaled_jacobian"] <= 1.0 and 10.0 < s["peak_rss_MB"] < 24e3
        assert s["solver"] == solver and s["load_points"] == 16
        assert 1e-11 < s["pitch_point_compliance_m_per_N"] < 1e-8
    assert first["source"] == "computed"
    assert (tmp_path / "runs" / CASE.stem / "fem" / "compliance_gear.npz").is_file()
    # the solver does not change the result: a second run is served from the cache
    assert main(args + ["--solver", "superlu"]) == 0
    second = json.loads(capsys.readouterr().out)
    assert second["source"] == "cache"
    assert second["pinion"]["pitch_point_compliance_m_per_N"] == first["pinion"]["pitch_point_compliance_m_per_N"]


def test_cli_bad_fem_setting_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["fem", str(CASE), "--runs", str(tmp_path), "--cache", str(tmp_path / "c.sqlite"),
                 "--set", "fem.teeth_each_side=7"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "fem.teeth_each_side" in err[0]


def test_cli_mesh_writes_msh_and_vtu(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["mesh", str(CASE), "--json", "--runs", str(tmp_path)]
    for key in SMALL_KEYS:
        args += ["--set", key]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    folder = tmp_path / CASE.stem / "fem"
    for name in ("pinion", "gear"):
        assert out[name]["groups"]["drive_flank_0"] > 0 and out[name]["dofs"] > 0
        for ext in ("msh", "vtu"):
            back = meshio.read(folder / f"body_{name}.{ext}")
            assert "hexahedron" in back.cells_dict


def test_flank_quadrature_on_thin_elements() -> None:
    """The 20/20 pinion's drive flank 0 (default mesh) has thin elements where skfem's Newton
    inverse of the element map stalls at round-off above its 1e-12 tolerance; the direct
    facet-to-reference map gives the same quadrature as FacetBasis where that converges,
    integrates the flank area and keeps the shape functions a partition of unity."""
    from skfem import FacetBasis

    from asymgear.fem.elasticity import vector_basis
    from asymgear.fem.loads import surface_quadrature

    gear = build_pair(pair_spec(load_case(CASE.parent / "paper_symmetric_20.toml"))).pinion
    body, _ = ring_mesh(gear, FemSettings())
    basis = vector_basis(body.mesh)
    p = body.mesh.p
    for group in ("drive_flank_0", "drive_flank_1"):
        f = body.facets(group)
        q = surface_quadrature(basis, f, fc.FLANK_INTORDER, direction=np.array([1.0, 0.0, 0.0]))
        # area: exact (= a high-order quadrature of the same bilinear facets) and close to the
        # diagonal formula (exact for plane quadrilaterals; the helical facets are slightly warped)
        fine = surface_quadrature(basis, f, 30)
        c = p[:, body.mesh.facets[:, f]]  # (3, 4, nf), facet vertices in cycle order
        diag = 0.5 * np.linalg.norm(np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1], axis=0), axis=0).sum()
        assert q.weights.sum() == pytest.approx(fine.weights.sum(), rel=1e-12)
        assert q.weights.sum() == pytest.approx(diag, rel=2e-4)
        assert np.allclose(np.asarray(q.operator.sum(axis=0)).ravel(), q.weights, rtol=1e-10, atol=0.0)
        assert np.allclose(np.linalg.norm(q.normals, axis=1), 1.0, atol=1e-12)
        try:
            fb = FacetBasis(basis.mesh, basis.elem, facets=f, intorder=fc.FLANK_INTORDER)
        except Exception:
            assert group == "drive_flank_0"  # the facet set the Newton inverse fails on
            continue
        assert np.allclose(q.points, np.array(fb.global_coordinates()).reshape(3, -1).T, rtol=0.0, atol=1e-15)
        assert np.allclose(q.normals, np.array(fb.normals).reshape(3, -1).T, rtol=0.0, atol=1e-10)


def test_torque_never_triggers_a_new_fe() -> None:
    """The FE cache key holds what shapes the bodies, not the load: one FE serves every torque."""
    from asymgear.pipelines.stages.fem import cache_inputs

    base = cache_inputs(load_case(CASE))
    assert cache_inputs(load_case(CASE, ["operating.pinion_torque_Nm=200.0"])) == base
    assert cache_inputs(load_case(CASE, ["operating.pinion_speed_rpm=3000.0"])) == base
    assert cache_inputs(load_case(CASE, ["rack.pressure_angle_drive_deg=26.0"])) != base
