"""Relative phase of the drive and coast meshes (issue 14): ``ltca.plane.reference_angle`` and
``ltca.flanks.back_phase`` against two independent constructions.

- Gear route: place both gears in drive contact at the pitch point with the geometry's own
  ``mesh_rotations``, then find where the *gear's* coast involutes cross the coast line of
  action (root of the signed distance of the placed flank points). With zero backlash (the
  geometry's centre distance) the coast contact is there, so this uses the gear's coast
  tooth thickness and the centre distance, not the pinion's coast data that back_phase uses.
- Spur, symmetric, unshifted: the textbook closed form from the base tooth thickness
  s_b = r_b (pi / z1 + 2 inv(alpha)) and the two lines of action (touching the base circle
  2 alpha apart): s_drive + s_coast = s_b + 2 r_b alpha for any rotation, and both paths of
  contact start at T1T2 - sqrt(r_a2^2 - r_b2^2).
A dropped phase (0) or a wrong sign misses both by > 0.05 period on these pairs.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from asymgear.geometry import PairGeometry, build_pair
from asymgear.geometry.pair import mesh_rotations, place
from asymgear.geometry.spec import PairSpec
from asymgear.ltca.flanks import back_phase
from asymgear.ltca.plane import plane_of_action, reference_angle
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec

CASES = Path(__file__).resolve().parent.parent / "cases"


def spec_of(name: str) -> PairSpec:
    return pair_spec(load_case(CASES / name))


def phase_of(spec: PairSpec) -> float:
    """tau_0 as the dynamics gets it: back_phase of the two views' reference angles."""
    return back_phase(reference_angle(build_pair(spec)), reference_angle(build_pair(spec.mirrored())), spec.pinion.teeth)


def _gear_coast_roll(pair: PairGeometry, rotation: float) -> float:
    """Roll distance from T1 (m, mod p_bt) on the coast line of action where a coast involute
    of the gear, turned by ``rotation`` (rad about +z, centre (0, a)), crosses it. Coast line
    of the geometry frame: the drive one mirrored in x, from T1c = r_b1c (sin a_w, cos a_w)
    along (-cos a_w, sin a_w)."""
    g, aw = pair.gear, pair.working_pressure_angle_coast
    t1 = pair.pinion.base_radius_coast * np.array([math.sin(aw), math.cos(aw)])
    u = np.array([-math.cos(aw), math.sin(aw)])
    normal = np.array([-u[1], u[0]])

    def side(r: float, turn: float) -> float:
        point = place(g.flank("coast", np.array([r]))[0], turn, (0.0, pair.centre_distance))[0]
        return float((point - t1) @ normal)

    rb = g.base_radius_coast
    for j in range(-3, 4):
        turn = rotation + 2.0 * math.pi * j / g.teeth
        if side(rb, turn) * side(g.tip_radius, turn) < 0.0:
            r = brentq(side, rb, g.tip_radius, args=(turn,), xtol=1e-14)
            point = place(g.flank("coast", np.array([r]))[0], turn, (0.0, pair.centre_distance))[0]
            return float((point - t1) @ u) % pair.base_pitch_coast
    raise AssertionError("no gear coast involute crosses the coast line of action")


def gear_route_phase(spec: PairSpec) -> float:
    """tau_0 from the gear's coast flanks at the geometry's drive-contact placement."""
    pair, view = build_pair(spec), build_pair(spec.mirrored())
    phi1, phi2 = mesh_rotations(pair)
    # drive contact at the pitch point: roll distance T1P on the drive line
    s_d = pair.pinion.base_radius_drive * math.tan(pair.working_pressure_angle_drive)
    plane_d, plane_c = plane_of_action(pair), plane_of_action(view)
    tau_d = (s_d - plane_d.line_offset(0.0, 0)) / plane_d.base_pitch
    tau_c = (_gear_coast_roll(pair, phi2) - plane_c.line_offset(0.0, 0)) / plane_c.base_pitch
    assert phi1 > 0.0  # the pinion is turned back (counter-clockwise) from tooth 0 on +y
    return (tau_c + tau_d) % 1.0


def _circular(a: float, b: float) -> float:
    """Distance of two phases on the unit circle, periods."""
    d = (a - b) % 1.0
    return min(d, 1.0 - d)


@pytest.mark.parametrize("name", ["paper_asymmetric_25.toml", "paper_asymmetric_40.toml", "paper_symmetric_20.toml"])
def test_back_phase_matches_the_gear_route(name: str) -> None:
    spec = spec_of(name)
    tau0 = phase_of(spec)
    assert _circular(tau0, gear_route_phase(spec)) <= 1e-9
    assert min(_circular(tau0, 0.0), _circular(-tau0, tau0)) > 0.05  # dropping it or its sign would show


def test_reference_angle_places_pair_0_at_the_start_of_contact() -> None:
    """Turned by the reference angle, the pinion's drive involute crosses the drive line of
    action at the line offset of pair 0 at tau = 0 (mod p_bt), found on the placed flank."""
    pair = build_pair(spec_of("paper_asymmetric_30.toml"))
    p, aw = pair.pinion, pair.working_pressure_angle_drive
    t1 = p.base_radius_drive * np.array([-math.sin(aw), math.cos(aw)])
    u = np.array([math.cos(aw), math.sin(aw)])
    turn = -reference_angle(pair)  # the driving sense is clockwise

    def side(r: float) -> float:
        return float((place(p.flank("drive", np.array([r]))[0], turn, (0.0, 0.0))[0] - t1) @ np.array([-u[1], u[0]]))

    r = brentq(side, p.base_radius_drive, p.tip_radius, xtol=1e-14)
    s = float((place(p.flank("drive", np.array([r]))[0], turn, (0.0, 0.0))[0] - t1) @ u)
    plane = plane_of_action(pair)
    assert _circular((s - plane.line_offset(0.0, 0)) / plane.base_pitch, 0.0) <= 1e-9


def test_spur_symmetric_closed_form() -> None:
    """An unshifted spur symmetric pair: tau_0 = (s_b + 2 r_b alpha - 2 c_0) / p_b from the
    textbook base tooth thickness and start of contact."""
    base = spec_of("paper_symmetric_20.toml")
    spur = replace(base, pinion=replace(base.pinion, helix_angle=0.0, profile_shift_coefficient=0.0),
                   gear=replace(base.gear, helix_angle=0.0, profile_shift_coefficient=0.0))
    z1, z2, m, alpha = spur.pinion.teeth, spur.gear.teeth, spur.pinion.normal_module, spur.pinion.pressure_angle_drive
    ha = spur.gear.addendum_coefficient * m
    rb1, rb2 = 0.5 * m * z1 * math.cos(alpha), 0.5 * m * z2 * math.cos(alpha)
    length = 0.5 * m * (z1 + z2) * math.sin(alpha)
    c0 = length - math.sqrt((0.5 * m * z2 + ha) ** 2 - rb2**2)
    s_b = rb1 * (math.pi / z1 + 2.0 * (math.tan(alpha) - alpha))
    expect = ((s_b + 2.0 * rb1 * alpha - 2.0 * c0) / (2.0 * math.pi * rb1 / z1)) % 1.0
    assert _circular(phase_of(spur), expect) <= 1e-9
    assert _circular(gear_route_phase(spur), expect) <= 1e-9
