"""`gaitlab sweep` on the local pool: the variants, the journal, the results table, resume after a
killed driver, and bad input refused with nothing left under --out."""

from __future__ import annotations

import csv
import json
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

import pyarrow.parquet as pq
import pytest

from gaitlab.cli import main
from gaitlab.executor import LocalExecutor, WorkerLostError
from gaitlab.sweep.journal import Journal
from gaitlab.sweep.run import run_sweep
from gaitlab.sweep.spec import MAX_VALUES, MAX_VARIANTS, load_sweep
from runtime.errors import InputError
from tests.gaitlab.sweeps import (
    GRID,
    LIFTS,
    STEP_FORWARD,
    assert_resumed_without_redoing,
    killed_mid_sweep,
    write_spec,
)

T = TypeVar("T")
R = TypeVar("R")


def test_variants_are_the_product_of_the_values_first_varying_slowest(tmp_path: Path) -> None:
    spec = write_spec(
        tmp_path,
        GRID
        + "  walk.com_height_m: {random: {distribution: uniform, low: 0.60, high: 0.63, count: 2, seed: 4}}\n",
    )
    sweep = load_sweep(spec)
    assert sweep.names == ("walk.step_length_m", "walk.lift_height_m", "walk.com_height_m")
    assert len(sweep.variants) == 3 * 3 * 2
    assert [v[:2] for v in sweep.variants[:6:2]] == [(0.06, 0.02), (0.06, 0.04), (0.06, 0.06)]
    heights = {v[2] for v in sweep.variants}
    assert len(heights) == 2 and all(0.60 <= h <= 0.63 for h in heights)
    assert load_sweep(spec).variants == sweep.variants  # the seed makes the draws reproducible
    text = sweep.variant_text(5)
    assert (
        "step_length_m: 0.06" in text and "lift_height_m: 0.06" in text and "name: step_forward-00005" in text
    )


