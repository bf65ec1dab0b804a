"""Coupling and conservation of the 7-DOF model: support reactions of a static load case
against the textbook helical force components, and the time-mean balance with the bounded pulse."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asymgear.dynamics import analysis
from asymgear.dynamics.discretize import Numerics
from asymgear.dynamics.impact import BoundedImpact
from asymgear.dynamics.model import reduce, static_state
from asymgear.dynamics.simulate import simulate
from asymgear.dynamics.stability import floquet_max
from asymgear.dynamics.synthetic import SPEED, fit, pair
from asymgear.ltca import impact as im
from test_impact import A, BETA_B, PB, RA2, RB1, RB2


@pytest.mark.parametrize("hand", [1, -1])
def test_static_support_reactions_are_the_mesh_force_components(hand: int) -> None:
    """Constant stiffness, torque T: each support carries its component of the tooth force.
    Textbook components at the working pitch cylinder (r_w1 = r_b1 / cos alpha_wt):
    tangential F_t = T / r_w1 along x, radial F_t tan(alpha_wt) along y (the centre line,
    pushing the gear away), axial F_t tan(beta_w) along z with tan(beta_w) = tan(beta_b) / cos(alpha_wt),
    its sign the pinion's hand; the gear's reactions are the pinion's reversed."""
    p = pair(stiffness=fit(7e8), impact=None, axial_sign=hand)
    system = reduce(p)
    x = static_state(system)
    reaction = system.support_stiffness[:6] * x[:6]  # N, support force k u of each translation
    zeta, beta_b, torque = p.line_of_action_angle, p.base_helix_angle, p.torque
    f_t = torque * math.cos(zeta) / p.base_radius[0]
    on_gear = np.array([f_t, f_t * math.tan(zeta), hand * f_t * math.tan(beta_b) / math.cos(zeta)])
    np.testing.assert_allclose(reaction[3:], on_gear, rtol=1e-9)
    np.testing.assert_allclose(reaction[:3], -on_gear, rtol=1e-9)
    # the normal load W = T / (r_b1 cos beta_b) carries the torque; delta_12 = W / k
    delta = float(system.g @ x + system.offset)
    assert 7e8 * delta == pytest.approx(system.static_load, rel=1e-12)
    assert system.static_load * math.cos(beta_b) * p.base_radius[0] == pytest.approx(torque, rel=1e-12)
    assert np.linalg.norm(on_gear) == pytest.approx(system.static_load, rel=1e-12)


def _bounded_pair(approach: float = 9e-6):
    r = im.meshing_in_impact(r_b1=RB1, r_b2=RB2, r_a2=RA2, centre_distance=A, base_helix_angle=BETA_B, base_pitch=PB,
                             approach=approach, pinion_speed=SPEED, q_s=3.6e-8, q_q=1 / 7e8, inertia=(2.1e-4, 1.5e-2), tau=0.0)
    return reduce(pair(impact=BoundedImpact(r))), r


@pytest.mark.parametrize("rpm", [10000.0, 20000.0])
def test_bounded_pulse_keeps_the_mean_load_and_the_mean_deflection(rpm: float) -> None:
    """Torque balance: the time-mean total mesh force is W (1e-6); the pulse, bounded by the
    overlap, moves the mean deflection by far less than 5 % (Eq. 9's overlapping half sines
    took 55-63 % of W from the elastic mesh)."""
    system, r = _bounded_pair()
    num = Numerics(steps_per_natural_period=96, steps_per_pulse=96)
    speed = rpm * math.pi / 30
    runs = [simulate(system, speed, 400, num, impact=flag) for flag in (True, False)]
    with_, without = (analysis.steady(x.poincare, x.stats, x.period, system.static_load, 1e-6, 1e-3, floquet_max(x.discrete), True)
                      for x in runs)
    assert with_["periodicity"] == "period-1" and not with_["contact_loss"]
    assert with_["dynamic_load_mean"] == pytest.approx(system.static_load, rel=1e-6)
    assert with_["displacement_mean"] == pytest.approx(without["displacement_mean"], rel=0.05)
    width = runs[0].discrete.pulse[1]
    assert 0.0 < width < 1.0 and width == pytest.approx(r.advance / PB, rel=1e-9)
