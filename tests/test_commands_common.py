"""Shared command helpers: redraw decisions and JSON-or-text reporting."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pytest

from asymgear.pipelines.commands import common
from asymgear.pipelines.io import to_jsonable, unchanged


def test_unchanged_needs_same_summary_and_files(tmp_path: Path) -> None:
    summary = {"mean_N_per_m": np.float64(4.8e8), "K": np.array([1.0, 2.0]), "source": "computed"}
    js, fig = tmp_path / "s.json", tmp_path / "f.png"
    assert not unchanged(js, summary, fig)  # nothing written yet
    js.write_text(json.dumps(to_jsonable(summary)))
    assert not unchanged(js, summary, fig)  # figure missing
    fig.write_bytes(b"png")
    assert unchanged(js, {**summary, "source": "cache"}, fig)  # where it came from does not matter
    assert not unchanged(js, {**summary, "K": np.array([1.0, 2.0000001])}, fig)
    js.write_text("{not json")
    assert not unchanged(js, summary, fig)


def test_report_prints_json_or_text(capsys: pytest.CaptureFixture[str]) -> None:
    out = {"a": np.int64(3)}
    assert common.report(argparse.Namespace(json=True), out, lambda s: "text") == 0
    assert json.loads(capsys.readouterr().out) == {"a": 3}
    common.report(argparse.Namespace(json=False), out, lambda s: f"a is {s['a']}")
    assert capsys.readouterr().out == "a is 3\n"
