"""The executor contract on both engines: results stream back as they finish, a task whose worker
died is retried up to its limit and then reported lost, a task that fails by itself is not retried.
The Ray half runs on a local Ray instance of 2 CPUs started and stopped here."""

from __future__ import annotations

import logging
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from gaitlab.distributed import RayExecutor
from gaitlab.executor import Executor, LocalExecutor, WorkerLostError, run_all
from tests.gaitlab.tasks import Job, run
from tests.paths import REPOSITORY

pytestmark = pytest.mark.xdist_group("ray")
"""Ray tests run one at a time under `pytest -n` (test_sweep_on_ray kills a Ray worker it sees)."""


@pytest.fixture(scope="module")
def ray_instance() -> Iterator[None]:
    import ray

    ray.init(num_cpus=2, include_dashboard=False, logging_level=logging.WARNING)
    yield
    ray.shutdown()


@pytest.fixture(params=["local", "ray"])
def executor(request: pytest.FixtureRequest) -> Executor:
    if request.param == "ray":
        request.getfixturevalue("ray_instance")
        return RayExecutor()
    return LocalExecutor(2)


def _attempts(folder: Path, value: int) -> int:
    return len(list(folder.glob(f"{value}-*")))


def test_results_stream_back_in_the_order_they_finish(executor: Executor) -> None:
    jobs = [Job(0, 1.5), *(Job(k, 0.05) for k in range(1, 6))]
    order = [index for index, _ in executor.map_unordered(run, jobs)]
    assert sorted(order) == list(range(6)) and order[-1] == 0  # the slow first task comes back last
    assert [value for value, _ in run_all(executor, run, jobs)] == [2 * k for k in range(6)]


def test_a_task_whose_worker_dies_is_retried(executor: Executor, tmp_path: Path) -> None:
    jobs = [Job(k, 0.2, str(tmp_path), "die-once" if k == 2 else "ok") for k in range(4)]
    results = run_all(executor, run, jobs)
    assert [value for value, _ in results] == [0, 2, 4, 6]
    assert _attempts(tmp_path, 2) == 2


def test_a_task_whose_worker_always_dies_is_lost_after_its_retries(
    executor: Executor, tmp_path: Path
) -> None:
    # task 0 is still running when task 1's worker dies: a bystander, never charged with the death
    jobs = [Job(k, 1.0 if k == 0 else 0.1, str(tmp_path), "die" if k == 1 else "ok") for k in range(3)]
    seen = []
    with pytest.raises(WorkerLostError) as lost:
        seen.extend(index for index, _ in executor.map_unordered(run, jobs))
    assert lost.value.indices == (1,) and lost.value.attempts == 3
    assert sorted(seen) == [0, 2]  # the others finished before the loss was reported
    # Ray knows whose worker died: 3 attempts. The local pool runs the tasks a worker died under
    # again one at a time, so there the first death may have been shared: 3 alone, 4 in all.
    assert _attempts(tmp_path, 1) in (3, 4)


def test_a_task_that_fails_by_itself_is_not_retried(executor: Executor, tmp_path: Path) -> None:
    jobs = [Job(0, 0.0, str(tmp_path), "raise"), Job(1, 0.0, str(tmp_path))]
    with pytest.raises(ValueError, match="task 0 fails by itself"):
        run_all(executor, run, jobs)
    assert _attempts(tmp_path, 0) == 1


def test_the_local_side_never_imports_ray() -> None:
    """`import gaitlab`, the CLI and a local fan-out run without loading Ray."""
    code = (
        "import sys; import gaitlab, gaitlab.cli, gaitlab.executor, gaitlab.export, gaitlab.sweep.run; "
        "from gaitlab.cli import main; main(['check', 'gaits/tulip/stand.yaml', '--jobs', '2']); "
        "print('ray' in sys.modules)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=REPOSITORY, capture_output=True, text=True, check=True
    )
    assert done.stdout.strip().endswith("False")
