"""The robustness tables on the report's pages (`gaitlab report --robustness FILE`): a gait's page
shows the sweeps of its own and of its retimed table, open loop against stabilized, with the bar;
a page without a sweep says so and how to get one; a bad file is refused before anything is written;
headless Chromium draws the table."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from gaitlab import strict_json
from gaitlab.cli import main
from gaitlab.robustness import Sweep, SweepPoint, TrialOutcome
from gaitlab.robustness_files import read_sweeps, sweeps_to_json
from tests.gaitlab.test_report import (  # noqa: F401 (chromium: the fixture)
    SHIPPED,
    assert_page_resolves,
    chromium,
    png_size,
    screenshot,
)

HELD = TrialOutcome(False, 0.02, 0.01)
FELL = TrialOutcome(True, 0.4, 0.3, "FALL at 3.20 s: torso tilt 34 deg")
OFF_PLAN = TrialOutcome(False, 0.25, 0.0)
FAIL_ROW_RGB = (0xFD / 255, 0xE2 / 255, 0xE2 / 255)
"""The background of a row whose bar is not met (`tr.fail td` in the report's CSS)."""


def _sweeps() -> list[Sweep]:
    """Sweeps as `gaitlab robustness` makes them: the stand's own table and its retimed one, and a
    walk's (which the stand's page must not show)."""
    return [
        Sweep("stand", "push_swing_side", False, [SweepPoint(20.0, HELD), SweepPoint(40.0, FELL)]),
        Sweep("stand", "push_swing_side", True, [SweepPoint(20.0, HELD), SweepPoint(60.0, HELD)]),
        Sweep("stand", "delay", False, [SweepPoint(2.0, HELD), SweepPoint(4.0, FELL), SweepPoint(3.0, HELD)]),
        Sweep("stand", "delay", True, [SweepPoint(2.0, HELD), SweepPoint(4.0, OFF_PLAN)]),
        Sweep("stand_retimed", "box", True, [SweepPoint(3.0, FELL)]),
        Sweep("walk_forward", "torque", True, [SweepPoint(0.9, HELD), SweepPoint(0.7, HELD)]),
    ]


def _write(path: Path, sweeps: list[Sweep]) -> Path:
    path.write_text(strict_json.dumps(sweeps_to_json(sweeps), indent=1) + "\n")
    return path


def _report(out: Path, *arguments: str) -> int:
    """`gaitlab report ... --out OUT --no-simulate` of the shipped gaits and options in `arguments`."""
    return main(["report", *arguments, "--out", str(out), "--no-simulate"])


def _rows(page: Path) -> list[list[str]]:
    """The cells' text of every row of the page's robustness tables."""
    html = page.read_text()
    section = html[html.index('id="robustness"') : html.index('id="phases"')]
    rows = []
    for row in section.split("<tr")[1:]:
        cells = [cell.split("</td>")[0] for cell in row.split("<td")[1:]]
        rows.append([cell.split(">", 1)[1].replace("<code>", "").replace("</code>", "") for cell in cells])
    return [row for row in rows if row]


def test_the_file_reads_back_as_written(tmp_path: Path) -> None:
    sweeps = _sweeps()
    back = read_sweeps(_write(tmp_path / "r.json", sweeps))
    assert [(s.table, s.kind, s.stabilized, s.held, s.meets_bar) for s in back] == [
        (s.table, s.kind, s.stabilized, s.held, s.meets_bar) for s in sweeps
    ]
    assert back[0].points == sweeps[0].points


def test_a_page_shows_its_gaits_robustness_and_another_says_there_is_none(tmp_path: Path) -> None:
    measured = _write(tmp_path / "stand.robustness.json", _sweeps())
    out = tmp_path / "report"
    gaits = [str(SHIPPED / "stand.yaml"), str(SHIPPED / "kick_left.yaml")]
    assert _report(out, *gaits, "--robustness", str(measured)) == 0
    assert_page_resolves(out / "stand.html")
    rows = _rows(out / "stand.html")
    by_kind = {(row[0], row[2], row[3]): row[4] for row in rows}
    # push: open loop held 20 N (40 N fell), stabilized held every value tried (60 N): the bar is met
    assert by_kind[("push_swing_side", "20 N", "&gt;= 60 N")] == "&gt;= 60 N: met"
    # delay: open loop 3 ms (bisected below the 4 ms fall); stabilized 2 ms, 4 ms ended 0.25 m off
    verdict = by_kind[("delay", "3 ms", "2 ms")]
    assert verdict.startswith("&gt;= 8 ms: NOT met (at 4 ms: ended 0.25 m off the plan")
    assert by_kind[("box", "-", "fails at 3 mm")].startswith("&gt;= 10 mm: NOT met (at 3 mm: FALL at 3.20 s")
    assert len(rows) == 3, "the walk's sweep is not the stand's"
    html = (out / "stand.html").read_text()
    assert html.count('<tr class="fail">') == 2
    assert '<h3 id="robustness-stand_retimed">' in html
    other = (out / "kick_left.html").read_text()
    assert "No robustness measured for this gait: none of the robustness files given" in other
    assert "gaitlab robustness kick_left.table.npz --json" in other


def test_a_page_built_without_robustness_files_says_so(tmp_path: Path) -> None:
    assert _report(tmp_path, str(SHIPPED / "stand.yaml")) == 0
    html = (tmp_path / "stand.html").read_text()
    assert "No robustness measured for this gait: the report was built without robustness files" in html


def test_a_bad_robustness_file_is_refused_before_anything_is_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = sweeps_to_json(_sweeps())
    data[1]["kind"] = "shove"
    bad = tmp_path / "bad.json"
    bad.write_text(strict_json.dumps(data))
    monte_carlo = tmp_path / "trials.json"
    monte_carlo.write_text('[{"gait": "stand", "perturbation": "all", "trials": 10, "survived": 9}]')
    out = tmp_path / "report"
    for file, expected in (
        (bad, "bad.json: [1].kind: expected a kind of push_swing_side"),
        (monte_carlo, "trials.json: [0].table: not a robustness sweep file"),
        (tmp_path / "missing.json", "missing.json: cannot read the robustness file"),
    ):
        code = _report(out, str(SHIPPED / "stand.yaml"), "--robustness", str(file))
        assert code == 2
        err = capsys.readouterr().err
        assert expected in err and "Traceback" not in err
        assert not out.exists()


def test_headless_chromium_draws_the_robustness_table(
    tmp_path: Path,
    chromium: Path,  # noqa: F811
) -> None:
    """The page as a user sees it: the table is drawn, its two rows that miss the bar in red."""
    measured = _write(tmp_path / "stand.robustness.json", _sweeps())
    out = tmp_path / "report"
    assert _report(out, str(SHIPPED / "stand.yaml"), "--robustness", str(measured)) == 0
    shot = tmp_path / "stand.png"
    screenshot(chromium, out / "stand.html", shot, tmp_path / "profile", height_px=8000)
    assert png_size(shot) == (1280, 8000)
    pixels = matplotlib.image.imread(shot)[..., :3]
    red = np.all(np.abs(pixels - np.array(FAIL_ROW_RGB)) < 2 / 255, axis=-1)
    rows = np.flatnonzero(red.sum(axis=1) > 200)  # pixel rows with a failing table row's background
    bands = 1 + int(np.sum(np.diff(rows) > 1)) if len(rows) else 0
    print(f"failing-row background on {len(rows)} pixel rows in {bands} bands")
    assert bands == 2, "expected the two table rows that miss the bar drawn red"
