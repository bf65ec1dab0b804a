"""Stiffness database (SQLite). INTERFACE STUB: issue 5 implements the storage.

Entries are arrays only (an ``.npz`` blob, read with ``allow_pickle=False``) keyed by
``make_key(kind, inputs)``: a hash of every input that affects the entry plus
:data:`SCHEMA_VERSION`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Literal, Mapping

import numpy as np

SCHEMA_VERSION = 1

Arrays = dict[str, np.ndarray]
Source = Literal["cache", "computed"]


class CacheError(ValueError):
    """A cache file that is corrupt, foreign or of another schema version."""


def fetch(path: str | Path, kind: str, inputs: Mapping[str, Any], compute: Callable[[], Arrays]) -> tuple[Arrays, Source]:
    """Arrays for ``(kind, inputs)`` from the database at ``path``, or ``compute()`` them and store.

    inputs : JSON-serializable mapping of every input that affects the result
    returns : (arrays, "cache" | "computed")
    """
    return compute(), "computed"
