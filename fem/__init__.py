"""FE tooth compliance: gmsh meshes of the gear body, scikit-fem elasticity, far-field grid.

``fem.Compliance`` (docs/CONTRACTS.md) and ``fem.FemSettings`` are imported lazily, so that
``fem.options`` (read by the case schema) stays import-light; the driver is
``fem.compliance.compliance(gear, settings, E, nu)``.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["Compliance", "FemSettings"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        return getattr(importlib.import_module("asymgear.fem.compliance"), name)
    raise AttributeError(f"module 'fem' has no attribute {name!r}")
