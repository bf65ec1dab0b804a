"""Back-flank mesh and torque histories in the dynamics (issue 14).

- Mirror: a symmetric pair with equal flank stiffnesses under a reversed constant torque
  responds as the forward pair does, the force on the back flanks, and both push the
  gears apart (the back normal's separating component is not the loaded side's reversed).
- One-DOF piecewise-linear oscillator (stiff supports, no damping, constant stiffnesses,
  unequal on the two flanks): the time in loaded and in back contact and the cycle period
  against the closed form between the switching points.
- The torque history q(t) and its bad input.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from asymgear.dynamics.discretize import Numerics
from asymgear.dynamics.impact import HalfSineImpact
from asymgear.dynamics.model import BackMesh, TorqueHistory, fourier, reduce, static_state, stiffness_matrix
from asymgear.dynamics.simulate import simulate
from asymgear.dynamics.synthetic import SPEED, STIFFNESS, fit, pair
from asymgear.geometry.errors import InputError


def _mirror_back(p) -> BackMesh:
    """The back mesh of a symmetric pair: the loaded side's data, its stiffness K_b(tau_0 - tau)
    = K(tau) (tau_0 = 0, K_b the reflected fit) and its meshing-in."""
    k = p.stiffness
    return BackMesh(fit(k.mean, k.cos, -np.asarray(k.sin)), 0.0, p.base_radius, p.base_helix_angle, p.line_of_action_angle, p.impact)


def test_reversed_torque_mirrors_the_forward_response() -> None:
    """Equal flanks, backlash 20 um, with impact: the back-flank force history is minus the
    loaded-flank one of the forward run (to round-off: the same arithmetic mirrored), and the
    static gear displacement along y (the centre line) keeps its sign while x reverses."""
    base = pair(backlash=20e-6)
    base = pair(backlash=20e-6, back=_mirror_back(base))
    fwd = reduce(base)
    rev = reduce(pair(backlash=20e-6, back=_mirror_back(base), torque_history=TorqueHistory(-1.0, -1.0)))
    a, b = simulate(fwd, SPEED, 60), simulate(rev, SPEED, 60)
    scale = np.abs(a.force).max()
    assert np.abs(a.force + b.force).max() <= 1e-9 * scale
    assert a.force.min() >= 0.0 and b.force.max() <= 0.0
    xf, xr = static_state(fwd), static_state(rev)
    assert xf[4] > 0 and xr[4] > 0 and xf[4] == pytest.approx(xr[4], rel=1e-12)  # gear y: pushed away both ways
    assert xf[3] == pytest.approx(-xr[3], rel=1e-12) and xf[3] != 0.0  # gear x: reversed
    assert xf[6] > 0 > xr[6]  # the pinion leads, then lags by the backlash as well
    assert xr[6] == pytest.approx(-xf[6] - 20e-6 / math.cos(base.base_helix_angle), rel=1e-9)


def test_back_mesh_defaults_to_the_old_dead_zone_without_a_back_mesh() -> None:
    """Without a BackMesh the back contact uses the loaded side's vector and stiffness."""
    s = reduce(pair(backlash=5e-6))
    assert np.array_equal(s.g_back, s.g) and s.k_back_mean == s.k_mean


def _oscillator_times(k_d: float, k_b: float, m: float, f: float, p0: float, gap: float) -> tuple[float, float, float]:
    """Closed-form (loaded-contact time, back-contact time, cycle period), s, of
    m p'' = f - K(p) with K = k_d p for p >= 0, 0 in the gap, k_b (p + gap) for p <= -gap,
    released at rest from p0 > 0 (module docstring of the test)."""
    w_d, w_b, acc = math.sqrt(k_d / m), math.sqrt(k_b / m), f / m
    p_s = f / k_d
    v = w_d * math.sqrt((p0 - p_s) ** 2 - p_s**2)  # speed at p = 0 (energy)
    t_d = 2.0 / w_d * (math.pi - math.atan(v * k_d / (w_d * f)))
    v1 = math.sqrt(v * v - 2.0 * acc * gap)
    t_gap = (v - v1) / acc
    t_b = 2.0 / w_b * math.atan(v1 * k_b / (w_b * f))
    return t_d, t_b, t_d + t_b + 2.0 * t_gap


