"""Helpers shared by the subcommands: case arguments, run folders, JSON output."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any, Callable

import numpy as np

from pipelines.config import Case, load_case
from pipelines.io import json_text

DEFAULT_RUNS = "runs"
DEFAULT_CACHE = os.path.join(".asymgear", "cache.sqlite")


def add_case_arguments(parser: argparse.ArgumentParser, *, json_flag: bool = True) -> None:
    """CASE, ``--set``, ``--runs``, ``--cache`` and (optionally) ``--json``."""
    parser.add_argument("case", metavar="CASE", help="case file (TOML)")
    parser.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="SECTION.KEY=VALUE",
        help="override a case key (validated like the file); repeatable",
    )
    parser.add_argument("--runs", default=DEFAULT_RUNS, metavar="DIR", help="run folder root (default: runs)")
    parser.add_argument(
        "--cache", default=os.environ.get("ASYMGEAR_CACHE", DEFAULT_CACHE), metavar="PATH",
        help="stiffness database (default: $ASYMGEAR_CACHE or .asymgear/cache.sqlite)",
    )
    if json_flag:
        parser.add_argument("--json", action="store_true", help="print the result as one JSON object")


def load(args: argparse.Namespace) -> Case:
    """The validated case named by ``args.case`` with ``args.overrides`` applied."""
    return load_case(args.case, args.overrides)


def to_jsonable(obj: Any) -> Any:
    """``obj`` with numpy arrays and scalars turned into lists and Python numbers."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    return obj


def emit_json(obj: Any) -> None:
    """Print ``obj`` (numpy values allowed) as JSON on stdout."""
    sys.stdout.write(json_text(to_jsonable(obj)) + "\n")


class StageContext:
    """Where a stage reads and writes: the run folder root and the cache file.

    runs : root of run folders; a stage writes ``<runs>/<case>/<stage>/``
    cache : path of the SQLite stiffness database
    note : called with a line of progress inside a long stage (the FE prints one per body);
        None drops them
    """

    def __init__(self, runs: str | Path = DEFAULT_RUNS, cache: str | Path = DEFAULT_CACHE,
                 note: Callable[[str], None] | None = None) -> None:
        self.runs = Path(runs)
        self.cache = Path(cache)
        self._note = note

    def note(self, line: str) -> None:
        """Hand a progress line of a running stage to the caller's ``note`` (if any)."""
        if self._note is not None:
            self._note(line)

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> "StageContext":
        return cls(args.runs, args.cache)

    def stage_dir(self, case: Case, stage: str) -> Path:
        """``<runs>/<case name>/<stage>/``, created."""
        path = self.runs / case.name / stage
        path.mkdir(parents=True, exist_ok=True)
        return path


def report(args: argparse.Namespace, summary: dict[str, Any], text: Callable[[dict[str, Any]], str]) -> int:
    """Print ``summary`` as JSON (``--json``) or as the lines ``text(summary)``; exit code 0."""
    if args.json:
        emit_json(summary)
    else:
        print(text(summary))
    return 0


def unchanged(json_path: Path, summary: dict[str, Any], *files: Path, ignore: tuple[str, ...] = ("source",)) -> bool:
    """True when ``json_path`` already holds ``summary`` (less the ``ignore`` keys) and every
    file in ``files`` exists: figures drawn from that summary need no redrawing."""
    if not json_path.is_file() or not all(f.is_file() for f in files):
        return False
    try:
        old = json.loads(json_path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    new = to_jsonable(summary)
    return {k: v for k, v in old.items() if k not in ignore} == {k: v for k, v in new.items() if k not in ignore}
