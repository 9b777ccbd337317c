"""A two-node Ray cluster on this machine (`ray.cluster_utils.Cluster`: a head and a worker node of one
CPU each), started and stopped here: the tasks of one fan-out run on both nodes, a sweep driven
through its address gives the results it gives on the local pool, and a sweep whose driver is killed
mid-way is finished by `--resume` on the cluster without redoing what was journaled."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from gaitlab.cli import main
from tests.gaitlab.sweeps import (
    GRID,
    LIFTS,
    assert_resumed_without_redoing,
    killed_mid_sweep,
    resumed,
    write_spec,
)
from tests.gaitlab.tasks import Job, node

pytestmark = pytest.mark.xdist_group("ray")
"""Ray tests run one at a time under `pytest -n` (test_sweep_on_ray kills a Ray worker it sees)."""


@pytest.fixture(scope="module")
def cluster() -> Iterator[str]:
    """The GCS address (HOST:PORT) of a two-node cluster; this process is not connected to it."""
    from ray.cluster_utils import Cluster

    nodes = Cluster(initialize_head=True, head_node_args={"num_cpus": 1, "include_dashboard": False})
    nodes.add_node(num_cpus=1)
    nodes.wait_for_nodes()
    yield nodes.address
    nodes.shutdown()


def test_tasks_run_on_both_nodes(cluster: str) -> None:
    import ray

    from gaitlab.distributed import RayExecutor
    from gaitlab.executor import run_all

    try:
        nodes = run_all(RayExecutor(cluster), node, [Job(k, 0.5) for k in range(6)])
        assert len(ray.nodes()) == 2
    finally:
        ray.shutdown()
    assert len(set(nodes)) == 2, f"every task ran on one node: {set(nodes)}"


def test_a_sweep_on_the_cluster_gives_the_local_results(cluster: str, tmp_path: Path) -> None:
    import ray

    spec = write_spec(tmp_path, GRID)
    assert main(["sweep", str(spec), "--out", str(tmp_path / "local"), "--jobs", "2"]) == 0
    try:
        code = main(
            ["sweep", str(spec), "--out", str(tmp_path / "ray"), "--executor", "ray", "--address", cluster]
        )
    finally:
        ray.shutdown()
    assert code == 0
    assert (tmp_path / "local" / "results.csv").read_bytes() == (
        tmp_path / "ray" / "results.csv"
    ).read_bytes()


def test_resume_on_the_cluster_after_killing_the_driver_redoes_nothing(
    cluster: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ray

    spec, out = write_spec(tmp_path, LIFTS), tmp_path / "out"
    on_cluster = ["--executor", "ray", "--address", cluster]
    before = killed_mid_sweep(spec, out, on_cluster)
    assert 2 <= len(before) < 7, f"the driver was killed after {len(before)} of 7 variants"
    try:
        ran = resumed(spec, out, on_cluster, monkeypatch)
    finally:
        ray.shutdown()
    assert_resumed_without_redoing(out, before, 7, ran)
