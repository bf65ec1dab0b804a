"""``asymgear`` command line: one subcommand per stage, discovered in ``pipelines.commands``.

``main(argv)`` runs in-process (tests call it directly) and returns the exit code:
0 success, 2 bad input, an infeasible design (a geometric limit) or a non-converged
iteration: one line on stderr ("asymgear: error|infeasible design|did not converge: ..."),
no traceback.
"""

from __future__ import annotations

import os

# Small dense solves (LTCA, dynamics) run many at a time: BLAS threads only contend.
# Set before numpy loads; an explicit setting by the user wins. PARDISO uses MKL's own.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import importlib  # noqa: E402
import pkgutil  # noqa: E402
import sys  # noqa: E402
from typing import Sequence  # noqa: E402

from asymgear import __version__  # noqa: E402
from geometry.errors import GearError  # noqa: E402
from pipelines import commands  # noqa: E402
from pipelines.cache import CacheError  # noqa: E402
from pipelines.config import CaseError  # noqa: E402


def command_names() -> list[str]:
    """Subcommand names: one module of ``pipelines.commands`` each, named like its command."""
    return sorted(
        m.name for m in pkgutil.iter_modules(commands.__path__) if not m.name.startswith("_") and m.name != "common"
    )


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser with the subcommands registered: all, or just ``only`` (fast start-up)."""
    parser = argparse.ArgumentParser(
        prog="asymgear",
        description="Asymmetric helical gear pairs: geometry, FE compliance, LTCA, mesh stiffness, "
        "meshing-in impact and nonlinear dynamics.",
    )
    parser.add_argument("--version", action="version", version=f"asymgear {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in [only] if only else command_names():
        importlib.import_module(f"pipelines.commands.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    first = argv[0] if argv else None
    parser = build_parser(first if first in command_names() else None)
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except CaseError as exc:
        print(f"asymgear: error: {exc}", file=sys.stderr)
    except CacheError as exc:
        print(f"asymgear: error: {getattr(args, 'cache', 'cache')}: {exc}", file=sys.stderr)
    except GearError as exc:
        where = getattr(args, "case", None) or args.command
        print(f"asymgear: {exc.kind}: {where}: {exc}", file=sys.stderr)
    return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
