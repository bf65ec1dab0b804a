"""Stiffness database: one SQLite file of array entries keyed by a hash of their inputs.

An entry is an uncompressed ``.npz`` blob (read back with ``allow_pickle=False``, so a
cache file from elsewhere cannot run code) plus JSON metadata, keyed by
:func:`make_key`: the SHA-256 of the canonical JSON of ``{schema, kind, inputs}``.
Callers put every input that affects an entry into ``inputs`` (and an algorithm version
of their own when their code changes what it computes).

Safety:
- the file is marked with an ``application_id`` and its ``user_version`` is
  :data:`SCHEMA_VERSION`; any other file is refused with :class:`CacheError`;
- WAL journal, every write in one ``BEGIN IMMEDIATE`` transaction, a busy timeout, so
  concurrent writers in several processes wait for each other instead of failing;
- each blob carries its SHA-256, verified on every read: a damaged entry is never
  served, it is recomputed and replaced;
- two processes that miss the same key both compute it; the first stored entry is kept.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import time
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Callable, Literal, Mapping

import numpy as np

from pipelines.io import npz_bytes, read_npz

SCHEMA_VERSION = 1
#: ``PRAGMA application_id`` of an asymgear cache: the bytes "AsGr".
APPLICATION_ID = 0x41734772
#: Seconds a writer waits for another one's lock before giving up.
BUSY_TIMEOUT_S = 60.0

Arrays = dict[str, np.ndarray]
Source = Literal["cache", "computed"]

_TABLE = """
CREATE TABLE IF NOT EXISTS entries (
    key TEXT PRIMARY KEY,
    kind TEXT NOT NULL,
    created REAL NOT NULL,
    inputs TEXT NOT NULL,
    meta TEXT NOT NULL,
    nbytes INTEGER NOT NULL,
    sha256 TEXT NOT NULL,
    blob BLOB NOT NULL
)
"""


class CacheError(ValueError):
    """A cache file that is corrupt, foreign or of another schema version."""


@dataclass(frozen=True)
class Entry:
    """One stored entry, without its arrays.

    key : 64 hex digits
    kind : what it holds, e.g. "fem.compliance"
    created : seconds since the epoch (UTC)
    inputs : the inputs it was keyed by
    meta : JSON metadata (created_utc, arrays: name -> {shape, dtype})
    nbytes : size of the ``.npz`` blob, bytes
    """

    key: str
    kind: str
    created: float
    inputs: dict[str, Any]
    meta: dict[str, Any]
    nbytes: int


def _plain(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer, np.bool_, np.str_)):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cache input of type {type(obj).__name__} is not JSON-serializable")


def canonical_json(obj: Any) -> str:
    """Deterministic JSON: sorted keys, no spaces, shortest round-trip floats, no NaN."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False, default=_plain)


def make_key(kind: str, inputs: Mapping[str, Any]) -> str:
    """SHA-256 hex of the canonical JSON of the schema version, ``kind`` and ``inputs``."""
    text = canonical_json({"schema": SCHEMA_VERSION, "kind": kind, "inputs": dict(inputs)})
    return hashlib.sha256(text.encode()).hexdigest()


def _db_error(exc: sqlite3.Error) -> CacheError:
    text = str(exc)
    if "locked" in text or "busy" in text:
        return CacheError(f"database stayed locked for {BUSY_TIMEOUT_S:g} s by another process")
    if "unable to open" in text or "readonly" in text:
        return CacheError(f"cannot open or write the file ({text}); check its folder's permissions or choose another --cache")
    return CacheError(f"not a readable SQLite database ({text}); delete it or choose another --cache")


_HEADER = (
    "SELECT a.application_id, v.user_version, (SELECT count(*) FROM sqlite_master), "
    "(SELECT count(*) FROM sqlite_master WHERE type IN ('trigger', 'view')) "
    "FROM pragma_application_id a, pragma_user_version v"
)


