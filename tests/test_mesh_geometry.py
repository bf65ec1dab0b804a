"""The LTCA's contact lines and the dynamics' contact normal are those of the real teeth.

At phase tau, pair k's contact points (roll s, axial z) on the plane of action must lie on
pinion tooth -k and on gear tooth +k (ltca.compliance.TOOTH_DIRECTION) of the helicoids
built by geometry, with ONE rotation of each gear for all points, and those rotations must
advance with tau as the mesh does. A flipped tooth offset or helix sign moves the points
off the surfaces by a sizeable fraction of a pitch. The dynamics model's mesh force
direction must be the pinion drive flank's outward normal at the pitch point, axial
component (the helix hand's sign) included.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from asymgear.geometry import build_pair
from asymgear.geometry.involute import rotate
from asymgear.ltca.compliance import TOOTH_DIRECTION
from asymgear.ltca.plane import contact_points, plane_of_action
from asymgear.dynamics.model import reduce
from asymgear.geometry.pair import mesh_rotations
from asymgear.pipelines.commands.common import StageContext
from asymgear.pipelines.stages.dynamics import gear_pair
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec
from test_dynamics_cli import synthetic  # noqa: F401 - the fixture: stiffness and impact without FE

CASES = Path(__file__).resolve().parents[1] / "cases"


def _pair(*overrides: str):
    return build_pair(pair_spec(load_case(CASES / "paper_asymmetric_25.toml", list(overrides))))


def _rotations(pair, plane, tau: float, direction: dict[str, int]) -> dict[str, np.ndarray]:
    """Per contact point, the rotation (rad) of each gear that puts its tooth
    ``direction[gear] * k`` drive flank through the point."""
    aw = pair.working_pressure_angle("drive")
    rw1 = pair.working_pitch_radius("pinion")
    d = np.array([math.cos(aw), math.sin(aw)])
    t1 = np.array([0.0, rw1]) - rw1 * math.sin(aw) * d
    pts = contact_points(plane, tau, 12)
    q = t1 + pts.s[:, None] * d  # transverse position of each point, pinion centre at the origin
    out = {}
    for name, centre in (("pinion", np.zeros(2)), ("gear", np.array([0.0, pair.centre_distance]))):
        g = getattr(pair, name)
        rel = q - centre
        angles = []
        for r, z, k, target in zip(np.linalg.norm(rel, axis=1), pts.z, pts.pair, rel):
            p = g.surface("drive", np.array([r]), np.array([z]))[0][0, 0, :2]
            p = rotate(p, direction[name] * k * 2 * math.pi / g.teeth)
            angles.append(math.atan2(target[1], target[0]) - math.atan2(p[1], p[0]))
        out[name] = np.unwrap(np.array(angles))
    return out


@pytest.mark.parametrize("hand", ["right", "left"])
def test_contact_points_lie_on_pinion_tooth_minus_k_and_gear_tooth_plus_k(hand: str) -> None:
    pair = _pair(f"pair.pinion_hand=\"{hand}\"")
    plane = plane_of_action(pair)
    assert plane.pairs >= 3  # several pairs in contact: the offsets are exercised
    taus = (0.0, 0.3, 0.7)
    rot = [_rotations(pair, plane, tau, TOOTH_DIRECTION) for tau in taus]
    for name in ("pinion", "gear"):
        g = getattr(pair, name)
        for r in rot:
            # one rotation fits every point of every pair: distance off the surface ~ r * spread
            assert np.ptp(r[name]) * g.pitch_radius < 1e-13
        # and the rotation advances with the mesh: the pinion clockwise, the gear counter-clockwise
        step = [(r[name][0] - rot[0][name][0]) for r in rot]
        pitch = 2 * math.pi / g.teeth
        sense = -1 if name == "pinion" else 1
        np.testing.assert_allclose(step, [sense * tau * pitch for tau in taus], rtol=0, atol=1e-12)


def test_a_flipped_tooth_offset_or_helix_sign_misses_the_surfaces() -> None:
    pair = _pair()
    plane = plane_of_action(pair)
    flipped = {k: -v for k, v in TOOTH_DIRECTION.items()}
    miss = _rotations(pair, plane, 0.3, flipped)
    assert np.ptp(miss["pinion"]) * pair.pinion.pitch_radius > 1e-3  # > 1 mm off, not 1e-13 m
    other = plane_of_action(_pair('pair.pinion_hand="left"'))
    wrong_hand = _rotations(pair, other, 0.3, TOOTH_DIRECTION)
    assert np.ptp(wrong_hand["pinion"]) * pair.pinion.pitch_radius > 1e-4


@pytest.mark.parametrize("hand", ["right", "left"])
def test_dynamics_force_direction_is_the_pinion_flank_normal(hand: str, synthetic: None, tmp_path: Path) -> None:
    override = f"pair.pinion_hand=\"{hand}\""
    pair = _pair(override)
    phi1, _ = mesh_rotations(pair)
    rw1 = pair.working_pitch_radius("pinion")
    _, nrm = pair.pinion.surface("drive", np.array([rw1]), np.array([0.0]))
    outward = nrm[0, 0]
    outward = np.array([*rotate(outward[:2], phi1), outward[2]])  # placed in mesh, frame of the model
    system = reduce(gear_pair(load_case(CASES / "paper_asymmetric_25.toml", [override]), StageContext(tmp_path, tmp_path / "c.sqlite")))
    np.testing.assert_allclose(system.g[:3], outward, atol=1e-12)
