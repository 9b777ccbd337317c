"""The progress line every fan-out command prints on stderr: done/total, rate and ETA."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

WIDTH = 24
"""Characters of the bar."""


def _clock(seconds: float) -> str:
    seconds = round(seconds)
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


@dataclass
class ProgressBar:
    """One line per finished task: `[####....] 12/200 3.1/s ETA 0:01:02 label`.

    The rate counts what finished since the bar was made (`skipped` tasks, done by an earlier run,
    count towards done/total but not towards the rate)."""

    skipped: int = 0
    started: float = field(default_factory=time.perf_counter)

    def line(self, done: int, total: int, label: str) -> str:
        elapsed = time.perf_counter() - self.started
        ran = done - self.skipped
        rate = ran / elapsed if elapsed > 0 else 0.0
        eta = _clock((total - done) / rate) if rate > 0 else "?"
        filled = round(WIDTH * done / total) if total else WIDTH
        return f"[{'#' * filled}{'.' * (WIDTH - filled)}] {done}/{total} {rate:.2f}/s ETA {eta} {label}"

    def show(self, done: int, total: int, label: str) -> None:
        print(self.line(done, total, label), file=sys.stderr, flush=True)
