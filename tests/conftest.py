"""Suite-wide fixtures: no test reads or writes the checkout's default cache."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from importlib.abc import MetaPathFinder
from pathlib import Path

import pytest

#: The repository folders that are packages only inside the ``asymgear`` namespace.
MAPPED = frozenset({"geometry", "fem", "ltca", "dynamics", "pipelines"})


class _OnlyTheNamespace(MetaPathFinder):
    """Refuses ``import pipelines`` and the like: run from the repository root, the folders
    would import a second time under their bare names (a shadowing, duplicate module)."""

    def find_spec(self, fullname: str, path: object = None, target: object = None) -> None:
        if fullname.split(".")[0] in MAPPED:
            raise ModuleNotFoundError(f"No module named {fullname!r} (the package is asymgear.{fullname})", name=fullname)
        return None


sys.meta_path.insert(0, _OnlyTheNamespace())


@pytest.fixture(autouse=True, scope="session")
def _isolated_default_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """Point ``$ASYMGEAR_CACHE`` (the CLI's default ``--cache``) at a session tmp file, so a
    test that passes no ``--cache`` never meets a stale or foreign ``.asymgear/cache.sqlite``."""
    path = tmp_path_factory.mktemp("default_cache") / "cache.sqlite"
    old = os.environ.get("ASYMGEAR_CACHE")
    os.environ["ASYMGEAR_CACHE"] = str(path)
    yield path
    if old is None:
        os.environ.pop("ASYMGEAR_CACHE", None)
    else:
        os.environ["ASYMGEAR_CACHE"] = old
