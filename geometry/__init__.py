"""Asymmetric involute helical gear geometry: rack generation, profiles, solids, contact ratios.

Public API (docs/CONTRACTS.md): :func:`build_pair` -> :class:`PairGeometry` with
``.pinion`` / ``.gear`` :class:`GearGeometry`; :class:`Profile` and :data:`LABELS`.
Imported lazily, so ``geometry.errors`` (needed by every command) stays cheap.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "LABELS": "asymgear.geometry.gear",
    "GearGeometry": "asymgear.geometry.gear",
    "Profile": "asymgear.geometry.gear",
    "PairGeometry": "asymgear.geometry.pair",
    "build_pair": "asymgear.geometry.pair",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'geometry' has no attribute {name!r}")
