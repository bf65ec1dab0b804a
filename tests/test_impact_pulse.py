"""The bounded meshing-in pulse (ltca/pulse.py, model "bounded"): 1-DOF closed forms, an
independent integration, admissibility and timing, on the paper's 25/20 transverse data."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asymgear.ltca import impact as im
from asymgear.ltca.edge import TipEdge
from asymgear.ltca.pulse import Ramp, bounded_pulse
from test_impact import A, BETA_B, INERTIA, PB, RA2, RB1, RB2

M = 0.35  # kg, normal equivalent mass of the order of the paper's pair
RPM = math.pi / 30
Q_S, Q_Q = 3.6e-8, 3.6e-9  # m/N: the entering corner, the other pairs (synthetic 25/20 values)


def _linear_ramp(velocity: float, speed: float, duration: float) -> Ramp:
    angle = np.linspace(0.0, speed * duration, 400)
    return Ramp(angle, velocity * angle / speed)


def test_unbounded_ramp_gives_eq9_its_peak_time_and_impulse_m_v() -> None:
    """No other pairs (q_q -> infinity) and a ramp far longer than the impact: the pulse up to its
    peak is a quarter sine of v sqrt(m / q) at (pi / 2) sqrt(m q), after an impulse m v."""
    v, speed = 1.2, 1000.0
    quarter = 0.5 * math.pi * math.sqrt(M * Q_S)
    h = bounded_pulse(_linear_ramp(v, speed, 3.0 * quarter), speed, M, Q_S, 1e9 * Q_S)
    i = int(np.argmax(h.force))
    assert h.peak == pytest.approx(v * math.sqrt(M / Q_S), rel=1e-4)  # Eq. 9 with q = q_s
    assert h.t[i] == pytest.approx(quarter, rel=2e-2)  # sample spacing 3 quarter / 256
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (h.force[1:] + h.force[:-1]) * np.diff(h.t))])
    assert np.interp(quarter, h.t, cumulative) == pytest.approx(M * v, rel=1e-4)  # not 2 m v: no rebound
    assert -np.interp(quarter, h.t, np.gradient(h.x, h.t)) == pytest.approx(v, rel=1e-3)  # moves with the ramp


def test_unbounded_ramp_with_the_other_pairs_in_parallel_matches_the_closed_form() -> None:
    """m x'' = -k_q x - k_s (v t + x): F = k_s v [(k_q / k) t + (k_s / k) sin(w t) / w], k = k_s + k_q."""
    v, speed = 0.8, 1000.0
    k_s, k_q = 1 / Q_S, 1 / Q_Q
    k, w = k_s + k_q, math.sqrt((k_s + k_q) / M)
    h = bounded_pulse(_linear_ramp(v, speed, 2.0 / w), speed, M, Q_S, Q_Q)
    exact = k_s * v * (k_q / k * h.t + k_s / k * np.sin(w * h.t) / w)
    assert np.max(np.abs(h.force - exact)) < 1e-6 * exact.max()


def test_fast_bounded_ramp_gives_delta_over_q() -> None:
    """A ramp much faster than the mass: it cannot give way, F -> delta / q_s at the end."""
    delta, speed = 10e-6, 1000.0
    ramp = Ramp(np.linspace(0.0, 1e-3, 200), delta * np.linspace(0.0, 1.0, 200) ** 0.5)
    h = bounded_pulse(ramp, speed, M, Q_S, Q_Q)  # ramp lasts 1 us, the mass-spring period is ~60 us
    assert h.peak == pytest.approx(delta / Q_S, rel=2e-3)
    assert h.force[-1] == pytest.approx(h.peak)
    assert h.peak <= delta / Q_S


def _bounded(speed: float, approach: float = 9e-6) -> im.ImpactResult:
    return im.meshing_in_impact(
        r_b1=RB1, r_b2=RB2, r_a2=RA2, centre_distance=A, base_helix_angle=BETA_B, base_pitch=PB, approach=approach,
        pinion_speed=speed, q_s=Q_S, q_q=Q_Q, inertia=INERTIA, tau=0.0, model="bounded",
    )


def _independent_peak(r: im.ImpactResult, steps: int = 4000) -> float:
    """The same impact by fixed-step RK4 on the exact flank overlap of the involute and the
    tip corner (no ramp table, no solve_ivp)."""
    mesh = TipEdge(RB1, RB2, RA2, A)
    s_d, cb, w = mesh.start - r.advance, math.cos(BETA_B), r.pinion_speed
    m, k_s, k_q = r.equivalent_mass, 1 / r.q_s, 1 / r.q_q

    def force(t: float, x: float) -> float:
        return k_s * max(cb * mesh.overlap(s_d + RB1 * w * t, r.approach) + x, 0.0)

    def accel(t: float, x: float) -> float:
        return -(k_q * x + force(t, x)) / m

    h = r.advance / (RB1 * w) / steps
    x = v = t = peak = 0.0
    for _ in range(steps):
        a1 = accel(t, x)
        a2 = accel(t + h / 2, x + h / 2 * v)
        a3 = accel(t + h / 2, x + h / 2 * v + h * h / 4 * a1)
        a4 = accel(t + h, x + h * v + h * h / 2 * a2)
        x, v, t = x + h * v + h * h / 6 * (a1 + a2 + a3), v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4), t + h
        peak = max(peak, force(t, x))
    return peak


@pytest.mark.parametrize("rpm", [250.0, 1000.0, 5000.0, 10000.0, 20000.0])
def test_bounded_force_agrees_with_an_independent_1dof_integration(rpm: float) -> None:
    r = _bounded(rpm * RPM)
    assert r.impact_force == pytest.approx(_independent_peak(r), rel=0.05)


@pytest.mark.parametrize("rpm", [250.0, 2000.0, 10000.0, 20000.0, 100000.0])
def test_bounded_pulse_is_admissible(rpm: float) -> None:
    """F_s q_s <= delta_n, pulse work <= delta_n^2 / (2 q_s) and momentum <= m v_s at every speed;
    above the crossover speed (the impact regime) the pulse's whole impulse is below m v_s."""
    r = _bounded(rpm * RPM)
    m_v = r.equivalent_mass * r.impact_velocity
    assert r.impact_force * r.q_s <= r.normal_approach * (1 + 1e-9)
    assert 0.0 <= r.pulse_work <= r.normal_approach**2 / (2 * r.q_s)
    assert 0.0 <= r.momentum <= m_v
    assert r.impulse > 0.0 and (r.impulse <= m_v or r.pinion_speed < r.crossover_speed)


