"""Monte Carlo robustness (`gaitlab.robustness`) against a minimal harness of two MuJoCo kinds: the
Wilson interval against a brute-force root of its defining equation, reproducible draws, located
errors in perturbation sets, and trials on an executor giving what direct playbacks give."""

from __future__ import annotations

import json
import math
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from gaitlab.executor import LocalExecutor
from gaitlab.robustness import (
    Z_95,
    batches,
    draw_trials,
    outcome_of,
    perturbation_set,
    run_trials,
    survival,
    wilson_interval,
)
from runtime.errors import InputError
from runtime.robot.model import Robot
from runtime.table import read_table
from tests.gaitlab.minimal_harness import KINDS

SET = """harness: tests.gaitlab.minimal_harness
perturbations:
  heavy_torso:
    kind: torso_mass
    parameters: {scale: {distribution: uniform, low: 1.0, high: 2.6}}
  slippery:
    kind: floor_friction
    parameters: {scale: {distribution: uniform, low: 0.5, high: 1.0}}
"""


def write_set(folder: Path, text: str = SET) -> Path:
    path = folder / "perturbations.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(("survived", "trials"), [(0, 10), (3, 10), (10, 10), (1, 1), (57, 200)])
def test_wilson_interval_solves_its_equation(survived: int, trials: int) -> None:
    """The bounds are the p at which (p̂ - p)² n = z² p (1 - p), found here by root finding."""
    p_hat = survived / trials

    def gap(p: float) -> float:
        return (p_hat - p) ** 2 * trials - Z_95**2 * p * (1 - p)

    low = 0.0 if survived == 0 else brentq(gap, 1e-12, p_hat - 1e-9, xtol=1e-13)
    high = 1.0 if survived == trials else brentq(gap, p_hat + 1e-9, 1 - 1e-12, xtol=1e-13)
    assert wilson_interval(survived, trials) == pytest.approx((low, high), abs=1e-9)


def test_trials_are_drawn_from_the_seed_in_turn(tmp_path: Path) -> None:
    perturbations = perturbation_set(str(write_set(tmp_path)))
    trials = draw_trials(perturbations, 8, seed=3)
    assert [t.perturbation for t in trials] == ["heavy_torso", "slippery"] * 4
    assert draw_trials(perturbations, 8, seed=3) == trials
    assert draw_trials(perturbations, 8, seed=4) != trials
    assert len({t.seed for t in trials}) == 8  # each trial's own seed, for what its kind draws itself
    scales = np.array([dict(t.parameters)["scale"] for t in trials])
    assert np.all((scales[::2] >= 1.0) & (scales[::2] <= 2.6)) and np.all(
        (scales[1::2] >= 0.5) & (scales[1::2] <= 1.0)
    )


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        (
            "kind: torso_mass",
            "kind: torso_mas",
            "perturbations.heavy_torso.kind: no perturbation kind 'torso_mas' (did you mean 'torso_mass'?)",
        ),
        (
            "{scale: {distribution: uniform, low: 1.0",
            "{factor: {distribution: uniform, low: 1.0",
            "'torso_mass' takes the parameters scale",
        ),
        (
            "distribution: uniform, low: 1.0",
            "distribution: beta, low: 1.0",
            "Input should be 'uniform', 'loguniform' or 'normal'",
        ),
        ("low: 1.0, high: 2.6", "low: 2.6, high: 1.0", "low 2.6 must be below high 1.0"),
        (
            "tests.gaitlab.minimal_harness",
            "no.such.harness",
            "harness: cannot use the perturbation harness 'no.such.harness': No module named 'no'",
        ),
        ("tests.gaitlab.minimal_harness", "tests.gaitlab.tasks", "tests.gaitlab.tasks has no KINDS mapping"),
        (
            "tests.gaitlab.minimal_harness",
            "tests.gaitlab.not_a_harness",
            "tests.gaitlab.not_a_harness.KINDS['torso_mass'] is not a perturbation kind",
        ),
    ],
)
def test_bad_perturbation_sets_are_refused_where_they_are_wrong(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, old: str, new: str, expected: str
) -> None:
    not_a_harness = types.ModuleType("tests.gaitlab.not_a_harness")
    not_a_harness.KINDS = {"torso_mass": KINDS["torso_mass"].parameters}  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, not_a_harness.__name__, not_a_harness)
    path = write_set(tmp_path, SET.replace(old, new))
    with pytest.raises(InputError) as error:
        perturbation_set(str(path))
    assert str(path) in str(error.value) and expected in str(error.value)


def test_trials_on_an_executor_are_the_direct_playbacks(
    tmp_path: Path, exported_tables: Path, tulip: Robot
) -> None:
    perturbations = perturbation_set(str(write_set(tmp_path)))
    trials = draw_trials(perturbations, 6, seed=11)
    path = exported_tables / "step_forward.table.npz"
    tasks = batches({"step_forward": ("tulip", path.read_bytes())}, perturbations, trials, chunk=2)
    assert len(tasks) == 3
    results = run_trials(LocalExecutor(2), tasks)
    table = read_table(path)
    direct = [
        outcome_of(KINDS[t.kind].play(tulip, [table], dict(t.parameters), t.seed), [table]).survived
        for t in trials
    ]
    assert [r.outcome.survived for r in results] == direct
    rows = {row.perturbation: row for row in survival(results)}
    assert rows["all"].trials == 6 and rows["all"].survived == sum(direct)
    assert rows["heavy_torso"].survived == sum(direct[::2]) and rows["slippery"].trials == 3
    assert rows["all"].interval == wilson_interval(sum(direct), 6)
    print(
        "survival: "
        + ", ".join(
            f"{name} {row.survived}/{row.trials} [{row.interval[0]:.2f}, {row.interval[1]:.2f}]"
            for name, row in rows.items()
        )
        + "; scales "
        + ", ".join(
            f"{dict(t.parameters)['scale']:.2f}{'' if ok else ' fell'}"
            for t, ok in zip(trials, direct, strict=True)
        )
    )
    assert not math.isnan(rows["all"].rate)


def test_the_monte_carlo_command_prints_survival_per_gait_and_perturbation(
    tmp_path: Path, exported_tables: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`run_monte_carlo` as `gaitlab robustness --trials N` calls it (issue 14's command adds the
    arguments): one row per perturbation and one for all, each with its Wilson interval."""
    import argparse

    from gaitlab.cli.montecarlo import add_monte_carlo_arguments, run_monte_carlo

    parser = argparse.ArgumentParser()
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--json", type=Path)
    add_monte_carlo_arguments(parser)
    perturbations = write_set(tmp_path)
    out = tmp_path / "survival.json"
    args = parser.parse_args(
        ["--trials", "4", "--seed", "2", "--perturbations", str(perturbations), "--json", str(out)]
    )
    assert run_monte_carlo(args, [exported_tables / "stand.table.npz"]) == 0
    text = capsys.readouterr().out
    assert "stand: 4 trials of 'perturbations' (seed 2)" in text
    rows = {r["perturbation"]: r for r in json.loads(out.read_text())}
    assert set(rows) == {"heavy_torso", "slippery", "all"} and rows["all"]["trials"] == 4
    assert rows["all"]["wilson_95"] == list(wilson_interval(rows["all"]["survived"], 4))
    assert f"{rows['all']['survived']:>4d}/4" in text
