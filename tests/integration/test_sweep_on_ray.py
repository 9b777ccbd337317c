"""A sweep on a real Ray instance (2 CPUs, started and stopped here): the same results as on the local
pool, and no result lost when a Ray worker process is killed mid-sweep; Monte Carlo trials on Ray
give the outcomes they give on the local pool."""

from __future__ import annotations

import json
import logging
import threading
import time
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import psutil
import pytest

from gaitlab.distributed import RayExecutor
from gaitlab.executor import LocalExecutor
from gaitlab.sweep.run import run_sweep
from gaitlab.sweep.spec import load_sweep
from tests.gaitlab.sweeps import GRID, LIFTS, write_spec

WORKER_TITLE = "ray::run_variant"

pytestmark = pytest.mark.xdist_group("ray")
"""One Ray test at a time under `pytest -n`: the killer below must only see this test's workers."""
"""The process title of a Ray worker while it runs a sweep's variant."""


@pytest.fixture(scope="module")
def ray_instance() -> Iterator[None]:
    import ray

    ray.init(num_cpus=2, include_dashboard=False, logging_level=logging.WARNING)
    yield
    ray.shutdown()


def test_the_same_sweep_gives_identical_results_locally_and_on_ray(
    ray_instance: None, tmp_path: Path
) -> None:
    sweep = load_sweep(write_spec(tmp_path, GRID))
    local = run_sweep(sweep, tmp_path / "local", LocalExecutor(2))
    on_ray = run_sweep(sweep, tmp_path / "ray", RayExecutor())
    assert (tmp_path / "local" / "results.csv").read_bytes() == (
        tmp_path / "ray" / "results.csv"
    ).read_bytes()
    assert (tmp_path / "local" / "results.parquet").read_bytes() == (
        tmp_path / "ray" / "results.parquet"
    ).read_bytes()
    assert [r["status"] for r in on_ray] == [r["status"] for r in local] == ["pass"] * 6 + ["error"] * 3


def _kill_one_worker(stop: threading.Event, killed: list[int]) -> None:
    """SIGKILL the first Ray worker seen running a variant, at once: a variant takes about 70 ms, so a
    worker that is left to run on may have finished it (and then its variant is not run again)."""
    while not stop.is_set():
        for process in psutil.process_iter(["pid", "cmdline"]):
            if WORKER_TITLE in " ".join(process.info["cmdline"] or ()):
                process.kill()
                killed.append(process.info["pid"])
                return
        time.sleep(0.01)


def test_a_killed_worker_loses_no_result(ray_instance: None, tmp_path: Path) -> None:
    spec = write_spec(tmp_path, LIFTS)
    sweep = load_sweep(spec)
    stop, killed = threading.Event(), []
    killer = threading.Thread(target=_kill_one_worker, args=(stop, killed))
    killer.start()
    try:
        records = run_sweep(sweep, tmp_path / "out", RayExecutor())
    finally:
        stop.set()
        killer.join()
    assert len(killed) == 1, "no Ray worker was seen running a variant"
    lines = (tmp_path / "out" / "journal.jsonl").read_text().splitlines()
    counts = Counter(json.loads(line)["index"] for line in lines)
    assert sorted(counts) == list(range(7)) and set(counts.values()) == {1}  # every variant exactly once
    assert [r["status"] for r in records] == ["pass"] * 7  # the killed worker's variant was run again
    # The killed worker may have finished earlier variants (Ray reuses a worker), so its pid may be among
    # the records; what it was running when killed is in them too, run again by another worker.
    assert not psutil.pid_exists(killed[0])


def test_monte_carlo_trials_on_ray_are_the_local_ones(ray_instance: None, tmp_path: Path) -> None:
    """Four perturbed playbacks of step_forward (the minimal harness of the tests), a task each: the
    same outcomes to the last bit (fell, displacement and heading errors) on Ray as on the local pool."""
    from gaitlab.cli import main
    from gaitlab.robustness import batches, draw_trials, perturbation_set, run_trials
    from tests.gaitlab.sweeps import STEP_FORWARD
    from tests.gaitlab.test_robustness import write_set

    assert main(["export", str(STEP_FORWARD), "--out", str(tmp_path), "--no-progress"]) == 0
    table = (tmp_path / "step_forward.table.npz").read_bytes()
    perturbations = perturbation_set(str(write_set(tmp_path)))
    trials = draw_trials(perturbations, 4, seed=5)
    tasks = batches({"step_forward": ("tulip", table)}, perturbations, trials, chunk=1)
    on_ray = run_trials(RayExecutor(), tasks)
    assert on_ray == run_trials(LocalExecutor(2), tasks)
    assert [r.trial for r in on_ray] == trials
