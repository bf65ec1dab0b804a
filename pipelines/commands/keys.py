"""``asymgear keys``: every case-file key with its unit, default, allowed range and meaning."""

from __future__ import annotations

import argparse

from asymgear.pipelines.config import Field, Table
from asymgear.pipelines.schema import SCHEMA, module_limit_text


def _default(spec: Field) -> str:
    return "required" if spec.required else repr(spec.default).replace("'", '"')


def allowed(section: str, key: str) -> str:
    """The range a key allows, in its own unit (and relative to the module where bounded so)."""
    spec = SCHEMA[section][key]
    relative = module_limit_text(f"{section}.{key}")
    return spec.range_text() + (f"; {relative}" if relative else "")


def markdown_table() -> str:
    """The schema as a Markdown table (README's case-file reference is this text)."""
    lines = ["| key | default | allowed | meaning |", "| --- | --- | --- | --- |"]
    for section, fields in SCHEMA.items():
        if isinstance(fields, Table):
            lines.append(f"| `[{section}]` | none | a table, see its doc | {fields.doc} |")
            continue
        for key, spec in fields.items():
            lines.append(f"| `{section}.{key}` | {_default(spec)} | {allowed(section, key).replace('|', chr(92) + '|')} | {spec.doc} |")
    return "\n".join(lines)


def _run(args: argparse.Namespace) -> int:
    if args.markdown:
        print(markdown_table())
        return 0
    for section, fields in SCHEMA.items():
        print(f"[{section}]")
        if isinstance(fields, Table):
            print(f"  {fields.doc}")
            continue
        for key, spec in fields.items():
            print(f"  {key:<38} {_default(spec):<16} {allowed(section, key):<40} {spec.doc}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("keys", help="list every case-file key, its default, allowed range and meaning")
    p.add_argument("--markdown", action="store_true", help="print a Markdown table")
    p.set_defaults(func=_run)
