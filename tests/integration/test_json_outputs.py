"""Every JSON gaitlab writes is strict JSON (no NaN, no ±Infinity, which `json` writes by default
and strict readers refuse), and no option takes a non-finite number it cannot use: `check --format
json`, the tables' metadata (npz and the CSV header), `retime --zmp-excursion inf` (documented as
"inf: off"; it crashed writing the metadata), `schema`. (`episodes --json` is read strictly by
tests/integration/test_soccer.py.)"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from gaitlab.checks.formats import format_json
from gaitlab.checks.result import CheckResult, GaitReport, Status, Where
from gaitlab.cli import main
from gaitlab.strict_json import dumps, finite, loads_strict
from runtime.robot.model import Robot
from runtime.table import read_table
from runtime.table_validation import load_sequence
from tests.gaitlab.phase_files import TWO_STEPS
from tests.paths import REPOSITORY

STAND = REPOSITORY / "gaits" / "tulip" / "stand.yaml"


def test_strict_json_writes_non_finite_numbers_as_null() -> None:
    value = {"a": math.nan, "b": [math.inf, -math.inf, 1.5], "c": (np.float64("nan"), np.int32(3)), "d": "x"}
    assert finite(value) == {"a": None, "b": [None, None, 1.5], "c": [None, 3], "d": "x"}
    assert loads_strict(dumps(value)) == {"a": None, "b": [None, None, 1.5], "c": [None, 3], "d": "x"}
    with pytest.raises(ValueError, match="not JSON: NaN"):
        loads_strict('{"a": NaN}')


def test_a_check_report_with_non_finite_values_is_strict_json() -> None:
    """A check whose worst value is NaN (the IK diverged) and one whose limit is off (inf)."""
    where = Where(0.5, 0, "hold")
    results = (
        CheckResult("ik_position_residual", Status.FAIL, math.nan, -1e-4, "-m", where, "residual"),
        CheckResult("retime_zmp_excursion", Status.PASS, 0.131, math.inf, "m", where, "|ZMP - CoM|"),
    )
    document = loads_strict(format_json([GaitReport("g", "g.yaml", results)]))
    checks = document["gaits"][0]["checks"]
    assert checks[0]["worst"] is None and checks[1]["limit"] is None and checks[1]["worst"] == 0.131


def test_check_json_output_is_strict(tmp_path: Path) -> None:
    out = tmp_path / "report.json"
    assert main(["check", str(STAND), "--format", "json", "--output", str(out), "--no-progress"]) == 0
    assert loads_strict(out.read_text())["passed"] is True


def test_exported_metadata_is_strict_json(tmp_path: Path) -> None:
    assert main(["export", str(STAND), "--out", str(tmp_path), "--format", "npz,csv", "--no-progress"]) == 0
    with np.load(tmp_path / "stand.table.npz", allow_pickle=False) as archive:
        assert loads_strict(archive["metadata"].tobytes())["gait"] == "stand"
    header = (tmp_path / "stand.table.csv").read_text().splitlines()[0]
    assert header.startswith("# ") and loads_strict(header[2:])["gait"] == "stand"


def test_retime_without_an_excursion_limit_writes_a_valid_table(
    tmp_path: Path, tulip: Robot, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--zmp-excursion inf` (off): the table is written, its metadata strict JSON with the excursion
    limit as null, and the runtime accepts it."""
    source = tmp_path / "two_steps.yaml"
    source.write_text(TWO_STEPS)
    out = tmp_path / "tables"
    assert main(["retime", str(source), "--out", str(out), "--zmp-excursion", "inf"]) == 0
    assert "ZMP-CoM excursion unlimited" in capsys.readouterr().out
    written = out / "two_steps_retimed.table.npz"
    with np.load(written, allow_pickle=False) as archive:
        metadata = loads_strict(archive["metadata"].tobytes())
    assert metadata["retimed_from"]["zmp_excursion_m"] is None
    (excursion,) = [c for c in metadata["checks"]["checks"] if c["name"] == "retime_zmp_excursion"]
    assert excursion["limit"] is None and excursion["worst"] > 0.02  # faster than the 20 mm default allows
    assert read_table(written).metadata["gait"] == "two_steps_retimed"
    load_sequence([written], tulip, tulip.control_period_s)


def test_schema_output_is_strict_json(tmp_path: Path) -> None:
    assert main(["schema", "--out", str(tmp_path)]) == 0
    for path in tmp_path.glob("*.json"):
        loads_strict(path.read_text())


@pytest.mark.parametrize(
    "arguments",
    [
        ["check", str(STAND), "--required-margin", "nan"],
        ["check", str(STAND), "--required-margin", "inf"],
        ["export", str(STAND), "--out", "OUT", "--required-margin=-inf"],
        ["report", str(STAND), "--out", "OUT", "--required-margin", "nan"],
        ["retime", str(STAND), "--out", "OUT", "--zmp-margin", "inf"],
        ["retime", str(STAND), "--out", "OUT", "--zmp-excursion", "nan"],
        ["retime", str(STAND), "--out", "OUT", "--zmp-excursion", "-0.01"],
        ["play", "T.table.npz", "--duration", "nan"],
        ["play", "T.table.npz", "--duration", "inf"],
        ["play", "T.table.npz", "--state-timeout-ms", "inf"],
        ["demo", "--duration", "inf"],
        ["episodes", "--time-limit", "inf"],
        ["episodes", "--pose-error", "0", "nan", "0"],
    ],
    ids=lambda a: " ".join(a[:1] + a[-2:]).replace(str(STAND), "stand"),
)
def test_non_finite_options_are_refused(
    arguments: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Exit 2 with the option, what it expects and what it found; nothing is written."""
    arguments = [str(tmp_path / "out") if a == "OUT" else a for a in arguments]
    assert main(arguments) == 2
    err = capsys.readouterr().err
    flag = next(a for a in reversed(arguments) if a.startswith("--")).split("=")[0]
    assert f"argument {flag}: expected" in err and "found" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()
