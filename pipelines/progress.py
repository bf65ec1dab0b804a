"""Progress of a batch of cases (pipeline, study) on stderr.

On a terminal: a tqdm bar counting finished cases, with the elapsed time and the ETA of the
remaining cases (tqdm's rate over the cases so far), and the case and stage running now.
Elsewhere (a log file, ``make pipeline > log``): one line per finished case, with its own
time, the elapsed total and the ETA, so a long cold run is never silent.
"""

from __future__ import annotations

import sys
import time
from typing import Sequence, TextIO

from tqdm import tqdm


def _clock(seconds: float) -> str:
    m, s = divmod(int(round(seconds)), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class CaseProgress:
    """Callable ``(case name, stage name)`` for :func:`pipelines.orchestrate.run_cases`.

    Serial runs call it after each stage: a case is finished after its last stage, or when
    the next case starts (it failed early). Cluster runs call it once per finished case with
    stage ``""``. Call :meth:`close` at the end.
    """

    def __init__(self, total: int, stages: Sequence[str], stream: TextIO = sys.stderr) -> None:
        self.total, self.stages, self.stream = total, tuple(stages), stream
        self.tty = bool(getattr(stream, "isatty", lambda: False)())
        self.done = 0
        self.start = time.perf_counter()
        self._case: str | None = None
        self._case_start = self.start
        self._bar = tqdm(total=total, unit="case", file=stream, dynamic_ncols=True) if self.tty else None

    def __call__(self, case: str, stage: str) -> None:
        if self._case is not None and case != self._case:
            self._finish(self._case)
        if stage == "" or (self.stages and stage == self.stages[-1]):
            self._case = case
            self._finish(case)
            return
        self._case = case
        if self._bar is not None:
            self._bar.set_postfix_str(f"{case} {stage} done")

    def _finish(self, case: str) -> None:
        now = time.perf_counter()
        self.done += 1
        if self._bar is not None:
            self._bar.set_postfix_str(case)
            self._bar.update()
        else:
            elapsed = now - self.start
            eta = elapsed / self.done * (self.total - self.done)
            self.stream.write(f"[{self.done}/{self.total}] {case}: {now - self._case_start:.1f} s; "
                              f"elapsed {_clock(elapsed)}, ETA {_clock(eta)}\n")
            self.stream.flush()
        self._case, self._case_start = None, now

    def close(self) -> None:
        """Count a case still open (a serial run whose last case failed early) and end the bar."""
        if self._case is not None:
            self._finish(self._case)
        if self._bar is not None:
            self._bar.close()
