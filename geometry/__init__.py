"""Asymmetric involute helical gear geometry: rack generation, profiles, solids, contact ratios.

Public API (docs/CONTRACTS.md): :func:`build_pair` -> :class:`PairGeometry` with
``.pinion`` / ``.gear`` :class:`GearGeometry`; :class:`Profile` and :data:`LABELS`.
"""

from geometry.gear import LABELS, GearGeometry, Profile
from geometry.pair import PairGeometry, build_pair

__all__ = ["LABELS", "GearGeometry", "PairGeometry", "Profile", "build_pair"]
