"""Ray behind the executor interface (`--executor ray`): the same tasks, on every CPU of a cluster.

A `RayExecutor` connects to a cluster (`auto`: the one `ray start` runs on this machine, or
`$RAY_ADDRESS`; `HOST:PORT`: a head node's GCS address; `local`: a private instance on this machine)
and runs each task as a Ray task of one CPU. Tasks are handed out in a window of twice the cluster's
CPUs, so results stream back as they finish and the object store holds only what is in flight. Ray
retries a task whose worker died (`max_retries`); an exception the task raises itself is not
retried (`retry_exceptions=False`). Ray is imported only here, and only when a `RayExecutor` runs:
`import gaitlab` and the local pool never need it. docs/distributed.md says how to start a cluster.
"""

from __future__ import annotations

import logging
import socket
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

from gaitlab.errors import UsageError
from gaitlab.executor import DEFAULT_RETRIES, WorkerLostError

Task = TypeVar("Task")
Result = TypeVar("Result")

AUTO = "auto"
"""Connect to the cluster `ray start` runs on this machine (or at `$RAY_ADDRESS`)."""
LOCAL = "local"
"""Start a private Ray instance on this machine for this command alone."""
CONNECT_TIMEOUT_S = 5.0
"""How long a HOST:PORT may take to accept a TCP connection before it is called unreachable [s]."""


def _host_port(address: str) -> tuple[str, int]:
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise UsageError(
            f"--address: expected auto, local or HOST:PORT (such as 10.0.0.5:6379), found '{address}'"
        )
    return host.strip("[]"), int(port)


def _check_reachable(address: str) -> None:
    """Refuse an address where nothing accepts a TCP connection, before Ray waits on it at length."""
    host, port = _host_port(address)
    try:
        socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as error:
        raise UsageError(
            f"--address {address}: no Ray head node reachable there ({error.strerror or error}); "
            "start one with `ray start --head --port PORT` (docs/distributed.md)"
        ) from None


def connect(address: str = AUTO, cpus: int | None = None) -> Any:
    """The `ray` module, connected to `address` (see the module docstring); `cpus` sizes a `local`
    instance. A driver that already called `ray.init` keeps its connection."""
    import ray

    if ray.is_initialized():
        return ray
    if address == LOCAL:
        ray.init(num_cpus=cpus, include_dashboard=False, logging_level=logging.WARNING, log_to_driver=False)
        return ray
    if address != AUTO:
        _check_reachable(address)
    try:
        ray.init(address=address, logging_level=logging.WARNING, log_to_driver=False)
    except ConnectionError as error:
        raise UsageError(
            f"--address {address}: no Ray cluster found ({str(error).splitlines()[0]}); start one with "
            "`ray start --head` or use --address local (docs/distributed.md)"
        ) from None
    return ray


@dataclass(frozen=True)
class RayExecutor:
    """Runs every task as a one-CPU Ray task on the cluster at `address` (see `connect`)."""

    address: str = AUTO
    cpus: int | None = None
    """CPUs of a `local` instance (default: all of this machine's)."""
    retries: int = DEFAULT_RETRIES

    def map_unordered(
        self, function: Callable[[Task], Result], tasks: Sequence[Task]
    ) -> Iterator[tuple[int, Result]]:
        if not tasks:
            return
        ray = connect(self.address, self.cpus)
        from ray.exceptions import NodeDiedError, WorkerCrashedError

        remote = ray.remote(num_cpus=1, max_retries=self.retries, retry_exceptions=False)(function)
        window = max(2, 2 * int(ray.cluster_resources().get("CPU", 1)))
        pending: dict[Any, int] = {}
        submitted = 0
        lost: list[int] = []
        detail = ""
        while submitted < len(tasks) or pending:
            while submitted < len(tasks) and len(pending) < window:
                pending[remote.remote(tasks[submitted])] = submitted
                submitted += 1
            (ready,), _ = ray.wait(list(pending), num_returns=1)
            index = pending.pop(ready)
            try:
                result = ray.get(ready)
            except (WorkerCrashedError, NodeDiedError) as error:
                lost.append(index)
                detail = str(error).splitlines()[0]
                continue
            yield index, result
        if lost:
            raise WorkerLostError(sorted(lost), self.retries + 1, detail)
