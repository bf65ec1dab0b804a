"""The one timer every benchmark uses (this machine is noisy: medians, not means)."""

from __future__ import annotations

import statistics
import time
from typing import Callable, TypeVar

T = TypeVar("T")


def median_time(fn: Callable[[], T], repeats: int = 5) -> tuple[float, T]:
    """(median wall seconds of ``repeats`` calls of ``fn``, the last call's result)."""
    times, out = [], None
    for _ in range(max(1, repeats)):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), out  # type: ignore[return-value]


#: Python source that makes ``asymgear`` and its mapped folders (``asymgear.fem`` is ``fem/``)
#: import from the repository tree at ``sys.argv[1]``, whatever is installed: a benchmark's
#: baseline (a ``git archive`` of another ref) runs its own code, not the editable install's.
#: Prepend it to a ``python -c`` program and pass the tree as the first argument.
TREE_IMPORTS = r'''
import sys
from importlib.machinery import PathFinder

class _Tree:
    @staticmethod
    def find_spec(name, path=None, target=None):
        top, _, rest = name.partition(".")
        if top == "asymgear" and rest in ("", "geometry", "fem", "ltca", "dynamics", "pipelines"):
            return PathFinder.find_spec(name, [sys.argv[1]])
        return None

sys.meta_path.insert(0, _Tree)
'''

#: ``python -c TREE_CLI TREE ARGV...`` runs ``asymgear ARGV...`` on TREE's code.
TREE_CLI = TREE_IMPORTS + "import runpy\nsys.argv = [sys.argv[0], *sys.argv[2:]]\nrunpy.run_module('asymgear', run_name='__main__')\n"
