"""The progress line of the fan-out commands: done/total, the rate of what ran in this run, the ETA."""

from __future__ import annotations

from pathlib import Path

import pytest

from gaitlab.cli import main
from gaitlab.cli import progress as progress_module
from gaitlab.cli.progress import WIDTH, ProgressBar
from tests.gaitlab.sweeps import write_spec


def test_the_line_counts_only_what_ran_in_this_run(monkeypatch: pytest.MonkeyPatch) -> None:
    """3 tasks done by an earlier run, 5 more in 10 s: 0.5 tasks/s, so the 15 left take 30 s."""
    bar = ProgressBar(skipped=3, started=100.0)
    monkeypatch.setattr(progress_module.time, "perf_counter", lambda: 110.0)
    filled = round(WIDTH * 8 / 23)
    assert bar.line(8, 23, "walk-00007 pass") == (
        f"[{'#' * filled}{'.' * (WIDTH - filled)}] 8/23 0.50/s ETA 0:00:30 walk-00007 pass"
    )
    monkeypatch.setattr(progress_module.time, "perf_counter", lambda: 100.0 + 2 * 3600 + 65)
    # one task ran in 2 h 1 min 5 s: the one left takes as long
    assert "ETA 2:01:05" in ProgressBar(started=100.0).line(1, 2, "")
    assert "0.00/s ETA ?" in ProgressBar(skipped=4, started=100.0).line(4, 9, "")  # nothing ran yet


def test_a_sweep_shows_one_line_per_variant(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = write_spec(tmp_path, "  walk.lift_height_m: {values: [0.03, 0.04]}\n")
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--progress"]) == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("[")]
    assert [line.split()[1] for line in lines] == ["1/2", "2/2"]
    assert all("/s ETA " in line and line.endswith(" pass") for line in lines)
