"""How many threads the FE stage's parallel kernels (PARDISO, numba loops) may use.

The CPUs this process may run on (``os.sched_getaffinity``), capped by an explicit
``MKL_NUM_THREADS`` or ``OMP_NUM_THREADS`` in the environment: a Dask worker gets 1 there
(distributed's ``nanny.pre-spawn-environ``), so ``--dask local:N`` runs N one-thread FE
models side by side, while a lone ``asymgear fem`` uses every CPU it has.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from typing import Iterator

import numba

#: Environment variables that cap the thread count, first found wins.
CAPS = ("MKL_NUM_THREADS", "OMP_NUM_THREADS")


def fe_threads() -> int:
    """Threads for one FE solve (>= 1): the available CPUs, capped as the module says."""
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cpus = os.cpu_count() or 1
    for name in CAPS:
        value = os.environ.get(name, "").strip()
        if value.isdigit() and int(value) >= 1:
            return max(1, min(cpus, int(value)))
    return max(1, cpus)


@contextmanager
def numba_threads(threads: int) -> Iterator[None]:
    """numba's parallel loops of this thread use ``threads`` threads (at most numba's pool) inside the block."""
    previous = numba.get_num_threads()
    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    try:
        yield
    finally:
        numba.set_num_threads(previous)
