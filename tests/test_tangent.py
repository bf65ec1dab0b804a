"""Tangent mesh stiffness (ltca/tangent.py) and its use in the dynamics (secant K_m sets the
static deflection, the tangent the motion about it)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asymgear.dynamics.model import modes, reduce
from asymgear.dynamics.simulate import simulate
from asymgear.dynamics.synthetic import fit, pair
from asymgear.ltca.analysis import LTCAModel, analyse
from asymgear.ltca.modifications import Modifications
from asymgear.ltca.tangent import elastic_approach, tangent_stiffness
from test_impact_ltca import GEAR, PINION, PLANE

FORCE = 4000.0  # N


def _model(hertz: bool) -> LTCAModel:
    return LTCAModel(PLANE, PINION, GEAR, Modifications(), 206e9, 0.3, FORCE, 12, hertz)


def test_linear_contact_has_tangent_equal_to_secant() -> None:
    """FE only, perfect flanks: every point stays in contact and the approach is linear in the load."""
    model = _model(False)
    tau = np.array([0.0, 0.3, 0.7])
    lt = analyse(model, 10)
    k_t = tangent_stiffness(model, tau)
    secant = np.array([FORCE / elastic_approach(model, float(t)) for t in tau])
    np.testing.assert_allclose(k_t, secant, rtol=1e-9)
    assert secant[0] == pytest.approx(lt.mesh_stiffness[0], rel=1e-9)  # the LTCA's K_m at tau = 0


def test_hertz_contact_stiffens_and_the_difference_converges() -> None:
    model = _model(True)
    tau = np.array([0.1, 0.6])
    secant = np.array([FORCE / elastic_approach(model, float(t)) for t in tau])
    coarse, fine = tangent_stiffness(model, tau, 0.02), tangent_stiffness(model, tau, 0.005)
    assert np.all(fine > secant)  # the Hertz approach grows slower than linearly with the load
    np.testing.assert_allclose(coarse, fine, rtol=1e-3)  # central difference, error ~ step^2


def test_dynamics_deflect_by_the_secant_and_vibrate_on_the_tangent() -> None:
    speed = 300 * math.pi / 30  # slow: quasi-static
    secant, tangent = fit(7.0e8), fit(7.21e8)
    system = reduce(pair(stiffness=secant, tangent_stiffness=tangent, impact=None))
    r = simulate(system, speed, 200)
    w = system.static_load
    assert np.allclose(r.y[-200:], w / 7.0e8, rtol=1e-9)  # static deflection W / K_m
    assert np.allclose(r.force[-200:], w, rtol=1e-9)
    np.testing.assert_allclose(modes(system)[0], modes(reduce(pair(stiffness=tangent, impact=None)))[0], rtol=1e-12)
    assert system.k_mean == pytest.approx(7.21e8)
