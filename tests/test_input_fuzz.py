"""Every case-file key and every CLI option, fed bad, odd and edge values.

Each input must end in exit 0 (a valid value) or exit 2 with one line on stderr
(``asymgear: error: ...``, or ``infeasible design`` / ``did not converge``): never a traceback, never a hang (an alarm turns one into a
failure), never a nonsense value accepted. Values outside a key's declared range must be
refused; the declared ranges themselves are what ``asymgear keys`` shows.
"""

from __future__ import annotations

import io
import math
import signal
import sys
from pathlib import Path
from typing import Any, Iterator

import pytest

from asymgear.pipelines.cli import main
from asymgear.pipelines.config import CaseError, Field
from asymgear.pipelines.case import load_case
from asymgear.pipelines.schema import SCHEMA
from test_dynamics_cli import synthetic  # noqa: F401 - the fixture: stiffness and impact without FE

CASE = str(Path(__file__).resolve().parents[1] / "cases" / "paper_asymmetric_25.toml")
#: Sections whose keys `check` reads (the rest are validated by the loader alone here).
CHECKED = {"pair", "rack", "material", "operating", "bodies", "geometry"}
#: The one-line error's openings: bad input, an infeasible design, a non-converged iteration.
ONE_LINE = ("asymgear: error: ", "asymgear: infeasible design: ", "asymgear: did not converge: ")
#: Values no numeric key may accept (TOML literals).
ALWAYS_BAD_NUMBER = ["nan", "inf", "-inf", "1e309", "9" * 400, "-" + "9" * 400, "9" * 5000, '"abc"', "true", "{ a = 1 }", "1979-05-27"]
#: Values that are fine for some keys and not for others.
ODD_NUMBER = ["0", "-1", "1e308", "-1e308", "1e-300", "-1e-300", "1e9", "0.5", "2.5", "[1.0]"]
SECONDS = 30


def _literal(v: float) -> str:
    return repr(int(v)) if float(v).is_integer() and abs(v) < 1e15 else repr(float(v))


def _edges(spec: Field) -> Iterator[tuple[str, bool | None]]:
    """(literal, must be refused) just outside and at each bound (at an inclusive bound either:
    a check across keys, m_n against b say, may still refuse it)."""
    step = 1 if spec.kind is int else None
    for bound, inclusive, sign in ((spec.ge, True, -1), (spec.gt, False, -1), (spec.le, True, 1), (spec.lt, False, 1)):
        if bound is None:
            continue
        outside = bound + sign * (step or max(abs(bound) * 1e-9, 1e-12))
        if spec.kind is int or inclusive:
            yield _literal(outside), True
        if inclusive:
            yield _literal(bound), None
        else:
            yield _literal(bound), True


def inputs() -> list[tuple[str, str, str, bool | None]]:
    """(section, key, TOML literal, refused?) with None where either outcome is fine."""
    out: list[tuple[str, str, str, bool | None]] = []
    for section, fields in SCHEMA.items():
        for key, spec in fields.items():
            if spec.kind in (int, float):
                out += [(section, key, v, True) for v in ALWAYS_BAD_NUMBER]
                out += [(section, key, v, True if v.startswith("[") else None) for v in ODD_NUMBER]
                out += [(section, key, v, bad) for v, bad in _edges(spec)]
                if spec.kind is int:
                    out.append((section, key, "8.0", True))
            elif spec.kind is list:
                n = spec.length or 1
                for v in ["nan", "inf", "9" * 400, '"abc"', "true"]:
                    out.append((section, key, "[" + ", ".join([v] * n) + "]", True))
                out += [(section, key, "1.0", True), (section, key, "[" + ", ".join(["1e300"] * n) + "]", True)]
                if spec.length:
                    out += [(section, key, "[]", True), (section, key, "[" + ", ".join(["0.0"] * (n + 1)) + "]", True)]
                if spec.max_length:
                    out.append((section, key, "[" + ", ".join(["0.0"] * (spec.max_length + 1)) + "]", True))
                out += [(section, key, "[" + ", ".join([v] * n) + "]", True) for v, bad in _edges(spec) if bad]
            elif spec.kind is bool:
                out += [(section, key, v, True) for v in ("1", '"yes"', "nan")] + [(section, key, "false", False)]
            else:
                out += [(section, key, v, True) for v in ("1", '"bogus"', '""', '"' + "x" * 5000 + '"', "[]")]
    return out


INPUTS = inputs()


class _Hang(Exception):
    pass


@pytest.fixture
def alarm() -> Iterator[None]:
    def ring(*_: Any) -> None:
        raise _Hang(f"no answer in {SECONDS} s")

    old = signal.signal(signal.SIGALRM, ring)
    signal.alarm(SECONDS)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