def _check_header(conn: sqlite3.Connection) -> bool:
    """True when the file is an asymgear cache of this schema, False when it is empty.

    One statement, so one consistent snapshot while another process initializes the file.
    """
    app, version, objects, active = conn.execute(_HEADER).fetchone()
    if app == 0 and version == 0 and objects == 0:
        return False
    if app != APPLICATION_ID:
        raise CacheError("an SQLite database of another application, not an asymgear cache")
    if active:
        raise CacheError("holds triggers or views that asymgear never writes; refused")
    if version != SCHEMA_VERSION:
        raise CacheError(
            f"cache schema version {version}, this asymgear reads version {SCHEMA_VERSION}; "
            "delete the file or choose another --cache"
        )
    return True


def _initialize(conn: sqlite3.Connection) -> None:
    """Create the table and mark the file, unless another process just did."""
    conn.execute("BEGIN IMMEDIATE")
    if not _check_header(conn):
        conn.execute(_TABLE)
        conn.execute(f"PRAGMA application_id={APPLICATION_ID}")
        conn.execute(f"PRAGMA user_version={SCHEMA_VERSION}")
    conn.execute("COMMIT")


def _enable_wal(conn: sqlite3.Connection) -> None:
    """Switch a new file to WAL; two processes switching at once get SQLITE_BUSY without waiting."""
    deadline = time.monotonic() + BUSY_TIMEOUT_S
    while True:
        try:
            if conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal":
                return
            conn.execute("PRAGMA journal_mode=WAL")
        except sqlite3.OperationalError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.01)


