"""What a robot's computer does for a control loop that must keep time: real-time scheduling
(SCHED_FIFO) where the system allows it, memory locked against page faults, the process on its own
CPUs, and Python's cyclic garbage collector kept out of the loop.

`enter_realtime` asks for each and says what it got (`RealtimeSetup.describe`): where the system
refuses (no CAP_SYS_NICE, no rtprio limit, a container without it), the loop runs at normal priority
and the message says so and what to change. `garbage_collection_paused` collects once, freezes every
object alive (`gc.freeze`: never scanned again) and disables the collector for the loop's duration;
reference counting still frees what the loop drops, so only reference cycles wait until the end.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import gc
import os
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

DEFAULT_PRIORITY = 80
"""SCHED_FIFO priority of a control loop (1 lowest … 99 highest; kernel threads that must preempt
it, such as the network's softirq threads, run at 50 under PREEMPT_RT, so a loop that waits for
packets stays above them only where they are not threaded)."""
_MCL_CURRENT, _MCL_FUTURE = 1, 2


@dataclass(frozen=True)
class RealtimeSetup:
    """What `enter_realtime` obtained."""

    scheduler: str
    """"SCHED_FIFO <priority>" or "SCHED_OTHER" (normal)."""
    memory_locked: bool
    cpus: tuple[int, ...]
    """CPUs the process may run on."""
    refusals: tuple[str, ...]
    """What the system refused, and what to change."""

    @property
    def realtime(self) -> bool:
        return self.scheduler.startswith("SCHED_FIFO")

    def describe(self) -> str:
        memory = "memory locked" if self.memory_locked else "memory not locked"
        text = f"{self.scheduler}, {memory}, CPUs {','.join(map(str, self.cpus))}"
        return text + "".join(f"\n  not real-time: {refusal}" for refusal in self.refusals)


def enter_realtime(
    priority: int = DEFAULT_PRIORITY, cpus: Iterable[int] | None = None, lock_memory: bool = True
) -> RealtimeSetup:
    """Put this process under SCHED_FIFO at `priority`, on `cpus` (default: all it has), with its
    memory locked; what the system refuses is reported, not raised."""
    refusals = []
    if cpus is not None:
        try:
            os.sched_setaffinity(0, set(cpus))
        except OSError as error:
            refusals.append(f"CPU affinity {sorted(cpus)} refused ({error.strerror})")
    scheduler = "SCHED_OTHER"
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        scheduler = f"SCHED_FIFO {priority}"
    except (OSError, ValueError) as error:
        refusals.append(
            f"SCHED_FIFO {priority} refused ({getattr(error, 'strerror', None) or error}): the loop runs "
            "at normal priority and other processes can delay it; give it CAP_SYS_NICE or an rtprio "
            "limit (`ulimit -r 99`, /etc/security/limits.conf), or run it as root"
        )
    locked = False
    if lock_memory:
        locked, why = _lock_memory()
        if not locked:
            refusals.append(f"mlockall refused ({why}): page faults can stall the loop")
    return RealtimeSetup(scheduler, locked, tuple(sorted(os.sched_getaffinity(0))), tuple(refusals))


def _lock_memory() -> tuple[bool, str]:
    name = ctypes.util.find_library("c")
    if name is None:
        return False, "no C library found"
    libc = ctypes.CDLL(name, use_errno=True)
    if libc.mlockall(_MCL_CURRENT | _MCL_FUTURE) != 0:
        return False, os.strerror(ctypes.get_errno())
    return True, ""


@contextlib.contextmanager
def garbage_collection_paused() -> Iterator[None]:
    """Collect now, freeze what is alive and keep the cyclic collector off inside; restored after."""
    was_enabled = gc.isenabled()
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        yield
    finally:
        gc.unfreeze()
        if was_enabled:
            gc.enable()
