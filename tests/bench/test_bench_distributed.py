"""Benchmark: throughput of the executors in one run, as ratios. Tasks per second with 1 and 2
workers on the local pool and on Ray (a local instance of as many CPUs), for sweep variants of
step_forward (about 0.1 s of work each once warm) and for empty tasks, whose rate gives each engine's per-task
overhead. Each engine is warmed up first (Ray's workers load the compiled CasADi functions once).
Run with `make bench`; absolute figures vary with the load of the machine, the ratios less, but on a
machine shared with other work (the load average is printed) the Ray / local ratios also measure the
scheduler: with autogroup scheduling (`/proc/sys/kernel/sched_autogroup_enabled`) every Ray worker is
a session of its own with its own share of the CPUs, while the local pool's workers share the
driver's, so under load Ray gets more CPU time than the local pool for the same work. Only figures
of an idle machine compare the engines."""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from gaitlab.distributed import RayExecutor
from gaitlab.executor import Executor, LocalExecutor
from gaitlab.sweep.run import run_variant, tasks_of
from gaitlab.sweep.spec import load_sweep
from tests.gaitlab.sweeps import write_spec
from tests.gaitlab.tasks import Job, run

VARIANTS = 48
EMPTY_TASKS = 400


def _rate(executor: Executor, function: Callable[[object], object], tasks: Sequence[object]) -> float:
    """Tasks per second of one pass over `tasks` (after a warm-up pass)."""
    for _ in executor.map_unordered(function, tasks[: max(2, len(tasks) // 4)]):
        pass
    started = time.perf_counter()
    count = sum(1 for _ in executor.map_unordered(function, tasks))
    return count / (time.perf_counter() - started)


def test_throughput_local_pool_against_ray(tmp_path: Path) -> None:
    import ray

    step = 0.03 / (VARIANTS - 1)
    spec = write_spec(
        tmp_path, f"  walk.lift_height_m: {{range: {{start: 0.02, stop: 0.05, step: {step}}}}}\n"
    )
    variants = tasks_of(load_sweep(spec))
    assert len(variants) == VARIANTS
    empty = [Job(k) for k in range(EMPTY_TASKS)]
    rates: dict[tuple[str, int, str], float] = {}
    for workers in (1, 2):
        local = LocalExecutor(workers)  # one worker: in this process, as --jobs 1 runs
        rates[("local", workers, "variants")] = _rate(local, run_variant, variants)  # type: ignore[arg-type]
        rates[("local", workers, "empty")] = _rate(local, run, empty)  # type: ignore[arg-type]
    for workers in (1, 2):
        ray.init(num_cpus=workers, include_dashboard=False, logging_level=logging.WARNING)
        try:
            rates[("ray", workers, "variants")] = _rate(RayExecutor(), run_variant, variants)  # type: ignore[arg-type]
            rates[("ray", workers, "empty")] = _rate(RayExecutor(), run, empty)  # type: ignore[arg-type]
        finally:
            ray.shutdown()
    print(f"\nload average (1, 5, 15 min) at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    for (engine, workers, kind), rate in rates.items():
        print(f"{engine:5s} {workers} worker(s) {kind:8s}: {rate:8.1f} tasks/s")

    def ratio(a: tuple[str, int, str], b: tuple[str, int, str]) -> float:
        return rates[a] / rates[b]

    work_s = 1 / rates[("local", 1, "variants")]
    overhead = {key: key[1] / rate for key, rate in rates.items() if key[2] == "empty"}
    """Per-task cost of an empty task [s of a worker]: workers / rate."""
    print(
        f"speed-up 1 -> 2 workers on variants: local {ratio(('local', 2, 'variants'), ('local', 1, 'variants')):.2f}x, "
        f"Ray {ratio(('ray', 2, 'variants'), ('ray', 1, 'variants')):.2f}x\n"
        f"Ray / local throughput on variants: 1 worker {ratio(('ray', 1, 'variants'), ('local', 1, 'variants')):.2f}, "
        f"2 workers {ratio(('ray', 2, 'variants'), ('local', 2, 'variants')):.2f}\n"
        f"per-task overhead (empty tasks, worker time): Ray {1000 * overhead[('ray', 1, 'empty')]:.2f} ms (1 CPU), "
        f"{1000 * overhead[('ray', 2, 'empty')]:.2f} ms (2 CPUs); local pool of 2 {1000 * overhead[('local', 2, 'empty')]:.2f} ms "
        f"(Ray {overhead[('ray', 2, 'empty')] / overhead[('local', 2, 'empty')]:.1f}x); Ray's is "
        f"{100 * overhead[('ray', 1, 'empty')] / work_s:.1f} % of a variant ({1000 * work_s:.0f} ms)"
    )
    assert all(rate > 0 for rate in rates.values())
