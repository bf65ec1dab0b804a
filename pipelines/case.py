"""Loading a case: read the file, apply ``--set`` overrides, validate against the schema.

The value checks live in :mod:`asymgear.pipelines.config` (which imports nothing of the
project), the keys in :mod:`asymgear.pipelines.schema`; this module joins them. Every Case it
builds carries :func:`replaced` as its ``_loader``, so ``case.replace(key, value)`` is
validated here, exactly as ``--set`` is.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Iterable, Mapping

from asymgear.pipelines.config import Case, CaseError, Schema, parse_override, read_toml, split_key, thawed, validate
from asymgear.pipelines.schema import SCHEMA, cross_check


def with_values(case: Case, section: str, **values: Any) -> Case:
    """``case`` with keys of ``section`` set to ``values`` (file units), validated like the
    file; the run-folder name is kept."""
    return _rebuilt(case, [(section, key, value) for key, value in values.items()], "with_values")


def build_case(data: dict[str, Any], file: str, assignments: Iterable[tuple[str, str, Any]] = (),
               schema: Schema | None = None, where: str = "--set") -> Case:
    """Validate the parsed case ``data`` (changed in place) with ``assignments`` (section, key,
    value in the key's file unit) set first; an unknown section or key is a CaseError of ``where``."""
    active = schema if schema is not None else SCHEMA
    for section, key, value in assignments:
        if section not in active:
            raise CaseError(where, section, f"unknown section (known: {', '.join(active)})")
        if key not in active[section]:
            raise CaseError(where, f"{section}.{key}", "unknown key")
        table = data.setdefault(section, {})
        if not isinstance(table, dict):
            raise CaseError(file, section, "expected a [section] table")
        table[key] = value
    case = validate(data, active, file)
    if schema is None:
        cross_check(case)
    return dataclasses.replace(case, _loader=replaced)


def load_case(path: str | Path, overrides: list[str] | tuple[str, ...] = (), schema: Schema | None = None) -> Case:
    """Read, override (``section.key=value`` strings) and validate a case file."""
    return build_case(read_toml(path), str(path), [parse_override(text) for text in overrides], schema)


def python_value(value: Any) -> Any:
    """A Python value as a parsed TOML file holds it: a tuple or array as a list, a numpy
    scalar as its Python number (``np.int64(3)`` is an integer, as ``--set k=3`` is)."""
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()
    if isinstance(value, tuple):
        value = list(value)
    return [python_value(v) for v in value] if isinstance(value, list) else value


def assignments(values: Mapping[str, Any], where: str) -> list[tuple[str, str, Any]]:
    """``{"section.key": value}`` -> [(section, key, value)] (see :func:`python_value`)."""
    return [(*split_key(dotted, where), python_value(value)) for dotted, value in values.items()]


def _rebuilt(case: Case, changes: Iterable[tuple[str, str, Any]], where: str) -> Case:
    out = build_case(thawed(case.raw), case.path, changes, where=where)
    return out if out.name == case.name else dataclasses.replace(out, name=case.name)


def replaced(case: Case, values: Mapping[str, Any]) -> Case:
    """``case`` with the dotted keys of ``values`` set (file units), validated as ``--set`` is
    (an unknown key is a CaseError of "replace"); the run-folder name is kept."""
    return _rebuilt(case, assignments(values, "replace"), "replace")


def with_overrides(case: Case, overrides: Iterable[str]) -> Case:
    """``case`` with ``--set`` strings (``section.key=value``) applied, as :func:`load_case`
    applies them to the file; the run-folder name is kept."""
    overrides = list(overrides)
    return case if not overrides else _rebuilt(case, [parse_override(t) for t in overrides], "--set")
