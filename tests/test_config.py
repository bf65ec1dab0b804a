"""Case loader: SI conversion, overrides and one-line errors with exit code 2."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from asymgear.pipelines.cli import main
from asymgear.pipelines.paper import PAPER_CASES
from asymgear.pipelines.config import CaseError
from asymgear.pipelines.case import load_case

CASES = Path(__file__).resolve().parents[1] / "cases"
PAPER = [CASES.parent / c for c in PAPER_CASES]


def test_paper_cases_load_in_si() -> None:
    assert len(PAPER) == 5
    case = load_case(CASES / "paper_asymmetric_25.toml")
    assert case.pair.normal_module == pytest.approx(2e-3)
    assert case.rack.pressure_angle_drive == pytest.approx(math.radians(25))
    assert case.operating.pinion_speed == pytest.approx(10000 * 2 * math.pi / 60)
    assert case.material.youngs_modulus == pytest.approx(206e9)


def test_override_is_validated() -> None:
    case = load_case(CASES / "paper_symmetric_20.toml", ["operating.pinion_torque_Nm=250"])
    assert case.operating.pinion_torque == 250.0
    with pytest.raises(CaseError, match="operating.pinion_torque_Nm: must be >= 1e-06"):
        load_case(CASES / "paper_symmetric_20.toml", ["operating.pinion_torque_Nm=-1"])


def _write(tmp_path: Path, text: str) -> Path:
    base = (CASES / "paper_symmetric_20.toml").read_text()
    path = tmp_path / "bad.toml"
    path.write_text(text(base) if callable(text) else text)
    return path


@pytest.mark.parametrize(
    "edit, needle",
    [
        (lambda s: s.replace("[pair]", "[pair]\nbogus_mm = 1.0"), "pair.bogus_mm: unknown key"),
        (lambda s: s.replace("pinion_teeth = 26\n", ""), "pair.pinion_teeth: missing required key"),
        (lambda s: s.replace("pinion_teeth = 26", 'pinion_teeth = "x"'), "pair.pinion_teeth: expected an integer"),
        (lambda s: s.replace("face_width_mm = 30.0", "face_width_mm = -3.0"), "pair.face_width_mm: must be >= 0.1"),
        (lambda s: s + "\n[nonsense]\n", "nonsense: unknown section"),
        (lambda s: s.replace("[pair]", "[pair"), "toml: malformed TOML"),
        (lambda s: s.replace("dedendum_coefficient = 1.25", "dedendum_coefficient = 0.9"), "rack.dedendum_coefficient: must exceed"),
    ],
)
def test_bad_input_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str], edit, needle: str) -> None:
    path = _write(tmp_path, edit)
    with pytest.raises(CaseError):
        load_case(path)
    # any case-reading command reports it the same way
    code = main(["check", str(path)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and err.startswith(f"asymgear: error: {path}: ")
    assert needle in err


def test_missing_file(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "does/not/exist.toml"]) == 2
    assert "no such case file" in capsys.readouterr().err
