"""Periodic stiffness fit and ISO 6336-1 method B."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asymgear.geometry.errors import InputError
from asymgear.ltca.fourier import PeriodicFit, fit_periodic, supported_harmonics
from asymgear.ltca.iso6336 import method_b


def test_fit_recovers_a_trigonometric_polynomial_it_can_resolve() -> None:
    truth = PeriodicFit(7e8, np.array([3e7, -1e7]), np.array([2e7, 5e6]))
    for n in (8, 16):
        tau = np.arange(n) / n
        fit = fit_periodic(tau, truth(tau), 2)
        fine = np.linspace(0, 1, 200, endpoint=False)
        # the spline is not the trigonometric interpolant: error shrinks ~ n^-4
        err = np.abs(fit(fine) - truth(fine)).max() / 3.6e7
        assert err < (0.05 if n == 8 else 0.004)


def test_fit_error_converges_fourth_order() -> None:
    def f(t: np.ndarray) -> np.ndarray:
        return 1.0 + 0.3 * np.cos(2 * np.pi * t) + 0.1 * np.sin(6 * np.pi * t + 0.4)

    fine = np.linspace(0, 1, 500, endpoint=False)
    errs = []
    ns = np.array([16, 32, 64])
    for n in ns:
        tau = np.arange(n) / n
        errs.append(np.abs(fit_periodic(tau, f(tau), 3)(fine) - f(fine)).max())
    rate = -np.polyfit(np.log(ns), np.log(errs), 1)[0]
    assert rate > 3.5


def test_harmonics_never_exceed_samples() -> None:
    tau = np.arange(8) / 8
    fit = fit_periodic(tau, np.sin(2 * np.pi * tau), 10)
    assert fit.harmonics == supported_harmonics(8) == 3
    assert fit.sin[0] == pytest.approx(1.0, rel=0.02)
    with pytest.raises(InputError):
        fit_periodic(tau[::-1], tau, 2)


def test_fit_round_trip() -> None:
    fit = PeriodicFit(1.0, np.array([0.1, 0.2]), np.array([0.3, 0.4]))
    back = PeriodicFit.from_arrays(fit.to_arrays("k"), "k")
    assert back.mean == fit.mean and np.array_equal(back.cos, fit.cos) and np.array_equal(back.sin, fit.sin)


def test_iso_method_b_matches_the_standard_rule_of_thumb() -> None:
    """ISO 6336-1: for standard steel spur gears c' ~ 14 and c_gamma ~ 20 N/(mm um)."""
    iso = method_b(26, 75, 0.0, 0.0, 0.0, 0.0, math.radians(20), 1.25, 1.7, 30e-3, 1.2e5)
    assert iso.single / 1e9 == pytest.approx(14.0, rel=0.05)
    assert iso.mesh / 1e9 == pytest.approx(20.0, rel=0.1)
    assert iso.mesh_total == pytest.approx(iso.mesh * 30e-3)
    light = method_b(26, 75, 0.0, 0.0, 0.0, 0.0, math.radians(20), 1.25, 1.7, 30e-3, 0.5e5)
    assert light.single == pytest.approx(iso.single * 0.5**0.25)


def test_iso_helical_and_pressure_angle_trends() -> None:
    beta = math.radians(21.5)
    spur = method_b(26, 75, 0, 0, 0.0, 0.0, math.radians(20), 1.25, 1.55, 30e-3, 1.2e5)
    helical = method_b(26, 75, 0, 0, beta, math.atan(math.tan(beta) * math.cos(math.radians(21.3))), math.radians(20), 1.25, 1.55, 30e-3, 1.2e5)
    steep = method_b(26, 75, 0, 0, 0.0, 0.0, math.radians(25), 1.25, 1.55, 30e-3, 1.2e5)
    assert helical.single < spur.single  # cos(beta) outweighs the larger virtual tooth numbers
    assert steep.single == pytest.approx(spur.single * 1.1)  # C_B pressure-angle term


def test_fit_error_against_samples() -> None:
    """Near zero for samples the fit resolves (the spline-Fourier fit is 4th order, 1e-5 here);
    a uniform offset d of the samples shows as d / mean in every measure."""
    from asymgear.ltca.fourier import fit_error

    tau = np.arange(16) / 16
    values = 5e8 + 2e7 * np.cos(2 * np.pi * tau) + 1e7 * np.sin(4 * np.pi * tau)
    fit = fit_periodic(tau, values, 3)
    exact = fit_error(fit, tau, values)
    assert max(abs(v) for v in exact.values()) < 3e-5
    shifted = fit_error(fit, tau, values + 1e7)
    mean = values.mean() + 1e7
    assert shifted["max_rel"] == pytest.approx(1e7 / mean, abs=3e-5) and shifted["rms_rel"] == pytest.approx(1e7 / mean, abs=3e-5)
    assert shifted["mean_rel"] == pytest.approx(-1e7 / mean, abs=1e-12)


def test_normal_force_and_transverse_stiffness_closed_forms() -> None:
    """F_n = T / (r_b cos beta_b); the transverse stiffness of a normal K is K cos^2(beta_b):
    transverse force F_n cos(beta_b) over transverse approach delta_n / cos(beta_b)."""
    from asymgear.ltca.iso6336 import line_load, transverse
    from asymgear.ltca.plane import normal_force

    beta_b = math.radians(17.0)
    f_n = normal_force(100.0, 0.03, beta_b)
    assert f_n * 0.03 * math.cos(beta_b) == pytest.approx(100.0)
    k_n, delta_n = 5e8, f_n / 5e8
    assert transverse(k_n, beta_b) == pytest.approx((f_n * math.cos(beta_b)) / (delta_n / math.cos(beta_b)))
    assert transverse(k_n, 0.0) == k_n
    assert line_load(100.0, 0.03, 0.02) == pytest.approx(100.0 / 0.03 / 0.02)
