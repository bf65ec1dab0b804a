"""The impact from an LTCA: paper 25/20 geometry, synthetic tooth compliance (no FE), 8 positions."""

from __future__ import annotations

import math
from dataclasses import replace
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

import geometry
from ltca import impact as im
from ltca.analysis import LTCAModel, analyse
from ltca.modifications import Modifications, Relief
from ltca.plane import plane_of_action
from ltca.synthetic import exponential_compliance
from pipelines.config import load_case
from pipelines.specs import pair_spec

CASE = load_case(Path(__file__).resolve().parents[1] / "cases" / "paper_asymmetric_25.toml")
PAIR = geometry.build_pair(pair_spec(CASE))
PLANE = plane_of_action(PAIR)
K_LINE = 2.8e10  # N/m per m of contact line, one tooth body (ISO-like 14 N/(mm um) per pair)
SPEED = CASE.operating.pinion_speed
INERTIA = (PAIR.pinion.polar_inertia, PAIR.gear.polar_inertia)


def _body(lo: float, hi: float):
    return exponential_compliance(np.linspace(lo, hi, 9), PLANE.face_width, 31, K_LINE, 2e-3, 2.0, 0.2)


PINION = _body(PLANE.start / PLANE.pinion_base_radius, PLANE.end / PLANE.pinion_base_radius)
GEAR = _body(float(PLANE.gear_roll(PLANE.end)), float(PLANE.gear_roll(PLANE.start)))


@lru_cache(maxsize=None)
def _impact(torque: float = 100.0, mods: Modifications = Modifications()) -> tuple[im.ImpactResult, object]:
    force = torque / (PLANE.pinion_base_radius * math.cos(PLANE.base_helix_angle))
    model = LTCAModel(PLANE, PINION, GEAR, mods, 206e9, 0.3, force, 20, True)
    lt = analyse(model, 8)
    return im.impact_from_ltca(PAIR, lt, mods, SPEED, INERTIA), lt


def test_perfect_flanks_overlap_by_the_loaded_deflection() -> None:
    r, lt = _impact()
    assert r.approach == pytest.approx(lt.deformation[0], rel=1e-12) and r.approach > 0.0
    assert r.tau == 0.0 and r.impact_force > 0.0
    assert 1 / r.q_q == pytest.approx(lt.mesh_stiffness[0], rel=1e-12)


def test_impact_velocity_vanishes_with_the_torque() -> None:
    torques = [400.0, 100.0, 10.0, 1.0, 0.01]
    v = np.array([_impact(t)[0].impact_velocity for t in torques])
    assert np.all(np.diff(v) < 0.0) and v[-1] < 0.02 * v[0]


def test_impact_force_grows_with_the_entering_tooth_pitch_error() -> None:
    """[ltca] pitch_deviation_um of pair 0 < 0: the entering tooth is early by that much."""
    errors = [0.0, 2e-6, 5e-6, 10e-6]
    forces = [_impact(mods=Modifications(pitch_deviation=(-e,)))[0].impact_force for e in errors]
    assert np.all(np.diff(forces) > 0.0)
    approach = [_impact(mods=Modifications(pitch_deviation=(-e,)))[0].approach for e in errors]
    np.testing.assert_allclose(np.diff(approach), np.diff(errors), rtol=1e-9)  # the others carry the load at tau = 0


def test_gear_tip_relief_beyond_the_deflection_removes_the_impact() -> None:
    base = _impact()[0]
    relief = lambda um: Modifications(gear_tip=Relief(um * 1e-6, 2e-3))  # noqa: E731
    partial = _impact(mods=relief(0.5 * base.approach * 1e6))[0]
    full = _impact(mods=relief(2.0 * base.approach * 1e6))[0]
    assert 0.0 < partial.impact_force < base.impact_force
    assert full.impact_force == 0.0 and full.impact_velocity == 0.0


def test_entry_deviation_is_at_the_entering_corner() -> None:
    mods = Modifications(helix_slope=4e-6, pitch_deviation=(-1e-6, 3e-6))
    corner_z = PLANE.helix_sign * PLANE.face_width / 2
    assert im.entry_deviation(PLANE, mods) == pytest.approx(4e-6 * corner_z / PLANE.face_width - 1e-6, rel=1e-12)
    spur = replace(PLANE, base_helix_angle=0.0)
    assert im.entry_deviation(spur, mods) == pytest.approx(-2e-6 - 1e-6, rel=1e-12)  # the low end of the slope
