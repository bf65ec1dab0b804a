"""Peak resident memory of this process, resettable (Linux ``/proc``; elsewhere the
lifetime peak of ``getrusage``), and returning freed heap pages to the system."""

from __future__ import annotations

import ctypes
import resource
import sys
from ctypes.util import find_library
from pathlib import Path

_STATUS = Path("/proc/self/status")
_CLEAR_REFS = Path("/proc/self/clear_refs")


def reset_peak() -> None:
    """Start a new peak-RSS window (writes 5 to ``/proc/self/clear_refs``; no-op elsewhere)."""
    try:
        _CLEAR_REFS.write_text("5")
    except OSError:
        pass


def peak_rss_mb() -> float:
    """Peak resident set size, MB (MiB), since the last :func:`reset_peak` where supported."""
    try:
        for line in _STATUS.read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / 1024.0 / (1024.0 if sys.platform == "darwin" else 1.0)


def release_free_heap() -> None:
    """Give the heap's free pages back to the system (glibc ``malloc_trim``; no-op elsewhere).

    Freed numpy temporaries below glibc's mmap threshold stay in the heap and count in the
    RSS; trimming before a large allocation (the factor) keeps them out of its peak."""
    name = find_library("c")
    if sys.platform.startswith("linux") and name:
        try:
            ctypes.CDLL(name).malloc_trim(0)
        except (OSError, AttributeError):
            pass