def test_paper_model_is_inadmissible_above_the_crossover_speed() -> None:
    """Eq. 9 grows with the speed; at the crossover it equals delta_n / q_s, beyond it the pair
    would compress more than it overlaps."""
    r = _bounded(10000 * RPM)
    assert r.normal_approach == pytest.approx(9e-6 * math.cos(BETA_B), rel=1e-12)
    at = im.at_speed(r, r.crossover_speed)
    assert at.eq9_force == pytest.approx(at.bound_force, rel=1e-12)
    paper = _bounded(2 * r.crossover_speed)
    assert paper.eq9_force * paper.q_s > 1.9 * paper.normal_approach


@pytest.mark.parametrize("rpm", [1000.0, 10000.0, 20000.0])
def test_pulse_lies_between_d_and_b_and_is_shorter_than_a_mesh_period(rpm: float) -> None:
    r = _bounded(rpm * RPM)
    width = r.impact_duration / r.mesh_period
    assert width == pytest.approx(r.advance / PB, rel=1e-9) and 0.0 < width < 1.0
    assert r.impact_start_tau == pytest.approx(1.0 - r.advance / PB, rel=1e-12)  # tau_D, B at tau = 0 (= 1)
    assert r.impact_end_tau == pytest.approx(1.0, rel=1e-12)
    assert r.pulse_force[0] == 0.0 and np.all(r.pulse_force >= 0.0)


def test_at_speed_and_with_inertia_recompute_the_pulse() -> None:
    r = _bounded(10000 * RPM)
    slow = _bounded(2000 * RPM)
    again = im.at_speed(r, 2000 * RPM)
    assert again.impact_force == pytest.approx(slow.impact_force, rel=1e-9)
    assert again.eq9_force == pytest.approx(r.eq9_force / 5, rel=1e-12)
    heavy = im.with_inertia(r, (2 * INERTIA[0], 2 * INERTIA[1]), (RB1, RB2), BETA_B)
    assert heavy.equivalent_mass == pytest.approx(2 * r.equivalent_mass, rel=1e-12)
    assert heavy.eq9_force == pytest.approx(math.sqrt(2) * r.eq9_force, rel=1e-12)
