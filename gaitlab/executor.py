"""One way to fan work out, behind a small interface: check, export, report and episodes all use it.

An `Executor` runs a picklable function over a list of tasks and yields each result, with its task's
index, as soon as it is done. `LocalExecutor` runs in this process (jobs ≤ 1) or on a pool of worker
processes; `gaitlab.distributed.RayExecutor` runs on a Ray cluster behind the same interface.
`run_all` collects the results in task order and reports progress as they arrive.

Tasks are small descriptions (file contents and parameters), never models: a worker on another
machine rebuilds what it needs. An exception raised by the function is the task's own failure and
propagates; a worker that dies (killed, out of memory) is not the task's fault: the tasks it was
running are retried up to `retries` times, and those that still find no worker raise `WorkerLostError`
once every other task is done.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing import get_context
from typing import Literal, Protocol, TypeVar

from gaitlab.errors import GaitlabError

Task = TypeVar("Task")
Result = TypeVar("Result")

StartMethod = Literal["fork", "spawn"]
DEFAULT_RETRIES = 2
"""How often a task whose worker died is tried again."""


class WorkerLostError(GaitlabError):
    """Tasks whose worker died on every one of their attempts; `indices` are their task indices."""

    def __init__(self, indices: Sequence[int], attempts: int, detail: str):
        self.indices = tuple(indices)
        self.attempts = attempts
        self.detail = detail
        super().__init__(f"{len(self.indices)} task(s) lost: their worker died {attempts} time(s) ({detail})")

    def __reduce__(self) -> tuple[type[WorkerLostError], tuple[tuple[int, ...], int, str]]:
        return (type(self), (self.indices, self.attempts, self.detail))


class Executor(Protocol):
    """Runs `function(task)` for every task; yields (task index, result) in the order they finish."""

    def map_unordered(
        self, function: Callable[[Task], Result], tasks: Sequence[Task]
    ) -> Iterator[tuple[int, Result]]: ...


@dataclass(frozen=True)
class LocalExecutor:
    """This machine: in this process for `jobs` ≤ 1, else `jobs` worker processes.

    `start_method` "spawn" gives each worker a fresh interpreter: needed where a library fixes its
    state at import (MuJoCo's rendering backend); "fork" starts faster. At most `jobs` tasks are
    handed out at a time, so when a worker dies (the pool breaks) the tasks then running are known;
    they are run again one at a time, where a death is the task's own: a task whose worker dies
    `retries` + 1 times alone is lost, the others go on.
    """

    jobs: int = 1
    start_method: StartMethod = "fork"
    retries: int = DEFAULT_RETRIES

    def map_unordered(
        self, function: Callable[[Task], Result], tasks: Sequence[Task]
    ) -> Iterator[tuple[int, Result]]:
        if self.jobs <= 1 or len(tasks) <= 1:
            for index, task in enumerate(tasks):
                yield index, function(task)
            return
        workers = min(self.jobs, len(tasks))
        todo: deque[int] = deque(range(len(tasks)))
        suspects: deque[int] = deque()
        deaths = [0] * len(tasks)
        lost: list[int] = []
        while todo or suspects:
            alone = bool(suspects)  # a suspect runs by itself: a death then is its own
            queue, width = (suspects, 1) if alone else (todo, workers)
            with ProcessPoolExecutor(max_workers=width, mp_context=get_context(self.start_method)) as pool:
                running: dict[Future[Result], int] = {}
                broken = False
                while (queue or running) and not broken:
                    while queue and len(running) < width:
                        index = queue.popleft()
                        running[pool.submit(function, tasks[index])] = index
                    finished, _ = wait(running, return_when=FIRST_COMPLETED)
                    for future in finished:
                        index = running.pop(future)
                        if not isinstance(future.exception(), BrokenProcessPool):
                            yield index, future.result()
                            continue
                        broken = True
                        if not alone:
                            suspects.append(index)
                            continue
                        deaths[index] += 1
                        (suspects if deaths[index] <= self.retries else lost).append(index)
                suspects.extend(running.values())  # running when a worker died: suspects too
        if lost:
            raise WorkerLostError(sorted(lost), self.retries + 1, "a local worker process died")


Progress = Callable[[int, int, Result], None]
"""Called as each result arrives: (results so far, number of tasks, the result)."""


def run_all(
    executor: Executor,
    function: Callable[[Task], Result],
    tasks: Sequence[Task],
    progress: Progress[Result] | None = None,
) -> list[Result]:
    """Every task's result, in task order; `progress` sees each one as it arrives."""
    results: dict[int, Result] = {}
    for index, result in executor.map_unordered(function, tasks):
        results[index] = result
        if progress is not None:
            progress(len(results), len(tasks), result)
    return [results[index] for index in range(len(tasks))]
