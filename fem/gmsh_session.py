"""gmsh's global state wrapped in a context manager: one model, always finalized."""

from __future__ import annotations

from contextlib import contextmanager
from typing import Iterator

import gmsh


@contextmanager
def gmsh_session(name: str = "asymgear", threads: int = 1) -> Iterator[None]:
    """Initialize gmsh quietly with an empty model ``name``; finalize on exit (also on error).

    threads : gmsh's ``General.NumThreads``
    """
    if gmsh.isInitialized():
        raise RuntimeError("gmsh is already initialized: nested sessions are not supported")
    gmsh.initialize(readConfigFiles=False, interruptible=False)  # no SIGINT handler: runs off the main thread (a Dask worker)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.Verbosity", 1)
        gmsh.option.setNumber("General.NumThreads", threads)
        gmsh.model.add(name)
        yield
    finally:
        gmsh.finalize()
