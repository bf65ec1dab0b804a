"""Loading a case: read the file, apply ``--set`` overrides, validate against the schema.

The value checks live in :mod:`asymgear.pipelines.config` (which imports nothing of the
project), the keys in :mod:`asymgear.pipelines.schema`; this module joins them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from asymgear.pipelines.config import Case, CaseError, Schema, parse_override, read_toml, validate
from asymgear.pipelines.schema import SCHEMA, cross_check


def with_values(case: Case, section: str, **values: Any) -> Case:
    """``case`` with keys of ``section`` set to ``values`` (file units), validated like the file."""
    data = {**case.raw, section: {**case.raw[section], **values}}
    out = validate(data, SCHEMA, case.path)
    cross_check(out)
    return out


def load_case(path: str | Path, overrides: list[str] | tuple[str, ...] = (), schema: Schema | None = None) -> Case:
    """Read, override (``section.key=value`` strings) and validate a case file."""
    file = str(path)
    data = read_toml(path)
    active = schema if schema is not None else SCHEMA
    for text in overrides:
        section, key, value = parse_override(text)
        if section not in active:
            raise CaseError("--set", section, f"unknown section (known: {', '.join(active)})")
        if key not in active[section]:
            raise CaseError("--set", f"{section}.{key}", "unknown key")
        table = data.setdefault(section, {})
        if not isinstance(table, dict):
            raise CaseError(file, section, "expected a [section] table")
        table[key] = value
    case = validate(data, active, file)
    if schema is None:
        cross_check(case)
    return case
