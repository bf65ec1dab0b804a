"""A paper-like gear pair with a synthetic mesh stiffness, for tests and benchmarks.

Not the case study's numbers: round values of the size the paper's 26/75-tooth, m_n 2 mm,
b 30 mm pair has (masses and inertias of steel disks, base radii and base helix angle of
beta 21.5 deg, Table 1 supports), a three-harmonic stiffness around 7e8 N/m and a
meshing-in pulse of 500 N over 60 us at 10000 rpm.
"""

from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np

from asymgear.dynamics.impact import HalfSineImpact
from asymgear.dynamics.model import GearPair

#: Pinion speed of the paper's case study, rad/s.
SPEED = 10000 * math.pi / 30


def fit(mean: float, cos: tuple[float, ...] | list[float] = (), sin: tuple[float, ...] | list[float] = ()) -> SimpleNamespace:
    """A periodic fit (mean, cos (H,), sin (H,)) like ltca.fourier.PeriodicFit."""
    return SimpleNamespace(mean=mean, cos=np.asarray(cos, float), sin=np.asarray(sin, float))


STIFFNESS = fit(7.0e8, [8e7, 2e7, 1e7], [3e7, -1e7, 5e6])


def pair(**changes: object) -> GearPair:
    """The synthetic pair, with any :class:`GearPair` field replaced."""
    base = GearPair(
        pinion_teeth=26,
        mass=(0.55, 4.6),
        inertia=(2.1e-4, 1.5e-2),
        base_radius=(0.0254, 0.0733),
        base_helix_angle=math.radians(20.2),
        line_of_action_angle=math.radians(21.3),
        axial_sign=1,
        support_stiffness=(1.831e9, 1.831e9, 3.662e8, 2.458e9, 2.458e9, 4.085e8),
        support_damping_ratio=0.1,
        mesh_damping_ratio=0.1,
        torque=100.0,
        stiffness=STIFFNESS,
        impact=HalfSineImpact(force=500.0, duration=6e-5, tau=0.3, speed=SPEED),
    )
    return replace(base, **changes)
