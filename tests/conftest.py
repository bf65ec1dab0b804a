"""Suite-wide fixtures: no test reads or writes the checkout's default cache."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest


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
