"""gaitlab optimize with the max_speed objective: faster than the start, every check passed, nothing
written on failure, and (the oracle) no neighbouring candidate on the grid of its last step is both
faster and passing: the search stopped on the edge of what passes."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from gaitlab.analysis import analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.cli import main
from gaitlab.phases.load import load_gait
from runtime.config import load_yaml

SLOW = """# a dynamic walk to speed up
robot: tulip
stability: dynamic
dynamic: {{com_bounce_m: 0.02, com_bounce_phase: 0.2, max_torque_fraction: {fraction}}}
walk:
  steps: 5
  step_length_m: 0.12   # the designer's guess
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.55
  double_support_fraction: 0.08
  durations_s: {{initial: 0.5, final: 0.5}}
optimize:
  free:
    walk.step_length_m: [0.1, 0.24]
    walk.step_period_s: [0.45, 0.6]
  objective: {{max_speed: 1.0}}
"""


def _speed_and_check(path: Path) -> tuple[float, bool]:
    gait = load_gait(path)
    analysis = analyser_for(gait).analyse(gait)
    d = analysis.trajectory.net_displacement
    return math.hypot(d.dx_m, d.dy_m) / gait.duration_s, run_checks(analysis).passed


def test_max_speed_is_faster_and_passes_every_check(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    source = tmp_path / "slow.yaml"
    source.write_text(SLOW.format(fraction=0.9))
    before, passed = _speed_and_check(source)
    assert passed
    out = tmp_path / "fast.yaml"
    assert main(["optimize", str(source), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "mean speed" in text and "closest check" in text
    after, passed = _speed_and_check(out)
    assert passed and after > 1.2 * before
    assert "# the designer's guess" in out.read_text()  # comments kept
    walk = load_yaml(out).data["walk"]
    # the edge: a longer step or a shorter period at the last step size does not pass (or is slower)
    for key, delta in (("step_length_m", 0.14 * 0.01), ("step_period_s", -0.15 * 0.01)):
        probe = tmp_path / f"probe_{key}.yaml"
        text_lines = out.read_text().replace(f"{key}: {walk[key]}", f"{key}: {round(walk[key] + delta, 4)}")
        probe.write_text(text_lines)
        try:
            speed, ok = _speed_and_check(probe)
        except Exception:  # a probe that does not load is not faster-and-passing
            continue
        assert not (ok and speed > after + 1e-6), (key, speed, after)


def test_max_speed_from_a_failing_gait_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    source = tmp_path / "weak.yaml"
    source.write_text(SLOW.format(fraction=0.3))
    before = source.read_text()
    assert main(["optimize", str(source)]) == 1
    assert "the file's own values fail: joint_torque" in capsys.readouterr().err
    assert source.read_text() == before


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("{max_speed: 1.0}", "{max_speed: 1.0, max_margin: 1.0}", "max_speed is optimized on its own"),
        (
            "walk.step_period_s: [0.45, 0.6]",
            "walk.steps: [3, 6]",
            "'walk.steps' cannot be freed for max_speed",
        ),
    ],
)
def test_max_speed_bad_input_exits_2(
    tmp_path: Path, old: str, new: str, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    source = tmp_path / "bad.yaml"
    source.write_text(SLOW.format(fraction=0.9).replace(old, new))
    assert main(["optimize", str(source)]) == 2
    assert message in capsys.readouterr().err
