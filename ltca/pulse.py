"""The bounded meshing-in pulse: a 1-DOF impact of the equivalent mass against the overlap ramp.

Between the off-line meshing-in point D and the theoretical start of contact B the
entering pair's flanks would, moving rigidly, overlap by ``ramp(t)`` (m, normal): 0 at D,
rising with slope v_s (the impact velocity), up to the loaded approach delta_n at B, where
the pair reaches the line of action and its load is the LTCA's (in K_m). The gear pair's
relative motion along the contact normal is one mass m (Eq. 5, normal), held by the other
engaged pairs (stiffness 1/q_q, in parallel with the entering pair, both on the same
mass) and pushed back by the entering pair (compliance q_s, one-sided):

    m x'' = -x / q_q - F,    F = max(ramp(t) + x, 0) / q_s,    x(0) = x'(0) = 0,

over [t_D, t_B] (x: the change of the normal approach, m). ``F`` is the pulse. Limits
(tested): an unbounded linear ramp v t with no other pairs gives Eq. (9)'s peak
v sqrt(m / q_s) at (pi / 2) sqrt(m q_s), with the impulse m v up to the peak; a ramp much
faster than the mass gives F -> ramp / q_s, at most delta_n / q_s at B. The impulse of
the pulse is below m v_s whenever the ramp ends before the rebound.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from asymgear.geometry.errors import InputError

#: Samples of the force history over [t_D, t_B].
SAMPLES = 257
#: Largest RK4 step of the 1-DOF integration: this fraction of the mass-spring period.
STEPS_PER_NATURAL_PERIOD = 64


@dataclass(frozen=True)
class Ramp:
    """Rigid normal overlap of the entering pair from D to B against pinion rotation.

    angle : (n,) rad, pinion rotation after D, increasing from 0
    overlap : (n,) m, normal overlap (0 at D, delta_n at B)
    """

    angle: np.ndarray
    overlap: np.ndarray


@dataclass(frozen=True)
class PulseHistory:
    """The entering pair's force over [t_D, t_B] at one pinion speed (SI).

    t : (SAMPLES,) s since D; force : (SAMPLES,) N; x : (SAMPLES,) m, change of the
    normal approach of the pair (<= 0: the mass is pushed back); v : (SAMPLES,) m/s, its rate
    impulse : N s, the integral of force; work : J, work of the force on the mass
    """

    t: np.ndarray
    force: np.ndarray
    x: np.ndarray
    v: np.ndarray
    impulse: float
    work: float

    @property
    def peak(self) -> float:
        """Largest force, N."""
        return float(self.force.max())

    @property
    def duration(self) -> float:
        """t_B - t_D, s."""
        return float(self.t[-1])


def _check(ramp: Ramp, speed: float, mass: float, q_s: float, q_q: float) -> None:
    for name, value in (("operating.pinion_speed_rpm", speed), ("impact.equivalent_mass", mass), ("impact.q_s", q_s), ("impact.q_q", q_q)):
        if not (math.isfinite(value) and value > 0.0):
            raise InputError(name, f"must be positive and finite, got {value!r}")
    if ramp.angle.size < 4 or not np.all(np.diff(ramp.angle) > 0.0) or not np.all(np.isfinite(ramp.overlap)):
        raise InputError("impact.ramp", "need at least 4 increasing, finite ramp samples")


def bounded_pulse(ramp: Ramp, speed: float, mass: float, q_s: float, q_q: float) -> PulseHistory:
    """Integrate the 1-DOF impact of the module docstring at pinion speed ``speed`` (rad/s).

    ramp : the overlap ramp (a cubic spline through its samples); mass : kg, normal;
    q_s, q_q : m/N, entering pair and the others. Classical RK4 on SAMPLES - 1 equal steps
    over [t_D, t_B], more when a step would exceed 1/64 of the mass-spring period; the
    ramp is tabulated at every stage time at once.
    """
    _check(ramp, speed, mass, q_s, q_q)
    shape = CubicSpline(ramp.angle, ramp.overlap)
    end = float(ramp.angle[-1]) / speed
    k_s, k_q = 1.0 / q_s, 1.0 / q_q
    natural = 2.0 * math.pi * math.sqrt(mass / (k_s + k_q))
    per_sample = max(1, math.ceil((SAMPLES - 1) ** -1 * end / (natural / STEPS_PER_NATURAL_PERIOD)))
    steps = (SAMPLES - 1) * per_sample
    h = end / steps
    t = np.linspace(0.0, end, 2 * steps + 1)  # nodes and midpoints
    overlap = shape(np.minimum(speed * t, float(ramp.angle[-1])))
    x, v = np.zeros(steps + 1), np.zeros(steps + 1)
    xi = vi = 0.0

    def accel(o: float, y: float) -> float:
        return -(k_q * y + max(o + y, 0.0) * k_s) / mass

    for j in range(steps):
        o0, om, o1 = overlap[2 * j], overlap[2 * j + 1], overlap[2 * j + 2]
        a1 = accel(o0, xi)
        a2 = accel(om, xi + 0.5 * h * vi)
        a3 = accel(om, xi + 0.5 * h * vi + 0.25 * h * h * a1)
        a4 = accel(o1, xi + h * vi + 0.5 * h * h * a2)
        xi, vi = xi + h * vi + h * h / 6.0 * (a1 + a2 + a3), vi + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        x[j + 1], v[j + 1] = xi, vi
    nodes = slice(None, None, 2)
    force_all = np.maximum(overlap[nodes] + x, 0.0) * k_s
    keep = slice(None, None, per_sample)
    tn, force, xs, vs = t[nodes][keep], force_all[keep], x[keep], v[keep]
    return PulseHistory(t=tn, force=force, x=xs, v=vs, impulse=float(np.trapezoid(force_all, t[nodes])),
                        work=float(np.trapezoid(-force_all * v, t[nodes])))
