"""``asymgear db list | show KEY | export KEY [-o FILE] | clear``: the stiffness database."""

from __future__ import annotations

import argparse
import json
import math
from datetime import datetime, timezone
from pathlib import Path

from asymgear.pipelines import cache
from asymgear.pipelines.commands import common
from asymgear.pipelines.commands.common import emit_json
from asymgear.pipelines.io import atomic_write_npz


def _size(nbytes: int) -> str:
    """``1234567`` -> ``1.2 MB``."""
    exp = 0 if nbytes < 1000 else min(int(math.log(nbytes, 1000)), 3)
    return f"{nbytes / 1000**exp:.1f} {('B', 'kB', 'MB', 'GB')[exp]}"


def _when(created: float) -> str:
    return datetime.fromtimestamp(created, timezone.utc).strftime("%Y-%m-%d %H:%M:%S")


def _summary(entry: cache.Entry) -> dict:
    return {"key": entry.key, "kind": entry.kind, "created_utc": _when(entry.created), "nbytes": entry.nbytes}


def _list(args: argparse.Namespace) -> int:
    items = [e for e in cache.entries(args.cache) if args.kind in (None, e.kind)]
    if args.json:
        emit_json([_summary(e) for e in items])
        return 0
    if not items:
        print(f"{args.cache}: no entries")
        return 0
    print(f"{'KEY':12}  {'KIND':24}  {'CREATED (UTC)':19}  SIZE")
    for e in items:
        print(f"{e.key[:12]}  {e.kind:24}  {_when(e.created)}  {_size(e.nbytes)}")
    print(f"{len(items)} entries, {_size(sum(e.nbytes for e in items))}")
    return 0


def _show(args: argparse.Namespace) -> int:
    entry = cache.find(args.cache, args.key)
    cache.load(args.cache, entry.key)  # verifies the checksum and that the blob is plain arrays
    info = {**_summary(entry), "checksum": "ok", "arrays": entry.meta.get("arrays", {}), "inputs": entry.inputs}
    if args.json:
        emit_json(info)
        return 0
    for name in ("key", "kind", "created_utc", "nbytes", "checksum"):
        print(f"{name}: {info[name]}")
    print("arrays:")
    for name, a in info["arrays"].items():
        print(f"  {name}: shape {tuple(a['shape'])}, dtype {a['dtype']}")
    print("inputs: " + json.dumps(entry.inputs, indent=2, sort_keys=True))
    return 0


def _export(args: argparse.Namespace) -> int:
    entry = cache.find(args.cache, args.key)
    arrays = cache.load(args.cache, entry.key)
    out = Path(args.output or f"{entry.kind}-{entry.key[:12]}.npz")
    atomic_write_npz(out, arrays)
    print(out)
    return 0


def _clear(args: argparse.Namespace) -> int:
    n = cache.clear(args.cache, args.kind)
    print(f"{args.cache}: deleted {n} entries")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """``db`` with the subcommands list, show, export and clear."""
    parser = subparsers.add_parser("db", help="list, show, export or clear the stiffness database")
    sub = parser.add_subparsers(dest="db_command", metavar="ACTION", required=True)

    def action(name: str, help_text: str, func, key: bool = False, json_flag: bool = False) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=help_text)
        if key:
            p.add_argument("key", metavar="KEY", help="entry key or a unique prefix of it")
        common.add_cache_argument(p)
        if json_flag:
            common.add_json_argument(p)
        p.set_defaults(func=func)
        return p

    listing = action("list", "list the entries", _list, json_flag=True)
    listing.add_argument("--kind", help="list only the entries of this kind")
    action("show", "show one entry's metadata and inputs (checksum verified)", _show, key=True, json_flag=True)
    export = action("export", "write one entry's arrays to an .npz file", _export, key=True)
    export.add_argument("-o", "--output", metavar="FILE", help="output .npz (default: KIND-KEY.npz)")
    clear = action("clear", "delete the entries", _clear)
    clear.add_argument("--kind", help="delete only the entries of this kind")