def test_a_sweep_records_every_variant_once_and_writes_the_table(tmp_path: Path) -> None:
    sweep = load_sweep(write_spec(tmp_path, GRID))
    out = tmp_path / "out"
    records = run_sweep(sweep, out, LocalExecutor(2))
    lines = (out / "journal.jsonl").read_text().splitlines()
    assert sorted(json.loads(line)["index"] for line in lines) == list(range(9))
    assert [r["status"] for r in records] == ["pass"] * 6 + ["error"] * 3
    assert "leg would have to be" in records[8]["error"]
    passing = records[0]
    assert passing["distance_m"] == pytest.approx(0.06) and passing["speed_m_s"] == pytest.approx(0.06 / 8.5)
    assert passing["checks"]["static_margin"] == pytest.approx(passing["static_margin_m"])
    with (out / "results.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    parquet = pq.read_table(out / "results.parquet").to_pydict()
    assert [row["variant"] for row in rows] == parquet["variant"] == [r["variant"] for r in records]
    assert parquet["walk.lift_height_m"][:3] == [0.02, 0.04, 0.06]
    assert parquet["passed"] == [True] * 6 + [False] * 3
    assert "check.static_margin" in parquet and "peak_torque_ratio" in parquet
    assert (out / "index.html").is_file() and (out / "figures" / "passing_region.png").is_file()
    assert len(list((out / "variants").glob("*.yaml"))) == 9


def test_a_torn_last_line_is_cut_and_a_record_is_written_once(tmp_path: Path) -> None:
    path = tmp_path / "journal.jsonl"
    path.write_bytes(b'{"index": 0, "status": "pass"}\n{"index": 1, "sta')
    journal = Journal(path)
    assert list(journal.records) == [0]
    assert journal.append({"index": 1, "status": "fail"}) and not journal.append(
        {"index": 1, "status": "pass"}
    )
    assert [json.loads(line)["index"] for line in path.read_text().splitlines()] == [0, 1]


def test_resume_after_killing_the_driver_redoes_nothing(tmp_path: Path) -> None:
    spec, out = write_spec(tmp_path, LIFTS), tmp_path / "out"
    before = killed_mid_sweep(spec, out, ["--jobs", "1"])
    assert 2 <= len(before) < 7, f"the driver was killed after {len(before)} of 7 variants"
    assert not (out / "results.csv").exists()
    assert main(["sweep", str(spec), "--out", str(out), "--resume"]) == 0
    assert_resumed_without_redoing(out, before, 7)


def _refused(tmp_path: Path, capsys: pytest.CaptureFixture[str], variables: str, extra: str = "") -> str:
    out = tmp_path / "out"
    code = main(["sweep", str(write_spec(tmp_path, variables, extra)), "--out", str(out)])
    assert code == 2
    assert not out.exists(), "bad input left files under --out"
    return capsys.readouterr().err


@pytest.mark.parametrize(
    ("variables", "expected"),
    [
        ("  walk.step_lenght_m: {values: [0.1]}\n", "sweep.yaml:4:3: variables.walk.step_lenght_m: "),
        ("  walk.step_lenght_m: {values: [0.1]}\n", "did you mean 'step_length_m'?"),
        ("  kick.reach_m: {values: [0.1]}\n", "variables are `walk.<variable>` paths"),
        (
            "  walk.com_height_m: {random: {distribution: gauss, mean: 0.6, std: 0.01, count: 3, seed: 1}}\n",
            "variables.walk.com_height_m.random.distribution: Input should be 'uniform', 'loguniform' or 'normal'",
        ),
        (
            "  walk.lift_height_m: {range: {start: 0.05, stop: 0.02, step: 0.01}}\n",
            "variables.walk.lift_height_m.range: empty range: stop 0.02 is below start 0.05",
        ),
        (
            f"  walk.lift_height_m: {{random: {{distribution: uniform, low: 0.02, high: 0.05, count: {MAX_VALUES + 1}, seed: 1}}}}\n",
            f"variables.walk.lift_height_m.random.count: Input should be less than or equal to {MAX_VALUES}",
        ),
        (
            "  walk.lift_height_m: {values: [0.02, 0.5]}\n",
            "variables.walk.lift_height_m: the value 0.5 is refused by step_forward.yaml: Input should be less than or equal to 0.3",
        ),
        ("  walk.steps: {values: [2, 2.5]}\n", "variables.walk.steps: the value 2.5 is refused"),
    ],
)
def test_bad_specs_exit_2_naming_the_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], variables: str, expected: str
) -> None:
    assert expected in _refused(tmp_path, capsys, variables)


def test_too_many_variants_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    step = 0.3 / 999
    variables = "".join(
        f"  {name}: {{range: {{start: 0.01, stop: 0.3, step: {step}}}}}\n"
        for name in ("walk.lift_height_m", "walk.step_length_m")
    )
    err = _refused(tmp_path, capsys, variables)
    assert f"variables.walk.step_length_m: the sweep would have more than {MAX_VARIANTS} variants" in err


def test_an_unreachable_ray_address_exits_2_naming_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    spec = write_spec(tmp_path, GRID)
    code = main(["sweep", str(spec), "--out", str(out), "--executor", "ray", "--address", "127.0.0.1:9"])
    assert code == 2
    assert "--address 127.0.0.1:9: no Ray head node reachable there" in capsys.readouterr().err
    assert not out.exists()


def test_an_out_folder_with_a_sweep_needs_resume(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = write_spec(tmp_path, "  walk.lift_height_m: {values: [0.03]}\n")
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out)]) == 0
    assert main(["sweep", str(spec), "--out", str(out)]) == 2
    assert "already holds a sweep; pass --resume" in capsys.readouterr().err
    spec.write_text(spec.read_text().replace("0.03", "0.04"))
    assert main(["sweep", str(spec), "--out", str(out), "--resume"]) == 2
    assert "holds another sweep" in capsys.readouterr().err


