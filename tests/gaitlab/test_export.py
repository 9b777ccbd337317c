"""gaitlab check and export: the shipped gaits pass, tables read back with numpy alone, bytes are
deterministic, writes are atomic, and a gait built to fail fails with where and why."""

from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from gaitlab.cli import main
from gaitlab.files import write_atomically
from runtime.table import COLUMNS, read_table
from tests.paths import REPOSITORY

GAITS = REPOSITORY / "gaits" / "tulip"
DOCS = REPOSITORY / "docs"


def test_every_shipped_gait_passes_every_check(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["check", str(GAITS), "--no-progress"])
    out = capsys.readouterr().out
    print(out)
    assert code == 0, out
    count = len(list(GAITS.rglob("*.yaml")))
    assert f"{count} of {count} gaits pass every check" in out


def test_tables_read_back_with_numpy_alone(exported_tables: Path) -> None:
    for source in GAITS.glob("*.yaml"):
        path = exported_tables / f"{source.stem}.table.npz"
        with np.load(path, allow_pickle=False) as archive:
            metadata = json.loads(archive["metadata"].tobytes())
            assert set(archive.files) == set(COLUMNS) | {"metadata"}
            q = archive["q_desired_rad"]
        assert q.shape == (len(archive_time(path)), len(metadata["joint_names"]))
        assert metadata["checks"]["passed"] is True
        assert metadata["rate_hz"] == 1000.0 and metadata["source_sha256"]
        table = read_table(path)
        assert np.all(np.isfinite(table.arrays["q_desired_rad"]))


def archive_time(path: Path) -> np.ndarray:
    with np.load(path, allow_pickle=False) as archive:
        return archive["time_s"]


def test_export_is_deterministic_and_writes_csv_beside(exported_tables: Path, tmp_path: Path) -> None:
    source = GAITS / "kick_right.yaml"
    assert main(["export", str(source), "--out", str(tmp_path), "--format", "npz,csv", "--no-progress"]) == 0
    assert (tmp_path / "kick_right.table.npz").read_bytes() == (
        exported_tables / "kick_right.table.npz"
    ).read_bytes()
    csv = np.loadtxt(
        tmp_path / "kick_right.table.csv", delimiter=",", skiprows=2
    )  # the metadata comment, the header
    assert csv.shape[0] == len(archive_time(tmp_path / "kick_right.table.npz"))


def test_table_metadata_carries_the_net_displacement(exported_tables: Path) -> None:
    from runtime.config import load_yaml

    walk = load_yaml(GAITS / "walk_forward.yaml").data["walk"]
    table = read_table(exported_tables / "walk_forward.table.npz")
    # (N - 1) steps of L (docs/phase-files.md, the footstep plan)
    planned_m = (walk["steps"] - 1) * walk["step_length_m"]
    assert table.metadata["net_displacement"]["dx_m"] == pytest.approx(planned_m, abs=1e-9)
    assert table.metadata["robot"] == "tulip"


def test_interrupted_write_leaves_no_partial_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "table.npz"
    target.write_bytes(b"the previous table")

    def interrupted(_fd: int) -> None:
        raise KeyboardInterrupt  # as if Ctrl-C arrived after the bytes were written, before the rename

    monkeypatch.setattr(os, "fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_atomically(target, b"x" * 100_000)
    assert os.listdir(tmp_path) == ["table.npz"]
    assert target.read_bytes() == b"the previous table"


def test_every_table_array_is_documented() -> None:
    text = (DOCS / "joint-tables.md").read_text()
    for name in COLUMNS:
        assert f"`{name}`" in text


def _failing_gait(tmp_path: Path) -> Path:
    path = tmp_path / "too_wide.yaml"
    path.write_text(
        "robot: tulip\nrequired_static_margin_m: 0.01\n"
        "walk: {steps: 2, step_length_m: 0.1, com_height_m: 0.62, lateral_com_shift_m: 0.02}\n"
    )
    return path


def test_a_gait_that_loses_its_margin_fails_with_where(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _failing_gait(tmp_path)
    assert main(["check", str(path), "--no-progress"]) == 1
    out = capsys.readouterr().out
    line = next(line for line in out.splitlines() if "static_margin" in line)
    assert "FAIL" in line and "phase" in line and "edge" in line
    assert main(["check", str(path), "--format", "junit", "--no-progress"]) == 1
    suites = ET.fromstring(capsys.readouterr().out)
    failures = [case.get("name") for case in suites.iter("testcase") if case.find("failure") is not None]
    assert "static_margin" in failures
    assert main(["check", str(path), "--format", "json", "--no-progress"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["passed"] is False


def test_required_margin_from_the_command_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(GAITS / "stand.yaml"), "--required-margin", "0.5", "--no-progress"]) == 1
    assert "FAIL static_margin" in capsys.readouterr().out


def test_bad_input_in_a_batch_exits_2_and_writes_nothing_for_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: tulip\nwalk: {steps: 0}\n")
    out = tmp_path / "out"
    assert main(["export", str(bad), str(GAITS / "stand.yaml"), "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml:2:8: walk.steps" in err and "Traceback" not in err
    assert sorted(p.name for p in out.iterdir()) == ["stand.table.npz"]


def test_missing_path_is_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(tmp_path / "nope.yaml")]) == 2
    assert "no such file or folder" in capsys.readouterr().err


def test_two_gaits_of_one_name_do_not_overwrite_each_other(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    tulip, kestrel = GAITS / "stand.yaml", REPOSITORY / "gaits" / "kestrel" / "stand.yaml"
    out = tmp_path / "out"
    assert main(["export", str(tulip), "--out", str(out), "--no-progress"]) == 0
    alone = (out / "stand.table.npz").read_bytes()
    assert main(["export", str(tulip), str(kestrel), "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert f"{kestrel}: its table {out / 'stand.table.npz'} was already written from {tulip}" in err
    assert "Traceback" not in err
    assert (out / "stand.table.npz").read_bytes() == alone
