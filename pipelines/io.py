"""Atomic file output: a reader never sees a half-written file."""

from __future__ import annotations

import io
import json
import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import math

import numpy as np

from asymgear.geometry.errors import InputError

if TYPE_CHECKING:  # matplotlib is imported only where a figure is drawn
    from matplotlib.figure import Figure


def _umask_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` via a temporary file in the same folder and a rename.

    The file gets the usual permissions (0666 less the umask), not mkstemp's 0600.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, _umask_mode())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return target


def atomic_write_text(path: str | Path, text: str) -> Path:
    """UTF-8 text, atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def _non_finite(obj: Any, where: str = "") -> tuple[str, float] | None:
    """(dotted place, value) of the first NaN or infinity in ``obj``, or None."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return where or "value", obj
    items = obj.items() if isinstance(obj, dict) else enumerate(obj) if isinstance(obj, (list, tuple)) else ()
    for key, value in items:
        found = _non_finite(value, f"{where}.{key}" if where else str(key))
        if found:
            return found
    return None


def json_text(obj: Any, name: str = "result") -> str:
    """Pretty JSON of ``obj``; an InputError rather than a NaN or Infinity in the text (a
    non-finite number is a computation pushed outside its range, never a result)."""
    found = _non_finite(obj)
    if found:
        raise InputError(name, f"{found[0]} is {found[1]}: the computation left its finite range; nothing written "
                         "(check the scale of the inputs, e.g. dynamics.displacement_scale_um)")
    return json.dumps(obj, indent=2, sort_keys=True)


def atomic_write_json(path: str | Path, obj: Any) -> Path:
    """Pretty JSON, atomically; never with NaN or Infinity (see :func:`json_text`)."""
    return atomic_write_text(path, json_text(obj, Path(path).name) + "\n")


def npz_bytes(arrays: Mapping[str, np.ndarray]) -> bytes:
    """Arrays as the bytes of an uncompressed ``.npz`` (no pickled objects allowed)."""
    buf = io.BytesIO()
    np.savez(buf, **{k: np.asarray(v) for k, v in arrays.items()})
    return buf.getvalue()


def atomic_write_npz(path: str | Path, arrays: Mapping[str, np.ndarray]) -> Path:
    """An ``.npz`` of ``arrays``, atomically."""
    return atomic_write_bytes(path, npz_bytes(arrays))


def save_figure(path: str | Path, fig: Figure, dpi: float = 110) -> str:
    """Write ``fig`` as PNG at ``dpi`` atomically; its file name."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return atomic_write_bytes(path, buf.getvalue()).name


def read_npz(path_or_bytes: str | Path | bytes) -> dict[str, np.ndarray]:
    """Arrays of an ``.npz`` file or blob, never unpickling anything."""
    src = io.BytesIO(path_or_bytes) if isinstance(path_or_bytes, bytes) else path_or_bytes
    with np.load(src, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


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
