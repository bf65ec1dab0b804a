"""Tangent mesh stiffness dF_n / d delta_n at the operating load, by central differences of the LTCA.

The LTCA's K_m = F_n / delta_n is a secant: the contact stiffens with the load (the Hertz
near field, the contact lines lengthening as the gaps close), so at the operating point the
mesh resists a small extra deflection with the tangent

    k_t(tau) = 2 h F_n / (delta_n((1 + h) F_n) - delta_n((1 - h) F_n)),

delta_n the elastic normal approach (rigid approach less the smallest initial gap). A
dynamic model linearised about the static deflection uses k_t (dynamics.model).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from asymgear.geometry.errors import InputError
from asymgear.ltca.analysis import LTCAModel
from asymgear.ltca.fourier import fit_periodic
from asymgear.ltca.result import LTCAResult, StiffnessFit, periodic_fits

#: Relative load step of the central difference.
STEP = 0.01


def elastic_approach(model: LTCAModel, tau: float) -> float:
    """Elastic normal approach delta_n (m) at phase ``tau`` under ``model.normal_force``."""
    pos = model.solve(tau)
    return float(pos.solution.approach - pos.gap.min())


def tangent_stiffness(model: LTCAModel, tau: np.ndarray, step: float = STEP) -> np.ndarray:
    """k_t (N/m) at each phase of ``tau`` (mesh periods), central differences at F_n (1 +- step)."""
    if not 0.0 < step < 0.5:
        raise InputError("ltca.tangent_step", f"must be in (0, 0.5), got {step!r}")
    force = model.normal_force
    up, down = replace(model, normal_force=force * (1.0 + step)), replace(model, normal_force=force * (1.0 - step))
    return np.array([2.0 * step * force / (elastic_approach(up, float(t)) - elastic_approach(down, float(t))) for t in tau])


def stiffness_fit(model: LTCAModel, res: LTCAResult, harmonics: int, reference_angle: float) -> StiffnessFit:
    """The periodic functions the dynamics uses from an LTCA ``model`` and its result ``res``:
    K_m (N/m) and loaded TE (m) fits (:func:`asymgear.ltca.result.periodic_fits`), the tangent
    stiffness (N/m) at the LTCA's phases fitted alike, ``harmonics`` harmonics each, with the
    LTCA's meshing-in phase and ``reference_angle`` (rad, :func:`asymgear.ltca.plane.reference_angle`
    of the loaded view)."""
    k_fit, te_fit = periodic_fits(res, harmonics)
    k_t = tangent_stiffness(model, res.tau)
    return StiffnessFit(k_fit, te_fit, res.tau_mesh_in, fit_periodic(res.tau, k_t, harmonics), reference_angle)
