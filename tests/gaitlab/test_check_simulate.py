"""`gaitlab check --simulate`: a retiming with the ZMP-excursion limit off (inf) passes every check it
carries but falls in MuJoCo, and the gate fails it (text, JSON, JUnit); the default retiming passes;
`--trials` adds the survival over a perturbation set (the minimal harness of the tests)."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from gaitlab.cli import main
from gaitlab.files import write_atomically
from gaitlab.phases.load import load_gait
from gaitlab.retime.gait import retime_gait
from runtime.table import SUFFIX, encode_table
from tests.gaitlab.sweeps import STEP_FORWARD
from tests.gaitlab.test_robustness import write_set


@pytest.fixture(scope="module")
def retimed(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """step_forward retimed with the default excursion limit (20 mm) and with it off (inf)."""
    out = tmp_path_factory.mktemp("retimed")
    paths = {}
    for label, excursion in (("default", None), ("unlimited", math.inf)):
        result = retime_gait(load_gait(STEP_FORWARD), zmp_excursion_m=excursion)
        assert result.table is not None, result.message
        paths[label] = out / label / f"step_forward_retimed{SUFFIX}"
        write_atomically(paths[label], encode_table(result.table))
    return paths


def test_a_retiming_that_falls_passes_the_kinematic_checks_and_fails_the_simulated_ones(
    retimed: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table = str(retimed["unlimited"])
    assert main(["check", table]) == 0  # every check the retimed table carries passes
    capsys.readouterr()
    assert main(["check", table, "--simulate", "--format", "json", "--output", str(tmp_path / "c.json")]) == 1
    report = json.loads((tmp_path / "c.json").read_text())
    checks = {c["name"]: c for c in report["gaits"][0]["checks"]}
    assert {n for n, c in checks.items() if c["status"] == "fail"} >= {"sim_no_fall", "sim_displacement"}
    assert all(c["status"] == "pass" for n, c in checks.items() if not n.startswith("sim_"))
    assert "walked" in checks["sim_displacement"]["where"]["detail"]
    assert main(["check", table, "--simulate", "--format", "junit", "--output", str(tmp_path / "c.xml")]) == 1
    cases = {c.get("name"): c for c in ET.parse(tmp_path / "c.xml").getroot().iter("testcase")}
    assert cases["sim_no_fall"].find("failure") is not None and cases["static_margin"].find("failure") is None


def test_the_default_retiming_and_the_phase_file_pass_in_mujoco(
    retimed: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["check", str(retimed["default"]), str(STEP_FORWARD), "--simulate"]) == 0
    text = capsys.readouterr().out
    assert text.count("ok   sim_no_fall") == 2 and "2 of 2 gaits pass every check" in text


def test_trials_add_the_survival_over_a_perturbation_set(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    perturbations = write_set(tmp_path)
    base = ["check", str(STEP_FORWARD), "--simulate", "--trials", "4", "--perturbations", str(perturbations)]
    code = main([*base, "--required-survival", "0.25", "--format", "json"])
    found = json.loads(capsys.readouterr().out)["gaits"][0]["checks"][-1]
    assert found["name"] == "sim_survival" and found["limit"] == 0.25
    assert "trials of 'perturbations' survived (95 % Wilson interval" in found["where"]["detail"]
    assert code == (0 if found["worst"] >= 0.25 else 1)


@pytest.mark.parametrize(
    ("arguments", "expected"),
    [
        (["--trials", "3"], "--trials: only with --simulate"),
        (["--simulate", "--trials", "3"], "--trials: name the perturbation set with --perturbations FILE"),
        (["--simulate", "--trials", "5000", "--perturbations", "x.yaml"], "--trials: expected 1 to 1000"),
    ],
)
def test_bad_simulation_options_exit_2(
    arguments: list[str], expected: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["check", str(STEP_FORWARD), *arguments]) == 2
    assert expected in capsys.readouterr().err
