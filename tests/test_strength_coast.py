"""Root stress of the coast-loaded pair (issues 13 and 14), on small meshes.

- FE: the coast-flank loads get their own fillet stress influence from the same solve; a
  coast tip load puts tooth 0's coast fillet in tension and its drive fillet in compression.
- The influence seen in the mirror (the loaded view of ltca.flanks): points, tooth offsets and
  load columns turned, names kept, its own inverse.
- Superposition on the coast side: the forces of a coast-loaded LTCA, superposed on the
  mirrored coast influence, equal a direct FE solve with those forces on the coast flank of
  tooth 0, on teeth -1..1 (1e-9); the drive influence, or the coast influence not mirrored,
  misses by far more.
- Symmetric 20/20 pair: the coast-loaded strength equals the drive-loaded one, its history
  over the mesh cycle included, to the mirror asymmetry of the quad section mesh (below).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

import asymgear.fem.compliance as fc
from asymgear.fem.compliance import FemSettings, compliance, support_dofs
from asymgear.fem.elasticity import stiffness, vector_basis
from asymgear.fem.loads import surface_quadrature
from asymgear.fem.static import solve_fixed
from asymgear.fem.record import mirror_order
from asymgear.fem.stress import fillet_stress, principal
from asymgear.geometry import build_pair
from asymgear.ltca.analysis import LTCAModel, analyse
from asymgear.ltca.flanks import loaded_view
from asymgear.ltca.modifications import Modifications
from asymgear.ltca.plane import normal_force, plane_of_action
from asymgear.ltca.rootstress import observed_stress, pair_grid_loads
from asymgear.ltca.synthetic import pair_compliances
from asymgear.pipelines.context import StageContext
from asymgear.pipelines import cli
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec

E, NU = 206e9, 0.3
CASES = Path(__file__).resolve().parents[1] / "cases"
ASYM = CASES / "paper_asymmetric_25.toml"
SYM = CASES / "paper_symmetric_20.toml"
SMALL = FemSettings(refinement=0.5, profile_points=4, axial_points=4, max_offset=1, teeth_each_side=2)
NARROW = ["pair.face_width_mm=10"]


@pytest.fixture(scope="module")
def spec():
    return pair_spec(load_case(ASYM, NARROW))


@pytest.fixture(scope="module")
def run(spec):
    return compliance(build_pair(spec).pinion, SMALL, E, NU)


def _tip_row(run, side: str) -> np.ndarray:
    nr, nz = run.grids[side].shape
    load = np.zeros(nr * nz)
    load[(nr - 1) * nz:] = 1.0
    return load


def test_coast_loads_have_their_own_influence_with_the_coast_fillet_in_tension(run) -> None:
    drive, coast = run.stresses["drive"], run.stresses["coast"]
    assert (drive.loaded_flank, coast.loaded_flank) == ("drive", "coast")
    assert np.array_equal(coast.points, drive.points) and coast.stress.shape[-1] == run.coast.matrix.shape[1]
    load = _tip_row(run, "coast")
    k0 = list(coast.aligned("coast").offsets).index(0)
    s1, _ = principal(coast.aligned("coast").stress[k0] @ load)
    _, s2 = principal(coast.aligned("drive").stress[k0] @ load)
    assert s1.max() > 0 > s2.min()
    assert s1.max() > -principal(coast.aligned("coast").stress[k0] @ load)[1].min()  # tension is its main state
    # and the other way round under the drive tip load
    d1, _ = principal(drive.aligned("drive").stress[k0] @ _tip_row(run, "drive"))
    assert d1.max() > 0


def test_the_mirrored_influence_turns_points_teeth_and_loads(run) -> None:
    coast = run.stresses["coast"]
    axial = run.grids["coast"].axial
    seen = coast.seen_mirrored(axial)
    assert seen.loaded_flank == "coast" and np.array_equal(seen.side, coast.side)
    assert np.array_equal(seen.tooth, -coast.tooth)
    assert np.allclose(seen.points[:, [0, 2]], -coast.points[:, [0, 2]]) and np.array_equal(seen.points[:, 1], coast.points[:, 1])
    nz = axial.size
    assert np.array_equal(seen.stress[..., nz - 1], coast.stress[..., 0])  # grid point (0, nz - 1) is old (0, 0)
    back = seen.seen_mirrored(axial)
    assert np.array_equal(back.stress, coast.stress) and np.array_equal(back.points, coast.points)
    assert np.array_equal(mirror_order(axial, 3 * nz), np.arange(3 * nz).reshape(3, nz)[:, ::-1].ravel())
    with pytest.raises(ValueError, match="not symmetric"):
        mirror_order(np.array([-1.0, 0.5]), 4)


@pytest.fixture(scope="module")
def coast_ltca(spec, run):
    """A coast-loaded LTCA in the loaded view: the FE pinion (coast grid) against a synthetic gear."""
    view = build_pair(spec.mirrored())
    _, gear = pair_compliances(plane_of_action(view), "coast", roll_points=6, axial_points=8)
    pair, pinion, gear, mods = loaded_view("coast", spec, run.coast, gear, Modifications())
    plane = plane_of_action(pair)
    model = LTCAModel(plane, pinion, gear, mods, E, NU, normal_force(100.0, plane.pinion_base_radius, plane.base_helix_angle), 11)
    return plane, pinion, analyse(model, 3)


def _direct_coast(run, pinion_gear, grid_load: np.ndarray):
    """Fillet stress of one FE solve with grid loads (N, the coast grid in the gear's own frame) on tooth 0's coast flank."""
    body = run.body
    basis = vector_basis(body.mesh)
    fixed = support_dofs(basis, body, SMALL.support)
    quad = surface_quadrature(basis, body.facets("coast_flank_0"), fc.FLANK_INTORDER)
    load = quad.operator @ (fc._tile_weights(quad, run.grids["coast"], 0.0) @ grid_load)
    u = solve_fixed(stiffness(basis.mesh, E, NU), load[:, None], fixed, basis.doflocs[:, ::3].T).displacement
    g = pinion_gear
    return fillet_stress("pinion", basis, body, u, g.teeth, g.twist_rate, SMALL.max_offset, E, NU, "coast")


def test_coast_superposition_of_ltca_forces_equals_a_direct_solve(spec, run, coast_ltca) -> None:
    """Pair 0's LTCA forces (pinion tooth 0) at one position of the coast-loaded view, spread on
    the grid by the LTCA's stencil and superposed on the mirrored coast influence, equal one FE
    solve with those forces on the coast flank (turned back to the gear's frame), on teeth
    -1, 0, 1 and both fillets (1e-9 of the peak). A view tooth t is the gear's tooth -t and a
    view layer z the gear's layer -z."""
    plane, pinion, res = coast_ltca
    i = int(np.argmax(res.pair_force[:, 0]))
    loads = pair_grid_loads(pinion, plane.pinion_roll, res, i, res.pair_force.shape[1])
    loads[1:] = 0.0  # the other pairs load other teeth: the tooth-translation model error is not tested here
    axial = run.grids["coast"].axial
    own_frame = loads[0][mirror_order(axial, loads.shape[1])]
    assert np.abs(own_frame - loads[0]).max() > 0.1 * loads[0].max()  # the helical load is not z-symmetric
    want = _direct_coast(run, build_pair(spec).pinion, own_frame)
    seen = run.stresses["coast"].seen_mirrored(axial)
    wrong = {"drive influence": run.stresses["drive"], "coast influence not mirrored": run.stresses["coast"]}
    for side in ("coast", "drive"):
        ref = want.aligned(side)
        teeth, got = observed_stress(seen.aligned(side), loads, direction=-1)
        for tooth in (-1, 0, 1):
            d = ref.stress[list(ref.offsets).index(-tooth)][:, ::-1, :, 0]  # the gear's tooth -t, z reversed
            g = got[list(teeth).index(tooth)]
            assert np.abs(g - d).max() <= 1e-9 * np.abs(d).max(), (side, tooth)
        d0 = ref.stress[list(ref.offsets).index(0)][:, ::-1, :, 0]
        for name, inf in wrong.items():
            t_w, g_w = observed_stress(inf.aligned(side), loads, direction=-1)
            assert np.abs(g_w[list(t_w).index(0)] - d0).max() > 0.1 * np.abs(d0).max(), (name, side)


#: Small FE model of the strength CLI tests (coarse mesh, 6 x 4 grid, 5 teeth on the ring, 10 mm face).
CLI_SMALL = ["fem.refinement=0.5", "fem.profile_points=6", "fem.axial_points=4", "fem.max_offset=1",
             "fem.teeth_each_side=2", "pair.face_width_mm=10"]
#: Symmetric pair, coast against drive: the quad section mesh is not mirror symmetric, so the
#: fillet nodes of the two sides sample the peak at slightly different places. Measured on this
#: model (refinement 0.5): tension peak 4.3 % (pinion) / 1.6 % (gear) apart, compression 3.2 % /
#: 0.6 %; on the pinion alone at refinement 1: 2.2 %, i.e. it falls with the mesh size (and
#: lies within the 2.2-3.6 % fillet convergence of docs/strength.md). The unmirrored coast
#: influence would be 56-100 % off.
MIRROR_TOL = 0.06


def test_symmetric_pair_coast_loaded_equals_drive_loaded(tmp_path: Path) -> None:
    from asymgear.pipelines.stages import strength as strength_stage

    def strength_json(*extra: str) -> dict:
        argv = ["strength", str(SYM), "--runs", str(tmp_path / "runs"), "--cache", str(tmp_path / "c.sqlite"), "--json", *extra]
        for o in CLI_SMALL:
            argv += ["--set", o]
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            assert cli.main(argv) == 0
        return json.loads(buf.getvalue())

    drive, coast = strength_json(), strength_json("--flank", "coast")
    for body in ("pinion", "gear"):
        d, c = drive["root_stress_MPa"][body], coast["root_stress_MPa"][body]
        assert c["coast_fillet_max"] == pytest.approx(d["drive_fillet_max"], rel=MIRROR_TOL)
        assert c["drive_fillet_min"] == pytest.approx(d["coast_fillet_min"], rel=MIRROR_TOL)
        assert coast["iso6336"]["sigma_F0_MPa"][body] == pytest.approx(drive["iso6336"]["sigma_F0_MPa"][body], rel=1e-12)
    assert coast["contact_stress_MPa"]["line_max"] == pytest.approx(drive["contact_stress_MPa"]["line_max"], rel=1e-3)
    # the whole history over the mesh cycle, fillet by fillet, at the same ages
    ctx = StageContext(tmp_path / "runs", tmp_path / "c.sqlite")
    cases = {f: load_case(SYM, [*CLI_SMALL, f"operating.loaded_flank={f}"]) for f in ("drive", "coast")}
    s = {f: strength_stage.result(case, ctx) for f, case in cases.items()}
    for body in ("pinion", "gear"):
        for hd, hc in zip(s["drive"].root[body], s["coast"].root[body]):
            assert hd.side != hc.side and hd.tension == hc.tension
            assert np.allclose(hd.age, hc.age, atol=1e-12) and np.allclose(hd.radius, hc.radius, rtol=1e-6)
            assert np.abs(hc.value - hd.value).max() <= MIRROR_TOL * np.abs(hd.value).max()
    assert math.isfinite(coast["fe_over_iso"]["root_pinion"])
