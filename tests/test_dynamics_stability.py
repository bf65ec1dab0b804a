"""Stability and classification of the dynamics: Floquet multipliers, growing responses, runs too
short to settle, the regimes a linear model admits (synthetic pair)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from asymgear.dynamics import analysis
from asymgear.dynamics.discretize import Numerics, discretize, mesh_frequency
from asymgear.dynamics.impact import HalfSineImpact
from asymgear.dynamics.model import modes, reduce, state_matrix
from asymgear.dynamics.simulate import simulate, sweep
from asymgear.dynamics.stability import floquet_max
from asymgear.dynamics.synthetic import SPEED, fit, pair
from asymgear.geometry.errors import InputError

RPM = math.pi / 30
#: A +-36 % stiffness variation, light damping: the first parametric tongue near 54000 rpm.
MATHIEU = dict(stiffness=fit(7e8, [2.5e8], [0.0]), support_damping_ratio=0.02, mesh_damping_ratio=0.02)


def _steady(system, r):
    return analysis.steady(r.poincare, r.stats, r.period, system.static_load, 1e-6, 1e-3, floquet_max(r.discrete),
                           system.pair.backlash == 0.0)


def test_floquet_multiplier_of_constant_stiffness_is_the_matrix_exponential() -> None:
    """Constant mesh stiffness: the monodromy is expm(A T); its largest |eigenvalue| closed form."""
    system = reduce(pair(stiffness=fit(7e8), impact=None))
    d = discretize(system, SPEED, Numerics(steps_per_natural_period=96), impact=False)
    period = 1.0 / mesh_frequency(system, SPEED)
    exact = float(np.abs(np.linalg.eigvals(expm(state_matrix(system, 7e8) * period))).max())
    assert floquet_max(d) == pytest.approx(exact, rel=1e-8)
    assert exact < 1.0  # damped


def test_mathieu_unstable_run_is_unstable_not_settled() -> None:
    system = reduce(pair(**MATHIEU, impact=None))
    r = simulate(system, 54000 * RPM, 300, impact=False)
    m = _steady(system, r)
    pp = r.stats[:, 1] - r.stats[:, 0]
    assert pp[-1] > 100 * pp[10]  # it grows
    assert m["stability"]["floquet_max"] > 1.05
    assert m["periodicity"] == m["stability"]["class"] == "unstable" and not m["settled"]
    stable = _steady(system, simulate(system, 48000 * RPM, 300, impact=False))
    # outside the tongue: stable, but with multiplier 0.991 the transient needs ~1500 periods
    assert 0.98 < stable["stability"]["floquet_max"] < 1.0
    assert stable["periodicity"] == "not settled" and stable["settled_after_periods"] > 1000


def test_undamped_linear_model_is_never_chaotic_and_resonance_is_unstable() -> None:
    """Zero backlash: linear and time-periodic, so neither chaotic nor settled while it grows."""
    system = reduce(pair(support_damping_ratio=0.0, mesh_damping_ratio=0.0))
    speeds = np.linspace(4000, 24000, 9) * RPM
    sw = sweep(system, speeds, 300)
    kinds = [analysis.steady(sw.poincare[i], sw.stats[i], float(sw.periods_s[i]), system.static_load, 1e-6, 1e-3,
                             float(sw.floquet[i]), True)["periodicity"] for i in range(speeds.size)]
    assert "chaotic" not in kinds and set(kinds) <= {"period-1", "quasi-periodic", "unstable", "not settled"}
    assert np.all(np.abs(sw.floquet - 1.0) < 1e-6)  # undamped: marginal
    # constant stiffness forced at a natural frequency: the amplitude grows linearly
    still = reduce(pair(stiffness=fit(7e8), support_damping_ratio=0.0, mesh_damping_ratio=0.0))
    f_top = modes(still)[0][-1]
    speed = 2 * math.pi * f_top / 26
    r = simulate(still, speed, 200, Numerics(steps_per_natural_period=48))
    m = _steady(still, r)
    assert m["periodicity"] == "unstable" and not m["settled"]


def test_too_short_run_is_not_settled_and_not_classified() -> None:
    system = reduce(pair())
    short = _steady(system, simulate(system, SPEED, 8))
    long = _steady(system, simulate(system, SPEED, 400))
    assert long["settled"] and long["periodicity"] == "period-1"
    assert long["settled_after_periods"] > 8
    assert not short["settled"] and short["periodicity"] == "not settled"


def test_with_backlash_the_classifier_keeps_period_n_and_chaos() -> None:
    """Nonlinear model (backlash): a bounded response keeps its periodicity even where the
    bilateral mesh's multiplier exceeds 1 (the dead zone bounds it)."""
    poincare = np.column_stack([np.cos(np.pi * np.arange(200)), np.zeros(200)])
    stats = np.tile([-1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.5], (200, 1))
    m = analysis.steady(poincare, stats, 1.0, 1.0, 1e-6, 1e-3, 1.2, False)
    assert m["periodicity"] == "period-2" and m["settled"]
    linear = analysis.steady(poincare, stats, 1.0, 1.0, 1e-6, 1e-3, 1.2, True)
    assert linear["periodicity"] == "unstable"


def test_contact_loss_is_counted_per_period() -> None:
    """A pulse train larger than the static load pulls the bilateral mesh: delta_12 < 0 in every period."""
    system = reduce(pair(impact=HalfSineImpact(3.0e4, 6e-5, 0.3, SPEED)))
    m = _steady(system, simulate(system, SPEED, 200))
    assert m["contact_loss"] and m["contact_loss_periods"] > 0
    calm = _steady(system, simulate(system, SPEED, 200, impact=False))
    assert not calm["contact_loss"] and calm["contact_loss_periods"] == 0


#: Light damping, +-86 % stiffness variation: at 54000 rpm the largest multiplier is ~1.31 per
#: period, so 1500 periods overflow (1.31^1500 ~ 1e178; its square in the statistics passes 1e308).
OVERFLOW = dict(stiffness=fit(7e8, [6e8], [0.0]), support_damping_ratio=0.02, mesh_damping_ratio=0.02, impact=None)
OVERFLOW_RPM = [4000.0, 20000.0, 54000.0]


def test_sweep_marks_a_diverged_speed_and_keeps_the_others() -> None:
    """A speed whose integration overflows is marked, not an error; the other speeds are as run alone."""
    system = reduce(pair(**OVERFLOW))
    sw = sweep(system, np.array(OVERFLOW_RPM) * RPM, 1500, impact=False)
    assert sw.diverged.tolist() == [False, False, True]
    assert not np.all(np.isfinite(sw.stats[2])) and np.all(np.isfinite(sw.stats[:2]))
    assert sw.floquet[2] > 1.2 and sw.floquet[0] < 1.0
    kinds = [analysis.steady(sw.poincare[i], sw.stats[i], float(sw.periods_s[i]), system.static_load, 1e-6, 1e-3,
                             float(sw.floquet[i]), True)["periodicity"] for i in range(2)]
    assert kinds == ["period-1", "unstable"]  # damped and stable; a finite growing response
    alone = simulate(system, OVERFLOW_RPM[0] * RPM, 1500, impact=False)
    assert np.allclose(sw.stats[0], alone.stats, rtol=1e-12, atol=0.0)
    with pytest.raises(InputError, match=r"unstable \(diverged\)"):  # a single run: a one-line error
        simulate(system, OVERFLOW_RPM[2] * RPM, 1500, impact=False)
