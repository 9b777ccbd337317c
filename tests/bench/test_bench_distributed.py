"""Benchmark: throughput of the executors in one run, as ratios. Tasks per second with 1 and 2
workers on the local pool and on Ray (a local instance of as many CPUs), for sweep variants of
step_forward (about 70 ms of CPU each once warm) and for empty tasks, whose rate gives each engine's
per-task overhead. A pass is what one command does: the local pool starts its worker processes for
it (forked, with the compiled functions already loaded); Ray's workers are warmed up first, as on a
running cluster. The configurations are measured in `ROUNDS` interleaved rounds and each rate is the
median, so a change of the machine's load falls on every configuration alike.
Run with `make bench`. On a machine shared with other work (the load averages are printed) the
processes get a fraction of a core, so wall-clock rates and the 1 -> 2 worker speed-ups mostly
measure that share; the CPU time per variant (measured in this process) says what the work costs."""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from gaitlab.distributed import RayExecutor
from gaitlab.executor import Executor, LocalExecutor
from gaitlab.sweep.run import run_variant, tasks_of
from gaitlab.sweep.spec import load_sweep
from tests.gaitlab.sweeps import write_spec
from tests.gaitlab.tasks import Job, run

VARIANTS = 48
EMPTY_TASKS = 400
ROUNDS = 3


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
    samples: dict[tuple[str, int, str], list[float]] = {}

    def measure(engine: str, workers: int, executor: Executor) -> None:
        for kind, function, tasks in (("variants", run_variant, variants), ("empty", run, empty)):
            samples.setdefault((engine, workers, kind), []).append(_rate(executor, function, tasks))  # type: ignore[arg-type]

    load_before = os.getloadavg()
    cpu_started = time.process_time()
    for variant in variants:
        run_variant(variant)
    cpu_per_variant_s = (time.process_time() - cpu_started) / len(variants)
    for _ in range(ROUNDS):
        for workers in (1, 2):
            measure("local", workers, LocalExecutor(workers))  # one worker: in this process, as --jobs 1
        for workers in (1, 2):
            ray.init(num_cpus=workers, include_dashboard=False, logging_level=logging.WARNING)
            try:
                measure("ray", workers, RayExecutor())
            finally:
                ray.shutdown()
    rates = {key: float(np.median(values)) for key, values in samples.items()}
    print(
        f"\nload average (1, 5, 15 min): before {', '.join(f'{x:.1f}' for x in load_before)}, "
        f"after {', '.join(f'{x:.1f}' for x in os.getloadavg())}; "
        f"CPU time per variant in this process: {1000 * cpu_per_variant_s:.0f} ms"
    )
    for (engine, workers, kind), rate in rates.items():
        spread = ", ".join(f"{x:.1f}" for x in samples[(engine, workers, kind)])
        print(f"{engine:5s} {workers} worker(s) {kind:8s}: {rate:8.1f} tasks/s (median of {spread})")

    def ratio(a: tuple[str, int, str], b: tuple[str, int, str]) -> float:
        return rates[a] / rates[b]

    work_s = cpu_per_variant_s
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
        f"{100 * overhead[('ray', 1, 'empty')] / work_s:.1f} % of a variant's CPU time ({1000 * work_s:.0f} ms)"
    )
    assert all(rate > 0 for rate in rates.values())