def _one_line_or_ok(code: int, err: str) -> None:
    assert code in (0, 2), code
    if code == 2:
        assert err.startswith(ONE_LINE) and err.count("\n") == 1, err
    else:
        assert err == "", err


def test_every_key_bad_odd_and_edge_values(tmp_path: Path, capsys: pytest.CaptureFixture[str], alarm: None) -> None:
    """Measured: ``pytest tests/test_input_fuzz.py -k every_key -s`` prints the counts."""
    counts = {"inputs": 0, "refused": 0, "accepted": 0}
    for section, key, literal, refused in INPUTS:
        override = f"{section}.{key}={literal}"
        try:
            load_case(CASE, [override])
            loaded = True
        except CaseError:
            loaded = False
        if refused is not None:
            assert loaded != refused, f"{override}: {'accepted' if loaded else 'refused'}"
        if not loaded or section in CHECKED:
            code = main(["check", CASE, "--set", override, "--runs", str(tmp_path)])
            _one_line_or_ok(code, capsys.readouterr().err)
        else:
            code = 0
        counts["inputs"] += 1
        counts["refused" if code == 2 else "accepted"] += 1
    print(f"\nfuzz over {len(SCHEMA)} sections: {counts}")
    assert counts["inputs"] > 1000


CLI = [
    *(["dynamics", CASE, "--speed-rpm", v] for v in ("nan", "inf", "-inf", "-100", "0", "1e300", "1e-300", "abc", "1e9", "9" * 400)),
    *(["dynamics", CASE, "--periods", v] for v in ("-5", "0", "7", "1000000000", "abc", "1.5", "9" * 400)),
    *(["sweep", CASE, "--speed-rpm", v] for v in ("1e300:1e300:1", "1:1e9:1", "1:2:1e-300", "-100:100:10", "a:b:c", "1:2", "nan:1:1",
                                                  "1:1:inf", "1:200000:1", "6000:4000:500", "1:2:3:4", "")),
    ["sweep", CASE, "--speed-rpm", "1:3:1", "--periods", "100000"],
    ["sweep", CASE, "--set", "dynamics.sweep_speeds_rpm=[10.0, 5.0, 1.0]"],
    ["sweep", CASE, "--set", "dynamics.sweep_speeds_rpm=[-1.0, -1.0, -1.0]"],
    ["dynamics", CASE, "--speed-rpm", "1", "--periods", "100000"],
    ["dynamics", CASE, "--speed-rpm", "1", "--set", "dynamics.steps_per_natural_period=1000"],
    *(["ltca", CASE, "--positions", v] for v in ("1", "0", "-3", "5000", "1000000", "abc", "9" * 400)),
    *(["check", CASE, "--set", v] for v in ("x", "a.b.c=1", "pair.x=1", "nosection.x=1", "pair=1", "pair.pinion_teeth", "pair.pinion_teeth=2\n3",
                                           "pair.pinion_teeth=" + "9" * 5000, "pair.pinion_hand=\"up\"\n")),
    ["check"], ["check", CASE, "--bogus"], ["nosuchcommand"], [], ["check", CASE, "extra"],
    ["check", "/"], ["check", "/dev/null"], ["check", str(Path(CASE).parent)],
    ["db", "show", "nokey", "--cache", "/nonexistent/dir/cache.sqlite"],
]


@pytest.mark.parametrize("argv", CLI, ids=[" ".join(a[:1] + a[2:])[:60] for a in CLI])
def test_cli_option_ranges_refused_in_one_line(argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                               synthetic: None, alarm: None) -> None:
    """Stiffness and impact are synthetic (no FE): the bounds on derived sizes need the system."""
    code = main([*argv, "--runs", str(tmp_path / "runs")] if len(argv) > 1 and argv[0] not in ("db",) else argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith(ONE_LINE) and err.count("\n") == 1, err


def test_file_system_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a_file = tmp_path / "a_file"
    a_file.write_text("")
    for argv in (["geometry", CASE, "-o", str(a_file)], ["geometry", CASE, "--runs", str(a_file)],
                 ["check", str(a_file)]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.startswith(ONE_LINE) and err.count("\n") == 1, err


def test_broken_pipe_ends_quietly(capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    """``asymgear keys | head -1``: the reader leaves; no traceback, no message."""

    class Closed(io.StringIO):
        def write(self, text: str) -> int:
            raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(sys, "stdout", Closed())
    assert main(["keys"]) == 0
    assert capsys.readouterr().err == ""


def test_no_nan_or_infinity_reaches_a_result(tmp_path: Path) -> None:
    from asymgear.geometry.errors import InputError
    from asymgear.pipelines.io import atomic_write_json

    for bad in (math.nan, math.inf):
        with pytest.raises(InputError, match="stats.rms is"):
            atomic_write_json(tmp_path / "summary.json", {"stats": {"rms": bad}, "periodicity": "period-1"})
    assert not (tmp_path / "summary.json").exists()