def test_robustness_where_asked(tmp_path: Path) -> None:
    """Passing variants get their Monte Carlo survival (the minimal harness of the tests); the table
    carries its rate and 95 % interval."""
    from tests.gaitlab.test_robustness import write_set

    write_set(tmp_path)
    extra = "robustness: {perturbations: perturbations.yaml, trials: 2, seed: 5}\n"
    spec = write_spec(tmp_path, "  walk.step_length_m: {values: [0.06, 0.30]}\n", extra)
    records = run_sweep(load_sweep(spec), tmp_path / "out", LocalExecutor(1))
    robust = records[0]["robustness"]
    assert robust["trials"] == 2 and 0 <= robust["survived"] <= 2
    assert robust["low"] <= robust["rate"] <= robust["high"]
    assert "robustness" not in records[1]  # refused: nothing to perturb
    table = pq.read_table(tmp_path / "out" / "results.parquet").to_pydict()
    assert table["robustness_rate"] == [robust["rate"], None]


def test_a_dynamic_gait_sweeps_its_timing_and_planning_settings(tmp_path: Path) -> None:
    """Variants of the dynamic step_forward over the step period and the CoM bounce: each variant's file
    carries its values and is checked as a dynamic gait; `dynamic.*` is refused for a static base."""
    base = STEP_FORWARD.with_name("step_forward_dynamic.yaml")
    spec = tmp_path / "dynamic.yaml"
    spec.write_text(
        f"base: {base}\ntables: none\nvariables:\n"
        "  walk.step_period_s: {values: [0.4, 0.5]}\n"
        "  dynamic.com_bounce_m: {values: [0.0, 0.01]}\n"
    )
    sweep = load_sweep(spec)
    records = run_sweep(sweep, tmp_path / "out", LocalExecutor(2))
    assert [r["status"] for r in records] == ["pass"] * 4, [r.get("error") for r in records]
    # initial 0.4 s + two swings of (1 − 0.06) period + one transfer of 0.06 period + final 0.4 s
    expected = [0.8 + 2 * 0.94 * period + 0.06 * period for period in (0.4, 0.4, 0.5, 0.5)]
    assert [r["duration_s"] for r in records] == pytest.approx(expected)
    assert "joint_torque" in records[0]["checks"]  # checked as a dynamic gait
    assert records[0]["checks"] != records[1]["checks"]  # the bounce was planned
    text = sweep.variant_text(3)
    assert "step_period_s: 0.5" in text and "com_bounce_m: 0.01" in text
    static = write_spec(tmp_path / "static", "  dynamic.com_bounce_m: {values: [0.01]}\n")
    with pytest.raises(InputError) as refused:
        load_sweep(static)
    assert "variables are `walk.<variable>` paths, found 'dynamic.com_bounce_m'" in str(refused.value)


def test_a_variant_whose_worker_always_died_is_recorded_once_as_an_error(tmp_path: Path) -> None:
    """An executor that runs every variant but the second and then reports it lost (as both engines do
    once its retries are spent): the sweep ends, and that variant is journaled once with the error."""

    @dataclass(frozen=True)
    class LosesTheSecond:
        def map_unordered(self, function: Callable[[T], R], tasks: Sequence[T]) -> Iterator[tuple[int, R]]:
            for index, task in enumerate(tasks):
                if index != 1:
                    yield index, function(task)
            raise WorkerLostError([1], 3, "killed by the test")

    sweep = load_sweep(write_spec(tmp_path, "  walk.lift_height_m: {values: [0.03, 0.04, 0.05]}\n"))
    records = run_sweep(sweep, tmp_path / "out", LosesTheSecond())
    assert [r["status"] for r in records] == ["pass", "error", "pass"]
    assert records[1]["error"] == "worker died 3 time(s): killed by the test"
    lines = (tmp_path / "out" / "journal.jsonl").read_text().splitlines()
    assert sorted(json.loads(line)["index"] for line in lines) == [0, 1, 2]