class _Database:
    """An open, checked cache file (context manager; SQLite errors become CacheError).

    A missing or empty file becomes a new cache; callers that only read check existence first.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if self.path.is_dir():
            raise CacheError("is a folder, not a cache file")
        self.conn: sqlite3.Connection | None = None

    def __enter__(self) -> sqlite3.Connection:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise CacheError(f"cannot create its folder ({exc.strerror})") from None
        try:
            self.conn = sqlite3.connect(self.path, timeout=BUSY_TIMEOUT_S, isolation_level=None)
            if not _check_header(self.conn):
                _initialize(self.conn)
            _enable_wal(self.conn)
            self.conn.execute("PRAGMA synchronous=NORMAL")
        except (sqlite3.Error, CacheError) as exc:
            self.__exit__(None, None, None)
            if isinstance(exc, CacheError):
                raise
            raise _db_error(exc) from None
        return self.conn

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        if self.conn is not None:
            self.conn.close()
            self.conn = None
        if isinstance(exc, sqlite3.Error):
            raise _db_error(exc) from None


def _decode(key: str, blob: bytes, sha256: str) -> Arrays | None:
    """The arrays of a blob, or None when its checksum fails."""
    if hashlib.sha256(blob).hexdigest() != sha256:
        return None
    try:
        return read_npz(blob)
    except Exception as exc:  # an intact blob that is no plain .npz (pickled objects, another format)
        raise CacheError(f"entry {key[:12]} is not a plain .npz of arrays; refused ({exc})") from None


def _check_arrays(kind: str, arrays: Mapping[str, Any]) -> Arrays:
    out = {}
    for name, value in arrays.items():
        a = np.asarray(value)
        if a.dtype.hasobject:
            raise TypeError(f"{kind}: array {name!r} has dtype object; the cache stores plain arrays only")
        out[str(name)] = a
    return out


def _insert(conn: sqlite3.Connection, row: tuple, replace: bool) -> None:
    verb = "INSERT OR REPLACE" if replace else "INSERT OR IGNORE"
    conn.execute(f"{verb} INTO entries (key, kind, created, inputs, meta, nbytes, sha256, blob) VALUES (?,?,?,?,?,?,?,?)", row)


def _store(conn: sqlite3.Connection, key: str, kind: str, inputs_json: str, arrays: Arrays, replace: bool) -> None:
    blob = npz_bytes(arrays)
    now = time.time()
    meta = {
        "created_utc": datetime.fromtimestamp(now, timezone.utc).isoformat(timespec="seconds"),
        "kind": kind,
        "schema": SCHEMA_VERSION,
        "arrays": {n: {"shape": list(a.shape), "dtype": a.dtype.str} for n, a in arrays.items()},
    }
    row = (key, kind, now, inputs_json, canonical_json(meta), len(blob), hashlib.sha256(blob).hexdigest(), blob)
    conn.execute("BEGIN IMMEDIATE")
    try:
        _insert(conn, row, replace)
        conn.execute("COMMIT")
    except BaseException:
        if conn.in_transaction:
            conn.execute("ROLLBACK")
        raise


def fetch(path: str | Path, kind: str, inputs: Mapping[str, Any], compute: Callable[[], Mapping[str, Any]]) -> tuple[Arrays, Source]:
    """Arrays for ``(kind, inputs)`` from the database at ``path``, or ``compute()`` them and store.

    path : the SQLite file, created (with its folder) when missing
    kind : what the entry holds, e.g. "fem.compliance"
    inputs : JSON-serializable mapping of every input that affects the result
    compute : returns a mapping of name -> array (numeric or str dtypes, no objects)
    returns : (arrays, "cache" | "computed")
    raises : CacheError for a corrupt, foreign or other-schema file
    """
    inputs_json = canonical_json(dict(inputs))
    key = make_key(kind, inputs)
    with _Database(path) as conn:
        row = conn.execute("SELECT blob, sha256 FROM entries WHERE key=?", (key,)).fetchone()
    damaged = False
    if row is not None:
        arrays = _decode(key, bytes(row[0]), row[1])
        if arrays is not None:
            return arrays, "cache"
        damaged = True
    arrays = _check_arrays(kind, compute())
    with _Database(path) as conn:
        _store(conn, key, kind, inputs_json, arrays, replace=damaged)
    return arrays, "computed"


def store(path: str | Path, kind: str, inputs: Mapping[str, Any], arrays: Mapping[str, Any]) -> None:
    """Store ``arrays`` under ``(kind, inputs)`` unless an entry is there already (an entry
    computed beside another one, e.g. the second flank of one FE solve)."""
    with _Database(path) as conn:
        _store(conn, make_key(kind, inputs), kind, canonical_json(dict(inputs)), _check_arrays(kind, arrays), replace=False)


def _entry(row: tuple) -> Entry:
    key, kind, created, inputs, meta, nbytes = row
    return Entry(key, kind, created, json.loads(inputs), json.loads(meta), nbytes)


_COLUMNS = "key, kind, created, inputs, meta, nbytes"


def entries(path: str | Path) -> list[Entry]:
    """Every entry, oldest first; [] when the file does not exist."""
    if not Path(path).exists():
        return []
    with _Database(path) as conn:
        return [_entry(r) for r in conn.execute(f"SELECT {_COLUMNS} FROM entries ORDER BY created, key")]


def find(path: str | Path, prefix: str) -> Entry:
    """The one entry whose key starts with ``prefix`` (hex digits)."""
    text = prefix.strip().lower()
    if not text or any(c not in "0123456789abcdef" for c in text):
        raise CacheError(f"key {prefix!r}: expected hex digits")
    if not Path(path).exists():
        raise CacheError(f"key {prefix}: no cache file")
    with _Database(path) as conn:
        rows = conn.execute(f"SELECT {_COLUMNS} FROM entries WHERE key >= ? AND key < ? LIMIT 2", (text, text + "g")).fetchall()
    if not rows:
        raise CacheError(f"key {prefix}: no such entry")
    if len(rows) > 1:
        raise CacheError(f"key {prefix}: ambiguous, give more digits")
    return _entry(rows[0])


def load(path: str | Path, key: str) -> Arrays:
    """The arrays of the entry ``key`` (full key), checksum verified."""
    if not Path(path).exists():
        raise CacheError(f"key {key[:12]}: no cache file")
    with _Database(path) as conn:
        row = conn.execute("SELECT blob, sha256 FROM entries WHERE key=?", (key,)).fetchone()
    if row is None:
        raise CacheError(f"key {key[:12]}: no such entry")
    arrays = _decode(key, bytes(row[0]), row[1])
    if arrays is None:
        raise CacheError(f"entry {key[:12]} is damaged (checksum mismatch); it will be recomputed on next use")
    return arrays


def clear(path: str | Path, kind: str | None = None) -> int:
    """Delete every entry (or those of ``kind``); returns how many were deleted."""
    if not Path(path).exists():
        return 0
    with _Database(path) as conn:
        where, args = ("WHERE kind=?", (kind,)) if kind else ("", ())
        n = conn.execute(f"DELETE FROM entries {where}", args).rowcount
        conn.execute("VACUUM")
    return n
