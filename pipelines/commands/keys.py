"""``asymgear keys``: every case-file key with its unit, default and meaning."""

from __future__ import annotations

import argparse

from pipelines.config import Field, Table
from pipelines.schema import SCHEMA


def _default(spec: Field) -> str:
    return "required" if spec.required else repr(spec.default).replace("'", '"')


def markdown_table() -> str:
    """The schema as a Markdown table (README's case-file reference is this text)."""
    lines = ["| key | default | meaning |", "| --- | --- | --- |"]
    for section, fields in SCHEMA.items():
        if isinstance(fields, Table):
            lines.append(f"| `[{section}]` | none | {fields.doc} |")
            continue
        for key, spec in fields.items():
            lines.append(f"| `{section}.{key}` | {_default(spec)} | {spec.doc} |")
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
            print(f"  {key:<40} {_default(spec):<14} {spec.doc}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("keys", help="list every case-file key, its default and meaning")
    p.add_argument("--markdown", action="store_true", help="print a Markdown table")
    p.set_defaults(func=_run)
