"""Stress recovery on the FE code itself: cantilever bending stress, plate with a hole (Howland),
convergence rates; the fillet influence of a gear body: signs, superposition against a direct
FE solve, bad input."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from skfem import MeshHex

import asymgear.fem.compliance as fc
from asymgear.fem.compliance import FemSettings, compliance, support_dofs
from asymgear.fem.elasticity import stiffness, vector_basis
from asymgear.fem.loads import surface_quadrature
from asymgear.fem.mesh import Outline, mesh_solid
from asymgear.fem.static import solve_fixed
from asymgear.fem.stress import StressInfluence, fillet_points, fillet_stress, principal, recovery_operator, surface_nodes, tangent_frames
from asymgear.geometry import build_pair
from asymgear.geometry.errors import InputError
from asymgear.ltca.rootstress import observed_stress
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec

E, NU = 200e9, 0.3
CASE = Path(__file__).resolve().parents[1] / "cases" / "paper_asymmetric_25.toml"


# --- cantilever: sigma_zz = -6 P (L - z) / (W H^2) on the top face (tip load +y at z = L) -------------

W, H, L, P = 0.01, 0.01, 0.1, 1000.0


def _cantilever_top_stress(n: int) -> np.ndarray:
    """sigma_ll / beam theory at the top-face nodes at mid-length (n x n x 10 n hexahedra)."""
    mesh = MeshHex.init_tensor(np.linspace(0, W, n + 1), np.linspace(0, H, n + 1), np.linspace(0, L, 10 * n + 1))
    basis = vector_basis(mesh)
    k = stiffness(basis.mesh, E, NU)
    end = surface_quadrature(basis, mesh.facets_satisfying(lambda x: np.isclose(x[2], L)), 4, direction=np.array([0.0, 1.0, 0.0]))
    load = end.operator @ np.full(len(end.weights), P / end.weights.sum())
    fixed = basis.get_dofs(mesh.facets_satisfying(lambda x: np.isclose(x[2], 0.0))).all()
    u = solve_fixed(k, load[:, None], fixed, basis.doflocs[:, ::3].T).displacement
    nodes = np.flatnonzero(np.isclose(mesh.p[1], H) & np.isclose(mesh.p[2], L / 2))
    frames = tangent_frames(np.tile([0.0, 1.0, 0.0], (len(nodes), 1)))  # t = -x, l = +z
    s = (recovery_operator(basis, nodes, frames, E, NU) @ u).reshape(len(nodes), 3)
    return s[:, 1] / (-6.0 * P * (L - L / 2) / (W * H**2))


def test_cantilever_root_bending_stress_converges_to_beam_theory() -> None:
    errors = [np.abs(_cantilever_top_stress(n) - 1.0).max() for n in (1, 2)]
    # the bending stress is linear through the depth, which the 20-node element holds: the
    # recovered surface stress is within 3e-5 on one element through the depth, 1e-7 on two
    # (observed order ~8: the error left is the clamp's and the load's end effects)
    assert errors[0] < 1e-4 and errors[1] < 1e-6, errors
    assert errors[1] < errors[0] / 16.0


# --- plate with a hole: Howland's K_t = 3.14 (gross section) at d/W = 0.2 ------------------------------

A = 0.002  # hole radius, m
WIDTH = 10 * A  # d / W = 0.2
LENGTH = 4 * WIDTH
THICK = 0.2 * A  # thin: plane stress
SIGMA = 1e6
HOWLAND = 3.14  # Howland (1930), strip in tension, d/W = 0.2 (Peterson's chart; Heywood's 2 + (1 - d/W)^3 net gives 3.14)


def _plate(h: float) -> tuple[float, float]:
    """(sigma_tt / S at the hole's top, at its side) with element size h (hole h / 4)."""
    x0, y0 = LENGTH / 2, WIDTH / 2
    corners = [(-x0, -y0), (x0, -y0), (x0, y0), (-x0, y0)]
    curves = tuple(np.array([corners[i], corners[(i + 1) % 4]]) for i in range(4))
    quarter = [A * np.array([[math.cos(q), math.sin(q)], [math.cos(q + math.pi / 2), math.sin(q + math.pi / 2)]])
               for q in (0.0, math.pi / 2, math.pi, 1.5 * math.pi)]
    hole = Outline(tuple(quarter), ("arc",) * 4, ("hole",) * 4, (h / 4,) * 4)
    outline = Outline(curves, ("line",) * 4, ("bottom", "right", "top", "left"), (h,) * 4, holes=(hole,))
    body = mesh_solid(outline, THICK, 0.0, np.array([-THICK / 2, THICK / 2]), "hex")
    basis = vector_basis(body.mesh)
    k = stiffness(basis.mesh, E, NU)
    load = np.zeros(basis.N)
    for group, sign in (("right", 1.0), ("left", -1.0)):
        q = surface_quadrature(basis, body.facets(group), 4, direction=np.array([sign, 0.0, 0.0]))
        load += q.operator @ np.full(len(q.weights), SIGMA)
    # statically determinate support of a self-equilibrated load: no reaction stresses
    p = body.mesh.p

    def corner(x: float, y: float) -> int:
        return int(np.argmin(np.hypot(p[0] - x, p[1] - y) + np.abs(p[2] + THICK / 2)))

    a, b, c = corner(-x0, -y0), corner(x0, -y0), corner(-x0, y0)
    fixed = np.array([3 * a, 3 * a + 1, 3 * a + 2, 3 * b + 1, 3 * b + 2, 3 * c + 2])
    u = solve_fixed(k, load[:, None], fixed, basis.doflocs[:, ::3].T).displacement
    nodes, normals = surface_nodes(body, "hole")
    s = (recovery_operator(basis, nodes, tangent_frames(normals), E, NU) @ u).reshape(len(nodes), 3)[:, 0] / SIGMA
    x, y = p[0, nodes], p[1, nodes]
    top = np.isclose(x, 0.0, atol=1e-9 * A) & (y > 0)
    side = np.isclose(y, 0.0, atol=1e-9 * A) & (x > 0)
    return float(s[top].mean()), float(s[side].mean())


def test_plate_with_hole_converges_to_howland() -> None:
    levels = [_plate(h) for h in (2 * A, A, A / 2)]
    k_t = np.array([t for t, _ in levels])
    errors = np.abs(k_t - HOWLAND)
    # measured 2.839, 3.073, 3.142: errors 9.6 %, 2.1 %, 0.06 % (observed order >= 2)
    assert errors[-1] < 0.01 * HOWLAND, k_t
    assert math.log2(errors[0] / errors[1]) > 1.5, k_t
    assert errors[2] < errors[1]
    # at the hole's side the hoop stress is compressive, -S for the infinite plate (Kirsch)
    assert -1.15 < levels[-1][1] < -0.85, levels


# --- the gear body's fillet influence ----------------------------------------------------------------

SMALL = FemSettings(refinement=0.5, profile_points=4, axial_points=4, max_offset=1, teeth_each_side=2)


@pytest.fixture(scope="module")
def pinion():
    return build_pair(pair_spec(load_case(CASE, ["pair.face_width_mm=10"]))).pinion


@pytest.fixture(scope="module")
def run(pinion):
    return compliance(pinion, SMALL, E, NU)


def test_fillet_influence_signs_and_record(run) -> None:
    st = run.stress
    assert st.loaded_flank == "drive" and set(np.unique(st.tooth)) == {-1, 0, 1}
    back = StressInfluence.from_arrays(st.to_arrays())
    assert np.array_equal(back.stress, st.stress) and back.gear == st.gear
    drive, coast = st.aligned("drive"), st.aligned("coast")
    k0 = list(drive.offsets).index(0)
    # a load at the tip row across the face bends tooth 0: drive fillet in tension, coast in compression
    nr, nz = run.grid.shape
    load = np.zeros(nr * nz)
    load[(nr - 1) * nz:] = 1.0
    s1, _ = principal(drive.stress[k0] @ load)
    _, s2 = principal(coast.stress[k0] @ load)
    assert s1.max() > 0 and s2.min() < 0
    # 4 N near the tip over 10 mm of face: the fillet stress is of the order of the
    # cantilever's 6 F h / (b s^2) with h ~ 2 m_n, s ~ 2 m_n: 6 * 4 * 4e-3 / (0.01 * 1.6e-5) = 0.6 MPa
    assert 0.2e6 < s1.max() < 2e6
    assert 0.2e6 < -s2.min() < 2e6
    # the largest tension sits on the loaded tooth's own drive fillet
    assert s1.max() > np.max(principal(drive.stress[list(drive.offsets).index(1)] @ load)[0])


def _direct(run, pinion, loads: dict[int, np.ndarray]) -> StressInfluence:
    """Fillet stress of one FE solve with grid loads ``loads[tooth]`` (N) on those teeth together."""
    body = run.body
    basis = vector_basis(body.mesh)
    k = stiffness(basis.mesh, E, NU)
    fixed = support_dofs(basis, body, SMALL.support)
    pitch = 2.0 * math.pi / pinion.teeth
    total = np.zeros(basis.N)
    coarse = fc.SIZES_IN_MODULE["measured"] * pinion.normal_module / SMALL.refinement
    for tooth, grid_load in loads.items():
        order = fc.FLANK_INTORDER if tooth == 0 else max(fc.FLANK_INTORDER, math.ceil(6.0 * coarse / run.grid.profile_lengths.min()))
        quad = surface_quadrature(basis, body.facets(f"drive_flank_{tooth}"), order)
        total += quad.operator @ (fc._tile_weights(quad, run.grid, tooth * pitch) @ grid_load)
    u = solve_fixed(k, total[:, None], fixed, basis.doflocs[:, ::3].T).displacement
    return fillet_stress("pinion", basis, body, u, pinion.teeth, pinion.twist_rate, SMALL.max_offset, E, NU)


def test_superposition_equals_a_direct_solve(run, pinion) -> None:
    """The stress on teeth -1, 0, 1 superposed from the influences of pair 0's loads (tooth 0)
    equals one FE solve with those loads, recovered at the same nodes (1e-9)."""
    nr, nz = run.grid.shape
    loads = np.random.default_rng(3).uniform(0.0, 1.0, (2, nr * nz))
    loads[1] = 0.0
    direct = _direct(run, pinion, {0: loads[0]})
    for side in ("drive", "coast"):
        teeth, superposed = observed_stress(run.stress.aligned(side), loads, direction=-1)
        want = direct.aligned(side)
        for tooth in (-1, 0, 1):
            d = want.stress[list(want.offsets).index(tooth)][..., 0]
            got = superposed[list(teeth).index(tooth)]
            assert np.abs(got - d).max() <= 1e-9 * np.abs(d).max()


def test_tooth_translation_invariance(run, pinion) -> None:
    """Loads on the neighbour tooth (pair 1 of a pinion, tooth -1) are superposed by turning the
    influence of tooth 0 by one pitch; the FE body is not invariant under that turn (its
    teeth stop at -m..m, tooth 0's mesh is finer on both flanks: the drive and the coast load
    tiles), so this is a model error, measured here on this coarse model with two teeth each
    side: 2.7 % of the peak with drive tiles only, 4.6 % with the coast tiles too before the
    section smoothing of the mesh, 5.9 % with both (38442 dofs)."""
    nr, nz = run.grid.shape
    loads = np.random.default_rng(4).uniform(0.0, 1.0, (2, nr * nz))
    direct = _direct(run, pinion, {0: loads[0], -1: loads[1]})
    teeth, superposed = observed_stress(run.stress.aligned("drive"), loads, direction=-1)
    want = direct.aligned("drive")
    d = want.stress[list(want.offsets).index(0)][..., 0]
    assert np.abs(superposed[list(teeth).index(0)] - d).max() <= 0.07 * np.abs(d).max()


def test_body_without_fillet_is_an_input_error() -> None:
    corners = np.array([[0, 0], [W, 0], [W, H], [0, H], [0, 0]], dtype=float)
    outline = Outline(tuple(corners[i : i + 2] for i in range(4)), ("line",) * 4, ("bottom", "right", "top", "left"), (H,) * 4)
    body = mesh_solid(outline, L, 0.0, np.linspace(-L / 2, L / 2, 3), "hex")
    basis = vector_basis(body.mesh)
    with pytest.raises(InputError, match="fillet"):
        fillet_points(body, 20, 0.0, 1)
    with pytest.raises(InputError, match="fillet"):
        fillet_stress("pinion", basis, body, np.zeros((basis.N, 1)), 20, 0.0, 1, E, NU)
    assert sp.issparse(recovery_operator(basis, np.array([0]), tangent_frames(np.array([[0.0, 1.0, 0.0]])), E, NU))
