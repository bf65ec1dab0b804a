"""The coast flank's FE grid and its use (issue 14), on small meshes.

- Symmetric gear: the coast block is the drive block seen in the mirror (tooth offsets and z
  reversed) to the mesh's own asymmetry (gmsh's section mesh is not mirror symmetric):
  0.1 % of the peak, against 19 % without the mirror; reciprocity and signs of the coast block.
- The coast load grid covers the coast flank (form radius to tip) and the mesh nodes of the
  split coast involute lie on the true coast helicoid.
- Asymmetric 35/20 pair through the CLI: one FE solve stores one cache entry per flank; the
  coast K_m lies within +-25 % of ISO 6336-1 method B taken with the coast pressure angle and
  the coast contact ratio of ``check`` (which the coast LTCA reproduces).
- The coast plane of action of a spur 35/20 pair has two pairs in contact for the fraction
  eps_alpha,coast - 1 of a mesh period (the coast contact ratio of ``check``).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from asymgear.fem.compliance import Compliance, FemSettings, compliance
from asymgear.fem.record import mirror_grid
from asymgear.geometry import build_pair
from asymgear.ltca.plane import contact_points, plane_of_action
from asymgear.pipelines import cache
from asymgear.pipelines.cli import main
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec

CASES = Path(__file__).resolve().parents[1] / "cases"
SMALL = FemSettings(refinement=0.5, profile_points=4, axial_points=4, max_offset=1, teeth_each_side=2)
SMALL_KEYS = ["fem.refinement=0.5", "fem.profile_points=4", "fem.axial_points=4", "fem.max_offset=1", "fem.teeth_each_side=2"]


@pytest.fixture(scope="module")
def symmetric_run():
    gear = build_pair(pair_spec(load_case(CASES / "paper_symmetric_20.toml"))).pinion
    return gear, compliance(gear, SMALL, 206e9, 0.3)


def test_symmetric_coast_block_is_the_mirrored_drive_block(symmetric_run) -> None:
    _, run = symmetric_run
    d, c = run.compliance, run.coast
    assert (d.flank, c.flank) == ("drive", "coast")
    peak = np.abs(d.matrix).max()
    assert np.abs(c.mirrored().matrix - d.matrix).max() <= 3e-3 * peak
    assert np.abs(c.matrix - d.matrix).max() >= 0.05 * peak  # the mirror is not a no-op
    g0 = c.matrix[list(c.offsets).index(0)]
    assert np.abs(g0 - g0.T).max() <= 1e-6 * np.abs(g0).max() and np.all(np.diag(g0) > 0)
    back = Compliance.from_arrays(c.to_arrays())
    assert back.flank == "coast" and np.array_equal(back.mirrored().mirrored().matrix, c.matrix)


def test_mirror_grid_reverses_offsets_and_z() -> None:
    axial = np.array([-1.0, 0.0, 1.0])
    offsets = np.array([-1, 0, 1])
    m = np.arange(3 * 6 * 6, dtype=float).reshape(3, 6, 6)  # 2 radii x 3 z
    off, mm = mirror_grid(axial, offsets, m)
    assert off.tolist() == [-1, 0, 1]
    # new offset -1 is old +1; new point (ir, iz) is old (ir, 2 - iz)
    assert mm[0, 0, 1] == m[2, 2, 1] and mm[1, 3, 5] == m[1, 5, 3]
    with pytest.raises(ValueError, match="not symmetric"):
        mirror_grid(np.array([-1.0, 0.5]), offsets, m)


def test_coast_grid_and_mesh_on_the_coast_flank(symmetric_run) -> None:
    gear, run = symmetric_run
    grid = run.grids["coast"]
    assert grid.radius_edges[0] == pytest.approx(gear.form_radius_coast) and grid.radius_edges[-1] == pytest.approx(gear.tip_radius)
    body = run.body
    p = body.mesh.p
    pts = p[:, np.unique(body.mesh.facets[:, body.facets("coast_flank_0")])]
    rr = np.hypot(pts[0], pts[1])
    ang = np.arctan2(pts[1], pts[0]) - gear.twist_rate * pts[2]
    true = gear.flank("coast", rr)[0]
    # to 1 nm: the node where the coast fillet meets the involute is the profile's fillet end
    off = np.angle(np.exp(1j * (ang - np.arctan2(true[:, 1], true[:, 0])))) * rr
    assert np.abs(off).max() < 1e-9
    # every coast tile edge is a mesh node radius on the loaded tooth
    for r in grid.radius_knots:
        assert np.min(np.abs(rr - r)) < 1e-9 * r


@pytest.fixture(scope="module")
def asymmetric_stiffness(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    tmp = tmp_path_factory.mktemp("flanks")
    db = tmp / "c.sqlite"
    argv = ["stiffness", str(CASES / "paper_asymmetric_35.toml"), "--json", "--runs", str(tmp / "runs"), "--cache", str(db),
            "--set", "ltca.axial_points=12", "--set", "ltca.dense_positions=64"]
    for key in SMALL_KEYS:
        argv += ["--set", key]
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(argv) == 0
    return json.loads(buf.getvalue()), db


def test_one_fe_solve_stores_one_entry_per_flank(asymmetric_stiffness) -> None:
    _, db = asymmetric_stiffness
    fem_entries = [e for e in cache.entries(db) if e.kind == "fem.compliance"]
    assert sorted(e.inputs["flank"] for e in fem_entries) == ["coast", "drive"]


def test_asymmetric_coast_stiffness_within_iso_band(asymmetric_stiffness) -> None:
    out, _ = asymmetric_stiffness
    check = build_pair(pair_spec(load_case(CASES / "paper_asymmetric_35.toml")))
    coast = out["coast"]
    assert coast["transverse_contact_ratio"] == pytest.approx(check.transverse_contact_ratio["coast"], rel=1e-9)
    assert 0.75 <= coast["ratio_K_m_transverse_to_c_gamma_alpha"] <= 1.25
    assert 0.75 <= out["iso6336"]["ratio_K_m_transverse_to_c_gamma_alpha"] <= 1.25
    assert coast["mean_N_per_m"] != pytest.approx(out["mean_N_per_m"], rel=1e-3)  # the flanks differ


def test_coast_double_contact_fraction_is_the_coast_contact_ratio() -> None:
    case = load_case(CASES / "paper_asymmetric_35.toml", ["pair.helix_angle_deg=0"])
    spec = pair_spec(case)
    eps = build_pair(spec).transverse_contact_ratio
    plane = plane_of_action(build_pair(spec.mirrored()))
    tau = (np.arange(2000) + 0.5) / 2000
    pairs = np.array([len(np.unique(contact_points(plane, float(t), 4).pair)) for t in tau])
    assert np.mean(pairs == 2) == pytest.approx(eps["coast"] - 1.0, abs=1e-3)
    assert abs(eps["coast"] - eps["drive"]) > 0.3  # a drive-side plane would fail this
    assert math.isclose(plane.transverse_contact_ratio, eps["coast"], rel_tol=1e-12)
