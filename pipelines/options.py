"""The command options that stand for case keys, as ``--set`` overrides: one rule each,
shared by the commands and the Python API (:mod:`asymgear.pipelines.api`), so an option means
the same on both and is validated like the key it sets."""

from __future__ import annotations

from typing import Sequence

from asymgear.geometry.errors import InputError


def solver(name: str | None) -> list[str]:
    """``--solver NAME``: ``fem.solver``."""
    return [f'fem.solver="{name}"'] if name else []


def positions(n: int | None) -> list[str]:
    """``--positions N``: ``ltca.positions``."""
    return [] if n is None else [f"ltca.positions={n}"]


def impact(on: bool | None) -> list[str]:
    """``--no-impact`` (the API's ``impact=False``; ``impact=True`` turns it on): ``dynamics.impact``."""
    return [] if on is None else [f"dynamics.impact={'true' if on else 'false'}"]


def dynamics(speed_rpm: float | None, periods: int | None, on: bool | None) -> list[str]:
    """``--speed-rpm N`` (rpm), ``--periods N``, ``--no-impact`` of ``asymgear dynamics``."""
    out = [] if speed_rpm is None else [f"operating.pinion_speed_rpm={speed_rpm!r}"]
    out += [] if periods is None else [f"dynamics.periods={periods}"]
    return out + impact(on)


def parse_speeds(text: str | Sequence[float]) -> list[float]:
    """``START:STOP:STEP`` (rpm), or the three numbers, -> [START, STOP, STEP]; else an InputError."""
    try:
        values = [float(v) for v in (text.split(":") if isinstance(text, str) else text)]
    except (TypeError, ValueError):
        values = []
    if len(values) != 3:
        raise InputError("--speed-rpm", f"expected START:STOP:STEP in rpm, got {text!r}")
    return values


def sweep(speed_rpm: str | Sequence[float] | None, periods: int | None, on: bool | None) -> list[str]:
    """``--speed-rpm START:STOP:STEP`` (rpm), ``--periods N``, ``--no-impact`` of ``asymgear sweep``."""
    out = []
    if speed_rpm is not None:
        start, stop, step = parse_speeds(speed_rpm)
        out.append(f"dynamics.sweep_speeds_rpm=[{start!r}, {stop!r}, {step!r}]")
    out += [] if periods is None else [f"dynamics.sweep_periods={periods}"]
    return out + impact(on)


def flank(name: str | None, overrides: Sequence[str] = ()) -> list[str]:
    """``--flank F``: ``operating.loaded_flank``; an unknown flank, or an ``overrides`` entry
    ``operating.loaded_flank=...`` that contradicts it, is an InputError."""
    if name is None:
        return []
    from asymgear.ltca.strength import check_flank

    check_flank(name)
    given = [v.strip().strip("\"'") for k, _, v in (o.partition("=") for o in overrides) if k.strip() == "operating.loaded_flank"]
    if any(g != name for g in given):
        raise InputError("strength.flank", f"--flank {name} contradicts --set operating.loaded_flank={given[-1]}")
    return [f'operating.loaded_flank="{name}"']
