"""Task functions for the executor tests: importable by every worker (local pool or Ray)."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Job:
    """A task: its value, how long it takes [s], and a folder to leave one file per attempt in."""

    value: int
    seconds: float = 0.0
    attempts: str = ""
    behaviour: str = "ok"
    """ok; die-once (the worker dies on the first attempt); die (on every attempt); raise."""


def _attempt(job: Job) -> int:
    """Record an attempt of `job`; how many there were before it."""
    folder = Path(job.attempts)
    before = len(list(folder.glob(f"{job.value}-*")))
    (folder / f"{job.value}-{before}-{os.getpid()}").touch()
    return before


def run(job: Job) -> tuple[int, int]:
    """(value × 2, the worker's pid), after `seconds`; or dies or raises as `behaviour` says."""
    before = _attempt(job) if job.attempts else 0
    if job.behaviour == "die" or (job.behaviour == "die-once" and before == 0):
        os._exit(1)  # the worker process dies, as when it is killed or runs out of memory
    if job.behaviour == "raise":
        raise ValueError(f"task {job.value} fails by itself")
    time.sleep(job.seconds)
    return job.value * 2, os.getpid()


def node(job: Job) -> str:
    """The id of the Ray node this task ran on."""
    import ray

    time.sleep(job.seconds)
    return str(ray.get_runtime_context().get_node_id())
