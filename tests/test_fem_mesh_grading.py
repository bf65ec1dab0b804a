"""The graded section: element sizes grow away from fine curves at the set rate, nodes stay on
the tile kinks, and the grading refines with ``fem.refinement`` (none below 1)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from asymgear.fem.compliance import FemSettings, ring_mesh
from asymgear.fem.mesh import Outline, quad_section
from asymgear.geometry import build_pair
from asymgear.pipelines.case import load_case
from asymgear.pipelines.specs import pair_spec

BASE = Path(__file__).resolve().parents[1] / "cases" / "paper_asymmetric_25.toml"


def _square(fine: float, coarse: float, grading: tuple[tuple[float, float, float], ...] | None) -> Outline:
    """Unit square, bottom edge at size ``fine``, the others at ``coarse``."""
    c = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    return Outline(tuple(np.array([c[i], c[(i + 1) % 4]]) for i in range(4)), ("line",) * 4,
                   ("bottom", "right", "top", "left"), (fine, coarse, coarse, coarse), grading=grading)


def _sizes(points: np.ndarray, quads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(centres (m, 2), square root of the areas (m,)) of the quads."""
    p = points[quads]
    area = 0.5 * np.abs(np.sum(p[:, :, 0] * np.roll(p[:, :, 1], -1, axis=1) - np.roll(p[:, :, 0], -1, axis=1) * p[:, :, 1], axis=1))
    return p.mean(axis=1), np.sqrt(area)


def test_sizes_grow_at_the_set_rate_away_from_a_fine_curve() -> None:
    fine, coarse, rate = 0.01, 0.2, 0.3
    graded = quad_section(_square(fine, coarse, ((rate, 0.0, rate),) * 4))
    faster = quad_section(_square(fine, coarse, ((2.0 * rate, 0.0, 2.0 * rate),) * 4))
    centre, size = _sizes(*graded[:2])
    assert len(faster[1]) < 0.75 * len(graded[1])
    assert np.all(np.abs(graded[0] - 0.5) <= 0.5 + 1e-12)
    # size at distance y from the fine edge: about fine + rate y (capped by the coarse edges)
    expected = np.minimum(fine + rate * centre[:, 1], coarse)
    band = (centre[:, 1] > 0.1) & (centre[:, 1] < 0.5)
    ratio = size[band] / expected[band]
    assert 0.6 < np.median(ratio) < 1.5
    # a slower rate within a reach: finer there, the same beyond
    slow = quad_section(_square(fine, coarse, ((0.5 * rate, 0.2, rate),) + ((rate, 0.0, rate),) * 3))
    c2, s2 = _sizes(*slow[:2])
    assert np.median(s2[c2[:, 1] < 0.2]) < np.median(size[centre[:, 1] < 0.2])
    assert len(slow[1]) > len(graded[1])


def test_outline_grading_needs_a_positive_rate_per_curve() -> None:
    with pytest.raises(ValueError, match="grading"):
        _square(0.1, 0.2, ((0.3, 0.0, 0.3),) * 3)
    with pytest.raises(ValueError, match="grading"):
        _square(0.1, 0.2, ((0.0, 0.0, 0.3),) * 4)


def test_graded_ring_keeps_the_tile_kinks_and_refines() -> None:
    pinion = build_pair(pair_spec(load_case(BASE, []))).pinion
    body, grids = ring_mesh(pinion, FemSettings())
    finer, _ = ring_mesh(pinion, FemSettings(refinement=1.5))
    coarse, _ = ring_mesh(pinion, FemSettings(refinement=0.8))  # not graded below 1
    assert finer.mesh.t.shape[1] > 1.4 * body.mesh.t.shape[1]
    assert coarse.mesh.t.shape[1] > body.mesh.t.shape[1]
    m = body.mesh
    for side in ("drive", "coast"):
        nodes = np.unique(m.facets[:, body.facets(f"{side}_flank_0")])
        xyz = m.p[:, nodes]
        # back to the z = 0 section, then the roll radius of each node
        turn = -pinion.twist_rate * xyz[2]
        x = np.cos(turn) * xyz[0] - np.sin(turn) * xyz[1]
        y = np.sin(turn) * xyz[0] + np.cos(turn) * xyz[1]
        r = np.hypot(x, y)
        for knot in grids[side].radius_knots:
            assert np.min(np.abs(r - knot)) < 1e-9 * knot
