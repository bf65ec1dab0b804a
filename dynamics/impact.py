"""Meshing-in impact pulses for the dynamics: what the 7-DOF model adds to the normal mesh force.

An impact model gives, at any pinion speed, one :class:`Pulse`: a force history in mesh
phase, starting at ``start`` and lasting ``width`` mesh periods, applied once per mesh period
(pulses longer than a period overlap and add).

- :class:`HalfSineImpact` (the paper's Eqs. 9, 12-13): a half sine of peak F_s from the
  meshing-in instant; F_s scales with the impact velocity, i.e. linearly with the speed,
  its duration (s) is fixed.
- :class:`BoundedImpact`: the 1-DOF pulse of ltca.pulse over [tau_D, tau_B], recomputed at
  every speed (the ramp is fixed in pinion angle, so its width in mesh periods is too).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from asymgear.geometry.errors import InputError
from asymgear.ltca.impact import ImpactResult, at_speed


#: Phases within this (mesh periods, relative) of a table pulse's end are its end node.
END_TOL = 1e-9


class Pulse(Protocol):
    """One pulse at one speed: ``force(s)`` (N) at ``s`` mesh periods after ``start`` (0 outside [0, width])."""

    start: float
    width: float
    peak: float

    def force(self, s: np.ndarray) -> np.ndarray: ...


class MeshingInImpact(Protocol):
    """An impact model: its pulse at a pinion speed, its checks and its JSON record."""

    def pulse(self, speed: float, mesh_frequency: float) -> Pulse: ...

    def check(self) -> None: ...

    def record(self) -> dict[str, object]: ...


@dataclass(frozen=True)
class HalfSinePulse:
    """peak N; start, width in mesh periods."""

    start: float
    width: float
    peak: float

    def force(self, s: np.ndarray) -> np.ndarray:
        u = np.asarray(s, dtype=float) / self.width
        return np.where((u >= 0.0) & (u < 1.0), self.peak * np.sin(math.pi * np.clip(u, 0.0, 1.0)), 0.0)


@dataclass(frozen=True)
class TablePulse:
    """A force history sampled at ``s`` (mesh periods after start, 0 .. width) ``values`` (N),
    linear between.

    It may end with a jump (the bounded pulse at B, where the LTCA's K_m takes the pair over):
    exactly at its end it takes the mean of the two sides. The end is a node of the step
    grid, used by the step before it and the step after it, so their first-order errors
    cancel and the pulse's impulse stays second-order accurate.
    """

    start: float
    width: float
    peak: float
    s: np.ndarray
    values: np.ndarray

    def force(self, s: np.ndarray) -> np.ndarray:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.interp(s, self.s, self.values, left=0.0, right=0.0)
        out[np.abs(s - self.width) <= END_TOL * max(self.width, 1.0)] = 0.5 * float(self.values[-1])
        return out


def _positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise InputError(name, f"must be positive and finite, got {value!r}")


def _phase(name: str, tau: float) -> None:
    if not (math.isfinite(tau) and 0.0 <= tau < 1.0):
        raise InputError(name, f"must be in [0, 1), got {tau!r}")


@dataclass(frozen=True)
class HalfSineImpact:
    """Half sine once per mesh period (Eq. 9 amplitude).

    force : peak impact force F_s at ``speed``, N
    duration : pulse length, s (half period of the equivalent mass on the contact compliance)
    tau : mesh phase of the pulse start (the meshing-in instant), mesh periods in [0, 1)
    speed : pinion speed at which ``force`` holds, rad/s; F_s scales linearly with the speed
    """

    force: float
    duration: float
    tau: float
    speed: float

    def force_at(self, speed: float) -> float:
        """Peak impact force at pinion speed ``speed`` (rad/s), N."""
        return self.force * speed / self.speed

    def pulse(self, speed: float, mesh_frequency: float) -> HalfSinePulse:
        return HalfSinePulse(self.tau, self.duration * mesh_frequency, self.force_at(speed))

    def check(self) -> None:
        _positive("impact.impact_duration", self.duration)
        _positive("impact.speed", self.speed)
        if not (math.isfinite(self.force) and self.force >= 0.0):
            raise InputError("impact.impact_force", f"must be >= 0 and finite, got {self.force!r}")
        _phase("impact.tau", self.tau)

    def record(self) -> dict[str, object]:
        return {"model": "paper", "shape": "half sine", "force_N": self.force, "duration_s": self.duration,
                "tau": self.tau, "reference_speed_rad_per_s": self.speed}


@dataclass(frozen=True)
class BoundedImpact:
    """The bounded pulse of an impact record (ltca.impact, model "bounded") at any speed."""

    result: ImpactResult

    def pulse(self, speed: float, mesh_frequency: float) -> TablePulse:
        r = self.result if speed == self.result.pinion_speed else at_speed(self.result, speed)
        s = r.pulse_time * mesh_frequency
        return TablePulse(r.impact_start_tau, float(s[-1]), float(r.impact_force), s, r.pulse_force)

    def check(self) -> None:
        r = self.result
        _positive("impact.impact_duration", r.impact_duration)
        _positive("impact.speed", r.pinion_speed)
        _phase("impact.impact_start_tau", r.impact_start_tau)
        if not (np.all(np.isfinite(r.pulse_force)) and np.all(r.pulse_force >= 0.0)):
            raise InputError("impact.pulse_force", "must be finite and >= 0")

    def record(self) -> dict[str, object]:
        r = self.result
        return {"model": "bounded", "shape": "1-DOF impact against the overlap ramp, D to B", "force_N": r.impact_force,
                "duration_s": r.impact_duration, "tau": r.impact_start_tau, "reference_speed_rad_per_s": r.pinion_speed,
                "eq9_force_N": r.eq9_force, "bound_force_N": r.bound_force, "crossover_speed_rad_per_s": r.crossover_speed}


def from_result(r: ImpactResult) -> MeshingInImpact | None:
    """The dynamics' impact model of an impact record; None when there is no pulse (no approach)."""
    if r.impact_duration <= 0.0:
        return None
    if r.model == "paper":
        return HalfSineImpact(force=r.impact_force, duration=r.impact_duration, tau=r.impact_start_tau % 1.0, speed=r.pinion_speed)
    return BoundedImpact(r)