def _intervals(t: np.ndarray, inside: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start times and durations of the runs of ``inside`` (crossings linear in t)."""
    edges = np.flatnonzero(np.diff(inside.astype(int)))
    return t[edges], np.diff(t[edges])


def test_back_contact_follows_its_own_stiffness_closed_form() -> None:
    """Stiff supports (1e14 N/m) leave the relative rotation p: a one-DOF oscillator. Loaded
    flanks k, back flanks 0.35 k with their own base helix angle (0.3 rad) and base radii
    (0.9 of the loaded ones), constant stiffnesses, no damping, 2 um backlash. Released at
    rest at six times the static deflection it rattles between the flanks; the times in each
    contact and the cycle period match the closed form to 3e-4 (switching times are read at
    the RK4 nodes, 2e-8 s apart, 2e-4 of a contact)."""
    k = 6e8
    rb = (0.0254, 0.0733)
    back = BackMesh(fit(0.35 * k), 0.0, (0.9 * rb[0], 0.9 * rb[1]), 0.3, math.radians(20.0))
    p = pair(stiffness=fit(k), base_radius=rb, support_stiffness=(1e14,) * 6, support_damping_ratio=0.0,
             mesh_damping_ratio=0.0, impact=None, backlash=2e-6, back=back, torque=20.0)
    s = reduce(p)
    cb, cbb, rho = math.cos(p.base_helix_angle), math.cos(back.base_helix_angle), 0.9
    k_d, k_b = k * cb**2, 0.35 * k * (cbb * rho) ** 2  # on p (m along the transverse line)
    gap = p.backlash / (cbb * rho)
    f = p.torque / rb[0]
    p0 = 6.0 * f / k_d
    x0 = np.zeros(7)
    x0[6] = p0
    r = simulate(s, SPEED, 60, Numerics(steps_per_natural_period=24.0), impact=False, initial=x0)
    t_d, t_b, period = _oscillator_times(k_d, k_b, s.m_e, f, p0, gap)
    # the drive-side deflection is cos(beta_b) p; the back contact closes at p = -gap
    starts, lengths = _intervals(r.t, r.y >= 0.0)
    measured_period = np.diff(starts[::2]).mean()
    assert measured_period == pytest.approx(period, rel=3e-4)
    loaded = lengths[1::2] if r.y[0] >= 0 else lengths[::2]  # the first run is the release
    assert np.median(loaded) == pytest.approx(t_d, rel=3e-4)
    _, back_lengths = _intervals(r.t, r.y <= -cb * gap)
    assert np.median(back_lengths[1::2] if r.y[0] <= -cb * gap else back_lengths[::2]) == pytest.approx(t_b, rel=3e-4)
    # the same run with the loaded side's stiffness on the back flanks is measurably different
    assert abs(t_b / _oscillator_times(k_d, k * (cbb * rho) ** 2, s.m_e, f, p0, gap)[1] - 1) > 0.3


#: A back-flank stiffness with no symmetry about tau_0 or 0, N/m.
BACK_K = fit(7e8, [0.8e8], [1.2e8])


def _quasi_static_back(phase: float, evaluate_at) -> tuple[float, float]:
    """(largest error, largest swing), m, of the back-contact response of a reversed torque at
    a slow mesh (100 Hz, 70x below the mesh resonance) against the frozen static solution with
    the back stiffness ``evaluate_at(tau)`` (N/m)."""
    base = pair(backlash=10e-6, impact=None)
    back = BackMesh(BACK_K, phase, base.base_radius, base.base_helix_angle, base.line_of_action_angle)
    p = pair(backlash=10e-6, impact=None, back=back, mesh_damping_ratio=0.3, torque_history=TorqueHistory(-1.0, -1.0))
    s = reduce(p)
    speed = 2 * math.pi * 100.0 / p.pinion_teeth
    r = simulate(s, speed, 12)
    tau = r.t / r.period
    last = tau >= 8.0
    expect = []
    for t in tau[last][::50]:
        k = float(evaluate_at(t))
        x = np.linalg.solve(stiffness_matrix(s, k, back=True), -s.load - k * (s.offset_back + p.backlash) * s.g_back)
        expect.append(s.g @ x + s.offset)
    got = r.y[last][::50]
    return float(np.abs(got - np.array(expect)).max()), float(np.ptp(expect))


def test_back_stiffness_runs_backwards_from_its_phase() -> None:
    """A reversed torque rests on the back flanks; at a slow mesh their deflection follows the
    frozen static solution with k_b(tau) = K_b(tau_0 - tau), tau_0 = 0.3 (to 2 % of its swing;
    measured 0.4 %).
    Dropping the phase (K_b(-tau)), its sign (K_b(tau - tau_0)) or the reversal (K_b(tau + tau_0))
    misses by more than half the swing (measured 0.80-0.84)."""
    tau0 = 0.3

    def k_at(t: float) -> float:
        return float(fourier(BACK_K, np.array([t]))[0])

    err, swing = _quasi_static_back(tau0, lambda t: k_at(tau0 - t))
    assert swing > 1e-7 and err <= 0.02 * swing
    for wrong in (lambda t: k_at(-t), lambda t: k_at(t - tau0), lambda t: k_at(t + tau0)):
        assert _quasi_static_back(tau0, wrong)[0] > 0.5 * swing


def test_a_reversed_torque_takes_the_back_flanks_own_meshing_in() -> None:
    """Reversed constant torque: the loaded flanks' pulse (500 N half sine at tau 0) does
    nothing (zeroing it changes no bit), the back flanks' own (500 N at tau 0.3) acts from
    tau 0.3 on: before it the force is that of a run with a zero back pulse (same grid), over
    it it departs by a good part of its peak (the elastic mesh gives way meanwhile), pushing
    the back flanks (negative force)."""
    base = pair(backlash=10e-6)
    geo = (base.base_radius, base.base_helix_angle, base.line_of_action_angle)

    def run(loaded: float, back: float):
        hit = HalfSineImpact(force=loaded, duration=6e-5, tau=0.0, speed=SPEED)
        back_hit = HalfSineImpact(force=back, duration=6e-5, tau=0.3, speed=SPEED)
        s = reduce(pair(backlash=10e-6, impact=hit, back=BackMesh(base.stiffness, 0.0, *geo, back_hit), torque_history=TorqueHistory(-1.0, -1.0)))
        return simulate(s, SPEED, 2)

    a, b, c = run(500.0, 500.0), run(0.0, 500.0), run(500.0, 0.0)
    assert np.array_equal(a.force, b.force)
    tau = a.t / a.period
    before = tau < 0.3
    assert np.array_equal(a.force[before], c.force[before])
    over = (tau > 0.3) & (tau < 0.3 + 6e-5 * 26 * SPEED / (2 * math.pi))
    push = -(a.force - c.force)[over].min()  # the pulse less the elastic mesh's give (measured 294 N)
    assert 0.4 * 500.0 < push <= 500.0


def test_step_reversal_switches_to_the_back_flanks_and_settles_there() -> None:
    """A step reversal at 2 ms: the load moves to the back flanks (negative force) and the
    time-mean force settles at -W; before the step it is +W (torque balance)."""
    base = pair(backlash=10e-6, impact=None)
    period = 2 * math.pi / (26 * SPEED)
    history = TorqueHistory(1.0, -1.0, at=40 * period)
    p = pair(backlash=10e-6, impact=None, back=_mirror_back(base), torque_history=history)
    s = reduce(p)
    r = simulate(s, SPEED, 200)
    mean = r.stats[:, 5] / period
    assert mean[30:39].mean() == pytest.approx(s.static_load, rel=1e-3)
    assert mean[-20:].mean() == pytest.approx(-s.static_load, rel=1e-3)
    assert r.force[: 40 * r.discrete.grid.steps].min() >= 0.0 and r.force[-20 * r.discrete.grid.steps :].max() <= 0.0


def test_sinusoidal_torque_drives_the_mean_load_at_its_frequency() -> None:
    """A slow sinusoid (mean 1, amplitude 0.5, 200 Hz) on a stiff mesh: quasi-static, the
    period-mean load follows W (1 + 0.5 sin(2 pi f t)) to 2 % of W."""
    period = 2 * math.pi / (26 * SPEED)
    h = TorqueHistory(1.0, 1.0, 0.0, 0.5, 200.0)
    s = reduce(pair(impact=None, stiffness=fit(7e8), torque_history=h, mesh_damping_ratio=0.3))
    r = simulate(s, SPEED, 400)
    t_mid = (np.arange(400) + 0.5) * period
    mean = r.stats[:, 5] / period
    expect = s.static_load * h(t_mid)
    assert np.abs(mean - expect)[100:].max() <= 0.02 * s.static_load


@pytest.mark.parametrize("history", [TorqueHistory(frequency=-1.0), TorqueHistory(after=math.nan)])
def test_bad_torque_history_is_an_input_error(history: TorqueHistory) -> None:
    with pytest.raises(InputError, match="dynamics.torque_history"):
        reduce(pair(torque_history=history))


def test_bad_back_mesh_is_an_input_error() -> None:
    with pytest.raises(InputError, match="back.stiffness"):
        reduce(pair(back=BackMesh(fit(-1.0), 0.0, (0.02, 0.07), 0.3, 0.3)))
    with pytest.raises(InputError, match="back.pinion.base_radius"):
        reduce(pair(back=BackMesh(STIFFNESS, 0.0, (0.0, 0.07), 0.3, 0.3)))
    with pytest.raises(InputError, match="back.phase"):
        reduce(pair(back=BackMesh(STIFFNESS, 1.0, (0.02, 0.07), 0.3, 0.3)))
